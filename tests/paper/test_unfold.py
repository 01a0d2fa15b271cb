"""Fold-and-unfold and unfolding an earlier step (issue: creases first-class)."""

import numpy as np
import pytest

from origami_repl.errors import FoldError
from origami_repl.paper.folds import FoldSpec, basic_fold
from origami_repl.paper.isometry import report
from origami_repl.paper.points import point_mid, position
from origami_repl.paper.unfold import unfold_step


def test_fold_and_unfold_returns_every_vertex_to_the_flat_sheet_and_keeps_the_crease(square):
    sheet, pts = square
    for sense, kind in (("valley", "V"), ("mountain", "M")):
        step = basic_fold(sheet, pts, FoldSpec("diag", "A", "C", sense=sense, unfold=True), 9)
        flat = np.vstack([step.end.paper.T, np.zeros((1, step.end.vertex_count))])
        assert np.array_equal(step.end.positions, flat)
        assert dict(step.end.creases) == {(1, 3): kind}
        assert step.end.edge_kind((1, 3)) == "F"
        assert report(step.start, step.all_frames()).max_rel_err <= 1e-9


def test_unfold_an_earlier_step_under_a_later_flap_fold(square):
    sheet, pts = square
    pts = dict(pts)
    first = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 5)
    pts["M"] = point_mid(first.end, pts, "M", "B", "D")
    second = basic_fold(first.end, pts, FoldSpec("diag", "A", "M", flap=True), 5)  # tip A back to the centre
    undone = unfold_step(second.end, first, 1, 5, "unfold 1")
    # The triangle opens back out; its tip A stays folded to the centre, now underneath.
    assert np.allclose(position(undone.end, pts["A"]), [100, 100, 0], atol=1e-9)
    assert np.allclose(position(undone.end, pts["C"]), [200, 200, 0])
    assert np.allclose(position(undone.end, pts["B"]), [200, 0, 0])
    angles = undone.end.fold_angles()
    assert abs(angles[(1, 3)]) < 1e-9  # BD lies flat again ...
    assert undone.end.creases[(1, 3)] == "V"  # ... and keeps its valley crease
    assert report(undone.start, undone.all_frames()).max_rel_err <= 1e-9


def test_unfold_refused_when_a_later_fold_traps_the_flap(square):
    sheet, pts = square
    first = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 5)
    second = basic_fold(first.end, pts, FoldSpec("diag", "B", "D"), 5)  # fold the triangle in half
    before = second.end.positions.copy()
    with pytest.raises(FoldError, match="step 1 cannot be unfolded: its crease has been folded since"):
        unfold_step(second.end, first, 1, 5, "unfold 1")
    assert np.array_equal(before, second.end.positions)
