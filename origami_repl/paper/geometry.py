"""Small vector geometry used by the fold engine: tolerances, rotations, planar polygons.

Shapes are stated as numpy shapes; points on the flat sheet are (u, v) pairs, points in space
are columns of a (3, n) position matrix as in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import overlap_jit, vec
from .tolerances import EPS_RELATIVE, EPS_SCALE, FACING, UNSURE_MARGIN


@dataclass(frozen=True)
class Tolerance:
    """One place for the engine's epsilons, relative to the sheet's side length."""

    relative: float = EPS_RELATIVE

    def length(self, size: float) -> float:
        """Distances below this (in model units) count as zero on a sheet of side `size`."""
        return self.relative * max(size, 1.0) * EPS_SCALE


TOL = Tolerance()


def unit(v: np.ndarray) -> np.ndarray:
    """v / |v| for a (3,) vector; the caller has checked |v| is not zero."""
    return v / vec.norm(v)


def viewer_facing(n: np.ndarray) -> np.ndarray:
    """Orient a plane normal toward the viewer (+z), or +y / +x when the plane is edge-on."""
    for k in (2, 1, 0):
        if abs(n[k]) > FACING:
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
    return eye + s * kx[None] + (1.0 - c) * vec.matmul(kx, kx)[None]


def rotate(points: np.ndarray, origin: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotate (3, k) points by `angle` about the line through `origin` along unit `axis`."""
    r = rotation_matrices(axis, np.array([angle]))[0]
    o = np.asarray(origin, dtype=float)[:, None]
    return vec.matmul(r, points - o) + o


def polygon_area(uv: np.ndarray) -> float:
    """Signed area of a planar polygon given as (k, 2) vertices (positive if counter-clockwise)."""
    x, y = uv[:, 0], uv[:, 1]
    return 0.5 * float(vec.dot(x, np.roll(y, -1)) - vec.dot(y, np.roll(x, -1)))


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """np.cross of two (3,) vectors, bit for bit (the same products and differences, as numpy's
    cross takes them), without its overhead of axis handling."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def orthonormal_frame(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The right-handed orthonormal frame (3, 3), columns c, then t made square to c, then their
    cross product: the rotation taking one frame to another is frame_b @ frame_a.T."""
    e2 = unit(t - vec.dot(t, c) * c)
    return np.array([c, e2, cross3(c, e2)]).T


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
    lengths = vec.norm(edge)
    return bool(np.all(cross >= -eps * lengths))


def convex_overlap(p: np.ndarray, q: np.ndarray, eps: float) -> bool:
    """True if two convex polygons (k, 2) share interior area (touching along a border is not).

    Separating-axis test: the polygons are disjoint exactly when some edge normal separates them.
    """
    for poly in (p, q):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        norms = vec.norm(normals)
        keep = norms > 0
        normals = normals[keep] / norms[keep, None]
        pp = vec.dot(p[:, None, :], normals[None])  # (k, normals)
        qq = vec.dot(q[:, None, :], normals[None])
        if np.any((pp.max(axis=0) <= qq.min(axis=0) + eps) | (qq.max(axis=0) <= pp.min(axis=0) + eps)):
            return False
    return True


def overlapping_polygons(polys: list[np.ndarray], eps: float, wanted: np.ndarray | None = None) -> list[tuple[int, int]]:
    """Index pairs (i, j), i < j, in row order, of the convex polygons (k, 2) that share interior
    area: the pairs for which convex_overlap(polys[i], polys[j], eps) is true, all tested at once.
    With `wanted` (bool (n, n)) only the pairs it marks (either way round) are tested: the same
    answer for each of them, none for the rest.

    A pair whose bounding boxes overlap by at most eps / 2 along x or y is dropped first: the
    overlap of two convex polygons along their least-overlapping edge normal (what the
    separating-axis test compares with eps) is never more than along any other direction, so
    convex_overlap rejects every such pair too, with eps / 2 to spare for rounding. The rest
    take the separating-axis test of convex_overlap on padded arrays (a polygon's last vertex
    repeated: its extra edges have zero length and are skipped as there), every projection
    computed as x * nx + y * ny; the few pairs with a projection within rounding of its
    threshold are decided by convex_overlap.
    """
    n = len(polys)
    if n < 2:
        return []
    k = max(len(p) for p in polys)
    verts = np.empty((n, k, 2))
    for i, p in enumerate(polys):
        verts[i, : len(p)] = p
        verts[i, len(p) :] = p[-1]
    kernel = overlap_jit.compiled()
    if kernel is not None:  # the same tests pair by pair, compiled (bit for bit these numbers)
        margin = UNSURE_MARGIN * max(1.0, float(np.abs(verts).max()))
        cap = n * (n - 1) // 2
        ii, jj = np.empty(cap, dtype=np.int64), np.empty(cap, dtype=np.int64)
        unsure = np.empty(cap, dtype=np.bool_)
        use = wanted is not None
        m = kernel(verts, float(eps), margin, wanted if use else np.zeros((1, 1), dtype=np.bool_), use, ii, jj, unsure)
        out = []
        for i, j, u in zip(ii[:m].tolist(), jj[:m].tolist(), unsure[:m].tolist()):
            if not u or convex_overlap(polys[i], polys[j], eps):
                out.append((i, j))
        return out
    return _overlapping_numpy(polys, verts, eps, wanted)


def _overlapping_numpy(polys, verts, eps, wanted) -> list[tuple[int, int]]:
    """overlapping_polygons on (pairs, k, k) arrays, verts (n, k, 2) the padded polygons."""
    lo, hi = verts.min(axis=1), verts.max(axis=1)
    boxes = np.all((lo[:, None] < hi[None] - 0.5 * eps) & (lo[None] < hi[:, None] - 0.5 * eps), axis=2)
    if wanted is not None:
        boxes &= wanted | wanted.T
    ii, jj = np.nonzero(np.triu(boxes, 1))
    if len(ii) == 0:
        return []
    edges = np.roll(verts, -1, axis=1) - verts
    normals = np.stack([-edges[..., 1], edges[..., 0]], axis=2)
    norms = np.sqrt(normals[..., 0] * normals[..., 0] + normals[..., 1] * normals[..., 1])
    valid = norms > 0
    normals = normals / np.where(valid, norms, 1.0)[..., None]

    def extent(v, nrm):  # min and max over v's vertices of their projections on each normal
        proj = v[:, :, None, 0] * nrm[:, None, :, 0] + v[:, :, None, 1] * nrm[:, None, :, 1]
        return proj.min(axis=1), proj.max(axis=1)

    own_min, own_max = extent(verts, normals)  # each polygon on its own normals
    # convex_overlap projects by vec.dot (the same x nx + y ny); a comparison this close to its
    # threshold is left to convex_overlap itself, all the same.
    margin = UNSURE_MARGIN * max(1.0, float(np.abs(verts).max()))
    apart = np.zeros(len(ii), dtype=bool)
    unsure = np.zeros(len(ii), dtype=bool)
    for a, b in ((ii, jj), (jj, ii)):  # the normals of polygon a, then of polygon b
        bmin, bmax = extent(verts[b], normals[a])
        gap1, gap2 = own_max[a] - (bmin + eps), bmax - (own_min[a] + eps)
        apart |= np.any(((gap1 <= 0) | (gap2 <= 0)) & valid[a], axis=1)
        unsure |= np.any(((np.abs(gap1) <= margin) | (np.abs(gap2) <= margin)) & valid[a], axis=1)
    keep = ~apart
    for m in np.flatnonzero(unsure):
        keep[m] = convex_overlap(polys[ii[m]], polys[jj[m]], eps)
    return list(zip(ii[keep].tolist(), jj[keep].tolist()))


def line_intersection_2d(p1, p2, p3, p4, eps: float):
    """Intersection (2,) of lines p1p2 and p3p4, or None when they are parallel."""
    d1 = p2 - p1
    d2 = p4 - p3
    den = d1[0] * d2[1] - d1[1] * d2[0]
    scale = vec.norm(d1) * vec.norm(d2)
    if abs(den) <= eps * max(scale, 1.0):
        return None
    t = ((p3[0] - p1[0]) * d2[1] - (p3[1] - p1[1]) * d2[0]) / den
    return p1 + t * d1
