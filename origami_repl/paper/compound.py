"""Compound folds in the paper's own form (section 4.3): some points follow basic-fold
rotations, some are solved from their distances to their neighbours, the rest stay.

`compound B by diag B F solve G onto A` says: B turns as in the diagonal fold of B onto F; G is
solved in every frame from |g - x| = (its flat-sheet distance) for every x sharing a face with
it; G ends on A. The end point of a solved point is what a diagram shows; it also says which way
the paper goes where the start (or the end) is flat and the equations alone cannot tell. Without
`solve`, every listed point just follows its rotation: the paper's naive Fig. 7, kept so a user
can see the paper stretch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from . import vec
from ..errors import FoldError
from .folds import FoldSpec, VALLEY_SENSE, resolve_crease
from .geometry import rotation_matrices, unit
from .isometry import face_pairs, report
from .layers import order_from_approach
from .motion import Step, Turn
from .points import PaperPoint, lookup, position
from .sheet import Sheet
from .solver import CompoundPath, Constraints
from .tolerances import APPROACH_TURN, ON_LINE, SEAM_DEG, STRETCH


@dataclass(frozen=True)
class Drive:
    """Points that follow one basic fold's rotation."""

    points: tuple[str, ...]
    fold: FoldSpec


@dataclass(frozen=True)
class CompoundSpec:
    drives: tuple[Drive, ...]
    solve: tuple[str, ...] = ()
    onto: tuple[str | None, ...] = ()  # where each solved point ends, or None
    sense: str = VALLEY_SENSE  # which way solved points leave a flat start


def vertex_of(sheet: Sheet, points: Mapping[str, PaperPoint], name: str) -> int:
    """The vertex at a named point, or an error saying how to make one there."""
    p = lookup(points, name)
    d = vec.lnorm(sheet.paper - p.uv[None], axis=1)
    k = int(np.argmin(d))
    if d[k] > sheet.eps * ON_LINE:
        raise FoldError(
            f"point {name} is not a corner of any face yet; crease through it first "
            f"(for example with a fold-and-unfold: 'parallel {name}X unfold')",
            subject=name,
        )
    return k


def vertex_names(sheet: Sheet, points: Mapping[str, PaperPoint]) -> dict[int, str]:
    """Vertex id -> the name of the named point lying there, where there is one."""
    out = {}
    for name, p in points.items():
        d = vec.lnorm(sheet.paper - p.uv[None], axis=1)
        k = int(np.argmin(d))
        if d[k] <= sheet.eps * ON_LINE and k not in out:
            out[k] = name
    return out


def _turn_for(sheet: Sheet, points, drive: Drive, ids: list[int]) -> Turn:
    crease, default_side = resolve_crease(sheet, points, drive.fold)
    cut = unit(np.cross(crease.normal, crease.direction))
    probe = default_side if drive.fold.kind == "diag" else sheet.positions[:, ids].mean(axis=1)
    if vec.mm(cut, probe - crease.origin) < 0:
        cut = -cut
    axis = unit(np.cross(cut, crease.normal))
    sense = 1.0 if drive.fold.sense == VALLEY_SENSE else -1.0
    return Turn(np.array(ids, dtype=int), crease.origin, axis, sense * math.radians(drive.fold.angle))


def _arc(start: np.ndarray, end: np.ndarray, up: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(F, 3) points on the half circle from start to end bulging toward `up` (eq. 10's path)."""
    m = (start + end) / 2.0
    r = vec.lnorm(start - m)
    c, s = np.cos(np.pi * t)[:, None], np.sin(np.pi * t)[:, None]
    return m[None] + c * (start - m)[None] + s * r * up[None]


def _claim_points(sheet: Sheet, points, spec: CompoundSpec) -> tuple[list[Turn], list[int]]:
    """(the drives' turns, the solved vertices): each named point a vertex, given once only."""
    used: dict[int, str] = {}

    def claim(name: str) -> int:
        v = vertex_of(sheet, points, name)
        if v in used:
            raise FoldError(f"point {name} is given twice (it already {used[v]})", subject=name)
        return v

    turns = []
    for drive in spec.drives:
        ids = []
        for name in drive.points:
            v = claim(name)
            used[v] = f"follows {drive.fold.kind} {drive.fold.a} {drive.fold.b}"
            ids.append(v)
        turns.append(_turn_for(sheet, points, drive, ids))
    solved = []
    for name in spec.solve:
        v = claim(name)
        used[v] = "is solved"
        solved.append(v)
    return turns, solved


def _turned(start: np.ndarray, turns: list[Turn], t: np.ndarray) -> np.ndarray:
    """(F, 3, n) positions at the fractions t with only the drives' points moved, by their turns."""
    out = np.repeat(start[None], len(t), axis=0)
    for turn in turns:
        r = rotation_matrices(turn.axis, turn.angles(t))
        rel = out[:, :, turn.vertices] - turn.origin[None, :, None]
        out[:, :, turn.vertices] = vec.mm(r, rel) + turn.origin[None, :, None]
    return out


def _solved_path(sheet: Sheet, points, spec: CompoundSpec, solved: list[int], names: dict, known) -> CompoundPath:
    """The solved points' path: their distances to every point sharing a face with them kept,
    seeded on half circles from the start to where each ends (its `onto` point, else where its
    drives would take it); refused for a point with fewer than three neighbours."""
    start = sheet.positions
    pairs = face_pairs(sheet)
    sset = set(solved)
    rows = [(a, b) for a, b in pairs.tolist() if a in sset or b in sset]
    for v in solved:
        k = sum(1 for a, b in rows if v in (a, b))
        if k < 3:
            raise FoldError(
                f"point {names.get(v, v)} has only {k} neighbours; it needs three to be solved", subject=names.get(v)
            )
    a = np.array([r[0] for r in rows])
    b = np.array([r[1] for r in rows])
    d = vec.lnorm(sheet.paper[a] - sheet.paper[b], axis=1)
    constraints = Constraints(a, b, d, np.array(solved))
    up = np.array([0.0, 0.0, 1.0 if spec.sense == VALLEY_SENSE else -1.0])
    onto = list(spec.onto) + [None] * (len(solved) - len(spec.onto))
    end_known = known(np.array([1.0]))[0]
    targets = {}
    seeds = {}
    for v, target in zip(solved, onto):
        if target is not None:
            targets[v] = position(sheet, lookup(points, target))
            seeds[v] = targets[v]
        else:
            seeds[v] = end_known[:, v]

    def seeded(t: np.ndarray) -> np.ndarray:
        out = known(t)
        for v in solved:
            out[:, :, v] = _arc(start[:, v], seeds[v], up, t) if vec.lnorm(seeds[v] - start[:, v]) > sheet.eps else start[:, v]
        return out

    end = np.stack([targets[v] for v in solved], axis=1) if len(targets) == len(solved) else None
    return CompoundPath(start, seeded, constraints, names, end=end)


def _end_state(sheet: Sheet, end_pos: np.ndarray, approach: np.ndarray) -> Sheet:
    """The end's sheet: its layer order and each crease's sense read off `approach`, the
    positions just before the end (which way each face arrives)."""
    layer = order_from_approach(sheet, end_pos, approach)
    creases = dict(sheet.creases)
    end_angles = sheet.fold_angles(end_pos)
    # At +-180 degrees the sign of a fold angle is rounding; just before the end it is not.
    near_end = sheet.fold_angles(approach)
    for e, ang in end_angles.items():
        if abs(ang) > SEAM_DEG:
            creases[e] = "V" if near_end[e] > 0 else "M"
    return Sheet(sheet.size, sheet.paper, end_pos, sheet.faces, layer, creases)


def compound_fold(sheet: Sheet, points: Mapping[str, PaperPoint], spec: CompoundSpec, frames: int, text: str = "") -> Step:
    """The step of a compound fold; raises FoldError or SolveError and changes nothing if it can't."""
    turns, solved = _claim_points(sheet, points, spec)
    names = vertex_names(sheet, points)
    start = sheet.positions

    def known(t: np.ndarray) -> np.ndarray:
        return _turned(start, turns, t)

    path = _solved_path(sheet, points, spec, solved, names, known) if solved else None

    def solver(_a, posed, t):
        return path.at(t, posed) if path is not None else posed

    end_pos = solver(None, known(np.array([1.0])), np.array([1.0]))[0]
    approach = solver(None, known(np.array([APPROACH_TURN])), np.array([APPROACH_TURN]))[0]
    end = _end_state(sheet, end_pos, approach)
    step = Step("compound", text, sheet, end, tuple(turns), frames, solver=solver if path is not None else None)
    rep = report(sheet, step.all_frames())
    step.info.update(isometry=rep, naive=not solved, names=names)
    if path is not None:
        step.info["residual"] = path.worst_residual
        if rep.max_rel_err > STRETCH:
            a, b = rep.pair
            raise FoldError(
                f"this compound fold stretches the paper between {names.get(a, a)} and {names.get(b, b)} "
                f"(by {rep.max_rel_err:.2%}): those points must follow one fold or be solved",
                subject=names.get(a),
            )
    return step
