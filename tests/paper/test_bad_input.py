"""Every bad fold input gets a message in the user's words, and the model is exactly as before."""

import numpy as np
import pytest

from origami_repl.errors import FoldError, UnknownPointError
from origami_repl.paper.folds import FoldSpec, basic_fold
from origami_repl.paper.points import point_cross, point_mid, point_on


def _snapshot(sheet, pts):
    return (sheet.positions.copy(), sheet.faces, sheet.layer.copy(), dict(sheet.creases), dict(pts))


def _unchanged(before, sheet, pts):
    pos, faces, layer, creases, points = before
    assert np.array_equal(pos, sheet.positions)
    assert faces == sheet.faces and np.array_equal(layer, sheet.layer)
    assert creases == dict(sheet.creases) and points == dict(pts)


@pytest.mark.parametrize(
    "spec, error, words",
    [
        (FoldSpec("diag", "A", "Q"), UnknownPointError, "unknown point 'Q'; known: A B C D"),
        (FoldSpec("parallel", "X", "B"), UnknownPointError, "unknown point 'X'; known: A B C D"),
        (FoldSpec("diag", "A", "A"), FoldError, "a point cannot fold onto itself"),
        (FoldSpec("parallel", "B", "B"), FoldError, "crease BB needs two points apart"),
        (FoldSpec("parallel", "A", "B"), FoldError, "the crease AB does not cross the paper"),
        (FoldSpec("diag", "A", "C", angle=0), FoldError, "outside (0, 180]"),
        (FoldSpec("diag", "A", "C", angle=181), FoldError, "outside (0, 180]"),
        (FoldSpec("parallel", "B", "D", move="C", flap=True, flap_point="A"), FoldError, "opposite sides"),
        (FoldSpec("parallel", "B", "D", move="B"), FoldError, "point B is on the crease"),
    ],
)
def test_bad_fold_is_refused_with_its_words_and_changes_nothing(square, spec, error, words):
    sheet, pts = square
    before = _snapshot(sheet, pts)
    with pytest.raises(error) as info:
        basic_fold(sheet, pts, spec, 5)
    assert words in str(info.value)
    _unchanged(before, sheet, pts)


def test_unknown_point_suggests_the_nearest(square):
    sheet, pts = square
    with pytest.raises(UnknownPointError) as info:
        basic_fold(sheet, pts, FoldSpec("diag", "a", "C"), 5)
    assert "did you mean 'A'?" in str(info.value)
    assert info.value.subject == "a"


def test_fold_that_would_tear_is_refused(square):
    sheet, pts = square
    pts = dict(pts)
    standing = basic_fold(sheet, pts, FoldSpec("diag", "A", "C", angle=90), 5).end  # flap ABD upright
    pts["M"] = point_mid(standing, pts, "M", "B", "D")
    before = _snapshot(standing, pts)
    with pytest.raises(FoldError, match="would tear the paper"):
        basic_fold(standing, pts, FoldSpec("parallel", "C", "M"), 5)
    _unchanged(before, standing, pts)


def test_point_definitions_refuse_bad_input(square):
    sheet, pts = square
    with pytest.raises(FoldError, match="outside 0..1"):
        point_on(sheet, pts, "E", "A", "B", 1.5)
    with pytest.raises(FoldError, match="are parallel"):
        point_cross(sheet, pts, "X", "A", "B", "D", "C")
    with pytest.raises(UnknownPointError, match="unknown point 'Z'"):
        point_mid(sheet, pts, "M", "A", "Z")


def test_named_points_exact_fractions_and_crossings(square):
    sheet, pts = square
    from fractions import Fraction

    e = point_on(sheet, pts, "E", "A", "B", Fraction(1, 3))
    assert e.u == pytest.approx(200 / 3, abs=1e-12) and e.v == 0
    o = point_cross(sheet, pts, "O", "A", "C", "B", "D")
    assert (o.u, o.v) == pytest.approx((100, 100))
