"""Collision models: convex decomposition with CoACD, cached by content hash so re-imports are instant."""
from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path

import numpy as np
import trimesh

from datagen import durable

log = logging.getLogger("datagen.assets")

# CoACD settings per quality; `threshold` is the concavity allowed per hull (lower = more, tighter hulls)
QUALITY = {
    "fast": dict(threshold=0.1, max_convex_hull=8, preprocess_resolution=30, resolution=1000,
                 mcts_iterations=60, mcts_depth=2, mcts_nodes=10),
    "default": dict(threshold=0.05, max_convex_hull=16, preprocess_resolution=40, resolution=2000,
                    mcts_iterations=100, mcts_depth=3, mcts_nodes=20),
    "fine": dict(threshold=0.03, max_convex_hull=32, preprocess_resolution=50, resolution=2000,
                 mcts_iterations=150, mcts_depth=3, mcts_nodes=20),
}
SEED = 0                 # CoACD's own sampler: fixed, so imports are reproducible
MAX_HULL_VERTICES = 64   # asked of CoACD (it applies the cap only when decimating, so its hulls can be larger)
PHYSICS_HULL_VERTICES = 128   # what PyBullet gets: its contact cost grows with hull vertices (see reduced_hull)


def collision_key(vertices: np.ndarray, faces: np.ndarray, method: str, quality: str) -> str:
    import coacd

    h = hashlib.sha256()
    h.update(np.ascontiguousarray(np.round(vertices, 7), dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(faces, dtype=np.int64).tobytes())
    h.update(json.dumps([method, QUALITY.get(quality), SEED, MAX_HULL_VERTICES, getattr(coacd, "__version__", "")]).encode())
    return h.hexdigest()[:24]


def _hull(points: np.ndarray) -> np.ndarray:
    return np.asarray(trimesh.convex.convex_hull(points).vertices, dtype=np.float64)


def reduced_hull(points: np.ndarray, max_vertices: int = PHYSICS_HULL_VERTICES) -> np.ndarray:
    """A convex hull of at most `max_vertices` of `points`, chosen by farthest-point sampling (from the point
    farthest from the centroid). Its vertices are original points, so it lies inside the original hull; on the
    bundled items at 11 cm the original reaches at most 2.0 mm beyond it (spread-direction extremes: 3.6 mm on
    flat pouches).

    Why: stepping a tote of hulls with up to 3632 vertices cost 1.3 ms per PyBullet step (about 1 s of physics per
    scene); capped at 128 vertices it costs 0.3 ms."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) <= max_vertices:
        return points
    chosen = [int(np.argmax(np.linalg.norm(points - points.mean(axis=0), axis=1)))]
    nearest = np.linalg.norm(points - points[chosen[0]], axis=1)   # each point's distance to the chosen set
    for _ in range(max_vertices - 1):
        chosen.append(int(np.argmax(nearest)))
        nearest = np.minimum(nearest, np.linalg.norm(points - points[chosen[-1]], axis=1))
    return _hull(points[np.unique(chosen)])


def convex_hulls(vertices: np.ndarray, faces: np.ndarray, method: str, quality: str, cache_dir: Path | None
                 ) -> list[np.ndarray]:
    """Hull vertex arrays covering the mesh (CoACD results are read from `cache_dir` when already computed).

    method "hull": one convex hull (exact for convex items); "coacd": approximate convex decomposition.
    """
    if method == "hull":
        return [_hull(vertices)]
    if method != "coacd":
        raise ValueError(f"collision method must be 'coacd' or 'hull', got {method!r}")
    if quality not in QUALITY:
        raise ValueError(f"collision quality must be one of {sorted(QUALITY)}, got {quality!r}")
    key = collision_key(vertices, faces, method, quality)
    cached = cache_dir / f"{key}.npz" if cache_dir is not None else None
    if cached is not None and cached.is_file():
        with np.load(cached) as data:
            return [data[k] for k in sorted(data.files, key=lambda s: int(s[4:]))]
    import coacd

    coacd.set_log_level("error")
    q = QUALITY[quality]
    results = coacd.run_coacd(coacd.Mesh(np.asarray(vertices, dtype=np.float64), np.asarray(faces, dtype=np.int64)),
                              threshold=q["threshold"], max_convex_hull=q["max_convex_hull"],
                              preprocess_resolution=q["preprocess_resolution"], resolution=q["resolution"],
                              mcts_iterations=q["mcts_iterations"], mcts_max_depth=q["mcts_depth"],
                              mcts_nodes=q["mcts_nodes"], max_ch_vertex=MAX_HULL_VERTICES, seed=SEED)
    hulls = [_hull(np.asarray(v)) for v, _ in results if len(v) >= 4]
    if not hulls:
        raise RuntimeError("CoACD returned no hulls")
    if cached is not None:
        cache_dir.mkdir(parents=True, exist_ok=True)
        with durable.replacing(cached) as f:   # a temp name of its own: processes importing the same mesh race
            np.savez(f, **{f"hull{k}": h for k, h in enumerate(hulls)})
    return hulls
