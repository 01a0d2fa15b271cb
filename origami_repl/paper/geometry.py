"""Small vector geometry used by the fold engine: tolerances, rotations, planar polygons.

Shapes are stated as numpy shapes; points on the flat sheet are (u, v) pairs, points in space
are columns of a (3, n) position matrix as in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tolerance:
    """One place for the engine's epsilons, relative to the sheet's side length."""

    relative: float = 1e-9

    def length(self, size: float) -> float:
        """Distances below this (in model units) count as zero on a sheet of side `size`."""
        return self.relative * max(size, 1.0) * 10.0


TOL = Tolerance()


def unit(v: np.ndarray) -> np.ndarray:
    """v / |v| for a (3,) vector; the caller has checked |v| is not zero."""
    return v / np.linalg.norm(v)


def viewer_facing(n: np.ndarray) -> np.ndarray:
    """Orient a plane normal toward the viewer (+z), or +y / +x when the plane is edge-on."""
    for k in (2, 1, 0):
        if abs(n[k]) > 1e-9:
            return n if n[k] > 0 else -n
    return n


def rotation_matrices(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: (F, 3, 3) rotations by `angles` (F,) radians about unit `axis` (3,).

    Positive angles turn counter-clockwise seen from the tip of `axis`.
    """
    angles = np.asarray(angles, dtype=float)
    k = np.asarray(axis, dtype=float)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    s = np.sin(angles)[:, None, None]
    c = np.cos(angles)[:, None, None]
    eye = np.eye(3)[None]
    return eye + s * kx[None] + (1.0 - c) * (kx @ kx)[None]


def rotate(points: np.ndarray, origin: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotate (3, k) points by `angle` about the line through `origin` along unit `axis`."""
    r = rotation_matrices(axis, np.array([angle]))[0]
    o = np.asarray(origin, dtype=float)[:, None]
    return r @ (points - o) + o


def polygon_area(uv: np.ndarray) -> float:
    """Signed area of a planar polygon given as (k, 2) vertices (positive if counter-clockwise)."""
    x, y = uv[:, 0], uv[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def newell_normal(xyz: np.ndarray) -> np.ndarray:
    """Area-weighted normal (3,) of a planar polygon given as (3, k) vertices in cycle order."""
    nxt = np.roll(xyz, -1, axis=1)
    return 0.5 * np.cross(xyz.T, nxt.T).sum(axis=0)


def point_in_convex(uv: np.ndarray, point: np.ndarray, eps: float) -> bool:
    """True if `point` (2,) lies in the counter-clockwise convex polygon (k, 2), border included."""
    a = uv
    b = np.roll(uv, -1, axis=0)
    edge = b - a
    rel = point[None, :] - a
    cross = edge[:, 0] * rel[:, 1] - edge[:, 1] * rel[:, 0]
    lengths = np.linalg.norm(edge, axis=1)
    return bool(np.all(cross >= -eps * lengths))


def convex_overlap(p: np.ndarray, q: np.ndarray, eps: float) -> bool:
    """True if two convex polygons (k, 2) share interior area (touching along a border is not).

    Separating-axis test: the polygons are disjoint exactly when some edge normal separates them.
    """
    for poly in (p, q):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        norms = np.linalg.norm(normals, axis=1)
        keep = norms > 0
        normals = normals[keep] / norms[keep, None]
        pp = p @ normals.T
        qq = q @ normals.T
        if np.any((pp.max(axis=0) <= qq.min(axis=0) + eps) | (qq.max(axis=0) <= pp.min(axis=0) + eps)):
            return False
    return True


def line_intersection_2d(p1, p2, p3, p4, eps: float):
    """Intersection (2,) of lines p1p2 and p3p4, or None when they are parallel."""
    d1 = p2 - p1
    d2 = p4 - p3
    den = d1[0] * d2[1] - d1[1] * d2[0]
    scale = np.linalg.norm(d1) * np.linalg.norm(d2)
    if abs(den) <= eps * max(scale, 1.0):
        return None
    t = ((p3[0] - p1[0]) * d2[1] - (p3[1] - p1[1]) * d2[0]) / den
    return p1 + t * d1
