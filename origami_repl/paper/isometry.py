"""The isometry report: how far a frame has stretched the paper (the adjacency condition, 4.1).

For every face, every pair of its vertices (edges and diagonals alike, so a face must stay flat
and undistorted, not only keep its edge lengths) is compared with the same pair on the flat
sheet. The report is the largest relative deviation and the pair that has it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import vec
from .sheet import Sheet


@dataclass(frozen=True)
class IsometryReport:
    """Largest relative distance error in a frame and the vertex pair (ids) that has it."""

    max_rel_err: float
    pair: tuple[int, int]
    frame: int = 0  # index within the frames examined (0-based)


def face_pairs(sheet: Sheet) -> np.ndarray:
    """(p, 2) int: every unordered pair of vertices sharing a face, each once."""
    pairs = set()
    for cyc in sheet.faces:
        c = list(cyc)
        for i in range(len(c)):
            for j in range(i + 1, len(c)):
                a, b = c[i], c[j]
                pairs.add((a, b) if a < b else (b, a))
    return np.array(sorted(pairs), dtype=int).reshape(-1, 2)


def relative_errors(sheet: Sheet, frames: np.ndarray, pairs: np.ndarray | None = None) -> np.ndarray:
    """(F, p) relative deviation of each face pair's distance from the flat sheet, for (F, 3, n)."""
    pairs = face_pairs(sheet) if pairs is None else pairs
    flat = vec.lnorm(sheet.paper[pairs[:, 0]] - sheet.paper[pairs[:, 1]], axis=1)
    d = vec.lnorm(frames[:, :, pairs[:, 0]] - frames[:, :, pairs[:, 1]], axis=1)
    return np.abs(d - flat[None]) / flat[None]


def report(sheet: Sheet, frames: np.ndarray) -> IsometryReport:
    """The worst pair over (F, 3, n) frames of `sheet`'s mesh."""
    pairs = face_pairs(sheet)
    if len(pairs) == 0:
        return IsometryReport(0.0, (0, 0))
    err = relative_errors(sheet, np.asarray(frames).reshape(-1, 3, sheet.vertex_count), pairs)
    k = int(np.argmax(err))
    f, p = divmod(k, err.shape[1])
    return IsometryReport(float(err[f, p]), (int(pairs[p, 0]), int(pairs[p, 1])), f)
