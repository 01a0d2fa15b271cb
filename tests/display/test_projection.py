"""Projection, front/back, brightness and adjacent overlap (paper sections 5.2 - 5.5)."""

import numpy as np
import pytest

from origami_repl.display.projection import (
    View,
    adjacent_overlap,
    brightness,
    face_normals,
    face_signed_area,
    fit_view,
    front_facing,
    project,
    rotation_x,
)
from scenes import (
    diagonal_fold_positions,
    make_scene,
    square_folded_on_diagonal,
    square_one_face,
    square_two_faces,
    view_of,
)


def test_project_rotates_about_x_then_scales_and_centres():
    """Section 5.2, eq. k: A* = R_x(theta) A about the pivot, orthographic onto X-Y."""
    view = View(theta_deg=90, pivot=(1.0, 2.0, 0.0), scale=10.0, centre=(100.0, 50.0))
    X, Y, depth = project(np.array([[1.0, 2.0], [2.0, 3.0], [0.0, 0.0]]), view)
    # Rotating by 90 degrees sends +y to +z: the point 1 unit up the sheet comes at the viewer.
    assert np.allclose(X, [100.0, 110.0])
    assert np.allclose(Y, [50.0, 50.0])
    assert np.allclose(depth, [0.0, 10.0])
    assert np.allclose(rotation_x(30) @ rotation_x(-30), np.eye(3))


def test_view_validates():
    """A view needs a positive, finite scale, small enough to square (area shading)."""
    with pytest.raises(ValueError):
        View(scale=0)
    with pytest.raises(ValueError, match="scale must be at most 1e\\+150"):
        View(scale=1e200)
    View(scale=1e150)
    with pytest.raises(ValueError):
        View(pivot=(0, 0))


@pytest.mark.parametrize("theta, level", [(0, 7), (30, 6), (60, 4), (90, 0)])
def test_brightness_of_a_square_tilted_about_x(theta, level):
    """Section 5.4: I = floor(8 S2/S1), 7 when S2 = S1; cos 30 -> 6, cos 60 -> 4, edge-on -> 0."""
    scene, positions = square_one_face()
    assert brightness(scene, positions, view_of(theta)).tolist() == [level]


def test_signed_area_and_front_facing():
    """Section 5.3: the sign of the projected area of the face's own vertex order is the side."""
    scene, positions = square_one_face()
    assert np.allclose(face_signed_area(scene, positions, view_of(0)), [100.0**2])
    assert np.allclose(face_signed_area(scene, positions, view_of(60)), [0.5 * 100.0**2])
    assert front_facing(scene, positions, view_of(0)).tolist() == [True]
    assert front_facing(scene, positions, view_of(120)).tolist() == [False]
    assert front_facing(scene, positions, view_of(180)).tolist() == [False]
    assert np.allclose(face_normals(scene, positions, view_of(0)), [[0, 0, 1]])
    assert np.allclose(face_normals(scene, positions, view_of(180)), [[0, 0, -1]])


def test_brightness_uses_the_true_area_not_the_scale():
    """Section 5.4: S1 is the face's true area; zooming the view changes nothing."""
    scene, positions = square_one_face()
    for scale in (1.0, 37.0, 250.0):
        assert brightness(scene, positions, view_of(30, scale=scale)).tolist() == [6]


def test_adjacent_overlap_flat_square_is_plus_one():
    """Section 5.5: S(ABC) S(BDC) > 0 for two triangles of a flat square: no overlap."""
    scene, positions = square_two_faces()
    assert adjacent_overlap(scene, positions, view_of(0)).tolist() == [1]
    assert adjacent_overlap(scene, positions, view_of(180)).tolist() == [1]


def test_adjacent_overlap_folded_square_is_minus_one():
    """Section 5.5: < 0 when one triangle is folded over the other."""
    scene, positions = square_folded_on_diagonal()
    assert adjacent_overlap(scene, positions, view_of(0)).tolist() == [-1]


@pytest.mark.parametrize("angle, sign", [(0, 1), (45, 1), (90, 0), (135, -1), (180, -1)])
def test_adjacent_overlap_through_a_diagonal_fold(angle, sign):
    """Section 5.5: the sign flips as the flap passes edge-on (0) seen from above."""
    scene, _ = square_two_faces()
    assert adjacent_overlap(scene, diagonal_fold_positions(angle), view_of(0)).tolist() == [sign]


def test_fit_view_keeps_every_frame_on_screen():
    """Section 5.2: the screen is 1..256; fit_view leaves `margin` pixels all round."""
    rng = np.random.default_rng(1)
    frames = rng.normal(size=(5, 3, 12)) * np.array([[3.0], [1.0], [2.0]])
    view = fit_view(frames, 40.0, (0.0, 0.0, 0.0), margin=8)
    xs, ys = [], []
    for frame in frames:
        X, Y, _ = project(frame, view)
        xs.append(X)
        ys.append(Y)
    xs, ys = np.concatenate(xs), np.concatenate(ys)
    assert xs.min() >= 9 - 1e-9 and xs.max() <= 248 + 1e-9
    assert ys.min() >= 9 - 1e-9 and ys.max() <= 248 + 1e-9
    # The longer side touches the margin at both ends.
    assert np.isclose(xs.min(), 9) or np.isclose(ys.min(), 9)
    assert np.isclose(xs.max(), 248) or np.isclose(ys.max(), 248)
    X, Y, _ = project(np.zeros((3, 1)), view)  # the pivot lands on the view's centre
    assert np.allclose([X[0], Y[0]], view.centre)


def test_fit_view_of_a_point_keeps_scale_one():
    """A model with no extent cannot be fitted by scaling; it is centred at scale 1."""
    view = fit_view(np.ones((1, 3, 4)), 0.0, (0.0, 0.0, 0.0))
    assert view.scale == 1.0
    X, Y, _ = project(np.ones((3, 1)), view)
    assert np.allclose([X[0], Y[0]], [128.5, 128.5])


def test_adjacent_overlap_of_a_face_without_triangles_is_zero():
    """Section 5.5 needs a triangle on each side; a face with none reads as edge-on (0)."""
    scene = make_scene([[0, 1, 2]], [0], [0.5, 0.5], edge_faces=[[0, 1]], edge_vertices=[[0, 2]])
    _, positions = square_two_faces()
    assert adjacent_overlap(scene, positions, view_of(0)).tolist() == [0]
