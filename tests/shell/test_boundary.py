"""One error boundary for the command line (issue 15): a person's mistake is one line in their
words, the system refusing a file is one line naming it, and a bug is one line saying "internal
error" with its traceback in the state folder's log, never a raw traceback on the screen."""

from __future__ import annotations

import ast
from pathlib import Path

from click.testing import CliRunner

from origami_repl.errors import OrigamiError
from origami_repl.shell import cli

PACKAGE = Path(cli.__file__).resolve().parent.parent
SESSION = PACKAGE.parent / "sessions" / "fig4_parallel.ori"


def _run(monkeypatch, tmp_path, failure: BaseException, *args):
    monkeypatch.setenv("ORIGAMI_REPL_STATE", str(tmp_path / "state"))

    def broken(*_args, **_kwargs):
        raise failure

    monkeypatch.setattr("origami_repl.language.reports.check_report", broken)
    return CliRunner().invoke(cli.main, ["check", str(SESSION), *args])


def test_a_bug_is_one_line_and_a_logged_traceback(monkeypatch, tmp_path):
    result = _run(monkeypatch, tmp_path, RuntimeError("the report broke"))
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    log = tmp_path / "state" / "errors.log"
    assert lines == [f"origami-repl: internal error: RuntimeError: the report broke (traceback in {log})"]
    assert "Traceback (most recent call last)" not in result.output
    text = log.read_text()
    assert "Traceback (most recent call last)" in text and "the report broke" in text and "check" in text


def test_a_system_refusal_names_the_file_and_the_reason(monkeypatch, tmp_path):
    result = _run(monkeypatch, tmp_path, OSError(28, "No space left on device", "out.gif"))
    assert result.exit_code == 1
    assert result.output.strip() == "origami-repl: cannot go on: out.gif: No space left on device"


def test_a_typed_error_is_its_message(monkeypatch, tmp_path):
    from origami_repl.errors import FoldError

    result = _run(monkeypatch, tmp_path, FoldError("the crease misses the paper"))
    assert result.exit_code == 2
    assert result.output.strip() == "origami-repl: the crease misses the paper"


def test_no_error_is_raised_as_the_bare_base_class():
    """Each kind of failure has its own class (errors.py), so a caller can tell them apart."""
    bare = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call):
                func = node.exc.func
                if isinstance(func, ast.Name) and func.id == OrigamiError.__name__:
                    bare.append(f"{path.relative_to(PACKAGE)}:{node.lineno}")
    assert bare == []
