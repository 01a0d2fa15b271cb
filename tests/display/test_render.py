"""Drawing a frame: shading, front/back colour, hidden surfaces and clipping (paper section 5)."""

import dataclasses

import numpy as np
import pytest

from origami_repl.display.framestore import SIZE, FrameStore
from origami_repl.display.palette import Palette, shade
from origami_repl.display.projection import View, project
from origami_repl.display.render import render, render_ids, render_reference
from scenes import grid_scene, index_of, square_one_face, two_coplanar_squares, view_of

PALETTE = Palette()


def centre_levels(store: FrameStore) -> tuple[int, ...]:
    return tuple(store.levels()[127, 127].tolist())  # pixel X = Y = 128, inside the square


@pytest.mark.parametrize("theta, level", [(0, 7), (30, 6), (60, 4)])
def test_shaded_pixel_colour_of_a_tilted_square(theta, level):
    """Section 5.4: the face is drawn in its colour at brightness I = 7, 6, 4."""
    scene, positions = square_one_face()
    store = render(scene, positions, view_of(theta))
    assert centre_levels(store) == shade(PALETTE.front, level)


def test_edge_on_square_covers_nothing_and_shows_its_edge():
    """Section 5.4: at 90 degrees S2 = 0, I = 0 (black); the face has no area to fill. A frame
    that would be empty shows the sheet's edge instead (edge_on.py): row 129 (Y = 128.5
    rounded up), the square's width, in the paper's white side; everything else background."""
    scene, positions = square_one_face()
    assert shade(PALETTE.front, 0) == (0, 0, 0)
    ids = render_ids(scene, positions, view_of(90))
    assert (ids == -1).all()
    for draw in (render, render_reference):
        levels = draw(scene, positions, view_of(90)).levels()
        drawn = (levels != np.array(PALETTE.background)).any(axis=2)
        rows, cols = np.nonzero(drawn)
        assert set(rows + 1) == {129} and cols.min() + 1 == 79 and cols.max() + 1 == 179
        assert (levels[drawn] == np.array(PALETTE.back)).all()
    # off the screen it stays empty
    away = View(theta_deg=90, pivot=(0.5, 0.5, 0.0), scale=100.0, centre=(5000.0, 128.5))
    assert render(scene, positions, away) == FrameStore.blank(PALETTE.background)
    assert render_reference(scene, positions, away) == FrameStore.blank(PALETTE.background)


@pytest.mark.parametrize("theta, side, level", [(0, "front", 7), (-30, "front", 6),
                                               (150, "back", 6), (180, "back", 7)])
def test_front_or_back_colour_by_orientation(theta, side, level):
    """Section 5.3: the side facing the viewer decides the colour, shaded by section 5.4."""
    scene, positions = square_one_face()
    palette = Palette(front=(7, 1, 2), back=(2, 7, 3))
    store = render(scene, positions, view_of(theta), palette)
    assert centre_levels(store) == shade(getattr(palette, side), level)


def test_turned_over_by_positions_shows_the_back():
    """Section 5.3 / turn-over (section 7): mirrored positions, not just the view, flip sides."""
    scene, positions = square_one_face()
    turned = positions.copy()
    turned[0] = 1.0 - turned[0]  # rotate 180 degrees about the line x = 1/2 in the sheet
    turned[2] = -turned[2]
    assert centre_levels(render(scene, turned, view_of(0))) == PALETTE.back


def test_square_covers_exactly_its_pixels():
    """Section 5.2: pixel (X, Y) is sampled at its centre; a 100-unit square covers 100 x 100."""
    scene, positions = square_one_face()
    ids = render_ids(scene, positions, view_of(0))
    covered = np.argwhere(ids == 0)
    assert covered.shape[0] == 100 * 100
    assert covered.min(axis=0).tolist() == [78, 78]  # X = Y = 79 .. 178
    assert covered.max(axis=0).tolist() == [177, 177]


@pytest.mark.parametrize("view", [
    View(theta_deg=0.0, pivot=(0.5, 0.5, 0.0), scale=100.0, centre=(128.0, 128.0)),  # edges on
    View(theta_deg=17.0, pivot=(0.37, 0.61, 0.0), scale=137.0),                     # centres
    View(theta_deg=33.3, pivot=(0.37, 0.61, 0.0), scale=137.0),
])
def test_no_cracks_between_triangles_of_a_grid(view):
    """Triangles sharing edges leave no uncovered pixel centre, also where edges run exactly
    through pixel centres."""
    scene, positions = grid_scene(5)
    ids = render_ids(scene, positions, view)
    rows = np.flatnonzero((ids >= 0).any(axis=1))
    assert rows.size == rows[-1] - rows[0] + 1  # no empty row through the middle
    for row in rows:
        cols = np.flatnonzero(ids[row] >= 0)
        assert cols.size == cols[-1] - cols[0] + 1  # a convex shape: no holes in any row


def test_triangle_order_does_not_matter():
    """Exact depth ties go to the larger face id: shuffling the triangles changes nothing."""
    scene, positions = grid_scene(4)
    order = np.random.default_rng(5).permutation(scene.triangles.shape[0])
    shuffled = dataclasses.replace(scene, triangles=scene.triangles[order],
                                   triangle_face=scene.triangle_face[order])
    view = View(theta_deg=0.0, pivot=(0.5, 0.5, 0.0), scale=100.0, centre=(128.0, 128.0))
    assert np.array_equal(render_ids(scene, positions, view), render_ids(shuffled, positions, view))


LAYERS = [(0.0, 1.0), (1.0, 0.0), (-3.0, 2.0), (5.0, 5.5), (1000.0, 999.0), (-0.5, -0.25)]


@pytest.mark.parametrize("layers", LAYERS)
@pytest.mark.parametrize("theta", [0.0, 30.0, 65.0])
def test_upper_layer_hides_lower_coplanar_layer(layers, theta):
    """Hidden surfaces for paper folded flat: where faces are coplanar, the larger
    layer * n_z is nearer, and no pixel of the lower face shows through the upper one."""
    scene, positions = two_coplanar_squares(layers)
    ids = render_ids(scene, positions, view_of(theta))
    upper = int(np.argmax(layers))
    overlap = ids_in_region(ids, (0.25, 1.0), (0.25, 1.0), view_of(theta))
    assert (overlap == upper).all()


@pytest.mark.parametrize("layers", LAYERS)
@pytest.mark.parametrize("theta", [180.0, 150.0, 220.0])
def test_layer_order_reverses_when_turned_over(layers, theta):
    """Turned over (normal down) the stack is seen from the other side: the order reverses."""
    scene, positions = two_coplanar_squares(layers)
    ids = render_ids(scene, positions, view_of(theta))
    lower = int(np.argmin(layers))
    overlap = ids_in_region(ids, (0.25, 1.0), (0.25, 1.0), view_of(theta))
    assert (overlap == lower).all()


def ids_in_region(ids, xs, ys, view):
    """The ids of pixels strictly inside the model rectangle xs x ys (z = 0), 2 pixels in."""
    grid = np.mgrid[0:SIZE, 0:SIZE]
    rows, cols = grid[0].ravel(), grid[1].ravel()
    # Invert the view for points on z = 0: Y depends on y only, X on x only.
    corners = np.array([[xs[0], xs[1]], [ys[0], ys[1]], [0.0, 0.0]])
    X, Y, _ = project(corners, view)
    inside = ((cols + 1 > min(X) + 2) & (cols + 1 < max(X) - 2)
              & (rows + 1 > min(Y) + 2) & (rows + 1 < max(Y) - 2))
    assert inside.sum() > 100
    return ids[rows[inside], cols[inside]]


def test_a_lifted_face_is_nearer_than_layers_say():
    """Layers only break ties: a face really above another hides it whatever its layer."""
    scene, positions = two_coplanar_squares((5.0, 0.0))
    positions[2, 4:] = 0.01  # the second square one hundredth of a unit above the first
    ids = render_ids(scene, positions, view_of(0))
    assert (ids_in_region(ids, (0.25, 1.0), (0.25, 1.0), view_of(0)) == 1).all()


@pytest.mark.parametrize("offset", [(300.0, 0.0), (-400.0, 0.0), (0.0, 1e6), (-1e7, -1e7)])
def test_geometry_off_screen_is_clipped_without_error(offset):
    """Section 5.2: only 1..256 exists; what falls outside is simply not drawn."""
    scene, positions = square_one_face()
    view = View(pivot=(0.5, 0.5, 0.0), scale=100.0, centre=(128.5 + offset[0], 128.5 + offset[1]))
    store = render(scene, positions, view)
    assert store == FrameStore.blank(PALETTE.background)


def test_partly_off_screen_is_clipped_at_the_edge():
    """A square hanging over three screen edges keeps exactly the pixels on the screen."""
    scene, positions = square_one_face()
    # X runs from 128.5 - 300 = -171.5 to 228.5, Y from -71.5 to 328.5.
    ids = render_ids(scene, positions, view_of(0, scale=400.0, pivot=(0.75, 0.5, 0.0)))
    covered = np.argwhere(ids == 0)
    assert covered.shape[0] == 228 * SIZE
    assert covered.min(axis=0).tolist() == [0, 0]
    assert covered.max(axis=0).tolist() == [SIZE - 1, 227]
