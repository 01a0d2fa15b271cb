"""Which convex polygons of a plane share interior area: geometry.overlapping_polygons' batched
separating-axis test compiled (numba), pair by pair instead of on (pairs, k, k) arrays.

A crane replay asks it about 3,000 times a second's worth of pairs (a plane of the folded model
holds up to ~100 faces); the numpy version builds arrays of every candidate pair's projections,
which was 40% of order_from_approach there. The kernel takes the same steps on the same
operands in the same order - the bounding boxes with eps / 2 to spare, each edge normal as
(-dy, dx) over sqrt(dx dx + dy dy), every projection x nx + y ny, the gaps own_max - (min + eps)
and max - (own_min + eps), the margin that sends a pair to convex_overlap - with no fused
multiply-adds (numba does not contract without fastmath), so every comparison and every pair
is the numpy version's (tests/paper/test_overlap_batch.py checks the two against each other).

numba is imported on the first call, not with the package; without numba, or with
ORIGAMI_NO_JIT set, compiled() is None and overlapping_polygons stays with numpy.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

import numpy as np

from .lazy_jit import lazy_kernel

compiled = lazy_kernel(
    lambda njit: njit(cache=True, nogil=True, error_model="numpy")(candidate_pairs),
    "The compiled candidate_pairs, or None (numba missing, or ORIGAMI_NO_JIT set).",
)


def candidate_pairs(verts, eps, margin, wanted, use_wanted, out_i, out_j, out_unsure):
    """The pairs i < j (row order) of the padded polygons verts (n, k, 2) (each one's last vertex
    repeated) that the separating-axis test does not set apart, into out_i, out_j (and out_unsure:
    a projection within `margin` of its threshold, for convex_overlap to decide); their count.
    With use_wanted, only pairs marked in wanted (n, n) either way round are tested."""
    n, k = verts.shape[0], verts.shape[1]
    lo = np.empty((n, 2))
    hi = np.empty((n, 2))
    nrm = np.empty((n, k, 2))
    valid = np.empty((n, k), dtype=np.bool_)
    own_min = np.empty((n, k))
    own_max = np.empty((n, k))
    for i in range(n):
        for c in range(2):
            a = verts[i, 0, c]
            b = a
            for m in range(1, k):
                x = verts[i, m, c]
                if x < a:
                    a = x
                if x > b:
                    b = x
            lo[i, c], hi[i, c] = a, b
        for m in range(k):
            nx_ = m + 1 if m + 1 < k else 0
            ex = verts[i, nx_, 0] - verts[i, m, 0]
            ey = verts[i, nx_, 1] - verts[i, m, 1]
            px, py = -ey, ex
            norm = np.sqrt(px * px + py * py)
            valid[i, m] = norm > 0
            d = norm if norm > 0 else 1.0
            nrm[i, m, 0], nrm[i, m, 1] = px / d, py / d
        for m in range(k):
            a = np.inf
            b = -np.inf
            for v in range(k):
                p = verts[i, v, 0] * nrm[i, m, 0] + verts[i, v, 1] * nrm[i, m, 1]
                if p < a:
                    a = p
                if p > b:
                    b = p
            own_min[i, m], own_max[i, m] = a, b
    half = 0.5 * eps
    count = 0
    for i in range(n):
        for j in range(i + 1, n):
            if use_wanted and not (wanted[i, j] or wanted[j, i]):
                continue
            if not (lo[i, 0] < hi[j, 0] - half and lo[j, 0] < hi[i, 0] - half
                    and lo[i, 1] < hi[j, 1] - half and lo[j, 1] < hi[i, 1] - half):
                continue
            apart = False
            unsure = False
            for side in range(2):
                a, b = (i, j) if side == 0 else (j, i)  # a's normals, b's vertices
                for m in range(k):
                    if not valid[a, m]:
                        continue
                    bmin = np.inf
                    bmax = -np.inf
                    for v in range(k):
                        p = verts[b, v, 0] * nrm[a, m, 0] + verts[b, v, 1] * nrm[a, m, 1]
                        if p < bmin:
                            bmin = p
                        if p > bmax:
                            bmax = p
                    gap1 = own_max[a, m] - (bmin + eps)
                    gap2 = bmax - (own_min[a, m] + eps)
                    if gap1 <= 0 or gap2 <= 0:
                        apart = True
                    if abs(gap1) <= margin or abs(gap2) <= margin:
                        unsure = True
            if apart and not unsure:
                continue
            out_i[count], out_j[count], out_unsure[count] = i, j, unsure
            count += 1
    return count
