"""The paper's basic folds (section 4.2): Fig. 4's parallel fold, Fig. 5's diagonal fold, and
Fig. 2's counterexample for linear interpolation (eq. 1) against conditional (eq. 9)."""

import numpy as np
import pytest

from origami_repl.paper.folds import FoldSpec, basic_fold, turn_over
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import overlapping_pairs
from origami_repl.paper.motion import LINEAR
from origami_repl.paper.points import point_on, position

SIZE = 200.0


def _fig4(square, frames=7):
    sheet, pts = square
    pts = dict(pts)
    pts["E"] = point_on(sheet, pts, "E", "A", "B", 0.5)
    pts["F"] = point_on(sheet, pts, "F", "D", "C", 0.5)
    step = basic_fold(sheet, pts, FoldSpec("parallel", "E", "F"), frames)
    return step, pts


def _track(step, pts, name, frames):
    return np.array([position(step.start, pts[name], f) for f in frames])


def test_fig4_parallel_fold_keeps_eqs_3_to_6_in_every_frame(square):
    step, pts = _fig4(square)
    frames = step.all_frames()
    a, d, e, f = (_track(step, pts, n, frames) for n in "ADEF")
    assert np.allclose(np.linalg.norm(a - e, axis=1), SIZE / 2, atol=1e-9)  # eq. 3
    assert np.allclose(np.linalg.norm(d - f, axis=1), SIZE / 2, atol=1e-9)  # eq. 3
    assert np.allclose(np.linalg.norm(a - d, axis=1), SIZE, atol=1e-9)  # eq. 4
    ef = f - e
    assert np.allclose(np.einsum("ij,ij->i", a - e, ef), 0.0, atol=1e-9)  # eq. 5
    assert np.allclose(np.einsum("ij,ij->i", d - f, ef), 0.0, atol=1e-9)  # eq. 6
    # eqs. 7, 8: x_a = x_E - l1 cos(phi), z_a = l1 sin(phi), phi = (i-1)/(n-1) pi (eq. 9)
    phi = np.linspace(0, np.pi, 7)
    assert np.allclose(a[:, 0], SIZE / 2 - SIZE / 2 * np.cos(phi), atol=1e-9)
    assert np.allclose(a[:, 2], SIZE / 2 * np.sin(phi), atol=1e-9)
    # At the end A and D lie where the fold maps them: onto B and C (rectangle EBCF).
    assert np.allclose(a[-1], [SIZE, 0, 0], atol=1e-9)
    assert np.allclose(d[-1], [SIZE, SIZE, 0], atol=1e-9)


def test_fig5_diagonal_fold_lands_a_on_c_through_the_height_of_am(square):
    sheet, pts = square
    step = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 9)
    frames = step.all_frames()
    a = _track(step, pts, "A", frames)
    assert np.allclose(a[-1], position(step.end, pts["C"]), atol=1e-9)
    m = np.array([SIZE / 2, SIZE / 2, 0.0])
    # eq. 10 at phi = pi/2: a = M + |a0 - M| z
    assert np.allclose(a[4], m + np.array([0, 0, np.linalg.norm(a[0] - m)]), atol=1e-9)
    # The crease is BD: B and D never move.
    assert np.allclose(_track(step, pts, "B", frames), [SIZE, 0, 0])
    assert np.allclose(_track(step, pts, "D", frames), [0, SIZE, 0])


def test_valley_lands_on_top_and_mountain_underneath(square):
    sheet, pts = square
    for sense, above in (("valley", True), ("mountain", False)):
        step = basic_fold(sheet, pts, FoldSpec("diag", "A", "C", sense=sense), 5)
        mid = position(step.start, pts["A"], step.frame(3))
        assert (mid[2] > 0) == above
        (f, g, s), = overlapping_pairs(step.end)
        flap = f if 0 in step.end.faces[f] else g
        z_order = step.end.layer * step.end.face_normals[:, 2]
        assert (z_order[flap] > z_order[1 - flap]) == above
        assert set(step.end.creases.values()) == {"V" if above else "M"}


def test_fig2_linear_interpolation_shrinks_a_pose_change_conditional_keeps_it(square):
    step, pts = _fig4(square)
    lin = step.all_frames(LINEAR)
    cond = step.all_frames()
    ae_lin = np.linalg.norm(_track(step, pts, "A", lin) - _track(step, pts, "E", lin), axis=1)
    ae_cond = np.linalg.norm(_track(step, pts, "A", cond) - _track(step, pts, "E", cond), axis=1)
    assert ae_lin[3] == pytest.approx(0.0, abs=1e-9)  # A passes straight through E at mid-step
    assert np.allclose(ae_cond, SIZE / 2)
    assert report(step.start, lin).max_rel_err == pytest.approx(1.0)


def test_linear_diagonal_fold_middle_frame_is_29_percent_short(square):
    sheet, pts = square
    step = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 9)
    mid = step.frame(5, LINEAR)
    ab = np.linalg.norm(position(step.start, pts["A"], mid) - position(step.start, pts["B"], mid))
    assert ab / SIZE == pytest.approx(1 / np.sqrt(2))
    rep = report(step.start, step.all_frames(LINEAR))
    assert rep.max_rel_err == pytest.approx(1 - 1 / np.sqrt(2))
    assert report(step.start, step.all_frames()).max_rel_err <= 1e-9


def test_any_frame_is_computed_directly_and_keys_are_shared(square):
    sheet, pts = square
    step = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 9)
    whole = step.all_frames()
    assert whole.shape == (9, 3, step.start.vertex_count)
    for j in (1, 4, 9):
        assert np.array_equal(step.frame(j), whole[j - 1])
    assert np.array_equal(whole[0], step.start.positions)
    assert np.array_equal(whole[-1], step.end.positions)
    nxt = basic_fold(step.end, pts, FoldSpec("diag", "B", "D"), 5)
    common = step.end.vertex_count
    assert np.array_equal(nxt.frame(1)[:, :common], step.end.positions)


def test_partial_angle_and_fold_and_unfold(square):
    sheet, pts = square
    step = basic_fold(sheet, pts, FoldSpec("diag", "A", "C", angle=90), 5)
    a = position(step.end, pts["A"])
    assert np.allclose(a, [SIZE / 2, SIZE / 2, SIZE / np.sqrt(2)])
    back = basic_fold(sheet, pts, FoldSpec("diag", "A", "C", unfold=True), 5)
    assert np.allclose(back.end.positions, back.start.positions)
    # Up to the crease at mid-step (A on C), back to flat at the end.
    assert position(back.start, pts["A"], back.frame(2))[2] == pytest.approx(SIZE / np.sqrt(2))
    assert np.allclose(position(back.start, pts["A"], back.frame(3)), [SIZE, SIZE, 0])
    assert list(back.end.creases.values()) == ["V"]


def test_turn_over_reverses_layers_and_keeps_the_model_in_place(square):
    sheet, pts = square
    folded = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 5).end
    flip = turn_over(folded, 5)
    z_before = folded.layer * folded.face_normals[:, 2]
    z_after = flip.end.layer * flip.end.face_normals[:, 2]
    assert np.array_equal(np.argsort(z_before), np.argsort(-z_after))
    box = lambda p: (p.min(axis=1), p.max(axis=1))  # noqa: E731
    assert np.allclose(box(folded.positions)[0], box(flip.end.positions)[0])
    assert report(flip.start, flip.all_frames()).max_rel_err <= 1e-9
    # Mid turn the model stands on edge, perpendicular to the screen.
    assert np.allclose(flip.start.face_normals @ [0, 0, 1], folded.face_normals @ [0, 0, 1])
    mid_normal = np.cross(*(flip.frame(3)[:, [1, 3]] - flip.frame(3)[:, [2]]).T)
    assert abs(mid_normal[2]) < 1e-9 * SIZE**2


def test_flap_fold_moves_only_the_top_flap(square):
    sheet, pts = square
    pts = dict(pts)
    folded = basic_fold(sheet, pts, FoldSpec("diag", "A", "C"), 5).end  # A now on C, two layers
    # Fold the top corner (A, lying on C) back down to the middle of BD: only the top layer turns.
    pts["M"] = point_on(folded, pts, "M", "B", "D", 0.5)
    step = basic_fold(folded, pts, FoldSpec("diag", "A", "M", flap=True), 5)
    assert np.allclose(position(step.end, pts["A"]), position(step.end, pts["M"]))
    assert np.allclose(position(step.end, pts["C"]), [SIZE, SIZE, 0])
    assert step.info["moving_faces"] == 1
    # Without `flap`, both layers turn and C comes along.
    both = basic_fold(folded, pts, FoldSpec("diag", "A", "M"), 5)
    assert np.allclose(position(both.end, pts["C"]), position(both.end, pts["M"]))


# The preliminary base: four two-layer flaps round the closed point O, E's flap on top.
def _preliminary():
    from pathlib import Path

    from origami_repl import Origami

    return Origami.from_session(Path(__file__).resolve().parents[2] / "sessions" / "preliminary_base.ori")


def _moved(o, before, names="ABCDEFGH"):
    return "".join(n for n in names if not np.allclose(o.point(n), before[n], atol=1e-9))


def test_a_top_flap_turns_alone_over_its_hinge():
    # Like turning a page: the flap holding E turns over the middle line OB toward the viewer;
    # H's flap, joined to it beyond that line, stays (it lies under the turning flap).
    from stacks import departures, pierced

    o = _preliminary()
    before = {n: o.point(n) for n in "ABCDEFGH"}
    o.run("parallel O B flap E")
    assert _moved(o, before) == "E"
    step = o.document.steps[-1]
    assert departures(step) == []
    assert all(pierced(step.start.faces, p) == [] for p in step.all_frames(frames=25))


def test_a_buried_flap_takes_the_layers_over_it():
    # H's flap lies under E's: turned toward the viewer on its own it would pass up through
    # E's flap, so E's comes with it, as a hand turning a buried flap takes the pages above it.
    from stacks import departures

    o = _preliminary()
    before = {n: o.point(n) for n in "ABCDEFGH"}
    o.run("parallel O A flap H")
    assert _moved(o, before) == "EH"
    assert departures(o.document.steps[-1]) == []


def test_the_departure_check_finds_a_flap_turned_down_through_the_stack():
    # Its own check: the top layer of a square folded in half, turned the wrong way (away from
    # the viewer, down through the layer under it) - no edge crosses a face, yet paper passes
    # through paper.
    from origami_repl import Origami
    from origami_repl.paper.folds import Crease, turn_faces
    from stacks import departures, pierced

    o = Origami().run("point E mid A B", "point F mid D C", "parallel E F")
    sheet = o.document.sheet
    e, f = o.point("E"), o.point("F")
    crease = Crease(e, (f - e) / np.linalg.norm(f - e), np.array([0.0, 0.0, 1.0]))
    top = sheet.layer * sheet.face_normals[:, 2]
    moving = top == top.max()
    cut = np.cross(crease.normal, crease.direction)
    middle = sheet.positions[:, list(sheet.faces[int(np.flatnonzero(moving)[0])])].mean(axis=1)
    cut = cut if cut @ (middle - e) > 0 else -cut
    wrong = turn_faces(sheet, moving, crease, cut, -np.pi / 2, 9, "wrong")
    assert departures(wrong) != []
    assert all(pierced(wrong.start.faces, p) == [] for p in wrong.all_frames(frames=9))
    right = turn_faces(sheet, moving, crease, cut, np.pi / 2, 9, "right")
    assert departures(right) == []


def test_a_flap_lifts_about_a_line_the_rest_lies_wholly_beside():
    # A square folded in half along EF lies wholly on one side of EF; its top layer is lifted
    # back to stand square to the table (as a crane's wings are spread): its corners D and C
    # stand 100 above the crease line EF, and the bottom layer stays.
    from origami_repl import Origami
    from origami_repl.errors import OrigamiError

    o = Origami().run("point E mid A D", "point F mid B C", "parallel E F move D")
    d, c = o.point("D"), o.point("C")
    o.run("parallel E F 90 move D flap D")
    assert np.allclose(o.point("D"), [0, 100, 100], atol=1e-9) and np.allclose(o.point("C"), [200, 100, 100], atol=1e-9)
    assert np.allclose(o.point("A"), [0, 0, 0]) and np.allclose(o.point("B"), [200, 0, 0])
    assert not np.allclose(o.point("D"), d)
    # Without `flap` the fold would take the whole model, which is refused, nothing changed.
    folded = Origami().run("point E mid A D", "point F mid B C", "parallel E F move D")
    before = folded.positions().copy()
    with pytest.raises(OrigamiError, match="does not cross the paper|whole model"):
        folded.run("parallel E F 90 move A")
    assert folded.steps == 1 and np.array_equal(folded.positions(), before)


def test_a_flap_turned_up_under_layers_it_is_not_joined_to_takes_them_along():
    # The bird base lies with D's petal in front: B's petal is underneath, joined to the layers
    # over it only beyond the crease. Valley-folded (toward the viewer) B's petal cannot pass
    # through D's: it pushes it up, so both tips turn, as folding the whole side does, and the
    # step says why. Folded behind (mountain) nothing lies in its way: D's petal stays.
    from pathlib import Path

    from origami_repl import Origami

    def bird_base():
        o = Origami.from_session(Path(__file__).resolve().parents[2] / "sessions" / "bird_base.ori")
        return o.run("point Z on B P 0.585786437626905", "point Z2 on B Q 0.585786437626905")

    d = bird_base().point("D")
    whole = bird_base().run("parallel Z Z2 move B")
    flap = bird_base().run("parallel Z Z2 move B flap B")
    assert np.allclose(flap.positions(), whole.positions(), atol=1e-9)
    assert np.allclose(flap.point("B"), flap.point("D"), atol=1e-9) and not np.allclose(flap.point("D"), d)
    assert flap.document.steps[-1].info["note"].startswith(
        "the flap holding B takes the layers lying over it on this side of the crease")
    assert "note" not in whole.document.steps[-1].info
    behind = bird_base().run("parallel Z Z2 mountain move B flap B")  # behind, as a book says
    assert np.allclose(behind.point("D"), d, atol=1e-9) and not np.allclose(behind.point("B"), d)
    assert "note" not in behind.document.steps[-1].info


def dart_before_its_wings():
    """sessions/dart.ori up to its wing folds: folded in half, the corner flaps outside."""
    from pathlib import Path

    from origami_repl import Origami

    text = (Path(__file__).resolve().parents[2] / "sessions" / "dart.ori").read_text()
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    wing = next(i for i, line in enumerate(lines) if line.startswith("parallel F W move K flap K"))
    return Origami().run(*lines[:wing])


def test_a_dart_wing_folds_down_with_the_corner_flaps_on_it():
    # The paper dart: folded in half, its near wing (K's half beyond FW) carries the two corner
    # flaps folded onto it; they lie over the wing, joined to it only near the nose, beyond
    # the crease. `flap K` turns them all over FW: K lands across FW in the plane of the
    # model, the far wing (the A half, behind) stays, and the paper does not stretch.
    o = dart_before_its_wings()
    a, j = o.point("A"), o.point("J")
    o.run("parallel F W move K flap K")
    assert "takes the layers lying over it" in o.document.steps[-1].info["note"]
    f, w = o.point("F"), o.point("W")
    u = (w - f) / np.linalg.norm(w - f)
    k0 = o.point("K", step=o.steps, frame=1)
    k1 = o.point("K")
    # K reflected across the line FW, in the model's plane (z = 0)
    foot = f + u * ((k0 - f) @ u)
    assert np.allclose(k1, 2 * foot - k0, atol=1e-9) and abs(k1[2]) < 1e-9
    assert np.allclose(o.point("A"), a, atol=1e-9) and np.allclose(o.point("J"), j, atol=1e-9)
    assert o.check()["max_edge_rel_err"] < 1e-9
    # the corner flap's paper (corner C's triangle F C H, folded onto the wing) turned with it
    from origami_repl.paper.points import lookup

    fp, cp, hp = (lookup(o.document.points, n).uv for n in "FCH")

    def in_corner(q):
        signs = [(b - a)[0] * (q - a)[1] - (b - a)[1] * (q - a)[0] for a, b in ((fp, cp), (cp, hp), (hp, fp))]
        return all(x > 0 for x in signs) or all(x < 0 for x in signs)

    turned = [poly.mean(axis=0) for poly in o.document.steps[-1].info["moving_region"]]
    assert any(in_corner(c) for c in turned)
    # and the other wing, after turning over, the same way: J reflected across FV, the first
    # wing (K, now behind) where it was, the corner flaps on J's wing taken along
    o.run("flip")
    k_behind, j0 = o.point("K"), o.point("J")
    o.run("parallel F V move J flap J")
    f, v = o.point("F"), o.point("V")
    u = (v - f) / np.linalg.norm(v - f)
    foot = f + u * ((j0 - f) @ u)
    assert np.allclose(o.point("J"), 2 * foot - j0, atol=1e-9)
    assert np.allclose(o.point("K"), k_behind, atol=1e-9)
    assert "the flap holding J takes the layers lying over it" in o.document.steps[-1].info["note"]
    assert o.check()["max_edge_rel_err"] < 1e-9


def test_the_dart_s_wing_lifts_again_with_its_own_layers_only():
    # The finished dart (sessions/dart.ori): J's wing, folded down toward the viewer with the
    # corner flaps it carried, lies on top, its layers interleaved with theirs. Lifted square
    # again (90 degrees) it takes exactly what it turned with, not the keel joined to it
    # beyond its hinge (all the rest, on this side too): J rises toward the viewer by its
    # distance from the hinge FV while the keel (E, at the foot of the spine) and the other
    # wing (K) stay. Pushed the other way it would take the whole model: refused, saying
    # which way works, and nothing changes.
    from pathlib import Path

    from origami_repl import Origami
    from origami_repl.errors import OrigamiError

    o = Origami.from_session(Path(__file__).resolve().parents[2] / "sessions" / "dart.ori")
    e, k, j, f, v = (o.point(n) for n in "EKJFV")
    steps, before = o.steps, o.positions().copy()
    with pytest.raises(OrigamiError, match=r"lies on the rest of the model: .* fold it the other way \(valley\)"):
        o.run("parallel F V 90 mountain move J flap J")
    assert o.steps == steps and np.array_equal(o.positions(), before)
    o.run("parallel F V 90 move J flap J")
    u = (v - f) / np.linalg.norm(v - f)
    arm = (j - f) - u * ((j - f) @ u)  # J's distance from the hinge FV, in the plane
    lifted = o.point("J")
    assert lifted[2] == pytest.approx(np.linalg.norm(arm), abs=1e-9)  # stood straight up
    assert np.allclose(o.point("E"), e, atol=1e-9) and np.allclose(o.point("K"), k, atol=1e-9)
    assert o.check()["max_edge_rel_err"] < 1e-9
    # Turned over, the other wing lifts the same way: its crease FW lies where FV does, in the
    # keel's plane and in the lifted wing's; the plane taken is the one of paper holding both
    # F and W (the keel's), not the first face holding F (the standing wing's)
    o.run("flip")
    k = o.point("K")
    o.run("parallel F W 90 move K flap K")
    assert o.check()["max_edge_rel_err"] < 1e-9
    assert np.linalg.norm(o.point("K") - k) > 50 and np.allclose(o.point("E"), o.point("E", step=o.steps, frame=1))


def test_a_letter_fold_s_inner_panel_cannot_turn_alone_and_says_so():
    # A letter fold: the A third folded over, then the B third over it. The A panel lies
    # between the middle third and the B panel: turned either way it would push the whole
    # model along. Both senses are refused with the same advice (not "the other way", which
    # fails too), and nothing changes.
    from origami_repl import Origami
    from origami_repl.errors import OrigamiError

    o = Origami().run("point P on A B 1/3", "point Q on D C 1/3", "point R on A B 2/3",
                      "point S on D C 2/3", "parallel P Q move A", "parallel R S move B")
    before = o.positions().copy()
    for sense in ("", " mountain"):
        with pytest.raises(OrigamiError, match=r"lies between layers of the rest of the model: turned either way .* "
                                               r"unfold or lift the layers around it first"):
            o.run(f"parallel P Q flap A{sense}")
        assert o.steps == 2 and np.array_equal(o.positions(), before)
    o.run("parallel R S flap B")  # the outer panel, on top, lifts back freely
    assert o.steps == 3
