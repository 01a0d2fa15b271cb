"""The face tree's forward kinematics compiled (numba): collapse.FoldKinematics.sample in one call.

A collapse or a named fold's key leg walks its face tree at every sample fraction (65 a leg);
the numpy walk costs a few dozen small array operations per tree level and per face size, about
0.3 ms a call on the bird base's 16 faces, most of it numpy's per-call overhead. The kernel walks
the tree in its breadth-first order (a parent before its children) fraction by fraction, with
the same formulas: Rodrigues' rotation I + s K + (1 - c) K^2 of each turning edge, the turn
about the edge's start point composed with the parent's motion, every face corner placed by its
face's motion, each vertex where its first face puts it, the largest gap between faces sharing a
vertex.

Bit for bit: the Newton legs seeded from these positions start near branch points, where a seed
a rounding away can end a frame 1e-3 away (and change a picture), so every number is the numpy
walk's. The numpy walk's products are vec.matmul / vec.matvec (explicit products summed left to
right, no BLAS); the kernel's are vec.row3, the same expression, and numpy's elementwise steps
are plain operations here (numba does not contract them without fastmath): the same IEEE
operations on the same operands, on every CPU. sin and cos come from numpy (its SIMD versions
may differ from libm's in the last bit) and are handed in. tests/paper/test_kinematics.py checks
the kernel against the numpy walk for equality on every face tree the shipped sessions build.

numba is imported on the first call, not with the package; without numba, or with
ORIGAMI_NO_JIT set, compiled() is None and FoldKinematics walks the tree with numpy.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

import numpy as np

from . import vec
from .lazy_jit import jit_with_twins, lazy_kernel

compiled = lazy_kernel(
    lambda njit: jit_with_twins(njit, globals(), _walk_kernel),
    "The compiled walk, or None (numba missing, or ORIGAMI_NO_JIT set).",
)


row3 = vec.row3  # rebound to its compiled twin before the kernel is compiled

def _walk_kernel(sin, cos, parent, turn, axis, pivot, face_slot, inc_face, inc_corner, first, later, later_first,
           out, worst, rot, shift):
    n_slots = len(parent)
    r_s = np.empty((n_slots, 3, 3))
    s_s = np.empty((n_slots, 3))
    r = np.empty((3, 3))
    kx = np.empty((3, 3))
    kk = np.empty((3, 3))
    placed = np.empty((len(inc_face), 3))
    for ti in range(sin.shape[0]):
        for i in range(3):
            for j in range(3):
                r_s[0, i, j] = 1.0 if i == j else 0.0
            s_s[0, i] = 0.0
        for k in range(1, n_slots):
            p = parent[k]
            e = turn[k]
            if e < 0:  # moves with its parent
                for i in range(3):
                    for j in range(3):
                        r_s[k, i, j] = r_s[p, i, j]
                    s_s[k, i] = s_s[p, i]
                continue
            # Rodrigues: I + s K + (1 - c) K K, K the axis' cross-product matrix.
            ax, ay, az = axis[e, 0], axis[e, 1], axis[e, 2]
            kx[0, 0], kx[0, 1], kx[0, 2] = 0.0, -az, ay
            kx[1, 0], kx[1, 1], kx[1, 2] = az, 0.0, -ax
            kx[2, 0], kx[2, 1], kx[2, 2] = -ay, ax, 0.0
            for i in range(3):
                for j in range(3):
                    kk[i, j] = row3(kx, i, kx[0, j], kx[1, j], kx[2, j])
            s, c = sin[ti, e], cos[ti, e]
            for i in range(3):
                for j in range(3):
                    r[i, j] = ((1.0 if i == j else 0.0) + s * kx[i, j]) + (1.0 - c) * kk[i, j]
            # Turn about the edge's start line, then move with the parent face.
            px, py, pz = pivot[e, 0], pivot[e, 1], pivot[e, 2]
            d0 = px - row3(r, 0, px, py, pz)
            d1 = py - row3(r, 1, px, py, pz)
            d2 = pz - row3(r, 2, px, py, pz)
            for i in range(3):
                s_s[k, i] = row3(r_s[p], i, d0, d1, d2) + s_s[p, i]
            for i in range(3):
                for j in range(3):
                    r_s[k, i, j] = row3(r_s[p], i, r[0, j], r[1, j], r[2, j])
        for f in range(len(face_slot)):
            k = face_slot[f]
            for i in range(3):
                for j in range(3):
                    rot[ti, f, i, j] = r_s[k, i, j]
                shift[ti, f, i] = s_s[k, i]
        for m in range(len(inc_face)):
            k = face_slot[inc_face[m]]
            x, y, z = inc_corner[m, 0], inc_corner[m, 1], inc_corner[m, 2]
            for i in range(3):
                placed[m, i] = row3(r_s[k], i, x, y, z) + s_s[k, i]
        for v in range(len(first)):
            q = first[v]
            for i in range(3):
                out[ti, i, v] = np.nan if q < 0 else placed[q, i]
        w = 0.0
        for m in range(len(later)):
            a, b = later[m], later_first[m]
            dx = placed[a, 0] - placed[b, 0]
            dy = placed[a, 1] - placed[b, 1]
            dz = placed[a, 2] - placed[b, 2]
            d = np.sqrt((dx * dx + dy * dy) + dz * dz)
            if d > w or d != d:  # np.max: a NaN wins
                w = d
        worst[ti] = w


def walk(kernel, kin, t: np.ndarray):
    """(out (T, 3, n), worst (T,), rot (T, f, 3, 3), shift (T, f, 3)) of FoldKinematics `kin` at
    fractions t (T,), by the compiled kernel: FoldKinematics.sample's answer."""
    angles = t[:, None] * kin._angle[None]  # (T, E), as FoldKinematics._rotations makes them
    n, f = kin.sheet.vertex_count, kin.sheet.face_count
    out, worst = np.empty((len(t), 3, n)), np.empty(len(t))
    rot, shift = np.empty((len(t), f, 3, 3)), np.empty((len(t), f, 3))
    kernel(np.sin(angles), np.cos(angles), kin._parent, kin._turn_index, kin._axis, kin._pivot, kin._slot,
           kin._inc_face, kin._inc_corner, kin._first, kin._later, kin._later_first, out, worst, rot, shift)
    return out, worst, rot, shift
