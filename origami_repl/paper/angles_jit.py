"""Every interior edge's fold angle compiled (numba): sheet._FoldAngles.angles' sines and
cosines in one call, bit for bit.

A named fold reads the fold angles of every key pose and of every key state it reaches (the
bird base: about 25 times a replay, 0.1 ms each, nearly all numpy's per-call overhead); the
collapses and named folds decide what turns, and by how much, from them, so they must be the
numpy code's to the last bit. The kernel takes the same steps: np.cross's products row by row
(a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0), the Newell sum in cycle order, halved, each
normal and edge direction divided by the square root of its vec.dot, the sine as minus the
vec.dot of n_f x n_g with the direction and the cosine as vec.dot(n_f, n_g). The dot products
are vec's scalar twins (the same expression as the numpy form, so the same IEEE operations on
every CPU; no BLAS is involved on either side). arctan2 and degrees stay with numpy.
tests/paper/test_fold_angles.py checks the kernel against the numpy code directly.

numba is imported on the first call, not with the package; without numba or with
ORIGAMI_NO_JIT set, compiled() is None and the numpy code stays.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

import numpy as np

from . import vec
from .lazy_jit import jit_with_twins, lazy_kernel

compiled = lazy_kernel(
    lambda njit: jit_with_twins(njit, globals(), sines_cosines),
    "The compiled sines_cosines, or None.",
)


dot3 = vec.dot3  # rebound to its compiled twin before the kernel is compiled


def sines_cosines(pos, verts, starts, ef, eg, ea, eb, sin, cos):
    """pos (3, n); face f's cycle is verts[starts[f]:starts[f + 1]]; edge m lies between faces
    ef[m] and eg[m] and runs from ea[m] to eb[m] in face ef[m]: sin[m], cos[m]."""
    nf = len(starts) - 1
    normals = np.empty((nf, 3))
    for f in range(nf):
        s, e = starts[f], starts[f + 1]
        t0 = t1 = t2 = 0.0
        for j in range(s, e):
            a = verts[j]
            b = verts[j + 1] if j + 1 < e else verts[s]
            a0, a1, a2 = pos[0, a], pos[1, a], pos[2, a]
            b0, b1, b2 = pos[0, b], pos[1, b], pos[2, b]
            c0 = a1 * b2 - a2 * b1
            c1 = a2 * b0 - a0 * b2
            c2 = a0 * b1 - a1 * b0
            if j == s:  # the sum starts from the first product, as numpy's does
                t0, t1, t2 = c0, c1, c2
            else:
                t0, t1, t2 = t0 + c0, t1 + c1, t2 + c2
        n0, n1, n2 = 0.5 * t0, 0.5 * t1, 0.5 * t2
        r = np.sqrt(dot3(n0, n1, n2, n0, n1, n2))
        normals[f, 0], normals[f, 1], normals[f, 2] = n0 / r, n1 / r, n2 / r
    for m in range(len(ef)):
        a, b = ea[m], eb[m]
        d0, d1, d2 = pos[0, b] - pos[0, a], pos[1, b] - pos[1, a], pos[2, b] - pos[2, a]
        r = np.sqrt(dot3(d0, d1, d2, d0, d1, d2))
        d0, d1, d2 = d0 / r, d1 / r, d2 / r
        f, g = ef[m], eg[m]
        x0, x1, x2 = normals[f, 0], normals[f, 1], normals[f, 2]
        y0, y1, y2 = normals[g, 0], normals[g, 1], normals[g, 2]
        c0 = x1 * y2 - x2 * y1
        c1 = x2 * y0 - x0 * y2
        c2 = x0 * y1 - x1 * y0
        sin[m] = -dot3(c0, c1, c2, d0, d1, d2)
        cos[m] = dot3(x0, x1, x2, y0, y1, y2)
