"""completions_for: the words offered at the cursor, for the document as it is now."""

import pytest

from origami_repl.language import command_names
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.suggest import completions_for, fresh_name, suggestions

FOLD_WORDS = ["valley", "mountain", "move", "all", "flap", "unfold"]


@pytest.fixture(scope="module")
def doc():
    """The Fig. 4 sheet before its fold: corners A-D and the midpoints E, F."""
    i = Interpreter()
    for line in ("point E mid A B", "point F mid D C", "point E1 on AB 1/4"):
        i.run_line(line)
    return i.document


TABLE = [
    # commands
    ("", command_names()),
    ("di", ["diag"]),
    ("p", ["point", "parallel", "petal", "preview", "play", "points"]),
    ("zz", []),
    ("help d", ["diag"]),
    # keywords
    ("diag A C ", FOLD_WORDS),
    ("diag A C m", ["mountain", "move"]),
    ("diag A C valley ", ["move", "all", "flap", "unfold"]),
    ("interp ", ["conditional", "linear"]),
    ("preview o", ["on", "off"]),
    ("point E ", ["on", "mid", "cross", "bisect", "square", "fold"]),
    ("export out.gif ", ["gif", "png", "apng", "fold", "text", "scale", "delay", "hold", "loop", "force"]),  # its format first
    # points: only those that exist, in name order
    ("diag ", ["A", "B", "C", "D", "E", "E1", "F"]),
    ("diag A ", ["A", "B", "C", "D", "E", "E1", "F"]),
    ("diag E", ["E", "E1"]),
    ("diag Q", []),
    ("parallel EF", ["EF"]),  # a joined segment: the last name of the run is completed
    ("parallel E1", ["E1"]),
    ("parallel FE", ["FE", "FE1"]),
    ("diag A C move ", ["A", "B", "C", "D", "E", "E1", "F"]),
    ("diag A C flap ", ["valley", "mountain", "move", "unfold", "A", "B", "C", "D", "E", "E1", "F"]),
    # a new point's name: a free one, never an existing one
    ("point ", ["G"]),
    ("point E", ["E2"]),
    ("point Z", ["Z"]),
    # colours
    ("colors r", ["red"]),
    ("colors red b", ["blue", "black", "brown"]),
    ("colors 7", []),
    # numbers, comments, broken lines: nothing to suggest
    ("view ", []),
    ("frames 2", []),
    ("point E on AB ", []),
    ("diag A C # comment ", []),
    ("daig ", []),
]


@pytest.mark.parametrize("before, expected", TABLE, ids=[repr(t[0]) for t in TABLE])
def test_completions_for(doc, before, expected):
    assert completions_for(doc, before) == expected


def test_points_follow_the_document():
    i = Interpreter()
    assert "G" not in completions_for(i.document, "diag ")
    i.run_line("point G mid A C")
    assert "G" in completions_for(i.document, "diag ")


@pytest.fixture
def tree(tmp_path):
    (tmp_path / "sessions").mkdir()
    (tmp_path / "sessions" / "crane.ori").write_text("new\n")
    (tmp_path / "sessions" / "notes.txt").write_text("x\n")
    (tmp_path / "my folds").mkdir()
    (tmp_path / "crane.gif").write_bytes(b"GIF89a")
    (tmp_path / ".hidden.ori").write_text("")
    return tmp_path


PATHS = [
    ("load ", ['"my folds/', "sessions/"]),  # session files and folders; a space means quotes
    ("load s", ["sessions/"]),
    ("load sessions/", ["sessions/crane.ori"]),
    ("save sessions/c", ["sessions/crane.ori"]),
    ("export ", ['"my folds/', "sessions/", "crane.gif"]),  # export may overwrite anything
    ("export cr", ["crane.gif"]),
    ('export "my', ['"my folds/']),
    ("load .h", [".hidden.ori"]),  # hidden files only when asked for
    ("load nothing", []),
]


@pytest.mark.parametrize("before, expected", PATHS, ids=[repr(t[0]) for t in PATHS])
def test_path_completions(doc, tree, before, expected):
    assert completions_for(doc, before, base_dir=tree) == expected


def test_suggestions_say_what_they_replace(doc):
    prefix, found = suggestions(doc, "diag A C mo")
    assert prefix == "mo"
    assert [(s.text, s.kind) for s in found] == [("mountain", "keyword"), ("move", "keyword")]


def test_fresh_name():
    assert fresh_name(["A", "B", "C", "D"]) == "E"
    assert fresh_name(["E", "E1", "E2"], "E") == "E3"
    assert fresh_name([], "q") == "q"
    assert fresh_name(["A"], "1") is None
