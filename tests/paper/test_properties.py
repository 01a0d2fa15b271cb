"""Property tests (hypothesis): random valid fold sequences keep the adjacency condition (4.1) in
every frame, keep every named point on the paper, and keep a consistent layer order."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from origami_repl.errors import OrigamiError
from origami_repl.paper.folds import FoldSpec, basic_fold, turn_over
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from origami_repl.paper.points import anchor, corner_points, faces_holding, point_on, position
from origami_repl.paper.sheet import new_square

NAMES = "ABCD"

point_defs = st.tuples(st.sampled_from(NAMES), st.sampled_from(NAMES), st.sampled_from([1, 2, 3, 4, 5, 6, 7]))
fold_ops = st.tuples(
    st.sampled_from(["diag", "parallel", "flip"]),
    st.integers(0, 7),
    st.integers(0, 7),
    st.sampled_from(["valley", "mountain"]),
    st.sampled_from([180.0, 180.0, 90.0, 135.0]),
    st.sampled_from([None, 0, 1, 2, 3]),
    st.booleans(),
)


def test_random_fold_sequences_keep_the_paper_unstretched():
    """Random sequences of folds; those the engine refuses (OrigamiError) are passed over, so
    the test also asks that enough of the sequences really fold (not only flip): a fold engine
    that refused every fold would otherwise pass."""
    folds = []

    @settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(
        st.sampled_from([1.0, 37.5, 200.0, 1e4]),
        st.lists(point_defs, min_size=2, max_size=4),
        st.lists(fold_ops, min_size=1, max_size=4),
        st.lists(st.booleans(), min_size=4, max_size=4),
    )
    def check(size, defs, ops, unfolds):
        folds.append(_fold_sequence(size, defs, ops, unfolds))

    check()
    assert sum(n > 0 for n in folds) >= 5, f"only {sum(n > 0 for n in folds)} of {len(folds)} sequences folded"


def _fold_sequence(size, defs, ops, unfolds) -> int:
    """Fold `ops` from a fresh square, checking every step; the number of folds (not flips) made."""
    sheet = new_square(size)
    pts = dict(corner_points(size))
    for k, (a, b, eighths) in enumerate(defs):
        if a != b:
            pts[f"P{k}"] = point_on(sheet, pts, f"P{k}", a, b, eighths / 8)
    names = sorted(pts)
    paper_before = {n: (p.u, p.v) for n, p in pts.items()}
    folded = 0
    for (kind, i, j, sense, angle, mover, flap), unfold in zip(ops, unfolds):
        try:
            if kind == "flip":
                step = turn_over(sheet, 5)
            else:
                a, b = names[i % len(names)], names[j % len(names)]
                move = names[mover % len(names)] if mover is not None else None
                spec = FoldSpec(
                    kind, a, b, sense=sense, angle=angle, move=move, flap=flap, flap_point=move if flap else None, unfold=unfold
                )
                step = basic_fold(sheet, pts, spec, 5)
        except OrigamiError:
            continue
        folded += kind != "flip"
        frames = step.all_frames()
        assert np.isfinite(frames).all()
        assert report(step.start, frames).max_rel_err <= 1e-9
        assert ties(step.end) == []
        sheet = step.end
    for n, p in pts.items():
        assert (p.u, p.v) == paper_before[n]
        # Each point is on the paper, and every face holding it puts it at one place in space.
        fs = faces_holding(sheet, p.uv)
        assert fs
        where = position(sheet, p)
        assert np.isfinite(where).all()
        for f in fs:
            ids, w = anchor(sheet, p.uv, f)
            assert np.allclose(sheet.positions[:, ids] @ w, where, atol=1e-7)
    return folded
