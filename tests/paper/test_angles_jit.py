"""The compiled fold angles (angles_jit) are the numpy code's to the last bit, signs of zero
included: named folds and collapses decide what turns, and how far, from these angles, so a
session must fold the same with the kernel on or off. Every frame of every shipped session."""

from pathlib import Path

import numpy as np
import pytest

from kernels import compiled_or_skip
from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import angles_jit

ROOT = Path(__file__).resolve().parents[2]
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_compiled_fold_angles_are_the_numpy_ones_bit_for_bit(session, monkeypatch):
    compiled_or_skip(angles_jit)
    doc = Interpreter(base_dir=session.parent).load_file(session)
    poses = [(step.start, pos) for step in doc.steps for pos in step.all_frames()]
    poses += [(step.end, step.end.positions) for step in doc.steps]
    got = [sheet.fold_angles(np.array(pos)) for sheet, pos in poses]
    monkeypatch.setattr(angles_jit, "compiled", lambda: None)
    want = [sheet.fold_angles(np.array(pos)) for sheet, pos in poses]
    compared = 0
    for (sheet, _), g, w in zip(poses, got, want):
        assert list(g) == list(w)
        gv, wv = np.array(list(g.values())), np.array(list(w.values()))
        assert np.array_equal(gv, wv) and np.array_equal(np.signbit(gv), np.signbit(wv))
        compared += len(gv)
    assert compared > 0 and any(abs(v) > 1 for g in got for v in g.values())  # folds were seen
