"""The shared regions of many face pairs of a plane at once: a compiled (numba) Sutherland-Hodgman
clip and the region's centre, for layers.order_from_approach.

The kernel repeats, operation for operation, layers._clip_points and layers._centre (the
reference, on Python floats): the same IEEE operations on the same operands in the same order,
no fast-math and no fused multiply-add, so each centre is bit for bit the reference's.
tests/paper/test_clip.py checks the two against each other.

numba is imported on the first call, not with the package; without numba, or with
ORIGAMI_NO_JIT set, compiled() is None and order_from_approach clips pair by pair in Python.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

import numpy as np

from .lazy_jit import lazy_kernel

compiled = lazy_kernel(
    lambda njit: njit(cache=True, nogil=True, error_model="numpy")(clip_centres),
    "The compiled clip_centres, or None (numba missing, or ORIGAMI_NO_JIT set).",
)


def clip_centres(verts, counts, ccw, ii, jj, sizes, centres):
    """For each pair m, the region shared by polygon ii[m] (the subject) and polygon jj[m] (the
    clip, taken reversed where ccw is false): its vertex count into sizes[m] and, when it has
    any, the mean of its vertices into centres[m]; sizes[m] = -1 where the region would not fit
    its buffers (never for convex polygons: the caller clips that pair in Python).

    verts (n, k, 2) holds polygon i's vertices in its first counts[i] rows.
    """
    k = verts.shape[1]
    cap = 4 * k + 4  # a convex polygon clipped by a convex one gains at most one vertex per edge
    ax_ = np.empty(cap)
    ay_ = np.empty(cap)
    bx_ = np.empty(cap)
    by_ = np.empty(cap)
    side = np.empty(cap)
    for m in range(len(ii)):
        f, g = ii[m], jj[m]
        n = counts[f]
        for j in range(n):
            ax_[j] = verts[f, j, 0]
            ay_[j] = verts[f, j, 1]
        c = counts[g]
        px, py, qx, qy = ax_, ay_, bx_, by_  # the polygon so far, and the next one
        overflow = False
        for i in range(c):
            if n == 0:
                break
            if 2 * n > cap:  # each vertex adds at most itself and one crossing
                overflow = True
                break
            if ccw[g]:
                a, b = i, (i + 1) % c
            else:  # clip[::-1]: its i-th vertex is the clip's (c - 1 - i)-th
                a, b = c - 1 - i, c - 1 - (i + 1) % c
            ax, ay = verts[g, a, 0], verts[g, a, 1]
            bx, by = verts[g, b, 0], verts[g, b, 1]
            dx, dy = bx - ax, by - ay
            for j in range(n):
                side[j] = dx * (py[j] - ay) - dy * (px[j] - ax)
            out = 0
            for j in range(n):
                nxt = j + 1 if j + 1 < n else 0
                sp, sq = side[j], side[nxt]
                if sp >= 0:
                    qx[out] = px[j]
                    qy[out] = py[j]
                    out += 1
                if sp * sq < 0:
                    t = sp / (sp - sq)
                    qx[out] = px[j] + (px[nxt] - px[j]) * t
                    qy[out] = py[j] + (py[nxt] - py[j]) * t
                    out += 1
            px, py, qx, qy = qx, qy, px, py
            n = out
        if overflow:
            sizes[m] = -1
            continue
        sizes[m] = n
        if n > 0:
            sx, sy = px[0], py[0]
            for j in range(1, n):
                sx += px[j]
                sy += py[j]
            centres[m, 0] = sx / n
            centres[m, 1] = sy / n
