"""Per-scene random streams: scene i gets SeedSequence(dataset_seed, spawn_key=(i,)) and fixed named children.

Retries use a derived sub-seed: attempt a > 0 appends a to every stream's spawn key, so attempt 0 is exactly
the docs/scene-format.md stream and every attempt is reproducible on its own.
"""
from __future__ import annotations

import numpy as np

# appended only: a stream's index is in its spawn key, so a new name leaves every earlier stream as it was
STREAMS = ("layout", "physics", "materials", "lighting", "cameras", "render", "camera_noise", "augment", "floor")


def scene_sequence(dataset_seed: int, scene_index: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(dataset_seed, spawn_key=(scene_index,))


def stream(dataset_seed: int, scene_index: int, name: str, attempt: int = 0) -> np.random.Generator:
    """The named generator of one scene attempt; independent of every other scene and stream."""
    if name not in STREAMS:
        raise KeyError(f"unknown random stream {name!r}; streams are {STREAMS}")
    key = (scene_index, STREAMS.index(name)) + ((attempt,) if attempt else ())
    return np.random.default_rng(np.random.SeedSequence(dataset_seed, spawn_key=key))


def render_seed(dataset_seed: int, scene_index: int, attempt: int = 0) -> int:
    """Mitsuba sampler seed (uint32) shared by every render of one scene, barriers or not."""
    return int(stream(dataset_seed, scene_index, "render", attempt).integers(0, 2**31 - 1))


def sensor_seed(dataset_seed: int, scene_index: int, attempt: int = 0) -> int:
    """Seed of the simulated depth sensor (dot pattern, noise): the render stream's second draw."""
    return int(stream(dataset_seed, scene_index, "render", attempt).integers(0, 2**31 - 1, size=2)[1])
