"""Z-buffer rasterisation of screen-space triangles into a face-id buffer, in one numpy pass.

Pixel (X, Y), 1 <= X, Y <= 256, covers [X - 0.5, X + 0.5] x [Y - 0.5, Y + 0.5] and is sampled at
its centre (X, Y). Every triangle's bounding box (clipped to the screen, so geometry off the
screen costs nothing and is never an error) is expanded into one array of samples; barycentric
coordinates and depth are evaluated for all samples at once, and the nearest sample per pixel
wins. Buffers are indexed [Y - 1, X - 1] like the frame store's planes (row 0 at the bottom).
"""

from __future__ import annotations

import numpy as np

from origami_repl.display.framestore import SIZE

BACKGROUND = -1  # face id of a pixel no face covers
# Samples this close outside an edge (in barycentric units) still count as inside, so a pixel
# centre lying exactly on an edge shared by two triangles is never lost to rounding.
INSIDE_EPS = 1e-9
# Twice the screen area below which a triangle is treated as edge-on and covers no samples.
DEGENERATE_AREA2 = 1e-12
# Scanline spans are widened by this fraction of the coordinates' size (see `_samples`).
SPAN_EPS = 1e-9


def expand_counts(count: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Counts (m,) -> owner, rank (count.sum(),): item i belongs to entry owner[i] and is its
    rank[i]-th item. The vectorised form of `for entry: for rank in range(count[entry])`."""
    owner = np.repeat(np.arange(count.size), count)
    rank = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    return owner, rank


def _samples(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pixel centres each triangle may cover, clipped to the screen: (owner, X, Y) arrays.

    Scanline order: every screen row the triangle's box crosses, then the span of pixel centres
    between the triangle's left and right edges on that row, widened by SPAN_EPS so a centre on
    an edge is never dropped here (the barycentric test downstream has the last word).
    """
    y0 = np.clip(np.ceil(y.min(axis=1)), 1, SIZE + 1).astype(np.int64)
    y1 = np.clip(np.floor(y.max(axis=1)), 0, SIZE).astype(np.int64)
    tri, rank = expand_counts(np.maximum(y1 - y0 + 1, 0))
    row_index = y0[tri] + rank
    row = row_index.astype(float)

    # Where the horizontal line Y = row crosses each of the three edges (a -> b).
    xa, ya = x[tri], y[tri]
    xb, yb = np.roll(xa, -1, axis=1), np.roll(ya, -1, axis=1)
    dy = yb - ya
    t = np.divide(row[:, None] - ya, dy, out=np.full_like(dy, np.nan), where=dy != 0)
    crosses = (t >= 0) & (t <= 1)
    at = xa + t * (xb - xa)
    slack = SPAN_EPS * (1 + np.abs(x[tri]).max(axis=1))
    left = np.where(crosses, at, np.inf).min(axis=1) - slack
    right = np.where(crosses, at, -np.inf).max(axis=1) + slack
    # Rounding could leave a row through a triangle's tip crossing no edge; use the box then
    # (only ever too wide, and the barycentric test still decides).
    lonely = ~np.isfinite(left) | ~np.isfinite(right)
    left = np.where(lonely, xa.min(axis=1), left)
    right = np.where(lonely, xa.max(axis=1), right)
    x0 = np.clip(np.ceil(left), 1, SIZE + 1).astype(np.int64)
    x1 = np.clip(np.floor(right), 0, SIZE).astype(np.int64)
    span, rank = expand_counts(np.maximum(x1 - x0 + 1, 0))
    return tri[span], x0[span] + rank, row_index[span]


def rasterise(
    X: np.ndarray,
    Y: np.ndarray,
    depth: np.ndarray,
    triangles: np.ndarray,
    triangle_id: np.ndarray,
    triangle_offset: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Resolve visibility of triangles given by per-vertex screen X, Y, depth (n,).

    triangles (t, 3) int vertex indices; triangle_id (t,) int >= 0 written into the id buffer
    (a face id); triangle_offset (t,) added to the triangle's depth (the layer tie-break).
    Returns ids (256, 256) int64, BACKGROUND where uncovered, and depth (256, 256) float, -inf
    where uncovered. Where two samples are exactly as near, the larger id wins, so the result
    never depends on the order of the triangles.
    """
    tri = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    ids_in = np.asarray(triangle_id, dtype=np.int64)
    offset = np.zeros(tri.shape[0]) if triangle_offset is None else np.asarray(triangle_offset,
                                                                                dtype=float)
    x, y = np.asarray(X, dtype=float)[tri], np.asarray(Y, dtype=float)[tri]
    z = np.asarray(depth, dtype=float)[tri] + offset[:, None]

    # Work relative to each triangle's first vertex: b1, b2 are affine in the sample position.
    ex1, ey1 = x[:, 1] - x[:, 0], y[:, 1] - y[:, 0]
    ex2, ey2 = x[:, 2] - x[:, 0], y[:, 2] - y[:, 0]
    area2 = ex1 * ey2 - ex2 * ey1
    solid = np.abs(area2) > DEGENERATE_AREA2
    tri, ids_in, x, y, z = tri[solid], ids_in[solid], x[solid], y[solid], z[solid]
    ex1, ey1, ex2, ey2, area2 = ex1[solid], ey1[solid], ex2[solid], ey2[solid], area2[solid]

    # Per triangle: origin, the gradients of b1 and b2, and depth at the origin and along the
    # two edges. One contiguous row per coefficient keeps the per-sample gathers cheap.
    k = np.stack([x[:, 0], y[:, 0], ey2 / area2, -ex2 / area2, -ey1 / area2, ex1 / area2,
                  z[:, 0], z[:, 1] - z[:, 0], z[:, 2] - z[:, 0]])
    owner, px, py = _samples(x, y)
    dx, dy = px - k[0][owner], py - k[1][owner]
    b1 = k[2][owner] * dx + k[3][owner] * dy
    b2 = k[4][owner] * dx + k[5][owner] * dy
    inside = (b1 >= -INSIDE_EPS) & (b2 >= -INSIDE_EPS) & (b1 + b2 <= 1 + INSIDE_EPS)
    owner, b1, b2 = owner[inside], b1[inside], b2[inside]
    sample_depth = k[6][owner] + b1 * k[7][owner] + b2 * k[8][owner]
    pixel = (py[inside] - 1) * SIZE + (px[inside] - 1)
    sample_id = ids_in[owner]

    zbuf = np.full(SIZE * SIZE, -np.inf)
    np.maximum.at(zbuf, pixel, sample_depth)
    nearest = sample_depth == zbuf[pixel]
    ids = np.full(SIZE * SIZE, BACKGROUND, dtype=np.int64)
    np.maximum.at(ids, pixel[nearest], sample_id[nearest])
    return ids.reshape(SIZE, SIZE), zbuf.reshape(SIZE, SIZE)
