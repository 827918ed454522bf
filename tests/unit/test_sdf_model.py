"""SDF model reader: the real Kiva pod (boxes, Y-up mesh, empty cells) and tiny hand-written files for the rules."""
from pathlib import Path

import numpy as np
import pytest

from datagen.geometry.sdf import Cell, read_sdf, shelf_cells
from datagen.recipe.resources import resolve

KIVA = resolve("pybullet_data:kiva_shelf/model.sdf")    # the pybullet wheel's own copy of the Kiva pod


def _bounds(boxes):
    centre = np.array([b.centre for b in boxes])
    half = np.array([b.half for b in boxes])
    return centre - half, centre + half


def _overlap(alo, ahi, blo, bhi) -> bool:
    return bool((np.minimum(ahi, bhi) - np.maximum(alo, blo) > 0).all())


def test_kiva_boxes_axis_aligned():
    model = read_sdf(KIVA)
    assert len(model.boxes) == 21
    assert all(min(b.half) > 0 for b in model.boxes)
    assert model.color == pytest.approx((0.9, 0.8, 0.5))
    # the quarter turns are exact: half extents are the file's sizes / 2, permuted
    halves = {tuple(round(h, 12) for h in b.half) for b in model.boxes}
    assert halves >= {(0.4375, 0.015, 0.877), (0.015, 0.4375, 0.877)}


def test_kiva_mesh_matches_boxes():
    """The visual STL is Y-up and turned by its <pose>; after that it must fill the same space as the boxes."""
    model = read_sdf(KIVA)
    (part,) = model.parts
    lo, hi = _bounds(model.boxes)
    assert np.abs(part.vertices.min(axis=0) - lo.min(axis=0)).max() < 0.05
    assert np.abs(part.vertices.max(axis=0) - hi.max(axis=0)).max() < 0.05
    assert np.isfinite(part.normals).all()
    assert np.allclose(np.linalg.norm(part.normals, axis=1), 1.0)
    assert part.faces.max() < len(part.vertices)


@pytest.mark.parametrize("face", ["-y", "+y"])
def test_kiva_cells_empty_and_disjoint(face):
    model = read_sdf(KIVA)
    cells = shelf_cells(model, face, min_size=0.05)
    assert cells
    blo, bhi = _bounds(model.boxes)
    for i, cell in enumerate(cells):
        lo, hi = np.array(cell.lo), np.array(cell.hi)
        assert (hi - lo >= 0.05).all()
        assert (lo[1] < 0) if face == "-y" else (hi[1] > 0)   # on this face's half of the pod
        for b_lo, b_hi in zip(blo, bhi):
            assert not _overlap(lo + 1e-3, hi - 1e-3, b_lo, b_hi), f"a box reaches into cell {i}"
        for other in cells[i + 1:]:
            assert not _overlap(lo, hi, np.array(other.lo), np.array(other.hi))
    order = [(round(c.lo[2], 3), c.lo[0]) for c in cells]
    assert order == sorted(order)                       # rows from the bottom, then x
    assert len(cells) == 14                             # 2 cells under the lowest divider row, then 4 rows of 3


def _sdf(tmp_path: Path, collision: str) -> Path:
    path = tmp_path / "model.sdf"
    path.write_text(f"""<?xml version="1.0"?>
<sdf version="1.4"><model name="tiny"><pose>5 5 5 0 0 0</pose><link name="l">
  <collision name="c">{collision}<geometry><box><size>0.1 0.2 0.3</size></box></geometry></collision>
</link></model></sdf>""")
    return path


def test_quarter_turn_box_is_exact(tmp_path):
    model = read_sdf(_sdf(tmp_path, "<pose>1 2 3 1.5707 0 0</pose>"))
    (box,) = model.boxes
    assert box.centre == (1.0, 2.0, 3.0)            # <model><pose> is left to the caller
    assert box.half == (0.05, 0.15, 0.1)            # y and z swapped exactly, not 1.5707's near-miss
    assert model.parts == () and model.color == (0.7, 0.7, 0.7)


def test_tilted_box_rejected(tmp_path):
    with pytest.raises(ValueError, match="'c'"):
        read_sdf(_sdf(tmp_path, "<pose>0 0 0 0.3 0 0</pose>"))


def test_bad_xml_names_file(tmp_path):
    path = tmp_path / "broken.sdf"
    path.write_text("<sdf><model name='x'><link></sdf>")
    with pytest.raises(ValueError, match="broken.sdf"):
        read_sdf(path)


def test_cells_between_boards_and_walls(tmp_path):
    """Two boards, two walls and a divider: two cells, each the inner space between them."""
    def box(name, xyz, size):
        return (f"<collision name='{name}'><pose>{xyz} 0 0 0</pose>"
                f"<geometry><box><size>{size}</size></box></geometry></collision>")
    path = tmp_path / "shelf.sdf"
    path.write_text("<sdf version='1.4'><model name='s'><link name='l'>"
                    + box("floor", "0 0 0", "1 0.4 0.02") + box("top", "0 0 0.5", "1 0.4 0.02")
                    + box("wl", "-0.49 0 0.25", "0.02 0.4 0.52") + box("wr", "0.49 0 0.25", "0.02 0.4 0.52")
                    + box("mid", "0 0 0.25", "0.01 0.4 0.48") + "</link></model></sdf>")
    cells = shelf_cells(read_sdf(path))
    assert len(cells) == 2 and all(isinstance(c, Cell) for c in cells)
    assert np.allclose([cells[0].lo, cells[0].hi], [(-0.48, -0.2, 0.01), (-0.005, 0.2, 0.49)])
    assert np.allclose([cells[1].lo, cells[1].hi], [(0.005, -0.2, 0.01), (0.48, 0.2, 0.49)])
