"""Outlines and crease lines from the visible-face buffer (paper section 5, drawing polygons)."""

import numpy as np

from origami_repl.display.palette import Palette, shade
from origami_repl.display.projection import project
from origami_repl.display.render import render, render_ids
from scenes import (
    make_scene,
    diagonal_fold_positions,
    index_of,
    square_one_face,
    square_two_faces,
    strip_folded_over,
    two_coplanar_squares,
    view_of,
)

PALETTE = Palette()
OUTLINE = PALETTE.outline


def is_colour(levels, colour):
    return (levels == np.asarray(colour)).all(axis=-1)


def test_outline_on_the_boundary_of_the_paper():
    """The paper's edge is drawn 1 pixel wide, on the paper (X, Y = 79 and 178), not beside it."""
    scene, positions = square_one_face()
    levels = render(scene, positions, view_of(0)).levels()
    ring = np.zeros((256, 256), dtype=bool)
    ring[78:178, 78:178] = True
    ring[79:177, 79:177] = False
    assert is_colour(levels[ring], OUTLINE).all()
    assert is_colour(levels[79:177, 79:177], PALETTE.front).all()
    assert is_colour(levels[77], PALETTE.background).all()  # row Y = 78, just outside


def test_outlines_off_draws_no_lines():
    """outlines=False: just faces and background."""
    scene, positions = square_one_face()
    levels = render(scene, positions, view_of(0), outlines=False).levels()
    assert is_colour(levels[78:178, 78:178], PALETTE.front).all()
    assert not is_colour(levels, OUTLINE).any()


def test_uncreased_coplanar_interior_edge_is_invisible():
    """Two faces flat in one plane across a fresh (uncreased) edge look like one sheet."""
    scene, positions = square_two_faces(creased=False)
    levels = render(scene, positions, view_of(25)).levels()
    ids = render_ids(scene, positions, view_of(25))
    inner = ids >= 0
    inner[1:] &= ids[:-1] >= 0  # drop the boundary ring: pixels whose 4 neighbours are paper
    inner[:-1] &= ids[1:] >= 0
    inner[:, 1:] &= ids[:, :-1] >= 0
    inner[:, :-1] &= ids[:, 1:] >= 0
    assert set(np.unique(ids[inner])) == {0, 1}  # both faces are there ...
    assert is_colour(levels[inner], shade(PALETTE.front, 7)).all()  # ... and look as one


def test_creased_coplanar_edge_is_a_thin_darker_line():
    """A remembered crease lying flat is a 1-pixel line two brightness levels darker."""
    scene, positions = square_two_faces(creased=True)
    levels = render(scene, positions, view_of(0)).levels()
    crease = is_colour(levels, shade(PALETTE.front, 5))
    rows = crease[79:177].sum(axis=1)
    assert (rows == 1).all()  # one pixel per row along the diagonal: thin
    columns = np.argmax(crease[79:177], axis=1)
    assert np.abs(columns - np.arange(79, 177)).max() <= 1  # on the diagonal X = Y


def test_crease_in_the_palette_colour():
    """Palette.crease, when given, is the crease line's colour."""
    scene, positions = square_two_faces(creased=True)
    levels = render(scene, positions, view_of(0), Palette(crease=(0, 7, 0))).levels()
    assert is_colour(levels[79:177, 79:177], (0, 7, 0)).sum() >= 97


def test_a_fold_standing_up_is_an_outline():
    """Faces meeting at an angle are not coplanar: the fold shows as an edge of the paper."""
    scene, _ = square_two_faces(creased=False)
    positions = diagonal_fold_positions(60)
    levels = render(scene, positions, view_of(0)).levels()
    row, col = index_of(0.5, 0.5)
    assert is_colour(levels[row - 1:row + 2, col - 1:col + 2], OUTLINE).any()


def test_free_edge_of_a_flap_folded_over_is_drawn():
    """A flap folded flat back over its own face: coplanar and sharing an edge, but its free
    edge (x = 1) is not that shared edge, so it is still an edge of the paper."""
    scene, positions = strip_folded_over()
    view = view_of(0, scale=60.0, pivot=(1.0, 0.5, 0.0))
    levels = render(scene, positions, view).levels()
    row, col = index_of(1.0, 0.5, view)
    assert is_colour(levels[row, col - 1:col + 2], OUTLINE).any()
    _, left = index_of(0.5, 0.5, view)
    _, right = index_of(1.5, 0.5, view)
    assert is_colour(levels[row, left], PALETTE.front).all()  # face 0, seen from the front
    assert is_colour(levels[row, right], PALETTE.back).all()  # the flap shows its back


def test_outline_of_a_lower_layer_is_hidden_by_the_upper_one():
    """Outlines come from the visible faces only: an edge under another layer is not drawn."""
    scene, positions = two_coplanar_squares((0.0, 1.0))
    levels = render(scene, positions, view_of(0)).levels()
    # The lower square's right edge x = 1 runs under the upper square for y in 0.25 .. 1.
    row, col = index_of(1.0, 0.6)
    assert is_colour(levels[row, col - 3:col + 4], PALETTE.front).all()
    # Below y = 0.25 nothing covers it and it is drawn.
    row, col = index_of(1.0, 0.1)
    assert is_colour(levels[row, col - 1:col + 2], OUTLINE).any()


def _crease_pixels(scene, positions, view):
    return is_colour(render(scene, positions, view, Palette(crease=(0, 7, 0))).levels(), (0, 7, 0))


def test_a_crease_line_keeps_to_one_side_of_its_crease_whatever_the_face_numbers():
    """Between two faces in one plane, "the nearer pixel" means nothing; the line is put on the
    side of the crease whose face the raster's top-left rule gives the crease's pixel centres
    (outline.crease_side: below-right of a rising crease, so on it where it runs through pixel
    centres), so numbering the faces the other way round (as a later fold's split does) does
    not move it, and it never wanders across."""
    scene, positions = square_two_faces(creased=True)
    swapped = make_scene([[0, 2, 3], [0, 1, 2]], [0, 1], [0.5, 0.5], edge_faces=[[1, 0]],
                         edge_vertices=[[0, 2]], edge_creased=[True])
    for theta in (25, -35, 50):
        view = view_of(theta)
        line = _crease_pixels(scene, positions, view)
        assert line.sum() > 50
        assert np.array_equal(line, _crease_pixels(swapped, positions, view))
        # Every line pixel's centre lies on or right of (below) the rising crease A -> C on the
        # screen, within a pixel of it.
        X, Y, _ = project(positions, view)
        (ax, ay), (cx, cy) = (X[0], Y[0]), (X[2], Y[2])
        rows, cols = np.nonzero(line)
        side = (cx - ax) * (rows + 1 - ay) - (cy - ay) * (cols + 1 - ax)
        assert (side <= 1e-9).all()
        assert (side / np.hypot(cx - ax, cy - ay) > -1.5).all()
