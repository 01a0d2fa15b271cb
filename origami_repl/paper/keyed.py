"""Motion through several key states given as fold angles: the collapse machinery, key by key.

A named fold (traditional.py) knows its end as fold angles on edges, and sometimes a state the
paper must pass through on the way (an inside reverse fold must open its flap flat at the crease
first: a rigid face cannot turn a valley spine into a mountain one otherwise). Each key is placed
by forward kinematics over a face tree (collapse.FoldKinematics, which refuses a key the paper
cannot take); between keys every vertex off the fixed face is solved by Newton from its face
distances (solver.CompoundPath), seeded by interpolated fold angles. Each leg is solved on its
own grid, and its last solved point must be close to the next key, so the frames never jump.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from . import vec
from ..errors import FoldError, SolveError
from .bounded import remember
from .collapse import FoldKinematics, _check_maekawa, refuse_stretching
from .compound import vertex_names
from .isometry import face_pairs
from .layers import order_from_approach
from .motion import Step
from .points import PaperPoint
from .sheet import Sheet
from .solver import Constraints, newton_batch
from .tolerances import (ANGLE_CHANGE_DEG, APPROACH_LEG, GRID_HIT, GRID_ROUND, SEAM_DEG, SOLVED_RESIDUAL,
                         STRIDE_JUMP, STRIDE_SLACK)

GRID = 64  # solved points per leg, as solver.py's continuation uses



class _Leg:
    """One leg between two keys: kinematic seed, solved path, end positions."""

    def __init__(self, sheet: Sheet, root: int, targets: dict, names: dict, what: str, current: dict | None = None):
        current = sheet.settled_fold_angles() if current is None else current
        change = {e: targets[e] - current[e] for e in targets if abs(targets[e] - current[e]) > ANGLE_CHANGE_DEG}
        self.kin = FoldKinematics(sheet, root, change)
        # The kinematics on the leg's grid, once: its end (t = 1), the rigidity test (on every
        # other grid point, 33 fractions), the faces left still (t = 1/2 and 1), the seeds.
        self.grid_t = np.linspace(0.0, 1.0, GRID + 1)
        placed, gaps, rot, shift = self.kin.sample(self.grid_t)
        # Kept: a frame asked on a grid point is this seed (a fraction's seed does not depend on
        # the others sampled with it), so frames() need not walk the tree again for it.
        self.placed = placed
        self.end, disagreement = placed[-1].copy(), float(gaps[-1])
        if disagreement > sheet.eps * 1e3:
            raise FoldError(f"{what}: the paper cannot take the fold angles asked for (it would tear or stretch)")
        self.rigid = False
        if gaps[::2].max() <= sheet.eps:
            # Every face agrees where every vertex is all along: the fold angles are consistent
            # at each fraction, so the turns themselves are the motion (nothing to solve). Newton
            # is not used here because a folded-flat start is a branch point it can leave.
            self.rigid = True
            self.worst_residual = 0.0
            return
        # Faces the fold angles leave where they are stay exactly there (they are not solved:
        # left free, Newton could turn a flat-folded layer a hair through the one under it).
        fixed = set(sheet.faces[root])
        at = [GRID // 2, GRID]  # t = 0.5 and 1
        # np.allclose's test (|a - b| <= atol + 1e-5 |b|), face by face, both fractions at once.
        eye = np.eye(3)
        still = ((np.abs(rot[at] - eye) <= 1e-12 + 1e-5 * eye).all(axis=(2, 3))
                 & (np.abs(shift[at]) <= sheet.eps).all(axis=2))
        for f in np.flatnonzero(still.any(axis=0)).tolist():
            fixed.update(sheet.faces[f])
        is_solved = np.ones(sheet.vertex_count, dtype=bool)
        is_solved[list(fixed)] = False
        solved = np.flatnonzero(is_solved)
        self.fixed = np.array(sorted(fixed), dtype=int)
        self.start = sheet.positions
        self.c = c = _constraints(sheet, tuple(self.fixed.tolist()), is_solved, solved)
        placed[:, :, self.fixed] = self.start[:, self.fixed]  # the seeds, as seeded() makes them
        self.path = self._solve(sheet, names, what, placed)

    def _solve(self, sheet: Sheet, names: dict, what: str, seeds: np.ndarray) -> np.ndarray:
        """(GRID+1, 3, k) solved points on the grid. Each point starts Newton from the seed at
        its own fraction (not from the frame before, which lets the path lag or run ahead of
        the seed's timing and turn up on the far side of a branch point); consecutive points
        must then lie close together, or the motion would jump and the fold is refused."""
        c = self.c
        path = np.empty((len(self.grid_t), 3, len(c.solved)))
        path[0] = sheet.positions[:, c.solved]
        path[-1] = self.end[:, c.solved]
        # The grid points are independent systems: one batch (each runs alone inside it).
        inner = slice(1, len(self.grid_t) - 1)
        solved, _, residual = newton_batch(seeds[inner], c)
        for i, r in enumerate(residual, start=1):
            if r > SOLVED_RESIDUAL:
                raise SolveError(
                    f"{what}: no unstretched position of the paper near the interpolated fold angles "
                    f"at {self.grid_t[i]:.0%} of the fold (residual {r:.2g})"
                )
        path[inner] = solved[:, :, c.solved]
        self.worst_residual = float(residual.max()) if len(residual) else 0.0
        strides = np.max(vec.lnorm(np.diff(path, axis=0), axis=1), axis=1)
        typical = float(np.median(strides))
        k = int(np.argmax(strides))
        if strides[k] > STRIDE_JUMP * typical + sheet.eps * STRIDE_SLACK:
            raise SolveError(
                f"{what}: the solved motion jumps between {self.grid_t[k]:.0%} and {self.grid_t[k + 1]:.0%} "
                f"of the fold ({strides[k]:.3g} units against a typical {typical:.3g}): "
                "Newton's method found no continuous unstretched path"
            )
        return path

    def seeded(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float).reshape(-1)
        n = len(self.grid_t) - 1
        g = np.clip(np.floor(t * n + GRID_ROUND).astype(int), 0, n)
        on = self.grid_t[g] == t  # exactly a grid point: its seed is at hand
        out = np.empty((len(t),) + self.placed.shape[1:])
        out[on] = self.placed[g[on]]
        if not on.all():
            off = np.flatnonzero(~on)
            out[off] = self.kin.positions_many(t[off])[0]
            if not self.rigid:
                # A shared corner may be placed by a moving face first (the grid's seeds have
                # this already).
                out[np.ix_(off, np.arange(3), self.fixed)] = self.start[:, self.fixed]
        return out

    def frames(self, t: np.ndarray) -> np.ndarray:
        if self.rigid:
            return self.seeded(t)
        out = self.seeded(t)
        c, n = self.c, len(self.grid_t) - 1
        t = np.asarray(t, dtype=float)
        polish = []
        for i, ti in enumerate(t):
            g = min(int(np.floor(ti * n + GRID_ROUND)), n)
            if abs(self.grid_t[g] - ti) < GRID_HIT:
                out[i][:, c.solved] = self.path[g]
                continue
            w = (ti - self.grid_t[g]) / (self.grid_t[g + 1] - self.grid_t[g])
            out[i][:, c.solved] = (1 - w) * self.path[g] + w * self.path[g + 1]
            polish.append(i)
        if polish:
            # One batch: each frame's Newton runs alone inside it, so the answer is the same.
            solved, _, residual = newton_batch(out[polish], c)
            for i, r in zip(polish, residual):
                if r > SOLVED_RESIDUAL:
                    raise SolveError(f"no unstretched frame at {t[i]:.0%} of the fold (residual {r:.2g})")
            out[polish] = solved
        return out


_made: dict = {}  # (id(faces), id(paper), fixed vertices) -> (faces, paper, Constraints): the last few


def _constraints(sheet: Sheet, fixed: tuple, is_solved: np.ndarray, solved: np.ndarray) -> Constraints:
    """The distance equations of the pairs sharing a face with a solved vertex in them. The legs
    of one named fold mostly hold the same faces still, and share one Constraints then (and with
    it the solver's plan for it, which is built per Constraints object)."""
    key = (id(sheet.faces), id(sheet.paper), fixed)
    got = _made.get(key)
    if got is not None and got[0] is sheet.faces and got[1] is sheet.paper:
        return got[2]
    pairs = face_pairs(sheet)
    keep = is_solved[pairs[:, 0]] | is_solved[pairs[:, 1]]
    a, b = pairs[keep, 0], pairs[keep, 1]
    c = Constraints(a, b, vec.lnorm(sheet.paper[a] - sheet.paper[b], axis=1), solved)
    remember(_made, key, (sheet.faces, sheet.paper, c), 16)
    return c


class Path:
    """A leg given as its motion instead of fold angles: positions(t) (3, n) for t in [0, 1],
    exact because it moves rigid pieces (a leg Newton would follow only near a branch point).
    `targets` are its end's fold angles."""

    def __init__(self, positions, targets: dict[tuple[int, int], float], many=None):
        self.positions = positions
        self.targets = targets
        # many(t) (T, 3, n): positions at every fraction of t at once, each bit for bit
        # positions(t_i) (optional; a leg otherwise asks positions fraction by fraction).
        self.many = many


class _PathLeg:
    rigid = True
    worst_residual = 0.0

    def __init__(self, path: Path):
        self.path = path
        self.end = path.positions(1.0)

    def frames(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float).reshape(-1)
        if self.path.many is not None:
            return self.path.many(t)
        return np.stack([self.path.positions(float(ti)) for ti in t])


def keyed_fold(
    sheet: Sheet,
    points: Mapping[str, PaperPoint],
    keys: list[dict[tuple[int, int], float]],
    root: int,
    frames: int,
    text: str,
    kind: str,
    what: str,
    crease_senses: dict[tuple[int, int], str] | None = None,
) -> Step:
    """One step through the key states `keys` (each: edge -> fold angle, others unchanged, or a
    Path), the face `root` held still. The end layer order is read off a frame just before the end."""
    names = vertex_names(sheet, points)
    last = keys[-1].targets if isinstance(keys[-1], Path) else keys[-1]
    now = sheet.settled_fold_angles()
    _check_maekawa(sheet, now, last, names)
    legs, here = [], sheet
    for targets in keys:
        # The first leg starts from `sheet`, whose angles are at hand (reading them is a loop
        # over every edge).
        current = now if here is sheet else None
        leg = _PathLeg(targets) if isinstance(targets, Path) else _Leg(here, root, targets, names, what, current)
        # Every key's order is read off its own approach: the next leg starts from it.
        approach = leg.frames(np.array([APPROACH_LEG]))[0]
        layer = order_from_approach(here, leg.end, approach)
        legs.append(leg)
        here = Sheet(sheet.size, sheet.paper, leg.end, sheet.faces, layer, sheet.creases)
    creases = dict(sheet.creases)
    for e, a in last.items():
        if abs(a) > SEAM_DEG:
            creases[e] = "V" if a > 0 else "M"
    if crease_senses:
        creases.update(crease_senses)
    end = Sheet(sheet.size, sheet.paper, here.positions, sheet.faces, here.layer, creases)
    m = len(legs)
    made: dict[bytes, np.ndarray] = {}  # the last fractions asked and their frames

    def solver(_a, posed, t):
        t = np.asarray(t, dtype=float)
        key = t.tobytes()
        if key in made:
            # The same frames again (the stretch check below asks for every frame, and so does
            # a replay): the step never changes, so neither do they.
            return made[key].copy()
        out = posed.copy()
        leg = np.minimum((t * m).astype(int), m - 1)
        # Each leg's frames in one call (its seeds and its Newton polish batched; a frame's
        # answer does not depend on the others in its batch).
        for k in np.unique(leg):
            at = np.flatnonzero(leg == k)
            out[at] = legs[k].frames(t[at] * m - k)
        made.clear()
        made[key] = out.copy()
        return out

    step = Step(kind, text, sheet, end, (), frames, solver=solver, info={"names": names})
    rep = refuse_stretching(step, names, what)
    step.info.update(
        isometry=rep,
        residual=max(leg.worst_residual for leg in legs),
        moving_faces=sheet.face_count - 1,
        keys=m,
    )
    return step
