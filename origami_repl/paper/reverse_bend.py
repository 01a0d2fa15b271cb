"""The reverse fold of a flap whose spine runs on into the model: the paper bends beside the crease.

A reverse fold turns a tip inside out. With rigid faces that is only possible through the state
in which the tip's two halves lie open flat, and where the crease meets the spine (at V) a
vertex of four creases, two of them the spine, then forces the spine on the body's side of V to
lie open flat as well: its faces are rigid all the way along it. When that spine runs on into the
model (a crane's neck and tail: the bird base's legs have their spines on the model's middle
line, right up to the paper's centre, with the front layers wrapping it on both sides) the whole
model would have to open, passing layers through each other.

Paper does not do that: it bends in a small region beside the crease. Here that region is a
wedge of each half between the crease and a second line through V, square to the crease (the
soft line), cut through every layer of that half. The wedges turn about their soft lines, away
from each other and back, while each half's tip turns about its crease, so that the tip's spine
stays in the model's plane (the front and back halves mirror each other in that plane: the only
symmetric way, one degree of freedom). Halfway the tip stands open flat, square to the model;
at the end the wedges are closed again (the soft lines lie flat, they never become creases) and
the tip lies reversed between (inside) the halves. Every face is moved rigidly, so the paper
never stretches in any frame.

Geometry. With s the tip's spine direction from V, w0 the crease's direction into the flap at
alpha from s, and l the soft line at delta = 90 degrees from w0 on the body's side (the sector
alpha < delta < 180 - alpha is where this works): the tip's spine swings in the model's plane
from s to its mirror image in the crease, a(phi) at phi from s; the crease's new direction u is
where the cone of half-angle alpha about a meets the cone of half-angle delta about l (the one
on the front's side); the front wedge turns about l taking w0 to u, the front tip by the rotation
taking (w0, s) to (u, a), and the back half mirrors the front in the model's plane.
"""

from __future__ import annotations

import numpy as np

from . import vec
from ..errors import FoldError
from .folds import _components
from .geometry import cross3, orthonormal_frame, rotation_matrices, unit
from .keyed import Path
from .sheet import Sheet, _dots, edge_key
from .split import split_faces

SOFT_ANGLE = np.pi / 2  # the soft line's angle from the crease, always inside (alpha, 180 - alpha)


def _vertices(sheet: Sheet, faces: np.ndarray) -> np.ndarray:
    return np.array(sorted({v for f in np.flatnonzero(faces) for v in sheet.faces[f]}), dtype=int)


def bent_reverse(start: Sheet, moving: np.ndarray, front: np.ndarray, crease, final: dict, what: str):
    """(sheet, Path, tip) for the reverse fold of the tip `moving` (bool (f,), already split along the
    crease) with the wedges beside the crease bending. `front`: bool (f,), the faces of the half
    nearer the viewer (along crease.normal). `final`: the end's fold angles on `start`'s edges.
    The returned sheet is `start` with the wedges cut along their soft lines; the Path's
    targets are `final` carried over to it; `tip` marks its tip faces."""
    g = crease.normal
    pos = start.positions
    angles = start.settled_fold_angles()
    spine = [e for e, fs in start.edge_faces.items() if len(fs) == 2 and moving[fs[0]] and moving[fs[1]]
             and front[fs[0]] != front[fs[1]] and abs(abs(angles[e]) - 180.0) < 1e-6]
    if not spine:
        raise FoldError(f"{what}: the flap has no spine between its halves")
    i, j = spine[0]
    d = unit(pos[:, j] - pos[:, i])
    # V: where the crease line meets the spine line.
    tau = vec.lstsq2(np.array([crease.direction, -d]).T, pos[:, i] - crease.origin)
    v = crease.origin + tau[0] * crease.direction
    s = d if vec.mm(pos[:, _vertices(start, moving)].mean(axis=1) - v, d) > 0 else -d
    on_crease = crease.distance(pos) <= start.eps * 10
    crossed = [f for f in range(start.face_count) if moving[f] and sum(on_crease[k] for k in start.faces[f]) >= 2]
    toward = pos[:, _vertices(start, np.isin(np.arange(start.face_count), crossed))].mean(axis=1) - v
    w0 = crease.direction if vec.mm(toward, crease.direction) > 0 else -crease.direction
    alpha = float(np.arccos(np.clip(vec.mm(s, w0), -1.0, 1.0)))
    if not alpha < SOFT_ANGLE - 1e-6:
        raise FoldError(
            f"{what}: the crease is square to the flap's folded edge, so the tip would fold straight back along "
            "that edge, over the paper that has to bend; lean the crease toward the tip"
        )
    turn = float(np.sign(vec.mm(np.cross(s, w0), g)))  # turning s toward w0 about g has this sign
    soft = vec.mm(rotation_matrices(g, np.array([turn * SOFT_ANGLE]))[0], w0)

    # The wedges: each half's faces between the crease and the soft line, joined to the tip's
    # crease (cut along the soft line first, in those faces only).
    cut = unit(np.cross(g, soft))
    cut = cut if vec.mm(cut, w0) > 0 else -cut
    trial = split_faces(start, v, cut)
    ts, tmoving = trial.sheet, moving[trial.origin]
    rel = ts.positions - v[:, None]
    rel = rel - np.outer(g, vec.mm(g, rel))

    def in_wedge(f: int) -> bool:
        c = rel[:, list(ts.faces[f])].mean(axis=1)
        ang = np.arctan2(turn * (vec.mm(np.cross(w0, c), g)), vec.mm(w0, c))
        return -1e-9 <= ang <= SOFT_ANGLE + 1e-9

    allowed = np.array([not tmoving[f] and trial.side[f] >= 0 and in_wedge(f) for f in range(ts.face_count)])
    t_on = crease.distance(ts.positions) <= ts.eps * 10
    seeds = [f for (p, q), fs in ts.edge_faces.items() if len(fs) == 2 and t_on[p] and t_on[q]
             and tmoving[fs[0]] != tmoving[fs[1]] for f in fs if not tmoving[f]]
    wedge_trial = _components(ts, allowed, seeds)
    keys = {int(o) for o in trial.origin[wedge_trial]}
    result = split_faces(start, v, cut, only=keys)
    sheet = result.sheet
    tip = moving[result.origin]
    near = front[result.origin]
    wedge = np.array([int(o) in keys and int(sd) > 0 for o, sd in zip(result.origin, result.side)])
    on_soft = np.abs(vec.mm(cut, sheet.positions - v[:, None])) <= sheet.eps * 10
    for (p, q), fs in sheet.edge_faces.items():
        if len(fs) == 2 and not (tip[fs[0]] or tip[fs[1]]) and wedge[fs[0]] != wedge[fs[1]] and not (on_soft[p] and on_soft[q]):
            raise FoldError(
                f"{what}: the paper beside the crease is joined to the rest of the model away from where it "
                "could bend; rigid paper cannot open there to let the tip through"
            )
    groups = [(_vertices(sheet, wedge & near), "wedge", False), (_vertices(sheet, wedge & ~near), "wedge", True),
              (_vertices(sheet, tip & near), "tip", False), (_vertices(sheet, tip & ~near), "tip", True)]
    mirror = np.eye(3) - 2.0 * np.outer(g, g)
    base, home = sheet.positions, orthonormal_frame(w0, s)
    cos_a, cos_d = np.cos(alpha), np.cos(SOFT_ANGLE)
    w0_off = w0 - (vec.mm(w0, soft)) * soft

    # The end exactly: the wedges closed, each tip turned over its crease (a half turn about w0;
    # solving the cones there would leave a square root of rounding, ~1e-8, in the flat result).
    half_turn = 2.0 * np.outer(w0, w0) - np.eye(3)

    def at(t: float) -> np.ndarray:
        if t <= 0.0:
            return base.copy()
        if t >= 1.0:
            out = base.copy()
            for idx, kind, back in groups:
                if kind == "tip" and len(idx):
                    r = vec.mm(vec.mm(mirror, half_turn), mirror) if back else half_turn
                    out[:, idx] = vec.mm(r, base[:, idx] - v[:, None]) + v[:, None]
            return out
        phi = 2.0 * alpha * (1.0 - np.cos(np.pi * t)) / 2.0
        a = vec.mm(rotation_matrices(g, np.array([turn * phi]))[0], s)
        k = float(vec.mm(a, soft))
        den = 1.0 - k * k
        p_, q_ = (cos_a - cos_d * k) / den, (cos_d - cos_a * k) / den
        r_ = np.sqrt(max(1.0 - (p_ * p_ + q_ * q_ + 2.0 * p_ * q_ * k), 0.0) / den)
        lift = cross3(a, soft)
        u = p_ * a + q_ * soft + (r_ if vec.mm(lift, g) >= 0 else -r_) * lift  # the front's crease rises
        u_off = u - (vec.mm(u, soft)) * soft
        theta = np.arctan2(vec.mm(cross3(w0_off, u_off), soft), vec.mm(w0_off, u_off))
        turns = {"wedge": rotation_matrices(soft, np.array([theta]))[0], "tip": vec.mm(orthonormal_frame(u, a), home.T)}
        out = base.copy()
        for idx, kind, back in groups:
            if len(idx):
                r = vec.mm(vec.mm(mirror, turns[kind]), mirror) if back else turns[kind]
                out[:, idx] = vec.mm(r, base[:, idx] - v[:, None]) + v[:, None]
        return out

    def at_many(ts: np.ndarray) -> np.ndarray:
        """at(t) for every t of ts at once (T, 3, n): the same operations, the products and dot
        products stacked (vec's elementwise products, the same operations item by item), so
        each frame is at's bit for bit (tests/paper/test_reverse_bend.py compares them)."""
        ts = np.asarray(ts, dtype=float).reshape(-1)
        out = np.empty((len(ts),) + base.shape)
        inner = np.flatnonzero((ts > 0.0) & (ts < 1.0))
        for i in np.flatnonzero(~((ts > 0.0) & (ts < 1.0))).tolist():
            out[i] = at(float(ts[i]))
        if not len(inner):
            return out
        t = ts[inner]
        phi = 2.0 * alpha * (1.0 - np.cos(np.pi * t)) / 2.0
        a = vec.mm(rotation_matrices(g, turn * phi), s)  # (T, 3)
        k = _dots(a, np.broadcast_to(soft, a.shape))
        den = 1.0 - k * k
        p_, q_ = (cos_a - cos_d * k) / den, (cos_d - cos_a * k) / den
        r_ = np.sqrt(np.maximum(1.0 - (p_ * p_ + q_ * q_ + 2.0 * p_ * q_ * k), 0.0) / den)
        lift = _cross_rows(a, np.broadcast_to(soft, a.shape))
        sr = np.where(_dots(lift, np.broadcast_to(g, a.shape)) >= 0, r_, -r_)
        u = p_[:, None] * a + q_[:, None] * soft + sr[:, None] * lift
        u_off = u - _dots(u, np.broadcast_to(soft, a.shape))[:, None] * soft
        w0b = np.broadcast_to(w0_off, a.shape)
        theta = np.arctan2(_dots(_cross_rows(w0b, u_off), np.broadcast_to(soft, a.shape)), _dots(w0b, u_off))
        # orthonormal_frame(u, a) stacked: columns u, a made square to u, their cross product,
        # each a transposed (3, 3) view as np.array([...]).T makes it.
        e2 = a - _dots(a, u)[:, None] * u
        e2 = e2 / np.sqrt(_dots(e2, e2))[:, None]
        frame = np.swapaxes(np.stack([u, e2, _cross_rows(u, e2)], axis=1), 1, 2)
        turns = {"wedge": rotation_matrices(soft, theta), "tip": vec.mm(frame, home.T)}
        part = np.repeat(base[None], len(t), axis=0)
        for idx, kind, back in groups:
            if len(idx):
                r = vec.mm(vec.mm(mirror, turns[kind]), mirror) if back else turns[kind]
                part[:, :, idx] = vec.mm(r, base[:, idx] - v[:, None]) + v[:, None]
        out[inner] = part
        return out

    targets = {e: a for e, a in final.items() if e in sheet.edge_faces}
    return sheet, Path(at, targets, many=at_many), tip


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """cross3 of each row pair of (T, 3) arrays: the same products and differences."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)
