"""The rasteriser's decisions cannot flip on a float's last bits (paper section 5).

Screen coordinates are snapped to 1/256 pixel, coverage is integer edge functions with the
top-left rule, depth is each face's quantised plane with the layer as an integer rank below it
(raster.py); projection and face quantities are written out in one fixed order, in numpy and in
the kernels alike (projection.py, _jit.project). So a frame does not depend on the CPU, the BLAS
or the last bits of the positions: moving every vertex by an ulp, or by 1e-12 relative, leaves
it as it was, on the kernels' path and the reference's.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest

from origami_repl.display import fast, outline, projection, raster
from origami_repl.display.palette import Palette, shade
from origami_repl.display.projection import View, snap
from origami_repl.display.render import render, render_ids, render_ids_reference, render_reference
from scenes import make_scene, square_two_faces, view_of

ROOT = Path(__file__).resolve().parents[2]
PALETTE = Palette()


@pytest.fixture
def numpy_only():
    """Run a function with the kernels off, then put them back as they were."""
    def run(function, *args, **kwargs):
        on = fast.kernels() is not None
        fast.use_kernels(False)
        try:
            return function(*args, **kwargs)
        finally:
            if on:
                fast.use_kernels(True)
    return run


def test_the_kernels_are_used_wherever_numba_imports():
    """No probe of numpy's BLAS or reduction order switches them off any more: the reference's
    arithmetic is written out, so the kernels agree with it by construction."""
    if importlib.util.find_spec("numba") is None:
        pytest.skip("numba is not installed here")
    if os.environ.get("ORIGAMI_NO_JIT", "") not in ("", "0"):
        pytest.skip("ORIGAMI_NO_JIT is set: the kernels are off on purpose")
    assert fast.kernels() is not None
    for gone in ("_check_matmul", "_check_reduction_orders", "_fused", "_matmul"):
        assert not hasattr(fast, gone)


def test_the_kernels_constants_are_the_references():
    if fast.kernels() is None:
        pytest.skip("the compiled kernels are off: numba does not import, or ORIGAMI_NO_JIT")
    K = fast.kernels()
    assert (K.SUBPIXEL, K.GUARD) == (projection.SUBPIXEL, projection.GUARD) == (raster.SUBPIXEL, K.GUARD)
    assert (K.DEPTH_BITS, K.SLOPE_LIMIT, K.DEPTH_LIMIT) == (
        projection.DEPTH_BITS, projection.SLOPE_LIMIT, projection.DEPTH_LIMIT)
    assert (K.RANK_BITS, K.EMPTY, K.ON_EDGE) == (raster.RANK_BITS, raster.EMPTY, outline.ON_EDGE)


def test_snap_rounds_to_the_grid_and_clamps_to_the_guard_band():
    v = np.array([0.0, 1.0, 1.5 / 256, -1.5 / 256, 128.5, 1e300, -np.inf, np.nan])
    assert snap(v).tolist() == [0, 256, 2, -1, 32896, 2 ** 29, -2 ** 29, -2 ** 29]
    # a pixel centre or a half, one ulp either way, is the same grid point
    for x in (1.0, 9.0, 128.5, 248.0, 255.5):
        assert snap(np.nextafter(x, [-np.inf, np.inf])).tolist() == [snap(x)] * 2


def _key_frames(name: str, every: int = 1):
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, palette_of, positions_at, scene_for, view_at

    path = ROOT / "sessions" / f"{name}.ori"
    doc = Interpreter(base_dir=path.parent).load_file(path)
    refs = [FrameRef(-1, 1)] + [FrameRef(i, s.frames) for i, s in enumerate(doc.steps)]
    for ref in refs[::every]:
        mesh, pos, layer = positions_at(doc, ref)
        yield (ref, scene_for(mesh, layer), np.array(pos, dtype=float), view_at(doc, ref),
               palette_of(doc), doc.settings.outlines)


def _moved(rng: np.random.Generator, positions: np.ndarray, how: str) -> np.ndarray:
    """Every coordinate moved in a random direction: by one ulp, or by 1e-12 relative (and by
    1e-12 model units where it is 0: a relative change of 0 would not move it)."""
    sign = rng.choice([-1.0, 1.0], size=positions.shape)
    if how == "ulp":
        return np.nextafter(positions, sign * np.inf)
    return positions + sign * 1e-12 * np.maximum(np.abs(positions), 1.0)


def _fan(n: int, radius: int, rng: np.random.Generator):
    """A fan of n triangles around a pixel centre, its rim vertices on pixel centres (so its
    shared edges run through pixel centres at many slopes), as a scene of one face each."""
    angles = np.sort(rng.uniform(0, 2 * np.pi, n))
    rim = np.round(np.stack([np.cos(angles), np.sin(angles)]) * radius)
    xy = np.concatenate([[[0.0], [0.0]], rim], axis=1)
    positions = np.vstack([xy, np.zeros(n + 1)])
    triangles = [[0, 1 + k, 1 + (k + 1) % n] for k in range(n)]
    return make_scene(triangles, np.arange(n), np.ones(n)), positions


@pytest.mark.parametrize("seed", range(6))
def test_a_pixel_centre_on_a_shared_edge_belongs_to_exactly_one_triangle(seed, numpy_only):
    """The top-left rule (raster.py): triangles sharing edges through pixel centres (a fan
    around a pixel centre, its rim on pixel centres, at scale 1) cover every centre of their
    union exactly once: no centre drawn twice, none lost between them, whichever the slope."""
    rng = np.random.default_rng(seed)
    scene, positions = _fan(int(rng.integers(3, 12)), int(rng.integers(20, 110)), rng)
    view = View(scale=1.0, centre=(128.0, 128.0))
    faces = projection.project_faces(scene, positions, view)
    kept, x, y = raster._oriented(faces.Xi, faces.Yi, np.asarray(scene.triangles))
    owner, row, lo, hi = raster.row_spans(x, y)
    count = np.zeros((258, 258), dtype=np.int64)
    for o, r, a, b in zip(owner, row, lo, hi):
        count[r, a:b + 1] += 1
    assert count.max() == 1  # no centre twice
    # none lost: every centre of the fan's polygon (convex or not, it is a star around the
    # middle) strictly inside, or on its outer boundary, is covered; checked row by row as
    # a run without holes through the middle's row and column
    covered = count[1:257, 1:257] > 0
    assert (covered[127, :].nonzero()[0] == np.arange(covered[127].nonzero()[0][0],
                                                        covered[127].nonzero()[0][-1] + 1)).all()
    assert covered[127, 127]  # the middle itself, a centre on every triangle's corner
    ids = render_ids(scene, positions, view)
    assert np.array_equal(ids, numpy_only(render_ids_reference, scene, positions, view))
    assert np.array_equal(ids >= 0, covered)


def _crease_pixels(scene, positions, view):
    levels = render(scene, positions, view).levels()
    return (levels == np.asarray(shade(PALETTE.front, 5))).all(axis=-1)


@pytest.mark.parametrize("falling", [False, True])
def test_a_45_degree_crease_through_pixel_centres_is_one_clean_line(falling, numpy_only):
    """A flat crease on the unit square's diagonal, which runs through pixel centres at 45
    degrees (X = Y, or X + Y = 257): drawn exactly on those centres, one pixel a row and a
    column, unbroken, from corner to corner (inside the outline ring), and the same after every
    vertex moves by 1e-12 relative (it used to alternate sides where rounding put a centre on
    the diagonal into one face or the other)."""
    if falling:  # the diagonal B D instead of A C
        scene = make_scene([[0, 1, 3], [1, 2, 3]], [0, 1], [0.5, 0.5], edge_faces=[[0, 1]],
                           edge_vertices=[[1, 3]], edge_creased=[True])
        _, positions = square_two_faces()
    else:
        scene, positions = square_two_faces(creased=True)
    view = view_of(0)
    line = _crease_pixels(scene, positions, view)
    rows, cols = np.nonzero(line)
    X, Y = cols + 1, rows + 1
    on_diagonal = (X + Y == 257) if falling else (X == Y)
    assert on_diagonal.all()
    assert sorted(Y.tolist()) == list(range(80, 178))  # every row inside the ring, once
    assert np.unique(X).size == X.size
    rng = np.random.default_rng(45)
    for how in ("ulp", "1e-12"):
        moved = _moved(rng, positions, how)
        assert np.array_equal(_crease_pixels(scene, moved, view), line)
    same = numpy_only(render_reference, scene, positions, view)
    assert same == render(scene, positions, view)


def test_no_lone_outline_pixel_where_creased_faces_meet_at_a_point(numpy_only):
    """Eight faces meeting at the centre of a flat creased square (the preliminary base's
    creases: diagonals and midlines), seen flat and tilted: faces that share only the centre
    vertex are flat there too, so no outline-black pixel sits where the crease lines cross
    (outline.flat_pairs); the only outline is the paper's edge."""
    c = [[0.0, 1.0, 1.0, 0.0, 0.5, 1.0, 0.5, 0.0, 0.5],
         [0.0, 0.0, 1.0, 1.0, 0.0, 0.5, 1.0, 0.5, 0.5],
         [0.0] * 9]
    positions = np.array(c)
    # corners 0-3, edge midpoints 4-7, centre 8; eight triangles around the centre
    ring = [0, 4, 1, 5, 2, 6, 3, 7]
    triangles = [[8, ring[k], ring[(k + 1) % 8]] for k in range(8)]
    edge_faces = [[k, (k + 1) % 8] for k in range(8)]
    edge_vertices = [[8, ring[(k + 1) % 8]] for k in range(8)]
    scene = make_scene(triangles, np.arange(8), np.full(8, 0.125), edge_faces=edge_faces,
                       edge_vertices=edge_vertices, edge_creased=[True] * 8)
    for theta in (0.0, -35.0, 20.0):
        view = view_of(theta)
        store = render(scene, positions, view)
        assert store == numpy_only(render_reference, scene, positions, view)
        levels = store.levels()
        ids = render_ids(scene, positions, view)
        paper = ids >= 0
        inner = paper.copy()  # paper pixels whose four neighbours are paper
        inner[1:] &= paper[:-1]
        inner[:-1] &= paper[1:]
        inner[:, 1:] &= paper[:, :-1]
        inner[:, :-1] &= paper[:, 1:]
        black = (levels == np.asarray(PALETTE.outline)).all(axis=-1)
        assert not (black & inner).any(), theta


def test_the_preliminary_bases_crossing_creases_show_no_outline_pixel():
    """The shipped preliminary_base.ori, its key frame with all creases made and the sheet flat
    again: no outline pixel inside the square (there was one where the creases cross)."""
    frames = list(_key_frames("preliminary_base"))
    ref, scene, pos, view, palette, lines = frames[3]
    ids = render_ids(scene, pos, view)
    levels = render(scene, pos, view, palette, lines).levels()
    paper = ids >= 0
    rows, cols = np.nonzero(paper)
    inner = np.zeros_like(paper)
    inner[rows.min() + 1:rows.max(), cols.min() + 1:cols.max()] = True
    black = (levels == np.asarray(palette.outline)).all(axis=-1)
    assert paper[inner].all() and not black[inner].any()


@pytest.mark.parametrize("scale", [1e6, 1e12, 1e19])
def test_geometry_far_past_the_guard_band_is_cheap_and_no_error(scale, numpy_only):
    """A view zoomed in so far that vertices land beyond the guard band (2^21 pixels): they are
    pulled in to it before the integer edge functions (no int64 overflow, no error), and both
    paths give the same frame."""
    scene, positions = square_two_faces(creased=True)
    view = View(scale=scale, pivot=(0.3, 0.6, 0.0), centre=(128.5, 100.25))
    got = render(scene, positions, view)
    assert got == numpy_only(render_reference, scene, positions, view)
