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


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_random_polygons_touching_sharing_edges_and_barely_overlapping(seed):
    """Random convex polygons (3-7 corners), plus: each one's mirror across one of its edges
    (touching along that edge only), and copies pushed eps/4, eps and 4 eps into the original
    across that edge (inside the tolerance, on it, beyond it)."""
    rng = np.random.default_rng(seed)
    eps = 1e-6
    polys = [_convex(rng, rng.uniform(-50, 50, 2), rng.uniform(1, 30), int(rng.integers(3, 8)))
             for _ in range(12)]
    extra = []
    for p in polys[:6]:
        a, b = p[0], p[1]
        d = (b - a) / np.linalg.norm(b - a)
        n = np.array([-d[1], d[0]])  # points into p (counter-clockwise)
        rel = p - a
        mirror = a + rel - 2 * np.outer(rel @ n, n)
        extra.append(mirror[::-1].copy())
        for push in (0.25, 1.0, 4.0):
            extra.append(mirror[::-1] + push * eps * n)
    polys += extra
    want = one_by_one(polys, eps)
    assert overlapping_polygons(polys, eps) == want
    assert overlapping_polygons(polys[:1], eps) == []
    # The compiled pair loop (overlap_jit) and the numpy arrays decide every pair alike, with
    # and without a mask of the pairs wanted (folds.py's buried-flap test passes one).
    from origami_repl.paper import geometry

    verts = np.empty((len(polys), 7, 2))
    for i, p in enumerate(polys):
        verts[i, : len(p)], verts[i, len(p):] = p, p[-1]
    assert geometry._overlapping_numpy(polys, verts, eps, None) == want
    wanted = rng.random((len(polys), len(polys))) < 0.3
    masked = [(i, j) for i, j in want if wanted[i, j] or wanted[j, i]]
    assert overlapping_polygons(polys, eps, wanted) == masked
    assert geometry._overlapping_numpy(polys, verts, eps, wanted) == masked
