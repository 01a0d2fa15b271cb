"""Creases stated by a construction (constructions.py's Huzita-Justin operations) on the model:
which solution is meant, where its crease crosses a named line, and the basic fold along it.

A construction is worked in the plane of the flat sheet, from the named points' (u, v). That is
the construction on the model as it lies only where the paper holding every point involved lies
as it does on the flat sheet, up to a rigid motion (a model never folded, or folded elsewhere):
that is checked, and a construction on paper folded between its points is refused in words.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from . import vec
from ..errors import FoldError
from .constructions import (
    ConstructionError,
    Crease2D,
    Line2D,
    clip_to_polygon,
    crossing,
    line_onto_line,
    point_onto_line_square_to,
    point_onto_line_through,
    point_onto_point,
    through,
    through_square_to,
    two_points_onto_two_lines,
)
from .points import PaperPoint, faces_holding, lookup, position
from .sheet import Sheet
from .tolerances import ON_LINE

# The names the fold's two crease points go by for the engine: no typed name looks like them.
CREASE_ENDS = ("<crease 1>", "<crease 2>")


def _seg(s) -> str:
    return "".join(s) if all(len(n) == 1 for n in s) else " ".join(s)


def describe(con) -> str:
    """The construction in words, for messages: 'A onto BC through D'."""
    return {
        "O1": lambda: f"through {con.p1} {con.p2}",
        "O2": lambda: f"{con.p1} onto {con.p2}",
        "O3": lambda: f"line {_seg(con.l1)} onto {_seg(con.l2)}",
        "O4": lambda: f"through {con.p1} square to {_seg(con.l1)}",
        "O5": lambda: f"{con.p1} onto {_seg(con.l1)} through {con.p2}",
        "O6": lambda: f"{con.p1} onto {_seg(con.l1)} and {con.p2} onto {_seg(con.l2)}",
        "O7": lambda: f"{con.p1} onto {_seg(con.l1)} square to {_seg(con.l2)}",
    }[con.op]()


def _names(con) -> list[str]:
    out = [n for n in (con.p1, con.p2) if n is not None]
    for line in (con.l1, con.l2):
        if line is not None:
            out += list(line)
    return out


def paper_outline(sheet: Sheet) -> np.ndarray:
    """The flat sheet's outline (k, 2), counter-clockwise: the convex hull of its vertices."""
    pts = sorted({(float(u), float(v)) for u, v in sheet.paper})

    def half(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def _spoken(name: str) -> str:
    """A point as a message names it: the crease's ends (no names of the person's) in words."""
    return {CREASE_ENDS[0]: "the crease's first end", CREASE_ENDS[1]: "the crease's other end"}.get(name, name)


def check_as_flat(sheet: Sheet, named: list[tuple[str, PaperPoint]], what: str) -> None:
    """Refuse unless the points lie now as they do on the flat sheet (every distance kept)."""
    xs = [position(sheet, p) for _, p in named]
    tol = sheet.eps * ON_LINE
    for i in range(len(named)):
        for j in range(i + 1, len(named)):
            flat = math.dist(named[i][1].uv, named[j][1].uv)
            now = float(vec.lnorm(xs[i] - xs[j]))
            if abs(flat - now) > tol:
                a, b = (_spoken(named[k][0]) for k in (i, j))
                raise FoldError(
                    f"{what} is worked on the flat sheet, and the paper is folded between {a} and {b}: "
                    f"they lie {now:.4g} apart now, {flat:.4g} on the flat sheet; unfold it first, or name "
                    "points on one flat layer", subject=b)


def _line(points, seg, what: str) -> Line2D:
    a, b = (lookup(points, n) for n in seg)
    try:
        return Line2D.through(a.uv, b.uv)
    except ConstructionError:
        raise FoldError(f"line {_seg(seg)} needs two points apart; {seg[0]} and {seg[1]} lie on each other",
                        subject=seg[1]) from None


def solutions(points: Mapping[str, PaperPoint], con) -> list[Crease2D]:
    """Every crease of the construction, in its stated order (constructions.py)."""
    uv = lambda n: lookup(points, n).uv  # noqa: E731
    for n in _names(con):
        lookup(points, n)
    try:
        if con.op == "O1":
            if con.p1 == con.p2:
                raise ConstructionError(f"a crease through {con.p1} and {con.p2} needs two different points")
            return through(uv(con.p1), uv(con.p2))
        if con.op == "O2":
            if con.p1 == con.p2:
                raise ConstructionError(f"a point cannot fold onto itself: {con.p1} onto {con.p2}")
            return point_onto_point(uv(con.p1), uv(con.p2))
        l1 = _line(points, con.l1, "")
        l2 = _line(points, con.l2, "") if con.l2 is not None else None
        if con.op == "O3":
            return line_onto_line(l1, l2)
        if con.op == "O4":
            return through_square_to(uv(con.p1), l1)
        if con.op == "O5":
            return point_onto_line_through(uv(con.p1), l1, uv(con.p2))
        if con.op == "O6":
            return two_points_onto_two_lines(uv(con.p1), l1, uv(con.p2), l2)
        if con.op == "O7":
            return point_onto_line_square_to(uv(con.p1), l1, l2)
    except ConstructionError as e:
        raise FoldError(f"{describe(con)}: {e}", subject=con.p1 or (con.l1 or ("",))[0]) from None
    raise ValueError(f"unknown construction {con.op}")


def _why_none(con) -> str:
    return {
        "O5": f"{con.p1} cannot reach line {_seg(con.l1 or ())} with the crease through {con.p2}: "
              f"{con.p2} lies farther from the line than from {con.p1}",
        "O6": f"no single crease puts {con.p1} on {_seg(con.l1 or ())} and {con.p2} on {_seg(con.l2 or ())} at once",
        "O7": f"no crease square to {_seg(con.l2 or ())} puts {con.p1} on {_seg(con.l1 or ())}: "
              f"the line runs along {_seg(con.l2 or ())}, or {con.p1} already lies on it",
    }.get(con.op, "the construction has no crease")


def _where(points, con, c: Crease2D) -> str:
    """Where crease c lands the first point, as a fraction along its line: for a choice list."""
    if con.op == "O3":
        # Where the first line's named point farther from the crease lands, along the second line.
        n = max(con.l1, key=lambda n: c.distance(lookup(points, n).uv))
        a, b = (lookup(points, m).uv for m in con.l2)
        t = float(np.dot(c.reflect(lookup(points, n).uv) - a, b - a) / np.dot(b - a, b - a))
        return f"{n} lands {t:.4g} of the way from {con.l2[0]} to {con.l2[1]}"
    if c.lands is None or con.l1 is None:
        return f"through ({c.point[0]:.4g}, {c.point[1]:.4g})"
    a, b = (lookup(points, n).uv for n in con.l1)
    t = float(np.dot(c.lands - a, b - a) / np.dot(b - a, b - a))
    return f"{con.p1} lands {t:.4g} of the way from {con.l1[0]} to {con.l1[1]}"


def pick(points: Mapping[str, PaperPoint], con, found: list[Crease2D], fits, what: str) -> Crease2D:
    """The crease meant: `choose N`, `near P`, the only one, or the only one that `fits`
    (crosses the paper, or the named line on it); else refused, listing them."""
    if not found:
        raise FoldError(f"{describe(con)} has no crease: {_why_none(con)}", subject=con.p1 or con.l1[0])
    n = len(found)
    if con.choose is not None:
        if con.choose > n:
            many = "1 crease" if n == 1 else f"{n} creases"
            raise FoldError(f"{describe(con)} has {many}; choose {con.choose} is out of range"
                            + (f" (choose 1 to {n})" if n > 1 else ""), subject=str(con.choose))
        return found[con.choose - 1]
    if con.near is not None:
        p = lookup(points, con.near).uv
        return min(found, key=lambda c: c.distance(p))
    if n == 1:
        return found[0]
    good = [c for c in found if fits(c)]
    if len(good) == 1:
        return good[0]
    listing = "; ".join(f"{i}: {_where(points, con, c)}" for i, c in enumerate(found, 1))
    raise FoldError(f"{describe(con)} has {n} creases ({listing}){what}; say which with 'choose N' "
                    "or 'near P'", subject=con.p1 or con.l1[0])


def point_crossing(sheet: Sheet, points: Mapping[str, PaperPoint], name: str, con, line=None) -> PaperPoint:
    """Where the construction's crease crosses the line through `line` (two named points), or
    without `line` where the construction's first point lands."""
    if line is None:
        return _landing(sheet, points, name, con)
    target = _line(points, line, "")
    tol = sheet.eps

    def crosses_on_paper(c):
        x = crossing(c, target)
        return x is not None and bool(faces_holding(sheet, x))

    found = solutions(points, con)
    c = pick(points, con, found, crosses_on_paper, f", {sum(map(crosses_on_paper, found))} crossing "
             f"{_seg(line)} on the paper")
    named = [(n, lookup(points, n)) for n in dict.fromkeys(_names(con) + list(line))]
    check_as_flat(sheet, named, f"the crease of {describe(con)}")
    x = crossing(c, target)
    if x is None:
        if target.distance(c.point) <= tol:
            raise FoldError(f"the crease of {describe(con)} is the line {_seg(line)} itself; name a line that crosses it",
                            subject=line[0])
        raise FoldError(f"the crease of {describe(con)} runs parallel to {_seg(line)}; they do not cross",
                        subject=line[0])
    if not faces_holding(sheet, x):
        raise FoldError(f"the crease of {describe(con)} crosses line {_seg(line)} off the paper, at "
                        f"({x[0]:.4g}, {x[1]:.4g}); point {name} would not lie on the paper", subject=line[0])
    return PaperPoint(float(x[0]), float(x[1]))


def _landing(sheet: Sheet, points, name: str, con) -> PaperPoint:
    if con.op in ("O1", "O4"):
        raise FoldError(f"{describe(con)} lands no point; name the line its crease crosses with 'cross SEG'",
                        subject=con.p1)
    found = solutions(points, con)
    c = pick(points, con, found, lambda c: bool(faces_holding(sheet, c.lands)),
             f", {sum(bool(faces_holding(sheet, c.lands)) for c in found)} landing on the paper")
    named = [(n, lookup(points, n)) for n in dict.fromkeys(_names(con))]
    check_as_flat(sheet, named, f"the crease of {describe(con)}")
    x = c.lands
    if not faces_holding(sheet, x):
        who = con.p1 if con.op != "O3" else f"line {_seg(con.l1)}"
        raise FoldError(f"{who} lands off the paper, at ({x[0]:.4g}, {x[1]:.4g}); point {name} would not "
                        "lie on the paper", subject=con.p1 or con.l1[0])
    return PaperPoint(float(x[0]), float(x[1]))


def fold_crease(sheet: Sheet, points: Mapping[str, PaperPoint], con) -> tuple[dict, str | None]:
    """The points (the model's, with the crease's two ends as CREASE_ENDS) and the name of a
    point on the side that moves, for a `parallel` fold along the construction's crease."""
    outline = paper_outline(sheet)
    tol = sheet.eps

    def crosses_paper(c):
        lands = c.lands if con.op in ("O2", "O5", "O6", "O7") else None
        return clip_to_polygon(c, outline, tol) is not None and (lands is None or bool(faces_holding(sheet, lands)))

    found = solutions(points, con)
    landing = f" with {con.p1} landing on it" if con.op in ("O2", "O5", "O6", "O7") else ""
    c = pick(points, con, found, crosses_paper, f", {sum(map(crosses_paper, found))} crossing the paper{landing}")
    ends = clip_to_polygon(c, outline, tol)
    if ends is None:
        raise FoldError(f"the crease of {describe(con)} misses the paper", subject=con.p1 or con.l1[0])
    e1, e2 = ends
    # Two points well inside the crease's run across the paper, in the crease's direction.
    if float(np.dot(e2 - e1, c.direction)) < 0:
        e1, e2 = e2, e1
    q1, q2 = e1 + 0.25 * (e2 - e1), e1 + 0.75 * (e2 - e1)
    temp = {CREASE_ENDS[0]: PaperPoint(float(q1[0]), float(q1[1])), CREASE_ENDS[1]: PaperPoint(float(q2[0]), float(q2[1]))}
    all_points = {**points, **temp}
    named = [(n, lookup(points, n)) for n in dict.fromkeys(_names(con))] + list(temp.items())
    check_as_flat(sheet, named, f"the crease of {describe(con)}")
    mover = _mover(points, con, c)
    return all_points, mover


def _mover(points, con, c: Crease2D) -> str | None:
    """A named point on the side that moves: the one that lands (O2, O5, O6, O7), the line
    that folds' point farther from the crease (O3); None (the engine's default) for O1, O4."""
    if con.op in ("O2", "O5", "O6", "O7"):
        return con.p1
    if con.op == "O3":
        return max(con.l1, key=lambda n: c.distance(lookup(points, n).uv))
    return None
