"""The fold engine's tolerances have one definition (issue 15), and the compiled Newton sees it.

numba freezes a global into the machine code when it compiles a kernel, and its cache on disk
does not notice a change in another module, so the Newton kernel reports what it was built with.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from origami_repl.paper import geometry, sheet, solver, tolerances

PAPER = Path(tolerances.__file__).resolve().parent


def _compiled_newton():
    if solver._compiled() is None:
        pytest.skip(f"the compiled Newton is off: {solver._compiled.why_off()}")


def test_the_newton_kernel_was_built_with_these_tolerances():
    _compiled_newton()
    assert solver.tolerances_seen() == tolerances.kernel_tolerances()
    assert tolerances.kernel_tolerances() == (1e-6, 1e-15, 1e-30)


def test_a_stale_build_is_refused(monkeypatch):
    """A kernel built with other values than tolerances.py's is not used (the numpy Newton is)."""
    _compiled_newton()
    from numba import njit

    monkeypatch.setattr(tolerances, "DAMPING_FLOOR", tolerances.DAMPING_FLOOR * 2)  # as if changed since
    with pytest.raises(RuntimeError, match="other tolerances"):
        solver._build_kernel(njit)


def test_the_values_are_the_ones_the_engine_always_had():
    """Moving the numbers here changed none of them (the goldens and the session hashes agree)."""
    t = tolerances
    assert (t.EPS_RELATIVE, t.EPS_SCALE, t.ON_LINE) == (1e-9, 10.0, 10)
    assert (t.SEAM_DEG, t.ANGLE_CHANGE_DEG, t.PARALLEL) == (1e-6, 1e-6, 1e-9)
    assert (t.STRETCH, t.SOLVED_RESIDUAL, t.NEWTON_TOL, t.JUMP_SLACK) == (1e-9, 1e-10, 1e-13, 1e-3)
    assert (t.SEED_JUMP, t.STRIDE_JUMP, t.STRIDE_SLACK) == (3.0, 4.0, 10)
    assert (t.APPROACH_TURN, t.APPROACH_LEG) == (0.99, 0.98)
    assert (t.GRID_ROUND, t.GRID_HIT) == (1e-12, 1e-15)
    assert (t.FACING, t.UNSURE_MARGIN, t.HEIGHT_MARGIN) == (1e-9, 1e-12, 1e-10)
    assert geometry.TOL.length(2.0) == 1e-9 * 2.0 * 10.0
    assert sheet.SEAM_DEG is t.SEAM_DEG


def test_no_paper_module_defines_a_tolerance_again():
    """Each name in tolerances.py is assigned there and nowhere else in the paper package (at
    a module's top level, where a shared threshold would be kept)."""
    shared = sorted(n for n in vars(tolerances) if n.isupper())
    assigned = re.compile(rf"^({'|'.join(shared)})\s*(:[^=]*)?=[^=]", re.MULTILINE)
    again = [f"{path.name} {m.group(1)}" for path in sorted(PAPER.glob("*.py")) if path.name != "tolerances.py"
             for m in assigned.finditer(path.read_text(encoding="utf-8"))]
    assert again == []
