"""Paper never passes through paper, in any shipped session: no layer leaves its stack through
another as a step starts (where layers lie flat on each other), and no edge crosses the inside of
a face in any sampled frame (stacks.py's two checks, each tested on a case made to fail)."""

from pathlib import Path

import pytest

from origami_repl import Origami
from stacks import departures, pierced

SESSIONS = sorted((Path(__file__).resolve().parents[2] / "sessions").glob("*.ori"))


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_no_step_passes_paper_through_paper(session):
    o = Origami.from_session(session)
    for step in o.document.steps:
        assert departures(step) == [], step.text
        for k, pos in enumerate(step.all_frames(frames=9)):
            assert pierced(step.start.faces, pos) == [], (step.text, k)
