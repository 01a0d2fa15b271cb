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

from dataclasses import dataclass

import numpy as np

from . import vec
from ..errors import FoldError
from .folds import _components
from .geometry import cross3, orthonormal_frame, rotation_matrices, unit
from .keyed import Path
from .sheet import Sheet, _dots, edge_key
from .split import split_faces
from .tolerances import ON_LINE, SEAM_DEG

SOFT_ANGLE = np.pi / 2  # the soft line's angle from the crease, always inside (alpha, 180 - alpha)


def _vertices(sheet: Sheet, faces: np.ndarray) -> np.ndarray:
    return np.array(sorted({v for f in np.flatnonzero(faces) for v in sheet.faces[f]}), dtype=int)


@dataclass(frozen=True)
class _Bend:
    """Where the paper bends: V (where the crease meets the spine), the tip's spine direction s
    from V, the crease's direction w0 into the flap at alpha from s, and the soft line's
    direction; `turn` is the sign of turning s toward w0 about g, the model's normal."""

    g: np.ndarray
    v: np.ndarray
    s: np.ndarray
    w0: np.ndarray
    alpha: float
    turn: float
    soft: np.ndarray


def _bend_geometry(start: Sheet, moving: np.ndarray, front: np.ndarray, crease, what: str) -> _Bend:
    """Find V, the spine and crease directions and the soft line; refused where the flap has no
    spine or the crease is square to it."""
    g = crease.normal
    pos = start.positions
    angles = start.settled_fold_angles()
    spine = [e for e, fs in start.edge_faces.items() if len(fs) == 2 and moving[fs[0]] and moving[fs[1]]
             and front[fs[0]] != front[fs[1]] and abs(abs(angles[e]) - 180.0) < SEAM_DEG]
    if not spine:
        raise FoldError(f"{what}: the flap has no spine between its halves")
    i, j = spine[0]
    d = unit(pos[:, j] - pos[:, i])
    # V: where the crease line meets the spine line.
    tau = vec.lstsq2(np.array([crease.direction, -d]).T, pos[:, i] - crease.origin)
    v = crease.origin + tau[0] * crease.direction
    s = d if vec.mm(pos[:, _vertices(start, moving)].mean(axis=1) - v, d) > 0 else -d
    on_crease = crease.distance(pos) <= start.eps * ON_LINE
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
    return _Bend(g, v, s, w0, alpha, turn, soft)


def _cut_wedges(start: Sheet, moving: np.ndarray, front: np.ndarray, crease, bend: _Bend, what: str):
    """(sheet, groups, tip): `start` with the wedges (each half's faces between the crease and
    the soft line, joined to the tip's crease) cut along the soft line, in those faces only;
    groups are (vertices, "wedge" or "tip", on the back half) as the motion turns them. Refused
    where a wedge is joined to the rest away from the soft line."""
    g, v, w0, turn, soft = bend.g, bend.v, bend.w0, bend.turn, bend.soft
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
    t_on = crease.distance(ts.positions) <= ts.eps * ON_LINE
    seeds = [f for (p, q), fs in ts.edge_faces.items() if len(fs) == 2 and t_on[p] and t_on[q]
             and tmoving[fs[0]] != tmoving[fs[1]] for f in fs if not tmoving[f]]
    wedge_trial = _components(ts, allowed, seeds)
    keys = {int(o) for o in trial.origin[wedge_trial]}
    result = split_faces(start, v, cut, only=keys)
    sheet = result.sheet
    tip = moving[result.origin]
    near = front[result.origin]
    wedge = np.array([int(o) in keys and int(sd) > 0 for o, sd in zip(result.origin, result.side)])
    on_soft = np.abs(vec.mm(cut, sheet.positions - v[:, None])) <= sheet.eps * ON_LINE
    for (p, q), fs in sheet.edge_faces.items():
        if len(fs) == 2 and not (tip[fs[0]] or tip[fs[1]]) and wedge[fs[0]] != wedge[fs[1]] and not (on_soft[p] and on_soft[q]):
            raise FoldError(
                f"{what}: the paper beside the crease is joined to the rest of the model away from where it "
                "could bend; rigid paper cannot open there to let the tip through"
            )
    groups = [(_vertices(sheet, wedge & near), "wedge", False), (_vertices(sheet, wedge & ~near), "wedge", True),
              (_vertices(sheet, tip & near), "tip", False), (_vertices(sheet, tip & ~near), "tip", True)]
    return sheet, groups, tip


class _BendMotion:
    """The motion of the cut sheet: at(t) positions (3, n), at_many(ts) the same for many t at once
    (T, 3, n), bit for bit (tests/paper/test_reverse_bend.py compares them)."""

    def __init__(self, bend: _Bend, base: np.ndarray, groups):
        self.bend, self.base, self.groups = bend, base, groups
        self.mirror = np.eye(3) - 2.0 * np.outer(bend.g, bend.g)
        self.home = orthonormal_frame(bend.w0, bend.s)
        self.cos_a, self.cos_d = np.cos(bend.alpha), np.cos(SOFT_ANGLE)
        self.w0_off = bend.w0 - (vec.mm(bend.w0, bend.soft)) * bend.soft
        # The end exactly: the wedges closed, each tip turned over its crease (a half turn about w0;
        # solving the cones there would leave a square root of rounding, ~1e-8, in the flat result).
        self.half_turn = 2.0 * np.outer(bend.w0, bend.w0) - np.eye(3)

    def _place(self, out: np.ndarray, turns: dict) -> np.ndarray:
        """Turn each group of `out` (its last axis the vertices) about V by turns[its kind] (the
        back half's mirrored in the model's plane); kinds not in `turns` stay."""
        v, base = self.bend.v, self.base
        for idx, kind, back in self.groups:
            if kind in turns and len(idx):
                r = vec.mm(vec.mm(self.mirror, turns[kind]), self.mirror) if back else turns[kind]
                out[..., idx] = vec.mm(r, base[:, idx] - v[:, None]) + v[:, None]
        return out

    def at(self, t: float) -> np.ndarray:
        """Positions (3, n) at time t in [0, 1]."""
        b = self.bend
        if t <= 0.0:
            return self.base.copy()
        if t >= 1.0:
            return self._place(self.base.copy(), {"tip": self.half_turn})
        phi = 2.0 * b.alpha * (1.0 - np.cos(np.pi * t)) / 2.0
        a = vec.mm(rotation_matrices(b.g, np.array([b.turn * phi]))[0], b.s)
        k = float(vec.mm(a, b.soft))
        den = 1.0 - k * k
        p_, q_ = (self.cos_a - self.cos_d * k) / den, (self.cos_d - self.cos_a * k) / den
        r_ = np.sqrt(max(1.0 - (p_ * p_ + q_ * q_ + 2.0 * p_ * q_ * k), 0.0) / den)
        lift = cross3(a, b.soft)
        u = p_ * a + q_ * b.soft + (r_ if vec.mm(lift, b.g) >= 0 else -r_) * lift  # the front's crease rises
        u_off = u - (vec.mm(u, b.soft)) * b.soft
        theta = np.arctan2(vec.mm(cross3(self.w0_off, u_off), b.soft), vec.mm(self.w0_off, u_off))
        turns = {"wedge": rotation_matrices(b.soft, np.array([theta]))[0], "tip": vec.mm(orthonormal_frame(u, a), self.home.T)}
        return self._place(self.base.copy(), turns)

    def at_many(self, ts: np.ndarray) -> np.ndarray:
        """at(t) for every t of ts at once (T, 3, n): the same operations, the products and dot
        products stacked (vec's elementwise products, the same operations item by item), so
        each frame is at's bit for bit (tests/paper/test_reverse_bend.py compares them)."""
        b, base = self.bend, self.base
        ts = np.asarray(ts, dtype=float).reshape(-1)
        out = np.empty((len(ts),) + base.shape)
        inner = np.flatnonzero((ts > 0.0) & (ts < 1.0))
        for i in np.flatnonzero(~((ts > 0.0) & (ts < 1.0))).tolist():
            out[i] = self.at(float(ts[i]))
        if not len(inner):
            return out
        t = ts[inner]
        phi = 2.0 * b.alpha * (1.0 - np.cos(np.pi * t)) / 2.0
        a = vec.mm(rotation_matrices(b.g, b.turn * phi), b.s)  # (T, 3)
        soft = np.broadcast_to(b.soft, a.shape)
        k = _dots(a, soft)
        den = 1.0 - k * k
        p_, q_ = (self.cos_a - self.cos_d * k) / den, (self.cos_d - self.cos_a * k) / den
        r_ = np.sqrt(np.maximum(1.0 - (p_ * p_ + q_ * q_ + 2.0 * p_ * q_ * k), 0.0) / den)
        lift = _cross_rows(a, soft)
        sr = np.where(_dots(lift, np.broadcast_to(b.g, a.shape)) >= 0, r_, -r_)
        u = p_[:, None] * a + q_[:, None] * b.soft + sr[:, None] * lift
        u_off = u - _dots(u, soft)[:, None] * b.soft
        w0b = np.broadcast_to(self.w0_off, a.shape)
        theta = np.arctan2(_dots(_cross_rows(w0b, u_off), soft), _dots(w0b, u_off))
        # orthonormal_frame(u, a) stacked: columns u, a made square to u, their cross product,
        # each a transposed (3, 3) view as np.array([...]).T makes it.
        e2 = a - _dots(a, u)[:, None] * u
        e2 = e2 / np.sqrt(_dots(e2, e2))[:, None]
        frame = np.swapaxes(np.stack([u, e2, _cross_rows(u, e2)], axis=1), 1, 2)
        turns = {"wedge": rotation_matrices(b.soft, theta), "tip": vec.mm(frame, self.home.T)}
        out[inner] = self._place(np.repeat(base[None], len(t), axis=0), turns)
        return out


def bent_reverse(start: Sheet, moving: np.ndarray, front: np.ndarray, crease, final: dict, what: str):
    """(sheet, Path, tip) for the reverse fold of the tip `moving` (bool (f,), already split along the
    crease) with the wedges beside the crease bending. `front`: bool (f,), the faces of the half
    nearer the viewer (along crease.normal). `final`: the end's fold angles on `start`'s edges.
    The returned sheet is `start` with the wedges cut along their soft lines; the Path's
    targets are `final` carried over to it; `tip` marks its tip faces."""
    bend = _bend_geometry(start, moving, front, crease, what)
    sheet, groups, tip = _cut_wedges(start, moving, front, crease, bend, what)
    motion = _BendMotion(bend, sheet.positions, groups)
    targets = {e: a for e, a in final.items() if e in sheet.edge_faces}
    return sheet, Path(motion.at, targets, many=motion.at_many), tip


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """cross3 of each row pair of (T, 3) arrays: the same products and differences."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)
