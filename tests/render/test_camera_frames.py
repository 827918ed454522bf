"""Small pure pieces: seeding, backend choice, cameras, mesh cleaning, writers."""
import numpy as np
import pytest

from datagen.geometry.cameras import intrinsics, invert_rigid, look_at, mitsuba_to_world
from datagen.render import backend


def test_unknown_variant_is_a_clear_error():
    with pytest.raises(ValueError, match="not built into this Mitsuba"):
        backend.choose("no_such_variant")


def test_look_at_is_opencv_and_matches_mitsuba_frame():
    w2c = look_at((0.0, 0.0, 1.0), (0.0, 0.0, 0.0))
    assert np.allclose(w2c[:3, :3] @ [0, 0, -1], [0, 0, 1])         # looking down: world -z is camera forward
    assert np.isclose(np.linalg.det(w2c[:3, :3]), 1.0)
    to_world = mitsuba_to_world(w2c)
    assert np.allclose(np.diag([-1, -1, 1, 1]) @ invert_rigid(to_world), w2c)   # docs/scene-format.md relation
    K = intrinsics(640, 480, 90.0)
    assert np.isclose(K[0, 0], 320.0) and K[0, 2] == 319.5 and K[1, 2] == 239.5


