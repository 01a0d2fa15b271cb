"""Layer order: which face lies above which where faces lie flat on each other.

Each face carries one number, its stacking offset along its own front normal. Faces that turn
together carry their offsets with them, so turning a stack over reverses it without any work.
When a fold brings turning faces to rest in the plane of others, they are put beyond every other
face of that plane on the side they came from (a valley fold lands on top, a mountain fold
underneath), keeping their own order. One number per face means the order in a plane is a
total order: it can never say that a face is both above and below another.
"""

from __future__ import annotations

import numpy as np

from .geometry import convex_overlap
from .sheet import Sheet, face_normals


def plane_groups(sheet: Sheet, positions: np.ndarray, normals: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Faces grouped by the plane they lie in: [(face ids, shared unit normal (3,))].

    The shared normal is the first face's normal; faces facing the other way are in the group too.
    """
    eps = sheet.eps * 10
    n = len(sheet.faces)
    taken = np.zeros(n, dtype=bool)
    anchor_pts = np.array([positions[:, c[0]] for c in sheet.faces]).reshape(-1, 3)
    groups = []
    for f in range(n):
        if taken[f]:
            continue
        nf = normals[f]
        parallel = np.abs(normals @ nf) > 1.0 - 1e-9
        same_plane = np.abs((anchor_pts - anchor_pts[f]) @ nf) <= eps
        members = np.flatnonzero(parallel & same_plane & ~taken)
        taken[members] = True
        groups.append((members, nf))
    return groups


def settle(sheet: Sheet, end_positions: np.ndarray, moving: np.ndarray, approach_positions: np.ndarray) -> np.ndarray:
    """New layer offsets (f,) after the faces in `moving` (bool (f,)) came to rest at `end_positions`.

    `approach_positions` is a frame just before the end, telling which side each turning face
    arrived from.
    """
    layer = sheet.layer.copy()
    normals = face_normals(sheet.faces, end_positions)
    for members, gn in plane_groups(sheet, end_positions, normals):
        mov = members[moving[members]]
        still = members[~moving[members]]
        if len(mov) == 0 or len(still) == 0:
            continue
        orient = normals[members] @ gn  # +1 / -1: each face's front along the plane normal
        world = layer[members] * orient
        w_still = world[~moving[members]]
        w_mov = world[moving[members]]
        plane_pt = end_positions[:, sheet.faces[members[0]][0]]
        centres = np.array([approach_positions[:, list(sheet.faces[f])].mean(axis=1) for f in mov])
        side = np.sign(np.sum((centres - plane_pt) @ gn))
        if side >= 0:
            new = w_mov - w_mov.min() + w_still.max() + 1.0
        else:
            new = w_mov - w_mov.max() + w_still.min() - 1.0
        layer[mov] = new * orient[moving[members]]
    return layer


def overlapping_pairs(sheet: Sheet) -> list[tuple[int, int, int]]:
    """Faces lying on each other in this state: (f, g, +1 if f is above g along f's normal else -1).

    The order is read along face f's front normal, as FOLD's faceOrders does.
    """
    out = []
    pos = sheet.positions
    normals = sheet.face_normals
    for members, gn in plane_groups(sheet, pos, normals):
        if len(members) < 2:
            continue
        e1 = pos[:, sheet.faces[members[0]][1]] - pos[:, sheet.faces[members[0]][0]]
        e1 = e1 / np.linalg.norm(e1)
        e2 = np.cross(gn, e1)
        flat = {int(f): np.array([[pos[:, v] @ e1, pos[:, v] @ e2] for v in sheet.faces[f]]) for f in members}
        world = {int(f): sheet.layer[f] * (normals[f] @ gn) for f in members}
        ms = [int(f) for f in members]
        for i, f in enumerate(ms):
            for g in ms[i + 1 :]:
                if not convex_overlap(flat[f], flat[g], sheet.eps):
                    continue
                above = 1 if world[f] > world[g] else -1
                along_f = above * int(np.sign(normals[f] @ gn))
                out.append((f, g, along_f))
    return out


def ties(sheet: Sheet) -> list[tuple[int, int]]:
    """Pairs of faces lying on each other with no order between them (should always be empty)."""
    out = []
    normals = sheet.face_normals
    for f, g, _ in overlapping_pairs(sheet):
        gn = normals[f]
        if abs(sheet.layer[f] * (normals[f] @ gn) - sheet.layer[g] * (normals[g] @ gn)) < 0.5:
            out.append((f, g))
    return out
