"""order_from_approach's layer offsets with the faces' heights taken all at once (layers._heights)
are those with each height taken alone (layers._height), on every call every shipped session
makes: the heights decide which face lands on top when a named fold or collapse folds flat.
The heights are vec's fixed-order arithmetic, so the batched, the lone and the compiled
(heights_jit) heights are the same bits; numpy's BLAS/LAPACK forms agree to rounding."""

from pathlib import Path

import numpy as np
import pytest

from kernels import compiled_or_skip
from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import collapse, compound, heights_jit, keyed, layers, vec

ROOT = Path(__file__).resolve().parents[2]
# Sessions of basic folds only never call order_from_approach: nothing to compare there.
BASIC_ONLY = {"dart", "dart_a4", "fig4_parallel", "fig5_diagonal", "hexagon_star", "kite_base"}
SESSIONS = [p for p in sorted((ROOT / "sessions").glob("*.ori")) if p.stem not in BASIC_ONLY]


def one_by_one(asks, frames, approach, gn):
    return np.array([float(vec.dot(vec.matvec(approach[:, frames[h][1]], vec.solve(frames[h][0], np.array([c[0], c[1], 1.0]))), gn))
                     for h, c in asks])


def by_blas(asks, frames, approach, gn):
    """The heights by numpy's LAPACK solve and BLAS products (equal to rounding only)."""
    return np.array([float((approach[:, frames[h][1]] @ np.linalg.solve(frames[h][0], np.array([c[0], c[1], 1.0]))) @ gn)
                     for h, c in asks])


def stacked_ask_by_ask(asks, frames, approach, gn):
    """_heights with every array built ask by ask."""
    m = np.stack([frames[h][0] for h, _ in asks])
    rhs = np.array([[c2[0], c2[1], 1.0] for _, c2 in asks])
    w = vec.solve(m, rhs)
    corners = np.stack([approach[:, frames[h][1]] for h, _ in asks])
    return vec.dot(vec.matvec(corners, w), gn)


def recorded_calls(session, monkeypatch):
    """(sheet, end, approach, layers) of every order_from_approach call the session makes."""
    calls = []
    real = layers.order_from_approach

    def recording(sheet, end, approach):
        out = real(sheet, end, approach)
        calls.append((sheet, end, approach, out))
        return out

    for module in (collapse, compound, keyed):
        monkeypatch.setattr(module, "order_from_approach", recording)
    Interpreter(base_dir=session.parent).load_file(session)
    assert calls, f"{session.name} makes no named fold or collapse (add it to BASIC_ONLY)"
    return calls


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_layers_from_heights_at_once_are_those_from_each_height(session, monkeypatch):
    real = layers.order_from_approach
    calls = recorded_calls(session, monkeypatch)
    at_once = layers._heights
    for sheet, end, approach, _ in calls:  # the heights themselves, at each face's centre
        normals = layers.face_normals(sheet.faces, end, sheet.cycles)
        for members, gn in layers.plane_groups(sheet, end, normals):
            flat = layers.in_plane(sheet, end, members, gn)
            # in_plane's polygons are the first-written ones (np.cross, np.stack), to the bit.
            o = end[:, sheet.faces[members[0]][0]]
            e1 = end[:, sheet.faces[members[0]][1]] - o
            e1 = e1 / np.sqrt(vec.dot(e1, e1))
            e2 = np.cross(gn, e1)
            for f in members:
                xyz = end[:, list(sheet.faces[f])] - o[:, None]
                want = np.stack([vec.dot(e1, xyz.T), vec.dot(e2, xyz.T)], axis=1)
                assert np.array_equal(flat[int(f)], want) and flat[int(f)].flags["C_CONTIGUOUS"]
            frames = {int(f): layers._affine_frame(sheet, int(f), flat[int(f)]) for f in members}
            asks = [(int(f), flat[int(f)].mean(axis=0)) for f in members]
            assert np.array_equal(at_once(asks, frames, approach, gn), one_by_one(asks, frames, approach, gn))
            assert np.abs(at_once(asks, frames, approach, gn) - by_blas(asks, frames, approach, gn)).max() <= 1e-12 * sheet.size
            # Each face's frame picked per ask: bit for bit the arrays built ask by ask (a face
            # asked twice, as order_from_approach asks it once per pair it is in).
            twice = asks + asks[::-1]
            assert np.array_equal(at_once(twice, frames, approach, gn), stacked_ask_by_ask(twice, frames, approach, gn))
    # The layers from each height alone, by numpy (each pair decided in order_from_approach's
    # loop, not on arrays), are the ones every call gave.
    monkeypatch.setattr(heights_jit, "compiled", lambda: None)
    monkeypatch.setattr(layers, "_heights", one_by_one)
    for sheet, end, approach, got in calls:
        assert np.array_equal(real(sheet, end, approach), got)


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_compiled_heights_are_each_height_alone(session, monkeypatch):
    """The compiled heights (heights_jit) against each height by numpy, on every call; skipped,
    saying why, where the kernel is off (order_from_approach then takes numpy's alone)."""
    kernel = compiled_or_skip(heights_jit)
    calls = recorded_calls(session, monkeypatch)
    compared = 0
    for sheet, end, approach, _ in calls:
        normals = layers.face_normals(sheet.faces, end, sheet.cycles)
        for members, gn in layers.plane_groups(sheet, end, normals):
            flat = layers.in_plane(sheet, end, members, gn)
            ms = [int(f) for f in members]
            polys = [flat[f] for f in ms]
            frames = {f: layers._affine_frame(sheet, f, flat[f]) for f in ms}
            local = [(i, j) for i in range(len(ms)) for j in range(len(ms)) if i != j]
            if not local:
                continue
            shared = [(ms[i], ms[j], flat[ms[j]].mean(axis=0)) for i, j in local]
            verts = np.zeros((len(polys), max(len(p) for p in polys), 2))
            for i, p in enumerate(polys):
                verts[i, : len(p)] = p
            counts = np.array([len(p) for p in polys], dtype=np.int64)
            ii, jj = np.array(local).T
            hf, hg = layers._pair_heights(kernel, sheet, ms, verts, counts, ii, jj,
                                          np.array([c for _, _, c in shared]), approach, gn)
            want = one_by_one([(h, c) for f, g, c in shared for h in (f, g)], frames, approach, gn)
            assert np.abs(np.stack([hf, hg], axis=1).ravel() - want).max() <= 1e-12 * sheet.size
            compared += len(local)
    assert compared > 0
