"""layers._clip (the shared region of two overlapping faces, whose centre order_from_approach
reads the faces' heights at) is the numpy Sutherland-Hodgman clip it replaced, bit for bit: the
layer order of every named fold depends on which face is higher there."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_repl.paper.layers import _ccw, _clip


def numpy_clip(subject, clip):
    out = subject
    c = clip if _ccw(clip) else clip[::-1]
    for i in range(len(c)):
        a, b = c[i], c[(i + 1) % len(c)]
        if len(out) == 0:
            break
        inp, out = out, []
        for j in range(len(inp)):
            p, q = inp[j], inp[(j + 1) % len(inp)]
            sp = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
            sq = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
            if sp >= 0:
                out.append(p)
            if sp * sq < 0:
                out.append(p + (q - p) * (sp / (sp - sq)))
        out = np.array(out).reshape(-1, 2)
    return np.asarray(out).reshape(-1, 2)


def _convex(rng, k, clockwise):
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    poly = rng.uniform(-20, 20, 2) + rng.uniform(1, 40) * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    return poly[::-1].copy() if clockwise else poly


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 7), st.integers(3, 7), st.booleans())
def test_clip_is_the_numpy_clip_bit_for_bit(seed, k1, k2, clockwise):
    rng = np.random.default_rng(seed)
    p, q = _convex(rng, k1, False), _convex(rng, k2, clockwise)
    want = numpy_clip(p, q)
    for got in (_clip(p, q), _clip(p, q, _ccw(q))):
        assert got.shape == want.shape
        assert np.array_equal(got, want)
    # Disjoint polygons clip to nothing.
    assert len(_clip(p, q + 200.0)) == 0


def roll_ccw(poly):
    x, y = poly[:, 0], poly[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) >= 0


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 12), st.booleans())
def test_orientation_and_centre_are_numpys(seed, k, clockwise):
    """_ccw (np.roll as a cached index) and _centre (the clipped region's centre, where the
    heights are read) give numpy's answers exactly: np.roll's orientation and mean(axis=0)."""
    from origami_repl.paper.layers import _centre, _clip_points

    rng = np.random.default_rng(seed)
    p, q = _convex(rng, k, False), _convex(rng, k, clockwise)
    assert _ccw(q) == roll_ccw(q) == (not clockwise)
    region = _clip_points(p.tolist(), q)
    if region:
        assert np.array_equal(np.array(_centre(region)), np.array(region).mean(axis=0))
    assert _centre(p.tolist()) == tuple(p.mean(axis=0))


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_compiled_clip_centres_are_the_python_clips_bit_for_bit(seed):
    """clip_jit's kernel (all pairs of a plane in one call) gives each pair's corner count and
    centre exactly as _clip_points and _centre do: polygons of 3-8 corners, either orientation,
    overlapping, apart, identical, one inside the other."""
    import pytest

    from origami_repl.paper import clip_jit
    from origami_repl.paper.layers import _centre, _clip_points

    kernel = clip_jit.compiled()
    if kernel is None:
        pytest.skip(f"clip_jit is off: {clip_jit.compiled.why_off()}")
    rng = np.random.default_rng(seed)
    polys = [_convex(rng, int(rng.integers(3, 9)), bool(rng.integers(2))) for _ in range(10)]
    polys += [polys[0].copy(), 0.5 * polys[1] + 0.25 * polys[1].mean(axis=0)]
    n = len(polys)
    pairs = [(i, j) for i in range(n) for j in range(n) if i != j]
    k = max(len(p) for p in polys)
    verts = np.zeros((n, k, 2))
    for i, p in enumerate(polys):
        verts[i, : len(p)] = p
    ccw = np.array([_ccw(p) for p in polys])
    sizes, centres = np.empty(len(pairs), dtype=np.int64), np.empty((len(pairs), 2))
    kernel(verts, np.array([len(p) for p in polys], dtype=np.int64), ccw,
           np.array([i for i, _ in pairs], dtype=np.int64), np.array([j for _, j in pairs], dtype=np.int64), sizes, centres)
    for m, (i, j) in enumerate(pairs):
        region = _clip_points(polys[i].tolist(), polys[j], bool(ccw[j]))
        assert sizes[m] == len(region)
        if region:
            assert centres[m].tolist() == list(_centre(region))
