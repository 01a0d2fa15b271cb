"""No numpy (or other) warning reaches the user (issue 16): every shipped session folds, checks
and draws its key frames with warnings turned into errors."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.language.reports import check_report
from origami_repl.timeline import FrameRef, render_ref

SESSIONS = sorted((Path(__file__).resolve().parent.parent / "sessions").glob("*.ori"))


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_a_session_folds_checks_and_draws_without_a_warning(session):
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        doc = Interpreter(base_dir=session.parent).load_file(session)
        check_report(doc)
        for ref in [FrameRef(-1, 1)] + [FrameRef(i, s.frames) for i, s in enumerate(doc.steps)]:
            render_ref(doc, ref)
