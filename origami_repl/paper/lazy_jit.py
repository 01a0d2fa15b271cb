"""Whether a compiled (numba) kernel of the fold engine is used, decided once, on first use.

Each *_jit module gives `lazy_kernel` the function that builds its kernel from numba's njit;
`compiled()` then gives the kernel or None, and the numpy code stays where it is None. numba is
imported on the first call, not with the package, so commands that fold nothing compound never
pay for it. None everywhere when ORIGAMI_NO_JIT is set (anything but "" or "0") or numba does
not import; `why_off()` says which. A build that raises (numba present but unable to compile,
a broken cache, ...) also gives None: the numpy code stays, with one warning per kernel, and
the error is kept for why_off(). The kernels compute what the numpy code computes bit for bit
(vec's scalar twins are the numpy forms' expressions), so which is used never changes a result.
"""

from __future__ import annotations

import os
import warnings
from typing import Callable


def disabled_reason() -> str | None:
    """Why no kernel is compiled at all, or None: "ORIGAMI_NO_JIT is set" or "numba does not
    import (...)"."""
    if os.environ.get("ORIGAMI_NO_JIT", "") not in ("", "0"):
        return "ORIGAMI_NO_JIT is set"
    try:
        import numba  # noqa: F401
    except Exception as e:  # ImportError, or a numba that fails on import
        return f"numba does not import ({type(e).__name__}: {e})"
    return None


def lazy_kernel(build: Callable, doc: str) -> Callable:
    """compiled(): the kernel `build(njit)` makes, built on the first call, or None."""
    state: dict = {}

    def compiled():
        if "kernel" not in state:
            state["kernel"] = None
            reason = disabled_reason()
            if reason is not None:
                state["why"] = reason
            else:
                from numba import njit

                try:
                    state["kernel"] = build(njit) or None
                    if state["kernel"] is None:
                        state["why"] = "its build gave no kernel"
                except Exception as e:  # the numpy code stays
                    state["why"] = f"its build failed ({type(e).__name__}: {e})"
                    warnings.warn(f"origami-repl: a compiled kernel is off, {state['why']}; "
                                  "using the numpy code", RuntimeWarning, stacklevel=2)
        return state["kernel"]

    def why_off() -> str | None:
        """None if the kernel is on, else why not (builds it first if not yet decided)."""
        return None if compiled() is not None else state.get("why")

    compiled.__doc__ = doc
    compiled.why_off = why_off
    compiled._state = state  # for tests
    return compiled


def jit_with_twins(njit, namespace: dict, kernel):
    """`kernel` compiled, after binding in its module's `namespace` the compiled twins of the
    vec functions (dot3, norm3, row3, ...) it names there. The kernel stays a plain module
    function, so numba's cache keeps it across processes."""
    from . import vec

    for name, twin in vec.twins(njit).items():
        if name in namespace:
            namespace[name] = twin
    return njit(cache=True, nogil=True, error_model="numpy")(kernel)
