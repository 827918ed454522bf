"""The scene directory (layout: docs/scene-format.md), written into a temp dir, fsynced and renamed: it appears
complete or not at all, also after a power loss."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from datagen import durable
from datagen.scene_dir import destination, schema
from datagen.scene_dir.crops import crop_view
from datagen.scene_dir.imageio import to_srgb8, write_depth, write_disparity, write_normals, write_png, write_rgb_exr
from datagen.scene_dir.readme import write_dataset_readme
from datagen.spec.models import RenderSpec
from datagen.spec.sample import Sample, ViewSample


def scene_dir(out: Path, index: int) -> Path:
    return Path(out) / schema.SCENES / schema.scene_name(index)


def is_complete(out: Path, index: int) -> bool:
    # scene.json is written last inside the temp dir, and the dir is fsynced and renamed whole: its presence
    # means complete
    return (scene_dir(out, index) / schema.SCENE_JSON).is_file()


def remove_stale_temps(out: Path) -> int:
    """Delete temp dirs and files left by killed runs (never complete) in OUT/scenes and OUT. A temp
    (.tmp-NAME-PID-*) is kept while its writer holds its lock, or while its pid still runs here (the lock is
    taken a moment after the mkdir). Returns how many were removed."""
    return durable.recover(Path(out) / schema.SCENES) + durable.recover(Path(out))


def write_classes(out, classes: dict) -> None:
    """OUT/classes.json (OUT a path or a URL); a directory must not mix datasets with different class tables."""
    text = json.dumps(classes, indent=1) + "\n"
    if destination.is_url(out):
        where, held = f"{out}/classes.json", destination.read_text(out, schema.CLASSES_JSON)
    else:
        path = Path(out) / schema.CLASSES_JSON
        where, held = path, path.read_text() if path.exists() else None
    if held is not None:
        if json.loads(held) != classes:
            raise ValueError(f"{where}: holds a different class table; write this dataset to another --out")
        return
    if destination.is_url(out):
        destination.put_text(out, schema.CLASSES_JSON, text)
    else:
        path.parent.mkdir(parents=True, exist_ok=True)
        durable.write_text(path, text)


def camera_json(camera) -> dict:
    """camera.json: K, world_to_camera, size; baseline and stereo_pair for stereo views (docs/scene-format.md)."""
    out = {"K": [list(r) for r in camera.K], "world_to_camera": [list(r) for r in camera.world_to_camera],
           "width": camera.width, "height": camera.height, "fov_x_deg": camera.fov_x_deg}
    if camera.stereo_pair is not None:
        out.update(baseline=camera.baseline, stereo_pair=list(camera.stereo_pair))
    return out


def _write_view(vdir: Path, view: ViewSample, render: RenderSpec, linear_exr: bool) -> None:
    vdir.mkdir()
    exposure, curve = render.exposure, render.tone
    (vdir / schema.CAMERA_JSON).write_text(json.dumps(camera_json(view.camera), indent=1) + "\n")
    write_png(vdir / schema.RGB, to_srgb8(view.rgb, exposure, curve))
    if view.rgb_nobarrier is not None:
        write_png(vdir / schema.RGB_NOBARRIER, to_srgb8(view.rgb_nobarrier, exposure, curve))
    if view.rgb_nopackaging is not None:
        write_png(vdir / schema.RGB_NOPACKAGING, to_srgb8(view.rgb_nopackaging, exposure, curve))
    for stem, raw in view.noisy.items():     # render.keep_noisy: the images before denoising
        write_png(vdir / schema.noisy(stem), to_srgb8(raw, exposure, curve))
    if view.spp is not None:
        write_png(vdir / schema.SPP, np.minimum(view.spp, 65535).astype(np.uint16))
    if linear_exr:
        write_rgb_exr(vdir / schema.RGB_EXR, view.rgb)
    if view.transmittance is not None:
        write_rgb_exr(vdir / schema.TRANSMITTANCE, view.transmittance)
    write_depth(vdir / schema.DEPTH, view.gt.depth)
    if view.gt.depth_first is not None:
        write_depth(vdir / schema.DEPTH_FIRST, view.gt.depth_first)
        write_png(vdir / schema.BARRIER_MASK, view.gt.barrier_mask)
    if view.gt.packaging is not None:
        write_png(vdir / schema.PACKAGING, view.gt.packaging)
    if view.gt.disparity is not None:
        write_disparity(vdir / schema.DISPARITY, view.gt.disparity)
    if view.gt.depth_back is not None:
        write_depth(vdir / schema.DEPTH_BACK, view.gt.depth_back)
        write_depth(vdir / schema.OBJECT_DEPTH, view.gt.depth_back - view.gt.depth)
    write_normals(vdir / schema.NORMAL, view.gt.normal)
    write_png(vdir / schema.INSTANCE, view.gt.instance)
    write_png(vdir / schema.SEMANTIC, view.gt.semantic)
    write_png(vdir / schema.MATERIAL, view.gt.material)
    if view.sensor is not None:
        write_depth(vdir / schema.DEPTH_SENSOR, view.sensor.depth)
        if view.sensor.ir_left is not None:
            write_png(vdir / schema.IR_LEFT, view.sensor.ir_left)
            write_png(vdir / schema.IR_RIGHT, view.sensor.ir_right)


def _write_crops(root: Path, sample: Sample) -> None:
    """crops/c{id:03d}/{view}/...: every view of the crop's stereo pair (or its single view) cut to its window,
    plus crop.json (container, window, bands, items, occupancy)."""
    root.mkdir()
    views = {v.camera.name: v for v in sample.views}
    for crop in sample.spec.crops:
        cdir = root / f"c{crop.container_id:03d}"
        cdir.mkdir()
        pair = views[crop.view].camera.stereo_pair or (crop.view,)
        for name in pair:
            _write_view(cdir / name, crop_view(views[name], crop.box), sample.spec.render, False)
        (cdir / schema.CROP_JSON).write_text(json.dumps(crop.model_dump(mode="json"), indent=1) + "\n")


def write_scene(out: Path, sample: Sample) -> Path | None:
    """Write one scene; returns its directory, or None when a complete copy was already there."""
    spec = sample.spec
    final = scene_dir(out, spec.scene_index)
    final.parent.mkdir(parents=True, exist_ok=True)
    write_classes(out, spec.classes)
    write_dataset_readme(out, spec.code_version)
    if is_complete(out, spec.scene_index):
        return None
    if final.exists():   # a directory without scene.json was not made by this writer's rename: replace it
        shutil.rmtree(final)
    tmp = durable.temp_path(final)
    with durable.claimed_dir(tmp):
        return _fill_and_rename(tmp, final, sample)


def _fill_and_rename(tmp: Path, final: Path, sample: Sample) -> Path | None:
    spec = sample.spec
    try:
        for view in sample.views:
            _write_view(tmp / view.camera.name, view, spec.render, spec.render.linear_exr)
        if spec.crops:
            _write_crops(tmp / schema.CROPS, sample)
        (tmp / schema.SCENE_JSON).write_text(spec.to_json())
        try:
            durable.publish_dir(tmp, final)   # every file on disk first, so scene.json never sits beside empty ones
        except OSError:
            if final.exists():   # another worker finished the same scene first: keep theirs
                shutil.rmtree(tmp, ignore_errors=True)
                return None
            raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final
