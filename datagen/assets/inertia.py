"""Mass, centre of mass and principal inertia of an item from its collision hulls and a density per category."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

# kg/m^3 of the item's closed volume (a carton is mostly air, a can mostly soup); unknown categories: DEFAULT
DENSITY_BY_CATEGORY = {
    "box": 200.0, "carton": 200.0, "bottle": 600.0, "can": 900.0, "fruit": 900.0, "tool": 1200.0, "cup": 300.0,
    "mug": 800.0, "pitcher_jug": 300.0, "soft": 60.0, "soft_deformable": 150.0, "pouch": 400.0, "blister": 250.0,
    "tube": 700.0, "toy": 300.0, "figurine": 500.0, "ball": 150.0, "blob": 500.0,
}
DEFAULT_DENSITY = 500.0
MIN_MASS = 0.005   # kg: PyBullet treats mass 0 as static


@dataclass(frozen=True)
class MassProperties:
    mass: float                  # kg
    volume: float                # m^3 used for the mass
    com: np.ndarray              # (3,) in asset coordinates
    inertia: np.ndarray          # (3,) principal moments, kg m^2
    axes: np.ndarray             # (3, 3) columns = principal axes in asset coordinates (right-handed)


def density_for(category: str) -> float:
    return DENSITY_BY_CATEGORY.get(category, DEFAULT_DENSITY)


def mass_properties(hulls: list[np.ndarray], density: float) -> MassProperties:
    """Union of the hulls treated as solid (overlaps counted twice: CoACD hulls barely overlap)."""
    volume, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
    for pts in hulls:
        hull = trimesh.convex.convex_hull(pts)
        v = float(hull.volume)
        if v <= 0:
            continue
        c = np.asarray(hull.center_mass)
        volume += v
        first += v * c
        # inertia about the origin per unit density: I_com + v (|c|^2 E - c c^T)
        second += hull.moment_inertia / max(hull.density, 1e-30) + v * (c @ c * np.eye(3) - np.outer(c, c))
    if volume <= 0:
        pts = np.vstack(hulls)
        return MassProperties(MIN_MASS, 0.0, pts.mean(axis=0), np.full(3, 1e-6), np.eye(3))
    com = first / volume
    about_com = second - volume * (com @ com * np.eye(3) - np.outer(com, com))
    moments, axes = np.linalg.eigh(density * about_com)
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1
    mass = max(density * volume, MIN_MASS)
    # moments follow the mass when MIN_MASS lifts it above density x volume
    moments = np.maximum(moments * mass / max(density * volume, 1e-30), 1e-9)
    return MassProperties(mass, volume, com, moments, axes)
