"""MVSNet's view selection from ground truth: score(i, j) = sum over surface points seen by both views of
G(theta), theta the triangulation angle at the point, G a piecewise Gaussian peaked at theta0 (Yao et al.
2018, section 4.1: theta0 = 5 deg, sigma1 = 1, sigma2 = 10). Points come from view i's depth; a point counts
for view j when it projects inside view j and view j's depth there agrees within `rel_tol`."""
from __future__ import annotations

import numpy as np

from datagen.geometry.cameras import backproject, invert_rigid
from datagen.scene_dir.reader import View

THETA0, SIGMA1, SIGMA2 = 5.0, 1.0, 10.0


def covisible(points: np.ndarray, view: View, rel_tol: float = 0.01) -> np.ndarray:
    """Which world points view sees: inside its image and at its depth (nearest pixel) within rel_tol."""
    cam = points @ view.world_to_camera[:3, :3].T + view.world_to_camera[:3, 3]
    z = cam[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.round(view.K[0, 0] * cam[:, 0] / z + view.K[0, 2])
        v = np.round(view.K[1, 1] * cam[:, 1] / z + view.K[1, 2])
    w, h = view.size
    inside = (z > 0) & (u >= 0) & (u < w) & (v >= 0) & (v < h)
    seen = np.zeros(len(points), dtype=bool)
    ui, vi = u[inside].astype(int), v[inside].astype(int)
    d = view.depth[vi, ui]
    seen[inside] = (d > 0) & (np.abs(d - z[inside]) < rel_tol * z[inside])
    return seen


def _weight(theta_deg: np.ndarray) -> np.ndarray:
    sigma = np.where(theta_deg <= THETA0, SIGMA1, SIGMA2)
    return np.exp(-((theta_deg - THETA0) ** 2) / (2 * sigma ** 2))


def pair_scores(views: list[View], max_points: int = 20000) -> np.ndarray:
    """n x n matrix: score of source view j for reference view i (diagonal 0)."""
    centres = [invert_rigid(v.world_to_camera)[:3, 3] for v in views]
    n = len(views)
    scores = np.zeros((n, n))
    for i, ref in enumerate(views):
        points, _, _ = backproject(ref.depth, ref.K, ref.world_to_camera, max_points)
        to_i = centres[i] - points
        for j, src in enumerate(views):
            if i == j:
                continue
            seen = covisible(points, src)
            a, b = to_i[seen], centres[j] - points[seen]
            cos = (a * b).sum(1) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1))
            scores[i, j] = float(_weight(np.degrees(np.arccos(np.clip(cos, -1, 1)))).sum())
    return scores


def pair_txt(scores: np.ndarray) -> str:
    """pair.txt: N, then per reference view its id and `K id score ...` with the best source first."""
    n = len(scores)
    lines = [str(n)]
    for i in range(n):
        sources = sorted((j for j in range(n) if j != i), key=lambda j: (-scores[i, j], j))
        lines.append(str(i))
        lines.append(" ".join([str(len(sources))] + [f"{j} {scores[i, j]:.6g}" for j in sources]))
    return "\n".join(lines) + "\n"
