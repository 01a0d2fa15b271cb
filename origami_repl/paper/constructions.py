"""The single-fold constructions of origami: the Huzita-Justin (Huzita-Hatori) operations.

Each operation finds the crease line(s) of one flat fold stated by incidences, in the plane of the
flat sheet (2-D, the sheet's own (u, v) coordinates, as named points are stored: points.py):

- O1 ``through(p1, p2)``: the crease through two points.
- O2 ``point_onto_point(p1, p2)``: p1 onto p2, the perpendicular bisector.
- O3 ``line_onto_line(l1, l2)``: l1 onto l2; two crossing lines have two bisectors, parallel
  lines one midline.
- O4 ``through_square_to(p, l)``: through p, perpendicular to l.
- O5 ``point_onto_line_through(p1, l1, p2)``: p1 onto l1 with the crease through p2 (0, 1 or 2).
- O6 ``two_points_onto_two_lines(p1, l1, p2, l2)``: p1 onto l1 and p2 onto l2 at once, the
  roots of a cubic (0 to 3 creases).
- O7 ``point_onto_line_square_to(p1, l1, l2)``: p1 onto l1 with the crease perpendicular to l2.

Every operation returns all its solutions, each a Crease2D: a point and a unit direction, plus
`moves`, a point on the side that moves (the side holding the point that lands; None for O1 and
O4, where no point lands) and `lands`, where the first point named lands (None likewise). A
construction that cannot be stated (two points that coincide, a line of zero length) raises
ConstructionError; one with no solution returns an empty list. Solutions are in a stated order,
documented per operation, so a person can pick one by number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Relative tolerance: lengths below this times the construction's own size count as zero.
REL_EPS = 1e-9


class ConstructionError(ValueError):
    """A construction that cannot be stated: its points coincide or a line has no direction."""


@dataclass(frozen=True)
class Line2D:
    """The line through `point` along unit `direction` (both (2,) arrays)."""

    point: np.ndarray
    direction: np.ndarray

    @staticmethod
    def through(a, b) -> "Line2D":
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        d = b - a
        n = math.hypot(d[0], d[1])
        if n <= REL_EPS * max(1.0, _size(a, b)):
            raise ConstructionError("a line needs two points apart")
        return Line2D(a, d / n)

    @property
    def normal(self) -> np.ndarray:
        return _perp(self.direction)

    def distance(self, x) -> float:
        """Unsigned distance of point x from the line."""
        return abs(self.signed(x))

    def signed(self, x) -> float:
        """Signed distance of x from the line, positive on the left of the direction."""
        return float(np.dot(np.asarray(x, dtype=float) - self.point, self.normal))

    def reflect(self, x) -> np.ndarray:
        """x mirrored in the line (where a flat fold along it puts x)."""
        x = np.asarray(x, dtype=float)
        return x - 2.0 * self.signed(x) * self.normal


@dataclass(frozen=True)
class Crease2D(Line2D):
    """A crease line, with a point on its moving side (`moves`) and where the point named first
    lands (`lands`); both None when the operation lands no point (O1, O4)."""

    moves: np.ndarray | None = None
    lands: np.ndarray | None = None

    def line(self) -> Line2D:
        return Line2D(self.point, self.direction)


def _perp(d) -> np.ndarray:
    return np.array([-d[1], d[0]], dtype=float)


def _unit(d) -> np.ndarray:
    return np.asarray(d, dtype=float) / math.hypot(d[0], d[1])


def _size(*xs) -> float:
    """A length scale for tolerances: the largest coordinate extent of the points given."""
    pts = np.array([np.asarray(x, dtype=float) for x in xs])
    return max(1.0, float(np.max(np.abs(pts)))) if len(pts) else 1.0


def _pt(x) -> np.ndarray:
    return np.asarray(x, dtype=float).reshape(2)


def _crease(point, direction, moves=None, lands=None) -> Crease2D:
    return Crease2D(np.asarray(point, dtype=float), _unit(direction),
                    None if moves is None else np.asarray(moves, dtype=float),
                    None if lands is None else np.asarray(lands, dtype=float))


def same_line(a: Line2D, b: Line2D, tol: float) -> bool:
    """Whether two lines are the same (directions parallel, each on the other) within tol."""
    cross = a.direction[0] * b.direction[1] - a.direction[1] * b.direction[0]
    return abs(cross) <= tol and a.distance(b.point) <= tol


def _dedupe(creases: list[Crease2D], tol: float) -> list[Crease2D]:
    out: list[Crease2D] = []
    for c in creases:
        if not any(same_line(c, o, tol) for o in out):
            out.append(c)
    return out


# ---- O1 to O4: the linear ones ----------------------------------------------------------------


def through(p1, p2) -> list[Crease2D]:
    """O1: the one crease through p1 and p2, directed from p1 to p2."""
    line = Line2D.through(_pt(p1), _pt(p2))
    return [_crease(line.point, line.direction)]


def point_onto_point(p1, p2) -> list[Crease2D]:
    """O2: the crease folding p1 onto p2, their perpendicular bisector; p1's side moves."""
    p1, p2 = _pt(p1), _pt(p2)
    d = p2 - p1
    if math.hypot(*d) <= REL_EPS * _size(p1, p2):
        raise ConstructionError("the point already lies on the point it folds onto")
    return [_crease((p1 + p2) / 2.0, _perp(d), moves=p1, lands=p2)]


def line_onto_line(l1: Line2D, l2: Line2D) -> list[Crease2D]:
    """O3: the creases laying l1 onto l2. Crossing lines: the two bisectors through their
    crossing, first the one between l1's and l2's directions as given (the bisector of the
    angle from l1.point's way to l2.point's way when both points are away from the crossing),
    then the other; parallel lines: the one midline. The moving side is l1's."""
    tol = REL_EPS * _size(l1.point, l2.point)
    d1, d2 = l1.direction, l2.direction
    cross = d1[0] * d2[1] - d1[1] * d2[0]
    if abs(cross) <= REL_EPS:
        gap = l2.signed(l1.point)
        if abs(gap) <= tol:
            raise ConstructionError("the two lines are one line; there is nothing to fold")
        foot = l1.point - gap * l2.normal
        mid = (l1.point + foot) / 2.0
        return [_crease(mid, d1, moves=l1.point, lands=foot)]
    # Crossing point x = l1.point + s d1 on l2.
    s = -l2.signed(l1.point) / float(np.dot(d1, l2.normal))
    x = l1.point + s * d1
    # Point each line's direction from the crossing toward the point that names it, so that
    # "the first bisector" is the one inside the angle the two named segments make.
    e1 = d1 if np.dot(l1.point - x, d1) >= 0 or math.hypot(*(l1.point - x)) <= tol else -d1
    far2 = l2.point if math.hypot(*(l2.point - x)) > tol else l2.point + d2
    e2 = d2 if np.dot(far2 - x, d2) >= 0 else -d2
    scale = _size(l1.point, l2.point)
    inner = _crease(x, e1 + e2, moves=x + scale * e1, lands=x + scale * e2)
    outer = _crease(x, e1 - e2, moves=x + scale * e1, lands=x - scale * e2)
    return [inner, outer]


def through_square_to(p, l: Line2D) -> list[Crease2D]:
    """O4: the crease through p perpendicular to l (l folds onto itself; no point lands)."""
    return [_crease(_pt(p), l.normal)]


# ---- O5 and O7: one point onto a line ---------------------------------------------------------


def point_onto_line_through(p1, l1: Line2D, p2) -> list[Crease2D]:
    """O5: the creases through p2 that put p1 on l1: where the circle about p2 through p1 meets
    l1. Two solutions, one when the circle touches l1, none when it misses it; in the order of
    the landing point along l1's direction. A landing point at p1 itself is no fold and left out."""
    p1, p2 = _pt(p1), _pt(p2)
    scale = _size(p1, p2, l1.point)
    r = math.hypot(*(p1 - p2))
    if r <= REL_EPS * scale:
        raise ConstructionError("the crease would run through the point that moves")
    h = l1.signed(p2)
    foot = p2 - h * l1.normal
    if abs(h) > r + REL_EPS * scale:
        return []
    if abs(abs(h) - r) <= REL_EPS * scale:
        landings = [foot]  # the circle touches l1: one crease
    else:
        half = math.sqrt(max(r * r - h * h, 0.0))
        landings = [foot - half * l1.direction, foot + half * l1.direction]
    out = []
    for q in landings:
        if math.hypot(*(q - p1)) <= REL_EPS * scale:
            continue
        out.append(_crease((p1 + q) / 2.0, _perp(q - p1), moves=p1, lands=q))
    return out


def point_onto_line_square_to(p1, l1: Line2D, l2: Line2D) -> list[Crease2D]:
    """O7: the crease perpendicular to l2 putting p1 on l1 (p1 slides along l2's direction);
    none when l1 runs along l2, or when p1 already lies on l1."""
    p1 = _pt(p1)
    scale = _size(p1, l1.point, l2.point)
    rate = float(np.dot(l2.direction, l1.normal))
    if abs(rate) <= REL_EPS:
        return []
    t = -l1.signed(p1) / rate
    if abs(t) <= REL_EPS * scale:
        return []
    q = p1 + t * l2.direction
    return [_crease((p1 + q) / 2.0, l2.normal, moves=p1, lands=q)]


# ---- O6: two points onto two lines, a cubic ---------------------------------------------------


def two_points_onto_two_lines(p1, l1: Line2D, p2, l2: Line2D) -> list[Crease2D]:
    """O6: the creases that put p1 on l1 and p2 on l2 at once (0 to 3).

    The landing point of p1 is q = l1.point + t l1.direction; the crease is the perpendicular
    bisector of p1 q, and p2's mirror in it must lie on l2. With w = q - p1 that is
    |w|^2 n2.(p2 - a2) - 2 ((p2 - p1).w)(n2.w) + |w|^2 (n2.w) = 0, a cubic in t. It is solved in
    coordinates scaled to the construction (numpy.roots), each real root polished by Newton's
    method and checked on the geometry; repeated creases are dropped. Solutions are in the order
    of p1's landing point along l1's direction.
    """
    p1, p2 = _pt(p1), _pt(p2)
    scale = _size(p1, p2, l1.point, l2.point)
    origin = p1
    # Scaled coordinates: p1 at the origin, lengths in units of `scale`.
    a1 = (l1.point - origin) / scale
    a2 = (l2.point - origin) / scale
    q2 = (p2 - origin) / scale
    d1, n2 = l1.direction, l2.normal
    c = float(np.dot(n2, q2 - a2))
    # w(t) = a1 + t d1 (p1 is the origin): coefficients low to high.
    wx, wy = np.polynomial.Polynomial([a1[0], d1[0]]), np.polynomial.Polynomial([a1[1], d1[1]])
    ww = wx * wx + wy * wy
    n2w = n2[0] * wx + n2[1] * wy
    pw = q2[0] * wx + q2[1] * wy
    poly = ww * c - 2.0 * pw * n2w + ww * n2w
    coef = np.array(poly.coef, dtype=float)
    big = float(np.max(np.abs(coef))) if coef.size else 0.0
    if big <= 1e-14:
        raise ConstructionError("every crease putting the first point on its line puts the second on its own: "
                                "the construction does not fix a crease")
    coef = np.where(np.abs(coef) <= 1e-14 * big, 0.0, coef)
    while coef.size > 1 and coef[-1] == 0.0:
        coef = coef[:-1]
    if coef.size <= 1:
        return []
    roots = np.roots(coef[::-1])
    p = np.polynomial.Polynomial(coef)
    dp, dww = p.deriv(), ww.deriv()
    ts: list[float] = []
    for r in roots:
        if abs(r.imag) > 1e-5 * (1.0 + abs(r.real)):
            continue
        t = float(r.real)
        # Newton on the cubic divided by |w|^2 (the signed distance of p2's mirror from l2, up
        # to a constant): as well conditioned as the geometry, also where p1 lies near l1 and
        # the cubic has a near-double root at w = 0.
        for _ in range(12):
            w2 = float(ww(t))
            if w2 <= 1e-30:
                break
            g = float(p(t)) / w2
            slope = (float(dp(t)) * w2 - float(p(t)) * float(dww(t))) / (w2 * w2)
            if slope == 0.0:
                break
            step = g / slope
            if not math.isfinite(step) or abs(step) > 1.0:
                break
            t -= step
            if abs(step) <= 1e-16 * (1.0 + abs(t)):
                break
        ts.append(t)
    out = []
    for t in sorted(ts):
        w = a1 + t * d1  # p1's landing point, scaled, p1 at the origin
        if math.hypot(*w) <= 1e-6:
            continue  # p1 already on l1 and left there (a root of the cubic, often repeated): no fold
        normal = _polish_o6(_unit(w), float(np.dot(_unit(w), w)) / 2.0, a1, l1.normal, q2, a2, n2)
        if normal is None:
            continue
        n, rho = normal
        land1 = -2.0 * (-rho) * n  # the mirror of p1 (the origin)
        land2 = q2 - 2.0 * (float(np.dot(n, q2)) - rho) * n
        if abs(float(np.dot(l1.normal, land1 - a1))) > 1e-9 or abs(float(np.dot(n2, land2 - a2))) > 1e-9:
            continue
        if math.hypot(*land1) <= 1e-6:
            continue
        q = origin + scale * land1
        out.append(_crease((p1 + q) / 2.0, _perp(q - p1), moves=p1, lands=q))
    return _dedupe(out, 1e-7 * scale)


def _polish_o6(n, rho, a1, n1, q2, a2, n2):
    """Newton's method on the crease n.x = rho (n = (cos th, sin th)) for the two incidences of
    O6 in scaled coordinates, p1 at the origin: well conditioned where the cubic in t is not
    (a crease close to p1). (n, rho) polished, or None when it wanders off."""
    th = math.atan2(n[1], n[0])
    p1 = np.zeros(2)

    def residual(th, rho):
        n = np.array([math.cos(th), math.sin(th)])
        dn = np.array([-math.sin(th), math.cos(th)])
        f, jac = np.zeros(2), np.zeros((2, 2))
        for i, (p, ni, ai) in enumerate(((p1, n1, a1), (q2, n2, a2))):
            off = float(np.dot(n, p)) - rho
            r = p - 2.0 * off * n
            f[i] = float(np.dot(ni, r - ai))
            jac[i, 0] = float(np.dot(ni, -2.0 * float(np.dot(dn, p)) * n - 2.0 * off * dn))
            jac[i, 1] = float(np.dot(ni, 2.0 * n))
        return f, jac

    for _ in range(30):
        f, jac = residual(th, rho)
        if float(np.max(np.abs(f))) <= 1e-15:
            break
        try:
            step = np.linalg.solve(jac, f)
        except np.linalg.LinAlgError:
            break
        if not np.all(np.isfinite(step)):
            break
        th, rho = th - float(step[0]), rho - float(step[1])
        if float(np.max(np.abs(step))) <= 1e-16:
            break
    if not (math.isfinite(th) and math.isfinite(rho)) or abs(rho) > 1e6:
        return None
    return np.array([math.cos(th), math.sin(th)]), rho


OPERATIONS = {
    "O1": through,
    "O2": point_onto_point,
    "O3": line_onto_line,
    "O4": through_square_to,
    "O5": point_onto_line_through,
    "O6": two_points_onto_two_lines,
    "O7": point_onto_line_square_to,
}


def crossing(crease: Line2D, line: Line2D) -> np.ndarray | None:
    """Where the crease meets the line, or None when they run parallel."""
    rate = float(np.dot(line.direction, crease.normal))
    if abs(rate) <= REL_EPS:
        return None
    return line.point - crease.signed(line.point) / rate * line.direction


def clip_to_polygon(line: Line2D, polygon: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray] | None:
    """The two ends (2,), (2,) of the part of `line` inside a convex `polygon` ((k, 2),
    counter-clockwise), or None when the line misses it or only touches it."""
    lo, hi = -math.inf, math.inf
    k = len(polygon)
    for i in range(k):
        a, b = polygon[i], polygon[(i + 1) % k]
        edge = b - a
        inward = np.array([-edge[1], edge[0]])  # left of a counter-clockwise edge is inside
        inward = inward / math.hypot(*inward)
        rate = float(np.dot(line.direction, inward))
        off = float(np.dot(line.point - a, inward))
        if abs(rate) <= 1e-15:
            if off < -tol:
                return None
            continue
        s = -off / rate
        if rate > 0:
            lo = max(lo, s)
        else:
            hi = min(hi, s)
    if not hi - lo > tol:
        return None
    return line.point + lo * line.direction, line.point + hi * line.direction


__all__ = [
    "ConstructionError",
    "Crease2D",
    "Line2D",
    "OPERATIONS",
    "clip_to_polygon",
    "crossing",
    "line_onto_line",
    "point_onto_line_square_to",
    "point_onto_line_through",
    "point_onto_point",
    "same_line",
    "through",
    "through_square_to",
    "two_points_onto_two_lines",
]
