"""The petal fold's one-degree walk compiled (numba): which of its two places the side corner
takes at each step (traditional._track), with the comparisons the numpy loop makes.

Each step takes the root nearer the place before, np.linalg.norm against np.linalg.norm; a norm
of a 3-vector is the square root of its ddot, and blas_jit's dot3 is that ddot bit for bit, so
every choice (and so every key pose) is the numpy loop's, ties included. 180 steps per side, two
sides per petal fold: about 0.5 ms of numpy calls a petal fold, a few microseconds here.

numba is imported on the first call, not with the package; without numba, ORIGAMI_NO_JIT set or
a BLAS that sums otherwise (blas_jit), compiled() is None and the numpy loop stays.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

import numpy as np

from . import blas_jit
from .lazy_jit import lazy_kernel

compiled = lazy_kernel(
    lambda njit: blas_jit.kernel_with_helpers(njit, globals(), choices),
    "The compiled choices(start, roots, out), or None.",
)


dot3 = None  # blas_jit's, bound by kernel_with_helpers before the kernel is compiled



def choices(start, roots, out):
    """out[s] = 0 or 1: the root of step s (roots (S, 2, 3)) nearer the place before it
    (start, then the root chosen at step s - 1); the first where both are as near."""
    n0, n1, n2 = start[0], start[1], start[2]
    for s in range(roots.shape[0]):
        a0, a1, a2 = roots[s, 0, 0] - n0, roots[s, 0, 1] - n1, roots[s, 0, 2] - n2
        b0, b1, b2 = roots[s, 1, 0] - n0, roots[s, 1, 1] - n1, roots[s, 1, 2] - n2
        k = 0 if np.sqrt(dot3(a0, a1, a2, a0, a1, a2)) <= np.sqrt(dot3(b0, b1, b2, b0, b1, b2)) else 1
        out[s] = k
        n0, n1, n2 = roots[s, k, 0], roots[s, k, 1], roots[s, k, 2]
