"""The toolbar: steps, frames, view, interpolation, the last step's isometry error and a hint."""

from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.status import HINT, Status, hint_for, toolbar_text

from conftest import SESSIONS


def test_fresh_sheet():
    doc = Interpreter().document
    assert Status().left(doc) == "0 steps · 1 frame · view 0° · conditional · isometry -"


def test_after_a_fold_the_isometry_error_is_tiny():
    """Fig. 5: the diagonal fold is a rotation, so no distance changes (paper 4.1)."""
    i = Interpreter()
    for line in ("view 30", "diag A C"):
        i.run_line(line)
    status = Status()
    assert status.isometry_error(i.document) < 1e-12
    assert status.left(i.document).startswith("1 step · 9 frames · view 30° · conditional · isometry ")


def test_the_naive_compound_fold_shows_its_stretch():
    """Fig. 7: G carried by an assumed fold stretches G-B by about 23% mid-way."""
    doc = Interpreter().load_file(SESSIONS / "fig7_naive.ori")
    assert 0.1 < Status().isometry_error(doc) < 0.5


def test_isometry_is_computed_once_per_document(monkeypatch):
    import origami_repl.shell.status as status_module

    calls = []
    real = status_module.report
    monkeypatch.setattr(status_module, "report", lambda *a: calls.append(1) or real(*a))
    i = Interpreter()
    i.run_line("diag A C")
    status = Status()
    for _ in range(3):
        status.left(i.document)
    assert len(calls) == 1
    i.run_line("undo")
    status.left(i.document)
    assert len(calls) == 1  # no steps: nothing to measure


def test_hint_is_the_usage_of_the_command_being_typed():
    assert hint_for("") == HINT
    assert hint_for("diag A") == "diag PAIR [FOLDOPTS]"
    assert hint_for("daig ") == HINT


def test_toolbar_fits_its_width():
    doc = Interpreter().document
    for width in (20, 60, 100, 200):
        text = toolbar_text(Status(), doc, "diag ", width)
        assert len(text) <= width
    wide = toolbar_text(Status(), doc, "", 120)
    assert wide.startswith(" 0 steps") and wide.endswith(HINT + " ")
