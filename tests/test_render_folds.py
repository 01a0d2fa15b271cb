"""The renderer on real folds (paper 5.3-5.5): the side that shows, and layers that cover."""

import numpy as np

from origami_repl import Origami
from origami_repl.display.framestore import LEVEL_TO_BYTE
from origami_repl.display.render import render_ids
from origami_repl.timeline import positions_at, resolve, scene_for, view_of


def _rgb(levels):
    return np.array([LEVEL_TO_BYTE[v] for v in levels])


def _colour_at(img, x, y):
    """The 24-bit colour at screen point (X, Y), Y up as in the paper."""
    a = np.asarray(img)
    return a[256 - y, x - 1]


def test_after_diag_a_c_the_flap_shows_its_back_and_the_front_never_shows_through():
    o = Origami().run("diag A C")
    img = o.image()
    front, back = _rgb(o.document.settings.front), _rgb(o.document.settings.back)
    # The sheet is centred: model (x, y) is screen (x + 28.5, y + 28.5). The flap ABD lies over BCD.
    a = np.asarray(img)
    region = a[256 - 200 : 256 - 60, 100:200]  # well inside triangle BCD, covered by the flap
    inside = [(x, y) for x in range(60, 200, 7) for y in range(60, 200, 7) if x + y > 210]
    for x, y in inside:
        assert np.array_equal(_colour_at(img, round(x + 28.5), round(y + 28.5)), back)
    assert not (region == front).all(axis=2).any()


def test_a_turn_over_brings_the_other_layer_on_top():
    """Folded in half, a square shows the same side outside on both faces: white (its back) after
    a valley fold, red (its front) after a mountain fold. Turned over, the other layer is on
    top, and the one that was on top never shows through it."""
    over = [(150, 150), (120, 180), (180, 120), (110, 170)]  # points of triangle BCD
    for sense, side in (("", "back"), (" mountain", "front")):
        o = Origami().run(f"diag A C{sense}")
        colour = _rgb(getattr(o.document.settings, side))
        flap = 0  # face (A, B, D) after the split along BD
        for turned in (False, True):
            if turned:
                o.run("flip")
            doc = o.document
            mesh, pos, layer = positions_at(doc, resolve(doc, None, None))
            ids = render_ids(scene_for(mesh, layer), pos, view_of(doc))
            img = o.image()
            for x, y in over:
                X = round((200 - x if turned else x) + 28.5)  # turned about the line x = 100
                Y = round(y + 28.5)
                assert np.array_equal(_colour_at(img, X, Y), colour)
                on_top_is_flap = (sense == "") != turned
                assert (ids[Y - 1, X - 1] == flap) == on_top_is_flap


def test_mid_fold_brightness_follows_the_area_ratio():
    """Eq. 5.4: the flap at 60 degrees from the screen has S2/S1 = 1/2, level 4."""
    o = Origami().run("point E mid A B", "point F mid D C", "parallel EF 120")
    level4 = _rgb(tuple((2 * c * 4 + 7) // 14 for c in o.document.settings.back))
    img = o.image()
    # The flap AEFD turned 120 degrees leans over x in (100, 150), its back toward the viewer.
    assert np.array_equal(_colour_at(img, round(125 + 28.5), round(100 + 28.5)), level4)


def test_fold_and_unfold_mid_step_draws_the_folded_flap_on_top_without_speckle():
    """Mid-way through `diag A C unfold` the flap lies folded on the sheet: it must cover it
    cleanly (valley: on top), not fight it pixel by pixel."""
    for sense, top_is_flap in (("", True), (" mountain", False)):
        o = Origami().run("view -30", f"diag A C{sense} unfold")
        doc = o.document
        step = doc.steps[0]
        mid = (step.frames + 1) // 2
        mesh, pos, layer = positions_at(doc, resolve(doc, 1, mid))
        ids = render_ids(scene_for(mesh, layer), pos, view_of(doc))
        covered = ids[ids >= 0]
        flap = 0  # face (A, B, D)
        assert covered.size > 1000
        assert (covered == flap).all() == top_is_flap and ((covered == flap).any() == top_is_flap)
