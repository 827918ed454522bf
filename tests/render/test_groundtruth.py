"""Ground truth against analytic geometry, and the camera convention against Mitsuba's own sensor."""
import subprocess
import sys

import numpy as np

from datagen.geometry.cameras import pixel_rays
from datagen.render.groundtruth import cast
from datagen.render.load import load

from helpers import ROOT
from scenes_for_tests import analytic_spec, box, camera, ray_sphere_z, sphere


def test_floor_depth_equals_camera_height(backend, catalog):
    cam = camera(eye=(0.0, 0.0, 0.731), target=(0.0, 0.0, 0.0))
    gt = cast(load(analytic_spec([cam]), catalog), cam)
    assert (gt.depth > 0).all()
    assert np.abs(gt.depth - 0.731).max() < 1e-4
    assert (gt.instance == 0).all() and (gt.semantic == 1).all() and (gt.material == 1).all()
    # the floor faces +z; seen from above that is the camera's -z, pointing back at the camera
    assert np.abs(gt.normal - [0, 0, -1]).max() < 1e-5


def test_tilted_view_of_floor_matches_plane_intersection(backend, catalog):
    cam = camera(eye=(0.3, -0.6, 0.5), target=(0.0, 0.1, 0.0), width=64, height=48, fov=70.0)
    gt = cast(load(analytic_spec([cam]), catalog), cam)
    origin, d = pixel_rays(np.asarray(cam.K), np.asarray(cam.world_to_camera), cam.width, cam.height)
    s = (0.0 - origin[2]) / d[:, 2]           # ray parameter at z = 0 equals planar depth (camera z of d is 1)
    point = origin + s[:, None] * d
    on_floor = (s > 0) & (np.abs(point[:, :2]) <= 5.0).all(axis=1)   # the floor is a 10 m x 10 m rectangle
    expected = np.where(on_floor, s, 0.0).reshape(cam.height, cam.width)
    hit = expected > 0
    assert ((gt.depth > 0) == hit).mean() > 0.999
    assert hit.mean() > 0.9
    assert np.abs(gt.depth[hit] - expected[hit]).max() < 1e-4


def test_sphere_depth_is_analytic(backend, catalog):
    centre, radius = (0.05, -0.02, 0.08), 0.06
    cam = camera(eye=(0.2, -0.3, 0.6), target=centre, width=64, height=64, fov=30.0)
    gt = cast(load(analytic_spec([cam], [sphere(1, centre, radius)]), catalog), cam)
    expected = ray_sphere_z(cam, centre, radius)
    on_sphere = gt.instance == 1
    assert on_sphere.sum() > 300
    agree = on_sphere == (expected > 0)
    assert agree.mean() > 0.995          # only grazing silhouette rays may differ
    both = on_sphere & (expected > 0)
    assert np.abs(gt.depth[both] - expected[both]).max() < 1e-4
    assert (gt.semantic[on_sphere] == 4).all() and (gt.material[on_sphere] == 1).all()


def test_pixel_rays_match_mitsubas_sensor(backend, catalog):
    """Our K / world_to_camera describe exactly the rays Mitsuba's perspective sensor traces (pixel centres)."""
    import mitsuba as mi

    cam = camera(eye=(0.4, 0.2, 0.9), target=(0.0, 0.0, 0.0), width=24, height=16, fov=60.0)
    scene = load(analytic_spec([cam]), catalog).scene
    sensor = scene.sensors()[0]
    origin, d = pixel_rays(np.asarray(cam.K), np.asarray(cam.world_to_camera), cam.width, cam.height)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    v, u = np.mgrid[0:cam.height, 0:cam.width]
    pos = mi.Point2f(mi.Float(((u.ravel() + 0.5) / cam.width).astype(np.float32)),
                     mi.Float(((v.ravel() + 0.5) / cam.height).astype(np.float32)))
    n = u.size
    ray, _ = sensor.sample_ray(mi.Float(np.zeros(n, np.float32)), mi.Float(np.full(n, 0.5, np.float32)), pos,
                               mi.Point2f(mi.Float(np.full(n, 0.5, np.float32)), mi.Float(np.full(n, 0.5, np.float32))))
    mitsuba_d = np.stack([np.array(ray.d[k]) for k in range(3)], -1)
    assert np.abs(mitsuba_d - d).max() < 1e-5


def test_scalar_variant_gives_the_same_ground_truth(backend, catalog, tmp_path):
    """The scalar fallback (no LLVM) builds meshes and casts the same rays: same depth and ids."""
    centre, radius = (0.0, 0.0, 0.05), 0.05
    cam = camera(eye=(0.1, -0.2, 0.5), target=centre, width=20, height=16, fov=40.0)
    spec = analytic_spec([cam], [sphere(3, centre, radius), box(4, (0.08, 0.05, 0.03), (0.04, 0.04, 0.06))])
    (tmp_path / "scene.json").write_text(spec.to_json())
    script = (
        "import sys, numpy as np\n"
        "from datagen.render import backend; backend.activate('scalar_spectral')\n"
        "from datagen.assets import load_catalog; from datagen.spec.models import SceneSpec\n"
        "from datagen.render.load import load; from datagen.render.groundtruth import cast\n"
        f"spec = SceneSpec.from_json(open({str(tmp_path / 'scene.json')!r}).read())\n"
        "gt = cast(load(spec, load_catalog()), spec.cameras[0])\n"
        f"np.savez({str(tmp_path / 'gt.npz')!r}, depth=gt.depth, instance=gt.instance)\n")
    subprocess.run([sys.executable, "-c", script], check=True, cwd=ROOT, capture_output=True)
    scalar = np.load(tmp_path / "gt.npz")
    jit = cast(load(spec, catalog), cam)
    assert {3, 4} <= set(np.unique(jit.instance).tolist())
    assert (scalar["instance"] == jit.instance).all()
    assert np.abs(scalar["depth"] - jit.depth).max() < 1e-5
