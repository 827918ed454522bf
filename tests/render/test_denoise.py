"""Denoising (render.denoise: oidn) invents no structure, keeps a band's edge where barrier_mask puts it and keeps
texture; the guides see through glass; scene.json records the denoiser; keep_noisy writes the raw images."""
import json

import numpy as np
import pytest

from datagen.run.pipeline import render_spec
from datagen.spec.models import BarrierSpec, MaterialSpec, ObjectSpec, Primitive, TextureSpec, matrix
from datagen.geometry.transforms import rigid
from datagen.materials.looks import diffuse

from scenes_for_tests import analytic_spec, camera

LUMA = np.array([0.2126, 0.7152, 0.0722])
DOWN = dict(eye=(0.0, 0.0, 0.6), target=(0.0, 0.0, 0.0))


def _render(spec, catalog, **render):
    """View 0 of `spec` with these render settings, without the camera's noise (test_camera_noise.py's subject):
    what is measured here is the denoiser alone."""
    spec = spec.model_copy(update={"render": spec.render.model_copy(update=render), "camera_noise": None})
    return render_spec(spec, catalog).views[0]


def _luma(rgb):
    return rgb @ LUMA


def test_a_flat_lit_floor_stays_flat(backend, catalog):
    spec = analytic_spec([camera(**DOWN, width=64, height=64, fov=40.0)])
    view = _render(spec, catalog, spp=4, denoise="oidn", keep_noisy=True)
    reference = _luma(_render(spec, catalog, spp=512, denoise="none").rgb)
    clean, raw = _luma(view.rgb), _luma(view.noisy["rgb"])
    raw_error = np.abs(raw / reference - 1)
    clean_error = np.abs(clean / reference - 1)
    # 4 spp is visibly grainy (13 % mean deviation here); denoised, 0.9 % mean and 5 % at worst were measured
    assert raw_error.mean() > 0.08
    assert clean_error.mean() < 0.015 and clean_error.max() < 0.07, (clean_error.mean(), clean_error.max())
    assert abs(clean.mean() / reference.mean() - 1) < 0.01     # ... and denoising moves no light


def _band_scene():
    """A dark-tinted clear band stretched across a grey wall, seen face on (a shelf's view, wall 0.2 m behind)."""
    band = MaterialSpec(family="soft_plastic", variant="tinted", material_class=4,
                        bsdf={"type": "thindielectric", "int_ior": 1.5, "ext_ior": 1.000277,
                              "specular_transmittance": [0.25, 0.3, 0.35]})
    barrier = BarrierSpec(instance_id=20, kind="elastic_band", ignored=True, semantic_id=5, material_class=4,
                          material=band, params={"start": [-0.4, 0.0, 0.15], "end": [0.4, 0.0, 0.15],
                                                 "width": 0.05, "thickness": 0.001, "sag": 0.0, "bow": 0.0,
                                                 "twist_deg": 0.0})
    wall = ObjectSpec(instance_id=1, asset_id="box", category="box", semantic_id=6, material_class=1,
                      pose=matrix(rigid(None, (0.0, 0.2, 0.15))), material=diffuse((0.6, 0.6, 0.6)),
                      primitive=Primitive(type="box", size=(1.0, 0.02, 0.6)))
    view = camera(eye=(0.0, -0.5, 0.15), target=(0.0, 0.2, 0.15), width=96, height=96, fov=40.0, up=(0.0, 0.0, 1.0))
    spec = analytic_spec([view], [wall], light=True)
    return spec.model_copy(update={"barriers": (barrier,)})


def _edges(profile: np.ndarray, lo: int, hi: int) -> tuple[float, float]:
    """Sub-pixel rows where a column's luminance crosses halfway between the wall around rows lo..hi (the band's
    mask, 8 rows either side) and the band (darker)."""
    window = profile[lo - 8:hi + 9]
    outside, inside = np.median(np.r_[window[:4], window[-4:]]), np.median(window[8:-8])
    half = (outside + inside) / 2
    below = np.nonzero(window < half)[0]
    first, last = below[0], below[-1]
    top = first - 1 + (window[first - 1] - half) / (window[first - 1] - window[first])
    bottom = last + (window[last] - half) / (window[last] - window[last + 1])
    return lo - 8 + top, lo - 8 + bottom


def test_a_bands_edge_stays_where_barrier_mask_says(backend, catalog):
    view = _render(_band_scene(), catalog, spp=8, denoise="oidn")
    mask = view.gt.barrier_mask.astype(bool)
    luma = _luma(view.rgb)
    errors = []
    for col in range(16, 80):
        rows = np.nonzero(mask[:, col])[0]
        assert len(rows) > 4
        top, bottom = _edges(luma[:, col], rows[0], rows[-1])
        # the mask's edges lie between its first / last row and the pixel outside it
        errors += [top - (rows[0] - 0.5), bottom - (rows[-1] + 0.5)]
    errors = np.abs(errors)
    assert errors.mean() < 1.0 and np.quantile(errors, 0.95) < 1.5, (errors.mean(), errors.max())


def _checkered_box():
    texture = TextureSpec(kind="checks", seed=0, resolution=64, uv_scale=1.0,
                          params={"colours": [[0.05, 0.05, 0.05], [0.9, 0.9, 0.9]], "frequency": 6})
    material = MaterialSpec(family="diffuse", variant="matte", material_class=1,
                            bsdf={"type": "diffuse", "reflectance": "texture"}, texture=texture)
    return ObjectSpec(instance_id=1, asset_id="box", category="box", semantic_id=6, material_class=1,
                      pose=matrix(rigid(None, (0.0, 0.0, 0.05))), material=material,
                      primitive=Primitive(type="box", size=(0.3, 0.3, 0.1)))


def _gradient_energy(luma: np.ndarray, where: np.ndarray) -> float:
    gx, gy = np.diff(luma, axis=1)[:-1, :], np.diff(luma, axis=0)[:, :-1]
    inside = where[:-1, :-1] & where[1:, :-1] & where[:-1, 1:]
    return float(np.sum((gx**2 + gy**2)[inside]))


def test_texture_survives_denoising(backend, catalog):
    spec = analytic_spec([camera(**DOWN, width=96, height=96, fov=40.0)], [_checkered_box()])
    clean = _render(spec, catalog, spp=8, denoise="oidn", keep_noisy=True)
    # the converged image through the same (box) pixel filter: the noisy pass of a 1024 spp render
    reference = _render(spec, catalog, spp=1024, denoise="oidn", keep_noisy=True).noisy["rgb"]
    top = clean.gt.instance == 1
    energy = _gradient_energy(_luma(clean.rgb), top)
    expected = _gradient_energy(_luma(reference), top)
    raw = _gradient_energy(_luma(clean.noisy["rgb"]), top)
    assert abs(energy / expected - 1) < 0.15, (energy, expected, raw)
    assert raw > 1.15 * expected           # the noise the denoiser removed was there


def test_guides_see_through_glass_and_sheets(backend, catalog):
    """Behind a glass sphere and a clear sheet, the albedo guide is the floor's (tinted by the glass), not 0."""
    from datagen.render.denoise import guides
    from datagen.render.load import load

    glass = MaterialSpec(family="transparent", variant="glass", material_class=3,
                         bsdf={"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.000277})
    ball = ObjectSpec(instance_id=1, asset_id="sphere", category="ball", semantic_id=4, material_class=3,
                      pose=matrix(rigid(None, (0.0, 0.0, 0.1))), material=glass,
                      primitive=Primitive(type="sphere", radius=0.08))
    spec = analytic_spec([camera(**DOWN, width=48, height=48, fov=40.0)], [ball])
    spec = spec.model_copy(update={"render": spec.render.model_copy(update={"denoise": "oidn", "guide_spp": 16})})
    loaded = load(spec, catalog)
    albedo, normal = guides(spec, loaded.scene)[0]
    floor = np.asarray(spec.floor.material.bsdf["reflectance"])
    centre = albedo[20:28, 20:28].reshape(-1, 3).mean(axis=0)
    corner = albedo[:6, :6].reshape(-1, 3).mean(axis=0)
    assert np.allclose(corner, floor, atol=0.03), (corner, floor)      # the floor, seen directly
    assert centre.min() > 0.5 * floor.min(), (centre, floor)           # through the ball: the floor, not black
    assert np.allclose(np.linalg.norm(normal[:6, :6], axis=-1), 1.0, atol=0.02)


def test_scene_json_records_the_denoiser_and_keep_noisy_writes_raw_images(backend, catalog, tmp_path):
    from datagen.run.local import run_local
    from datagen.scene_dir.writer import scene_dir

    from helpers import tiny_recipe

    recipe = tiny_recipe()
    recipe = recipe.model_copy(update={"render": recipe.render.model_copy(update={"keep_noisy": True})})
    outcome = run_local(recipe, catalog, 0, [0], tmp_path, {}, progress=False)[0]
    assert outcome.ok, outcome.error
    scene = scene_dir(tmp_path, 0)
    render = json.loads((scene / "scene.json").read_text())["render"]
    assert render["denoise"] == "oidn" and render["denoiser_version"].startswith("2.") and render["guide_spp"] == 36
    assert (scene / "cam0" / "rgb.png").is_file() and (scene / "cam0" / "rgb_noisy.png").is_file()


@pytest.mark.parametrize("value", ["bilateral", 3])
def test_an_unknown_denoiser_names_the_key(value):
    from datagen.recipe.models import RecipeError, parse_recipe

    from helpers import tiny_recipe

    data = tiny_recipe().model_dump(mode="json")
    data["render"]["denoise"] = value
    with pytest.raises(RecipeError, match=r"render\.denoise"):
        parse_recipe(data)


def test_denoising_moves_no_stereo_disparity(backend, catalog):
    """SGBM finds the same disparity on a denoised 16 spp pair as on the raw 64 spp pair through the same filter:
    the pair stays pixel-aligned (each view is denoised alone, with its own guides)."""
    cv2 = pytest.importorskip("cv2")
    from datagen.geometry.cameras import intrinsics, look_at, stereo_right
    from datagen.scene_dir.imageio import to_srgb8
    from datagen.spec.models import CameraSpec

    W, H = 160, 120
    w2c = look_at((0, -1.0, 0.5), (0, 0, 0.5), up=(0, 0, 1))
    cams = [CameraSpec(name=n, width=W, height=H, fov_x_deg=50, K=matrix(intrinsics(W, H, 50)),
                       world_to_camera=matrix(m), baseline=0.08, stereo_pair=("left", "right"))
            for n, m in (("left", w2c), ("right", stereo_right(w2c, 0.08)))]
    wall = _checkered_box().model_copy(update={"pose": matrix(rigid(None, (0.0, 0.3, 0.5))),
                                               "primitive": Primitive(type="box", size=(3.0, 0.1, 2.0))})
    spec = analytic_spec(cams, [wall], light=True).model_copy(update={"camera_noise": None})

    def disparity(views, image):
        left, right = (np.ascontiguousarray(to_srgb8(image(v), 1.0)[..., ::-1]) for v in views)
        sgbm = cv2.StereoSGBM_create(minDisparity=0, numDisparities=32, blockSize=5, P1=600, P2=2400,
                                     mode=cv2.STEREO_SGBM_MODE_SGBM_3WAY)
        found, truth = sgbm.compute(left, right) / 16.0, views[0].gt.disparity
        ok = (found > 0) & (truth > 0)
        return float(np.median(found[ok] - truth[ok])), ok.mean()

    def views(spp):
        return render_spec(spec.model_copy(update={"render": spec.render.model_copy(
            update={"spp": spp, "denoise": "oidn", "keep_noisy": True})}), catalog).views

    clean, (raw_bias, raw_ok) = disparity(views(16), lambda v: v.rgb), disparity(views(64), lambda v: v.noisy["rgb"])
    assert clean[1] > 0.5 and raw_ok > 0.5
    assert abs(clean[0] - raw_bias) <= 1 / 16 + 1e-6, (clean, raw_bias)     # SGBM's own step is 1/16 px



@pytest.fixture
def eight_renderer_threads():
    """More renderer threads than this machine's cores: threads preempted mid-block make a film's atomic adds
    interleave more often (the race the test below guards against)."""
    import drjit as dr

    before = dr.thread_count()
    dr.set_thread_count(8)
    yield
    dr.set_thread_count(before)


def test_colour_and_guides_are_the_same_bytes_on_several_threads(backend, eight_renderer_threads):
    """Colour and guides go through datagen's loop, whose per-pixel sums run in one order, so repeated renders
    on several threads agree exactly. With the guides through mi.render's film (atomic adds) this test failed
    4 runs of 4 here; through the loop it passed 5 of 5."""
    import mitsuba as mi

    from datagen.render.guides import render_guides
    from datagen.render.integrator import register
    from datagen.render.loop import render_film

    scene_dict = mi.cornell_box()
    scene_dict["sensor"]["film"].update(width=96, height=96, rfilter={"type": "box"})
    scene = mi.load_dict({**scene_dict, "integrator": {"type": register()}})
    sensor = scene.sensors()[0]
    first, *others = [render_guides(scene, sensor, 36, 3) for _ in range(20)]
    assert all(np.array_equal(a, b) for other in others for a, b in zip(other, first))
    first, *others = [render_film(scene, sensor, 16, 3) for _ in range(4)]
    assert all(np.array_equal(other, first) for other in others)
