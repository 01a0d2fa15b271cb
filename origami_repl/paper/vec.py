"""Small linear algebra in a fixed order of operations: dot products, norms, 3 x 3 products,
cross products and 2 x 2 / 3 x 3 solves, written as numpy elementwise operations.

Why: numpy hands `@`, np.dot, np.linalg.norm of a vector, einsum and matmul to the BLAS
(OpenBLAS here), which picks its kernel at run time by CPU (Prescott, Haswell, Zen, SkylakeX,
...) and sums with fused multiply-adds in an order of its own choosing. The last bits of every
such product then depend on the machine, and so do the decisions taken from them (which root
a Newton leg follows, the sign of a zero that reads a flat fold as +180 or -180, which face
lies above which). Every product here is explicit elementwise multiplications summed left to
right, each operation one IEEE rounding, so it gives the same bits on every CPU and BLAS.

The scalar twins (dot2, dot3, norm3, cross3_s, row3, ...) are plain Python functions taking
and returning floats, with exactly the numpy forms' expressions in the same order: numba
compiles them (no fastmath, so no contraction into fused multiply-adds) into the same IEEE
operations, so a compiled kernel built on them equals the numpy code bit for bit by
construction, whatever the CPU. `twins(njit)` gives them compiled, for the kernels to bind.

Conventions: dot(a, b) sums over the last axis, ((a0 b0 + a1 b1) + a2 b2), starting from the
first product (not from +0.0); norm(a) = sqrt(dot(a, a)) (no hypot, no scaling); matmul(a, b)
is a @ b for (..., p, q) @ (..., q, r) with each entry summed over q left to right.
"""

from __future__ import annotations

import math

import numpy as np


# ---- numpy forms (broadcasting) ------------------------------------------------------------

def dot(a, b) -> np.ndarray:
    """Sum over the last axis of a * b, left to right: ((a0 b0 + a1 b1) + a2 b2)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    n = a.shape[-1]
    if b.shape[-1] != n:
        raise ValueError(f"dot: last axes differ ({n} and {b.shape[-1]})")
    if n == 0:
        return np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]))
    s = a[..., 0] * b[..., 0]
    for i in range(1, n):
        s = s + a[..., i] * b[..., i]
    return s


def fdot(a, b) -> float:
    """dot(a, b) of two vectors, as a Python float."""
    return float(dot(a, b))


def norm(a) -> np.ndarray:
    """sqrt(dot(a, a)) over the last axis."""
    return np.sqrt(dot(a, a))


def fnorm(a) -> float:
    """norm(a) of one vector, as a Python float."""
    return float(norm(a))


def unit(a) -> np.ndarray:
    """a / norm(a) over the last axis."""
    a = np.asarray(a, dtype=float)
    return a / norm(a)[..., None]


def cross(a, b) -> np.ndarray:
    """a x b over the last axis (3,): (a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def matmul(a, b) -> np.ndarray:
    """a @ b for (..., p, q) @ (..., q, r), broadcasting the leading axes; entry (i, j) is
    ((a_i0 b_0j + a_i1 b_1j) + a_i2 b_2j) (left to right over q)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    q = a.shape[-1]
    if b.shape[-2] != q:
        raise ValueError(f"matmul: inner sizes differ ({q} and {b.shape[-2]})")
    s = a[..., :, 0, None] * b[..., None, 0, :]
    for i in range(1, q):
        s = s + a[..., :, i, None] * b[..., None, i, :]
    return s


def matvec(m, v) -> np.ndarray:
    """m @ v for (..., p, q) and (..., q): (..., p), each entry dot(row, v)."""
    m = np.asarray(m, dtype=float)
    v = np.asarray(v, dtype=float)
    return dot(m, v[..., None, :])


def vecmat(v, m) -> np.ndarray:
    """v @ m for (..., q) and (..., q, r): (..., r), i.e. dot(v, each column of m). With v
    (3,) and m (3, n) points as columns: each point's component along v."""
    v = np.asarray(v, dtype=float)
    m = np.asarray(m, dtype=float)
    return dot(v[..., None, :], np.swapaxes(m, -1, -2))


def transform(r, points, shift=None) -> np.ndarray:
    """r @ points (+ shift[:, None]) for r (..., 3, 3) and points (..., 3, n) as columns."""
    out = matmul(r, points)
    if shift is not None:
        out = out + np.asarray(shift, dtype=float)[..., :, None]
    return out


def snap_parallel(c, tol: float = 1e-9) -> np.ndarray:
    """The cosine c between unit vectors (a face normal and a direction), exactly +1.0 or -1.0
    where it is within tol of it, else c itself. A face's stacking height along a direction it
    is parallel to is then layer * (+-1) exactly: two faces of the same level compare equal,
    not by the last bit of their normals (which one ulp of the positions can flip)."""
    c = np.asarray(c, dtype=float)
    return np.where(np.abs(c) > 1.0 - tol, np.where(c > 0, 1.0, -1.0), c)


def mm(a, b) -> np.ndarray:
    """a @ b with np.matmul's shape rules (a 1-D operand is a row on the left, a column on the
    right, its axis dropped after; leading axes broadcast), each entry summed left to right
    as matmul sums it: the drop-in for `@` and np.dot of vectors and small matrices."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.ndim == 0 or b.ndim == 0:
        raise ValueError("mm: scalar operands are not allowed (as with @)")
    if a.ndim == 1 and b.ndim == 1:
        return dot(a, b)
    if a.ndim == 1:
        return matmul(a[None, :], b)[..., 0, :]
    if b.ndim == 1:
        return matmul(a, b[:, None])[..., 0]
    return matmul(a, b)


def lnorm(x, axis=None, keepdims: bool = False) -> np.ndarray:
    """np.linalg.norm's 2-norm of vectors, as sqrt(dot(x, x)) along `axis` (None: a 1-D x)."""
    x = np.asarray(x, dtype=float)
    if axis is None:
        if x.ndim != 1:
            raise ValueError("lnorm: give the axis of a vector norm for an array of ndim > 1")
        axis = 0
    moved = np.moveaxis(x, axis, -1)
    out = norm(moved)
    return np.expand_dims(out, axis) if keepdims else out


def det3(m) -> np.ndarray:
    """Determinant of (..., 3, 3) by the first row's cofactors, left to right."""
    m = np.asarray(m, dtype=float)
    c0 = m[..., 1, 1] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 1]
    c1 = m[..., 1, 2] * m[..., 2, 0] - m[..., 1, 0] * m[..., 2, 2]
    c2 = m[..., 1, 0] * m[..., 2, 1] - m[..., 1, 1] * m[..., 2, 0]
    return (m[..., 0, 0] * c0 + m[..., 0, 1] * c1) + m[..., 0, 2] * c2


def solve(m, rhs) -> np.ndarray:
    """x with m x = rhs for (..., n, n) and (..., n) (small n), by Gaussian elimination with
    partial pivoting (the first row of largest |pivot|) and back substitution, in the order
    solver._gauss takes its steps. Raises np.linalg.LinAlgError on an exactly zero pivot."""
    a = np.asarray(m, dtype=float)
    x = np.asarray(rhs, dtype=float)
    n = a.shape[-1]
    lead = np.broadcast_shapes(a.shape[:-2], x.shape[:-1])
    a = np.broadcast_to(a, lead + (n, n)).reshape((-1, n, n)).copy()
    x = np.broadcast_to(x, lead + (n,)).reshape((-1, n)).copy()
    rows = np.arange(a.shape[0])
    for col in range(n):
        piv = col + np.argmax(np.abs(a[:, col:, col]), axis=1)  # first of largest
        swap = piv != col
        if swap.any():
            r = rows[swap]
            p = piv[swap]
            a[r, col], a[r, p] = a[r, p].copy(), a[r, col].copy()
            x[r, col], x[r, p] = x[r, p].copy(), x[r, col].copy()
        pv = a[:, col, col]
        if (pv == 0.0).any():
            raise np.linalg.LinAlgError("Singular matrix")
        for i in range(col + 1, n):
            lam = a[:, i, col] / pv
            a[:, i, col + 1:] = a[:, i, col + 1:] - lam[:, None] * a[:, col, col + 1:]
            x[:, i] = x[:, i] - lam * x[:, col]
    for i in range(n - 1, -1, -1):
        t = x[:, i]
        for j in range(i + 1, n):
            t = t - a[:, i, j] * x[:, j]
        x[:, i] = t / a[:, i, i]
    return x.reshape(lead + (n,))


def lstsq2(m, rhs) -> np.ndarray:
    """The least-squares (s, t) of m (3, 2) [s, t] = rhs (3,): the 2 x 2 normal equations
    solved by Cramer's rule, each product in this module's order. For the near-consistent
    systems the fold engine asks (two lines that meet), this is the solution."""
    m = np.asarray(m, dtype=float)
    u, v = m[:, 0], m[:, 1]
    g00, g01, g11 = dot(u, u), dot(u, v), dot(v, v)
    b0, b1 = dot(u, rhs), dot(v, rhs)
    det = g00 * g11 - g01 * g01
    return np.array([(b0 * g11 - g01 * b1) / det, (g00 * b1 - g01 * b0) / det])


# ---- scalar twins (numba compiles these; same expressions as above) ------------------------

def dot2(x0, x1, y0, y1):
    return x0 * y0 + x1 * y1


def dot3(x0, x1, x2, y0, y1, y2):
    return (x0 * y0 + x1 * y1) + x2 * y2


def norm3(x0, x1, x2):
    return math.sqrt((x0 * x0 + x1 * x1) + x2 * x2)


def cross3_s(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


def row3(m, i, x0, x1, x2):
    """Row i of the (3, 3) array m times (x0, x1, x2): entry i of matvec / matmul."""
    return (m[i, 0] * x0 + m[i, 1] * x1) + m[i, 2] * x2


_TWINS = ("dot2", "dot3", "norm3", "cross3_s", "row3")
_compiled: dict = {}


def twins(njit) -> dict:
    """The scalar twins compiled by `njit` (once per process), by name."""
    if not _compiled:
        jit = njit(cache=True, nogil=True, error_model="numpy")
        for name in _TWINS:
            _compiled[name] = jit(globals()[name])
    return dict(_compiled)
