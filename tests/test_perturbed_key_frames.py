"""A key frame's picture is the model's, not the last bits of its numbers (issue 14).

For every shipped session, every key frame (the flat sheet and the end of every step) is drawn
again with every vertex moved by one ulp, and by 1e-12 of its size, in random directions: the
frame store must be the same bit for bit (section 5: projection 5.2, the front/back test 5.3,
area-ratio shading 5.4, hidden surfaces 5.5, and the outlines). Positions differ by about that
much between CPUs and BLAS kernels, so a picture that changed here would change from machine to
machine. Both the compiled path and the numpy reference are checked.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_repl.display import fast
from origami_repl.display.render import render, render_reference
from origami_repl.language.interpreter import Interpreter
from origami_repl.timeline import FrameRef, palette_of, positions_at, scene_for, view_at

ROOT = Path(__file__).resolve().parent.parent
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


def _one_ulp(pos: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Each coordinate moved to its neighbouring float up or down (or left where it is)."""
    step = rng.integers(-1, 2, size=pos.shape)
    out = pos.copy()
    out[step > 0] = np.nextafter(pos[step > 0], np.inf)
    out[step < 0] = np.nextafter(pos[step < 0], -np.inf)
    return out


def _relative(pos: np.ndarray, rng: np.random.Generator, amount: float = 1e-12) -> np.ndarray:
    """Each vertex moved by `amount` of the model's size in a random direction."""
    size = max(float(np.abs(pos).max()), 1.0)
    direction = rng.normal(size=pos.shape)
    direction /= np.sqrt((direction * direction).sum(axis=0, keepdims=True))
    return pos + amount * size * direction


def _key_frames(path: Path):
    doc = Interpreter(base_dir=path.parent).load_file(path)
    refs = [FrameRef(-1, 1)] + [FrameRef(i, s.frames) for i, s in enumerate(doc.steps)]
    for ref in refs:
        mesh, pos, layer = positions_at(doc, ref)
        yield ref, scene_for(mesh, layer), np.asarray(pos, dtype=float), view_at(doc, ref), palette_of(doc), doc


def _pixels(store) -> np.ndarray:
    return store.planes.copy()


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
@pytest.mark.parametrize("path", ["kernels", "reference"])
def test_key_frames_do_not_change_when_vertices_move_by_rounding(session, path):
    if path == "kernels" and fast.kernels() is None:
        pytest.skip("the compiled kernels are off (numba does not import, or ORIGAMI_NO_JIT is set)")
    draw = render if path == "kernels" else render_reference
    rng = np.random.default_rng(14)
    for ref, scene, pos, view, palette, doc in _key_frames(session):
        outlines = doc.settings.outlines
        want = _pixels(draw(scene, pos, view, palette, outlines=outlines))
        for how, moved in (("one ulp", _one_ulp(pos, rng)), ("1e-12 relative", _relative(pos, rng))):
            got = _pixels(draw(scene, moved, view, palette, outlines=outlines))
            differ = int((got != want).any(axis=0).sum())
            frame = "the flat sheet" if ref.step < 0 else f"the key frame ending step {ref.step + 1}"
            assert differ == 0, f"{session.stem}, {frame}: moving every vertex by {how} changes {differ} pixels"
