"""A session as one FOLD file (FOLD spec 1.1): the crease pattern and every frame of the animation.

The key frame (the file's top level) is the flat crease pattern of the final mesh: every vertex
and crease the session made, on the unfolded square. `file_frames` holds one folded form per image
of the animation, in the order `timeline.frame_refs` numbers them, each inheriting the mesh from
the key frame and giving its own 3-D vertex coordinates, fold angles, assignments and, where faces
lie on each other, their stacking order. Data of our own sits under `origami_repl:` keys.

Conventions: fold angles are in degrees, valley positive, as in FOLD and `Sheet.fold_angles`;
`faceOrders` triples [f, g, s] read s along g's normal, as the FOLD spec defines it.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .atomic import atomic_path, refuse_existing
from .document import Document
from .errors import ExportError, ValueRefusal
from .paper import vec
from .paper.geometry import convex_overlap
from .paper.layers import plane_groups
from .paper.motion import INTERP_MODES
from .paper.points import anchor
from .paper.sheet import Sheet

FILE_SPEC = 1.1
CREATOR = "origami-repl"
NS = "origami_repl:"

# An angle this close to 0 is flat, and this close to +-180 folded flat: the same tolerance as
# Sheet.edge_kind, far above the ~1e-11 degrees of rounding in the frames.
FLAT_DEG = 1e-6
# Array sizes (elements) per block: points x face sides in the point-in-face search, and
# frames x (vertices + face sides) x 9 in the frame geometry.
_LOCATE_BLOCK = 1 << 21
_FRAME_BLOCK = 1 << 22


# ---- the final mesh as flat index arrays ------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Mesh:
    """The final sheet's faces and edges as arrays, built once and used for every frame."""

    edges: np.ndarray  # (E, 2) vertex ids, oriented as the edge runs in its first face (CCW)
    edge_faces: np.ndarray  # (E, 2) [left face, right face or -1 on the boundary]
    interior: np.ndarray  # (E,) bool
    cyc_src: np.ndarray  # (K,) every face's cycle edges, face after face ...
    cyc_dst: np.ndarray  # (K,)
    cyc_first: np.ndarray  # (K,) ... with the first vertex of the face each belongs to
    face_start: np.ndarray  # (F,) offset of each face's first cycle edge (for reduceat)
    flat_area2: np.ndarray  # (F,) twice each face's flat area


def _mesh(sheet: Sheet) -> _Mesh:
    """The index arrays of a sheet's mesh (one pass over its faces)."""
    index: dict[tuple[int, int], int] = {}
    edges, edge_faces = [], []
    src, dst, first, starts = [], [], [], []
    for f, cyc in enumerate(sheet.faces):
        starts.append(len(src))
        for a, b in zip(cyc, cyc[1:] + cyc[:1]):
            src.append(a)
            dst.append(b)
            first.append(cyc[0])
            key = (a, b) if a < b else (b, a)
            if key in index:
                edge_faces[index[key]][1] = f
            else:
                index[key] = len(edges)
                edges.append((a, b))
                edge_faces.append([f, -1])
    ef = np.array(edge_faces, dtype=int).reshape(-1, 2)
    return _Mesh(
        edges=np.array(edges, dtype=int).reshape(-1, 2),
        edge_faces=ef,
        interior=ef[:, 1] >= 0,
        cyc_src=np.array(src, dtype=int),
        cyc_dst=np.array(dst, dtype=int),
        cyc_first=np.array(first, dtype=int),
        face_start=np.array(starts, dtype=int),
        flat_area2=2.0 * sheet.face_areas,
    )


def _locate(sheet: Sheet, pts: np.ndarray) -> np.ndarray:
    """(k,) the face of `sheet` holding each flat point of pts (k, 2), vectorised.

    Each face scores its point by the smallest signed distance to its sides (positive inside a
    counter-clockwise face); the best score wins, so a point on a shared side gets one of them.
    """
    m = _mesh(sheet)
    a = sheet.paper[m.cyc_src]
    e = sheet.paper[m.cyc_dst] - a
    length = vec.lnorm(e, axis=1)
    out = np.empty(len(pts), dtype=int)
    block = max(1, _LOCATE_BLOCK // max(1, len(a)))
    for lo in range(0, len(pts), block):
        rel = pts[lo : lo + block, None, :] - a[None]
        dist = (e[None, :, 0] * rel[..., 1] - e[None, :, 1] * rel[..., 0]) / length[None]
        score = np.minimum.reduceat(dist, m.face_start, axis=1)
        best = np.argmax(score, axis=1)
        if np.any(score[np.arange(len(best)), best] < -10 * sheet.eps):
            raise ExportError("cannot export: a vertex of the final mesh lies outside an earlier step's paper")
        out[lo : lo + block] = best
    return out


def _vertex_weights(start: Sheet, final: Sheet) -> tuple[np.ndarray, np.ndarray]:
    """(ids (n, 3), weights (n, 3)): each final vertex as an affine combination of start's vertices.

    Vertex ids only grow, so a vertex that the start mesh has is itself (weight 1); a vertex made
    later lies inside a face of the start mesh and follows it rigidly with anchor()'s weights.
    """
    n, n0 = final.vertex_count, start.vertex_count
    ids = np.repeat(np.arange(n)[:, None], 3, axis=1)
    w = np.zeros((n, 3))
    w[:, 0] = 1.0
    same = np.zeros(n, dtype=bool)
    k = min(n, n0)
    same[:k] = np.all(np.abs(final.paper[:k] - start.paper[:k]) <= start.eps, axis=1)
    todo = np.flatnonzero(~same)
    if todo.size:
        uv = final.paper[todo]
        faces = _locate(start, uv)
        for f in np.unique(faces):
            sel = np.flatnonzero(faces == f)
            # anchor() picks the face's best-conditioned vertex triple; the same triple serves
            # every point of the face, so solve for all of them in one go.
            tri, _ = anchor(start, uv[sel[0]], face=int(f))
            m = np.vstack([start.paper[tri].T, np.ones(3)])
            rhs = np.vstack([uv[sel].T, np.ones(len(sel))])
            ids[todo[sel]] = tri
            w[todo[sel]] = vec.solve(m, rhs.T)
    return ids, w


# ---- geometry of many frames at once ----------------------------------------------------------


def _place(poses: np.ndarray, ids: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(F, 3, n_final): the final mesh's vertices in frames poses (F, 3, n_start) of a step mesh.

    One product for all frames: the weights hold in every frame, faces being rigid.
    """
    return vec.dot(poses[:, :, ids], w)


def _normals(mesh: _Mesh, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(unit normals (F, 3, faces), valid (F, faces)) of frames x (F, 3, n).

    Newell's sum taken about each face's first vertex (less cancellation far from the origin).
    A face whose area has (nearly) vanished has no direction: linear interpolation can squash a
    turning flap flat through a segment, and such a face is marked invalid rather than guessed.
    """
    p0 = x[:, :, mesh.cyc_first]
    cr = np.cross(x[:, :, mesh.cyc_src] - p0, x[:, :, mesh.cyc_dst] - p0, axis=1)
    n = np.add.reduceat(cr, mesh.face_start, axis=2)
    norm = vec.lnorm(n, axis=1)
    valid = norm > 1e-6 * mesh.flat_area2[None]
    return n / np.where(valid, norm, 1.0)[:, None, :], valid


def _raw_angles(mesh: _Mesh, x: np.ndarray, normals: np.ndarray, valid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(angles (F, E) degrees in [-180, 180], valid (F, E)) of every interior edge (0 elsewhere).

    The same formula as sheet.signed_fold_angle: with the edge a->b as it runs in its left face f,
    sin = -(n_f x n_g) . d and cos = n_f . n_g, so valley is positive.
    """
    frames, edges = x.shape[0], len(mesh.edges)
    ang = np.zeros((frames, edges))
    ok = np.ones((frames, edges), dtype=bool)
    inner = np.flatnonzero(mesh.interior)
    if inner.size == 0:
        return ang, ok
    a, b = mesh.edges[inner, 0], mesh.edges[inner, 1]
    f, g = mesh.edge_faces[inner, 0], mesh.edge_faces[inner, 1]
    d = x[:, :, b] - x[:, :, a]
    dl = vec.lnorm(d, axis=1)
    nf, ng = normals[:, :, f], normals[:, :, g]
    last = lambda v: np.moveaxis(v, 1, -1)  # (F, 3, k) -> (F, k, 3): vec sums the last axis
    sin = -vec.dot(vec.cross(last(nf), last(ng)), last(d)) / np.where(dl > 0, dl, 1.0)
    cos = vec.dot(last(nf), last(ng))
    ang[:, inner] = np.degrees(np.arctan2(sin, cos))
    ok[:, inner] = valid[:, f] & valid[:, g] & (dl > 0)
    return ang, ok


class _AngleResolver:
    """Turns raw angles into the exported ones, frame after frame.

    atan2 gives the angle in (-180, 180]; a crease folded flat sits at the seam, where rounding
    alone would pick +180 or -180. The layers decide it: valley means the face g lies on the
    front side of f, i.e. above f along f's normal. With g's normal opposite to f's, g's offset
    along f's normal is -layer[g], so valley is layer[f] + layer[g] < 0. Where layers tie (a
    fold-and-unfold passing through flat mid-step keeps its start offsets), the previous frame's
    sign carries on (the motion is continuous), then the crease's remembered sense.
    """

    def __init__(self, mesh: _Mesh, final: Sheet):
        self.mesh = mesh
        self.prev = np.zeros(len(mesh.edges))
        remembered = np.zeros(len(mesh.edges))
        for i, (a, b) in enumerate(mesh.edges.tolist()):
            sense = final.creases.get((a, b) if a < b else (b, a))
            remembered[i] = 1.0 if sense == "V" else (-1.0 if sense == "M" else 0.0)
        self.remembered = remembered

    def resolve(self, ang: np.ndarray, ok: np.ndarray, layer: np.ndarray) -> np.ndarray:
        # A face with no direction (only linear interpolation makes one) holds the last angle.
        out = np.where(ok, ang, self.prev)
        out[np.abs(out) <= FLAT_DEG] = 0.0
        seam = ok & (np.abs(out) >= 180.0 - FLAT_DEG)
        if seam.any():
            f, g = self.mesh.edge_faces[seam, 0], self.mesh.edge_faces[seam, 1]
            s = layer[f] + layer[g]
            sign = np.where(s <= -0.5, 1.0, np.where(s >= 0.5, -1.0, 0.0))
            prev = self.prev[seam]
            sign = np.where(sign == 0.0, np.sign(np.where(np.abs(prev) > FLAT_DEG, prev, 0.0)), sign)
            sign = np.where(sign == 0.0, self.remembered[seam], sign)
            out[seam] = np.where(sign == 0.0, 1.0, sign) * 180.0
        self.prev = out
        return out


def _assignments(mesh: _Mesh, angles: np.ndarray) -> list[str]:
    """A frame's own assignment: B, V or M as the edge is folded in that frame, F if flat."""
    kind = np.where(angles > FLAT_DEG, "V", np.where(angles < -FLAT_DEG, "M", "F"))
    kind[~mesh.interior] = "B"
    return kind.tolist()


# ---- stacking order ---------------------------------------------------------------------------


def _key_orders(final: Sheet, x: np.ndarray, normals: np.ndarray, layer: np.ndarray) -> list[tuple[int, int, int]]:
    """faceOrders of a key frame: the faces of the final mesh lying on each other at x (3, n).

    The same pairs and order as layers.overlapping_pairs on the final mesh placed at x with
    `layer` (the key's layer offsets, each final face taking its parent face's): faces in one
    plane whose polygons share area, the larger offset along the plane's normal above. Only
    pairs whose boxes overlap are tested polygon against polygon, so a flat sheet of many faces
    costs no quadratic number of tests. overlapping_pairs reads s along f's normal; FOLD reads
    it along g's, which is what comes out here.
    """
    placed = Sheet(final.size, final.paper, x, final.faces, layer, final.creases)
    eps = final.eps
    out = []
    for members, gn in plane_groups(placed, x, normals):
        if len(members) < 2:
            continue
        c0 = final.faces[members[0]]
        e1 = x[:, c0[1]] - x[:, c0[0]]
        e1 = e1 / vec.lnorm(e1)
        e2 = np.cross(gn, e1)
        pts = [x[:, list(final.faces[f])].T for f in members]
        flat = [np.stack([vec.mm(p, e1), vec.mm(p, e2)], axis=1) for p in pts]
        lo = np.array([p.min(axis=0) for p in flat])
        hi = np.array([p.max(axis=0) for p in flat])
        boxes = np.all((lo[:, None] < hi[None] - eps) & (lo[None] < hi[:, None] - eps), axis=2)
        facing = np.sign(vec.mm(normals[members], gn))  # +1 / -1: each face's front along gn
        world = layer[members] * facing
        for i, j in zip(*np.nonzero(np.triu(boxes, 1))):
            if convex_overlap(flat[i], flat[j], eps):
                above = 1 if world[i] > world[j] else -1  # f above g along gn
                out.append((int(members[i]), int(members[j]), int(above * facing[j])))
    return out


def _face_frames(mesh: _Mesh, x: np.ndarray, normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(bases (F, faces, 3, 3), origins (F, faces, 3)): a right-handed frame on every face."""
    o = x[:, :, mesh.cyc_first[mesh.face_start]]
    u = x[:, :, mesh.cyc_dst[mesh.face_start]] - o
    u = u / vec.lnorm(u, axis=1, keepdims=True)
    w = np.cross(normals, u, axis=1)
    basis = np.stack([u, w, normals], axis=2)  # (F, 3, 3, faces): columns u, w, n
    return basis.transpose(0, 3, 1, 2), o.transpose(0, 2, 1)


def _relative_placement(mesh: _Mesh, x: np.ndarray, normals: np.ndarray, pairs: np.ndarray):
    """(rotation (F, P, 3, 3), offset (F, P, 3)): each pair's g seen from f's own frame."""
    with np.errstate(invalid="ignore", divide="ignore"):  # squashed faces: masked by `valid`
        basis, origin = _face_frames(mesh, x, normals)
    f, g = pairs[:, 0], pairs[:, 1]
    bf = basis[:, f]
    bft = np.swapaxes(bf, -1, -2)
    rot = vec.matmul(bft, basis[:, g])
    off = vec.matvec(bft, origin[:, g] - origin[:, f])
    return rot, off


def _persisting(mesh: _Mesh, x, normals, valid, pairs: np.ndarray, start, size: float) -> np.ndarray:
    """(F, P) bool: which of the start key's stacked pairs (P, 2) still lie so in each frame.

    Between keys the faces turn rigidly, so two faces that lay on each other at the start key
    still do, in the same order, exactly when they kept their placement relative to each other
    (a flap's layers turning together, or the layers that stay); a face turning away from the
    other breaks it. FOLD's s is read in g's own frame, so a kept pair keeps its s.
    `start` is _relative_placement at the start key.
    """
    if len(pairs) == 0:
        return np.zeros((len(x), 0), dtype=bool)
    rot, off = _relative_placement(mesh, x, normals, pairs)
    with np.errstate(invalid="ignore"):
        dr = np.abs(rot - start[0]).max(axis=(2, 3))
        dt = np.abs(off - start[1]).max(axis=2)
        same = (dr <= 1e-9) & (dt <= 1e-9 * size)
    return same & valid[:, pairs[:, 0]] & valid[:, pairs[:, 1]]


# ---- the document -----------------------------------------------------------------------------


def fold_document(doc: Document, interp: str | None = None) -> dict:
    """The FOLD object (a JSON-ready dict) of the whole session; see the module docstring."""
    mode = doc.settings.interp if interp is None else interp
    if mode not in INTERP_MODES:
        raise ValueRefusal(f"unknown interpolation '{mode}'; use {' or '.join(INTERP_MODES)}", subject=str(mode))
    final = doc.sheet
    mesh = _mesh(final)
    resolver = _AngleResolver(mesh, final)
    frames, final_angles = _file_frames(doc, mode, mesh, resolver)
    return {
        **_file_classes(),
        **_crease_pattern(doc, mesh, resolver, final_angles),
        **_session_data(doc, mode),
        "file_frames": frames,
    }


def _file_classes() -> dict:
    """The file's own keys, first in the document: the spec, the creator, an animation."""
    return {
        "file_spec": FILE_SPEC,
        "file_creator": CREATOR,
        "file_classes": ["animation"],
    }


def _crease_pattern(doc: Document, mesh: _Mesh, resolver: _AngleResolver, final_angles: np.ndarray) -> dict:
    """The key frame at the top level: the final mesh flat on the unfolded square.

    Its edges_foldAngle is the final state's, not all zeros: Origami Simulator reads only the
    top level, and when edges_foldAngle is there it folds the pattern toward exactly those
    angles (without it, it would ask and fold every V/M to +-180, closing creases this session
    has unfolded again or only folded part way). Assignments are the creases the paper
    remembers; where a crease is folded at the end its sign decides, so assignment and angle
    never disagree, as the spec asks.
    """
    final = doc.sheet
    remembered = np.where(resolver.remembered > 0, "V", np.where(resolver.remembered < 0, "M", "F"))
    key_assign = np.where(final_angles > FLAT_DEG, "V", np.where(final_angles < -FLAT_DEG, "M", remembered))
    key_assign[~mesh.interior] = "B"
    return {
        "frame_title": f"crease pattern after {len(doc.steps)} step{'s' if len(doc.steps) != 1 else ''}",
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D", "manifold", "orientable", "nonSelfTouching"],
        "vertices_coords": final.paper.tolist(),
        "edges_vertices": mesh.edges.tolist(),
        "edges_assignment": key_assign.tolist(),
        "edges_foldAngle": final_angles.tolist(),
        "faces_vertices": [list(c) for c in final.faces],
    }


def _session_data(doc: Document, mode: str) -> dict:
    """Our own top-level data (origami_repl: keys): interpolation, sheet size, step commands,
    the named points on the paper."""
    return {
        NS + "interp": mode,
        NS + "size": doc.sheet.size,
        NS + "steps": [s.text for s in doc.steps],
        NS + "points": {name: [p.u, p.v] for name, p in doc.points.items()},
    }


def _file_frames(doc: Document, mode: str, mesh: _Mesh, resolver: _AngleResolver) -> tuple[list[dict], np.ndarray]:
    """(file_frames, the last frame's fold angles): one folded form per image of the animation,
    numbered as timeline.frame_refs numbers them; the resolver's angles frame after frame."""
    final = doc.sheet
    frames: list[dict] = []
    for x, ang, ok, layer, orders, step_no, j, text in _frame_states(doc, mode, mesh):
        angles = resolver.resolve(ang, ok, layer)
        title = f"frame {len(frames) + 1}: step {step_no} frame {j}" + (f": {text}" if text else "")
        frames.append(_file_frame(title, mesh, final.eps, x, angles, orders, step_no, j, text))
    return frames, angles


def _file_frame(title: str, mesh: _Mesh, eps: float, x: np.ndarray, angles: np.ndarray,
                orders: list, step_no: int, j: int, text: str) -> dict:
    """One entry of file_frames: frame j of step step_no (0 for a session of no steps) at x
    (3, n), with its resolved fold angles and faceOrders, inheriting the key frame's mesh."""
    attributes = ["2D" if np.all(np.abs(x[2]) <= eps) else "3D", "manifold", "orientable"]
    if orders:
        attributes.append("selfTouching")
    frame = {
        "frame_title": title,
        "frame_classes": ["foldedForm"],
        "frame_attributes": attributes,
        "frame_parent": 0,
        "frame_inherit": True,
        "vertices_coords": x.T.tolist(),
        "edges_foldAngle": angles.tolist(),
        "edges_assignment": _assignments(mesh, angles),
    }
    if orders:
        frame["faceOrders"] = [list(o) for o in orders]
    frame[NS + "step"] = step_no
    frame[NS + "frame"] = j
    if text:
        frame[NS + "command"] = text
    return frame


def _frame_states(doc: Document, mode: str, mesh: _Mesh):
    """Each frame of the animation, in order, as (x (3, n), raw angles, their validity, layer
    offsets, faceOrders, step number, frame number, command): the final sheet alone when the
    session has no steps, else every step's frames (`_step_states`)."""
    final = doc.sheet
    if not doc.steps:
        x = final.positions[None]
        normals, valid = _normals(mesh, x)
        ang, ok = _raw_angles(mesh, x, normals, valid)
        orders = _key_orders(final, x[0], normals[0].T, final.layer)
        yield x[0], ang[0], ok[0], final.layer, orders, 0, 1, ""
        return
    centroids = np.array([final.paper[list(c)].mean(axis=0) for c in final.faces])
    # Frames go through the arrays in blocks, so a long step on a big mesh stays in memory
    # bounds; a usual step (a few dozen frames) is one block: one product for all its frames.
    block = max(1, _FRAME_BLOCK // (9 * final.vertex_count + 9 * len(mesh.cyc_src)))
    orders = None
    for i, step in enumerate(doc.steps):
        orders = yield from _step_states(step, i, mode, final, mesh, centroids, block, orders)


def _step_states(step, i: int, mode: str, final: Sheet, mesh: _Mesh, centroids: np.ndarray,
                 block: int, orders):
    """The frames of step i (0-based) as _frame_states yields them, the first left out after
    the first step (it is the previous step's last); returns the last frame's faceOrders, the
    next step's start. orders is the previous step's (None before the first step)."""
    ids, w = _vertex_weights(step.start, final)  # once per step, for all its frames
    parent = _locate(step.start, centroids)  # each final face inside one face of this mesh
    start_layer, end_layer = step.start.layer[parent], step.end.layer[parent]
    x0 = _place(step.start.positions[None], ids, w)  # the start key
    n0 = _normals(mesh, x0)[0]
    if orders is None:
        orders = _key_orders(final, x0[0], n0[0].T, start_layer)
    pairs = np.array([(f, g) for f, g, _ in orders], dtype=int).reshape(-1, 2)
    reference = _relative_placement(mesh, x0, n0, pairs)
    t = step.fractions()
    last = len(t) - 1
    for lo in range(0 if i == 0 else 1, len(t), block):  # the first key is the last's end
        x = _place(step.poses(t[lo : lo + block], mode), ids, w)
        normals, valid = _normals(mesh, x)
        ang, ok = _raw_angles(mesh, x, normals, valid)
        keep = _persisting(mesh, x, normals, valid, pairs, reference, final.size)
        for k in range(len(x)):
            j = lo + k
            layer, now = _layer_orders(step, t[j], j == last, parent, final, x[k], normals[k],
                                       (start_layer, end_layer), orders, keep[k])
            yield x[k], ang[k], ok[k], layer, now, i + 1, j + 1, step.text
    return now


def _layer_orders(step, t: float, is_last: bool, parent: np.ndarray, final: Sheet, x: np.ndarray,
                  normals: np.ndarray, keys: tuple, orders: list, kept: np.ndarray):
    """(layer offsets, faceOrders) of a step's frame at fraction t, placed at x (3, n) with
    normals (3, faces): the end key's at the last frame, the folded state's where a
    fold-and-unfold lies folded mid-step, else the start key's layers and those of its orders
    (the step's first frame's) that persist (kept, `_persisting`). keys: the start and end
    key's layer offsets of the final faces."""
    start_layer, end_layer = keys
    if is_last:
        return end_layer, _key_orders(final, x, normals.T, end_layer)
    if step.mid_layer is not None and step.layer_at(t) is step.mid_layer:
        layer = step.mid_layer[parent]
        return layer, _key_orders(final, x, normals.T, layer)
    return start_layer, [o for o, k in zip(orders, kept) if k]


def write_fold(doc: Document, path, *, overwrite: bool = False) -> Path:
    """Write the session's FOLD file to `path` atomically; refuses an existing file unless overwrite.

    The file appears under its name only once complete (atomic.atomic_path: a temporary file in
    the same folder, os.replace); on any failure, Ctrl-C included, the temporary file is removed.
    """
    path = Path(path)
    refuse_existing(path, overwrite)  # before the work, not after it
    data = fold_document(doc)
    with atomic_path(path, overwrite) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            dump_fold(data, fh)
            fh.flush()
            os.fsync(fh.fileno())
    return path


def dump_fold(data: dict, stream) -> None:
    """A FOLD document as compact JSON and a line break, to a text stream (a file, stdout)."""
    # allow_nan=False: NaN is not JSON; a bug producing one must fail, not write a bad file.
    json.dump(data, stream, allow_nan=False, separators=(",", ":"))
    stream.write("\n")


__all__ = ["dump_fold", "fold_document", "write_fold"]
