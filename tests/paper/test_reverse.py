"""Outside reverse folds by name (issue 5), and the rule that decides inside or outside.

Where the crease meets the flap's spine, at V, four creases meet: the spine toward the body, the
spine toward the tip and the crease in each layer. With beta the angle at V between the crease
and the body's spine, the sector angles round V are beta, 180 - beta, 180 - beta, beta. Folded
flat, the two creases round a strictly smallest angle fold opposite ways (big-little-big), so
beta < 90 makes the body's spine the odd crease (the tip wraps round the flap: outside),
beta > 90 the tip's spine (the tip goes between the layers: inside), and beta = 90 allows both.
Each test works its end positions out by hand as the mirror image of the tip in the crease.
"""

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import OrigamiError
from origami_repl.paper.compound import vertex_of
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from origami_repl.paper.sheet import edge_key
from stacks import face_named, mirror, pierced, stack_at, world_z

# The square folded in half along AC (B onto D): a two-layer triangle ACD whose spine is AC, tip
# A. S is a quarter of the way up the spine; P on the open edge DA, a quarter of the way down
# from D; Q the upper layer's point lying on P (paper (150, 0): B's edge folded onto D's); O the
# centre.
TRIANGLE = (
    "new 200", "point S on A C 1/4", "point P on D A 1/4", "point Q on A B 3/4", "point H mid D A",
    "point E mid A B", "point O cross A C B D", "diag B D",
)


def _crease(sheet, pts, a, b):
    return dict(sheet.creases)[edge_key(vertex_of(sheet, pts, a), vertex_of(sheet, pts, b))]


def _stride(step, frames):
    """The farthest any vertex moves from one frame to the next."""
    f = step.all_frames(frames=frames)
    return float(np.max(np.linalg.norm(np.diff(f, axis=0), axis=1)))


def _rigid_and_continuous(o):
    step = o.document.steps[-1]
    assert report(step.start, step.all_frames(frames=97)).max_rel_err <= 1e-9
    assert o.check()["max_edge_rel_err"] <= 1e-9
    # No jumps: with four times the frames every frame-to-frame move is about a quarter as long
    # (a jump would stay as long however many frames there are).
    assert _stride(step, 385) <= 0.3 * _stride(step, 97)
    return step


def test_outside_reverse_fold_of_a_triangles_corner():
    o = Origami().run(*TRIANGLE, "reverse outside S P")
    end, pts = o.document.sheet, o.document.points
    # By hand: the crease SP (2x + y = 150) meets the spine SC at 71.6 degrees, under 90: outside.
    # The tip ASP (with AEQ... above it) is mirrored in SP: A (0, 0) goes to (120, 60), past the
    # spine line y = x; E and H, both at (0, 100), to (40, 120); S, P, Q (on P) and the body stay.
    a2 = mirror((0, 0), (50, 50), (0, 150))
    assert np.allclose(a2, (120, 60))
    for names, where in (("A", a2), ("EH", mirror((0, 100), (50, 50), (0, 150))), ("S", (50, 50)),
                         ("PQ", (0, 150)), ("BD", (0, 200)), ("C", (200, 200))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    # Top to bottom: the upper layer's tip ASQ turned up over it, the upper layer SBCQ, the
    # lower layer SCDP, the lower layer's tip ASP turned down under it: tip, body, body, tip.
    z = world_z(end)
    asq, sbcq, scdp, asp = (face_named(end, pts, *f) for f in ("ASQ", "SBCQ", "SCDP", "ASP"))
    assert z[asq] > z[sbcq] > z[scdp] > z[asp]
    assert ties(end) == []
    # Where the turned tip lies over the body, the same from the paper's side: at x the upper
    # tip's paper point (x mirrored in SP, then in AC), the upper body's (x mirrored in AC),
    # the lower body's (x itself), the lower tip's (x mirrored in SP).
    x = np.array([170.0, 260.0]) / 3  # the middle of the turned tip's triangle S, P, A's place
    back = mirror(x, (50, 50), (0, 150))
    want = [back[::-1], x[::-1], x, back]
    assert all(np.allclose(g, w, atol=1e-6) for g, w in zip(stack_at(end, x), want, strict=True))
    # The tip's spine is reversed (the body's stays a valley); both layers crease outward.
    assert _crease(end, pts, "A", "S") == "M" and _crease(end, pts, "S", "C") == "V"
    assert _crease(end, pts, "S", "P") == "M" and _crease(end, pts, "S", "Q") == "M"
    step = _rigid_and_continuous(o)
    # The flap opens flat at the crease first (the first of three keys), then closes.
    assert np.allclose(step.poses(np.array([1 / 3]))[0][2], 0.0, atol=1e-9)
    assert step.info["keys"] == 3 and step.info["residual"] == 0.0


def test_outside_reverse_fold_of_a_folded_rectangles_corner():
    # A square folded in half along EF (x = 100, A and D over onto B and C): a two-layer flap,
    # spine EF, tip F's end. K three quarters up the spine, M the middle of the open edge BC; the
    # crease KM leans back from the tip (63.4 degrees to the spine KE): outside.
    o = Origami().run(
        "new 200", "point E mid A B", "point F mid D C", "point H mid D A", "point M mid B C",
        "point K on E F 3/4", "parallel E F", "reverse outside K M",
    )
    end, pts = o.document.sheet, o.document.points
    # By hand: the tip KMCF is mirrored in KM (x + 2y = 400): C and D (on C) go to (120, 40), F
    # to (60, 120), past the spine line x = 100; K, M and H (on M) stay.
    k, m = (100, 150), (200, 100)
    for names, where in (("CD", mirror((200, 200), k, m)), ("F", mirror((100, 200), k, m)), ("K", k),
                         ("MH", m), ("E", (100, 0)), ("AB", (200, 0))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    assert np.allclose(mirror((200, 200), k, m), (120, 40)) and np.allclose(mirror((100, 200), k, m), (60, 120))
    # Top to bottom: the upper layer's tip KFDH, the upper layer AEKH, the lower EBMK, its tip KMCF.
    z = world_z(end)
    kfdh, aekh, ebmk, kmcf = (face_named(end, pts, *f) for f in ("KFDH", "AEKH", "EBMK", "KMCF"))
    assert z[kfdh] > z[aekh] > z[ebmk] > z[kmcf]
    assert ties(end) == []
    _rigid_and_continuous(o)


@pytest.mark.parametrize("mode", ["inside", "outside"])
def test_a_crease_square_to_the_spine_takes_either_reverse_fold(mode):
    # SH is square to the spine AC (beta = 90): the tip folds back along the spine, A onto O,
    # E (the upper layer's end of the crease) onto H, whichever way it goes.
    o = Origami().run(*TRIANGLE, f"reverse {mode} S H")
    end, pts = o.document.sheet, o.document.points
    for names, where in (("AO", (100, 100)), ("EH", (0, 100)), ("S", (50, 50)), ("BD", (0, 200))):
        for n in names:
            assert np.allclose(o.point(n), [*where, 0], atol=1e-9), n
    z = world_z(end)
    ash, scdh, ase, sbce = (face_named(end, pts, *f) for f in ("ASH", "SCDH", "ASE", "SBCE"))
    if mode == "inside":  # bottom to top: body, tip, tip, body
        assert z[scdh] < z[ash] < z[ase] < z[sbce]
    else:  # top to bottom: tip, body, body, tip
        assert z[ase] > z[sbce] > z[scdh] > z[ash]
    assert ties(end) == []
    sense = "V" if mode == "inside" else "M"
    assert _crease(end, pts, "S", "H") == sense and _crease(end, pts, "S", "E") == sense
    assert _crease(end, pts, "A", "S") == "M" and _crease(end, pts, "S", "C") == "V"
    _rigid_and_continuous(o)


def test_inside_reverse_fold_along_a_crease_leaning_back_from_the_tip_is_refused():
    # SP meets the spine at 71.6 degrees: pushed between the layers, the tip (A's place
    # (120, 60) lies past the folded edge AC) would have to pass through the fold.
    o = Origami().run(*TRIANGLE)
    before = o.positions().copy()
    with pytest.raises(OrigamiError, match=r"inside reverse fold along SP: the crease meets the flap's folded edge at "
                       r"71\.6 degrees.*under 90.*\(reverse outside SP\)"):
        o.run("reverse inside S P")
    assert np.array_equal(before, o.positions()) and o.steps == 1


def test_the_piercing_check_finds_a_face_through_another():
    faces = ((0, 1, 2), (0, 3, 4))
    pos = np.array([[0, 0, 0], [10, 0, 0], [0, 10, 0], [2, 2, -5], [2, 3, 5]], dtype=float).T
    assert pierced(faces, pos) == [(1, 0, (3, 4))]
    pos[:, 3] = (2, 2, 1)  # both ends above the first triangle: touching at 0 only
    assert pierced(faces, pos) == []


@pytest.mark.parametrize("setup, fold", [
    (TRIANGLE, "reverse outside S P"), (TRIANGLE, "reverse outside S H"), (TRIANGLE, "reverse inside S H"),
    (("new 200", "point O cross A C B D", "point H mid D A", "diag B D"), "reverse inside O H"),
    (("new 200", "point E mid A B", "point F mid D C", "point M mid B C", "point K on E F 3/4", "parallel E F"), "reverse outside K M"),
])
def test_the_paper_never_passes_through_itself_on_the_way(setup, fold):
    # What makes an outside reverse fold outside: the tip's layers turn round the flap's, never
    # through them, in every one of 193 frames, the keys included.
    o = Origami().run(*setup, fold)
    step = o.document.steps[-1]
    for k, pos in enumerate(step.all_frames(frames=193)):
        assert pierced(step.start.faces, pos) == [], k


def test_outside_reverse_fold_along_a_pre_made_crease_ends_as_without_it():
    """The book's way: fold the tip over along the line and unfold (through both layers), then
    outside reverse fold along the crease made."""
    plain = Origami().run(*TRIANGLE, "reverse outside S P")
    book = Origami().run(*TRIANGLE, "parallel S P unfold", "reverse outside S P")
    assert np.allclose(plain.positions(), book.positions(), atol=1e-9)
    for name in "ABCDEHPQS":
        assert np.allclose(plain.point(name), book.point(name), atol=1e-9), name
    end, pts = book.document.sheet, book.document.points
    z = world_z(end)
    assert z[face_named(end, pts, "A", "S", "Q")] > z[face_named(end, pts, "S", "B", "C", "Q")] > z[face_named(end, pts, "S", "C", "D", "P")] > z[face_named(end, pts, "A", "S", "P")]
    _rigid_and_continuous(book)


# N a hair below H on the open edge: the crease SN is 5.7e-5 degrees off square to the spine.
ALL_BUT_SQUARE = "point N on D A 0.4999995"


@pytest.mark.parametrize("mode", ["inside", "outside"])
def test_a_crease_a_hair_off_square_is_refused_either_way(mode):
    # Strictly it takes only the outside fold, but its tip would lie within a hair of flat on
    # its layer long before the flap closes, too near to tell which side it came from.
    o = Origami().run(*TRIANGLE, ALL_BUT_SQUARE)
    before = o.positions().copy()
    with pytest.raises(OrigamiError, match=rf"{mode} reverse fold along SN: the crease is 5.7e-05 degrees off square .*"
                       "make the crease square to the folded edge"):
        o.run(f"reverse {mode} S N")
    assert np.array_equal(before, o.positions()) and o.steps == 1


def test_faces_left_unordered_by_an_all_but_square_crease_are_refused(monkeypatch):
    # Without the refusal up front (NEAR_SQUARE), the fold is made and its end state has the tip
    # and its layer lying on each other with no order between them: the check after the fold
    # sees that and refuses, naming the cause.
    import origami_repl.paper.reverse_path as reverse_path

    monkeypatch.setattr(reverse_path, "NEAR_SQUARE", reverse_path.SQUARE)
    o = Origami().run(*TRIANGLE, ALL_BUT_SQUARE)
    with pytest.raises(OrigamiError, match="5.7e-05 degrees off square"):
        o.run("reverse outside S N")
    monkeypatch.setattr("origami_repl.paper.traditional.check_layers_told", lambda *a: None)
    o.run("reverse outside S N")
    assert ties(o.document.sheet) != []


def test_a_crease_along_the_folded_edge_is_refused():
    # XY runs parallel to the spine AC (y = x + 50): it never meets it, so there is no corner to
    # reverse the tip about (that is a plain fold).
    o = Origami().run("new 200", "point X on A D 1/4", "point Y on D C 3/4", "diag B D")
    before = o.positions().copy()
    for mode in ("inside", "outside"):
        with pytest.raises(OrigamiError, match=f"the {mode} reverse fold along XY: the crease runs along the flap's folded edge"):
            o.run(f"reverse {mode} X Y")
    assert np.array_equal(before, o.positions()) and o.steps == 1
