"""Re-casting a written scene: rebuild it from its scene.json and cast chosen pixels again, for `datagen verify`'s
re-cast check. checks/ may not import the renderer, so the command line hands verify this as a plain callable."""
from __future__ import annotations

from typing import Callable

import numpy as np

from datagen.assets import Catalog
from datagen.render.groundtruth import cast_pixels
from datagen.render.load import load
from datagen.spec.models import SceneSpec

# view index, rows, columns -> {"depth", "instance", "semantic", "material"} of those pixels (flat)
ViewCaster = Callable[[int, np.ndarray, np.ndarray], dict]


def scene_recaster(catalog: Catalog) -> Callable[[SceneSpec], ViewCaster]:
    """spec -> a caster of that scene's views. The spec is loaded into Mitsuba once per scene (the variant must be
    active); each call casts only the pixels asked for."""
    def rebuild(spec: SceneSpec) -> ViewCaster:
        loaded = load(spec, catalog)

        def view_caster(view_index: int, rows: np.ndarray, cols: np.ndarray) -> dict:
            return cast_pixels(loaded, spec.cameras[view_index], rows, cols)

        return view_caster

    return rebuild
