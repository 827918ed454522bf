"""Container-level crops (the unit shelf models train on): where each compartment appears in the left view, and
every per-view output cut to that window with its own K (principal point shifted by the window's corner)."""
from __future__ import annotations

import numpy as np

from datagen.spec.models import BarrierSpec, CameraSpec, ContainerSpec, CropSpec, ObjectSpec


def opening_corners(container: ContainerSpec) -> np.ndarray:
    """The four world corners of a compartment's front opening (the plane y = lo[1])."""
    (x0, y, z0), (x1, _, z1) = container.lo, container.hi
    return np.array([[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]], dtype=np.float64)


def project(camera: CameraSpec, points: np.ndarray) -> np.ndarray | None:
    """Pixel coordinates (N, 2) of world points, or None when any lies behind the camera."""
    w2c = np.asarray(camera.world_to_camera)
    cam = points @ w2c[:3, :3].T + w2c[:3, 3]
    if (cam[:, 2] <= 0).any():
        return None
    uv = cam @ np.asarray(camera.K).T
    return uv[:, :2] / uv[:, 2:3]


def crop_box(camera: CameraSpec, container: ContainerSpec, margin: float, min_size: int, min_visible: float):
    """(x0, y0, x1, y1), end exclusive, of a compartment's opening in the image grown by `margin` (a share of its
    size) and clipped to the image; None when less than `min_visible` of it is in the image or it would be
    smaller than min_size pixels on a side."""
    uv = project(camera, opening_corners(container))
    if uv is None:
        return None
    lo, hi = uv.min(axis=0), uv.max(axis=0)
    grow = margin * (hi - lo)
    lo, hi = np.floor(lo - grow), np.ceil(hi + grow) + 1
    full = float(np.prod(hi - lo))
    clipped_lo = np.maximum(lo, 0)
    clipped_hi = np.minimum(hi, [camera.width, camera.height])
    size = clipped_hi - clipped_lo
    if (size < min_size).any() or float(np.prod(size)) < min_visible * full:
        return None
    return tuple(int(v) for v in (*clipped_lo, *clipped_hi))


def shelf_crops(camera: CameraSpec, containers: tuple[ContainerSpec, ...], objects: tuple[ObjectSpec, ...],
                barriers: tuple[BarrierSpec, ...], margin: float, min_size: int, min_visible: float) -> tuple[CropSpec, ...]:
    crops = []
    for c in containers:
        box = crop_box(camera, c, margin, min_size, min_visible)
        if box is None:
            continue
        items = tuple(o.instance_id for o in objects if o.container_id == c.container_id)
        bands = sum(b.container_id == c.container_id for b in barriers)
        crops.append(CropSpec(container_id=c.container_id, view=camera.name, box=box, band_count=bands,
                              items=items, occupancy=c.occupancy))
    return tuple(crops)


