"""The book constructions `point NAME bisect P V Q [cross SEG]` and `point NAME square SEG through
P [cross SEG]`: the kite fold's crease end, the crane's narrowing and wing creases, found from
the points as they lie instead of typed as decimals."""

import math
from pathlib import Path

import numpy as np
import pytest

from origami_repl.api import Origami
from origami_repl.errors import OrigamiError
from origami_repl.language.interpreter import Interpreter
from origami_repl.paper.points import position

PRELIMINARY = (
    "new 200", "point E mid A B", "point F mid B C", "point G mid C D", "point H mid D A",
    "point O cross AC BD", "diag B D unfold", "parallel EG mountain unfold",
    "parallel FH mountain unfold", "collapse fix E",
)


def run(*lines):
    it = Interpreter()
    for line in lines:
        it.run_line(line)
    return it


def where(it, name):
    doc = it.document
    return position(doc.sheet, doc.points[name])


def angle(it, a, v, b):
    x, y = where(it, a) - where(it, v), where(it, b) - where(it, v)
    return math.degrees(math.acos(x @ y / np.linalg.norm(x) / np.linalg.norm(y)))


def test_kite_point_divides_the_folded_edge_as_the_bisector_theorem_says():
    # The preliminary base's front flap B E O F: folding the raw edge BE onto the centre line BO
    # creases along the bisector of angle EBO, which meets EO at EP / EO = 1 / (1 + sqrt 2).
    it = run(*PRELIMINARY, "point P bisect E B O")
    e, o, p = where(it, "E"), where(it, "O"), where(it, "P")
    assert np.allclose(p, e + (math.sqrt(2) - 1) * (o - e), atol=1e-12)
    assert angle(it, "E", "B", "P") == pytest.approx(angle(it, "P", "B", "O"), abs=1e-12)
    assert angle(it, "E", "B", "O") == pytest.approx(45, abs=1e-12)


def test_kite_point_is_the_point_the_shipped_sessions_used_to_type():
    typed = run(*PRELIMINARY, "point P on E O 0.41421356237309504880").document.points["P"]
    built = run(*PRELIMINARY, "point P bisect E B O").document.points["P"]
    assert np.allclose(typed.uv, built.uv, atol=1e-12)


def bird_base():
    return run(*PRELIMINARY, "point P bisect E B O", "point Q bisect F B O", "petal B P Q", "flip",
               "point R bisect H D O", "point S bisect G D O", "petal D R S")


def test_bisector_crossing_another_line_narrows_the_leg():
    # The crane's narrowing fold: the leg's lower edge AR laid on its centre line AO creases
    # along the bisector of RAO (22.5 degrees in the bird base), ending on the kite's top RS.
    it = bird_base()
    it.run_line("point X bisect R A O cross R S")
    r, s, x = where(it, "R"), where(it, "S"), where(it, "X")
    assert np.linalg.norm(np.cross(x - r, s - r)) == pytest.approx(0, abs=1e-9)
    assert angle(it, "R", "A", "X") == pytest.approx(11.25, abs=1e-10)
    assert angle(it, "X", "A", "O") == pytest.approx(11.25, abs=1e-10)
    # The fraction the crane session used to type for it.
    assert np.linalg.norm(x - r) / np.linalg.norm(s - r) == pytest.approx(0.259891532474145, abs=1e-12)
    # Several layers lie under X; the new point is on the line's own layer, where `on RS t`
    # puts it (the crane folds that layer's flap along AX next).
    it.run_line("point X2 on R S 0.259891532474145")
    points = it.document.points
    assert np.allclose(points["X"].uv, points["X2"].uv, atol=1e-9)


def test_square_line_through_a_point_crosses_another_line():
    # The crane's wing crease: through O at right angles to the middle line BO, where it
    # crosses BU (the front wing's edge after narrowing: U is the bisector point on PQ).
    it = bird_base()
    it.run_line("point U bisect P A O cross P Q")
    it.run_line("point Z square BO through O cross BU")
    b, o, u, z = where(it, "B"), where(it, "O"), where(it, "U"), where(it, "Z")
    assert (z - o) @ (b - o) == pytest.approx(0, abs=1e-9)
    assert np.linalg.norm(np.cross(z - b, u - b)) == pytest.approx(0, abs=1e-9)
    assert np.linalg.norm(z - b) / np.linalg.norm(u - b) == pytest.approx(2 - math.sqrt(2), abs=1e-12)
    it.run_line(f"point Z2 on B U {2 - math.sqrt(2)!r}")  # on BU's own layer, of several there
    points = it.document.points
    assert np.allclose(points["Z"].uv, points["Z2"].uv, atol=1e-9)


def test_square_without_cross_is_the_foot_on_the_line():
    it = run("new 200", "point E on AB 1/4", "point X on D C 3/4", "point F square AB through X")
    assert np.allclose(where(it, "F"), [150, 0, 0], atol=1e-12)


@pytest.mark.parametrize(
    "line, message, column",
    [
        # The caret goes under the word at fault, the right one where a name is typed twice.
        ("point X bisect A A B", "the angle AAB needs A apart from its corner A", 16),
        ("point X bisect A B C", None, None),  # a right angle: fine
        ("point X bisect A E B", "A, E and B lie on one line: the angle AEB has no corner to bisect", 18),
        ("point X bisect D A B cross E G", "the bisector of DAB runs parallel to EG; they do not cross", 28),
        ("point X bisect D A B cross A C", "the bisector of DAB is the line AC itself; name a line that crosses it", 28),
        ("point X bisect D A B cross C E", None, None),
        ("point X bisect A E D cross B C", "line BC crosses the bisector of AED behind its corner E", 28),
        ("point X square AA through C", "line AA needs two points apart", 17),
        ("point X square AB through E cross B C", "line BC runs square to AB too", 35),
        ("point X square AB through E cross E F", "line EF is the square line through E itself", 35),
        ("point X square AB through E cross D C", None, None),
        ("point X bisect A B Q", "unknown point 'Q'", 20),
    ],
)
def test_bad_constructions_are_refused_and_change_nothing(line, message, column):
    it = run("new 200", "point E mid A B", "point F mid D C", "point G mid B C")
    before = it.document
    if message is None:
        it.run_line(line)
        assert "X" in it.document.points
        return
    with pytest.raises(OrigamiError) as info:
        it.run_line(line)
    assert message in str(info.value)
    assert info.value.column == column
    assert it.document is before


def test_the_kite_base_session_lays_both_edges_on_the_diagonal():
    # sessions/kite_base.ori: B and D land on AC at the edge's length from A, and the kite
    # narrows to 22.5 degrees each side of the diagonal at A.
    o = Origami.from_session(Path(__file__).resolve().parents[2] / "sessions" / "kite_base.ori")
    a, c = o.point("A"), o.point("C")
    axis = (c - a) / np.linalg.norm(c - a)
    for corner in ("B", "D"):
        x = o.point(corner)
        assert np.allclose(x, a + 200 * axis, atol=1e-9)
    for side in ("P", "Q"):
        p = o.point(side)
        assert math.degrees(math.acos((p - a) @ axis / np.linalg.norm(p - a))) == pytest.approx(22.5, abs=1e-9)
    assert o.check()["max_edge_rel_err"] <= 1e-12
