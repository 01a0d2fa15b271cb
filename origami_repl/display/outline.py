"""Outlines and crease lines, found where the visible face changes in the face-id buffer.

Working on the buffer of *visible* faces (not on the mesh's edges) is what hides the edges of
lower layers behind upper ones for free. Between two 4-neighbouring pixels showing different
faces, one pixel is marked: the nearer one, so a line belongs to the face whose edge it is and
sits on the paper, not on the background beside it.

One exception: where the two faces share an interior edge, lie in one plane in this frame, and
the pixel boundary lies on that edge's projection, the edge is no visible edge of the paper.
It is not drawn, or drawn as a thin crease line if the paper remembers the fold there, on the
pixel left of the edge taken left to right on the screen: in one plane "the nearer pixel" is
only rounding, which would let the line wander from side to side. Faces that share only a
vertex (four or more faces meeting at a point, like the centre of a preliminary base) are the
same case at that vertex: a boundary between two such faces in one plane within ON_EDGE of the
vertex is no outline either (a crease line if a creased edge ends there), where it used to be a
lone outline pixel in the middle of the crease lines (`flat_pairs`).

Everything is decided on the snapped screen coordinates (projection.snap) and the integer depth
keys (raster.py), so no decision here flips on a float's last bits; the raster's top-left rule
makes the faces' pixels along an edge through pixel centres the same on every machine, so a
crease line on a 45-degree edge is one clean diagonal of pixels.
"""

from __future__ import annotations

import numpy as np

from origami_repl.display.framestore import SIZE
from origami_repl.display.projection import ProjectedFaces
import weakref

from origami_repl.display.constants import COPLANAR, ON_EDGE  # noqa: F401  (also read from here)
from origami_repl.display.raster import expand_counts
from origami_repl.display.scene import Scene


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


def _segment_distance2(px, py, ax, ay, bx, by) -> np.ndarray:
    """Squared distance from points P to segments AB, all arrays of one length (written out as
    _jit._flat_edge computes it; no hypot: its rounding is the C library's)."""
    vx, vy = bx - ax, by - ay
    length2 = vx * vx + vy * vy
    t = np.divide((px - ax) * vx + (py - ay) * vy, length2, out=np.zeros_like(px),
                  where=length2 > 0)
    t = np.clip(t, 0.0, 1.0)
    qx, qy = px - (ax + t * vx), py - (ay + t * vy)
    return qx * qx + qy * qy


_flat_pairs: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def flat_pairs(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(faces (k, 2), ends (k, 2), creased (k,)): the scene's interior edges, then one entry
    (V, V) for each vertex V two faces share when they share no interior edge, creased iff a
    creased interior edge ends at V. A boundary between two faces in one plane within ON_EDGE
    of one of their entries is no outline (`_flat_edges`); for a vertex entry that is the
    distance to V."""
    got = _flat_pairs.get(scene)
    if got is not None:
        return got
    f = scene.face_count
    edge_faces = np.asarray(scene.edge_faces, dtype=np.int64).reshape(-1, 2)
    edge_vertices = np.asarray(scene.edge_vertices, dtype=np.int64).reshape(-1, 2)
    edge_creased = np.asarray(scene.edge_creased, dtype=bool).reshape(-1)
    tri = np.asarray(scene.triangles, dtype=np.int64).reshape(-1, 3)
    tri_face = np.asarray(scene.triangle_face, dtype=np.int64).reshape(-1)
    # each (vertex, face) once, by vertex then face
    inc = np.unique(np.stack([tri.ravel(), np.repeat(tri_face, 3)], axis=1), axis=0).reshape(-1, 2)
    vertex, face = inc[:, 0], inc[:, 1]
    # pair each incidence with the later ones of its vertex
    last = np.searchsorted(vertex, vertex, side="right")
    owner, rank = expand_counts(last - np.arange(vertex.size) - 1)
    other = owner + 1 + rank
    a, b, v = face[owner], face[other], vertex[owner]
    key = np.minimum(a, b) * max(f, 1) + np.maximum(a, b)
    edge_key = edge_faces.min(axis=1) * max(f, 1) + edge_faces.max(axis=1)
    loose = ~np.isin(key, edge_key)
    a, b, v = a[loose], b[loose], v[loose]
    creased_ends = np.unique(edge_vertices[edge_creased].ravel())
    got = (np.concatenate([edge_faces, np.stack([a, b], axis=1)]),
           np.concatenate([edge_vertices, np.stack([v, v], axis=1)]),
           np.concatenate([edge_creased, np.isin(v, creased_ends)]))
    _flat_pairs[scene] = got
    return got


def _flat_edges(scene: Scene, faces: ProjectedFaces, fa, fb, mid_x, mid_y):
    """For face pairs (fa, fb) at boundary midpoints: (on a flat interior edge, that edge
    creased, the side its crease line goes on: `crease_side`)."""
    edge_faces, edge_ends, edge_creased = flat_pairs(scene)
    hidden = np.zeros(fa.size, dtype=bool)
    creased = np.zeros(fa.size, dtype=bool)
    if edge_faces.shape[0] == 0 or fa.size == 0:
        return hidden, creased, np.zeros(fa.size, dtype=np.int64)
    n = faces.normals
    na, nb = n[edge_faces[:, 0]], n[edge_faces[:, 1]]
    # written out, in the kernels' order (np.einsum's order is numpy's)
    coplanar = np.abs(na[:, 0] * nb[:, 0] + na[:, 1] * nb[:, 1] + na[:, 2] * nb[:, 2]) > COPLANAR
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
    ends = edge_ends[edge]
    X, Y = faces.X, faces.Y  # snapped
    near = _segment_distance2(mid_x[owner], mid_y[owner], X[ends[:, 0]], Y[ends[:, 0]],
                              X[ends[:, 1]], Y[ends[:, 1]]) <= ON_EDGE * ON_EDGE
    edge_creased = edge_creased[edge]
    hidden = np.bincount(owner[near], minlength=fa.size) > 0
    creased = np.bincount(owner[near & edge_creased], minlength=fa.size) > 0
    # Which side of the edge its crease line goes on (collinear edges of one pair agree)
    dx = X[ends[:, 1]] - X[ends[:, 0]]
    dy = Y[ends[:, 1]] - Y[ends[:, 0]]
    pick = near & edge_creased
    side = np.zeros(fa.size, dtype=np.int64)
    side[owner[pick]] = crease_side(dx[pick], dy[pick])
    return hidden, creased, side


# `crease_side`: the crease line on pixel q of both kinds of pair (LINE), on p of a lower-upper
# pair and q of a left-right one (RISING), on p of both (LEVEL)
LINE, RISING, LEVEL = 0, 1, 2


def crease_side(dx, dy):
    """Where the crease line of an edge of screen direction (dx, dy) goes: on the pixels of the
    face the raster's top-left rule gives the edge's pixel centres to (raster.py), so a crease
    through pixel centres (a 45-degree one, a horizontal or vertical one) is drawn on exactly
    those centres, one pixel wide and unbroken, and any other keeps to one side of its edge.
    Rising (dx dy > 0): its centres go to the face below-right: of a left-right pair the right
    pixel q, of a lower-upper pair the lower p (RISING). Falling, or vertical: above-right: q of
    both (LINE). Horizontal: below: p of both (LEVEL). A shared vertex's entry (0, 0): LINE."""
    dx, dy = np.asarray(dx), np.asarray(dy)
    return np.where(dx * dy > 0, RISING, np.where((dy == 0) & (dx != 0), LEVEL, LINE))


def outline_masks(scene: Scene, faces: ProjectedFaces, ids: np.ndarray,
                  keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(outline, crease) (256, 256) bool masks from the id and depth-key buffers of one frame
    (raster.rasterise's: integers, the background's the smallest)."""
    p, q, mid_x, mid_y = _changes(ids)
    flat_ids, flat_z = ids.ravel(), keys.ravel()
    ip, iq = flat_ids[p], flat_ids[q]
    zp, zq = flat_z[p], flat_z[q]
    # The nearer pixel carries the line (the larger depth key: depth, then layer rank); an exact
    # tie goes to the larger id.
    mark = np.where((zp > zq) | ((zp == zq) & (ip > iq)), p, q)

    both = (ip >= 0) & (iq >= 0)
    hidden = np.zeros(p.size, dtype=bool)
    creased = np.zeros(p.size, dtype=bool)
    side = np.zeros(p.size, dtype=np.int64)
    hidden[both], creased[both], side[both] = _flat_edges(scene, faces, ip[both], iq[both],
                                                          mid_x[both], mid_y[both])
    outline = np.zeros(SIZE * SIZE, dtype=bool)
    outline[mark[~hidden]] = True
    # A crease between two faces in one plane: which pixel is nearer means nothing there (the
    # layers of one sheet), so the line goes on the side `crease_side` says, decided by the
    # signs of the edge's snapped direction.
    horizontal = q - p == 1  # left-right pairs are the neighbours one apart
    on_p = np.where(horizontal, side == LEVEL, side >= RISING)
    crease = np.zeros(SIZE * SIZE, dtype=bool)
    crease[np.where(on_p, p, q)[hidden & creased]] = True
    crease &= ~outline  # a pixel that is on a real edge too shows the edge
    return outline.reshape(SIZE, SIZE), crease.reshape(SIZE, SIZE)
