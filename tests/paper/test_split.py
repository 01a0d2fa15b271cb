"""Splitting faces along a crease plane (split.split_faces) and the faces' normals
(sheet.face_normals) give, bit for bit, what the code first written gave (each new vertex placed
as its edge is cut, the layer offsets face by face; Newell's normals from np.cross), on every
split the crane, the fish base and the bird base make: the Newton legs started from these
states are sensitive to the last bit."""

import importlib
from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import split as split_mod, vec
from origami_repl.paper.sheet import Sheet, edge_key, face_normals

ROOT = Path(__file__).resolve().parents[2]


def reference_split(sheet: Sheet, point: np.ndarray, normal: np.ndarray, only: set[int] | None = None):
    """split_faces as first written: each new vertex placed as its edge is cut."""
    vside = split_mod.classify(sheet, point, normal)
    dist = vec.mm(normal, sheet.positions - point[:, None])  # fixed-order products, no BLAS
    paper = [row for row in sheet.paper]
    pos = [col for col in sheet.positions.T]
    new_vertex: dict[tuple[int, int], int] = {}
    faces, origin, side, layer = [], [], [], []
    creases = dict(sheet.creases)

    def cut(i: int, j: int) -> int:
        key = edge_key(i, j)
        if key not in new_vertex:
            t = dist[i] / (dist[i] - dist[j])
            paper.append(sheet.paper[i] + t * (sheet.paper[j] - sheet.paper[i]))
            pos.append(sheet.positions[:, i] + t * (sheet.positions[:, j] - sheet.positions[:, i]))
            k = len(paper) - 1
            new_vertex[key] = k
            # A remembered crease keeps its sense on both halves.
            if key in creases:
                sense = creases.pop(key)
                creases[edge_key(i, k)] = sense
                creases[edge_key(k, j)] = sense
        return new_vertex[key]

    vs = vside.tolist()  # Python ints: the per-face tests below without numpy's overhead
    for f, cyc in enumerate(sheet.faces):
        above = any(vs[v] > 0 for v in cyc)
        below = any(vs[v] < 0 for v in cyc)
        if not (above and below) or (only is not None and f not in only):
            s = 1 if above else (-1 if below else 0)
            faces.append(tuple(cyc))
            origin.append(f)
            side.append(s)
            layer.append(sheet.layer[f])
            continue
        plus, minus = [], []
        n = len(cyc)
        for idx in range(n):
            i, j = cyc[idx], cyc[(idx + 1) % n]
            si, sj = vs[i], vs[j]
            if si >= 0:
                plus.append(i)
            if si <= 0:
                minus.append(i)
            if si * sj < 0:
                k = cut(i, j)
                plus.append(k)
                minus.append(k)
        for poly, s in ((plus, 1), (minus, -1)):
            faces.append(tuple(poly))
            origin.append(f)
            side.append(s)
            layer.append(sheet.layer[f])

    faces = split_mod._insert_split_vertices(faces, new_vertex)
    out = Sheet(
        size=sheet.size,
        paper=np.array(paper),
        positions=np.array(pos).T,
        faces=tuple(faces),
        layer=np.array(layer),
        creases=creases,
    )
    return split_mod.SplitResult(out, np.array(origin, dtype=int), np.array(side, dtype=int))


@pytest.mark.parametrize("session", ["crane.ori", "fish_base.ori", "bird_base.ori"])
def test_splits_and_normals_are_the_first_written_ones(session, monkeypatch):
    calls = []
    real = split_mod.split_faces

    def recording(sheet, point, normal, only=None):
        res = real(sheet, point, normal, only=only)
        calls.append((sheet, point, normal, only, res))
        return res

    for name in ("folds", "traditional", "reverse_bend", "rabbit_ear", "unfold"):
        module = importlib.import_module(f"origami_repl.paper.{name}")
        if getattr(module, "split_faces", None) is real:
            monkeypatch.setattr(module, "split_faces", recording)
    Interpreter(base_dir=ROOT / "sessions").load_file(ROOT / "sessions" / session)
    assert calls
    for sheet, point, normal, only, res in calls:
        want = reference_split(sheet, point, normal, only)
        got = res.sheet
        assert got.faces == want.sheet.faces
        for a, b in ((got.paper, want.sheet.paper), (got.positions, want.sheet.positions), (got.layer, want.sheet.layer),
                     (res.origin, want.origin), (res.side, want.side)):
            np.testing.assert_array_equal(a, b)
            np.testing.assert_array_equal(np.signbit(a), np.signbit(b))
        assert dict(got.creases) == dict(want.sheet.creases)
        for s in (sheet, got):
            cur, nxt, owner = s.cycles
            cross = np.cross(s.positions[:, cur].T, s.positions[:, nxt].T)
            n = np.stack([np.bincount(owner, cross[:, k], minlength=s.face_count) for k in range(3)], axis=1)
            np.testing.assert_array_equal(face_normals(s.faces, s.positions, s.cycles),
                                          n / np.sqrt(vec.dot(n, n))[:, None])
