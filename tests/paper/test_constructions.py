"""The Huzita-Justin operations on the flat sheet (paper/constructions.py): every solution puts
its points on their lines, and hand-worked cases (Messer's cube root of two, the square's
diagonal, O5's zero, one and two creases)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_repl.paper.constructions import (
    ConstructionError,
    Line2D,
    clip_to_polygon,
    crossing,
    line_onto_line,
    point_onto_line_square_to,
    point_onto_line_through,
    point_onto_point,
    through,
    through_square_to,
    two_points_onto_two_lines,
)

L = Line2D.through
A, B, C, D = (0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)
AB, BC, CD, DA = L(A, B), L(B, C), L(C, D), L(D, A)
TOL = 1e-9


def _on(line, x, size=1.0):
    return line.distance(x) <= TOL * size


def test_o1_runs_through_both_points():
    (c,) = through((0.2, 0.3), (0.7, 0.9))
    assert _on(c, (0.2, 0.3)) and _on(c, (0.7, 0.9)) and c.moves is None
    with pytest.raises(ConstructionError):
        through(A, A)


def test_o2_lands_the_point_on_the_point():
    (c,) = point_onto_point(A, C)
    assert np.allclose(c.reflect(A), C, atol=TOL)
    assert _on(c, B) and _on(c, D)  # the diagonal BD
    assert np.allclose(c.moves, A)
    with pytest.raises(ConstructionError):
        point_onto_point(B, B)


def test_o3_of_two_edges_of_the_square_is_its_diagonal():
    first, second = line_onto_line(AB, L(A, D))
    assert _on(first, A) and _on(first, C)  # the diagonal AC: the bisector inside the corner
    assert _on(second, A) and not _on(second, C)  # the other bisector, outside the square
    for c in (first, second):
        assert _on(L(A, D), c.reflect(B)) and _on(L(A, D), c.reflect(c.moves))


def test_o3_of_parallel_edges_is_the_midline():
    (c,) = line_onto_line(AB, CD)
    assert _on(c, (0.0, 0.5)) and _on(c, (1.0, 0.5))
    assert _on(CD, c.reflect(A)) and _on(CD, c.reflect(B))
    with pytest.raises(ConstructionError):
        line_onto_line(AB, L((0.3, 0.0), (0.9, 0.0)))


def test_o4_is_square_to_the_line_through_the_point():
    (c,) = through_square_to((0.3, 0.8), AB)
    assert _on(c, (0.3, 0.8)) and _on(c, (0.3, 0.0))
    assert abs(np.dot(c.direction, AB.direction)) <= TOL
    assert _on(AB, c.reflect((0.9, 0.0)))  # AB folds onto itself


def test_o5_two_solutions():
    # C onto edge DA with the crease through the middle of AB: the circle about (1/2, 0)
    # through C meets x = 0 twice.
    creases = point_onto_line_through(C, DA, (0.5, 0.0))
    assert len(creases) == 2
    for c in creases:
        assert _on(DA, c.reflect(C)) and _on(c, (0.5, 0.0))
    # Ordered along DA's direction (downwards from D to A).
    assert creases[0].lands[1] > creases[1].lands[1]


def test_o5_one_solution_where_the_circle_touches():
    # B onto the line x = -1... the circle about A through B touches x = -1 at (-1, 0).
    (c,) = point_onto_line_through(B, L((-1.0, 0.0), (-1.0, 1.0)), A)
    assert np.allclose(c.lands, (-1.0, 0.0), atol=TOL) and _on(c, A)


def test_o5_no_solution_when_the_circle_misses():
    assert point_onto_line_through((0.5, 0.1), CD, (0.5, 0.0)) == []


def test_o5_refuses_a_crease_through_the_point_that_moves():
    with pytest.raises(ConstructionError):
        point_onto_line_through(A, CD, A)


def test_o6_messer_cube_root_of_two():
    """Peter Messer's construction: with the square in thirds, corner B (lower right) onto the
    left edge and the lower third-line's right end (1, 1/3) onto the upper third-line (y = 2/3):
    B lands dividing the left edge cbrt(2) : 1 (from the top)."""
    third, upper = (1.0, 1.0 / 3.0), L((0.0, 2.0 / 3.0), (1.0, 2.0 / 3.0))
    creases = two_points_onto_two_lines(B, DA, third, upper)
    assert len(creases) >= 1
    on_paper = [c for c in creases if 0.0 <= c.lands[1] <= 1.0]
    assert len(on_paper) == 1
    (c,) = on_paper
    assert _on(DA, c.reflect(B)) and _on(upper, c.reflect(third))
    y = c.lands[1]
    assert abs((1.0 - y) / y - 2.0 ** (1.0 / 3.0)) <= 1e-12


def test_o6_three_solutions_are_all_found_and_distinct():
    # A classic three-root case: the parabola-tangent problem with p1, p2 near their lines.
    p1, l1 = (0.0, 0.3), AB
    p2, l2 = (0.35, 0.0), DA
    creases = two_points_onto_two_lines(p1, l1, p2, l2)
    assert len(creases) == 3
    for c in creases:
        assert _on(l1, c.reflect(p1)) and _on(l2, c.reflect(p2))
    xs = [c.lands[0] for c in creases]
    assert xs == sorted(xs) and min(np.diff(xs)) > 1e-6


def test_o6_no_solution():
    # Both points onto the same line from opposite sides of a far point... p1 and p2 coincide
    # and the lines are parallel and apart: one point cannot land on both.
    assert two_points_onto_two_lines((0.5, 0.5), AB, (0.5, 0.5), CD) == []


def test_o7_lands_the_point_with_the_crease_square_to_the_line():
    (c,) = point_onto_line_square_to(B, DA, AB)  # B slides along AB onto DA: the midline x = 1/2
    assert _on(c, (0.5, 0.0)) and _on(c, (0.5, 1.0))
    assert np.allclose(c.reflect(B), A, atol=TOL)
    assert point_onto_line_square_to(B, DA, DA) == []  # l1 along l2: never
    assert point_onto_line_square_to(A, DA, AB) == []  # already on it


def test_crossing_and_clip():
    (c,) = point_onto_point(A, C)
    assert np.allclose(crossing(c, AB), B, atol=TOL)
    assert crossing(c, L((0.0, 1.0), (1.0, 0.0))) is None
    ends = clip_to_polygon(c, np.array([A, B, C, D]), 1e-12)
    assert {tuple(np.round(e, 9)) for e in ends} == {(1.0, 0.0), (0.0, 1.0)}
    (off,) = through((2.0, 0.0), (2.0, 1.0))
    assert clip_to_polygon(off, np.array([A, B, C, D]), 1e-12) is None


_coord = st.floats(-2.0, 2.0, allow_nan=False)
_point = st.tuples(_coord, _coord)


def _line(a, b):
    try:
        return L(a, b)
    except ConstructionError:
        return None


@settings(max_examples=150, deadline=None, derandomize=True)
@given(_point, _point, _point, _point, _point, _point)
def test_every_solution_lands_its_points_on_their_lines(p1, a1, b1, p2, a2, b2):
    l1, l2 = _line(a1, b1), _line(a2, b2)
    if l1 is None or l2 is None or math.dist(a1, b1) < 1e-3 or math.dist(a2, b2) < 1e-3:
        return
    size = 4.0
    cases = []
    try:
        cases += [(c, [(p1, l1)]) for c in point_onto_line_through(p1, l1, p2)]
    except ConstructionError:
        pass
    cases += [(c, [(p1, l1)]) for c in point_onto_line_square_to(p1, l1, l2)]
    try:
        cases += [(c, [(p1, l1), (p2, l2)]) for c in two_points_onto_two_lines(p1, l1, p2, l2)]
    except ConstructionError:
        pass
    try:
        cases += [(c, [(c.moves, l2)]) for c in line_onto_line(l1, l2)]
    except ConstructionError:
        pass
    for crease, pairs in cases:
        for p, line in pairs:
            assert line.distance(crease.reflect(p)) <= TOL * size * 10
