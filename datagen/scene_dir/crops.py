"""A scene's views cut to a container's window (the crops/ folder of a scene directory): every array, and K with its
principal point moved."""
from __future__ import annotations

from dataclasses import fields, replace

import numpy as np

from datagen.spec.models import CameraSpec
from datagen.spec.sample import ViewSample


def crop_camera(camera: CameraSpec, box: tuple[int, int, int, int]) -> CameraSpec:
    """The same camera imaging only the window: K's principal point moves by the window's top-left corner."""
    x0, y0, x1, y1 = box
    K = np.asarray(camera.K, dtype=np.float64).copy()
    K[0, 2] -= x0
    K[1, 2] -= y0
    return camera.model_copy(update={"K": tuple(tuple(float(v) for v in row) for row in K),
                                     "width": x1 - x0, "height": y1 - y0})


def crop_view(view: ViewSample, box: tuple[int, int, int, int]) -> ViewSample:
    """Every image of a view cut to the window (sensor-like depth is left out of crops)."""
    x0, y0, x1, y1 = box
    cut = (lambda a: None if a is None else a[y0:y1, x0:x1].copy())
    gt = replace(view.gt, **{f.name: cut(getattr(view.gt, f.name)) for f in fields(view.gt)})
    return ViewSample(crop_camera(view.camera, box), cut(view.rgb), gt, None, cut(view.rgb_nobarrier),
                      cut(view.rgb_nopackaging))
