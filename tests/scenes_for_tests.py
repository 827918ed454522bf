"""Hand-built SceneSpecs with analytically known geometry."""
import numpy as np

from datagen.assets import load_catalog
from datagen.geometry.cameras import intrinsics, look_at
from datagen.geometry.transforms import rigid
from datagen.layouts.scene import sample_scene
from datagen.materials.looks import diffuse
from datagen.spec.models import CameraSpec, ObjectSpec, Primitive, matrix

from helpers import tiny_recipe


def camera(eye, target, width=40, height=30, fov=50.0, name="cam0", up=(0.0, 1.0, 0.0)):
    return CameraSpec(name=name, width=width, height=height, fov_x_deg=fov,
                      K=matrix(intrinsics(width, height, fov)), world_to_camera=matrix(look_at(eye, target, up)))


def analytic_spec(cameras, objects=(), spp=4, light=False):
    base = sample_scene(tiny_recipe(), load_catalog(), 0, 0)
    lights = base.lights if light else base.lights.model_copy(update={"sphere": None})
    # the objects replace the sampled scene's, so its barriers (packaging of its items) go too
    return base.model_copy(update={"objects": tuple(objects), "barriers": (), "cameras": tuple(cameras),
                                   "views": tuple(c.name for c in cameras), "lights": lights,
                                   "render": base.render.model_copy(update={"spp": spp})})


def sphere(instance_id, centre, radius, semantic_id=4, material_class=1):
    return ObjectSpec(instance_id=instance_id, asset_id="sphere", category="ball", semantic_id=semantic_id,
                      material_class=material_class, pose=matrix(rigid(None, centre)),
                      material=diffuse((0.7, 0.2, 0.2)), primitive=Primitive(type="sphere", radius=radius))


def ray_sphere_z(cam: CameraSpec, centre, radius):
    """Planar z of the first hit of each pixel-centre ray with a sphere (0 = miss), in float64."""
    from datagen.geometry.cameras import pixel_rays

    origin, d = pixel_rays(np.asarray(cam.K), np.asarray(cam.world_to_camera), cam.width, cam.height)
    oc = origin - np.asarray(centre)
    a = np.sum(d * d, axis=1)
    b = 2 * d @ oc
    c = oc @ oc - radius**2
    disc = b * b - 4 * a * c
    s = np.where(disc >= 0, (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a), 0.0)
    return np.where((disc >= 0) & (s > 0), s, 0.0).reshape(cam.height, cam.width)   # camera-z of d is 1


def box(instance_id, centre, size, semantic_id=6, material_class=1):
    return ObjectSpec(instance_id=instance_id, asset_id="box", category="box", semantic_id=semantic_id,
                      material_class=material_class, pose=matrix(rigid(None, centre)),
                      material=diffuse((0.2, 0.6, 0.2)), primitive=Primitive(type="box", size=tuple(size)))
