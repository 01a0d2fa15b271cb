"""Golden images: the key frames of every shipped session, pixel for pixel (paper section 5).

Each session's key frames (the flat sheet and the end of every step) are stored side by side in
one PNG under tests/data/golden/. Regenerate on purpose with ORIGAMI_REGEN=1, then look at the
new images before committing them.
"""

import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from origami_repl.display.export import to_image
from origami_repl.language.interpreter import Interpreter
from origami_repl.timeline import FrameRef, render_ref

ROOT = Path(__file__).resolve().parent.parent
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))
GOLDEN = Path(__file__).resolve().parent / "data" / "golden"


def key_strip(path: Path) -> np.ndarray:
    doc = Interpreter(base_dir=path.parent).load_file(path)
    refs = [FrameRef(-1, 1)] + [FrameRef(i, s.frames) for i, s in enumerate(doc.steps)]
    return np.concatenate([np.asarray(to_image(render_ref(doc, r))) for r in refs], axis=1)


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_key_frames_match_the_golden_images(session):
    strip = key_strip(session)
    golden = GOLDEN / f"{session.stem}.png"
    if os.environ.get("ORIGAMI_REGEN") == "1" or not golden.exists():
        if os.environ.get("ORIGAMI_REGEN") != "1":
            pytest.fail(f"no golden image for {session.name}; run with ORIGAMI_REGEN=1 to make it, then look at it")
        Image.fromarray(strip).save(golden)
    stored = np.asarray(Image.open(golden).convert("RGB"))
    assert stored.shape == strip.shape, "the session has a different number of steps than its golden image"
    diff = np.argwhere((stored != strip).any(axis=2))
    assert diff.size == 0, f"{len(diff)} pixels differ, first at row, column {tuple(diff[0])}"


def test_crease_pattern_of_the_preliminary_base_matches_its_golden_image(tmp_path):
    """Valley creases blue and dashed, mountain red dash-dot-dot, seen from the front (issue 8)."""
    session = ROOT / "sessions" / "preliminary_base.ori"
    it = Interpreter(base_dir=tmp_path)
    it.run_line(f"load {session}")
    it.run_line("creases cp.png")
    made = np.asarray(Image.open(tmp_path / "cp.png").convert("RGB"))
    golden = GOLDEN / "preliminary_base_creases.png"
    if os.environ.get("ORIGAMI_REGEN") == "1":
        Image.fromarray(made).save(golden)
    stored = np.asarray(Image.open(golden).convert("RGB"))
    assert np.array_equal(stored, made)
    # The pattern itself: blue (valley) on the diagonal AC, red (mountain) on the midlines.
    blue, red = np.array([0, 0, 146]), np.array([219, 0, 0])  # levels (0, 0, 4) and (6, 0, 0)
    assert (made == blue).all(axis=2).sum() > 100 and (made == red).all(axis=2).sum() > 100
    assert (made[127, :] == red).all(axis=1).sum() > 50  # the horizontal midline FH (Y = 129)
