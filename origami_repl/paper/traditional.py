"""The traditional compound folds by name: inside and outside reverse folds, the squash fold.

Each is (1) the faces its creases cross split along them, only in the layers of the flap
concerned, (2) a target fold angle for every affected edge, worked out from what the fold does to
the flap, and (3) the collapse machinery (keyed.py) to reach it: end state by forward kinematics,
Maekawa's count, a Newton-solved motion in which the paper never stretches, the layer order read
off a frame just before the end.

Reverse folds. The tip beyond the crease is mirrored in the plane through the crease standing
square to the paper, so every fold inside the tip changes sign (its spine: valley -> mountain) and
each layer creases on the line by 180 degrees: inward (between the layers) for an inside reverse
fold, outward (around them) for an outside one. With rigid faces the tip cannot turn inside out
while the flap stays closed: where the crease meets the spine four creases meet, two of them in
one line, and such a vertex only passes from one folded mode to the other through the flat state.
So the motion has two keys, as a person's fingers do it: the flap opens flat at the crease, then
closes with the tip reversed; every vertex off the fixed face is solved in both legs and the
flap's base returns to its place. On a plain two-layer flap both legs are known in closed form
instead, and the corner where the crease meets the spine decides whether the tip can go inside
or outside (reverse_path.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Mapping, NamedTuple

import numpy as np

from ..errors import FoldError
from . import track_jit, vec
from .folds import FoldSpec, _components, _lighter_side, _touching, resolve_crease
from .compound import vertex_of
from .geometry import orthonormal_frame, unit, viewer_facing
from .collapse import FoldKinematics
from .keyed import Path, keyed_fold
from .motion import Step
from .points import PaperPoint, lookup, position
from .reverse_bend import bent_reverse
from .reverse_path import check_layers_told, check_reverse_sense, flap_corner, reverse_keys, wrong_sense
from .sheet import Sheet, _dots, edge_key
from .split import split_faces
from .tolerances import ON_LINE, SEAM_DEG

FLAT = 180.0


def _touching_span(sheet: Sheet, crease, span) -> np.ndarray:
    """bool (f,): faces with an edge on the crease line between the two points of `span` (3,)
    each: the flap the crease is drawn across, not every flap its line runs on into."""
    on_line = crease.distance(sheet.positions) <= sheet.eps * ON_LINE
    along = vec.mm(crease.direction, sheet.positions - crease.origin[:, None])
    lo, hi = sorted(float(vec.mm(crease.direction, x - crease.origin)) for x in span)
    tol = sheet.eps * ON_LINE
    inside = (along >= lo - tol) & (along <= hi + tol)
    out = np.zeros(sheet.face_count, dtype=bool)
    for (i, j), fs in sheet.edge_faces.items():
        if on_line[i] and on_line[j] and inside[i] and inside[j]:
            out[list(fs)] = True
    return out


def _split_flap(sheet: Sheet, origin, cut_normal, crease, what: str, span=None):
    """Split the layers the crease crosses; (sheet, moving faces bool) for the side cut_normal
    points to, the faces joined to the crease on that side (with `span`, to the crease between
    those two points)."""
    trial = split_faces(sheet, origin, cut_normal)
    plus = trial.side > 0
    touching = _touching(trial.sheet, crease) if span is None else _touching_span(trial.sheet, crease, span)
    seeds = list(np.flatnonzero(touching & plus))
    chosen = _components(trial.sheet, plus, seeds)
    if not chosen.any() or not (trial.side < 0).any():
        raise FoldError(f"the crease of {what} does not cross the paper")
    keys = {int(o) for o in trial.origin[chosen]}
    result = split_faces(sheet, origin, cut_normal, only=keys)
    start = result.sheet
    moving = np.array([int(o) in keys and int(s) > 0 for o, s in zip(result.origin, result.side)])
    on_line = crease.distance(start.positions) <= start.eps * ON_LINE
    for (i, j), fs in start.edge_faces.items():
        if len(fs) == 2 and moving[fs[0]] != moving[fs[1]] and not (on_line[i] and on_line[j]):
            raise FoldError(
                f"{what} would tear the paper: the tip is joined to the rest away from the crease; choose another crease"
            )
    return start, moving, on_line


def _world_height(sheet: Sheet, g: np.ndarray) -> np.ndarray:
    """(f,) each face's stacking offset along the direction g (layers.py keeps it per face)."""
    return sheet.layer * vec.snap_parallel(vec.mm(sheet.face_normals, g))


@dataclass
class _ReverseFlap:
    """What every reverse-fold strategy works from: the flap split along the crease, the tip's
    two halves, and the fold angles of the flap opened flat (`opened`) and reversed (`final`)."""

    start: Sheet
    points: Mapping[str, PaperPoint]
    crease: object
    inside: bool
    what: str
    moving: np.ndarray  # bool (f,): the tip
    on_line: np.ndarray  # bool (n,): the vertices on the crease
    angles: dict
    half: dict  # face -> the side (+1, -1) of the tip's middle it lies on
    final: dict
    opened: dict
    inner: bool  # folds inside one half of the tip (a narrowed flap's layers)
    root: int
    corner: object  # where the crease meets the spine (reverse_path.flap_corner)

    @cached_property
    def _book(self):
        """(_book_opening's result, None), or (None, the FoldError it raised)."""
        try:
            return _book_opening(self.start, self.moving, self.half, self.on_line, self.angles, self.root, self.what), None
        except FoldError as e:
            return None, e

    def book_opening(self):
        """_book_opening of this flap (computed once), raising what it raised."""
        result, error = self._book
        if error is not None:
            raise error
        return result

    @property
    def wrapped_spine(self) -> bool:
        """The model cannot open about the flap's spine like a book."""
        return isinstance(self._book[1], _WrappedSpine)


def _reverse_flap(sheet: Sheet, points, a: str, b: str, inside: bool, what: str) -> _ReverseFlap:
    """Split the flap along the crease through A and B and work out the target fold angles of
    the tip opened flat and reversed, and the corner where the crease meets the spine; refused
    where the crease crosses no spine."""
    crease, _ = resolve_crease(sheet, points, FoldSpec("parallel", a, b))
    cut = unit(np.cross(crease.normal, crease.direction))
    cut = cut * _lighter_side(sheet, crease, cut)
    span = [position(sheet, lookup(points, n)) for n in (a, b)]
    start, moving, on_line = _split_flap(sheet, crease.origin, cut, crease, what, span)
    angles = start.settled_fold_angles()
    g = crease.normal
    normals = start.face_normals
    height = _world_height(start, g)
    crossed = [f for f in range(start.face_count) if any(on_line[v] for v in start.faces[f]) and
               sum(on_line[v] for v in start.faces[f]) >= 2]
    # The halves part between the two middle layers of the tip at the crease (a mean of the
    # heights would not: after earlier folds the layers are not evenly spaced).
    levels = np.sort(height[[f for f in crossed if moving[f]]])
    k = len(levels) // 2
    mid = float(np.mean(height[crossed])) if len(levels) % 2 else float(levels[k - 1] + levels[k]) / 2.0
    half = {f: np.sign(mid - height[f]) for f in range(start.face_count)}
    final: dict[tuple[int, int], float] = {}
    opened: dict[tuple[int, int], float] = {}
    crease_vertices = set()
    inner = False
    for e, fs in start.edge_faces.items():
        if len(fs) != 2:
            continue
        m0, m1 = moving[fs[0]], moving[fs[1]]
        if m0 and m1 and abs(angles[e]) > SEAM_DEG:
            if half[fs[0]] != half[fs[1]]:
                final[e] = -angles[e]  # the spine: the halves' tips pass each other, it changes sense
                opened[e] = 0.0
            else:
                # A fold within one half turns over with it, rigidly, and keeps its sense.
                final[e] = angles[e]
                opened[e] = 0.0
                inner = True
        elif m0 != m1 and on_line[e[0]] and on_line[e[1]]:
            still = fs[0] if not m0 else fs[1]
            side = np.sign(mid - height[still])
            if side == 0:
                raise FoldError(f"{what}: the flap has a middle layer; it has no inside to reverse into")
            w = side * g if inside else -side * g  # where this layer's tip goes
            final[e] = FLAT if vec.mm(normals[still], w) > 0 else -FLAT
            opened[e] = 0.0
            crease_vertices.update(e)
    # The flap opens flat where the crease meets its spine, so the tip can turn inside out.
    for e, fs in start.edge_faces.items():
        if len(fs) == 2 and e not in final and _is_flat_fold(angles[e]) and (e[0] in crease_vertices or e[1] in crease_vertices):
            opened[e] = 0.0
            final[e] = angles[e]
    if not any(_is_flat_fold(angles[e]) for e in opened):
        raise FoldError(f"{what}: the crease crosses no folded edge; a reverse fold needs a flap with a spine")
    root = _root(start, ~moving)
    corner = flap_corner(start, moving, half, crease, root, what)
    return _ReverseFlap(start, points, crease, inside, what, moving, on_line, angles, half, final, opened, inner, root, corner)


def _is_flat_fold(angle: float) -> bool:
    """The edge is folded flat (a fold angle of +-180 degrees)."""
    return abs(abs(angle) - FLAT) < SEAM_DEG


def _check_sense(flap: _ReverseFlap, name: str) -> None:
    """Refuse a tip that cannot go the way asked: the corner where the crease meets the spine
    decides whether it goes inside or outside (reverse_path.py)."""
    if flap.inner and flap.inside and wrong_sense(flap.corner, flap.inside):
        _refuse_leaning_back_on_a_wrapped_spine(flap.start, flap.moving, flap.half, flap.on_line, flap.angles,
                                                flap.root, flap.what, flap.corner)
    check_reverse_sense(flap.corner, flap.inside, flap.what, name)


class _ReverseStrategy:
    """One way to make a reverse fold: `applies(flap)` says whether it fits the flap, `build`
    makes the Step; `info` is added to the step's info after the crease's name."""

    info: dict = {}

    @staticmethod
    def applies(flap: _ReverseFlap) -> bool:
        raise NotImplementedError

    @staticmethod
    def build(flap: _ReverseFlap, frames: int, text: str) -> Step:
        raise NotImplementedError


class _PlainReverse(_ReverseStrategy):
    """A plain flap (no folds inside its halves): the tip goes the way the corner allows and the
    motion is known in closed form (reverse_path.py); where the spine line runs on through the
    model, Newton's two legs (opened, final) try instead."""

    @staticmethod
    def applies(flap: _ReverseFlap) -> bool:
        return not flap.inner

    @staticmethod
    def build(flap: _ReverseFlap, frames: int, text: str) -> Step:
        start, what = flap.start, flap.what
        try:
            held = flap.book_opening()[1]
        except FoldError:
            held = None  # the spine line runs on through the model: only Newton's legs can try
        keys = ([flap.opened, flap.final] if held is None else
                reverse_keys(start, flap.moving, held, flap.corner, flap.inside, flap.opened, flap.final, flap.root, what))
        step = keyed_fold(start, flap.points, keys, flap.root, frames, text, "reverse", what)
        check_layers_told(step, flap.corner, what)
        return step


class _BookReverse(_ReverseStrategy):
    """A narrowed flap: its halves hold folds of their own, and the spine between them runs on
    up through the model. Rigid faces open that spine flat only by opening the whole model about
    it, like a book, every layer keeping its own folds; the tip, opened with it, turns over and
    the book closes on it."""

    @staticmethod
    def applies(flap: _ReverseFlap) -> bool:
        return flap.inner and not flap.wrapped_spine

    @staticmethod
    def build(flap: _ReverseFlap, frames: int, text: str) -> Step:
        start, root, final, what = flap.start, flap.root, flap.final, flap.what
        book, part, x0, d = flap.book_opening()
        kin = FoldKinematics(start, root, {e: book[e] - flap.angles[e] for e in book})
        opened_at = kin.positions_at(1.0)[0]
        opened_sheet = Sheet(start.size, start.paper, opened_at, start.faces, start.layer, start.creases)
        closed = FoldKinematics(opened_sheet, root, {e: final[e] - v for e, v in opened_sheet.settled_fold_angles().items() if e in final})
        end, disagreement = closed.positions_at(1.0)
        if disagreement > start.eps * 1e3:
            raise FoldError(f"{what}: the paper cannot take the fold angles asked for (it would tear or stretch)")
        pose = _closing(start, opened_at, kin.positions_at(0.5)[0], flap.moving, part, root, flap.crease, flap.inside, x0, d)
        keys = [book, Path(lambda t: end if t >= 1.0 else (opened_at if t <= 0.0 else pose(FLAT * (1.0 - np.cos(np.pi * t)) / 2.0)), final)]
        return keyed_fold(start, flap.points, keys, root, frames, text, "reverse", what)


class _BentReverse(_ReverseStrategy):
    """A narrowed flap whose model cannot open about the spine (its layers wrap that line): the
    paper bends beside the crease instead (reverse_bend.py), for inside reverse folds only."""

    info = {"bends": True}

    @staticmethod
    def applies(flap: _ReverseFlap) -> bool:
        return flap.inner and flap.wrapped_spine

    @staticmethod
    def build(flap: _ReverseFlap, frames: int, text: str) -> Step:
        if not flap.inside:
            raise FoldError(
                f"{flap._book[1]}; the paper could bend beside the crease instead, but that is built for inside reverse folds only"
            ) from None
        start = flap.start
        front = np.array([flap.half[f] < 0 for f in range(start.face_count)])
        bent, path, tip = bent_reverse(start, flap.moving, front, flap.crease, flap.final, flap.what)
        return keyed_fold(bent, flap.points, [path], _root(bent, ~tip), frames, text, "reverse", flap.what)


_REVERSE_STRATEGIES = (_PlainReverse, _BookReverse, _BentReverse)


def reverse_fold(
    sheet: Sheet, points: Mapping[str, PaperPoint], a: str, b: str, inside: bool, frames: int, text: str = ""
) -> Step:
    """`reverse inside|outside A B`: the tip beyond the crease through A and B (on the flap,
    across both its layers) is reversed into (inside) or around (outside) the flap. The tip is
    the side of the crease holding less paper."""
    what = f"the {'inside' if inside else 'outside'} reverse fold along {a}{b}"
    flap = _reverse_flap(sheet, points, a, b, inside, what)
    _check_sense(flap, f"{a}{b}")
    strategy = next(s for s in _REVERSE_STRATEGIES if s.applies(flap))
    step = strategy.build(flap, frames, text)
    step.info.update(crease=f"{a}{b}", **strategy.info)
    return step


def _refuse_leaning_back_on_a_wrapped_spine(start, moving, half, on_line, angles, root, what, corner) -> None:
    """An inside reverse fold whose crease leans back (it takes only an outside one): where the
    spine runs on into the model, the outside fold cannot be made either (only inside folds
    bend the paper beside the crease), so say what does work instead of suggesting `reverse
    outside`. Returns where the model opens flat (the sense check then refuses as usual)."""
    try:
        _book_opening(start, moving, half, on_line, angles, root, what)
    except _WrappedSpine as e:
        angle = f"{corner.beta:.1f}".rstrip("0").rstrip(".")
        why = str(e).removeprefix(f"{what}: ").split(";")[0]  # "the flap's spine runs on ..."
        raise FoldError(
            f"{what}: the crease meets the flap's folded edge at {angle} degrees on the body's side, under 90, so "
            "the reversed tip would stick out past that folded edge, which takes an outside reverse fold; but "
            f"{why}, and there the paper can only bend beside the crease for an inside reverse fold. Lean the "
            "crease toward the tip instead (over 90 degrees to the folded edge on the body's side)"
        ) from None
    except FoldError:
        return


class _WrappedSpine(FoldError):
    """The model cannot open about the flap's spine like a book (its layers wrap that line, or
    the line does not part it in two)."""


def _book_opening(start: Sheet, moving, half, on_line, angles, root: int, what: str) -> dict:
    """Fold angles of the model opened flat about the flap's spine line: the flat folds lying on
    that line between the tip's two halves (and every layer joined to them across it) open, the
    rest keep theirs. Refused unless the line parts the model in two."""
    spine = [e for e, fs in start.edge_faces.items() if len(fs) == 2 and moving[fs[0]] and moving[fs[1]]
             and half[fs[0]] != half[fs[1]] and _is_flat_fold(angles[e])]
    if not spine:
        raise FoldError(f"{what}: the flap has no spine between its halves")
    i, j = spine[0]
    x0 = start.positions[:, i]
    d = unit(start.positions[:, j] - x0)
    rel = start.positions - x0[:, None]
    on_spine = vec.lnorm(rel - np.outer(d, vec.mm(d, rel)), axis=0) <= start.eps * ON_LINE
    hinge = {e for e, fs in start.edge_faces.items() if len(fs) == 2 and on_spine[e[0]] and on_spine[e[1]]
             and _is_flat_fold(angles[e])}
    neighbours: dict[int, list[int]] = {}
    for e, fs in start.edge_faces.items():
        if len(fs) == 2 and e not in hinge:
            neighbours.setdefault(fs[0], []).append(fs[1])
            neighbours.setdefault(fs[1], []).append(fs[0])
    comp = -np.ones(start.face_count, dtype=int)
    for seed in range(start.face_count):
        if comp[seed] >= 0:
            continue
        stack = [seed]
        while stack:
            f = stack.pop()
            if comp[f] >= 0:
                continue
            comp[f] = seed
            stack.extend(g for g in neighbours.get(f, []) if comp[g] < 0)
    parts = set(int(c) for c in comp)
    if len(parts) != 2:
        raise _WrappedSpine(f"{what}: the flap's spine does not part the model in two; it cannot open to let the tip through")
    held = comp == comp[root]
    # The half that turns must lie on one side of the spine line: one lying on both (the bird
    # base's front layers round two legs' spines on one line) would have to pass through the rest.
    n = start.face_normals[root]
    across = vec.mm(np.cross(n, d), rel)
    turning = sorted({v for f in np.flatnonzero(~held) for v in start.faces[f]})
    if across[turning].min() < -start.eps * ON_LINE and across[turning].max() > start.eps * ON_LINE:
        raise _WrappedSpine(
            f"{what}: the flap's spine runs on through the model, whose layers wrap that line on both sides; "
            "rigid paper cannot open there to let the tip through"
        )
    opened = {e: 0.0 for e in hinge if comp[start.edge_faces[e][0]] != comp[start.edge_faces[e][1]]}
    return opened, held, x0, d


def _closing(sheet: Sheet, opened: np.ndarray, half_open: np.ndarray, moving, held, root: int, crease, inside: bool, x0, d):
    """pose(psi): positions (3, n) of the opened book closed again by psi degrees with the tip
    reversed: the half holding the fixed face stays, the other turns back about the spine line;
    each half's tip turns about its crease so that the tip's spine, where the halves' tips meet,
    keeps its angle to both creases (the one rigid way: a degree-4 vertex's other mode)."""
    from .geometry import rotation_matrices

    n0 = sheet.face_normals[root]
    verts = lambda faces: sorted({v for f in np.flatnonzero(faces) for v in sheet.faces[f]})
    # The crease meets the spine line at V (the crease of the held half lies where it was).
    a, u = crease.origin, crease.direction
    m = np.array([u, -d]).T
    tau = vec.lstsq2(m, x0 - a)
    v = a + tau[0] * u
    centre = lambda faces, pos: pos[:, verts(faces)].mean(axis=1)
    tip_c = centre(moving, opened)
    b = d if vec.mm(tip_c - v, d) < 0 else -d  # along the spine away from the tip
    perp = lambda x: (x - v) - (vec.mm(x - v, b)) * b
    xdir = unit(perp(centre(held & ~moving, opened)))
    cx0 = u if vec.mm(u, xdir) > 0 else -u
    cy0 = 2 * (vec.mm(cx0, b)) * b - cx0
    t0 = -b
    cosb = float(vec.mm(cx0, t0))
    y_half = unit(perp(centre(~held & ~moving, half_open)))
    y_open = -xdir
    rot = lambda ang: rotation_matrices(b, np.array([np.radians(ang)]))[0]
    sign = 1.0 if vec.mm(vec.mm(rot(90.0), y_open), y_half) > vec.mm(vec.mm(rot(-90.0), y_open), y_half) else -1.0

    groups = [(held & ~moving, None), (held & moving, "x"), (~held & ~moving, "ybody"), (~held & moving, "y")]
    def pose(psi: float) -> np.ndarray:
        r = rot(sign * psi)
        cx, cy = cx0, vec.mm(r, cy0)
        k = float(vec.mm(cx, cy))
        alpha = cosb / (1.0 + k)
        w = np.cross(cx, cy)
        rest = 1.0 - vec.mm(alpha * cx + alpha * cy, alpha * cx + alpha * cy)
        delta = np.sqrt(max(rest, 0.0)) / vec.lnorm(w)
        mid = unit(xdir + vec.mm(r, y_open))
        roots = [alpha * (cx + cy) + s * delta * w for s in (1.0, -1.0)]
        t = max(roots, key=lambda x: (vec.mm(x, mid)) * (1.0 if inside else -1.0))
        pos = opened.copy()
        for faces, kind in groups:
            idx = verts(faces)
            if kind is None or not idx:
                continue
            if kind == "ybody":
                q = r
            elif kind == "x":
                q = vec.mm(orthonormal_frame(cx, t), orthonormal_frame(cx0, t0).T)
            else:
                q = vec.mm(orthonormal_frame(cy, t), orthonormal_frame(cy0, t0).T)
            pos[:, idx] = vec.mm(q, opened[:, idx] - v[:, None]) + v[:, None]
        return pos

    return pose


def _root(sheet: Sheet, allowed: np.ndarray) -> int:
    """The face held still: the largest allowed face, the lowest one on a tie (the table's)."""
    z = _world_height(sheet, np.array([0.0, 0.0, 1.0]))
    return max(np.flatnonzero(allowed), key=lambda f: (round(float(sheet.face_areas[f]), 6), -z[f], -f))


def _flat_layer(sheet: Sheet, seed: int) -> np.ndarray:
    """bool (f,): the faces joined to `seed` by edges lying unfolded (one layer of a flap)."""
    angles = sheet.settled_fold_angles()
    out = np.zeros(sheet.face_count, dtype=bool)
    stack = [seed]
    while stack:
        f = stack.pop()
        if out[f]:
            continue
        out[f] = True
        for e in zip(sheet.faces[f], sheet.faces[f][1:] + sheet.faces[f][:1]):
            fs = sheet.edge_faces[edge_key(*e)]
            if len(fs) == 2 and abs(angles[edge_key(*e)]) < SEAM_DEG:
                stack.extend(g for g in fs if not out[g])
    return out


def _wedge(sheet: Sheet, faces: np.ndarray, c: np.ndarray, r0: np.ndarray, r1: np.ndarray, g: np.ndarray) -> np.ndarray:
    """bool (f,): faces of `faces` whose centre lies in the angle from ray r0 to ray r1 about c
    (both rays from c, in the plane with normal g; the angle is the one under 180 degrees)."""
    out = np.zeros(sheet.face_count, dtype=bool)
    turn = np.sign(vec.mm(np.cross(r0, r1), g))
    for f in np.flatnonzero(faces):
        m = sheet.positions[:, list(sheet.faces[f])].mean(axis=1) - c
        out[f] = np.sign(vec.mm(np.cross(r0, m), g)) == turn and np.sign(vec.mm(np.cross(m, r1), g)) == turn
    return out


def squash_fold(sheet: Sheet, points: Mapping[str, PaperPoint], p: str, q: str, frames: int, text: str = "") -> Step:
    """`squash P Q`: the two-layer flap whose spine (folded edge) ends at P is opened and pressed
    flat so that P lands on Q, symmetrically about the spine's new line CQ. C, the point that
    stays, is where the spine meets the perpendicular bisector of P and Q (|CP| = |CQ|).

    Seen from C the spine ray s (to P), the bisector ray b and the new spine ray h (to Q) fan
    out: the upper layer's wedges s..b and b..h turn over about h (creasing along b and h), the
    lower layer's wedge s..b folds onto b..h along b, and the spine opens flat."""
    what = f"the squash fold of {p} onto {q}"
    xp, xq = position(sheet, lookup(points, p)), position(sheet, lookup(points, q))
    vp = vertex_of(sheet, points, p)
    angles = sheet.settled_fold_angles()
    spines = [e for e in sheet.edge_faces if vp in e and len(sheet.edge_faces[e]) == 2 and abs(abs(angles[e]) - FLAT) < SEAM_DEG]
    if len(spines) != 1:
        raise FoldError(f"{what}: {p} must be the end of a flap's folded edge (its spine)", subject=p)
    (spine,) = spines
    other = spine[0] if spine[1] == vp else spine[1]
    d = unit(sheet.positions[:, other] - xp)
    pq = xq - xp
    if abs(vec.mm(d, pq)) <= sheet.eps:
        raise FoldError(f"{what}: {q} is not on the side the spine runs to; P cannot land there", subject=q)
    c = xp + d * (vec.mm(pq, pq)) / (2.0 * (vec.mm(d, pq)))
    fa, fb = sheet.edge_faces[spine]
    g = viewer_facing(sheet.face_normals[fa])
    height = _world_height(sheet, g)
    top, bottom = (fa, fb) if height[fa] > height[fb] else (fb, fa)
    u = g if height[top] > height[bottom] else -g  # from the lower layer toward the upper
    rs, rh = unit(xp - c), unit(xq - c)
    rb = unit(rs + rh)
    # Split the upper layer along b and h, the lower along b (rays from C only).
    start = sheet
    for ray, layer_face in ((rb, top), (rh, top), (rb, bottom)):
        start = _split_ray(start, c, ray, g, _flat_layer(start, _face_at(start, sheet, layer_face)))
    fa2 = _face_at(start, sheet, top)
    fb2 = _face_at(start, sheet, bottom)
    up_layer, low_layer = _flat_layer(start, fa2), _flat_layer(start, fb2)
    w1_up = _wedge(start, up_layer, c, rs, rb, g)
    w2_up = _wedge(start, up_layer, c, rb, rh, g)
    w1_low = _wedge(start, low_layer, c, rs, rb, g)
    ang = start.settled_fold_angles()
    normals = start.face_normals
    on = lambda e, ray: all(vec.lnorm(np.cross(start.positions[:, v] - c, ray)) <= start.eps * ON_LINE and vec.mm(start.positions[:, v] - c, ray) >= -start.eps for v in e)
    final: dict = {}
    b_up = []
    for e, fs in start.edge_faces.items():
        if len(fs) != 2:
            continue
        f0, f1 = fs
        if on(e, rs) and abs(abs(ang[e]) - FLAT) < SEAM_DEG and {bool(up_layer[f0]), bool(up_layer[f1])} == {True, False}:
            final[e] = 0.0  # the spine opens
        elif on(e, rb) and low_layer[f0] and low_layer[f1] and w1_low[f0] != w1_low[f1]:
            still = f0 if not w1_low[f0] else f1
            final[e] = FLAT if vec.mm(normals[still], u) > 0 else -FLAT
        elif on(e, rh) and up_layer[f0] and up_layer[f1] and w2_up[f0] != w2_up[f1]:
            still = f0 if not w2_up[f0] else f1
            final[e] = FLAT if vec.mm(normals[still], u) > 0 else -FLAT
        elif on(e, rh) and w2_up[f0] != w2_up[f1] and abs(abs(ang[e]) - FLAT) < SEAM_DEG:
            # The flap is hinged here (it was folded over along h): its upper layer's wedge
            # turns back over the hinge and lies flat beside the paper it was folded from.
            final[e] = 0.0
        elif on(e, rb) and up_layer[f0] and up_layer[f1] and w1_up[f0] != w1_up[f1]:
            b_up.append(e)
    if not b_up or not any(v == 0.0 for v in final.values()):
        raise FoldError(f"{what}: the creases do not cross the flap's two layers")
    # The upper layer's bisector crease takes the sense that lets the creases at C lie flat.
    vc = [v for v in range(start.vertex_count) if vec.lnorm(start.positions[:, v] - c) <= start.eps * ON_LINE]
    for sense in (FLAT, -FLAT):
        trial = {**final, **{e: sense for e in b_up}}
        merged = {**ang, **trial}
        at_c = [a for e, a in merged.items() if vc and vc[0] in e and abs(abs(a) - FLAT) < SEAM_DEG]
        if abs(sum(1 for a in at_c if a > 0) - sum(1 for a in at_c if a < 0)) == 2:
            final = trial
            break
    else:
        raise FoldError(f"{what}: the creases at the squash's corner cannot lie flat")
    moving = w1_up | w2_up | w1_low
    root = _root(start, ~moving)
    step = keyed_fold(start, points, [final], root, frames, text, "squash", what)
    step.info.update(crease=f"{p}{q}")
    return step


def _face_at(new: Sheet, old: Sheet, f: int) -> int:
    """A face of `new` (split from `old`) lying inside old face f: the one holding the old
    face's first corner whose paper centre lies inside the old face (faces are convex)."""
    poly = old.paper[list(old.faces[f])]
    first = old.faces[f][0]

    def inside(k: int) -> bool:
        m = new.paper[list(new.faces[k])].mean(axis=0)
        d = np.roll(poly, -1, axis=0) - poly
        cross = d[:, 0] * (m[1] - poly[:, 1]) - d[:, 1] * (m[0] - poly[:, 0])
        return bool((cross > 0).all() or (cross < 0).all())

    found = [k for k in range(new.face_count) if inside(k)]
    with_corner = [k for k in found if first in new.faces[k]]
    return (with_corner or found)[0]


def _split_ray(sheet: Sheet, c, ray, g, layer: np.ndarray) -> Sheet:
    """Split faces of `layer` along the ray from c (only faces ahead of c along the ray)."""
    normal = unit(np.cross(g, ray))
    only = set()
    for f in np.flatnonzero(layer):
        ahead = [vec.mm(sheet.positions[:, v] - c, ray) for v in sheet.faces[f]]
        if min(ahead) >= -sheet.eps * ON_LINE:
            only.add(int(f))
    return split_faces(sheet, c, normal, only=only).sheet


def _merge_coincident(sheet: Sheet) -> Sheet:
    """The sheet with vertices at one paper point made one (a crease split in one layer and then
    in the layer folded against it adds the point where they meet twice)."""
    n = sheet.vertex_count
    keep = np.arange(n)
    for v in range(n):
        d = vec.lnorm(sheet.paper[:v] - sheet.paper[v], axis=1) if v else np.array([])
        close = np.flatnonzero(d <= sheet.eps)
        if close.size:
            keep[v] = keep[close[0]]
    used = sorted(set(int(k) for k in keep))
    if len(used) == n:
        return sheet
    new_id = {old: i for i, old in enumerate(used)}
    remap = [new_id[int(keep[v])] for v in range(n)]
    faces = []
    for cyc in sheet.faces:
        out = []
        for v in cyc:
            if not out or out[-1] != remap[v]:
                out.append(remap[v])
        faces.append(tuple(out))
    creases = {edge_key(remap[i], remap[j]): s for (i, j), s in sheet.creases.items()}
    # A face that kept an edge whose middle is now a vertex of its neighbour takes that vertex.
    faces = [_with_points_on_edges(sheet.paper[used], cyc, sheet.eps) for cyc in faces]
    return Sheet(sheet.size, sheet.paper[used], sheet.positions[:, used], tuple(faces), sheet.layer, creases)


def _with_points_on_edges(paper: np.ndarray, cyc: tuple[int, ...], eps: float) -> tuple[int, ...]:
    out = []
    for a, b in zip(cyc, cyc[1:] + cyc[:1]):
        out.append(a)
        pa, pb = paper[a], paper[b]
        d = pb - pa
        length = float(vec.lnorm(d))
        inner = []
        for v in range(len(paper)):
            if v in cyc:
                continue
            t = float(vec.mm(paper[v] - pa, d)) / length**2
            if 0.0 < t < 1.0 and vec.lnorm(pa + t * d - paper[v]) <= eps:
                inner.append((t, v))
        out.extend(v for _, v in sorted(inner))
    return tuple(out)


def _in_plane_normal(g: np.ndarray, a: np.ndarray, b: np.ndarray, toward: np.ndarray) -> np.ndarray:
    """Unit normal, in the paper's plane, of the line through a and b, on the side of `toward`."""
    n = unit(np.cross(g, b - a))
    return n if vec.mm(toward - a, n) > 0 else -n


class _PetalFlap(NamedTuple):
    """The front flap a petal fold is made on: the viewer's side g of its layers, the front
    layer and the layers behind it at P and Q (bool (f,) each), the places of B, P and Q, and
    npq, the in-plane normal of PQ toward B."""

    g: np.ndarray
    front: np.ndarray
    side_p: np.ndarray
    side_q: np.ndarray
    xb: np.ndarray
    xp: np.ndarray
    xq: np.ndarray
    npq: np.ndarray


class _PetalParts(NamedTuple):
    """The cut flap's faces by the part of the petal fold they belong to (bool (f,) each)."""

    in_front: np.ndarray  # the front layer
    beyond: np.ndarray  # beyond PQ, on B's side
    in_p: np.ndarray  # the layer behind at P
    out_p: np.ndarray  # beyond the crease PB, away from Q
    in_q: np.ndarray
    out_q: np.ndarray
    petal: np.ndarray  # triangle PBQ of the front layer
    wing_p: np.ndarray  # the front layer's side beyond PB
    wing_q: np.ndarray
    leg_p: np.ndarray  # the layer behind's part beyond PB
    leg_q: np.ndarray


def _petal_flap(sheet: Sheet, points, corner: str, p: str, q: str, what: str) -> _PetalFlap:
    """Find the flap whose bottom corner is B, its front layer and the layers behind it at P
    and Q; refused unless B lies beyond PQ and P, Q lie on the flap's folded edges."""
    xb = position(sheet, lookup(points, corner))
    xp, xq = position(sheet, lookup(points, p)), position(sheet, lookup(points, q))
    vb = vertex_of(sheet, points, corner)
    faces_b = [f for f, cyc in enumerate(sheet.faces) if vb in cyc]
    g = viewer_facing(sheet.face_normals[faces_b[0]])
    height = _world_height(sheet, g)
    front_face = max(faces_b, key=lambda f: height[f])
    front = _flat_layer(sheet, front_face)
    angles = sheet.settled_fold_angles()
    npq = _in_plane_normal(g, xp, xq, xb)
    if vec.mm(xb - xp, npq) <= sheet.eps * ON_LINE:
        raise FoldError(f"{what}: {corner} must lie beyond the crease {p}{q}", subject=corner)
    side_p = _side_layer(sheet, front, angles, xp, xp, npq, p, what)
    side_q = _side_layer(sheet, front, angles, xq, xp, npq, q, what)
    return _PetalFlap(g, front, side_p, side_q, xb, xp, xq, npq)


def _side_layer(sheet: Sheet, front, angles, x: np.ndarray, xp, npq, name: str, what: str) -> np.ndarray:
    """The layer behind the front one across its folded edge through x, on B's side of PQ."""
    for e, fs in sheet.edge_faces.items():
        if len(fs) != 2 or abs(abs(angles[e]) - FLAT) > SEAM_DEG or front[fs[0]] == front[fs[1]]:
            continue
        a, b = sheet.positions[:, e[0]], sheet.positions[:, e[1]]
        d = b - a
        t = float(vec.mm(x - a, d)) / float(vec.mm(d, d))
        if -1e-9 <= t <= 1 + 1e-9 and vec.lnorm(a + t * d - x) <= sheet.eps * ON_LINE:
            if max(vec.mm(a - xp, npq), vec.mm(b - xp, npq)) > sheet.eps * ON_LINE:
                other = fs[0] if not front[fs[0]] else fs[1]
                return _flat_layer(sheet, other)
    raise FoldError(f"{what}: {name} must lie on a folded edge of the flap with B", subject=name)


def _cut_petal(sheet: Sheet, flap: _PetalFlap) -> tuple[Sheet, _PetalParts]:
    """Split the front layer along PQ, PB and QB and the layers behind along PB and QB, merge
    the vertices that land together, and sort the faces into the fold's parts."""
    g, xp, xq, xb = flap.g, flap.xp, flap.xq, flap.xb
    start = sheet
    origin_of = np.arange(sheet.face_count)

    def split(s: Sheet, orig: np.ndarray, layer_old: np.ndarray, a: np.ndarray, b: np.ndarray):
        normal = unit(np.cross(g, b - a))
        only = {int(k) for k in np.flatnonzero(layer_old[orig])}
        res = split_faces(s, a, normal, only=only)
        return res.sheet, orig[res.origin]

    front, side_p, side_q = flap.front, flap.side_p, flap.side_q
    for layer_old, a, b in ((front, xp, xq), (front, xp, xb), (front, xq, xb), (side_p, xp, xb), (side_q, xq, xb)):
        start, origin_of = split(start, origin_of, layer_old, a, b)
    start = _merge_coincident(start)
    centre = np.array([start.positions[:, list(c)].mean(axis=1) for c in start.faces])
    in_front, in_p, in_q = front[origin_of], side_p[origin_of], side_q[origin_of]
    beyond = vec.mm(centre - xp, flap.npq) > sheet.eps * ON_LINE
    out_p = vec.mm(centre - xp, _in_plane_normal(g, xp, xb, 2 * xp - xq)) > sheet.eps * ON_LINE
    out_q = vec.mm(centre - xq, _in_plane_normal(g, xq, xb, 2 * xq - xp)) > sheet.eps * ON_LINE
    petal = in_front & beyond & ~out_p & ~out_q
    wing_p, wing_q = in_front & beyond & out_p, in_front & beyond & out_q
    leg_p, leg_q = in_p & out_p, in_q & out_q
    return start, _PetalParts(in_front, beyond, in_p, out_p, in_q, out_q, petal, wing_p, wing_q, leg_p, leg_q)


def _petal_targets(start: Sheet, parts: _PetalParts, g: np.ndarray, what: str) -> dict:
    """The end's fold angles: the petal turned up about PQ, the sides on top of it, the folded
    edges below P and Q opened flat, the layers behind come forward; refused unless the creases
    cut the flap into a petal and two sides."""
    normals = start.face_normals
    petal, wing_p, wing_q, leg_p, leg_q = parts.petal, parts.wing_p, parts.wing_q, parts.leg_p, parts.leg_q
    in_p, out_p, in_q, out_q = parts.in_p, parts.out_p, parts.in_q, parts.out_q
    final: dict = {}
    for e, fs in start.edge_faces.items():
        if len(fs) != 2:
            continue
        f0, f1 = fs
        pair = lambda a, b: (a[f0] and b[f1]) or (a[f1] and b[f0])
        rest = parts.in_front & ~parts.beyond
        if pair(petal, rest):
            s = f0 if rest[f0] else f1
            final[e] = FLAT if vec.mm(normals[s], g) > 0 else -FLAT  # the petal turns up toward the viewer
        elif pair(petal, wing_p) or pair(petal, wing_q):
            s = f0 if petal[f0] else f1
            final[e] = FLAT if vec.mm(-normals[s], g) > 0 else -FLAT  # each side on top of the turned petal
        elif pair(wing_p, leg_p) or pair(wing_q, leg_q):
            final[e] = 0.0  # the folded edge below P (or Q) opens flat
        elif pair(leg_p, in_p & ~out_p) or pair(leg_q, in_q & ~out_q):
            s = f0 if not (leg_p[f0] or leg_q[f0]) else f1
            final[e] = FLAT if vec.mm(normals[s], g) > 0 else -FLAT  # the layer behind comes forward
    if not petal.any() or not (wing_p.any() and wing_q.any() and leg_p.any() and leg_q.any()):
        raise FoldError(f"{what}: the creases do not cut the flap into a petal and two sides")
    return final


def _petal_keys(start: Sheet, points, names: tuple[str, str, str], flap: _PetalFlap, parts: _PetalParts) -> list[dict]:
    """The key fold angles along the one rigid way there: the petal turns up about PQ and at P
    (and Q) the four creases round the folded pair OPQ|OAP flex as a spherical rhombus, the side
    corner found from its distances to P, B and the corner behind. Keys along that motion keep
    Newton on it."""
    now = start.settled_fold_angles()
    keys = []
    # The corners by their paper points, not their places: folded flat, several vertices lie at
    # B's place (the other flap's corners) and at P's (the other flap's crease ends).
    ids = [vertex_of(start, points, n) for n in names]
    for pose in _petal_poses(start, flap.g, flap.xp, flap.xq, flap.xb, parts.petal, ids[0],
                             (parts.wing_p, parts.leg_p, flap.xp, ids[1]), (parts.wing_q, parts.leg_q, flap.xq, ids[2])):
        key = start.fold_angles(pose)
        # A fold lying flat reads as +-180 either way: one the petal leaves alone keeps its sense.
        keys.append({e: (now[e] if abs(abs(a) - FLAT) < SEAM_DEG and abs(abs(now[e]) - FLAT) < SEAM_DEG else a) for e, a in key.items()})
    return keys


def petal_fold(sheet: Sheet, points: Mapping[str, PaperPoint], corner: str, p: str, q: str, frames: int, text: str = "") -> Step:
    """`petal B P Q`: the petal fold of the front flap whose bottom corner is B (a preliminary
    base's front layer): B is lifted up over the crease PQ while the flap's sides come in along
    the creases PB and QB and the side corners meet on the middle line. P and Q lie on the flap's
    two folded edges; in the layer behind each side the crease runs from P (or Q) to the corner
    lying under B, and the part of that layer beyond it comes forward with the side.

    Where the flap ends: the petal (triangle PBQ of the front layer) turned over about PQ, B on
    the far side of it; each side triangle of the front layer on top of the petal, its raw edge on
    the middle line; the folded edge between P and the side corner opened flat; the side layer's
    part beyond the crease from P folded forward onto the rest of that layer."""
    what = f"the petal fold of {corner} along {p}{q}"
    flap = _petal_flap(sheet, points, corner, p, q, what)
    start, parts = _cut_petal(sheet, flap)
    final = _petal_targets(start, parts, flap.g, what)
    moving = parts.petal | parts.wing_p | parts.wing_q | parts.leg_p | parts.leg_q
    root = _root(start, ~moving)
    keys = _petal_keys(start, points, (corner, p, q), flap, parts)
    step = keyed_fold(start, points, keys + [final], root, frames, text, "petal", what)
    step.info.update(crease=f"{p}{q}")
    return step


PETAL_KEYS = (30.0, 60.0, 90.0, 120.0, 150.0)


def _kabsch(src: np.ndarray, dst: np.ndarray):
    """Proper rigid motion (R, t) taking the columns of src (3, k) onto dst, which are the same
    points moved rigidly (up to rounding): _kabsch_keys of one placement."""
    r, t = _kabsch_keys(src, dst[None])
    return r[0], t[0]


def _trilaterate(c: np.ndarray, r: np.ndarray, near: np.ndarray) -> np.ndarray:
    """The point at distances r (3,) from the columns of c (3, 3) nearest `near`."""
    ex = unit(c[:, 1] - c[:, 0])
    i = vec.mm(ex, c[:, 2] - c[:, 0])
    ey = unit(c[:, 2] - c[:, 0] - i * ex)
    ez = np.cross(ex, ey)
    d = vec.lnorm(c[:, 1] - c[:, 0])
    j = vec.mm(ey, c[:, 2] - c[:, 0])
    x = (r[0] ** 2 - r[1] ** 2 + d**2) / (2 * d)
    y = (r[0] ** 2 - r[2] ** 2 + i**2 + j**2 - 2 * i * x) / (2 * j)
    z = np.sqrt(max(r[0] ** 2 - x**2 - y**2, 0.0))
    roots = [c[:, 0] + x * ex + y * ey + s * z * ez for s in (1.0, -1.0)]
    return min(roots, key=lambda v: vec.lnorm(v - near))


def _trilaterate_many(c: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Both points (F, 2, 3) at distances r (3,) from the points c (F, 3, 3) (c[:, i] the i-th
    centre), as _trilaterate computes them, for F placements of the centres at once."""
    c0, c1, c2 = c[:, 0], c[:, 1], c[:, 2]
    ex = c1 - c0
    ex = ex / vec.lnorm(ex, axis=1, keepdims=True)
    i = vec.dot(ex, c2 - c0)
    ey = c2 - c0 - i[:, None] * ex
    ey = ey / vec.lnorm(ey, axis=1, keepdims=True)
    ez = np.cross(ex, ey)
    d = vec.lnorm(c1 - c0, axis=1)
    j = vec.dot(ey, c2 - c0)
    x = (r[0] ** 2 - r[1] ** 2 + d**2) / (2 * d)
    y = (r[0] ** 2 - r[2] ** 2 + i**2 + j**2 - 2 * i * x) / (2 * j)
    z = np.sqrt(np.maximum(r[0] ** 2 - x**2 - y**2, 0.0))
    base = c0 + x[:, None] * ex + y[:, None] * ey
    return np.stack([base + z[:, None] * ez, base - z[:, None] * ez], axis=1)


def _track(start: np.ndarray, roots: np.ndarray) -> list[np.ndarray]:
    """The side corner's place before each step of the walk: `start`, then each step's root
    (roots (S, 2, 3), both places per step) nearer the place before (compiled where numba is,
    track_jit: the same comparisons)."""
    kernel = track_jit.compiled()
    if kernel is None:
        return _track_numpy(start, roots)
    picks = np.empty(len(roots), dtype=np.int64)
    kernel(np.ascontiguousarray(start, dtype=float), np.ascontiguousarray(roots, dtype=float), picks)
    return [start] + list(roots[np.arange(len(roots)), picks])


def _track_numpy(start: np.ndarray, roots: np.ndarray) -> list[np.ndarray]:
    """_track by numpy: each step's nearer root by vec.norm."""
    track = [start]
    for both in roots:
        near = track[-1]
        track.append(both[0] if vec.lnorm(both[0] - near) <= vec.lnorm(both[1] - near) else both[1])
    return track


def _petal_poses(sheet: Sheet, g, xp, xq, xb, petal, vb: int, *sides) -> list[np.ndarray]:
    """Positions of the petal fold part way (at each of PETAL_KEYS degrees of the petal's turn).
    vb is the corner's vertex; each side is (wing faces, leg faces, crease end's place, its vertex).

    The side corner has two places at its three distances (_trilaterate); the motion is followed
    from the flat start in one-degree steps, each step taking the place nearer the last one. Only
    that choice needs the steps between the keys, so they are done for all steps at once, the
    side corner from the turned petal alone (the other side's fit moves the petal's corner by
    rounding only); each key's pose is then built exactly as one step of the walk would build it.
    """
    from .geometry import rotation_matrices

    pos0 = sheet.positions
    verts = lambda faces: sorted({v for f in np.flatnonzero(faces) for v in sheet.faces[f]})
    petal_v = verts(petal)
    axis = unit(xq - xp)
    sign = 1.0 if vec.mm(np.cross(axis, xb - xp), g) > 0 else -1.0  # turns B up toward the viewer
    steps = np.linspace(0.0, max(PETAL_KEYS), 181)[1:]
    turns = rotation_matrices(axis, np.radians(sign * steps))
    info = []
    for wing, leg, x, vp in sides:
        shared = set(verts(wing)) & set(verts(leg))
        ve = max(shared - {vp}, key=lambda v: vec.lnorm(pos0[:, v] - x))
        corner = [v for v in verts(leg) if v != vp and vec.lnorm(np.cross(pos0[:, v] - x, xb - x)) <= sheet.eps * ON_LINE and v != ve]
        va = max(corner, key=lambda v: vec.lnorm(pos0[:, v] - x))
        dist = np.array([vec.lnorm(sheet.paper[ve] - sheet.paper[w]) for w in (vp, vb, va)])
        centres = np.repeat(pos0[:, [vp, vb, va]].T[None], len(steps), axis=0)
        for m, v in enumerate((vp, vb, va)):
            if v in petal_v:
                centres[:, m] = vec.mm(turns, pos0[:, v] - xp) + xp
        roots = _trilaterate_many(centres, dist)
        info.append((wing, leg, vp, ve, va, dist, _track(pos0[:, ve], roots)))
    # The key poses, all at once: each is built as one step of the walk builds its pose (the
    # stacked products and frames are vec's elementwise operations, so each key's numbers are
    # those of building it alone; tests/paper/test_petal_poses.py holds them to the walk).
    at = [n for n, theta in enumerate(steps) if any(abs(theta - t) < 1e-9 for t in PETAL_KEYS)]
    r = rotation_matrices(axis, np.radians(sign * steps[at]))  # (K, 3, 3)
    pos = np.repeat(pos0[None], len(at), axis=0)
    pos[:, :, petal_v] = vec.mm(r, pos0[:, petal_v] - xp[:, None]) + xp[:, None]
    for wing, leg, vp, ve, va, dist, track in info:
        e = _trilaterate_keys(pos[:, :, [vp, vb, va]], dist, np.array([track[n] for n in at]))
        for group, ref in ((wing, (vp, vb, ve)), (leg, (vp, va, ve))):
            target = pos[:, :, list(ref)].copy()
            target[:, :, 2 if ref[2] == ve else 0] = e
            rr, tt = _kabsch_keys(pos0[:, list(ref)], target)
            gv = verts(group)
            pos[:, :, gv] = vec.mm(rr, pos0[:, gv]) + tt
    return list(pos)


def _trilaterate_keys(c: np.ndarray, r: np.ndarray, near: np.ndarray) -> np.ndarray:
    """_trilaterate for K placements of the centres at once: c (K, 3, 3) (c[k][:, i] the i-th
    centre), near (K, 3) -> (K, 3), each as _trilaterate computes it (its dot products and norms
    vec's, as there)."""
    c0, c1, c2 = c[:, :, 0], c[:, :, 1], c[:, :, 2]
    ex = c1 - c0
    ex = ex / np.sqrt(_dots(ex, ex))[:, None]
    i = _dots(ex, c2 - c0)
    ey = c2 - c0 - i[:, None] * ex
    ey = ey / np.sqrt(_dots(ey, ey))[:, None]
    ez = np.cross(ex, ey)
    d = np.sqrt(_dots(c1 - c0, c1 - c0))
    j = _dots(ey, c2 - c0)
    x = (r[0] ** 2 - r[1] ** 2 + d**2) / (2 * d)
    y = (r[0] ** 2 - r[2] ** 2 + i**2 + j**2 - 2 * i * x) / (2 * j)
    z = np.sqrt(np.maximum(r[0] ** 2 - x**2 - y**2, 0.0))
    base = c0 + x[:, None] * ex + y[:, None] * ey
    up, down = base + (1.0 * z)[:, None] * ez, base + (-1.0 * z)[:, None] * ez
    du, dd = up - near, down - near
    return np.where((np.sqrt(_dots(du, du)) <= np.sqrt(_dots(dd, dd)))[:, None], up, down)


def _frames(p: np.ndarray) -> np.ndarray:
    """(..., 3, 3) right-handed orthonormal frames (columns) of the triangles p (..., 3, 3)
    (corners as columns): the first edge, the second made square to it, their cross product."""
    e1 = vec.unit(p[..., :, 1] - p[..., :, 0])
    t = p[..., :, 2] - p[..., :, 0]
    e2 = vec.unit(t - vec.dot(t, e1)[..., None] * e1)
    return np.stack([e1, e2, vec.cross(e1, e2)], axis=-1)


def _kabsch_keys(src: np.ndarray, dst: np.ndarray):
    """The proper rigid motion taking src (3, 3) (a triangle's corners as columns) onto each
    of dst (K, 3, 3), the same triangle moved rigidly: (K, 3, 3), (K, 3, 1). The rotation takes
    the triangle's orthonormal frame onto the moved one's (for congruent triangles the one
    rigid motion Kabsch's SVD finds; this way every product is vec's, no LAPACK), the
    translation the centroid onto the moved centroid."""
    sc, dc = src.mean(axis=1, keepdims=True), dst.mean(axis=2, keepdims=True)
    r = vec.matmul(_frames(dst), np.swapaxes(_frames(src[None]), -1, -2))
    return r, dc - vec.mm(r, sc)
