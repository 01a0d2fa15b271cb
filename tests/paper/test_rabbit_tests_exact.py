"""The rabbit ear's region tests (rabbit_ear._classify: which angle at the incenter each face lies
in, and whether it lies wholly inside the triangle ABC, which decides the layers that fold) take
their cross products by geometry.cross3 (as reverse_bend's motion does) and their edges once per
triangle. Both must answer exactly as np.cross and the test written out edge by edge do, on
points on, just inside and just outside a border as well."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_repl.paper.geometry import cross3 as _cross3
from origami_repl.paper.rabbit_ear import _inside, _inside_test


def inside_by_np_cross(tri, x, g, tol):
    p, q, r = tri
    turn = np.sign(np.cross(q - p, r - p) @ g)
    for u, v in ((p, q), (q, r), (r, p)):
        d = v - u
        if turn * (np.cross(d, x - u) @ g) < -tol * np.linalg.norm(d):
            return False
    return True


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_cross3_is_np_cross_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    for scale in (1e-9, 1.0, 1e6):
        a, b = rng.normal(size=3) * scale, rng.normal(size=3)
        assert np.array_equal(_cross3(a, b), np.cross(a, b))
        assert np.array_equal(_cross3(a, a), np.cross(a, a))


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_inside_answers_as_the_test_with_np_cross(seed, tilted):
    rng = np.random.default_rng(seed)
    g = np.array([0.0, 0.0, 1.0]) if not tilted else rng.normal(size=3)
    g /= np.linalg.norm(g)
    e1 = np.cross(g, [1.0, 0.0, 0.0] if abs(g[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(g, e1)
    place = lambda uv: uv[0] * e1 + uv[1] * e2
    tri = tuple(place(rng.uniform(-200, 200, 2)) for _ in range(3))
    tol = 1e-5
    test = _inside_test(tri, g, tol)
    xs = [place(rng.uniform(-200, 200, 2)) for _ in range(20)]
    for k in range(3):  # on an edge, and a hair either side of the tolerance
        u, v = tri[k], tri[(k + 1) % 3]
        d = (v - u) / np.linalg.norm(v - u)
        out = np.cross(g, d)
        m = u + rng.uniform(0, 1) * (v - u)
        xs += [m, u, m + 0.999 * tol * out, m + 1.001 * tol * out, m - 0.999 * tol * out, m - 1.001 * tol * out]
    answers = set()
    for x in xs:
        want = inside_by_np_cross(tri, x, g, tol)
        assert test(x) == _inside(tri, x, g, tol) == want
        answers.add(want)
    assert answers == {True, False}
