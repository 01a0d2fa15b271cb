"""Collapsing along existing creases: several creases fold at once into the flat state they define.

This is how origami books make bases: pre-crease (fold and unfold), then collapse. The end state
comes from the crease pattern: starting at a face that stays put, each face is the one before it
turned about their shared crease by the change in that crease's fold angle (to +-180 for the
creases being folded, unchanged for every other edge). If the creases cannot all fold together
the faces disagree on where a shared corner goes, and the collapse is refused.

The motion between is the paper's conditional interpolation in its general form: every vertex
off the fixed face is solved in every frame from its distances to its neighbours (Newton, see
solver.py), seeded by turning every crease part of the way (its fold angle interpolated
linearly), which leaves the flat start in the right direction and keeps the path continuous.
"""

from __future__ import annotations

from collections import deque
from typing import Mapping

import numpy as np

from ..errors import FoldError
from .compound import vertex_names
from .geometry import rotation_matrices, unit
from .isometry import face_pairs, report
from .layers import order_from_approach
from .motion import Step
from .points import PaperPoint, faces_holding, lookup
from .sheet import Sheet, signed_fold_angle
from .solver import CompoundPath, Constraints


def crease_edges_on(sheet: Sheet, a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """Interior edges lying on the flat-sheet line through a and b (paper coordinates)."""
    d = (b - a) / np.linalg.norm(b - a)
    off = sheet.paper - a[None]
    dist = np.abs(off[:, 0] * d[1] - off[:, 1] * d[0])
    on = dist <= sheet.eps * 10
    return [e for e, fs in sheet.edge_faces.items() if len(fs) == 2 and on[e[0]] and on[e[1]]]


def _tree(sheet: Sheet, root: int):
    """BFS over faces from `root`: [(face, parent face, shared edge)]."""
    neighbours: dict[int, list[tuple[int, tuple[int, int]]]] = {}
    for e, fs in sheet.edge_faces.items():
        if len(fs) == 2:
            neighbours.setdefault(fs[0], []).append((fs[1], e))
            neighbours.setdefault(fs[1], []).append((fs[0], e))
    order, seen, queue = [(root, -1, None)], {root}, deque([root])
    while queue:
        f = queue.popleft()
        for g, e in sorted(neighbours.get(f, []), key=lambda x: x[0]):
            if g not in seen:
                seen.add(g)
                order.append((g, f, e))
                queue.append(g)
    return order


class FoldKinematics:
    """Faces placed by turning each tree edge by a fraction of its fold-angle change."""

    def __init__(self, sheet: Sheet, root: int, change: dict[tuple[int, int], float]):
        self.sheet = sheet
        self.tree = _tree(sheet, root)
        if len(self.tree) != sheet.face_count:
            raise FoldError("the paper is in pieces; cannot collapse it")
        pos = sheet.positions
        # For each tree edge, the turn direction that increases its fold angle (checked once).
        self.turn = {}
        for g, f, e in self.tree[1:]:
            delta = change.get(e, 0.0)
            if abs(delta) < 1e-9:
                continue
            axis = unit(pos[:, e[1]] - pos[:, e[0]])
            before = signed_fold_angle(pos, sheet.faces[f], sheet.faces[g], e)
            probe = pos.copy()
            r = rotation_matrices(axis, np.array([np.radians(1.0)]))[0]
            idx = list(sheet.faces[g])
            probe[:, idx] = r @ (pos[:, idx] - pos[:, [e[0]]]) + pos[:, [e[0]]]
            after = signed_fold_angle(probe, sheet.faces[f], sheet.faces[g], e)
            step = ((after - before + 180.0) % 360.0) - 180.0
            self.turn[(g, e)] = (axis, np.radians(delta) * (1.0 if step > 0 else -1.0))

    def faces_at(self, t: float) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Each face's rigid motion (R (3,3), translation (3,)) from its start place at fraction t."""
        pos = self.sheet.positions
        motion = {self.tree[0][0]: (np.eye(3), np.zeros(3))}
        for g, f, e in self.tree[1:]:
            rf, tf = motion[f]
            if (g, e) in self.turn:
                axis, angle = self.turn[(g, e)]
                r = rotation_matrices(axis, np.array([angle * t]))[0]
                p = pos[:, e[0]]
                # Turn about the edge's start line, then move with the parent face.
                rg = rf @ r
                tg = rf @ (p - r @ p) + tf
            else:
                rg, tg = rf, tf
            motion[g] = (rg, tg)
        return motion

    def positions_at(self, t: float) -> tuple[np.ndarray, float]:
        """(3, n) positions at fraction t, and the largest disagreement between faces on a vertex."""
        motion = self.faces_at(t)
        pos = self.sheet.positions
        out = np.full(pos.shape, np.nan)
        worst = 0.0
        for f, cyc in enumerate(self.sheet.faces):
            r, tr = motion[f]
            idx = list(cyc)
            placed = r @ pos[:, idx] + tr[:, None]
            have = ~np.isnan(out[0, idx])
            if have.any():
                worst = max(worst, float(np.max(np.linalg.norm(out[:, idx][:, have] - placed[:, have], axis=0))))
            out[:, idx] = np.where(np.isnan(out[:, idx]), placed, out[:, idx])
        return out, worst


def collapse(
    sheet: Sheet,
    points: Mapping[str, PaperPoint],
    targets: dict[tuple[int, int], float],
    fix: str | None,
    frames: int,
    text: str = "",
    what: str = "the creases",
) -> Step:
    """Fold edges to target fold angles (degrees, valley positive) at once, the face holding
    `fix` (default: the largest face left flat) staying put."""
    current = sheet.settled_fold_angles()
    change = {e: targets[e] - current[e] for e in targets if abs(targets[e] - current[e]) > 1e-6}
    if not change:
        raise FoldError(f"{what} are already folded that way; nothing to collapse")
    root = _root(sheet, points, fix, change)
    kin = FoldKinematics(sheet, root, change)
    end, disagreement = kin.positions_at(1.0)
    if disagreement > sheet.eps * 1e3:
        raise FoldError(
            f"{what} cannot all fold flat together (the paper would have to tear or stretch); "
            "check their valley and mountain senses"
        )
    names = vertex_names(sheet, points)
    _check_maekawa(sheet, current, targets, names)
    fixed = set(sheet.faces[root])
    solved = np.array([v for v in range(sheet.vertex_count) if v not in fixed])
    pairs = face_pairs(sheet)
    keep = np.isin(pairs[:, 0], solved) | np.isin(pairs[:, 1], solved)
    a, b = pairs[keep, 0], pairs[keep, 1]
    constraints = Constraints(a, b, np.linalg.norm(sheet.paper[a] - sheet.paper[b], axis=1), solved)

    def seeded(t: np.ndarray) -> np.ndarray:
        return np.stack([kin.positions_at(float(ti))[0] for ti in t])

    path = CompoundPath(sheet.positions, seeded, constraints, names, end=end[:, solved])

    def solver(_a, posed, t):
        return path.at(t, posed)

    approach = solver(None, seeded(np.array([0.98])), np.array([0.98]))[0]
    layer = order_from_approach(sheet, end, approach)
    creases = dict(sheet.creases)
    for e in change:
        creases[e] = "V" if targets[e] > 0 else "M"
    end_sheet = Sheet(sheet.size, sheet.paper, end, sheet.faces, layer, creases)
    step = Step("collapse", text, sheet, end_sheet, (), frames, solver=solver, info={"names": names})
    rep = refuse_stretching(step, names, what)
    step.info.update(isometry=rep, residual=path.worst_residual, moving_faces=sheet.face_count - 1)
    return step


def refuse_stretching(step: Step, names: dict, what: str):
    """The step's isometry report, or a FoldError naming the pair the motion would stretch."""
    rep = report(step.start, step.all_frames())
    if rep.max_rel_err > 1e-9:
        i, j = rep.pair
        raise FoldError(
            f"{what} cannot fold without stretching the paper between {names.get(i, i)} and {names.get(j, j)} "
            f"(by {rep.max_rel_err:.2%})"
        )
    return rep


def _check_maekawa(sheet: Sheet, current, targets, names) -> None:
    """Maekawa's theorem: where creases meet inside the paper and lie folded flat, the mountains
    and valleys differ by two. Positions alone can agree where the layers could never be stacked
    (all eight creases of a square's centre 4 and 4), so the count is checked too."""
    angle = {**current, **targets}
    boundary = {v for e, fs in sheet.edge_faces.items() if len(fs) == 1 for v in e}
    count: dict[int, list[int]] = {}
    for e, a in angle.items():
        if abs(abs(a) - 180.0) < 1e-6:
            for v in e:
                count.setdefault(v, [0, 0])[0 if a > 0 else 1] += 1
    for v, (valleys, mountains) in count.items():
        if v in boundary or (valleys + mountains) == 0:
            continue
        if abs(valleys - mountains) != 2:
            where = names.get(v, f"the crossing at ({sheet.paper[v][0]:g}, {sheet.paper[v][1]:g})")
            raise FoldError(
                f"the creases at {where} cannot fold flat: {valleys} valley and {mountains} mountain "
                "(where creases meet, folded flat, one kind must outnumber the other by two)"
            )


def _root(sheet: Sheet, points, fix: str | None, change) -> int:
    if fix is not None:
        fs = faces_holding(sheet, lookup(points, fix).uv)
        if not fs:
            raise FoldError(f"point {fix} is not on the paper", subject=fix)
        return max(fs, key=lambda f: sheet.face_areas[f])
    return int(np.argmax(sheet.face_areas))
