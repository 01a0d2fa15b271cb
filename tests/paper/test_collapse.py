"""Collapses along pre-made creases: the preliminary base and the waterbomb base, as books fold
them, end in the flat state worked out by hand, with the paper unstretched in every frame."""

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import OrigamiError
from origami_repl.paper.compound import vertex_of
from origami_repl.paper.layers import ties
from stacks import face_named, world_z

ROOT_LINES = ("point E mid A B", "point F mid B C", "point G mid C D", "point H mid D A", "point O cross AC BD")


def test_preliminary_base_collapse():
    o = Origami().run(*ROOT_LINES, "diag B D unfold", "parallel EG mountain unfold", "parallel FH mountain unfold", "collapse fix E")
    end, pts = o.document.sheet, o.document.points
    # By hand: the quarter EBFO stays; the corners meet at B's place, O on top, E/H and F/G the sides.
    for names, where in (("ABCD", (200, 0)), ("EH", (100, 0)), ("FG", (200, 100)), ("O", (100, 100))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    z = world_z(end)
    front, back = face_named(end, pts, "E", "B", "F", "O"), face_named(end, pts, "O", "G", "D", "H")
    f_side = [face_named(end, pts, "O", "F", "C"), face_named(end, pts, "O", "C", "G")]
    e_side = [face_named(end, pts, "O", "A", "E"), face_named(end, pts, "O", "H", "A")]
    for side in (f_side, e_side):
        assert z[front] > z[side[0]] > z[side[1]] > z[back]
    assert ties(end) == []
    assert o.check()["max_edge_rel_err"] <= 1e-9
    assert dict(end.creases)[tuple(sorted((vertex_of(end, pts, "O"), vertex_of(end, pts, "A"))))] == "V"


def test_waterbomb_base_collapse():
    o = Origami().run(*ROOT_LINES, "diag A C mountain unfold", "diag B D mountain unfold", "parallel FH unfold", "collapse fix E")
    end, pts = o.document.sheet, o.document.points
    for names, where in (("AD", (0, 0)), ("BC", (200, 0)), ("EFGH", (100, 0)), ("O", (100, 100))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    z = world_z(end)
    front, back = face_named(end, pts, "A", "B", "O"), face_named(end, pts, "C", "D", "O")
    right = [face_named(end, pts, "B", "F", "O"), face_named(end, pts, "F", "C", "O")]
    left = [face_named(end, pts, "H", "A", "O"), face_named(end, pts, "D", "H", "O")]
    for side in (right, left):
        assert z[front] > z[side[0]] > z[side[1]] > z[back]
    assert o.check()["max_edge_rel_err"] <= 1e-9


def test_collapse_refuses_creases_that_cannot_fold_flat_and_changes_nothing():
    o = Origami().run(*ROOT_LINES, "diag B D unfold", "diag A C unfold", "parallel EG mountain unfold", "parallel FH mountain unfold")
    before = o.positions().copy()
    with pytest.raises(OrigamiError, match="the creases at O cannot fold flat: 4 valley and 4 mountain"):
        o.run("collapse")
    assert np.array_equal(before, o.positions()) and o.steps == 4


def test_collapse_names_a_missing_crease():
    o = Origami().run(*ROOT_LINES)
    with pytest.raises(OrigamiError, match="there is no crease along EG; crease it first"):
        o.run("collapse EG")
