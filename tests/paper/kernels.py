"""The compiled kernel a test compares with the numpy code, or a skip that says truly why it is off.

A test of "the compiled kernel gives the numpy code's answers" compares a function with itself
when the kernel is off (the caller then runs the numpy code on both sides), so it must not pass
then: it skips, naming the reason, and fails where no reason explains the kernel being off.
"""

from __future__ import annotations

import os
from types import ModuleType

import pytest


def compiled_or_skip(module: ModuleType):
    """module.compiled(), the kernel its caller uses; a skip if ORIGAMI_NO_JIT is set or numba
    does not import; a failure if neither explains a kernel that is off (a failed build among
    them: lazy_jit's why_off() is in the message)."""
    kernel = module.compiled()
    if kernel is not None:
        return kernel
    name = module.__name__.rsplit(".", 1)[-1]
    flag = os.environ.get("ORIGAMI_NO_JIT", "")
    if flag not in ("", "0"):
        pytest.skip(f"ORIGAMI_NO_JIT={flag} is set: {name} is off and only the numpy code runs")
    try:
        import numba  # noqa: F401
    except ImportError as e:
        pytest.skip(f"numba does not import ({e}): {name} is off and only the numpy code runs")
    why = getattr(module.compiled, "why_off", lambda: None)()
    pytest.fail(f"numba imports and ORIGAMI_NO_JIT is not set, yet {module.__name__}.compiled() is None"
                + (f": {why}" if why else ""))
