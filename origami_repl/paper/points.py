"""Named points: places on the paper that move with it and keep their names through every fold.

A named point is stored by its flat-sheet coordinates (u, v). Its position in any state is found
from the face holding it, as an affine combination of three of that face's vertices: faces are
rigid, so the same weights hold in every frame of a step (no Python loop per frame).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Mapping

import numpy as np

from . import vec
from ..errors import FoldError, UnknownPointError
from .geometry import line_intersection_2d, point_in_convex, viewer_facing
from .sheet import Sheet
from .tolerances import ON_LINE


@dataclass(frozen=True)
class PaperPoint:
    """A point of the paper, by its place (u, v) on the flat sheet."""

    u: float
    v: float

    @property
    def uv(self) -> np.ndarray:
        return np.array([self.u, self.v])


def faces_holding(sheet: Sheet, uv: np.ndarray) -> list[int]:
    """Faces (by index) whose flat-sheet polygon contains uv (more than one on a shared edge)."""
    return [int(f) for f in sheet.faces_holding(np.asarray(uv, dtype=float))]


def anchor(sheet: Sheet, uv: np.ndarray, face: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(vertex ids (3,), weights (3,)) with uv = sum w_i paper[i], in `face` or a face holding uv."""
    if face is None:
        fs = faces_holding(sheet, uv)
        if not fs:
            raise FoldError("that point is not on the paper")
        face = fs[0]
    ids = _triple(sheet, sheet.faces[face])
    m = np.vstack([sheet.paper[ids].T, np.ones(3)])
    w = vec.solve(m, np.array([uv[0], uv[1], 1.0]))
    return ids, w


def position(sheet: Sheet, point: PaperPoint, positions: np.ndarray | None = None) -> np.ndarray:
    """Where `point` is (3,) in this state (or in `positions`, a (3, n) frame of the same mesh)."""
    ids, w = anchor(sheet, point.uv)
    pos = sheet.positions if positions is None else positions
    return vec.mm(pos[:, ids], w)


def lookup(points: Mapping[str, PaperPoint], name: str) -> PaperPoint:
    """The named point, or an error that lists the known names and the nearest one."""
    try:
        return points[name]
    except KeyError:
        known = " ".join(sorted(points, key=_name_order))
        hint = _nearest(name, points)
        msg = f"unknown point '{name}'; known: {known}" if known else f"unknown point '{name}'"
        if hint:
            msg += f" (did you mean '{hint}'?)"
        raise UnknownPointError(msg, subject=name) from None


def _name_order(name: str):
    return (name[0].lower(), name[0].islower(), len(name), name)


def _nearest(name: str, points: Mapping[str, PaperPoint]) -> str | None:
    if len(points) == 0:
        return None
    same_letter = [p for p in points if p.lower() == name.lower() or p[0].lower() == name[0].lower()]
    return sorted(same_letter, key=_name_order)[0] if same_letter else None


# ---- defining points -------------------------------------------------------------------------


def _paper_point_at(sheet: Sheet, target3d: np.ndarray, preferred_uv: np.ndarray, name: str) -> PaperPoint:
    """The paper point at `target3d`: `preferred_uv` if it is there (the same layer as the points
    it was made from), else the point of the topmost layer lying there."""
    eps = sheet.eps * ON_LINE
    if faces_holding(sheet, preferred_uv):
        here = position(sheet, PaperPoint(*preferred_uv))
        if vec.lnorm(here - target3d) <= eps:
            return PaperPoint(float(preferred_uv[0]), float(preferred_uv[1]))
    best = None
    for f, cyc in enumerate(sheet.faces):
        xyz = sheet.positions[:, list(cyc)]
        n = sheet.face_normals[f]
        if abs(vec.mm(n, target3d - xyz[:, 0])) > eps:
            continue
        # Express the target in the face's own frame and map back to the flat sheet.
        ids = _triple(sheet, cyc)
        m3 = sheet.positions[:, ids]
        e1, e2 = m3[:, 1] - m3[:, 0], m3[:, 2] - m3[:, 0]
        g = np.array([[vec.mm(e1, e1), vec.mm(e1, e2)], [vec.mm(e1, e2), vec.mm(e2, e2)]])
        rhs = np.array([vec.mm(e1, target3d - m3[:, 0]), vec.mm(e2, target3d - m3[:, 0])])
        s, t = vec.solve(g, rhs)
        p = sheet.paper[ids]
        uv = p[0] + s * (p[1] - p[0]) + t * (p[2] - p[0])
        if not point_in_convex(sheet.paper[list(cyc)], uv, sheet.eps):
            continue
        # Heights along the plane's viewer-facing normal: the layer a person looking sees on top.
        height = sheet.layer[f] * float(vec.snap_parallel(vec.mm(n, viewer_facing(n))))
        if best is None or height > best[0]:
            best = (height, uv)
    if best is None:
        raise FoldError(f"point {name} would not lie on the paper", subject=name)
    return PaperPoint(float(best[1][0]), float(best[1][1]))


def _triple(sheet: Sheet, cyc) -> np.ndarray:
    """Three vertex ids of a face spanning the largest triangle: the best-conditioned frame."""
    c = list(cyc)
    p = sheet.paper[c]
    best, pair = -1.0, (1, 2)
    for j in range(1, len(c)):
        for k in range(j + 1, len(c)):
            (x1, y1), (x2, y2) = p[j] - p[0], p[k] - p[0]
            a = abs(x1 * y2 - y1 * x2)
            if a > best:
                best, pair = a, (j, k)
    return np.array([c[0], c[pair[0]], c[pair[1]]])


def point_on(sheet: Sheet, points, name: str, a: str, b: str, t: Fraction | float) -> PaperPoint:
    """The point at fraction t (0 at a, 1 at b) of segment ab as it lies now."""
    t = float(t)
    if not 0.0 <= t <= 1.0:
        raise FoldError(f"fraction {t:g} is outside 0..1", subject=str(t))
    pa, pb = lookup(points, a), lookup(points, b)
    if a == b:
        raise FoldError(f"segment {a}{b} needs two different points", subject=b)
    xa, xb = position(sheet, pa), position(sheet, pb)
    target = xa + t * (xb - xa)
    return _paper_point_at(sheet, target, pa.uv + t * (pb.uv - pa.uv), name)


def point_mid(sheet: Sheet, points, name: str, a: str, b: str) -> PaperPoint:
    """The midpoint of a and b as they lie now."""
    return point_on(sheet, points, name, a, b, 0.5)


def point_cross(sheet: Sheet, points, name: str, a: str, b: str, c: str, d: str) -> PaperPoint:
    """Where line ab meets line cd, in the plane of the paper that holds them."""
    ps = [lookup(points, n) for n in (a, b, c, d)]
    xs = [position(sheet, p) for p in ps]
    for (n1, n2), (x1, x2) in (((a, b), (xs[0], xs[1])), ((c, d), (xs[2], xs[3]))):
        if vec.lnorm(x2 - x1) <= sheet.eps:
            raise FoldError(f"line {n1}{n2} needs two points apart; {n1} and {n2} lie on each other", subject=n2)
    d1, d2 = xs[1] - xs[0], xs[3] - xs[2]
    normal = np.cross(d1, d2)
    if vec.lnorm(normal) <= sheet.eps * vec.lnorm(d1) * vec.lnorm(d2) / sheet.size:
        raise FoldError(f"lines {a}{b} and {c}{d} are parallel; they do not cross", subject=c)
    if abs(vec.mm(normal / vec.lnorm(normal), xs[2] - xs[0])) > sheet.eps * ON_LINE:
        raise FoldError(f"lines {a}{b} and {c}{d} do not meet (they lie in different planes)", subject=c)
    # Solve x0 + s d1 = x2 + t d2 by least squares in 3-D (the lines are coplanar).
    m = np.stack([d1, -d2], axis=1)
    s, _t = vec.lstsq2(m, xs[2] - xs[0])
    target = xs[0] + s * d1
    flat = line_intersection_2d(ps[0].uv, ps[1].uv, ps[2].uv, ps[3].uv, sheet.eps)
    preferred = flat if flat is not None else ps[0].uv
    return _paper_point_at(sheet, target, preferred, name)


def _typed(names: list[str], k: int) -> dict:
    """subject and occurrence for the k-th name typed on the line (names in typing order), so
    the caret goes under that word even where a name is typed twice (`bisect R A O cross R S`)."""
    return {"subject": names[k], "occurrence": names[:k].count(names[k]) + 1}


def point_bisect(sheet: Sheet, points, name: str, a: str, v: str, b: str,
                 line: tuple[str, str] | None = None) -> PaperPoint:
    """Where the bisector of the angle a-v-b (its corner at v) crosses segment ab, or the line
    through `line`, as the points lie now: the end of the crease that lays side va onto side vb.

    Without `line` the crossing divides ab as va : vb (the angle-bisector theorem), which is
    how it is computed, so a kite fold's point is exact along its edge.
    """
    typed = [name, a, v, b, *(line or ())]
    ps = [lookup(points, n) for n in (a, v, b)]
    xa, xv, xb = (position(sheet, p) for p in ps)
    for k, x in ((1, xa), (3, xb)):
        if vec.lnorm(x - xv) <= sheet.eps:
            raise FoldError(f"the angle {a}{v}{b} needs {typed[k]} apart from its corner {v}; they lie on each "
                            "other", **_typed(typed, k))
    la, lb = float(vec.lnorm(xa - xv)), float(vec.lnorm(xb - xv))
    side_a, side_b = (xa - xv) / la, (xb - xv) / lb
    if vec.lnorm(np.cross(side_a, side_b)) <= sheet.eps / sheet.size:
        raise FoldError(f"{a}, {v} and {b} lie on one line: the angle {a}{v}{b} has no corner to bisect",
                        **_typed(typed, 2))
    if line is None:
        t = la / (la + lb)
        return _paper_point_at(sheet, xa + t * (xb - xa), ps[0].uv + t * (ps[2].uv - ps[0].uv), name)
    c, d = line
    pc, pd = lookup(points, c), lookup(points, d)
    xc, xd = position(sheet, pc), position(sheet, pd)
    if vec.lnorm(xd - xc) <= sheet.eps:
        raise FoldError(f"line {c}{d} needs two points apart; {c} and {d} lie on each other", **_typed(typed, 5))
    direction = side_a + side_b
    along = xd - xc
    normal = np.cross(direction, along)
    if vec.lnorm(normal) <= sheet.eps * vec.lnorm(direction) * vec.lnorm(along) / sheet.size:
        off = np.cross(direction / vec.lnorm(direction), xc - xv)
        if vec.lnorm(off) <= sheet.eps * ON_LINE:
            raise FoldError(f"the bisector of {a}{v}{b} is the line {c}{d} itself; name a line that crosses it",
                            **_typed(typed, 4))
        raise FoldError(f"the bisector of {a}{v}{b} runs parallel to {c}{d}; they do not cross", **_typed(typed, 4))
    if abs(vec.mm(normal / vec.lnorm(normal), xc - xv)) > sheet.eps * ON_LINE:
        raise FoldError(f"the bisector of {a}{v}{b} and line {c}{d} do not meet (they lie in different planes)",
                        **_typed(typed, 4))
    s, u = vec.lstsq2(np.stack([direction, -along], axis=1), xc - xv)
    if s < -sheet.eps / sheet.size:
        raise FoldError(f"line {c}{d} crosses the bisector of {a}{v}{b} behind its corner {v}, "
                        "not inside the angle", **_typed(typed, 4))
    target = xv + s * direction
    # The paper point on the line's own layer, as `on CD u` would name it.
    preferred = pc.uv + u * (pd.uv - pc.uv)
    return _paper_point_at(sheet, target, preferred, name)


def point_square(sheet: Sheet, points, name: str, to: tuple[str, str], through: str,
                 line: tuple[str, str] | None = None) -> PaperPoint:
    """On the line through `through` at right angles to `to`, as the points lie now: where it
    crosses `line`, or without one the foot of that line on `to`."""
    a, b = to
    typed = [name, a, b, through, *(line or ())]
    pa, pb, pt = lookup(points, a), lookup(points, b), lookup(points, through)
    xa, xb, xt = position(sheet, pa), position(sheet, pb), position(sheet, pt)
    along = xb - xa
    length = float(vec.lnorm(along))
    if length <= sheet.eps:
        raise FoldError(f"line {a}{b} needs two points apart; {a} and {b} lie on each other", **_typed(typed, 2))
    n = along / length
    if line is None:
        t = float(vec.mm(xt - xa, along)) / (length * length)
        return _paper_point_at(sheet, xa + t * along, pa.uv + t * (pb.uv - pa.uv), name)
    c, d = line
    pc, pd = lookup(points, c), lookup(points, d)
    xc, xd = position(sheet, pc), position(sheet, pd)
    other = xd - xc
    if vec.lnorm(other) <= sheet.eps:
        raise FoldError(f"line {c}{d} needs two points apart; {c} and {d} lie on each other", **_typed(typed, 5))
    # Off the line ab, `through` and ab span the plane the square line lies in; on it, any
    # direction square to ab will do, so cd only has to meet the normal plane.
    plane = np.cross(n, xt - xa)
    plane = plane / vec.lnorm(plane) if vec.lnorm(plane) > sheet.eps else None
    # The square line lies in the plane through `through` normal to ab; cd crosses it there.
    rate = float(vec.mm(other, n))
    if abs(rate) <= sheet.eps / sheet.size * vec.lnorm(other):
        if abs(float(vec.mm(xc - xt, n))) <= sheet.eps * ON_LINE and (plane is None or max(
                abs(float(vec.mm(xc - xa, plane))), abs(float(vec.mm(xd - xa, plane)))) <= sheet.eps * ON_LINE):
            raise FoldError(f"line {c}{d} is the square line through {through} itself; name a line that "
                            "crosses it", **_typed(typed, 4))
        raise FoldError(f"line {c}{d} runs square to {a}{b} too: it never crosses the square "
                        f"line through {through}", **_typed(typed, 4))
    u = float(vec.mm(xt - xc, n)) / rate
    target = xc + u * other
    if plane is not None and abs(float(vec.mm(target - xa, plane))) > sheet.eps * ON_LINE:
        raise FoldError(f"line {c}{d} and the square line through {through} do not meet "
                        "(they lie in different planes)", **_typed(typed, 4))
    return _paper_point_at(sheet, target, pc.uv + u * (pd.uv - pc.uv), name)


def corner_points(size: float, names: tuple[str, str, str, str] = ("A", "B", "C", "D")) -> dict[str, PaperPoint]:
    """The corners of a fresh square, counter-clockwise from the first at the origin (A, B, C, D)."""
    s = float(size)
    places = ((0.0, 0.0), (s, 0.0), (s, s), (0.0, s))
    return {n: PaperPoint(*uv) for n, uv in zip(names, places)}


__all__ = [
    "PaperPoint",
    "anchor",
    "corner_points",
    "faces_holding",
    "lookup",
    "point_bisect",
    "point_cross",
    "point_mid",
    "point_on",
    "point_square",
    "position",
]
