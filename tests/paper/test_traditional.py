"""The traditional folds by name, each on a minimal example: the end positions and the layer
order against values worked out by hand, and the paper unstretched in every frame."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import OrigamiError
from origami_repl.paper.compound import vertex_of
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from origami_repl.paper.sheet import edge_key
from stacks import face_named, stack_at, world_z

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"

# The square folded in half along AC (B onto D): a two-layer triangle ACD whose spine is AC.
TRIANGLE = ("new 200", "point O cross AC BD", "point H mid D A", "point E mid A B", "diag B D")
# The paper's 3 x 3 grid (sessions/fig6_squash.ori), folded in half with the centre line creased.
GRID = (
    "new 200 corners A I G E", "point F mid A I", "point B mid I G", "point H mid G E",
    "point D mid E A", "point C cross AG IE", "parallel HF unfold", "parallel BD move E",
)


def _unstretched(o, frames=97):
    step = o.document.steps[-1]
    rep = report(step.start, step.all_frames(frames=frames))
    assert rep.max_rel_err <= 1e-9
    assert o.check()["max_edge_rel_err"] <= 1e-9
    return step


def _crease(sheet, pts, a, b):
    return dict(sheet.creases)[edge_key(vertex_of(sheet, pts, a), vertex_of(sheet, pts, b))]


def test_inside_reverse_fold_of_a_triangles_corner():
    o = Origami().run(*TRIANGLE, "reverse inside O H")
    end, pts = o.document.sheet, o.document.points
    # By hand: the tip (AOH below, AEO above it) is mirrored in the line OH: A goes to D's
    # place, E onto H; the rest stays (B lies on D since the first fold).
    for names, where in (("ABD", (0, 200)), ("EH", (0, 100)), ("O", (100, 100)), ("C", (200, 200))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    # Bottom to top: the lower layer HOCD, its tip AOH turned in, the upper layer's tip AEO, the
    # upper layer EBCO: the tip lies between the layers.
    z = world_z(end)
    hocd, aoh, aeo, ebco = (face_named(end, pts, *f) for f in ("HOCD", "AOH", "AEO", "EBCO"))
    assert z[hocd] < z[aoh] < z[aeo] < z[ebco]
    assert ties(end) == []
    # The spine beyond the crease is reversed; both layers crease toward the inside.
    assert _crease(end, pts, "A", "O") == "M" and _crease(end, pts, "O", "C") == "V"
    assert _crease(end, pts, "O", "H") == "V" and _crease(end, pts, "O", "E") == "V"
    step = _unstretched(o)
    # The flap opens flat at the crease on the way (rigid paper has no other path; the first of
    # the step's three keys), then closes.
    opened = step.poses(np.array([1 / 3]))[0]
    assert np.allclose(opened[2], 0.0, atol=1e-9)
    assert step.info["residual"] <= 1e-10 and step.info["keys"] == 3


def test_outside_reverse_fold_a_single_crease_corner_cannot_make_is_refused():
    # At O four creases meet: OC (the body's spine), OH, OA, OE, with angles 135, 45, 45, 135
    # between them. Folded flat, the two creases round a narrowest angle must fold opposite
    # ways (big-little-big), so OA is the odd one out: the inside reverse fold. The outside one
    # would make OC the odd one, and its tip's folded edge OD would have to cut through the
    # flap's layers, rigid paper or not. Refused with that reason, the model unchanged.
    o = Origami().run(*TRIANGLE)
    before = o.positions().copy()
    with pytest.raises(OrigamiError, match=r"outside reverse fold along OH: the crease meets the flap's folded edge at 135 "
                       r"degrees.*over 90.*This crease takes an inside reverse fold \(reverse inside OH\)"):
        o.run("reverse outside O H")
    assert np.array_equal(before, o.positions()) and o.steps == 1


def test_squash_fold_of_the_papers_grid():
    o = Origami().run(*GRID, "squash B F")
    end, pts = o.document.sheet, o.document.points
    # By hand (the paper's Figs. 6-8): C stays; B, the spine's end, lands on F; G, the top
    # layer's corner, turns over to A; the crease CI|CG is the bisector of B and F.
    for names, where in (("BHF", (100, 0)), ("GAE", (0, 0)), ("I", (200, 0)), ("C", (100, 100)), ("D", (0, 100))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    z = world_z(end)
    afcd, dche, cgh, cbg = (face_named(end, pts, *f) for f in ("AFCD", "DCHE", "CGH", "CBG"))
    cfi, cib = face_named(end, pts, "C", "F", "I"), face_named(end, pts, "C", "I", "B")
    # Left: the two layers of the half that stayed, then the top layer's wedges turned over,
    # the spine's side CBG on top. Right: the lower layer, its wedge CIB folded onto it.
    assert z[afcd] < z[dche] < z[cgh] < z[cbg]
    assert z[cfi] < z[cib]
    assert ties(end) == []
    _unstretched(o)


def test_squash_by_name_ends_as_the_papers_compound_form():
    lines = [l for l in open(SESSIONS / "fig6_squash.ori").read().splitlines() if l and not l.startswith("#")]
    ref = Origami().run(*lines)
    named = Origami().run(*lines[:-1], "squash B F")
    assert np.allclose(ref.positions(), named.positions(), atol=1e-9)
    assert np.array_equal(ref.document.sheet.layer, named.document.sheet.layer)


def test_squash_needs_the_end_of_a_spine():
    o = Origami().run(*GRID)
    with pytest.raises(OrigamiError, match="must be the end of a flap's folded edge"):
        o.run("squash I F")


# The pre-creased preliminary base (front layer EBFO, corners at B's place), P and Q on its
# folded edges OE and OF where the kite creases from B meet them (|EP| = (sqrt 2 - 1) |EO|).
KITE = "0.41421356237309504880"
PRELIMINARY = (
    "point E mid A B", "point F mid B C", "point G mid C D", "point H mid D A", "point O cross AC BD",
    "diag B D unfold", "parallel EG mountain unfold", "parallel FH mountain unfold", "collapse fix E",
    f"point P on E O {KITE}", f"point Q on F O {KITE}",
)




def test_petal_fold_of_a_preliminary_bases_front_flap():
    o = Origami().run(*PRELIMINARY, "petal B P Q")
    r2 = np.sqrt(2.0)
    m = (200 - 100 / r2, 100 / r2)  # where the kite fold puts E: on the middle line, |BM| = |BE|
    # By hand: B turns over the crease PQ to the far side of O (its mirror in PQ); the side
    # corners E and F meet at M on the middle line; the corners behind stay where they were.
    for names, where in (("B", (200 - 100 * r2, 100 * r2)), ("EF", m), ("ACD", (200, 0)), ("O", (100, 100)),
                         ("H", (100, 0)), ("G", (200, 100)), ("P", (100, 100 * (r2 - 1))), ("Q", (300 - 100 * r2, 100))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    end = o.document.sheet
    assert ties(end) == []
    # Above the middle (between O and M, left of the middle line): the side triangle PEB of the
    # front layer on top, its raw edge EB on the middle line, then the petal PBQ turned over, the
    # front layer's top OPQ where it was, and the layer behind (OAE), its part PEA gone forward.
    x = np.array([105.0, 80.0])
    top = stack_at(end, x)
    def inside(uv, *tri):  # uv strictly inside the counter-clockwise triangle tri
        edges = [(np.subtract(tri[(k + 1) % 3], tri[k]), np.subtract(uv, tri[k])) for k in range(3)]
        return all(a[0] * b[1] - a[1] * b[0] > 0 for a, b in edges)

    p, q = (100, 100 * (r2 - 1)), (300 - 100 * r2, 100)
    assert inside(top[0], p, (100, 0), (200, 0))  # PEB
    assert inside(top[1], p, (200, 0), q)  # the petal PBQ
    assert np.allclose(top[2], x)  # OPQ, unmoved
    assert inside(top[3], (100, 100), (0, 0), (100, 0))  # OAE's part OAP
    # Below the middle: the side layer's part PEA came forward over the rest of that layer.
    low = stack_at(end, np.array([140.0, 40.0]))
    assert inside(low[0], p, (0, 0), (100, 0)) and inside(low[1], (100, 100), (0, 0), p)
    step = _unstretched(o)
    assert step.info["residual"] <= 1e-10 and step.info["keys"] == 6


def test_a_flat_folds_sense_is_read_off_the_layers_not_the_rounding():
    # After the petal fold, four folded-flat creases meet at P. Their normals are opposite, so
    # the angle alone reads +180 or -180 by rounding (here two and two, which Maekawa refuses
    # and which sent the next fold's seed the long way round); the layers say which it is.
    o = Origami().run(*PRELIMINARY, "petal B P Q", "flip")
    sheet, pts = o.document.sheet, o.document.points
    vp = vertex_of(sheet, pts, "P")
    settled = sheet.settled_fold_angles()
    flat = [e for e in settled if vp in e and abs(abs(settled[e]) - 180) < 1e-6]
    assert len(flat) == 4
    for e in flat:
        assert ("V" if settled[e] > 0 else "M") == dict(sheet.creases)[e]
    assert sorted(np.sign(settled[e]) for e in flat) == [-1, -1, -1, 1]


# The kite: the square's edges AB and AD folded to the diagonal AC, then the kite folded in half
# along AC (mountain). A narrow four-layer flap, tip A: in each half the kite flap lies folded
# on the layer it came from, the spine AC joins the halves.
KITE = (
    "new 200", "diag B D unfold", "point X on B C 0.41421356237309504880", "point Y on D C 0.41421356237309504880",
    "parallel A X move B", "parallel A Y move D", "parallel A C mountain move X",
    "point K on A C 0.35", "point L on A Y 0.4301",
)


def test_inside_reverse_fold_of_a_narrowed_flap_keeps_its_narrowing_folds():
    o = Origami().run(*KITE)
    before = o.document.sheet
    pts = o.document.points
    narrowing = [edge_key(vertex_of(before, pts, "A"), vertex_of(before, pts, n)) for n in "XY"]
    senses = {e: before.settled_fold_angles()[e] for e in narrowing}
    xk, xl, xa = (o.point(n) for n in "KLA")
    o.run("frames 24", "reverse inside K L")
    step = _unstretched(o)
    # By hand: the tip turns over the crease KL, so A lands at its mirror image in that line.
    u = (xl - xk) / np.linalg.norm(xl - xk)
    r = xa - xk
    want = xk + 2 * (r @ u) * u - r
    assert np.allclose(o.point("A"), want, atol=1e-9)
    assert abs(o.point("A")[2]) < 1e-9 and abs(o.point("B")[2]) < 1e-9
    # The kite flaps turn over with their halves: the folds along AX and AY (split by the crease,
    # the part beyond it is still on A's line) keep their sense; the spine beyond the crease is reversed.
    end = step.end
    va = vertex_of(end, pts, "A")
    cross = lambda p, q: p[0] * q[1] - p[1] * q[0]
    checked = 0
    for e, a in end.settled_fold_angles().items():
        if va in e and abs(abs(a) - 180) < 1e-6:
            other = e[0] if e[1] == va else e[1]
            for n, key in zip("XY", narrowing):
                if abs(cross(end.paper[other] - end.paper[va], pts[n].uv - end.paper[va])) < 1e-6:
                    assert np.sign(a) == np.sign(senses[key])
                    checked += 1
    assert checked == 2
    # Rigid faces open the flap's spine flat on the way (the whole kite opens about AC, keeping
    # its flaps), then close it with the tip reversed; no frame jumps.
    frames = step.all_frames(frames=97)
    jumps = np.max(np.linalg.norm(np.diff(frames, axis=0), axis=1))
    assert jumps < 25.0
    # The tip lies between the halves: inside, not wrapped round them.
    z = world_z(end)
    tip = [f for f, c in enumerate(end.faces) if va in c]
    others = [f for f in range(end.face_count) if f not in tip]
    body_at_k = [f for f in others if vertex_of(end, pts, "K") in end.faces[f]]
    assert min(z[body_at_k]) < min(z[tip]) and max(z[tip]) < max(z[body_at_k])


def test_petal_fold_along_pre_made_kite_creases_ends_as_without_them():
    """The book's way (issue 8): kite-fold the front flap's edges to the centre line and unfold,
    fold the top down and unfold, then petal-fold along those creases: the same flat state."""
    kites = ("parallel B P flap E unfold", "parallel B Q flap F unfold", "parallel P Q flap O unfold")
    base = Origami().run(*PRELIMINARY)
    pre_creased = Origami().run(*PRELIMINARY, *kites)
    before, after = base.document.sheet.creases, pre_creased.document.sheet.creases
    assert len(after) > len(before)  # the kite and top creases are in the paper now ...
    assert np.allclose(pre_creased.positions()[:, : base.document.sheet.vertex_count], base.positions())  # ... lying flat
    pre_creased.run("petal B P Q")
    plain = Origami().run(*PRELIMINARY, "petal B P Q")
    for n in "ABCDEFGHOPQ":
        assert np.allclose(pre_creased.point(n), plain.point(n), atol=1e-9), n
    assert ties(pre_creased.document.sheet) == []
    assert pre_creased.check()["max_edge_rel_err"] <= 1e-9
