"""Whether a compiled (numba) kernel of the fold engine is used, decided once, on first use.

Each *_jit module gives `lazy_kernel` the function that builds its kernel from numba's njit
(returning None where the kernel must not be used, e.g. a BLAS that sums otherwise than the
kernel copies); `compiled()` then gives the kernel or None, and the numpy code stays where it
is None. numba is imported on the first call, not with the package, so commands that fold
nothing compound never pay for it; ORIGAMI_NO_JIT set (anything but "" or "0") or numba
missing means None everywhere.
"""

from __future__ import annotations

import os
from typing import Callable


def lazy_kernel(build: Callable, doc: str) -> Callable:
    """compiled(): the kernel `build(njit)` makes, built on the first call, or None."""
    state: dict = {}

    def compiled():
        if "kernel" not in state:
            state["kernel"] = None  # also if build raises: the numpy code then stays
            if os.environ.get("ORIGAMI_NO_JIT", "") in ("", "0"):
                try:
                    from numba import njit
                except ImportError:
                    pass
                else:
                    state["kernel"] = build(njit) or None
        return state["kernel"]

    compiled.__doc__ = doc
    return compiled
