"""The compiled kernel a test compares with the numpy code, or a skip that says truly why it is off.

A test of "the compiled kernel gives the numpy code's answers" compares a function with itself
when the kernel is off (the caller then runs the numpy code on both sides), so it must not pass
then: it skips, naming the reason, and fails where no reason explains the kernel being off.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

import pytest


def compiled_or_skip(module: ModuleType):
    """module.compiled(), the kernel its caller uses; a skip if ORIGAMI_NO_JIT is set, numba does
    not import, or (while paper/blas_jit.py exists) this machine's BLAS sums the small products
    otherwise than blas_jit's copies of them, so a module built on them keeps its numpy code;
    a failure if none of these explains a kernel that is off."""
    kernel = module.compiled()
    if kernel is not None:
        return kernel
    name = module.__name__.rsplit(".", 1)[-1]
    flag = os.environ.get("ORIGAMI_NO_JIT", "")
    if flag not in ("", "0"):
        pytest.skip(f"ORIGAMI_NO_JIT={flag} is set: {name} is off and only the numpy code runs")
    try:
        from numba import njit
    except ImportError as e:
        pytest.skip(f"numba does not import ({e}): {name} is off and only the numpy code runs")
    try:
        blas_jit = importlib.import_module("origami_repl.paper.blas_jit")
    except ImportError:
        blas_jit = None
    if blas_jit is not None and getattr(module, "blas_jit", None) is blas_jit and blas_jit.helpers(njit) is None:
        pytest.skip(f"this machine's BLAS sums 3-vector products in another order than blas_jit "
                    f"copies, so {name} is off and only the numpy code runs")
    pytest.fail(f"numba imports and ORIGAMI_NO_JIT is not set, yet {module.__name__}.compiled() is None")
