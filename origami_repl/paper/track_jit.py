"""The petal fold's one-degree walk compiled (numba): which of its two places the side corner
takes at each step (traditional._track), with the comparisons the numpy loop makes.

Each step takes the root nearer the place before, vec.norm against vec.norm; the kernel's
norms are vec's scalar twin norm3 (the same expression, so the same bits on every CPU), so
every choice (and so every key pose) is the numpy loop's, ties included. 180 steps per side,
two sides per petal fold: about 0.5 ms of numpy calls a petal fold, a few microseconds here.
tests/paper/test_petal_poses.py checks the kernel against the numpy loop directly.

numba is imported on the first call, not with the package; without numba or with
ORIGAMI_NO_JIT set, compiled() is None and the numpy loop stays.
Compiled code is cached beside this file (cache=True).
"""

from __future__ import annotations

from . import vec
from .lazy_jit import jit_with_twins, lazy_kernel

compiled = lazy_kernel(
    lambda njit: jit_with_twins(njit, globals(), choices),
    "The compiled choices(start, roots, out), or None.",
)


norm3 = vec.norm3  # rebound to its compiled twin before the kernel is compiled


def choices(start, roots, out):
    """out[s] = 0 or 1: the root of step s (roots (S, 2, 3)) nearer the place before it
    (start, then the root chosen at step s - 1); the first where both are as near."""
    n0, n1, n2 = start[0], start[1], start[2]
    for s in range(roots.shape[0]):
        a0, a1, a2 = roots[s, 0, 0] - n0, roots[s, 0, 1] - n1, roots[s, 0, 2] - n2
        b0, b1, b2 = roots[s, 1, 0] - n0, roots[s, 1, 1] - n1, roots[s, 1, 2] - n2
        k = 0 if norm3(a0, a1, a2) <= norm3(b0, b1, b2) else 1
        out[s] = k
        n0, n1, n2 = roots[s, k, 0], roots[s, k, 1], roots[s, k, 2]
