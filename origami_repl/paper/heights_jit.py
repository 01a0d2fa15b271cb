"""The heights order_from_approach compares, compiled (numba): for each pair of faces sharing a
region of a plane, the height along the plane's normal, in the frame just before the end, of
each face's paper point at the region's centre.

Each face's point comes from affine weights in its first best-spread triangle (chosen as
layers._affine_frame chooses it, with the same arithmetic), solved by Gaussian elimination with
partial pivoting in vec.solve's order, and placed in the approach frame with vec's scalar twin
dot3 in vec.matvec's and vec.dot's order: the heights are layers._heights' bit for bit, on every
CPU (order_from_approach still asks layers._height itself for every pair whose two heights are
within 1e-10 of the sheet of its threshold; tests/paper/test_order_heights.py compares the
layers both ways on every call of every shipped session).

numba is imported on the first call, not with the package; without numba, or with
ORIGAMI_NO_JIT set, compiled() is None and order_from_approach uses layers._heights.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

import numpy as np

from . import vec
from .lazy_jit import jit_with_twins, lazy_kernel

compiled = lazy_kernel(
    lambda njit: jit_with_twins(njit, globals(), pair_heights),
    "The compiled pair_heights, or None (numba missing, or ORIGAMI_NO_JIT set).",
)

dot3 = vec.dot3  # rebound to its compiled twin before the kernel is compiled


def pair_heights(verts, counts, ids, fi, gi, centres, approach, gn, hf, hg):
    """hf[m], hg[m]: the heights of faces fi[m] and gi[m] (rows of verts (n, k, 2), the plane's
    polygons with counts[i] corners, ids (n, k) their vertex ids) at centres[m] (2,)."""
    n = verts.shape[0]
    tri = np.empty((n, 3), dtype=np.int64)
    for i in range(n):  # layers._affine_frame's triangle: the first of largest spread from corner 0
        best = -1.0
        t1, t2 = 1, 2
        x0, y0 = verts[i, 0, 0], verts[i, 0, 1]
        c = counts[i]
        for j in range(1, c - 1):
            for k in range(j + 1, c):
                x1, y1 = verts[i, j, 0] - x0, verts[i, j, 1] - y0
                x2, y2 = verts[i, k, 0] - x0, verts[i, k, 1] - y0
                a = abs(x1 * y2 - y1 * x2)
                if a > best:
                    best, t1, t2 = a, j, k
        tri[i, 0], tri[i, 1], tri[i, 2] = 0, t1, t2
    m = np.empty((3, 3))
    w = np.empty(3)
    for p in range(len(fi)):
        for side in range(2):
            f = fi[p] if side == 0 else gi[p]
            for c in range(3):
                m[0, c] = verts[f, tri[f, c], 0]
                m[1, c] = verts[f, tri[f, c], 1]
                m[2, c] = 1.0
            w[0], w[1], w[2] = centres[p, 0], centres[p, 1], 1.0
            for col in range(3):  # Gaussian elimination, partial pivoting
                piv = col
                for r in range(col + 1, 3):
                    if abs(m[r, col]) > abs(m[piv, col]):
                        piv = r
                if piv != col:
                    for c in range(3):
                        m[col, c], m[piv, c] = m[piv, c], m[col, c]
                    w[col], w[piv] = w[piv], w[col]
                for r in range(col + 1, 3):
                    l = m[r, col] / m[col, col]
                    for c in range(col + 1, 3):
                        m[r, c] -= l * m[col, c]
                    w[r] -= l * w[col]
            for r in range(2, -1, -1):
                t = w[r]
                for c in range(r + 1, 3):
                    t -= m[r, c] * w[c]
                w[r] = t / m[r, r]
            i0, i1, i2 = ids[f, tri[f, 0]], ids[f, tri[f, 1]], ids[f, tri[f, 2]]
            x0 = dot3(approach[0, i0], approach[0, i1], approach[0, i2], w[0], w[1], w[2])
            x1 = dot3(approach[1, i0], approach[1, i1], approach[1, i2], w[0], w[1], w[2])
            x2 = dot3(approach[2, i0], approach[2, i1], approach[2, i2], w[0], w[1], w[2])
            h = dot3(x0, x1, x2, gn[0], gn[1], gn[2])
            if side == 0:
                hf[p] = h
            else:
                hg[p] = h
