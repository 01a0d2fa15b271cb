"""The renderer's constants have one definition (issue 15), and the compiled kernels see it.

numba freezes a global into the machine code when it compiles a kernel, and its cache on disk
does not notice a change in another module, so the kernels report what they were built with.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from origami_repl.display import constants, fast

DISPLAY = Path(constants.__file__).resolve().parent


def test_the_kernels_were_built_with_these_constants():
    K = fast.kernels()
    if K is None:
        pytest.skip("the compiled kernels are off (numba does not import, or ORIGAMI_NO_JIT is set)")
    assert K.constants_seen() == constants.kernel_constants()


def test_a_stale_build_is_not_used(monkeypatch):
    K = fast.kernels()
    if K is None:
        pytest.skip("the compiled kernels are off (numba does not import, or ORIGAMI_NO_JIT is set)")
    monkeypatch.setattr(constants, "PAD", constants.PAD + 8)  # as if constants.py had changed since
    with pytest.warns(RuntimeWarning, match="built with other constants"):
        assert fast._built_with_these_constants(K) is False


def test_no_display_module_defines_a_shared_constant_again():
    """Each name in constants.py is assigned there and nowhere else in the display package."""
    shared = {n for n in vars(constants) if n.isupper()}
    again = []
    for path in sorted(DISPLAY.glob("*.py")):
        if path.name == "constants.py":
            continue
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
            for target in targets:
                if isinstance(target, ast.Name) and target.id in shared:
                    again.append(f"{path.name}:{node.lineno} {target.id}")
    assert again == []
