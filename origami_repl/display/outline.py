"""Outlines and crease lines, found where the visible face changes in the face-id buffer.

Working on the buffer of *visible* faces (not on the mesh's edges) is what hides the edges of
lower layers behind upper ones for free. Between two 4-neighbouring pixels showing different
faces, one pixel is marked: the nearer one, so a line belongs to the face whose edge it is and
sits on the paper, not on the background beside it.

One exception: where the two faces share an interior edge, lie in one plane in this frame, and
the pixel boundary lies on that edge's projection, the edge is no visible edge of the paper.
It is not drawn, or drawn as a thin crease line if the paper remembers the fold there, on the
pixel left of the edge taken left to right on the screen: in one plane "the nearer pixel" is
only rounding, which would let the line wander from side to side.
"""

from __future__ import annotations

import numpy as np

from origami_repl.display.framestore import SIZE
from origami_repl.display.projection import ProjectedFaces
from origami_repl.display.raster import expand_counts
from origami_repl.display.scene import Scene

COPLANAR = 1 - 1e-9  # |n_f . n_g| above this: the two faces lie in one plane
# A pixel boundary whose midpoint is this close (screen units) to the projected edge is on it.
ON_EDGE = 1.0


def _changes(ids: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Flat indices p, q of every 4-neighbour pixel pair showing different faces, and the
    screen point (X, Y) halfway between their centres."""
    rows, cols = np.nonzero(ids[:, :-1] != ids[:, 1:])  # q is the right-hand neighbour
    p_h = rows * SIZE + cols
    rows_v, cols_v = np.nonzero(ids[:-1, :] != ids[1:, :])  # q is the neighbour above
    p_v = rows_v * SIZE + cols_v
    p = np.concatenate([p_h, p_v])
    q = np.concatenate([p_h + 1, p_v + SIZE])
    mid_x = np.concatenate([cols + 1.5, cols_v + 1.0])
    mid_y = np.concatenate([rows + 1.0, rows_v + 1.5])
    return p, q, mid_x, mid_y


def _segment_distance(px, py, ax, ay, bx, by) -> np.ndarray:
    """Distance from points P to segments AB, all arrays of one length."""
    vx, vy = bx - ax, by - ay
    length2 = vx * vx + vy * vy
    t = np.divide((px - ax) * vx + (py - ay) * vy, length2, out=np.zeros_like(px),
                  where=length2 > 0)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(px - (ax + t * vx), py - (ay + t * vy))


def _flat_edges(scene: Scene, faces: ProjectedFaces, fa, fb, mid_x, mid_y):
    """For face pairs (fa, fb) at boundary midpoints: (on a flat interior edge, that edge
    creased, that edge rising left to right on the screen)."""
    edge_faces = np.asarray(scene.edge_faces, dtype=np.int64).reshape(-1, 2)
    hidden = np.zeros(fa.size, dtype=bool)
    creased = np.zeros(fa.size, dtype=bool)
    if edge_faces.shape[0] == 0 or fa.size == 0:
        return hidden, creased, np.zeros(fa.size, dtype=bool)
    n = faces.normals
    coplanar = np.abs(np.einsum("ij,ij->i", n[edge_faces[:, 0]], n[edge_faces[:, 1]])) > COPLANAR
    edge_index = np.flatnonzero(coplanar)
    count_faces = scene.face_count
    keys = (edge_faces[edge_index].min(axis=1) * count_faces
            + edge_faces[edge_index].max(axis=1))
    order = np.argsort(keys, kind="stable")
    keys, edge_index = keys[order], edge_index[order]
    wanted = np.minimum(fa, fb) * count_faces + np.maximum(fa, fb)
    lo = np.searchsorted(keys, wanted, side="left")
    hits = np.searchsorted(keys, wanted, side="right") - lo
    # A face pair may share several collinear mesh edges; test the boundary against each.
    owner, rank = expand_counts(hits)
    edge = edge_index[lo[owner] + rank]
    ends = np.asarray(scene.edge_vertices, dtype=np.int64).reshape(-1, 2)[edge]
    X, Y = faces.X, faces.Y
    near = _segment_distance(mid_x[owner], mid_y[owner], X[ends[:, 0]], Y[ends[:, 0]],
                             X[ends[:, 1]], Y[ends[:, 1]]) <= ON_EDGE
    edge_creased = np.asarray(scene.edge_creased, dtype=bool)[edge]
    hidden = np.bincount(owner[near], minlength=fa.size) > 0
    creased = np.bincount(owner[near & edge_creased], minlength=fa.size) > 0
    # Whether the edge rises taken left to right on the screen (a vertical one counts as
    # rising): that puts its crease line on one side, see `outline_masks`. Collinear edges of
    # one pair agree.
    dx = X[ends[:, 1]] - X[ends[:, 0]]
    dy = Y[ends[:, 1]] - Y[ends[:, 0]]
    pick = near & edge_creased
    rising = np.zeros(fa.size, dtype=bool)
    rising[owner[pick]] = (dx[pick] * dy[pick] > 0) | (dx[pick] == 0)
    return hidden, creased, rising


def outline_masks(scene: Scene, faces: ProjectedFaces, ids: np.ndarray,
                  zbuf: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(outline, crease) (256, 256) bool masks from the id and depth buffers of one frame."""
    p, q, mid_x, mid_y = _changes(ids)
    flat_ids, flat_z = ids.ravel(), zbuf.ravel()
    ip, iq = flat_ids[p], flat_ids[q]
    zp, zq = flat_z[p], flat_z[q]
    # The nearer pixel carries the line; an exact tie goes to the larger id, to be deterministic.
    mark = np.where((zp > zq) | ((zp == zq) & (ip > iq)), p, q)

    both = (ip >= 0) & (iq >= 0)
    hidden = np.zeros(p.size, dtype=bool)
    creased = np.zeros(p.size, dtype=bool)
    rising = np.zeros(p.size, dtype=bool)
    hidden[both], creased[both], rising[both] = _flat_edges(scene, faces, ip[both], iq[both],
                                                            mid_x[both], mid_y[both])
    outline = np.zeros(SIZE * SIZE, dtype=bool)
    outline[mark[~hidden]] = True
    # A crease between two faces in one plane: which pixel is nearer is rounding noise there,
    # which let the line wander from side to side. It goes on the left of the edge taken left
    # to right on the screen (above a shallow one), decided exactly by the signs of the edge's
    # direction: of a left-right pair, p (the left pixel) iff the edge rises; of a lower-upper
    # pair, always q (the upper one).
    on_p = (q - p == 1) & rising  # left-right pairs are the neighbours one apart
    crease = np.zeros(SIZE * SIZE, dtype=bool)
    crease[np.where(on_p, p, q)[hidden & creased]] = True
    crease &= ~outline  # a pixel that is on a real edge too shows the edge
    return outline.reshape(SIZE, SIZE), crease.reshape(SIZE, SIZE)
