"""Pinhole cameras in the OpenCV convention (x right, y down, z forward) and their Mitsuba equivalents."""
from __future__ import annotations

import math

import numpy as np

FLIP_XY = np.diag([-1.0, -1.0, 1.0, 1.0])   # OpenCV camera frame <-> Mitsuba's (x left, y up, z forward)


def look_at(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """OpenCV world-to-camera 4x4 for a camera at `eye` looking at `target`; `up` picks the roll."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    forward = target - eye
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    if np.linalg.norm(right) < 1e-9:
        raise ValueError("camera up vector is parallel to the viewing direction")
    right /= np.linalg.norm(right)
    down = np.cross(forward, right)
    c2w = np.eye(4)
    c2w[:3, 0], c2w[:3, 1], c2w[:3, 2], c2w[:3, 3] = right, down, forward, eye
    return invert_rigid(c2w)


def stereo_right(world_to_camera_left: np.ndarray, baseline: float) -> np.ndarray:
    """The right camera of a rectified pair: `baseline` along the left camera's +x, same orientation
    (world_to_camera_right = [I | (-b, 0, 0)] . world_to_camera_left, docs/scene-format.md)."""
    shift = np.eye(4)
    shift[0, 3] = -baseline
    return shift @ np.asarray(world_to_camera_left, dtype=np.float64)


def roll(world_to_camera: np.ndarray, degrees: float) -> np.ndarray:
    """The same camera turned by `degrees` about its optical axis."""
    a = math.radians(degrees)
    r = np.eye(4)
    r[:2, :2] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
    return r @ np.asarray(world_to_camera, dtype=np.float64)


def invert_rigid(m: np.ndarray) -> np.ndarray:
    r, t = m[:3, :3], m[:3, 3]
    out = np.eye(4)
    out[:3, :3] = r.T
    out[:3, 3] = -r.T @ t
    return out


def intrinsics(width: int, height: int, fov_x_deg: float) -> np.ndarray:
    """K in pixels with pixel (0,0)'s centre at (0,0): what Mitsuba's perspective camera (fov_axis x) images."""
    fx = width / (2.0 * math.tan(math.radians(fov_x_deg) / 2.0))
    return np.array([[fx, 0.0, width / 2.0 - 0.5], [0.0, fx, height / 2.0 - 0.5], [0.0, 0.0, 1.0]])


def mitsuba_to_world(world_to_camera: np.ndarray) -> np.ndarray:
    """Mitsuba sensor to_world from an OpenCV world-to-camera matrix."""
    return invert_rigid(np.asarray(world_to_camera, dtype=np.float64)) @ FLIP_XY


def pixel_rays(K: np.ndarray, world_to_camera: np.ndarray, width: int, height: int):
    """Origin (3,) and unnormalised world directions (H*W, 3) through every pixel centre, with camera z = 1."""
    v, u = np.mgrid[0:height, 0:width].astype(np.float64)
    cam = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], -1).reshape(-1, 3)
    c2w = invert_rigid(np.asarray(world_to_camera, dtype=np.float64))
    return c2w[:3, 3].copy(), cam @ c2w[:3, :3].T


def backproject(depth: np.ndarray, K: np.ndarray, world_to_camera: np.ndarray, max_points: int | None = None):
    """World points (N, 3) of a depth map's valid pixels and their rows and columns; with max_points, every
    k-th valid pixel so that at most about that many remain."""
    v, u = np.nonzero(depth > 0)
    if max_points is not None:
        step = max(1, len(u) // max_points)
        v, u = v[::step], u[::step]
    z = depth[v, u].astype(np.float64)
    cam = np.stack([(u - K[0, 2]) / K[0, 0] * z, (v - K[1, 2]) / K[1, 1] * z, z], axis=1)
    c2w = invert_rigid(np.asarray(world_to_camera, dtype=np.float64))
    return cam @ c2w[:3, :3].T + c2w[:3, 3], v, u


def sample_depth(depth: np.ndarray, x: np.ndarray, y: np.ndarray, smooth_rel: float = 0.02):
    """Depth at continuous pixel coordinates (x columns, y rows; pixel centres at integers): bilinear in 1/z
    between the four pixels around each point, which is exact on planes. Returns (z, smooth): smooth is False
    where the four are not all valid or differ by more than smooth_rel (an edge: never mix two surfaces)."""
    h, w = depth.shape
    x0 = np.clip(np.floor(x).astype(int), 0, w - 2)
    y0 = np.clip(np.floor(y).astype(int), 0, h - 2)
    fx, fy = np.clip(x - x0, 0, 1), np.clip(y - y0, 0, 1)
    c = np.stack([depth[y0, x0], depth[y0, x0 + 1], depth[y0 + 1, x0], depth[y0 + 1, x0 + 1]]).astype(np.float64)
    smooth = (c > 0).all(0) & (c.max(0) - c.min(0) < smooth_rel * c.max(0))
    inv = 1 / np.where(c > 0, c, 1.0)
    blended = (1 - fx) * (1 - fy) * inv[0] + fx * (1 - fy) * inv[1] + (1 - fx) * fy * inv[2] + fx * fy * inv[3]
    return 1 / blended, smooth
