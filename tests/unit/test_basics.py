"""Seeding streams, LLVM version parsing, quaternions, image files and sRGB encoding: no Mitsuba."""
import numpy as np
import pytest

from datagen.geometry.transforms import matrix_to_quat, quat_to_matrix, random_quaternion
from datagen.render import backend
from datagen.scene_dir.imageio import read_exr, read_png, to_srgb8, write_depth, write_png
from datagen.spec.seeding import STREAMS, stream


def test_streams_are_reproducible_and_independent():
    a = stream(7, 3, "layout").random(4)
    assert np.array_equal(a, stream(7, 3, "layout").random(4))
    others = [stream(7, 3, s).random(4) for s in STREAMS if s != "layout"]
    others += [stream(7, 4, "layout").random(4), stream(8, 3, "layout").random(4), stream(7, 3, "layout", 1).random(4)]
    assert all(not np.array_equal(a, o) for o in others)
    with pytest.raises(KeyError):
        stream(0, 0, "weather")


@pytest.mark.parametrize("path, version", [
    ("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1", 19), ("/usr/lib/x86_64-linux-gnu/libLLVM-15.so.1", 15),
    ("/usr/lib/llvm-17/lib/libLLVM.so", 17), ("/usr/lib/x86_64-linux-gnu/libLLVM-14.0.6.so.1", 14)])
def test_llvm_version_from_file_name(path, version):
    assert backend.llvm_version(path) == version


def test_quaternion_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(50):
        r = quat_to_matrix(random_quaternion(rng))
        assert np.allclose(quat_to_matrix(matrix_to_quat(r)), r)


def test_files_round_trip_exactly(tmp_path):
    depth = np.random.default_rng(1).uniform(0.1, 3.0, (5, 7)).astype(np.float32)
    write_depth(tmp_path / "d.exr", depth)
    back = read_exr(tmp_path / "d.exr")
    assert list(back) == ["Z"] and back["Z"].dtype == np.float32 and np.array_equal(back["Z"], depth)
    ids = np.arange(35, dtype=np.uint16).reshape(5, 7) * 1000
    write_png(tmp_path / "i.png", ids)
    assert read_png(tmp_path / "i.png").dtype == np.uint16 and np.array_equal(read_png(tmp_path / "i.png"), ids)


def test_srgb_encoding_and_exposure():
    px = to_srgb8(np.array([[[0.0, 0.0031308, 1.0], [0.5, 2.0, -1.0]]], dtype=np.float32), exposure=1.0)
    assert px.tolist() == [[[0, 10, 255], [188, 255, 0]]]
    assert to_srgb8(np.full((1, 1, 3), 0.25, np.float32), exposure=2.0)[0, 0, 0] == 188
