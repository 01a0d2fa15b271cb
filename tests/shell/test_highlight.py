"""highlight: each part of a typed line gets its style class; the parse error's token is red."""

import pytest

from origami_repl.shell.highlight import highlight

POINTS = {"A", "B", "C", "D", "E", "F"}


def styled(line, points=POINTS):
    """[(style, text)] without the unstyled spaces, style names without 'class:'."""
    return [(s.removeprefix("class:"), t) for s, t in highlight(line, points) if s]


TABLE = [
    ("diag A C", [("command", "diag"), ("point", "A"), ("point", "C")]),
    ("diag A C mountain 90 move A", [("command", "diag"), ("point", "A"), ("point", "C"), ("keyword", "mountain"),
                                     ("number", "90"), ("keyword", "move"), ("point", "A")]),
    ("parallel EF", [("command", "parallel"), ("point", "EF")]),
    ("point G mid A B  # the middle", [("command", "point"), ("point", "G"), ("keyword", "mid"), ("point", "A"),
                                       ("point", "B"), ("comment", "# the middle")]),
    ('export "my crane.gif" gif scale 2', [("command", "export"), ("path", '"my crane.gif"'), ("keyword", "gif"),
                                           ("keyword", "scale"), ("number", "2")]),
    ("colors red 777", [("command", "colors"), ("colour", "red"), ("colour", "777")]),
    ("# only a comment", [("comment", "# only a comment")]),
    # points the model does not have
    ("diag A Q", [("command", "diag"), ("point", "A"), ("point.unknown", "Q")]),
    ("parallel EQ", [("command", "parallel"), ("point", "E"), ("point.unknown", "Q")]),
    ("new 200 corners P Q R S", [("command", "new"), ("number", "200"), ("keyword", "corners"), ("point", "P"),
                                 ("point", "Q"), ("point", "R"), ("point", "S")]),  # new names, not unknown
    # the token a ParseError points at
    ("daig A C", [("error", "daig")]),
    ("diag A C vally", [("command", "diag"), ("point", "A"), ("point", "C"), ("error", "vally")]),
    ("view 400", [("command", "view"), ("error", "400")]),
    ("diag A C mountain 90 90", [("command", "diag"), ("point", "A"), ("point", "C"), ("keyword", "mountain"),
                                 ("number", "90"), ("error", "90")]),
    ("flip now", [("command", "flip"), ("error", "now")]),
    # half typed, and could still become right: not red yet
    ("dia", []),
    ("diag A C val", [("command", "diag"), ("point", "A"), ("point", "C")]),
    ("diag A", [("command", "diag"), ("point", "A")]),
    ("view 1/", [("command", "view")]),
    # ... but a trailing space means the word is finished
    ("dia ", [("error", "dia")]),
]


@pytest.mark.parametrize("line, expected", TABLE, ids=[t[0] for t in TABLE])
def test_highlight(line, expected):
    assert styled(line) == expected


@pytest.mark.parametrize("line", ["", "diag A C", "daig", 'export "a', "view 1/2 # x", "\x01", "diag A C " * 50])
def test_fragments_cover_the_line(line):
    assert "".join(t for _, t in highlight(line, POINTS)) == line


def test_without_a_model_points_are_just_points():
    assert styled("diag A Q", points=None) == [("command", "diag"), ("point", "A"), ("point", "Q")]
