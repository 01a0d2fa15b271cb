"""folds._lying_over (the layers a flap turning up would pass through, which basic_fold's `flap`
takes along) tests only the face pairs that could answer yes. It must answer as the straightforward test does:
every overlapping pair of layers.overlapping_pairs, a chosen face with another face lying above
it along the turn. Checked on the start and end state of every step of every shipped session,
for many choices of chosen and other faces, both ways of turning."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.paper.folds import _lying_over
from origami_repl.paper.geometry import overlapping_polygons
from origami_repl.paper.layers import overlapping_pairs

SESSIONS = sorted((Path(__file__).resolve().parents[2] / "sessions").glob("*.ori"))


def buried_every_pair(sheet, chosen, others, toward):
    height = sheet.layer * (sheet.face_normals @ toward)
    for f, g, _ in overlapping_pairs(sheet):
        for a, b in ((f, g), (g, f)):
            if chosen[a] and others[b] and height[b] > height[a]:
                return True
    return False


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_buried_answers_as_every_overlapping_pair_does(session):
    doc = Interpreter(base_dir=session.parent).load_file(session)
    rng = np.random.default_rng(6)
    answers = set()
    for step in doc.steps:
        for sheet in (step.start, step.end):
            n = sheet.face_count
            for _ in range(4):
                chosen = rng.random(n) < rng.uniform(0.1, 0.9)
                others = ~chosen & (rng.random(n) < 0.8)
                for toward in (np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])):
                    want = buried_every_pair(sheet, chosen, others, toward)
                    assert _lying_over(sheet, chosen, others, toward).any() == want, step.text
                    answers.add(want)
    # Both answers come up where faces lie on each other at some step's start or end (a session
    # of folds each unfolded again, hexagon_star, only ever has the flat sheet there).
    stacked = any(np.any(sh.layer != 0) for s in doc.steps for sh in (s.start, s.end))
    if any(len(s.start.faces) > 8 for s in doc.steps) and stacked:
        assert answers == {True, False}  # both answers were put to the test


def test_wanted_pairs_only():
    """overlapping_polygons with a pair mask gives the full answer's pairs that the mask marks."""
    rng = np.random.default_rng(3)
    polys = [c + rng.uniform(2, 9) * np.stack([np.cos(a), np.sin(a)], axis=1)
             for c, a in ((rng.uniform(-20, 20, 2), np.sort(rng.uniform(0, 2 * np.pi, 5))) for _ in range(30))]
    full = overlapping_polygons(polys, 1e-6)
    assert len(full) > 20
    for _ in range(10):
        wanted = rng.random((30, 30)) < 0.3
        assert overlapping_polygons(polys, 1e-6, wanted) == [(i, j) for i, j in full if wanted[i, j] or wanted[j, i]]
