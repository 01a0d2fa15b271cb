"""Decisions taken on a key frame's positions do not flip when every vertex moves by one ulp, or
by 1e-12 of the sheet, in random (seeded) directions: the layer orders order_from_approach
reads off the approach to each key, the layer order a key frame shows (overlapping_pairs), the
planes it groups faces into, the fold senses (edge kinds V / M / F: the sign of phi in the
paper's eqs. 9 and 10, a valley or a mountain, read off the layers where a fold lies flat),
the raw fold angles' signs, and the count of adjacent faces folded over one another on screen
(the paper's 5.5 sign test, S(ABC) * S(BDC) < 0). A different CPU or BLAS may round the last
bits otherwise; what the model shows must not depend on it.

The tolerances that make this so: faces are coplanar within 10 eps and parallel within 1e-9
(layers.plane_groups), offsets are exact levels (layers.facing), fold angles within 1e-6
degrees of 0 or +-180 read 0 and +180 (sheet.canonical_angles: the engine's "not folded" and
"folded flat"), two faces overlap by more than eps (geometry.overlapping_polygons), and the
heights that order two faces differ by more than 10 eps (order_from_approach).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import collapse, compound, keyed, layers
from origami_repl.paper.sheet import Sheet

ROOT = Path(__file__).resolve().parents[2]
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


def one_ulp(x: np.ndarray, rng) -> np.ndarray:
    """Every coordinate moved to the next float up or down, at random."""
    return np.nextafter(x, np.where(rng.random(x.shape) < 0.5, np.inf, -np.inf))


def relative(x: np.ndarray, rng, size: float, rel: float = 1e-12) -> np.ndarray:
    """Every vertex (column) moved by rel * size in a random direction."""
    d = rng.standard_normal(x.shape)
    d /= np.sqrt((d * d).sum(axis=0, keepdims=True))
    return x + rel * size * d


def perturbations(x: np.ndarray, size: float, seed: int):
    rng = np.random.default_rng(seed)
    yield "one ulp", one_ulp(x, rng)
    yield "one ulp again", one_ulp(x, rng)
    yield "1e-12", relative(x, rng, size)


def replay(session: Path, monkeypatch):
    calls = []
    real = layers.order_from_approach

    def recording(sheet, end, approach):
        out = real(sheet, end, approach)
        calls.append((sheet, np.array(end), np.array(approach), out))
        return out

    for module in (collapse, compound, keyed):
        monkeypatch.setattr(module, "order_from_approach", recording)
    doc = Interpreter(base_dir=session.parent).load_file(session)
    return doc, calls, real


def kinds(sheet: Sheet) -> dict:
    return {e: sheet.edge_kind(e) for e, fs in sheet.edge_faces.items() if len(fs) == 2}


def raw_signs(sheet: Sheet) -> dict:
    return {e: float(np.sign(a)) for e, a in sheet.fold_angles().items()}


def groups(sheet: Sheet) -> list:
    return sorted(tuple(m.tolist()) for m, _ in layers.plane_groups(sheet, sheet.positions, sheet.face_normals))


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_the_layer_orders_read_off_each_approach_survive_one_ulp_and_1e_12(session, monkeypatch):
    _, calls, order_from_approach = replay(session, monkeypatch)
    for n, (sheet, end, approach, want) in enumerate(calls):
        for (how, e), (_, a) in zip(perturbations(end, sheet.size, n), perturbations(approach, sheet.size, n + 1000)):
            got = order_from_approach(sheet, e, a)
            assert np.array_equal(got, want), f"{session.stem}: call {n}, {how}"


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_each_key_frames_senses_and_layer_order_survive_one_ulp_and_1e_12(session):
    from origami_repl.display.projection import adjacent_overlap
    from origami_repl.timeline import scene_for, view_of

    doc = Interpreter(base_dir=session.parent).load_file(session)
    keys = [doc.steps[0].start] + [step.end for step in doc.steps]
    view = view_of(doc)
    for n, key in enumerate(keys):
        want_kinds, want_signs = kinds(key), raw_signs(key)
        want_pairs, want_groups = sorted(layers.overlapping_pairs(key)), groups(key)
        scene = scene_for(key)
        want_over = int((adjacent_overlap(scene, key.positions, view) < 0).sum())
        assert not layers.ties(key)
        for how, pos in perturbations(key.positions, key.size, n):
            moved = Sheet(key.size, key.paper, pos, key.faces, key.layer, key.creases)
            where = f"{session.stem}: key {n}, {how}"
            assert kinds(moved) == want_kinds, where
            assert raw_signs(moved) == want_signs, where
            assert groups(moved) == want_groups, where
            assert sorted(layers.overlapping_pairs(moved)) == want_pairs, where
            assert int((adjacent_overlap(scene, pos, view) < 0).sum()) == want_over, where
