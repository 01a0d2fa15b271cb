"""The rabbit-ear fold by name (issue 5), on the smallest examples a book starts from: the end
positions and the layer order against values worked out by hand, the crease pattern checked
against Maekawa's and Kawasaki's theorems, and the paper unstretched and moving continuously in
every frame.

The minimal example is the square's half triangle ABC (A = (0, 0), B = (200, 0), C = (200, 200),
right-angled at B), the other half ACD held. By hand, with s = sqrt 2:
- the inradius is r = (|AB| + |BC| - |AC|) / 2 = 200 - 100 s, so the incenter is I = (100 s, r);
- the incircle touches BA at T = (100 s, 0), BC at E = (200, r) and AC at F = (100, 100);
  |BT| = |BE| = r (ITBE is a square: the angle at B is right);
- the bisectors meet the far sides at X = (200, 200 (s - 1)) on BC and Y = (200 - 200 (s - 1), 0)
  on BA, and cross at I;
- the sectors at I are AIC = 135, CIB = 112.5, BIT = 45 and TIA = 67.5 degrees.
Laid toward A: ATI turns over AI (T onto F), CBI turns over CI (E onto F, B onto the line CA at
|CB| = 200 from C), and the ear TBI, turned back over IT, lies on the A side with B at
(200 - 100 s, 200 - 100 s): on AC, r from F toward A. Seen from above over the ear's place FBI
the layers are: CBI (the C flap runs on into the ear's upper layer, there is no crease along
IE), the ear TBI, the A flap ATI, the half that stays.
"""

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import OrigamiError
from origami_repl.paper.compound import vertex_of
from origami_repl.paper.layers import ties
from origami_repl.paper.sheet import edge_key
from stacks import stack_at

S2 = np.sqrt(2.0)
R = 200 - 100 * S2  # the inradius
# The named points of the by-hand values, on the flat square before the fold.
HALF = "0.29289321881345254"  # |BT| / |BA| = 1 - sqrt2 / 2
BISECT = "0.41421356237309504880"  # |BX| / |BC| = tan 22.5 degrees
POINTS = (
    f"point T on B A {HALF}", f"point E on B C {HALF}", "point F mid A C",
    f"point X on B C {BISECT}", f"point Y on B A {BISECT}", "point I cross A X C Y",
)
TRIANGLE = ("new 200", *POINTS)


def mirror(x, p, q):
    """x (2,) mirrored in the line through p and q."""
    x, p, q = (np.asarray(v, dtype=float) for v in (x, p, q))
    u = (q - p) / np.linalg.norm(q - p)
    r = x - p
    return p + 2 * (r @ u) * u - r


A, B, C, D = (0, 0), (200, 0), (200, 200), (0, 200)
I, T, E, F = (100 * S2, R), (100 * S2, 0), (200, R), (100, 100)
B_END = (200 - 100 * S2, 200 - 100 * S2)
# Inside the ear's place FBI (its centre): every layer of the triangle lies there.
IN_EAR = (np.array(F) + np.array(B_END) + np.array(I)) / 3


def _at(o, name, where):
    assert np.allclose(o.point(name), [*where, 0], atol=1e-9), (name, o.point(name))


def _unstretched_and_continuous(o, frames=97):
    step = o.document.steps[-1]
    fr = step.all_frames(frames=frames)
    from origami_repl.paper.isometry import report

    assert report(step.start, fr).max_rel_err <= 1e-9
    assert o.check()["max_edge_rel_err"] <= 1e-9
    # Root continuity: no vertex moves more than twice its median frame-to-frame move.
    moves = np.linalg.norm(np.diff(fr, axis=0), axis=1)
    med = np.median(moves, axis=0)
    assert (moves <= 2.0 * med[None] + 1e-9).all()
    return step


def _senses_at(sheet, pts, centre="I"):
    """{the far end's paper point (rounded): 'V'/'M'} of the creases folded flat at a named point."""
    vi = vertex_of(sheet, pts, centre)
    out = {}
    for e, a in sheet.settled_fold_angles().items():
        if vi in e and abs(abs(a) - 180) < 1e-6:
            other = e[0] if e[1] == vi else e[1]
            out[tuple(np.round(sheet.paper[other], 6))] = dict(sheet.creases)[e]
    return out


def test_rabbit_ear_of_the_squares_half_toward_a():
    o = Origami().run(*TRIANGLE, "rabbit A B C")
    end, pts = o.document.sheet, o.document.points
    # The end positions worked out above; X (in the C flap) turns over CI onto CA, |CX| =
    # 400 - 200 s from C; Y (in the A flap) over AI onto AC, |AY| = 400 - 200 s from A.
    x_end, y_end = (400 - 200 * S2,) * 2, (200 * S2 - 200,) * 2
    for name, where in (("A", A), ("C", C), ("D", D), ("I", I), ("F", F), ("T", F), ("E", F), ("B", B_END),
                        ("X", x_end), ("Y", y_end)):
        _at(o, name, where)
    # The layers over the ear's place, top first: CBI (mirrored in CI), the ear (mirrored in AI
    # with the A flap, then back in IT), the A flap ATI (mirrored in AI), the half that stays.
    want = [mirror(IN_EAR, C, I), mirror(mirror(IN_EAR, A, I), I, T), mirror(IN_EAR, A, I), IN_EAR]
    got = stack_at(end, IN_EAR)
    assert len(got) == 4 and all(np.allclose(g, w, atol=1e-9) for g, w in zip(got, want))
    # Over the A flap beside the ear: the flap, then the half that stays; over the C flap likewise.
    for x, flap in (((60.0, 40.0), mirror((60, 40), A, I)), ((150.0, 120.0), mirror((150, 120), C, I))):
        got = stack_at(end, np.array(x))
        assert len(got) == 2 and np.allclose(got[0], flap) and np.allclose(got[1], x)
    assert ties(end) == []
    _unstretched_and_continuous(o)


def test_crease_pattern_at_the_incenter_is_three_valleys_and_a_mountain_and_folds_flat():
    o = Origami().run(*TRIANGLE, "rabbit A B C")
    end, pts = o.document.sheet, o.document.points
    senses = _senses_at(end, pts)
    key = lambda p: tuple(np.round(p, 6))
    # AI and CI (the bisectors) and BI (the ear's spine) valley, IT mountain: Maekawa 3 - 1.
    assert senses == {key(A): "V", key(C): "V", key(B): "V", key(T): "M"}
    # Kawasaki: the sectors between those creases on the flat sheet, in turn round I, alternate
    # to 180 degrees either way (AIC + BIT = CIB + TIA).
    at = end.paper[vertex_of(end, pts, "I")]
    ang = sorted(np.degrees(np.arctan2(q[1] - at[1], q[0] - at[0])) % 360 for q in senses)
    sectors = np.diff(ang + [ang[0] + 360])
    assert np.allclose(sorted(sectors), [45, 67.5, 112.5, 135])
    assert np.isclose(sectors[0] + sectors[2], 180) and np.isclose(sectors[1] + sectors[3], 180)
    # The paper remembers those four creases and no others (the line BI runs on beyond I across
    # the half that stays only as an uncreased split, drawn nowhere).
    assert sorted(end.creases.values()) == ["M", "V", "V", "V"]


def test_the_ear_rises_on_the_way_about_a_still_incenter():
    o = Origami().run(*TRIANGLE, "frames 9", "rabbit A B C")
    n = o.steps
    heights = [o.point("B", step=n, frame=j)[2] for j in range(1, 10)]
    # B leaves the table toward the viewer, rises and comes down on the A side.
    assert heights[0] == 0 and heights[-1] == pytest.approx(0, abs=1e-9)
    assert all(h > 10 for h in heights[1:-1])
    # Half way the ear stands up between the flaps: B higher than either flap's corner T or E.
    b, t, e = (o.point(name, step=n, frame=5) for name in "BTE")
    assert b[2] > max(t[2], e[2]) > 0
    # The four creases meet at I, which never moves: every region turns about it.
    for j in range(1, 10):
        assert np.allclose(o.point("I", step=n, frame=j), [*I, 0], atol=1e-9)


def test_toward_c_is_the_mirror_image_in_the_triangles_axis():
    # ABC is symmetric in the line BF (x + y = 200); laid toward C the ear is toward A's mirror.
    a = Origami().run(*TRIANGLE, "rabbit A B C")
    c = Origami().run(*TRIANGLE, "rabbit A B C toward C")
    _at(c, "B", mirror(B_END, B, F))  # (100 s, 100 s): on AC, r from F toward C
    partner = dict(A="C", C="A", T="E", E="T", X="Y", Y="X", I="I", F="F", B="B", D="D")
    for n, m in partner.items():
        assert np.allclose(c.point(n)[:2], mirror(a.point(m)[:2], B, F), atol=1e-9), n
    senses = _senses_at(c.document.sheet, c.document.points)
    key = lambda p: tuple(np.round(p, 6))
    assert senses == {key(A): "V", key(C): "V", key(B): "V", key(E): "M"}
    m = mirror(IN_EAR, B, F)  # the ear's place now: the C flap's side
    want = [mirror(m, A, I), mirror(mirror(m, C, I), I, E), mirror(m, C, I), m]
    got = stack_at(c.document.sheet, m)
    assert len(got) == 4 and all(np.allclose(g, w, atol=1e-9) for g, w in zip(got, want))
    _unstretched_and_continuous(c)


def test_rabbit_ear_of_a_two_layer_triangle():
    # The square folded in half along AC, colour outside (D behind onto B), then the rabbit ear
    # through both layers at once: sessions/rabbit_ear.ori.
    o = Origami().run(*TRIANGLE, "diag D B mountain", "rabbit A B C")
    end = o.document.sheet
    for name, where in (("A", A), ("C", C), ("I", I), ("T", F), ("E", F), ("B", B_END), ("D", B_END)):
        _at(o, name, where)
    # The layer behind is the half ACD, lying mirrored in AC: the paper point of that layer at x
    # is the front layer's mirrored in AC, (u, v) -> (v, u).
    behind = lambda p: np.asarray(p)[::-1]
    front_flap, ear, near_flap = mirror(IN_EAR, C, I), mirror(mirror(IN_EAR, A, I), I, T), mirror(IN_EAR, A, I)
    # Each flap is the two layers turned over together, so its order reverses: the C flap's
    # behind-layer on top of its front layer; the ear, turned twice, keeps front over behind; the
    # A flap, turned once, behind over front; then the two layers that stay, front over behind.
    want = [behind(front_flap), front_flap, ear, behind(ear), behind(near_flap), near_flap, IN_EAR, behind(IN_EAR)]
    got = stack_at(end, IN_EAR)
    assert len(got) == 8 and all(np.allclose(g, w, atol=1e-9) for g, w in zip(got, want))
    assert ties(end) == []
    # Each layer's creases take the sense the motion gives its own front: the front layer's are
    # the single layer's, the layer behind (its front facing down) has each one reversed.
    pts = o.document.points
    vi = vertex_of(end, pts, "I")
    crease_lines = {}
    for e, s in end.creases.items():
        if vi in e:
            other = e[0] if e[1] == vi else e[1]
            crease_lines[tuple(np.round(end.paper[other], 6))] = s
    key = lambda p: tuple(np.round(p, 6))
    assert crease_lines == {key(A): "V", key(C): "V", key(B): "V", key(T): "M"}
    behind_i = [v for v in range(end.vertex_count) if np.allclose(end.paper[v], behind(I))]
    assert len(behind_i) == 1
    behind_lines = {}
    for e, s in end.creases.items():
        if behind_i[0] in e:
            other = e[0] if e[1] == behind_i[0] else e[1]
            behind_lines[tuple(np.round(end.paper[other], 6))] = s
    assert behind_lines == {key(A): "M", key(C): "M", key(D): "M", key(behind(T)): "V"}
    _unstretched_and_continuous(o)


def test_the_session_is_the_two_layer_example():
    from pathlib import Path

    session = Path(__file__).resolve().parents[2] / "sessions" / "rabbit_ear.ori"
    o = Origami.from_session(session)
    assert [s.kind for s in o.document.steps] == ["fold", "rabbit"]
    for name, where in (("A", A), ("C", C), ("B", B_END), ("D", B_END)):
        _at(o, name, where)


def test_along_pre_made_bisector_creases_ends_the_same_and_never_bends_them():
    # A book may crease the bisectors first (fold and unfold). They run on beyond I across the
    # far flap and the ear; paper joined only by distances could bend there, rigid regions don't.
    made = ("parallel A X unfold", "parallel C Y unfold")
    pre = Origami().run(*TRIANGLE, *made, "rabbit A B C")
    plain = Origami().run(*TRIANGLE, "rabbit A B C")
    for n in "ABCDTEFIXY":
        assert np.allclose(pre.point(n), plain.point(n), atol=1e-9), n
    step = pre.document.steps[-1]
    start = step.start
    still = [e for e, a in step.end.fold_angles().items() if abs(a) < 1e-9]
    assert any(e in start.creases for e in still)  # the pre-made creases beyond I are among them
    for frame in step.all_frames(frames=33):
        ang = start.fold_angles(frame)
        assert max(abs(ang[e]) for e in still) < 1e-9
    assert ties(pre.document.sheet) == []
    _unstretched_and_continuous(pre)


@pytest.mark.parametrize(
    "setup, line, words, subject",
    [
        (("point M mid A B",), "rabbit A M B", "A, M and B lie on one line; a rabbit ear needs a triangle", "B"),
        ((), "rabbit A A C", "a rabbit ear needs a triangle of three different points", "A"),
        ((), "rabbit A B C toward B", "the ear can lie toward A or C, the triangle's other corners, not B", "B"),
        ((), "rabbit A B Q", "unknown point 'Q'", "Q"),
        # The sides at the ear must be edges of the paper: beyond BO it runs on and would tear.
        (("point O cross AC BD",), "rabbit A B O", "would tear the paper: the triangle's flap is joined to the paper beyond BO", "B"),
        ((), "rabbit A C D", "the paper runs on beyond CA, so no flap lies inside the triangle", "C"),
        # B stands up off the table: A, B and D are not on one flat layer.
        (("diag B D 90",), "rabbit A B D", "A, B and D do not lie on one flat layer of the paper", "A"),
        # Folded in half, the upper layer's corner then stood up: that layer is joined to paper
        # off the table, so it stays, and it lies over the lower layer's flaps.
        (("diag D B", "point P on B A 1/4", "point Q on B C 1/4", "parallel P Q 90 flap D"), "rabbit A B C",
         "a layer lies over the triangle's flap and would be passed through", None),
    ],
)
def test_bad_rabbit_ear_is_refused_with_its_words_and_changes_nothing(setup, line, words, subject):
    o = Origami().run("new 200", *setup)
    doc = o.document
    with pytest.raises(OrigamiError) as info:
        o.run(line)
    assert words in str(info.value)
    if subject is not None:
        assert info.value.subject == subject
    assert o.document is doc  # the document as it was: sheet, points, steps, settings


@pytest.mark.parametrize("line, caret", [
    ("rabbit A B C toward B", "                    ^"),  # the word after `toward`, not the ear
    ("rabbit A B A", "           ^"),  # the second A, the one repeated
    ("rabbit A A C", "         ^"),
])
def test_a_refused_rabbit_ear_points_at_the_word_at_fault(line, caret):
    with pytest.raises(OrigamiError) as e:
        Origami().run(line)
    assert str(e.value).splitlines()[:2] == [line, caret]
