"""The compiled kernels (display/_jit.py) against the numpy reference they repeat, bit for bit.

Every frame is drawn twice: once with the kernels, once with numpy alone (the kernels switched
off, so even the frame store is packed by numpy), and the two frame stores must be equal, as
must their planes, levels and 24-bit images. No timing here: speed is bench/'s business.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_repl.display import fast
from origami_repl.display.framestore import SIZE, FrameStore
from origami_repl.display.palette import Palette
from origami_repl.display.projection import View
from origami_repl.display.render import render, render_ids, render_ids_reference, render_reference
from origami_repl.display.scene import Scene

pytestmark = pytest.mark.skipif(fast.kernels() is None, reason="numba is not installed")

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
