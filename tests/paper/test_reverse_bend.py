"""The crane's neck and tail: inside reverse folds of the narrowed bird base's legs, whose spines
run on along the model's middle line to the paper's centre. Rigid paper cannot open the model
about that line (its front layers wrap it on both sides), so the paper bends beside the crease
(reverse_bend.py): checked here by the end state worked out by hand, the tip between the
halves, the bend undone at the end, the tip standing square to the model halfway, and the paper
unstretched and continuous in every frame."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import OrigamiError
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from stacks import departures, mirror, pierced

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
KITE = "0.259891532474145"  # PX/PQ: the leg's lower edge folded onto the middle line
NARROWED = (
    f"point X on R S {KITE}", f"point Y on S R {KITE}", f"point U on P Q {KITE}", f"point V on Q P {KITE}",
    "parallel A X flap R", "parallel A Y flap S", "flip", "parallel A U flap P", "parallel A V flap Q",
    "point K on A P 0.831491579260158", "point L on A U 0.8392405134440681",
    "point M on C S 0.831491579260158", "point N on C Y 0.8392405134440681", "frames 24",
)


def _faces_at(sheet, x):
    """Faces covering the flat model's point x (2,), top (nearest +z) first."""
    out = []
    for f, cyc in enumerate(sheet.faces):
        pos = sheet.positions[:2, list(cyc)].T
        d = np.roll(pos, -1, axis=0) - pos
        cross = d[:, 0] * (x[1] - pos[:, 1]) - d[:, 1] * (x[0] - pos[:, 0])
        if ((cross > -1e-6).all() or (cross < 1e-6).all()) and np.abs(cross).max() > 1e-6:
            out.append((float(sheet.layer[f] * sheet.face_normals[f, 2]), f))
    return [f for _, f in sorted(out, reverse=True)]


def _moved_faces(step):
    """Faces of the step's end with a vertex the step moved (the tip: the bent wedges return)."""
    n = step.start.vertex_count
    end = step.end
    moved = np.linalg.norm(end.positions[:, :n] - step.start.positions, axis=0) > 1e-6
    return [f for f, c in enumerate(end.faces) if any(v < n and moved[v] for v in c)]


def test_neck_inside_reverse_fold_ends_mirrored_in_its_crease_between_the_halves():
    o = Origami.from_session(SESSIONS / "bird_base.ori").run(*NARROWED)
    xa, xk, xl = o.point("A"), o.point("K"), o.point("L")
    o.run("reverse inside K L")
    step = o.document.steps[-1]
    # By hand: the tip turns over the crease KL, so the leg's corner A lands on its mirror image.
    assert np.allclose(o.point("A"), mirror(xa, xk, xl), atol=1e-9)
    end = step.end
    assert np.abs(end.positions[2]).max() < 1e-9  # lies flat: the bent wedges are closed again
    assert ties(end) == []
    # Inside: over a point of the reversed tip that the body covers too, the tip's layers lie
    # between body layers above and below (an outside fold would put them on top and bottom).
    tip = set(_moved_faces(step))
    probe = xk + 0.3 * (o.point("A") - xk)
    stack = _faces_at(end, probe[:2])
    kinds = ["tip" if f in tip else "body" for f in stack]
    assert "tip" in kinds and kinds[0] == "body" and kinds[-1] == "body"
    first, last = kinds.index("tip"), len(kinds) - 1 - kinds[::-1].index("tip")
    assert set(kinds[first : last + 1]) == {"tip"}  # the tip's layers stay together
    # The body (everything but the tip) is back where it was: the bent wedges closed again.
    moved = np.linalg.norm(end.positions - step.start.positions, axis=0) > 1e-9
    body = [f for f in range(end.face_count) if f not in tip]
    assert not any(moved[v] for f in body for v in end.faces[f] if not any(v in end.faces[t] for t in tip))
    # The paper never passes through itself: no layer leaves its stack through another, no
    # edge crosses a face in any frame.
    assert departures(step) == []
    assert all(pierced(step.start.faces, p) == [] for p in step.all_frames(frames=49))
    # Never stretched, in any frame, and no frame jumps.
    frames = step.all_frames(frames=97)
    assert report(step.start, frames).max_rel_err <= 1e-9
    assert np.max(np.linalg.norm(np.diff(frames, axis=0), axis=1)) < 12.0
    # Halfway the tip stands open flat, square to the model: its corner A is off the plane by
    # no more than the tip's half-width, its spine in the plane.
    mid = frames[48]
    va = int(np.flatnonzero(np.all(np.isclose(step.start.paper, o.document.points["A"].uv), axis=1))[0])
    assert abs(mid[2, va]) < 1e-9
    assert np.abs(mid[2]).max() > 10.0


def test_tail_folds_the_same_way_to_the_other_side():
    o = Origami.from_session(SESSIONS / "bird_base.ori").run(*NARROWED, "reverse inside K L")
    xc, xm, xn = o.point("C"), o.point("M"), o.point("N")
    o.run("reverse inside M N")
    assert np.allclose(o.point("C"), mirror(xc, xm, xn), atol=1e-9)
    # Neck and tail mirror each other in the model's middle line (x + y = 200 here).
    a, c = o.point("A"), o.point("C")
    assert np.allclose([200 - c[1], 200 - c[0]], a[:2], atol=1e-9)
    assert o.check()["max_edge_rel_err"] <= 1e-9
    assert ties(o.document.sheet) == []


def test_bent_reverse_fold_needs_a_crease_that_turns_the_tip_back():
    o = Origami.from_session(SESSIONS / "bird_base.ori").run(*NARROWED)
    steps = o.steps
    # Leaning back from the tip (U at the end of the open edge: 63 degrees on the body's side),
    # the tip could only wrap round the outside, which this model cannot open for: said so,
    # with what works instead, and without suggesting `reverse outside`.
    with pytest.raises(OrigamiError) as refused:
        o.run("reverse inside K U")
    message = str(refused.value)
    assert "63" in message and "takes an outside reverse fold" in message
    assert "Lean the crease toward the tip instead (over 90 degrees" in message
    assert "reverse outside" not in message
    assert o.steps == steps
    # ... and `reverse outside` on this model says plainly that it is not built.
    with pytest.raises(OrigamiError, match="built for inside reverse folds only"):
        o.run("reverse outside K U")
    assert o.steps == steps
    # A crease square to the folded edge (W at 0.9 of AU: KW is square to KA) would fold the tip
    # straight back over the bending paper: refused, the model unchanged.
    o = Origami.from_session(SESSIONS / "bird_base.ori").run(*NARROWED, "point W on A U 0.9")
    steps = o.steps
    with pytest.raises(OrigamiError, match="square to the flap's folded edge"):
        o.run("reverse inside K W")
    assert o.steps == steps
    # A hair off square (0.032 degrees, on the tip's side or back) is refused as all but
    # square, not as leaning back.
    for t in ("0.8999", "0.9001"):
        o = Origami.from_session(SESSIONS / "bird_base.ori").run(*NARROWED, f"point W on A U {t}")
        with pytest.raises(OrigamiError, match="0.032 degrees off square") as refused:
            o.run("reverse inside K W")
        assert "outside" not in str(refused.value)


def test_the_frames_asked_together_are_each_frame_asked_alone(monkeypatch):
    # A bent reverse fold's Path hands a leg all its frames at once (at_many); each must be the
    # lone frame at(t) to the last bit (zeros' signs too), the keys of the steps after it hang on
    # the end state and the layer order on the frame just before it.
    from origami_repl.paper import reverse_bend, traditional

    made = []
    real = reverse_bend.bent_reverse

    def recording(*args, **kwargs):
        out = real(*args, **kwargs)
        made.append(out[1])
        return out

    monkeypatch.setattr(traditional, "bent_reverse", recording)
    from origami_repl.language.interpreter import Interpreter

    Interpreter(base_dir=SESSIONS).load_file(SESSIONS / "crane.ori")
    assert made and all(path.many is not None for path in made)
    t = np.concatenate([np.linspace(0.0, 1.0, 25), [0.98, 1.0 / 3.0, 0.5, 1e-9]])
    for path in made:
        together = path.many(t)
        for i, ti in enumerate(t):
            alone = path.positions(float(ti))
            np.testing.assert_array_equal(together[i], alone)
            np.testing.assert_array_equal(np.signbit(together[i]), np.signbit(alone))
