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
from functools import cached_property
from typing import Mapping

import numpy as np

from ..errors import FoldError
from . import kinematics_jit
from . import vec
from .bounded import remember
from .compound import vertex_names
from .geometry import unit
from .isometry import face_pairs, report
from .layers import order_from_approach
from .motion import Step
from .points import PaperPoint, faces_holding, lookup
from .sheet import Sheet
from .solver import CompoundPath, Constraints
from .tolerances import ANGLE_CHANGE_DEG, APPROACH_LEG, ON_LINE, SEAM_DEG, STRETCH


def crease_edges_on(sheet: Sheet, a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """Interior edges lying on the flat-sheet line through a and b (paper coordinates)."""
    d = (b - a) / vec.norm(b - a)
    off = sheet.paper - a[None]
    dist = np.abs(off[:, 0] * d[1] - off[:, 1] * d[0])
    on = dist <= sheet.eps * ON_LINE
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



class _Topology:
    """What a face tree's walk needs of the faces alone (not their places): the BFS tree from
    the root, each slot's parent, the tree levels, the face-vertex incidences."""

    def __init__(self, sheet: Sheet, root: int):
        self.tree = tree = _tree(sheet, root)
        slot = {g: k for k, (g, _, _) in enumerate(tree)}  # face -> its place in the tree order
        self.slot = np.array([slot.get(f, 0) for f in range(sheet.face_count)], dtype=int)
        self.parent = np.array([0] + [slot[f] for _, f, _ in tree[1:]], dtype=np.int64)
        depth = [0] * len(tree)
        for k, (g, f, e) in enumerate(tree[1:], start=1):
            depth[k] = depth[slot[f]] + 1
        self.levels = []
        for d in range(1, max(depth) + 1):
            members = np.array([k for k in range(len(tree)) if depth[k] == d], dtype=int)
            parents = np.array([slot[tree[k][1]] for k in members], dtype=int)
            self.levels.append((members, parents))
        # Incidences in face order, then cycle order: a vertex takes its place from the first
        # face holding it, and the others are measured against that place.
        faces = sheet.faces
        starts = np.cumsum([0] + [len(c) for c in faces])
        self.vert = vert = np.array([v for c in faces for v in c], dtype=int)
        self.groups = []
        for k in sorted({len(c) for c in faces}):
            fs = [f for f, c in enumerate(faces) if len(c) == k]
            cols = np.array([faces[f] for f in fs], dtype=int)  # (Fk, k)
            where = (starts[fs][:, None] + np.arange(k)[None]).ravel()
            self.groups.append((np.array(fs, dtype=int), cols, where))
        first = np.full(sheet.vertex_count, -1, dtype=int)
        held, at = np.unique(vert, return_index=True)  # each vertex's first incidence
        first[held] = at
        self.first = first
        self.later = np.flatnonzero(first[vert] != np.arange(len(vert)))
        self.later_first = first[vert[self.later]]
        self.inc_face = np.repeat(np.arange(len(faces), dtype=np.int64), [len(c) for c in faces])


_topologies: dict = {}  # (id(faces), vertex count, root) -> (faces, _Topology): the last few


def _topology(sheet: Sheet, root: int) -> _Topology:
    """The face tree's topology, shared by the sheets of one fold (a named fold's key legs all
    start from sheets with the same faces tuple)."""
    key = (id(sheet.faces), sheet.vertex_count, root)
    got = _topologies.get(key)
    if got is not None and got[0] is sheet.faces:
        return got[1]
    topo = _Topology(sheet, root)
    remember(_topologies, key, (sheet.faces, topo), 16)
    return topo

class FoldKinematics:
    """Faces placed by turning each tree edge by a fraction of its fold-angle change.

    Every sample fraction is computed at once: the tree is walked level by level (all faces at
    one depth from their parents in one stacked vec.matmul), each face's vertices placed in one
    stacked vec.matmul per cycle length. vec's products are elementwise, so each sample's
    numbers are exactly those of composing its face motions one by one, on every CPU
    (tests/paper/test_kinematics.py compares with that loop).
    With numba, sample() runs the same walk compiled (kinematics_jit), with the same numbers.
    """

    def __init__(self, sheet: Sheet, root: int, change: dict[tuple[int, int], float]):
        self.sheet = sheet
        topo = _topology(sheet, root)
        self.tree = topo.tree
        if len(self.tree) != sheet.face_count:
            raise FoldError("the paper is in pieces; cannot collapse it")
        pos = sheet.positions
        # Each tree edge turns face g about the edge line from e[0] to e[1]. The fold angle
        # (sheet.signed_fold_angle) is measured about the edge as it runs in the parent face f,
        # valley positive, which is a clockwise turn of g's normal about that direction; so a
        # turn of g by +phi about e[0] -> e[1] changes the fold angle by -phi where f runs
        # e[0] -> e[1], and by +phi where it runs e[1] -> e[0].
        self.turn = {}
        for g, f, e in self.tree[1:]:
            delta = change.get(e, 0.0)
            if abs(delta) < 1e-9:
                continue
            axis = unit(pos[:, e[1]] - pos[:, e[0]])
            cyc = sheet.faces[f]
            forward = cyc[(cyc.index(e[0]) + 1) % len(cyc)] == e[1]
            self.turn[(g, e)] = (axis, np.radians(delta) * (-1.0 if forward else 1.0))
        self._plan(topo)

    def _plan(self, topo: "_Topology") -> None:
        """Arrays for the walk: the turning edges and the face corners' start places (the
        tree's shape and the face-vertex incidences come with the topology)."""
        sheet, tree = self.sheet, self.tree
        self._topo = topo
        turns = []  # (tree slot, axis, angle, pivot) of each turning edge
        for k, (g, f, e) in enumerate(tree[1:], start=1):
            if (g, e) in self.turn:
                axis, angle = self.turn[(g, e)]
                turns.append((k, axis, angle, sheet.positions[:, e[0]]))
        self._turn_of = {k: i for i, (k, *_) in enumerate(turns)}
        self._slot, self._parent = topo.slot, topo.parent
        # The compiled walk's plan: each slot's turning edge (-1: none), in tree order.
        self._turn_index = np.array([self._turn_of.get(k, -1) for k in range(len(tree))], dtype=np.int64)
        self._axis = np.array([a for _, a, _, _ in turns], dtype=float).reshape(-1, 3)
        self._angle = np.array([a for _, _, a, _ in turns], dtype=float)
        self._pivot = np.array([p for _, _, _, p in turns], dtype=float).reshape(-1, 3)
        self._incidences = len(topo.vert)
        self._first, self._later, self._later_first = topo.first, topo.later, topo.later_first
        self._inc_face = topo.inc_face
        self._inc_corner = np.ascontiguousarray(sheet.positions[:, topo.vert].T)

    @cached_property
    def _levels(self) -> list:
        """The numpy walk's tree levels: (members, parents, turning, which) per depth."""
        topo, turn_of = self._topo, self._turn_of
        out = []
        for members, parents in topo.levels:
            turning = np.array([k in turn_of for k in members.tolist()], dtype=bool)
            which = np.array([turn_of[k] for k in members.tolist() if k in turn_of], dtype=int)
            out.append((members, parents, turning, which))
        return out

    @cached_property
    def _groups(self) -> list:
        """The numpy walk's faces by cycle length: (faces, their (3, k) corner blocks, where
        their incidences go)."""
        out = []
        for fs, cols, where in self._topo.groups:
            # Each face's corners as a (3, k) C-ordered block, as the lone product gets them.
            corners = np.ascontiguousarray(self.sheet.positions[:, cols].transpose(1, 0, 2))
            out.append((fs, corners, where))
        return out

    def _rotations(self, t: np.ndarray) -> np.ndarray:
        """(T, E, 3, 3): each turning edge's rotation at each fraction, as rotation_matrices
        computes it (same operations in the same order, element by element)."""
        k = self._axis
        kx = np.zeros((len(k), 3, 3))
        kx[:, 0, 1], kx[:, 0, 2] = -k[:, 2], k[:, 1]
        kx[:, 1, 0], kx[:, 1, 2] = k[:, 2], -k[:, 0]
        kx[:, 2, 0], kx[:, 2, 1] = -k[:, 1], k[:, 0]
        angles = t[:, None] * self._angle[None]  # (T, E)
        s = np.sin(angles)[..., None, None]
        c = np.cos(angles)[..., None, None]
        return np.eye(3)[None, None] + s * kx[None] + (1.0 - c) * vec.matmul(kx, kx)[None]

    def motions(self, t) -> tuple[np.ndarray, np.ndarray]:
        """Each face's rigid motion from its start place at fractions t (T,): rotations
        (T, f, 3, 3) and translations (T, f, 3), indexed by face."""
        t = np.asarray(t, dtype=float).reshape(-1)
        n = len(self.tree)
        rot = np.empty((len(t), n, 3, 3))
        shift = np.empty((len(t), n, 3))
        rot[:, 0] = np.eye(3)
        shift[:, 0] = 0.0
        turn = self._rotations(t)
        for members, parents, turning, which in self._levels:
            rf, tf = rot[:, parents], shift[:, parents]
            if which.size:
                r, p = turn[:, which], self._pivot[which]
                # Turn about the edge's start line, then move with the parent face.
                rp = vec.matvec(r, p[None])
                moved = vec.matvec(rf[:, turning], p[None] - rp) + tf[:, turning]
                rf[:, turning] = vec.matmul(rf[:, turning], r)
                tf[:, turning] = moved
            rot[:, members], shift[:, members] = rf, tf
        return rot[:, self._slot], shift[:, self._slot]

    def faces_at(self, t: float) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        """Each face's rigid motion (R (3,3), translation (3,)) from its start place at fraction t."""
        rot, shift = self.motions(np.array([t]))
        return {f: (rot[0, f], shift[0, f]) for f in range(self.sheet.face_count)}

    def positions_many(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(T, 3, n) positions at fractions t (T,), and per fraction the largest disagreement
        between faces on a vertex (T,)."""
        return self.sample(t)[:2]

    def sample(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """positions_many(t) and the faces' motions(t) they come from."""
        t = np.asarray(t, dtype=float).reshape(-1)
        kernel = kinematics_jit.compiled()
        if kernel is not None:
            return kinematics_jit.walk(kernel, self, t)
        return self.sample_numpy(t)

    def sample_numpy(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """sample(t) by numpy alone (the compiled walk gives these numbers bit for bit)."""
        t = np.asarray(t, dtype=float).reshape(-1)
        rot, shift = self.motions(t)
        placed = np.empty((len(t), self._incidences, 3))
        for faces, corners, where in self._groups:
            p = vec.matmul(rot[:, faces], corners[None]) + shift[:, faces, :, None]  # (T, Fk, 3, k)
            placed[:, where] = p.transpose(0, 1, 3, 2).reshape(len(t), -1, 3)
        out = np.full((len(t), self.sheet.vertex_count, 3), np.nan)
        have = self._first >= 0
        out[:, have] = placed[:, self._first[have]]
        d = placed[:, self._later] - placed[:, self._later_first]
        dist = np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2])
        worst = dist.max(axis=1) if dist.shape[1] else np.zeros(len(t))
        return np.ascontiguousarray(out.transpose(0, 2, 1)), worst, rot, shift

    def positions_at(self, t: float) -> tuple[np.ndarray, float]:
        """(3, n) positions at fraction t, and the largest disagreement between faces on a vertex."""
        out, worst = self.positions_many(np.array([t]))
        return out[0], float(worst[0])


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
    change = {e: targets[e] - current[e] for e in targets if abs(targets[e] - current[e]) > ANGLE_CHANGE_DEG}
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
    constraints = Constraints(a, b, vec.norm(sheet.paper[a] - sheet.paper[b]), solved)

    def seeded(t: np.ndarray) -> np.ndarray:
        return kin.positions_many(t)[0]

    path = CompoundPath(sheet.positions, seeded, constraints, names, end=end[:, solved])

    def solver(_a, posed, t):
        return path.at(t, posed)

    approach = solver(None, seeded(np.array([APPROACH_LEG])), np.array([APPROACH_LEG]))[0]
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
    if rep.max_rel_err > STRETCH:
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
        if abs(abs(a) - 180.0) < SEAM_DEG:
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
