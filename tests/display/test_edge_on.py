"""A model seen exactly edge-on is drawn as the line of its edges (display/edge_on.py), not as
an empty screen: section 5.4 gives such a face no area (S2 = 0) and so no pixel, which made the
middle frame of every turn-over blank."""

import numpy as np

from origami_repl.display.edge_on import edge_colour, edge_on_frame, edge_pixels
from origami_repl.display.framestore import FrameStore
from origami_repl.display.palette import Palette
from origami_repl.display.projection import View

from scenes import SCALE, square_one_face, view_of


def test_a_square_on_edge_is_the_line_across_its_width():
    # The unit square turned 90 degrees about x lies in the plane y' = 0: on the screen the
    # row Y = 128.5 from X = 78.5 to 178.5. Halves round up: row 129, columns 79 to 179 (the
    # faces' own pixels seen flat are 79 to 178), one pixel each and nothing else.
    scene, positions = square_one_face()
    mask = edge_pixels(scene, positions, view_of(90))
    rows, cols = np.nonzero(mask)
    assert set(rows + 1) == {129}
    assert cols.min() + 1 == 79 and cols.max() + 1 == 179 and mask.sum() == 101


def test_a_turned_over_model_on_edge_is_one_pixel_wide():
    # Halfway through a flip the model stands on edge at its centre, X = 128.5 give or take
    # rounding from point to point: one column (129) all the way, not a ragged pair.
    from pathlib import Path

    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, positions_at, scene_for, view_at

    doc = Interpreter().load_text("new 200\nview -30\nframes 9\ndiag A C\nflip\n", Path("flip.ori"))
    ref = FrameRef(1, 5)
    mesh, positions, layer = positions_at(doc, ref)
    cols = np.nonzero(edge_pixels(scene_for(mesh, layer), positions, view_at(doc, ref)))[1]
    assert set(cols + 1) == {129} and cols.size > 100


def test_the_frame_is_background_and_the_paper_s_contrasting_side():
    scene, positions = square_one_face()
    store = edge_on_frame(scene, positions, view_of(90), Palette())
    levels = store.levels()  # [Y-1, X-1]
    assert tuple(levels[128, 100]) == Palette().back  # kami's white side on the dark blue
    assert tuple(levels[10, 10]) == Palette().background
    assert (levels != np.array(Palette().background)).any(axis=2).sum() == 101


def test_the_edge_takes_the_side_farther_from_the_background():
    assert edge_colour(Palette()) == (7, 7, 7)
    pale = Palette(front=(1, 0, 0), back=(6, 6, 6), background=(7, 7, 7))
    assert edge_colour(pale) == (1, 0, 0)  # a white background: the dark front shows
    assert edge_colour(Palette(front=(0, 0, 7), back=(7, 0, 0), background=(0, 0, 0))) == (7, 0, 0)


def test_a_model_off_the_screen_draws_nothing():
    scene, positions = square_one_face()
    far = View(theta_deg=90, pivot=(0.5, 0.5, 0.0), scale=SCALE, centre=(5000.0, 128.5))
    assert edge_on_frame(scene, positions, far, Palette()) is None
    # edges a trillion pixels long are sampled only where they cross the screen: the whole
    # width, on the rows either side of Y = 128.5 (cos 90 degrees is 6e-17, not 0: at this
    # scale the sheet spans 128.5 +- 3e-5, across the half)
    huge = View(theta_deg=90, pivot=(0.5, 0.5, 0.0), scale=1e12)
    mask = edge_pixels(scene, positions, huge)
    assert mask.any(axis=0).all() and set(np.nonzero(mask)[0] + 1) <= {128, 129}


def test_an_edge_reaching_far_off_screen_keeps_its_direction():
    # A triangle in the plane x = y, seen from above (view 0) edge-on: its long edge runs from
    # (-1e7, -1e7) to (1e7, 1e7), cut to the screen before sampling: the diagonal X = Y exactly.
    from scenes import make_scene

    scene = make_scene([[0, 1, 2]], [0], [1.0])
    positions = np.array([[-1e7, 1e7, 0.0], [-1e7, 1e7, 0.0], [0.0, 0.0, 5.0]])
    mask = edge_pixels(scene, positions, View(theta_deg=0, pivot=(0.0, 0.0, 0.0), scale=1.0))
    assert np.array_equal(mask, np.eye(256, dtype=bool))


def test_no_turn_over_of_a_shipped_session_blinks_to_an_empty_frame():
    # Every `flip` passes the model through edge-on at mid-turn (8 flips in 7 shipped sessions):
    # that frame shows the sheet's edge, a line, where it showed nothing at all.
    from pathlib import Path

    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, palette_of, render_ref

    flips = 0
    for path in sorted((Path(__file__).resolve().parents[2] / "sessions").glob("*.ori")):
        doc = Interpreter(base_dir=path.parent).load_file(path)
        background = np.array(palette_of(doc).background)
        for i, step in enumerate(doc.steps):
            if step.kind != "flip":
                continue
            flips += 1
            middle = render_ref(doc, FrameRef(i, (step.frames + 1) // 2)).levels()
            drawn = (middle != background).any(axis=2)
            assert drawn.sum() >= 50, f"{path.name} step {i + 1} is empty at mid-turn"
            assert drawn.any(axis=0).sum() <= 3  # a line (the sheet on edge), not a face
    assert flips >= 8


def test_a_sliver_covering_no_pixel_centre_is_seen_edge_on_by_both_paths():
    # One ulp from edge-on a triangle still spans rows (rasterise records its columns) while
    # covering no pixel centre: the frame shows no face, so both paths draw the edge line. A
    # mid-flip frame seen from view -90 is such a frame (found by review: the kernel path
    # judged by the spans alone and left it empty).
    from pathlib import Path

    from origami_repl.display.render import render, render_reference
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, positions_at, scene_for, view_at

    from scenes import make_scene

    scene = make_scene([[0, 1, 2]], [0], [1.0])
    positions = np.array([[10.5, 11 - 5e-9, 10.5], [4.5, 5.0, 5.5], [0.0, 0.0, 0.0]])
    view = View(theta_deg=0, pivot=(0.0, 0.0, 0.0), scale=1.0, centre=(0.0, 0.0))
    assert render(scene, positions, view) == render_reference(scene, positions, view)
    assert render(scene, positions, view) != FrameStore.blank(Palette().background)
    doc = Interpreter().load_text("new 200\nview -90\ndiag A C\nflip\n", Path("flip.ori"))
    for j in range(1, doc.steps[1].frames + 1):
        ref = FrameRef(1, j)
        mesh, pos, layer = positions_at(doc, ref)
        s, v = scene_for(mesh, layer), view_at(doc, ref)
        assert render(s, pos, v) == render_reference(s, pos, v), f"flip frame {j}"


def test_ends_scaled_past_the_largest_float_are_left_out_and_an_empty_scene_draws_nothing():
    from origami_repl.display.render import render, render_reference

    from scenes import make_scene

    scene, positions = square_one_face()
    positions = positions.copy()
    positions[0, 2] = 1e308  # times the scale: infinity
    view = View(theta_deg=90, pivot=(0.5, 0.5, 0.0), scale=100.0)
    mask = edge_pixels(scene, positions, view)  # no bare numpy error
    assert mask.sum() <= 256
    empty = make_scene(np.zeros((0, 3), dtype=np.int64), [], [])
    none = np.zeros((3, 0))
    blank = FrameStore.blank(Palette().background)
    assert render(empty, none, view_of(0)) == blank and render_reference(empty, none, view_of(0)) == blank
