"""The compiled kernels (display/_jit.py) against the numpy reference they repeat, bit for bit.

Every frame is drawn twice: once with the kernels, once with numpy alone (the kernels switched
off, so even the frame store is packed by numpy), and the two frame stores must be equal, as
must their planes, levels and 24-bit images. No timing here: speed is bench/'s business.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest

from origami_repl.display import fast
from origami_repl.display.framestore import SIZE, FrameStore
from origami_repl.display.palette import Palette
from origami_repl.display.projection import View
from origami_repl.display.render import render, render_ids, render_ids_reference, render_reference
from origami_repl.display.scene import Scene

def _why_off() -> str:
    flag = os.environ.get("ORIGAMI_NO_JIT", "")
    if flag not in ("", "0"):
        return f"ORIGAMI_NO_JIT={flag} is set: the compiled drawing kernels are off"
    if importlib.util.find_spec("numba") is None:
        return "numba is not installed: the compiled drawing kernels are off"
    return "origami_repl.display._jit does not import: the compiled drawing kernels are off"


pytestmark = pytest.mark.skipif(fast.kernels() is None, reason=_why_off())

SESSIONS = sorted((Path(__file__).resolve().parents[2] / "sessions").glob("*.ori"))


@pytest.fixture
def numpy_only():
    """Run a function with the kernels off, then switch them back on."""
    def run(function, *args, **kwargs):
        fast.use_kernels(False)
        try:
            return function(*args, **kwargs)
        finally:
            fast.use_kernels(True)
    return run


def same_frame(a: FrameStore, b: FrameStore) -> None:
    assert a == b
    assert np.array_equal(a.planes, b.planes)
    assert np.array_equal(a.to_rgb24(), b.to_rgb24())


def random_sheet(rng: np.random.Generator, n: int) -> tuple[Scene, np.ndarray]:
    """An n x n grid of triangle faces, crumpled, with random layers, creases and flat parts."""
    k = np.arange(n + 1) / n
    u, v = np.meshgrid(k, k)
    paper = np.stack([u.ravel(), v.ravel()], axis=1)
    vid = lambda i, j: j * (n + 1) + i  # noqa: E731
    faces = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
            faces += [(a, b, d), (b, c, d)] if rng.random() < 0.5 else [(a, b, c), (a, c, d)]
    faces = np.array(faces)
    z = np.where(rng.random(paper.shape[0]) < 0.5, 0.0, rng.normal(0, 0.3, paper.shape[0]))
    positions = np.vstack([paper.T + rng.normal(0, 0.02, paper.T.shape) * (z != 0), z])
    if rng.random() < 0.3:  # fold a part flat over the rest: coplanar layers tie in depth
        moved = paper[:, 0] > 0.5
        positions[0, moved] = 1.0 - paper[moved, 0]
        positions[1, moved] = paper[moved, 1]
        positions[2, moved] = 0.0
    edges: dict[tuple[int, int], list[int]] = {}
    for f, tri in enumerate(faces.tolist()):
        for x, y in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges.setdefault((min(x, y), max(x, y)), []).append(f)
    inner = [(e, fs) for e, fs in edges.items() if len(fs) == 2]
    e1, e2 = paper[faces[:, 1]] - paper[faces[:, 0]], paper[faces[:, 2]] - paper[faces[:, 0]]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    scene = Scene(
        triangles=faces,
        triangle_face=np.arange(len(faces)),
        face_area=area,
        face_layer=rng.integers(-3, 4, len(faces)).astype(float),
        edge_faces=np.array([fs for _, fs in inner]).reshape(-1, 2),
        edge_vertices=np.array([e for e, _ in inner]).reshape(-1, 2),
        edge_creased=rng.random(len(inner)) < 0.5,
    )
    return scene, positions


@pytest.mark.parametrize("seed", range(40))
def test_random_crumpled_sheets_match_the_reference(seed, numpy_only):
    rng = np.random.default_rng(seed)
    scene, positions = random_sheet(rng, int(rng.integers(1, 9)))
    view = View(theta_deg=float(rng.uniform(-180, 180)), pivot=(0.5, 0.5, 0.0),
                scale=float(rng.choice([30.0, 100.0, 180.0, 400.0])),
                centre=tuple(rng.uniform(60, 200, 2)))
    palette = Palette(crease=None if rng.random() < 0.5 else (0, 7, 0))
    for outlines in (True, False):
        got = render(scene, positions, view, palette, outlines=outlines)
        same_frame(got, numpy_only(render_reference, scene, positions, view, palette,
                                   outlines=outlines))
    assert np.array_equal(render_ids(scene, positions, view),
                          numpy_only(render_ids_reference, scene, positions, view))


@pytest.mark.parametrize("n, seed", [(12, 0), (12, 1), (17, 2), (17, 3)])
def test_sheets_either_side_of_the_dense_limit_match_the_reference(n, seed, numpy_only):
    """The kernels look face pairs up two ways by face count: one class per pair and frame (up
    to fast.DENSE_FACES = 512: n = 12 gives 288 faces), or the hash, each boundary of a pair
    with an edge tested (above: n = 17 gives 578); each must give the reference's frame,
    outlines and crease lines included."""
    assert 2 * 12 ** 2 <= fast.DENSE_FACES < 2 * 17 ** 2
    rng = np.random.default_rng(500 + seed)
    scene, positions = random_sheet(rng, n)
    for theta in (-30.0, 0.0, 150.0):
        view = View(theta_deg=theta, pivot=(0.5, 0.5, 0.0), scale=180.0, centre=(128.0, 128.0))
        palette = Palette(crease=None if seed % 2 else (0, 7, 0))
        same_frame(render(scene, positions, view, palette),
                   numpy_only(render_reference, scene, positions, view, palette))


def test_pixel_centres_on_edges_and_grid_aligned_sheets(numpy_only):
    """Scale 1 and whole-number positions put vertices and edges exactly on pixel centres."""
    rng = np.random.default_rng(99)
    for n in (1, 2, 5, 16):
        scene, _ = random_sheet(rng, n)
        k = np.arange(n + 1) * (200 // n)
        u, v = np.meshgrid(k, k)
        positions = np.vstack([u.ravel(), v.ravel(), np.zeros(u.size)]).astype(float)
        for centre in ((28.0, 28.0), (27.5, 28.5)):
            view = View(scale=1.0, centre=centre)
            same_frame(render(scene, positions, view),
                       numpy_only(render_reference, scene, positions, view))


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_every_frame_of_the_shipped_sessions_matches_the_reference(session, numpy_only):
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import iter_frames

    doc = Interpreter(base_dir=session.parent).load_file(session)
    fast_frames = list(iter_frames(doc))
    slow_frames = numpy_only(lambda: list(iter_frames(doc)))
    assert len(fast_frames) == len(slow_frames)
    for a, b in zip(fast_frames, slow_frames):
        same_frame(a, b)


def test_frame_store_packing_matches_numpy(numpy_only):
    rng = np.random.default_rng(5)
    levels = rng.integers(0, 8, size=(SIZE, SIZE, 3), dtype=np.uint8)
    table = rng.integers(0, 8, size=(30, 3))
    index = rng.integers(0, 30, size=(SIZE, SIZE))
    cases = [(lambda: FrameStore.from_levels(levels), levels),
             (lambda: FrameStore.from_indexed(table, index), table[index]),
             (lambda: FrameStore(FrameStore.from_levels(levels).planes), levels)]
    for make, expected in cases:
        got, want = make(), numpy_only(make)
        same_frame(got, want)
        assert np.array_equal(got.levels(), expected)
        assert np.array_equal(numpy_only(want.levels), expected)


@pytest.mark.parametrize("seed", range(12))
def test_face_pairs_decided_per_frame_agree_with_each_boundarys_test(seed):
    """outline.py hides a boundary on a flat interior edge (its midpoint within ON_EDGE of the
    edge). The kernels decide most face pairs once per frame (`_jit.classify_pairs`); wherever
    they do, every boundary of the pair in the id buffer gets the reference's own answer.
    Sheets flat with their vertices jittered in the plane (obtuse triangles), or folded flat
    over themselves (coplanar faces overlapping), are where a per-pair rule could go wrong."""
    from origami_repl.display import _jit
    from origami_repl.display.outline import COPLANAR, LEVEL, LINE, RISING, _changes, _flat_edges
    from origami_repl.display.projection import project_faces

    rng = np.random.default_rng(1000 + seed)
    scene, positions = random_sheet(rng, int(rng.integers(2, 9)))
    if seed % 2 == 0:  # flat, jittered in the plane
        positions[2] = 0.0
        positions[:2] += rng.normal(0, 0.25 / scene.face_count ** 0.5, positions[:2].shape)
    view = View(theta_deg=float(rng.uniform(-60, 60)), pivot=(0.5, 0.5, 0.0),
                scale=float(rng.choice([100.0, 180.0, 400.0])), centre=(128.0, 128.0))
    faces = project_faces(scene, positions, view)
    ids = render_ids(scene, positions, view)
    p, q, mid_x, mid_y = _changes(ids)
    ip, iq = ids.ravel()[p], ids.ravel()[q]
    both = (ip >= 0) & (iq >= 0)
    ip, iq, mid_x, mid_y = ip[both], iq[both], mid_x[both], mid_y[both]
    hidden, creased, side = _flat_edges(scene, faces, ip, iq, mid_x, mid_y)

    arrays = fast.scene_arrays(scene)
    na, nb = faces.normals[arrays.edge_a], faces.normals[arrays.edge_b]
    coplanar = np.abs(na[:, 0] * nb[:, 0] + na[:, 1] * nb[:, 1] + na[:, 2] * nb[:, 2]) > COPLANAR
    f = scene.face_count
    want = np.minimum(ip, iq) * f + np.maximum(ip, iq)
    classes = np.full((f + 1) ** 2, _jit.OUTLINE, dtype=np.uint8)
    band = np.full((_jit.BANDS, 6), np.nan)
    band_value = np.zeros(_jit.BANDS, dtype=np.uint8)
    _jit.classify_pairs(classes, f, arrays.keys, arrays.key_edge, coplanar, arrays.edge_a,
                        arrays.edge_b, arrays.edge_v, arrays.edge_creased, arrays.face_vstart,
                        arrays.face_verts, faces.X, faces.Y, band, band_value)
    decided = 0
    banded = 0  # boundaries a band record decided
    for key in np.unique(want):
        start = int(np.searchsorted(arrays.keys, key))
        a, b = divmod(int(key), f)
        got = classes[(a + 1) * (f + 1) + b + 1]
        if start == arrays.keys.size or arrays.keys[start] != key:
            assert not hidden[want == key].any()  # no shared edge: always an outline
            assert got == _jit.OUTLINE
            continue
        assert classes[(b + 1) * (f + 1) + a + 1] == got  # either order of the pair
        at = want == key
        if got == _jit.TEST_EACH:
            continue
        if got >= _jit.BAND:  # decided boundary by boundary, from the pair's record
            k = np.uint64(got - _jit.BAND)
            each = np.array([_jit._band_class(band, band_value, k, float(x), float(y))
                             for x, y in zip(mid_x[at], mid_y[at])])
            by_band = each != _jit.TEST_EACH
            banded += int(by_band.sum())
            got = int(band_value[k])
            at = np.flatnonzero(at)[by_band]
        decided += got != _jit.OUTLINE
        crease_classes = {_jit.CREASE_LINE: LINE, _jit.CREASE_RISING: RISING,
                          _jit.CREASE_LEVEL: LEVEL}
        expect_hidden = got == _jit.HIDDEN or got in crease_classes
        assert (hidden[at] == expect_hidden).all(), (key, got)
        assert (creased[at] == (got in crease_classes)).all(), (key, got)
        if got in crease_classes:  # and the side its line is drawn on
            assert (side[at] == crease_classes[got]).all(), (key, got)
    if seed % 2 == 0:  # the flat sheets have pairs decided flat: the rule was put to the test
        assert decided > 0 and banded > 0


@pytest.mark.parametrize("creased", [False, True])
def test_boundaries_past_a_flat_edges_end_get_the_references_outline(creased, numpy_only):
    """Two coplanar triangles on either side of their edge UV, both apexes a little past V:
    the pair is decided boundary by boundary from its band record (`_jit.classify_pairs`,
    BAND + k). Past V the two triangles' pixels still meet, in the thin wedge between their
    other edges, for several pixels; the reference hides (or draws as a crease line) only the
    boundaries within ON_EDGE of segment UV, and draws the others as outlines. The kernels
    trust the band only up to half a pixel past the ends; so every frame here has both kinds,
    each as the reference has it."""
    from origami_repl.display import _jit
    from origami_repl.display.outline import _changes, _flat_edges
    from origami_repl.display.projection import project_faces

    length, past, half_width = 120.0, 40.0, 4.0  # pixels; the wedge is 8 px wide 40 px past V
    points = np.array([[0.0, 0.0], [length, 0.0], [length + past, half_width],
                       [length + past, -half_width]])
    scene = Scene(triangles=np.array([[0, 1, 2], [1, 0, 3]]), triangle_face=np.arange(2),
                  face_area=np.full(2, 0.5 * length * half_width), face_layer=np.zeros(2),
                  edge_faces=np.array([[0, 1]]), edge_vertices=np.array([[0, 1]]),
                  edge_creased=np.array([creased]))
    rng = np.random.default_rng(7 + creased)
    outlined = flat = 0
    for _ in range(12):
        turn = rng.uniform(0, 2 * np.pi)
        rotate = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
        xy = points @ rotate.T - [length / 2, 0.0]
        positions = np.vstack([xy.T, np.zeros(4)])
        view = View(scale=1.0, centre=tuple(rng.uniform(120, 136, 2)))
        faces = project_faces(scene, positions, view)
        arrays = fast.scene_arrays(scene)
        classes = np.zeros(9, dtype=np.uint8)
        _jit.classify_pairs(classes, 2, arrays.keys, arrays.key_edge, np.array([True]),
                            arrays.edge_a, arrays.edge_b, arrays.edge_v, arrays.edge_creased,
                            arrays.face_vstart, arrays.face_verts, faces.X, faces.Y,
                            np.empty((_jit.BANDS, 6)), np.empty(_jit.BANDS, dtype=np.uint8))
        assert classes[1 * 3 + 2] >= _jit.BAND  # the pair (0, 1): a band record
        got = render(scene, positions, view)
        same_frame(got, numpy_only(render_reference, scene, positions, view))
        ids = render_ids(scene, positions, view)
        p, q, mid_x, mid_y = _changes(ids)
        ip, iq = ids.ravel()[p], ids.ravel()[q]
        both = (ip >= 0) & (iq >= 0)
        hidden, _, _ = _flat_edges(scene, faces, ip[both], iq[both], mid_x[both], mid_y[both])
        outlined += int((~hidden).sum())
        flat += int(hidden.sum())
    assert outlined > 0 and flat > 0  # boundaries of the pair of both kinds


def test_pairs_past_the_last_band_record_are_tested_each(numpy_only):
    """A frame has _jit.BANDS band records; a flat 16 x 16 sheet (512 faces, still one class
    per pair) has more pairs that would take one: those after the last are TEST_EACH, every
    boundary tested as the reference does, and the frame is the reference's."""
    from origami_repl.display import _jit
    from origami_repl.display.projection import project_faces

    rng = np.random.default_rng(16)
    scene, positions = random_sheet(rng, 16)
    positions[2] = 0.0
    assert scene.face_count <= fast.DENSE_FACES
    view = View(theta_deg=20.0, pivot=(0.5, 0.5, 0.0), scale=180.0, centre=(128.0, 128.0))
    faces = project_faces(scene, positions, view)
    arrays = fast.scene_arrays(scene)
    f = scene.face_count
    classes = np.zeros((f + 1) ** 2, dtype=np.uint8)
    _jit.classify_pairs(classes, f, arrays.keys, arrays.key_edge,
                        np.ones(arrays.edge_a.shape[0], dtype=bool), arrays.edge_a, arrays.edge_b,
                        arrays.edge_v, arrays.edge_creased, arrays.face_vstart, arrays.face_verts,
                        faces.X, faces.Y, np.empty((_jit.BANDS, 6)),
                        np.empty(_jit.BANDS, dtype=np.uint8))
    assert set(range(_jit.BAND, 256)) <= set(classes.tolist())  # every record used...
    assert (classes == _jit.TEST_EACH).any()  # ... and pairs left to be tested each
    for palette in (Palette(), Palette(crease=(0, 7, 0))):
        same_frame(render(scene, positions, view, palette),
                   numpy_only(render_reference, scene, positions, view, palette))


@pytest.mark.parametrize("faces", [1, 5, 63, 64, 700])
def test_groups_drawn_from_the_pixel_tables_are_the_colour_picked_per_pixel(faces):
    """compose draws a group of eight pixels that is not of one face from `_jit.pixel_tables`
    (one load a pixel by its mark and id); `_jit._mixed_group` picks each pixel's colour as
    render.render does (outline on bit 1, else background where no face is, else the crease
    shade on bit 2, else the face's shade) and packs it. Every group, any ids and marks,
    face counts either side of a power of two (the tables' row length), must agree."""
    from origami_repl.display import _jit

    rng = np.random.default_rng(faces)
    groups = SIZE * SIZE // 8
    ids = rng.integers(-1, faces, SIZE * SIZE + _jit.PAD).astype(np.int32)
    line = rng.choice(np.arange(4, dtype=np.uint8), SIZE * SIZE, p=[0.7, 0.1, 0.1, 0.1])
    one_face = rng.random(groups) < 0.3  # some groups of one face and no line, too
    for g in np.flatnonzero(one_face):
        ids[8 * g:8 * g + 8] = ids[8 * g]
        line[8 * g:8 * g + 8] = 0
    table = rng.integers(0, 512, 2 * faces + 2).astype(np.uint16)
    row_lo = np.zeros(SIZE, dtype=np.int64)
    row_hi = np.full(SIZE, SIZE - 1, dtype=np.int64)
    low = np.zeros(groups, dtype=np.uint64)
    high = np.zeros(groups, dtype=np.uint8)
    _jit.compose(ids, line, table, faces, low, high, row_lo, row_hi)
    want_low = np.zeros(groups, dtype=np.uint64)
    want_high = np.zeros(groups, dtype=np.uint8)
    for g in range(groups):
        _jit._mixed_group(ids, line, table, faces, want_low, want_high, 2 * faces,
                          2 * faces + 1, np.uint64(g))
    assert np.array_equal(low, want_low)
    assert np.array_equal(high, want_high)


def kernel_projection(scene, positions, view):
    """_jit.project's outputs for one frame, as fast.draw_frame feeds it."""
    from origami_repl.display import _jit

    a = fast.scene_arrays(scene)
    n, f = positions.shape[1], scene.face_count
    out = dict(p=np.empty((3, n)), X=np.empty(n), Y=np.empty(n),
               Xi=np.empty(n, dtype=np.int64), Yi=np.empty(n, dtype=np.int64),
               cross=np.empty((f, 3)), normals=np.empty((f, 3)),
               side=np.empty(f, dtype=np.int64), brightness=np.empty(f, dtype=np.int64),
               plane=np.empty((f, 3), dtype=np.int64), rank=np.empty(f, dtype=np.int64))
    _jit.project(np.ascontiguousarray(positions), fast._packed_view(view), a.tri, a.tri_face, f,
                 a.face_area, a.face_vstart, a.face_verts, a.rank_pos, a.rank_neg, *out.values())
    return out


@pytest.mark.parametrize("seed", range(8))
def test_the_kernels_projection_is_the_references_bit_for_bit(seed):
    """Section 5.2 - 5.5: view space, snapped screen coordinates, normals, front/back side,
    brightness and depth planes, computed by _jit.project with the expressions
    projection.project_faces writes out (no BLAS, no einsum, no norm: the same operations in
    the same order), must be the reference's bits exactly, on any machine."""
    from origami_repl.display.projection import project_faces, view_space
    from origami_repl.display.raster import layer_ranks

    rng = np.random.default_rng(300 + seed)
    scene, positions = random_sheet(rng, int(rng.integers(1, 12)))
    positions = positions * float(rng.choice([1.0, 1e-3, 250.0]))
    view = View(theta_deg=float(rng.uniform(-180, 180)), pivot=tuple(rng.normal(0, 2, 3)),
                scale=float(rng.choice([1.0, 30.0, 180.0, 1e6])),
                centre=tuple(rng.uniform(60, 200, 2)))
    want = project_faces(scene, positions, view)
    got = kernel_projection(scene, positions, view)
    assert np.array_equal(got["p"], view_space(positions, view))
    for name in ("X", "Y", "Xi", "Yi", "normals", "side", "brightness", "plane"):
        assert np.array_equal(got[name], getattr(want, name)), name
    pos, neg = layer_ranks(scene.face_layer)
    assert np.array_equal(got["rank"], np.where(want.side > 0, pos, neg))


@pytest.mark.parametrize("scale", [1e5, 3e12, 1e17, 1e19])
def test_edges_far_off_screen_are_tested_as_the_reference_tests_them(scale, numpy_only):
    """rasterise works out every row's span as raster._samples does (all three edges tested on
    every row of the triangle, the same tt, crossing, slack and box fallback), four rows at a
    time. A sheet pinned at a vertex on screen, at scales from 1e5 (ends ~1e4 rows off) to 1e19
    (ends ~1e18 off, a unit in the last place of 128 and more), crosses the picture with edges
    whose tt and crossings round far from the pixel grid."""
    rng = np.random.default_rng(int(np.log10(scale)))
    for n in (2, 5):
        scene, positions = random_sheet(rng, n)
        positions[2] = 0.0  # flat: the view is a plain scaling about the pivot
        for pivot in (positions[:, 0], positions[:, n + 2], positions[:, -1]):
            for theta in (0.0, 37.0, 60.0):
                view = View(theta_deg=theta, pivot=tuple(pivot), scale=scale,
                            centre=(128.25, 127.5))
                same_frame(render(scene, positions, view),
                           numpy_only(render_reference, scene, positions, view))


@pytest.mark.parametrize("crease", [None, (2, 5, 1)])
def test_colour_table_holds_the_references_shades(crease):
    """_jit.colour_table looks each face's codes up in the 32 it works out per frame (both
    sides at the eight levels); every face must get render_reference's shade (section 5.4:
    the side's colour at the face's brightness) and its crease shade (two levels darker, or
    the palette's crease colour), as 9-bit codes R | G << 3 | B << 6."""
    from origami_repl.display import _jit
    from origami_repl.display.palette import shade_array

    rng = np.random.default_rng(5)
    palette = Palette(front=(7, 6, 5), back=(3, 4, 7), crease=crease)
    f = 200
    brightness = rng.integers(0, 8, f)
    front = rng.random(f) < 0.5
    table = np.empty(2 * f + 2, dtype=np.uint16)
    _jit.colour_table(front, brightness, *fast._palette_colours(palette), table)
    side = np.where(front[:, None], palette.front, palette.back)
    dark = (np.broadcast_to(crease, (f, 3)) if crease is not None
            else shade_array(side, np.maximum(brightness - 2, 0)))
    codes = lambda rgb: (np.asarray(rgb, dtype=np.int64) * [1, 8, 64]).sum(axis=-1)  # noqa: E731
    assert np.array_equal(table[:f], codes(shade_array(side, brightness)))
    assert np.array_equal(table[f:2 * f], codes(dark))
    assert table[2 * f] == codes(palette.background) and table[2 * f + 1] == codes(palette.outline)
