"""A scene dict is loaded twice (the scene, then the paired scene without its barriers, load.py): a procedural
texture on a plain shape (the concrete floor, a rectangle) must render the same both times. Mitsuba converts an
mi.Bitmap in place when it loads it, so before objects.py loaded bitmap textures once, the second load rendered
a grey floor blue."""
import numpy as np


def test_a_textured_floor_renders_the_same_in_both_loads(backend):
    import mitsuba as mi

    from datagen.materials.floor_textures import concrete_material
    from datagen.render.materials import texture_dict
    from datagen.render.objects import to_objects

    floor = concrete_material((0.3, 0.3, 0.3), np.random.default_rng(0), half_extent=5.0)
    scene = {"type": "scene", "integrator": {"type": "path"}, "environment": {"type": "constant"},
             "sensor": {"type": "perspective", "to_world": [["look_at", [0, 0, 2], [0, 0, 0], [0, 1, 0]]],
                        "film": {"type": "hdrfilm", "width": 24, "height": 24, "rfilter": {"type": "box"}},
                        "sampler": {"type": "independent", "sample_count": 8}},
             "floor": {"type": "rectangle", "bsdf": {"type": "diffuse", "reflectance": texture_dict(floor.texture)}}}
    shared = to_objects(scene)
    first, second = (np.array(mi.render(mi.load_dict(shared), seed=1)) for _ in range(2))
    assert np.allclose(first.mean(axis=(0, 1)), 0.3, rtol=0.1)        # a grey floor under white light
    assert np.array_equal(first, second)
