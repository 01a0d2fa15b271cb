"""numpy's small products as compiled (numba) code, bit for bit: OpenBLAS's order of fused
multiply-adds, for the kernels that must give the numpy code's every bit (kinematics_jit,
angles_jit).

numpy hands a (3, 3) @ (3, k) product to dgemm, a (3, 3) @ (3, 1) one to dgemv and a 3-vector
dot product (np.dot, np.linalg.norm of a vector, a stacked (1, 3) @ (3, 1)) to ddot. This
machine's OpenBLAS sums them from +0.0 (which decides the sign of a zero: a -0.0 product alone
sums to +0.0, and a fold angle of a flat fold reads +180 or -180 by that sign) as
    gemm: fma(a2, b2, fma(a1, b1, fma(a0, b0, 0.0)))    (row a of the left, column b of the right)
    gemv: fma(a2, x2, fma(a0, x0, fma(a1, x1, 0.0)))
    dot:  fma(x2, y2, fma(x1, y1, fma(x0, y0, 0.0)))    (the same chain as gemm)
and helpers() gives them with LLVM's fma. Another BLAS (or another CPU's kernels) may sum
otherwise, so helpers() first checks them against numpy on random operands and gives None where
they differ: the callers then keep their numpy code, whose numbers the sessions were made with.
"""

from __future__ import annotations

import numpy as np

_helpers = None  # None: not decided; False: they do not match numpy here; else (fma, gemm, gemv, dot3)


def kernel_with_helpers(njit, namespace: dict, kernel):
    """`kernel` compiled, after binding in its module's `namespace` the helpers (fma, gemm,
    gemv, dot3) it declares there as None; None if numpy's products differ from them here (the
    caller then keeps its numpy code). The kernel stays a plain module function, so numba's
    cache keeps it across processes."""
    got = helpers(njit)
    if got is None:
        return None
    for name, helper in zip(("fma", "gemm", "gemv", "dot3"), got):
        if name in namespace:
            namespace[name] = helper
    return njit(cache=True, nogil=True, error_model="numpy")(kernel)


def helpers(njit):
    """(fma, gemm, gemv, dot3) as numba functions, or None if numpy's products differ from them."""
    global _helpers
    if _helpers is None:
        _helpers = _build(njit) or False
    return _helpers or None


# Bound by _build: the intrinsic and the compiled helpers (module globals, so that the kernels
# calling them are plain module functions, which numba's cache keeps across processes; closures
# built per process would be compiled again, and cached again, in every one).
fma = gemm = gemv = dot3 = None


def _gemm(a, i, b0, b1, b2):  # row i of a times the column (b0, b1, b2), as dgemm sums it
    return fma(a[i, 2], b2, fma(a[i, 1], b1, fma(a[i, 0], b0, 0.0)))


def _gemv(a, i, x0, x1, x2):  # row i of a times the vector (x0, x1, x2), as dgemv sums it
    return fma(a[i, 2], x2, fma(a[i, 0], x0, fma(a[i, 1], x1, 0.0)))


def _dot3(x0, x1, x2, y0, y1, y2):  # as ddot sums a 3-vector dot product
    return fma(x2, y2, fma(x1, y1, fma(x0, y0, 0.0)))


def _products(a, b, x, ab, ax, xx):  # the probe below, item by item
    for n in range(a.shape[0]):
        xx[n] = dot3(x[n, 0], x[n, 1], x[n, 2], a[n, 0, 0], a[n, 0, 1], a[n, 0, 2])
        for i in range(3):
            ax[n, i] = gemv(a[n], i, x[n, 0], x[n, 1], x[n, 2])
            for j in range(3):
                ab[n, i, j] = gemm(a[n], i, b[n, 0, j], b[n, 1, j], b[n, 2, j])


def _build(njit):
    global fma, gemm, gemv, dot3
    from numba import types
    from numba.extending import intrinsic

    @intrinsic
    def fused(typingctx, a, b, c):  # one rounding of a * b + c, as the BLAS kernels do
        sig = types.float64(types.float64, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            return builder.fma(*args)

        return sig, codegen

    jit = njit(cache=True, nogil=True, error_model="numpy")
    fma = fused
    gemm, gemv, dot3 = jit(_gemm), jit(_gemv), jit(_dot3)
    products = jit(_products)

    # Random operands, a quarter of them signed zeros (so some products are exact zeros).
    rng = np.random.default_rng(7)

    def operands(shape):
        v = rng.standard_normal(shape)
        return np.where(rng.random(shape) < 0.25, np.copysign(0.0, v), v)

    a, b, x = operands((256, 3, 3)), operands((256, 3, 3)), operands((256, 3))
    ab, ax, xx = np.empty((256, 3, 3)), np.empty((256, 3)), np.empty(256)
    products(a, b, x, ab, ax, xx)
    dots = np.array([np.dot(x[n], a[n, 0]) for n in range(256)])
    for got, want in ((ab, a @ b), (ax, (a @ x[..., None])[..., 0]), (xx, dots)):
        if not (np.array_equal(got, want) and np.array_equal(np.signbit(got), np.signbit(want))):
            return None
    return fma, gemm, gemv, dot3
