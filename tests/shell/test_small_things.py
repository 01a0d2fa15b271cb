"""The small things a new user tripped over (issue 20): counts in the right number, undo and
redo saying what they moved, settings saying what they set, help wrapped at words, and Tab
offering the format a path already asks for first."""

from __future__ import annotations

import re

from origami_repl.document import Document
from origami_repl.language.interpreter import Interpreter
from origami_repl.language.messages import counted, wrapped
from origami_repl.shell.suggest import completions_for

from conftest import drive, typed


def test_one_step_is_one_step():
    it = Interpreter()
    it.run_line("flip")
    assert it.run_line("steps").text.splitlines()[-1] == "1 step, 9 frames (steps share their key frames)"
    assert it.run_line("check").text.splitlines()[-1].startswith("1 step, 9 frames, interp conditional")
    assert (counted(0, "step"), counted(1, "line"), counted(2, "frame")) == ("0 steps", "1 line", "2 frames")


def test_undo_and_redo_say_what_they_moved():
    it = Interpreter()
    it.run_line("diag A C")
    it.run_line("flip")
    assert it.run_line("undo 2").text == "undid 2 commands: 'diag A C', 'flip'"
    assert it.run_line("redo").text == "redid 1 command: 'diag A C'"


def test_settings_say_what_they_set_and_redraw(environ):
    it = Interpreter()
    said = {line: it.run_line(line) for line in ("view -30", "colors red white", "fit follow", "frames 5",
                                                  "outlines off", "interp linear", "preview off")}
    assert said["view -30"].text == "view: tilted -30 degrees about the screen's x axis, for the whole animation"
    assert said["colors red white"].text == "colors: front 700, back 777, background 112"
    assert said["fit follow"].text == "fit: follow"
    assert said["frames 5"].text == "frames: 5 images a step, from the next step on"
    assert said["outlines off"].text == "outlines: off"
    assert said["interp linear"].text == "interp: linear, for the whole animation"
    assert said["preview off"].text == "preview: off"
    # the picture settings show the model again; frames and preview have nothing new to show
    assert all(said[k].show is not None for k in ("view -30", "colors red white", "fit follow", "outlines off"))
    assert said["frames 5"].show is None and said["preview off"].show is None
    _, out = drive(typed("view 30"), environ)
    assert re.search(r"view: tilted 30 degrees.*\n(.*\n)*the flat sheet \(no steps yet\)", out)  # said, then drawn


def test_help_wraps_at_words():
    text = wrapped("a " + "fold " * 30 + "unfold", width=40)
    assert all(len(line) <= 40 for line in text.splitlines())
    assert all(word in ("a", "fold", "unfold") for line in text.splitlines() for word in line.split())


def test_tab_offers_the_format_the_path_asks_for_first():
    doc = Document.new()
    assert completions_for(doc, "export anim.gif ")[0] == "gif"
    assert completions_for(doc, 'export "my anim.fold" ')[0] == "fold"
    assert completions_for(doc, "export frames ")[:2] == ["png", "gif"]


def test_check_names_an_unnamed_vertex_by_where_it_lies():
    """The check's worst pair names a vertex no point marks by its place on the flat sheet, not
    by an internal number such as 'v7' (issue 20)."""
    it = Interpreter()
    it.run_line("new hexagon")
    it.run_line("fold A onto D")
    report = __import__("origami_repl.language.reports", fromlist=["check_report"]).check_report(it.document)
    names = [n for row in report["per_step"] for n in row["worst_pair"]]
    assert not any(re.fullmatch(r"v\d+", n) for n in names)
    assert all(n in it.document.points or re.fullmatch(r"\(-?[\d.]+, -?[\d.]+\)", n) for n in names)
