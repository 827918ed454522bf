"""Shelf scenes behind elastic bands: band ground truth, the paired render, stereo, containment and crops."""
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from datagen.geometry.barriers import band_part
from datagen.geometry.cameras import backproject, intrinsics, look_at, sample_depth, stereo_right
from datagen.layouts.crops import opening_corners, project
from datagen.layouts.scene import sample_scene
from datagen.physics.settle import items_outside, settle
from datagen.recipe.models import RecipeError, load_recipe, parse_recipe
from datagen.recipe.resources import resolve
from datagen.run.local import run_local
from datagen.run.pipeline import render_spec
from datagen.scene_dir.crops import crop_camera
from datagen.scene_dir.imageio import read_exr, read_png
from datagen.scene_dir.writer import scene_dir
from datagen.spec.models import CameraSpec, matrix

from helpers import GTCHECK, ROOT
from scenes_for_tests import analytic_spec, box

KIVA = resolve("pybullet_data:kiva_shelf/model.sdf")    # the pybullet wheel's own copy of the Kiva pod


def shelf_recipe(**shelf):
    """scenes/shelf.yaml, small: 160x128 at 4 spp, a 2x1 grid, two bands per compartment."""
    data = yaml.safe_load((ROOT / "scenes" / "shelf.yaml").read_text())
    data["camera"]["resolution"] = [160, 128]
    data["render"]["spp"] = 4
    data["shelf"]["bins"].update(bays=2, rows=1)
    data["shelf"]["bands"]["count"] = 2
    data["shelf"]["empty_probability"] = 0.0
    data["shelf"]["view"]["distance"] = 0.8
    data["shelf"].update(shelf)
    return parse_recipe(data, "shelf-test")


@pytest.fixture(scope="module")
def shelf_sample(backend, catalog):
    recipe = shelf_recipe()
    spec = settle(sample_scene(recipe, catalog, 7, 0), recipe.physics, catalog)
    return spec, render_spec(spec, catalog)


def test_bands_are_ignored_by_depth_and_seen_by_depth_first(shelf_sample):
    spec, sample = shelf_sample
    assert spec.barriers and all(b.ignored for b in spec.barriers)
    for view in sample.views:
        gt = view.gt
        inside = gt.barrier_mask.astype(bool)
        assert inside.sum() > 100, f"{view.camera.name}: the bands cover only {inside.sum()} pixels"
        assert np.array_equal(gt.depth[~inside], gt.depth_first[~inside])
        behind = inside & (gt.depth > 0)
        assert behind.any() and (gt.depth[behind] > gt.depth_first[behind]).all()
        # depth_first on the mask lies on the bands, in front of the openings
        points, v, u = backproject(np.where(inside, gt.depth_first, 0), np.asarray(view.camera.K),
                                   np.asarray(view.camera.world_to_camera))
        bands = spec.barriers
        sheets = [band_part(b.params).vertices for b in bands]      # bowed, and draped over any item they touch
        y0 = min(v[:, 1].min() for v in sheets) - 1e-4
        y1 = max(v[:, 1].max() for v in sheets) + 1e-4
        assert (points[:, 1] >= y0).all() and (points[:, 1] <= y1).all()
        assert (points[:, 1] < 0).all(), "bands hang in front of the shelf face (y = 0)"
        # the band surface is never labelled: ids describe the surface behind it
        band_ids = {b.instance_id for b in bands}
        assert not band_ids & set(np.unique(gt.instance).tolist())


def test_without_bands_depth_is_unchanged_and_mask_is_empty(shelf_sample, catalog):
    spec, sample = shelf_sample
    bare = render_spec(spec.model_copy(update={"barriers": ()}), catalog)
    for with_bands, without in zip(sample.views, bare.views):
        assert np.array_equal(with_bands.gt.depth, without.gt.depth)
        assert np.array_equal(with_bands.gt.instance, without.gt.instance)
        assert not without.gt.barrier_mask.any() and np.array_equal(without.gt.depth_first, without.gt.depth)
        assert np.array_equal(without.rgb_nobarrier, without.rgb)    # no band: the paired render is the same
        # the paired render differs from the banded one where the bands are
        diff = np.abs(with_bands.rgb - with_bands.rgb_nobarrier).mean(-1)
        mask = with_bands.gt.barrier_mask.astype(bool)
        assert diff[mask].mean() > 3 * diff[~mask].mean()



def test_the_paired_render_takes_the_band_samples_of_rgb(shelf_sample, catalog):
    """rgb_nobarrier takes rgb's extra pass in the same pixels, so outside the bands the pair's samples are the same
    (datagen verify holds pairs to that): it is the same bytes as the scene without bands rendered with rgb's band
    pixels, and not a plain render's there (raw images: no denoiser, no camera noise)."""
    from datagen.render.barrier_samples import barrier_pixels
    from datagen.render.load import load, render_views
    from datagen.spec.models import SceneSpec

    spec, _ = shelf_sample
    assert spec.render.barrier_spp_factor == 4
    raw = spec.model_copy(update={"camera_noise": None,
                                  "render": spec.render.model_copy(update={"denoise": "none"})})
    sample = render_spec(raw, catalog)
    loaded = load(SceneSpec.from_json(raw.to_json()), catalog)
    extra = [barrier_pixels(view.gt.barrier_mask) for view in sample.views]
    paired = render_views(loaded, loaded.nobarrier, extra).images
    plain = render_views(loaded, loaded.nobarrier).images
    for view, expected, uniform, chosen in zip(sample.views, paired, plain, extra):
        assert np.array_equal(view.rgb_nobarrier, expected)
        assert (view.spp[chosen] == 16).all() and (view.spp[~chosen] == 4).all()
        # the extra pass landed in the chosen pixels and nowhere else
        changed = np.abs(view.rgb_nobarrier - uniform).max(-1) > 0
        assert changed[chosen].mean() > 0.9 and not changed[~chosen].any()


def test_the_paired_scenes_send_shadow_rays_to_the_same_lamps(shelf_sample, catalog):
    """render.light_selection: visible (the recipe's default) weights the shelf's panels by the light they cast on
    what the cameras see, and rgb_nobarrier's scene takes the same weights (its samples stay rgb's outside the
    bands); `uniform` leaves Mitsuba's one in N."""
    import mitsuba as mi

    from datagen.render.load import load

    spec, _ = shelf_sample
    if mi.variant().startswith("scalar"):
        pytest.skip("light selection needs a JIT variant")
    assert spec.render.light_selection == "visible"
    loaded = load(spec, catalog)
    weights = [np.array([e.sampling_weight() for e in s.emitters()]) for s in (loaded.scene, loaded.nobarrier)]
    assert len(weights[0]) == 1 + len(spec.lights.panels)          # the environment and the ceiling panels
    assert np.array_equal(weights[0], weights[1])
    assert weights[0].max() > 2 * weights[0].min()
    uniform = spec.model_copy(update={"render": spec.render.model_copy(update={"light_selection": "uniform"})})
    assert {e.sampling_weight() for e in load(uniform, catalog).scene.emitters()} == {1.0}


def test_disparity_maps_left_pixels_onto_right_pixels_of_the_same_depth(shelf_sample):
    spec, sample = shelf_sample
    left, right = sample.views
    assert left.camera.stereo_pair == right.camera.stereo_pair == ("left", "right")
    b, K = left.camera.baseline, np.asarray(left.camera.K)
    rel = np.asarray(right.camera.world_to_camera) @ np.linalg.inv(np.asarray(left.camera.world_to_camera))
    assert np.allclose(rel, [[1, 0, 0, -b], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], atol=1e-9)
    for a, other, sign in ((left, right, -1), (right, left, 1)):
        d, z = a.gt.disparity, a.gt.depth
        valid = z > 0
        assert np.allclose(d[valid], K[0, 0] * b / z[valid], rtol=1e-5) and (d[~valid] == 0).all()
        v, u = np.nonzero(valid)
        z_other, smooth = sample_depth(other.gt.depth, u + sign * d[v, u], v.astype(float))
        seen = smooth & (np.abs(z_other - z[v, u]) < 0.02 * z[v, u])   # surfaces visible in both views
        assert seen.mean() > 0.6
        assert np.median(np.abs(z_other[seen] - z[v, u][seen])) < 0.002


def test_rendered_stereo_pair_matches_ground_truth_disparity(backend, catalog):
    """SGBM on a rendered textured wall recovers the ground-truth disparity without bias: the right image really
    is the left camera moved by the baseline, with the same K."""
    cv2 = pytest.importorskip("cv2")
    from datagen.materials.families import sample_family
    from datagen.recipe.families import load_family
    from datagen.scene_dir.imageio import to_srgb8

    W, H = 200, 150
    K = matrix(intrinsics(W, H, 50))
    w2c = look_at((0, -1.0, 0.5), (0, 0, 0.5), up=(0, 0, 1))
    cams = [CameraSpec(name=n, width=W, height=H, fov_x_deg=50, K=K, world_to_camera=matrix(m), baseline=0.08,
                       stereo_pair=("left", "right")) for n, m in (("left", w2c), ("right", stereo_right(w2c, 0.08)))]
    rng = np.random.default_rng(3)
    material = sample_family(load_family("diffuse"), rng, variant="matte")
    while material.texture is None:
        material = sample_family(load_family("diffuse"), rng, variant="matte")
    wall = box(1, (0, 0.3, 0.5), (3, 0.1, 2)).model_copy(update={"material": material})
    spec = analytic_spec(cams, [wall], spp=16, light=True)
    # the raw gaussian-filtered render: SGBM's sub-pixel fit locks onto integers on sharper (box-filtered) images,
    # +0.275 px on this wall raw or denoised alike (test_denoise.py checks that denoising moves no disparity)
    spec = spec.model_copy(update={"render": spec.render.model_copy(update={"denoise": "none"}), "camera_noise": None})
    sample = render_spec(spec, catalog)
    left, right = (np.ascontiguousarray(to_srgb8(v.rgb, 1.0)[..., ::-1]) for v in sample.views)
    sgbm = cv2.StereoSGBM_create(minDisparity=0, numDisparities=32, blockSize=5, P1=600, P2=2400,
                                 mode=cv2.STEREO_SGBM_MODE_SGBM_3WAY)
    raw = sgbm.compute(left, right)
    gt = sample.views[0].gt.disparity
    ok = (raw > 0) & (gt > 0)
    error = raw[ok] / 16.0 - gt[ok]
    assert ok.mean() > 0.5
    assert abs(np.median(error)) < 0.2 and np.median(np.abs(error)) < 0.5


def test_items_settle_inside_their_compartments(shelf_sample, catalog):
    spec, _ = shelf_sample
    assert spec.items() and all(o.container_id is not None for o in spec.items())
    assert items_outside(spec, catalog, 0.002) == []
    # the front plane: no item reaches past its compartment's opening towards the camera
    from datagen.geometry.objects import object_geometry
    from datagen.geometry.transforms import apply

    for obj in spec.items():
        c = next(c for c in spec.containers if c.container_id == obj.container_id)
        geo = object_geometry(obj, catalog)
        assert apply(np.asarray(obj.pose), geo.vertices)[:, 1].min() >= c.lo[1] - 0.002


def test_crop_intrinsics_reproject_like_the_full_camera_minus_the_offset(shelf_sample):
    spec, _ = shelf_sample
    assert spec.crops
    left = spec.cameras[0]
    for crop in spec.crops:
        container = next(c for c in spec.containers if c.container_id == crop.container_id)
        points = np.vstack([opening_corners(container), np.asarray(container.lo) + [0.05, 0.1, 0.03]])
        full, cut = project(left, points), project(crop_camera(left, crop.box), points)
        assert np.allclose(cut, full - crop.box[:2], atol=1e-9)
        assert crop.band_count == sum(b.container_id == crop.container_id for b in spec.barriers)
        assert set(crop.items) == {o.instance_id for o in spec.items() if o.container_id == crop.container_id}


def test_written_shelf_scene_has_pairs_crops_and_passes_gtcheck(backend, catalog, tmp_path):
    outcome = run_local(shelf_recipe(), catalog, 3, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok, outcome.error
    scene = scene_dir(tmp_path, 0)
    spec = json.loads((scene / "scene.json").read_text())
    for view in ("left", "right"):
        names = {p.name for p in (scene / view).iterdir()}
        assert {"rgb.png", "rgb_nobarrier.png", "depth.exr", "depth_first.exr", "barrier_mask.png", "disparity.exr",
                "instance.png", "semantic.png", "material.png", "camera.json"} <= names
        camera = json.loads((scene / view / "camera.json").read_text())
        assert camera["stereo_pair"] == ["left", "right"] and camera["baseline"] > 0
    # the recipe's barrier_spp_factor: its extra passes cover every pixel that shows a band (4 x 4 samples there)
    assert spec["render"]["barrier_spp_factor"] == 4
    for view in ("left", "right"):
        spp, bands = read_png(scene / view / "spp.png"), read_png(scene / view / "barrier_mask.png") > 0
        assert bands.any() and (spp[bands] == 16).all() and set(np.unique(spp)) == {4, 16}
    assert spec["crops"]
    for crop in spec["crops"]:
        cdir = scene / "crops" / f"c{crop['container_id']:03d}"
        assert json.loads((cdir / "crop.json").read_text()) == crop
        x0, y0, x1, y1 = crop["box"]
        for view in ("left", "right"):
            full_depth = read_exr(scene / view / "depth.exr")["Z"]
            assert np.array_equal(read_exr(cdir / view / "depth.exr")["Z"], full_depth[y0:y1, x0:x1])
            assert np.array_equal(read_png(cdir / view / "barrier_mask.png"),
                                  read_png(scene / view / "barrier_mask.png")[y0:y1, x0:x1])
            K = np.array(json.loads((cdir / view / "camera.json").read_text())["K"])
            K_full = np.array(json.loads((scene / view / "camera.json").read_text())["K"])
            assert np.allclose(K[:2, 2], K_full[:2, 2] - [x0, y0]) and K[0, 0] == K_full[0, 0]
    if not GTCHECK.is_file():
        pytest.skip(f"independent checker not found at {GTCHECK}")
    # SGBM on a 160x128, 4-spp render is not evidence; the stereo geometry checks all run
    done = subprocess.run([sys.executable, str(GTCHECK), str(scene), "--no-sgbm"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_bad_shelf_keys_name_the_key():
    with pytest.raises(RecipeError, match=r"shelf\.bands\.relaxed_width"):
        shelf_recipe(bands={"relaxed_width": -0.01})
    with pytest.raises(RecipeError, match=r"shelf\.bands\.materials\.glitter"):
        shelf_recipe(bands={"materials": {"glitter": 1}})
    with pytest.raises(RecipeError, match=r"shelf\.bins\.frame_kinds"):
        shelf_recipe(bins={"frame_kinds": {"gold": 1}})
    data = yaml.safe_load((ROOT / "scenes" / "shelf.yaml").read_text())
    data["shelf"]["model"] = "no/such/shelf.sdf"
    path = ROOT / ".cache" / "bad-shelf.yaml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(RecipeError, match=r"shelf\.model: no SDF file"):
        load_recipe(path)


def test_kiva_pod_compartments_are_filled_and_items_stay_inside(catalog):
    recipe = load_recipe(ROOT / "scenes" / "shelf_kiva.yaml")
    spec = sample_scene(recipe, catalog, 0, 0)
    assert len(spec.containers) == 14 and spec.objects[0].primitive.type == "sdf"
    settled = settle(spec, recipe.physics, catalog)
    assert items_outside(settled, catalog, 0.002) == []
