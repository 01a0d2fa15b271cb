"""All face pairs of a plane tested for shared area at once (geometry.overlapping_polygons) give
exactly the pairs the one-pair separating-axis test (convex_overlap) gives: the layer order of
every named fold and collapse (layers.order_from_approach) and the buried-flap rule of flap
folds (layers.overlapping_pairs) are built on these pairs, so one pair more or less would change
a model's layers."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_repl.language.interpreter import Interpreter
from kernels import compiled_or_skip
from origami_repl.paper import geometry, overlap_jit
from origami_repl.paper.geometry import convex_overlap, overlapping_polygons
from origami_repl.paper.layers import in_plane, plane_groups

ROOT = Path(__file__).resolve().parents[2]
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


def one_by_one(polys, eps):
    return [(i, j) for i in range(len(polys)) for j in range(i + 1, len(polys))
            if convex_overlap(polys[i], polys[j], eps)]


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_every_plane_of_every_step_gives_the_pairs_of_the_one_pair_test(session):
    """Start and end state of each step (the end states are where layers come to lie on each
    other), at the tolerance of overlapping_pairs and at order_from_approach's (10x)."""
    doc = Interpreter(base_dir=session.parent).load_file(session)
    tested = 0
    for step in doc.steps:
        for sheet in (step.start, step.end):
            normals = sheet.face_normals
            for members, gn in plane_groups(sheet, sheet.positions, normals):
                if len(members) < 2:
                    continue
                flat = in_plane(sheet, sheet.positions, members, gn)
                polys = [flat[int(f)] for f in members]
                for eps in (sheet.eps, sheet.eps * 10):
                    assert overlapping_polygons(polys, eps) == one_by_one(polys, eps), step.text
                tested += len(polys) * (len(polys) - 1) // 2
    assert tested > 0


def _convex(rng, centre, radius, k):
    angles = np.sort(rng.uniform(0, 2 * np.pi, k))
    return centre + radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)


def _polygons(rng, eps, count=12):
    """Random convex polygons (3-7 corners); for the first half, each one's mirror across its
    first edge (touching along that edge only), and copies pushed eps/4, eps and 4 eps into the
    original across that edge."""
    polys = [_convex(rng, rng.uniform(-50, 50, 2), rng.uniform(1, 30), int(rng.integers(3, 8)))
             for _ in range(count)]
    extra = []
    for p in polys[: count // 2]:
        a, b = p[0], p[1]
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])  # points into p (counter-clockwise)
        rel = p - a
        mirror = a + rel - 2 * np.outer(rel @ n, n)
        extra.append(mirror[::-1].copy())
        for push in (0.25, 1.0, 4.0):
            extra.append(mirror[::-1] + push * eps * n)
    return polys + extra


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_random_polygons_touching_sharing_edges_and_barely_overlapping(seed):
    """Random convex polygons (3-7 corners), plus: each one's mirror across one of its edges
    (touching along that edge only), and copies pushed eps/4, eps and 4 eps into the original
    across that edge (inside the tolerance, on it, beyond it)."""
    rng = np.random.default_rng(seed)
    eps = 1e-6
    polys = _polygons(rng, eps)
    want = one_by_one(polys, eps)
    assert overlapping_polygons(polys, eps) == want
    assert overlapping_polygons(polys[:1], eps) == []
    # Both ways of testing every pair, the numpy arrays and (where it is on) the compiled pair
    # loop, decide every pair as convex_overlap does, with and without a mask of the pairs
    # wanted (folds.py's buried-flap test passes one).
    verts = _padded(polys)
    assert geometry._overlapping_numpy(polys, verts, eps, None) == want
    wanted = rng.random((len(polys), len(polys))) < 0.3
    masked = [(i, j) for i, j in want if wanted[i, j] or wanted[j, i]]
    assert overlapping_polygons(polys, eps, wanted) == masked
    assert geometry._overlapping_numpy(polys, verts, eps, wanted) == masked


def _padded(polys):
    verts = np.empty((len(polys), max(len(p) for p in polys), 2))
    for i, p in enumerate(polys):
        verts[i, : len(p)], verts[i, len(p):] = p, p[-1]
    return verts


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([1e-6, 1e-3, 0.5]))
def test_the_compiled_pair_loop_keeps_the_pairs_and_unsure_pairs_of_the_numpy_arrays(seed, eps):
    """overlap_jit's kernel, called as overlapping_polygons calls it, against _overlapping_numpy
    on the same padded arrays: every pair alike, with and without a mask. (With the kernel off,
    overlapping_polygons is _overlapping_numpy: skipped, saying why.)"""
    kernel = compiled_or_skip(overlap_jit)
    rng = np.random.default_rng(seed)
    polys = _polygons(rng, eps)
    verts = _padded(polys)
    n = len(polys)
    for wanted in (None, rng.random((n, n)) < 0.4):
        want = geometry._overlapping_numpy(polys, verts, eps, wanted)
        cap = n * (n - 1) // 2
        ii, jj = np.empty(cap, dtype=np.int64), np.empty(cap, dtype=np.int64)
        unsure = np.empty(cap, dtype=np.bool_)
        margin = 1e-12 * max(1.0, float(np.abs(verts).max()))
        mask = wanted if wanted is not None else np.zeros((1, 1), dtype=np.bool_)
        m = kernel(verts, float(eps), margin, mask, wanted is not None, ii, jj, unsure)
        candidates = list(zip(ii[:m].tolist(), jj[:m].tolist()))
        assert candidates == sorted(candidates) and set(want) <= set(candidates)
        decided = [(i, j) for (i, j), u in zip(candidates, unsure[:m].tolist())
                   if not u or convex_overlap(polys[i], polys[j], eps)]
        assert decided == want
        assert overlapping_polygons(polys, eps, wanted) == want  # the public call takes the kernel
