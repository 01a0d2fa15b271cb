"""Rules of the test suite itself, so that its tests can fail and mean the same in every run:
every property test carries its own hypothesis settings (no profile loaded at import changes
other modules' tests), and no test module writes golden files (tests/regen_goldens.py does)."""

import ast
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
MODULES = sorted(p for p in TESTS.rglob("*.py") if "__pycache__" not in p.parts)


def _name(node) -> str:
    node = node.func if isinstance(node, ast.Call) else node
    return node.attr if isinstance(node, ast.Attribute) else getattr(node, "id", "")


@pytest.mark.parametrize("path", MODULES, ids=[str(p.relative_to(TESTS)) for p in MODULES])
def test_property_tests_carry_their_own_settings(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _name(node) in ("load_profile", "register_profile"):
            pytest.fail(f"{path.name}:{node.lineno}: a hypothesis profile changes every later module's tests")
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            names = [_name(d) for d in node.decorator_list]
            if "given" in names:
                # @settings(...) or a settings object of the module (RELIABILITY = settings(...)).
                own = any(n == "settings" or (n.isupper() and n) for n in names if n != "given")
                assert own, f"{path.name}:{node.lineno}: {node.name} has @given but no @settings of its own"


def test_the_rules_find_what_they_look_for():
    """The checks above see the decorators of a known property test and a known profile call."""
    tree = ast.parse("@settings(max_examples=3)\n@given(st.integers())\ndef t(x): pass\nsettings.load_profile('x')\n")
    fn = tree.body[0]
    assert [_name(d) for d in fn.decorator_list] == ["settings", "given"]
    assert _name(tree.body[1].value) == "load_profile"
    assert sum(1 for p in MODULES for line in p.read_text(encoding="utf-8").splitlines()
               if line.lstrip().startswith("@given(")) >= 20


def test_no_test_module_writes_golden_files():
    """Regeneration is tests/regen_goldens.py's alone: no environment switch in a test module."""
    for path in TESTS.rglob("test_*.py"):
        if path.name != Path(__file__).name:
            assert "ORIGAMI_REGEN" not in path.read_text(encoding="utf-8"), path
