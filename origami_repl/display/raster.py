"""Z-buffer rasterisation of screen-space triangles into a face-id buffer, in integers.

Pixel (X, Y), 1 <= X, Y <= 256, covers [X - 0.5, X + 0.5] x [Y - 0.5, Y + 0.5] and is sampled at
its centre (X, Y). Buffers are indexed [Y - 1, X - 1] like the frame store's planes (row 0 at
the bottom).

Every decision is exact integer arithmetic on the snapped coordinates (projection.snap: units of
1/256 pixel), so it cannot flip on the last bits of a float:

- Coverage: a pixel centre P is inside a triangle iff each of its three edge functions
  E_ab(P) = (b - a) x (P - a) (the triangle taken counter-clockwise) is > 0, or = 0 on a
  top-left edge (one going down the screen, dy < 0, or a horizontal one going left, dy = 0 and
  dx < 0). An edge shared by two triangles is walked in opposite directions by them, so a
  centre on it is covered by exactly one (the top-left rule). A triangle of zero area after
  snapping covers nothing. Each row's span of covered centres is worked out exactly (floor
  divisions of the edge functions), clipped to the screen: geometry off the screen costs nothing
  and is never an error.
- Depth: the face's plane A X + B Y + C in integers (projection.face_planes) at the pixel centre,
  times 2^16, plus the face's layer rank (`layer_ranks`): one int64 key per sample. The largest
  key wins; on equal keys (one face's own triangles, or two faces whose layer ranks saturated)
  the larger id, so the result never depends on the order of the triangles. Coplanar faces have
  equal planes, so the layers decide between them exactly.
"""

from __future__ import annotations

import numpy as np

from origami_repl.display.constants import EMPTY, RANK_BITS, SIZE, SUBPIXEL  # noqa: F401

BACKGROUND = -1  # face id of a pixel no face covers


def expand_counts(count: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Counts (m,) -> owner, rank (count.sum(),): item i belongs to entry owner[i] and is its
    rank[i]-th item. The vectorised form of `for entry: for rank in range(count[entry])`."""
    owner = np.repeat(np.arange(count.size), count)
    rank = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    return owner, rank


def layer_ranks(face_layer: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(f,) int64 rank of +layer and of -layer of each face among all the values +-layer of
    the scene, smallest 0, capped at 2^RANK_BITS - 1.

    render.py orders coplanar faces by layer * n_z: nearer is larger. Coplanar faces have the
    same |n_z|, so that order is the order of layer * sign(n_z), which is the rank of +layer on
    a front-facing face and of -layer on a back-facing one; an integer below the depth in the
    key, so exact (the old LAYER_EPS * layer * n_z offset added to a float depth could be lost
    to the depth's rounding, or decide by it)."""
    layer = np.asarray(face_layer, dtype=float).reshape(-1)
    values = np.unique(np.concatenate([layer, -layer]))
    cap = (1 << RANK_BITS) - 1
    pos = np.minimum(np.searchsorted(values, layer), cap).astype(np.int64)
    neg = np.minimum(np.searchsorted(values, -layer), cap).astype(np.int64)
    return pos, neg


def _oriented(xi: np.ndarray, yi: np.ndarray, tri: np.ndarray):
    """The triangles of nonzero snapped area, each counter-clockwise: (kept, x (m, 3), y)."""
    x, y = xi[tri], yi[tri]
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    kept = np.flatnonzero(area2 != 0)
    x, y, flip = x[kept], y[kept], area2[kept] < 0
    x[flip] = x[flip][:, [0, 2, 1]]
    y[flip] = y[flip][:, [0, 2, 1]]
    return kept, x, y


def row_spans(x: np.ndarray, y: np.ndarray):
    """(owner, Y, lo, hi): each counter-clockwise triangle's rows 1..256 and, per row, the first
    and last column whose centre it covers (lo > hi: none), all int64.

    Edge a -> b (dx, dy), row Y: c = dx (256 Y - ya) + dy xa, and E = c - 256 dy X at column X.
    Covered where E + t > 0, t = 1 on a top-left edge: dy > 0 gives X <= floor((c + t - 1) /
    (256 dy)), dy < 0 gives X >= floor((-c - t) / (256 |dy|)) + 1, dy = 0 all or none. The
    triangle's rows are those with a centre in its vertical extent."""
    S = SUBPIXEL
    y0 = np.clip(-((-y.min(axis=1)) // S), 1, SIZE + 1)
    y1 = np.clip(y.max(axis=1) // S, 0, SIZE)
    owner, rank = expand_counts(np.maximum(y1 - y0 + 1, 0))
    row = y0[owner] + rank
    lo = np.ones(owner.size, dtype=np.int64)
    hi = np.full(owner.size, SIZE, dtype=np.int64)
    for e in range(3):
        xa, ya = x[owner, e], y[owner, e]
        xb, yb = x[owner, (e + 1) % 3], y[owner, (e + 1) % 3]
        dx, dy = xb - xa, yb - ya
        t = ((dy < 0) | ((dy == 0) & (dx < 0))).astype(np.int64)
        c = dx * (S * row - ya) + dy * xa
        m = S * np.abs(dy)
        safe = np.where(m == 0, 1, m)
        down = (dy > 0)
        up = (dy < 0)
        hi = np.where(down, np.minimum(hi, (c + t - 1) // safe), hi)
        lo = np.where(up, np.maximum(lo, (-c - t) // safe + 1), lo)
        lo = np.where((dy == 0) & ~(c + t > 0), SIZE + 1, lo)
    return owner, row, np.clip(lo, 1, SIZE + 1), np.clip(hi, 0, SIZE)


def rasterise(xi: np.ndarray, yi: np.ndarray, triangles: np.ndarray, triangle_id: np.ndarray,
              plane: np.ndarray, rank: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Resolve visibility of triangles given by per-vertex snapped screen X, Y (n,) int64.

    triangles (t, 3) int vertex indices; triangle_id (t,) int >= 0 written into the id buffer
    (a face id), or < 0 for a triangle not to draw (an edge-on face's); plane (t, 3) int64 the
    triangle's face's depth plane (projection.face_planes); rank (t,) int64 its layer rank
    (`layer_ranks`). Returns ids (256, 256) int64, BACKGROUND where uncovered, and keys (256,
    256) int64, the winning sample's depth key, EMPTY where uncovered.
    """
    tri = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    ids_in = np.asarray(triangle_id, dtype=np.int64).reshape(-1)
    plane = np.asarray(plane, dtype=np.int64).reshape(-1, 3)
    rank = np.asarray(rank, dtype=np.int64).reshape(-1)
    drawn = np.flatnonzero(ids_in >= 0)
    kept, x, y = _oriented(np.asarray(xi, dtype=np.int64), np.asarray(yi, dtype=np.int64),
                           tri[drawn])
    which = drawn[kept]
    owner, row, lo, hi = row_spans(x, y)
    span, at = expand_counts(np.maximum(hi - lo + 1, 0))
    t = which[owner[span]]
    px, py = lo[span] + at, row[span]
    depth = plane[t, 0] * px + plane[t, 1] * py + plane[t, 2]
    key = depth * (1 << RANK_BITS) + rank[t]
    pixel = (py - 1) * SIZE + (px - 1)
    sample_id = ids_in[t]

    keys = np.full(SIZE * SIZE, EMPTY, dtype=np.int64)
    np.maximum.at(keys, pixel, key)
    nearest = key == keys[pixel]
    ids = np.full(SIZE * SIZE, BACKGROUND, dtype=np.int64)
    np.maximum.at(ids, pixel[nearest], sample_id[nearest])
    return ids.reshape(SIZE, SIZE), keys.reshape(SIZE, SIZE)
