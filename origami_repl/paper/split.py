"""Splitting faces where a crease crosses them.

The crease is given as a cutting plane in space (through the crease line, across the paper).
Every chosen face that the plane crosses becomes two convex faces; a vertex is added where the
plane crosses an edge, once per edge, so faces sharing that edge share the new vertex. Vertices
are only appended: existing ids never change.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import vec
from .sheet import Sheet, edge_key


@dataclass(frozen=True, eq=False)
class SplitResult:
    """The split sheet and, for every face of it, the face it came from and its side of the plane.

    side: +1 on the plane's positive side, -1 on the negative side, 0 if the face lies in the plane.
    """

    sheet: Sheet
    origin: np.ndarray  # (f,) int, index of the face in the sheet before the split
    side: np.ndarray  # (f,) int


def classify(sheet: Sheet, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """(n,) int: each vertex's side of the plane through `point` with unit `normal` (0 = on it)."""
    s = vec.mm(normal, sheet.positions - point[:, None])
    out = np.zeros(s.shape, dtype=int)
    out[s > sheet.eps] = 1
    out[s < -sheet.eps] = -1
    return out


def split_faces(sheet: Sheet, point: np.ndarray, normal: np.ndarray, only: set[int] | None = None) -> SplitResult:
    """Split the faces the plane crosses (all of them, or those in `only`)."""
    vside = classify(sheet, point, normal)
    dist = vec.mm(normal, sheet.positions - point[:, None])
    # The cut edges are collected as (i, j) and their new vertices placed all at once at the end
    # (the same elementwise arithmetic as placing them one by one).
    cut_i, cut_j = [], []
    n0 = sheet.vertex_count
    new_vertex: dict[tuple[int, int], int] = {}
    faces, origin, side = [], [], []
    creases = dict(sheet.creases)

    def cut(i: int, j: int) -> int:
        key = (i, j) if i < j else (j, i)
        if key not in new_vertex:
            k = n0 + len(cut_i)
            cut_i.append(i)
            cut_j.append(j)
            new_vertex[key] = k
            # A remembered crease keeps its sense on both halves.
            if key in creases:
                sense = creases.pop(key)
                creases[edge_key(i, k)] = sense
                creases[edge_key(k, j)] = sense
        return new_vertex[key]

    vs = vside.tolist()  # Python ints: the per-face tests below without numpy's overhead
    for f, cyc in enumerate(sheet.faces):
        sides = [vs[v] for v in cyc]
        above, below = max(sides) > 0, min(sides) < 0
        if not (above and below) or (only is not None and f not in only):
            s = 1 if above else (-1 if below else 0)
            faces.append(tuple(cyc))
            origin.append(f)
            side.append(s)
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

    faces = _insert_split_vertices(faces, new_vertex)
    origin = np.array(origin, dtype=int)
    if cut_i:
        i, j = np.array(cut_i), np.array(cut_j)
        t = dist[i] / (dist[i] - dist[j])
        p0, x0 = sheet.paper[i], sheet.positions[:, i]
        paper_all = np.concatenate([sheet.paper, p0 + t[:, None] * (sheet.paper[j] - p0)])
        pos_all = np.concatenate([sheet.positions, x0 + t[None] * (sheet.positions[:, j] - x0)], axis=1)
    else:
        paper_all, pos_all = sheet.paper, sheet.positions  # frozen arrays: shared, never written
    out = Sheet(
        size=sheet.size,
        paper=paper_all,
        positions=pos_all,
        faces=tuple(faces),
        layer=sheet.layer[origin],
        creases=creases,
    )
    return SplitResult(out, origin, np.array(side, dtype=int))


def _insert_split_vertices(faces, new_vertex):
    """Put each new vertex into unsplit faces that share the cut edge, so the mesh stays conforming."""
    if not new_vertex:
        return faces
    ends = {v for key in new_vertex for v in key}
    out = []
    for cyc in faces:
        if ends.isdisjoint(cyc):  # no edge of it was cut
            out.append(tuple(cyc))
            continue
        cyc = list(cyc)
        res = []
        for idx in range(len(cyc)):
            i, j = cyc[idx], cyc[(idx + 1) % len(cyc)]
            res.append(i)
            k = new_vertex.get((i, j) if i < j else (j, i))
            if k is not None and k not in cyc:
                res.append(k)
        out.append(tuple(res))
    return out
