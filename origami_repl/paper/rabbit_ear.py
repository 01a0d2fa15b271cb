"""The rabbit-ear fold by name: `rabbit A B C [toward P]`, the ear at the middle point B.

How a book does it: the edges BA and BC are folded down to the line AC at once, along the
bisectors of the angles at A and C; the corner B rises as a two-layer flap (the ear) that is
flattened to one side. Its crease pattern, with I the incenter of ABC and T the incircle's touch
point on the side the ear is laid toward (on BA for `toward A`, on BC for `toward C`):

    AI, CI   valley   the bisectors: the triangle's two sides come down to AC
    BI       valley   the ear's spine: the ear's two layers close on each other
    IT       mountain the ear turns back over the flap it lies on

One vertex of degree 4 at I, three valleys and a mountain (Maekawa). Its sectors are
AIC = 90 + B/2 and BIT = 90 - B/2, CIB = 90 + A/2 and TIA = 90 - A/2 (toward A; toward C swap the
names): opposite sectors sum to 180 degrees, so the vertex folds flat (Kawasaki). The smallest
sector BIT lies between the spine and the mountain, as the big-little-big rule asks.

The end state (toward A, F the touch point on AC): the triangle AIC stays, ATI lands on AFI, CBI
turns over CI (so T's twin on BC lands on F), and the ear TBI stands on IF laid over the A side:
B ends on the line AC, |FB| = |TB| from F toward A. Valleys are seen from the viewer; every layer
lying inside the triangle folds (a two-layer triangle folds both together), each layer's creases
taking the sense the world motion gives its own front.

A degree-4 vertex folds rigidly from flat along one branch, where each region turns about I
by a rotation known in closed form (_Vertex4). So the motion is a keyed.Path (as the narrowed
reverse fold's closing is) through keyed.keyed_fold, the collapse machinery: the target fold
angles per edge, Maekawa's count, the creases remembered, the layer order read off a frame just
before the end and the stretch check over every frame. Newton's method is not needed here, and
would do harm: the distances within faces do not hold a crease made before (pre-creased
bisectors run on across the far flap), and solved frames bent the far flap along one by up to
44 degrees; the rotations keep every region flat.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Mapping

import numpy as np

from . import vec
from ..errors import FoldError
from .geometry import convex_overlap, cross3 as _cross3, orthonormal_frame, rotation_matrices, unit, viewer_facing
from .keyed import Path, keyed_fold
from .motion import Step
from .points import PaperPoint, lookup, position
from .sheet import Sheet
from .split import split_faces
from .tolerances import ON_LINE, PARALLEL, SEAM_DEG

FLAT = 180.0

# Regions of the triangle, and the world sense (+1 valley toward the viewer) of the crease
# between two of them. NEAR is the flap on the side the ear is laid toward, FAR the other.
FIXED, NEAR, EAR, FAR = "fixed", "near", "ear", "far"
SENSES = {
    frozenset((NEAR, FIXED)): 1.0,  # the bisector at the near corner
    frozenset((FAR, FIXED)): 1.0,  # the bisector at the far corner
    frozenset((EAR, FAR)): 1.0,  # the spine BI
    frozenset((EAR, NEAR)): -1.0,  # IT: the ear turns back over the near flap
}


@dataclass(frozen=True)
class Triangle:
    """The rabbit ear's points in space (3,) each: the corners, the incenter, the touch points
    (t on B-near, where the ear's mountain crease ends; f on AC), and the paper's plane."""

    near: np.ndarray
    b: np.ndarray
    far: np.ndarray
    i: np.ndarray
    t: np.ndarray
    f: np.ndarray
    g: np.ndarray  # unit normal of the paper's plane, toward the viewer

    def wedges(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Each region as the angle at I between two crease rays (each under 180 degrees),
        running on beyond the triangle's sides."""
        return {
            FIXED: (self.near, self.far),
            NEAR: (self.near, self.t),
            EAR: (self.t, self.b),
            FAR: (self.far, self.b),
        }

    def wedge_of(self, x: np.ndarray, tol: float) -> str | None:
        for kind, (u, v, turn, lu, lv) in self._rays.items():
            if turn * (vec.mm(_cross3(u, x - self.i), self.g)) >= -tol * lu and \
                    turn * (vec.mm(_cross3(x - self.i, v), self.g)) >= -tol * lv:
                return kind
        return None

    @cached_property
    def _rays(self) -> dict[str, tuple]:
        """Each wedge's rays from I, its turn and the rays' lengths: the same for every point asked."""
        out = {}
        for kind, (p, q) in self.wedges().items():
            u, v = p - self.i, q - self.i
            out[kind] = (u, v, np.sign(vec.mm(_cross3(u, v), self.g)), vec.lnorm(u), vec.lnorm(v))
        return out


def incircle(xa: np.ndarray, xb: np.ndarray, xc: np.ndarray):
    """(I, touch point on BA, on BC, on AC) of the triangle ABC, points (3,) in space."""
    a, b, c = vec.lnorm(xc - xb), vec.lnorm(xa - xc), vec.lnorm(xb - xa)
    s = (a + b + c) / 2.0
    i = (a * xa + b * xb + c * xc) / (a + b + c)
    return i, xb + (s - b) * unit(xa - xb), xb + (s - b) * unit(xc - xb), xa + (s - a) * unit(xc - xa)


def _inside(tri, x: np.ndarray, g: np.ndarray, tol: float) -> bool:
    """x (3,) inside the triangle tri (three (3,) points) seen along g, border within tol."""
    return _inside_test(tri, g, tol)(x)


def _inside_test(tri, g: np.ndarray, tol: float):
    """_inside(tri, x, g, tol) as a function of x, its edges taken once."""
    p, q, r = tri
    turn = np.sign(vec.mm(_cross3(q - p, r - p), g))
    edges = [(u, v - u, -tol * vec.lnorm(v - u)) for u, v in ((p, q), (q, r), (r, p))]

    def inside(x: np.ndarray) -> bool:
        for u, d, bound in edges:
            if turn * (vec.mm(_cross3(d, x - u), g)) < bound:
                return False
        return True

    return inside


def _in_plane(sheet: Sheet, origin: np.ndarray, g: np.ndarray) -> np.ndarray:
    """bool (f,): faces lying in the plane through origin with normal g."""
    off = np.abs(vec.mm(g, sheet.positions - origin[:, None]))
    flat = np.abs(vec.mm(sheet.face_normals, g)) > 1.0 - PARALLEL
    return np.array([flat[f] and off[list(c)].max() <= sheet.eps * ON_LINE for f, c in enumerate(sheet.faces)])


def _crossed_along(sheet: Sheet, faces, p: np.ndarray, q: np.ndarray, g: np.ndarray) -> set[int]:
    """Faces of `faces` whose interior the segment pq crosses from border to border (the
    segment does not end inside them)."""
    u = unit(q - p)
    w = np.cross(g, u)
    length = float(vec.lnorm(q - p))
    tol = sheet.eps * ON_LINE
    out = set()
    for f in faces:
        cyc = list(sheet.faces[f])
        rel = sheet.positions[:, cyc] - p[:, None]
        s, t = vec.mm(w, rel), vec.mm(u, rel)
        if not (s.max() > tol and s.min() < -tol):
            continue
        cross = [t[k] for k in range(len(cyc)) if abs(s[k]) <= tol]
        for k in range(len(cyc)):
            m = (k + 1) % len(cyc)
            if (s[k] > tol and s[m] < -tol) or (s[k] < -tol and s[m] > tol):
                cross.append(t[k] + (t[m] - t[k]) * s[k] / (s[k] - s[m]))
        if min(cross) >= -tol and max(cross) <= length + tol:
            out.add(int(f))
    return out


def _split_along(sheet: Sheet, origin: np.ndarray, faces: set[int], p: np.ndarray, direction: np.ndarray, g: np.ndarray):
    """Split `faces` along the line through p; (sheet, origin of every new face in the first sheet)."""
    if not faces:
        return sheet, origin
    res = split_faces(sheet, p, unit(np.cross(g, direction)), only=faces)
    return res.sheet, origin[res.origin]


def _creased(sheet: Sheet, tri: Triangle, keep) -> tuple[Sheet, np.ndarray]:
    """The sheet with the rabbit ear's four creases cut into the faces in the plane (those whose
    first-sheet face is in `keep`, or all): first the faces holding I along the line BI (which runs
    on beyond I into the triangle that stays), then the segments from I to A, C, B and T."""
    origin = np.arange(sheet.face_count)
    plane = lambda s: [f for f in np.flatnonzero(_in_plane(s, tri.i, tri.g)) if keep is None or origin[f] in keep]
    holding = {f for f in plane(sheet) if _inside_face(sheet, f, tri.i)}
    s, origin = _split_along(sheet, origin, holding, tri.i, tri.b - tri.i, tri.g)
    for end in (tri.near, tri.far, tri.b, tri.t):
        s, origin = _split_along(s, origin, _crossed_along(s, plane(s), tri.i, end, tri.g), tri.i, end - tri.i, tri.g)
    return s, origin


def _inside_face(sheet: Sheet, f: int, x: np.ndarray) -> bool:
    """x (3,), a point of the face's plane, within face f (border included)."""
    cyc = list(sheet.faces[f])
    pos = sheet.positions[:, cyc]
    n = sheet.face_normals[f]
    tol = sheet.eps * ON_LINE
    for k in range(len(cyc)):
        d = pos[:, (k + 1) % len(cyc)] - pos[:, k]
        if vec.mm(_cross3(d, x - pos[:, k]), n) < -tol * vec.lnorm(d):
            return False
    return True


def _classify(sheet: Sheet, tri: Triangle) -> tuple[list, np.ndarray]:
    """Each face's region (FIXED, NEAR, EAR, FAR: the angle at I its centre lies in, or None off
    the plane), and whether it lies wholly in the closed triangle."""
    tol = sheet.eps * ON_LINE
    plane = _in_plane(sheet, tri.i, tri.g)
    inside = _inside_test((tri.near, tri.b, tri.far), tri.g, tol)
    known: dict[int, bool] = {}  # vertex -> inside: a vertex is a corner of several faces
    kinds, within = [], np.zeros(sheet.face_count, dtype=bool)
    for f, cyc in enumerate(sheet.faces):
        pos = sheet.positions[:, list(cyc)]
        if not plane[f]:
            kinds.append(None)
            continue
        kinds.append(tri.wedge_of(pos.mean(axis=1), 0.0))
        ok = True
        for k, v in enumerate(cyc):
            if v not in known:
                known[v] = inside(pos[:, k])
            if not known[v]:
                ok = False
                break
        within[f] = ok
    return kinds, within


def _moving(sheet: Sheet, kinds, within) -> np.ndarray:
    """bool (f,): the faces that fold. The faces in the ear's three regions, taken in pieces
    joined across any edge (and on through faces off the plane); a piece folds if it lies wholly
    inside the triangle, a layer running on beyond its sides stays."""
    movable = np.array([k in (NEAR, EAR, FAR) for k in kinds])
    outside = np.array([k is None for k in kinds])
    neighbours: dict[int, list[int]] = {}
    for fs in sheet.edge_faces.values():
        if len(fs) == 2:
            neighbours.setdefault(fs[0], []).append(fs[1])
            neighbours.setdefault(fs[1], []).append(fs[0])
    out = np.zeros(sheet.face_count, dtype=bool)
    seen = np.zeros(sheet.face_count, dtype=bool)
    for seed in np.flatnonzero(movable):
        if seen[seed]:
            continue
        piece, stack = [], [int(seed)]
        while stack:
            f = stack.pop()
            if seen[f]:
                continue
            seen[f] = True
            piece.append(f)
            stack.extend(g for g in neighbours.get(f, []) if not seen[g] and (movable[g] or outside[g]))
        if all(movable[f] and within[f] for f in piece):
            out[piece] = True
    return out


def _sides_overrun(sheet: Sheet, kinds, tri: Triangle, corners, b: str) -> list[str]:
    """The triangle's sides at the ear (as 'BA') beyond which paper of the ear's regions lies."""
    tol = sheet.eps * ON_LINE
    out = []
    for name, x in corners:
        inward = np.cross(tri.g, x - tri.b)
        inward = inward if vec.mm(inward, tri.i - tri.b) > 0 else -inward
        inward = unit(inward)
        beyond = any(vec.mm(inward, sheet.positions[:, v] - tri.b) < -tol
                     for f, k in enumerate(kinds) if k in (NEAR, EAR, FAR) for v in sheet.faces[f])
        if beyond:
            out.append(f"{b}{name}" if len(b) == len(name) == 1 else f"{b} {name}")
    return out


def rabbit_fold(
    sheet: Sheet, points: Mapping[str, PaperPoint], a: str, b: str, c: str, toward: str | None, frames: int, text: str = ""
) -> Step:
    """`rabbit A B C [toward P]`: the rabbit ear of the triangle ABC at B, laid toward A (the
    default) or C. Every layer lying wholly inside the triangle folds; see the module docstring."""
    what = f"the rabbit ear of {a}{b}{c}" if all(len(n) == 1 for n in (a, b, c)) else f"the rabbit ear of {a} {b} {c}"
    names = (a, b, c)
    xs = [position(sheet, lookup(points, n)) for n in names]
    toward = a if toward is None else toward
    if len(set(names)) < 3:
        raise FoldError(f"{what}: a rabbit ear needs a triangle of three different points", subject=c if a == c or b == c else b, occurrence=2)
    if toward not in (a, c):
        raise FoldError(
            f"{what}: the ear can lie toward {a} or {c}, the triangle's other corners, not {toward}",
            subject=toward, occurrence=names.count(toward) + 1,  # the word after `toward`
        )
    for k, (n1, x1) in enumerate(zip(names, xs)):
        for n2, x2 in list(zip(names, xs))[k + 1 :]:
            if vec.lnorm(x1 - x2) <= sheet.eps * ON_LINE:
                raise FoldError(f"{what}: {n1} and {n2} lie on each other; a rabbit ear needs a triangle", subject=n2)
    normal = np.cross(xs[1] - xs[0], xs[2] - xs[0])
    scale = vec.lnorm(xs[1] - xs[0]) * vec.lnorm(xs[2] - xs[0])
    if vec.lnorm(normal) <= 1e-9 * scale:
        raise FoldError(f"{what}: {a}, {b} and {c} lie on one line; a rabbit ear needs a triangle", subject=c)
    g = viewer_facing(unit(normal))
    i, t_ba, t_bc, f = incircle(*xs)
    near, far, t = (xs[0], xs[2], t_ba) if toward == a else (xs[2], xs[0], t_bc)
    tri = Triangle(near, xs[1], far, i, t, f, g)
    for n, x in zip(names, xs):
        if not any(_inside_face(sheet, k, x) for k in np.flatnonzero(_in_plane(sheet, i, g))):
            raise FoldError(f"{what}: {a}, {b} and {c} do not lie on one flat layer of the paper (no paper lying in their plane holds {n})", subject=n)
    # Trial: crease every layer in the plane, see which pieces can fold, then crease only those.
    trial, trial_origin = _creased(sheet, tri, None)
    kinds, within = _classify(trial, tri)
    moving = _moving(trial, kinds, within)
    if not moving.any():
        sides = _sides_overrun(trial, kinds, tri, ((a, xs[0]), (c, xs[2])), b)
        raise FoldError(
            f"{what}: the paper runs on beyond {' and '.join(sides) or f'{b}{a} or {b}{c}'}, so no flap lies inside the "
            "triangle (a rabbit ear folds a triangle whose sides at the ear are edges of the paper, cut or folded)",
            subject=b,
        )
    keep = {int(o) for o in trial_origin[moving]}
    start, _ = _creased(sheet, tri, keep)
    kinds, within = _classify(start, tri)
    moving = _moving(start, kinds, within)
    region = [k if moving[f] else FIXED for f, k in enumerate(kinds)]
    _refuse_layers_above(start, tri, moving, what)
    targets = _targets(start, tri, moving, region, kinds, what, ((a, xs[0]), (c, xs[2])), b)
    root = _root(start, ~moving)
    path, k = _rigid_path(start, tri, region, targets, what)
    step = keyed_fold(start, points, [path], root, frames, text, "rabbit", what)
    # How fast each pair of creases folds: tan(half the angle) = tau * speed, tau running 0 -> inf.
    step.info.update(ear=b, toward=toward, speeds={"bisector " + toward: 1.0 / np.sqrt(k), "bisector " + (c if toward == a else a): np.sqrt(k)})
    return step


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    return rotation_matrices(axis, np.array([angle]))[0]


class _Vertex4:
    """The rigid motion of the degree-4 vertex at I, as rotations about I of the three regions.

    The near flap turns about IA (toward the viewer) by rho, the far flap about IC by psi; the ear
    is the one rotation taking the rays IB and IT to where those flaps carry them, so it needs
    their angle kept: IT' . IB' = IT . IB, one equation in psi for each rho. A flat-foldable
    degree-4 vertex has two branches through the flat state, on each of which
    tan(psi / 2) = k tan(rho / 2) for a constant k (each crease pair folds in step); the two
    branches differ in which of IB and IT is the mountain. k is found once, at rho = 90 degrees,
    on the branch whose IT is the mountain."""

    def __init__(self, tri: Triangle):
        self.i = tri.i
        g = tri.g
        self.a, self.c = unit(tri.near - tri.i), unit(tri.far - tri.i)
        self.b, self.d = unit(tri.b - tri.i), unit(tri.t - tri.i)
        # Each flap's turn that lifts it toward the viewer.
        self.sa = np.sign(vec.mm(np.cross(self.a, self.d), g))
        self.sc = np.sign(vec.mm(np.cross(self.c, self.b), g))
        self.g = g

    def psi_roots(self, rho: float) -> list[float]:
        """The far flap's turns that keep the ear's angle with the near flap turned by rho."""
        d1 = vec.mm(_rotation(self.a, self.sa * rho), self.d)
        along = (vec.mm(self.c, self.b)) * self.c
        k0, k1, k2 = vec.mm(d1, along), vec.mm(d1, self.b - along), vec.mm(d1, self.sc * np.cross(self.c, self.b))
        x = (vec.mm(self.d, self.b) - k0) / np.sqrt(k1 * k1 + k2 * k2)
        if abs(x) > 1.0 + 1e-12:
            return []
        phase, spread = np.arctan2(k2, k1), np.arccos(np.clip(x, -1.0, 1.0))
        return [float(phase + spread), float(phase - spread)]

    def rotations(self, rho: float, psi: float) -> dict[str, np.ndarray]:
        rn = _rotation(self.a, self.sa * rho)
        rf = _rotation(self.c, self.sc * psi)
        re = vec.mm(orthonormal_frame(vec.mm(rf, self.b), vec.mm(rn, self.d)), orthonormal_frame(self.b, self.d).T)
        return {FIXED: np.eye(3), NEAR: rn, FAR: rf, EAR: re}

    def ear_mountain(self, rho: float, psi: float) -> bool:
        """Whether the ear turns to the near flap's back at IT: the ear relative to that flap (a
        turn about IT) carries B below the flap's plane, seen with the flap's front up."""
        r = self.rotations(rho, psi)
        return float(vec.mm(vec.mm(vec.mm(r[NEAR].T, r[EAR]), self.b), self.g)) < 0.0


def _rigid_path(start: Sheet, tri: Triangle, region, targets: dict, what: str) -> tuple[Path, float]:
    """The fold as a keyed.Path (every frame the three regions' exact rotations about I), and k."""
    v4 = _Vertex4(tri)
    half = np.pi / 2
    ks = [np.tan(psi / 2.0) for psi in v4.psi_roots(half)]
    ks = [k for k in ks if k > 0 and v4.ear_mountain(half, 2.0 * np.arctan(k))]
    if not ks:
        raise FoldError(f"{what}: the creases at the incenter cannot fold together rigidly")
    k = ks[0]
    vertex_region = {}
    for f, cyc in enumerate(start.faces):
        if region[f] != FIXED:
            for v in cyc:
                vertex_region[v] = region[f]
    groups = {r: np.array(sorted(v for v, q in vertex_region.items() if q == r), dtype=int) for r in (NEAR, EAR, FAR)}
    x0 = start.positions
    centre = tri.i[:, None]

    def angles(t: float) -> tuple[float, float]:
        # Both pairs of creases sweep evenly: tan(rho/2) = tau / sqrt k, tan(psi/2) = tau sqrt k.
        s, c = np.sin(half * t), np.cos(half * t)
        return 2.0 * np.arctan2(s, c * np.sqrt(k)), 2.0 * np.arctan2(s * np.sqrt(k), c)

    def positions(t: float) -> np.ndarray:
        if t <= 0.0:
            return x0
        rho, psi = angles(min(t, 1.0))
        rot = v4.rotations(rho, psi)
        out = x0.copy()
        for r, idx in groups.items():
            if len(idx):
                out[:, idx] = vec.mm(rot[r], x0[:, idx] - centre) + centre
        return out

    got = start.fold_angles(positions(1.0))
    if any(abs(abs(got[e]) - FLAT) > SEAM_DEG for e in targets):
        raise FoldError(f"{what}: the creases at the incenter do not fold flat together")
    return Path(positions, targets), float(k)


def _targets(start: Sheet, tri: Triangle, moving, region, kinds, what: str, corners, b: str) -> dict:
    """Each crease edge's end fold angle: the world sense of its line, on each layer's own front.
    `corners` is ((A's name, its point), (C's name, its point)), for the messages."""
    angles = start.settled_fold_angles()
    normals = start.face_normals
    out, torn = {}, []
    (a, _), (c, _) = corners
    for e, fs in start.edge_faces.items():
        if len(fs) != 2 or not (moving[fs[0]] or moving[fs[1]]):
            continue
        r0, r1 = region[fs[0]], region[fs[1]]
        if r0 == r1:
            continue
        pair = frozenset((r0, r1))
        staying = [k for k in fs if not moving[k]]
        if pair not in SENSES or any(kinds[k] != FIXED for k in staying):
            torn.extend(staying)
            continue
        if abs(angles[e]) > SEAM_DEG:
            raise FoldError(f"{what}: a crease of the ear runs along a fold already made; unfold it first", subject=b)
        out[e] = FLAT * SENSES[pair] * np.sign(vec.mm(normals[fs[0]], tri.g))
    if torn:
        # Name the side the paper runs on beyond, where the flap is joined to it.
        kinds_torn = [NEAR if f in torn else None for f in range(start.face_count)]
        sides = _sides_overrun(start, kinds_torn, tri, corners, b)
        where = f"to the paper beyond {' and '.join(sides)}" if sides else "to the rest"
        raise FoldError(f"{what} would tear the paper: the triangle's flap is joined {where} away from the creases at {a} and {c}", subject=b)
    return out


def _refuse_layers_above(start: Sheet, tri: Triangle, moving, what: str) -> None:
    """The folding layers must be the top of the stack where they lie: a layer that stays and
    lies over them would be passed through."""
    g = tri.g
    height = start.layer * vec.snap_parallel(vec.mm(start.face_normals, g))
    e1 = unit(np.cross(g, [1.0, 0.0, 0.0]) if abs(g[0]) < 0.9 else np.cross(g, [0.0, 1.0, 0.0]))
    e2 = np.cross(g, e1)
    flat = lambda xyz: np.stack([vec.mm(e1, xyz), vec.mm(e2, xyz)], axis=1)
    polygon = {f: flat(start.positions[:, list(c)]) for f, c in enumerate(start.faces)}
    whole = flat(np.array([tri.near, tri.b, tri.far]).T)
    low = height[moving].min()
    for s in np.flatnonzero(_in_plane(start, tri.i, g) & ~moving):
        if height[s] <= low or not convex_overlap(polygon[int(s)], whole, start.eps):
            continue
        for m in np.flatnonzero(moving):
            if height[s] > height[m] and convex_overlap(polygon[int(s)], polygon[int(m)], start.eps):
                raise FoldError(f"{what}: a layer lies over the triangle's flap and would be passed through; fold it out of the way first")


def _root(sheet: Sheet, allowed: np.ndarray) -> int:
    """The face held still: the largest that stays, the lowest on a tie."""
    z = sheet.layer * sheet.face_normals[:, 2]
    return max(np.flatnonzero(allowed), key=lambda f: (round(float(sheet.face_areas[f]), 6), -z[f], -f))
