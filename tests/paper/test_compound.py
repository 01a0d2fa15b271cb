"""Compound folds (section 4.3): the paper's Figs. 6-8 squash, rebuilt on a 3 x 3 grid of points.

How the lost figure is read (the session sessions/fig6_squash.ori says the same): the square's
corners are A (0,0), I (r,0), G (r,r), E (0,r); B, H, D, F are the midpoints of IG, GE, EA, AI;
C is the centre. Pre-crease the vertical CH/CF line and both diagonals, fold in half along BD
(the top half down), then squash the right half: B turns as in the diagonal fold of B onto F
(about the crease CI) while G is solved from |g-b| = r/2, |g-h| = r/2, |g-c| = (sqrt 2/2) r, the
paper's eq. (i), and ends on A. The naive variant (Fig. 7) moves G by an assumed diagonal fold
of G onto A instead.
"""

import numpy as np
import pytest

from origami_repl.errors import FoldError, SolveError
from origami_repl.paper.compound import CompoundSpec, Drive, compound_fold, vertex_of
from origami_repl.paper.folds import FoldSpec, basic_fold
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from origami_repl.paper.points import corner_points, point_cross, point_mid, position
from origami_repl.paper.sheet import new_square

R = 200.0
SQUASH = CompoundSpec((Drive(("B",), FoldSpec("diag", "B", "F")),), ("G",), ("A",))
NAIVE = CompoundSpec((Drive(("B",), FoldSpec("diag", "B", "F")), Drive(("G",), FoldSpec("diag", "G", "A"))))


@pytest.fixture(scope="module")
def folded_in_half():
    s = new_square(R)
    p = dict(corner_points(R, ("A", "I", "G", "E")))
    for n, (a, b) in dict(F="AI", B="IG", H="GE", D="EA").items():
        p[n] = point_mid(s, p, n, a, b)
    p["C"] = point_cross(s, p, "C", "A", "G", "I", "E")
    for spec in (
        FoldSpec("parallel", "H", "F", unfold=True),
        FoldSpec("diag", "A", "G", unfold=True),
        FoldSpec("diag", "E", "I", unfold=True),
        FoldSpec("parallel", "B", "D", move="E"),
    ):
        s = basic_fold(s, p, spec, 5).end
    return s, p


def _track(step, p, name, frames):
    return np.array([position(step.start, p[name], f) for f in frames])


def test_fig8_g_keeps_its_three_distances_in_every_frame(folded_in_half):
    s, p = folded_in_half
    step = compound_fold(s, p, SQUASH, 17)
    frames = step.all_frames()
    g, b, h, c = (_track(step, p, n, frames) for n in "GBHC")
    assert np.allclose(np.linalg.norm(g - b, axis=1), R / 2, rtol=1e-9, atol=0)
    assert np.allclose(np.linalg.norm(g - h, axis=1), R / 2, rtol=1e-9, atol=0)
    assert np.allclose(np.linalg.norm(g - c, axis=1), np.sqrt(2) / 2 * R, rtol=1e-9, atol=0)
    assert report(step.start, frames).max_rel_err <= 1e-9
    assert step.info["residual"] <= 1e-12
    # G rises off the paper (toward the viewer) and comes down on A.
    assert (g[1:-1, 2] > 0).all()
    assert np.allclose(g[-1], position(s, p["A"]), atol=1e-9)


def test_fig7_naive_breaks_the_distances_and_fig8_keeps_h_a_b_c(folded_in_half):
    s, p = folded_in_half
    good = compound_fold(s, p, SQUASH, 9)
    naive = compound_fold(s, p, NAIVE, 9)
    rep = naive.info["isometry"]
    assert rep.max_rel_err > 0.2  # G-B is 23% off in the middle frame
    names = naive.info["names"]
    assert {names[rep.pair[0]], names[rep.pair[1]]} == {"G", "B"}
    fg, fn = good.all_frames(), naive.all_frames()
    for n in "HABC":
        assert np.allclose(_track(good, p, n, fg), _track(naive, p, n, fn), atol=1e-12)
    assert not np.allclose(_track(good, p, "G", fg)[4], _track(naive, p, "G", fn)[4])


def test_solved_root_is_continuous_and_frames_are_independent(folded_in_half):
    s, p = folded_in_half
    step = compound_fold(s, p, SQUASH, 33)
    g = _track(step, p, "G", step.all_frames())
    jumps = np.linalg.norm(np.diff(g, axis=0), axis=1)
    # G travels about a quarter circle of radius r/2 per half step: no jump near the mirror root.
    assert jumps.max() < 2.5 * np.pi * (R / 2) / 32
    assert np.allclose(step.frame(17), step.all_frames()[16], atol=1e-9)


def test_squash_end_state_layers(folded_in_half):
    s, p = folded_in_half
    end = compound_fold(s, p, SQUASH, 9).end
    z = end.layer * end.face_normals[:, 2]
    v = {n: vertex_of(end, p, n) for n in "CGBHI F".replace(" ", "")}

    def face(*names):
        want = {v[n] for n in names}
        (f,) = [k for k, c in enumerate(end.faces) if want <= set(c)]
        return f

    t1, t2 = face("C", "H", "G"), face("C", "G", "B")
    t1b, t2b = face("C", "I", "F"), face("C", "B", "I")
    assert z[t2] > z[t1] > max(z[f] for f in range(end.face_count) if f not in (t1, t2, t1b, t2b))
    assert z[t2b] > z[t1b]
    assert ties(end) == []
    assert np.allclose(position(end, p["B"]), position(end, p["F"]))


def test_unsolvable_compound_step_names_the_point_and_changes_nothing(folded_in_half):
    s, p = folded_in_half
    before = s.positions.copy()
    stretch = CompoundSpec((Drive(("B",), FoldSpec("diag", "B", "F")),), ("G",), ("D",))  # D is r/sqrt2 from F
    with pytest.raises(SolveError, match=r"no position of G keeps its distances .*\|g-b\| = 100"):
        compound_fold(s, p, stretch, 9)
    assert np.array_equal(before, s.positions)


def test_compound_refuses_points_that_are_not_vertices(folded_in_half):
    s, p = folded_in_half
    p = dict(p)
    p["X"] = point_mid(s, p, "X", "A", "F")
    with pytest.raises(FoldError, match="point X is not a corner of any face yet"):
        compound_fold(s, p, CompoundSpec((Drive(("X",), FoldSpec("diag", "B", "F")),)), 9)


def test_squash_remembers_each_crease_with_the_sense_it_was_folded(folded_in_half):
    s, p = folded_in_half
    step = compound_fold(s, p, SQUASH, 9)
    v = {n: vertex_of(s, p, n) for n in "CGHB"}
    mid = step.start.fold_angles(step.frame(5))
    for a, b in (("C", "H"), ("C", "G")):
        e = tuple(sorted((v[a], v[b])))
        assert step.end.creases[e] == ("V" if mid[e] > 0 else "M")


def test_no_solved_point_jumps_in_any_shipped_session():
    """Root continuity over every shipped session: between frames a solved point moves no more
    than the motion allows (here: at most its path length over the grid, checked on 4x frames)."""
    from pathlib import Path

    from origami_repl import Origami

    sessions = sorted((Path(__file__).resolve().parents[2] / "sessions").glob("*.ori"))
    for path in sessions:
        o = Origami.from_session(path)
        for step in o.document.steps:
            if step.solver is None:
                continue
            fine = step.poses(np.linspace(0, 1, 4 * 32 + 1))  # frames between the grid points too
            moves = np.linalg.norm(np.diff(fine, axis=0), axis=1)  # (F-1, n)
            # A continuous path: no frame-to-frame move more than 4x the median move of that vertex.
            med = np.median(moves, axis=0) + 1e-9
            assert (moves <= 4 * med[None] + 0.05 * step.start.size / 32).all(), (path.name, step.text)
