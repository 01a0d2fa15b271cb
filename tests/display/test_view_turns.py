"""The view's two turns (issue 16): `rotate` about the viewer's axis z, applied first to the
model as it lies, and `turn` about the vertical axis y, both before the tilt `view` about the
screen's x axis: R = R_x(theta) R_y(turn) R_z(rotate) (projection.py's docstring). Pixels, not
only numbers: a square turned 45 degrees fills a diamond, a turn of 90 shows it edge-on."""

import numpy as np
import pytest

from origami_repl.display import fast
from origami_repl.display.edge_on import edge_pixels
from origami_repl.display.palette import Palette
from origami_repl.display.projection import (View, fit_view, project, rotation_x, rotation_y,
                                             rotation_z, view_rotation)
from origami_repl.display.render import render, render_reference

from scenes import SCALE, SQUARE, square_one_face

CENTRE = 128.5  # where the unit square's centre lands (View's default centre)
HALF_DIAGONAL = SCALE * np.sqrt(0.5)  # 70.71 screen units


def turned(theta=0.0, rotate=0.0, turn=0.0, scale=SCALE):
    return View(theta_deg=theta, pivot=(0.5, 0.5, 0.0), scale=scale, rotate_deg=rotate, turn_deg=turn)


def painted(store) -> np.ndarray:
    """bool (256, 256) [Y-1, X-1]: the pixels that are not background."""
    return (store.levels() != np.array(Palette().background)).any(axis=2)


def test_no_turns_is_the_tilt_alone_float_for_float():
    for theta in (0.0, -35.0, 30.0, 90.0, 180.0, -180.0):
        assert np.array_equal(view_rotation(View(theta_deg=theta)), rotation_x(theta))
        assert view_rotation(View(theta_deg=theta)).tobytes() == rotation_x(theta).tobytes()


def test_a_square_rotated_45_degrees_fills_a_diamond():
    scene, positions = square_one_face()
    view = turned(rotate=45)
    # The corners A B C D, projected by the View: A below the centre, then B right, C above,
    # D left (counter-clockwise: the screen's Y grows upward).
    X, Y, _ = project(positions, view)
    expected = [(0, -1), (1, 0), (0, 1), (-1, 0)]
    for k, (dx, dy) in enumerate(expected):
        assert X[k] == pytest.approx(CENTRE + dx * HALF_DIAGONAL, abs=1e-9)
        assert Y[k] == pytest.approx(CENTRE + dy * HALF_DIAGONAL, abs=1e-9)
    mask = painted(render(scene, positions, view, Palette()))
    cols, rows = np.meshgrid(np.arange(1, 257), np.arange(1, 257))  # pixel centres X, Y
    reach = np.abs(cols - CENTRE) + np.abs(rows - CENTRE)  # |dX| + |dY|: a diamond's level sets
    assert mask[reach < HALF_DIAGONAL - 1].all()  # the diamond is filled
    assert not mask[reach > HALF_DIAGONAL + 1].any()  # and nothing outside it
    # each corner's pixel, a pixel in from it, is drawn, the one beyond is not
    for dx, dy in expected:
        inside = (round(CENTRE + dx * (HALF_DIAGONAL - 2)), round(CENTRE + dy * (HALF_DIAGONAL - 2)))
        beyond = (round(CENTRE + dx * (HALF_DIAGONAL + 2)), round(CENTRE + dy * (HALF_DIAGONAL + 2)))
        assert mask[inside[1] - 1, inside[0] - 1] and not mask[beyond[1] - 1, beyond[0] - 1]
    # the square's own corners (79, 79) ... are background now; the area is the square's
    assert not mask[79 - 1, 79 - 1] and not mask[178 - 1, 178 - 1]
    assert abs(int(mask.sum()) - SCALE * SCALE) < 4 * HALF_DIAGONAL * 1.5


def test_a_turn_of_90_shows_the_square_edge_on_as_a_column():
    # The unit square turned 90 degrees about the vertical axis lies in the plane x' = 0: on the
    # screen the column X = 128.5 from Y = 78.5 to 178.5 (the edge-on line of view 90, stood up).
    scene, positions = square_one_face()
    view = turned(turn=90)
    mask = edge_pixels(scene, positions, view)
    rows, cols = np.nonzero(mask)
    assert set(cols + 1) == {129}
    assert rows.min() + 1 == 79 and rows.max() + 1 == 179 and mask.sum() == 101
    drawn = painted(render(scene, positions, view, Palette()))
    assert np.array_equal(drawn, mask)  # the frame is that line and nothing else
    # and view 90 gives the row: the two are the same line turned a quarter
    row = edge_pixels(scene, positions, turned(theta=90))
    assert np.array_equal(row.T, mask)


def test_rotate_then_view_composes_as_documented():
    # R = R_x(theta) R_y(turn) R_z(rotate): rotate first, the tilt last.
    rng = np.random.default_rng(16)
    points = rng.normal(0, 1, (3, 50))
    for theta, rotate, turn in ((60.0, 45.0, 0.0), (-35.0, 30.0, 20.0), (10.0, -120.0, 75.0)):
        view = View(theta_deg=theta, rotate_deg=rotate, turn_deg=turn)
        want = rotation_x(theta) @ (rotation_y(turn) @ (rotation_z(rotate) @ points))
        X, Y, depth = project(points, view)
        assert np.allclose(np.stack([X - 128.5, Y - 128.5, depth]), want, atol=1e-12)
        other = rotation_z(rotate) @ (rotation_x(theta) @ points)  # the other order differs
        assert not np.allclose(np.stack([X - 128.5, Y - 128.5]), other[:2], atol=1e-3)


def test_rotate_45_then_view_60_squashes_the_diamond_vertically_in_pixels():
    scene, positions = square_one_face()
    view = turned(theta=60, rotate=45)
    X, Y, _ = project(positions, view)
    # the diamond's top and bottom corners come in by cos 60; left and right stay
    assert Y[2] == pytest.approx(CENTRE + HALF_DIAGONAL * 0.5, abs=1e-9)
    assert X[1] == pytest.approx(CENTRE + HALF_DIAGONAL, abs=1e-9)
    mask = painted(render(scene, positions, view, Palette()))
    c = int(CENTRE)  # column / row 128, just left of / below the centre
    top = CENTRE + HALF_DIAGONAL * 0.5  # 163.9
    assert mask[int(top) - 2 - 1, c - 1] and not mask[int(top) + 2 - 1, c - 1]
    right = CENTRE + HALF_DIAGONAL  # 199.2
    assert mask[c - 1, int(right) - 2 - 1] and not mask[c - 1, int(right) + 2 - 1]
    # tilting first and rotating after would have put a corner at the top of the square's
    # tilted rectangle instead: the frame is not that one
    assert not np.array_equal(mask, painted(render(scene, positions, turned(theta=60), Palette())))


def test_the_model_s_vertical_stays_vertical_under_turn_and_view():
    # The vertical axis of `turn` is the screen's before the tilt, so a vertical line of the
    # model (after rotate) stays on one column whatever turn and view do.
    line = np.array([[0.5] * 5, np.linspace(0, 1, 5), [0.0] * 5])
    for theta, turn in ((-30.0, 40.0), (70.0, -110.0), (0.0, 90.0)):
        X, _, _ = project(line, turned(theta=theta, turn=turn))
        assert np.ptp(X) < 1e-9


def test_a_view_refuses_non_finite_turns():
    for bad in (float("nan"), float("inf")):
        with pytest.raises(ValueError):
            View(rotate_deg=bad)
        with pytest.raises(ValueError):
            View(turn_deg=bad)


def test_fit_view_fits_the_turned_model():
    # the unit square rotated 45 degrees is sqrt 2 wide: the fit's scale is span / sqrt 2
    view = fit_view(SQUARE, 0.0, (0.5, 0.5, 0.0), rotate_deg=45.0)
    assert (view.rotate_deg, view.turn_deg) == (45.0, 0.0)
    assert view.scale == pytest.approx((256 - 1 - 16) / np.sqrt(2))
    X, Y, _ = project(SQUARE, view)
    assert X.min() == pytest.approx(9) and X.max() == pytest.approx(248)
    assert Y.min() == pytest.approx(9) and Y.max() == pytest.approx(248)


needs_kernels = pytest.mark.skipif(fast.kernels() is None, reason="the compiled drawing kernels are off")


@needs_kernels
@pytest.mark.parametrize("seed", range(16))
def test_kernels_and_reference_agree_bit_for_bit_on_turned_views(seed):
    from test_fast_render import random_sheet, same_frame

    rng = np.random.default_rng(1600 + seed)
    scene, positions = random_sheet(rng, int(rng.integers(1, 9)))
    view = View(theta_deg=float(rng.uniform(-180, 180)), pivot=(0.5, 0.5, 0.0),
                scale=float(rng.choice([30.0, 100.0, 180.0])), centre=tuple(rng.uniform(60, 200, 2)),
                rotate_deg=float(rng.choice([45.0, -90.0, rng.uniform(-180, 180)])),
                turn_deg=float(rng.choice([0.0, 90.0, rng.uniform(-180, 180)])))
    palette = Palette(crease=None if seed % 2 else (0, 7, 0))
    for outlines in (True, False):
        got = render(scene, positions, view, palette, outlines=outlines)
        fast.use_kernels(False)
        try:
            want = render_reference(scene, positions, view, palette, outlines=outlines)
        finally:
            fast.use_kernels(True)
        same_frame(got, want)


@needs_kernels
def test_the_packed_view_carries_the_composed_rotation():
    view = View(theta_deg=-35.0, rotate_deg=45.0, turn_deg=30.0)
    packed = fast._packed_view(view)
    assert packed[:9].tobytes() == view_rotation(view).reshape(9).tobytes()
    # the cache tells views apart by their turns too
    assert fast._packed_view(View(theta_deg=-35.0))[:9].tobytes() == rotation_x(-35.0).reshape(9).tobytes()
