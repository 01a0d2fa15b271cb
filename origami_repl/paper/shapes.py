"""The shapes of paper `new` makes: a square, rectangles (by their sides or a named ratio) and
regular polygons, each a convex outline with its corners counter-clockwise from the lower left.

Every sheet sits centred in the square frame [0, size] x [0, size] whose side `size` is the
sheet's longer extent (its width or its height, whichever is more). So `size` keeps meaning
what its users need whatever the outline: the engine's tolerances scale with it, the crease
pattern draws that frame filling the screen, and the view turns about its centre line, which
is the sheet's. A square of side s is the frame itself, with A at (0, 0), as it always was.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

DEFAULT_SIZE = 200.0

# Named rectangles, width : height as the sheet lies in front of you (a sheet of paper upright,
# a bill lying long side down). A4 and the other ISO sizes are 1 : sqrt 2; US letter is
# 8.5 x 11 inches; a US dollar bill is 156 x 66.3 mm.
PAPERS = {"A4": (1.0, math.sqrt(2.0)), "letter": (8.5, 11.0), "dollar": (156.0, 66.3)}
# Regular polygons by their number of corners; the bottom side lies flat.
POLYGONS = {"triangle": 3, "square": 4, "pentagon": 5, "hexagon": 6, "octagon": 8}
# A rectangle's long side may be at most this many times its short side.
MAX_ASPECT = 1000

RATIO = re.compile(r"([0-9]+(?:\.[0-9]+)?):([0-9]+(?:\.[0-9]+)?)")


def corner_names(count: int) -> tuple[str, ...]:
    """The default corner names: A B C D ... (as many as the sheet has)."""
    return tuple(chr(ord("A") + k) for k in range(count))


def parse_ratio(text: str) -> tuple[Fraction, Fraction] | None:
    """'1:2' -> (1, 2) for a width : height ratio (both above zero), else None."""
    m = RATIO.fullmatch(text)
    if not m:
        return None
    w, h = Fraction(m[1]), Fraction(m[2])
    return (w, h) if w > 0 and h > 0 else None


def corner_count(shape: str | None) -> int:
    """How many corners a sheet of this shape has (4 for any rectangle)."""
    return POLYGONS.get(shape or "square", 4)


@dataclass(frozen=True)
class Paper:
    """A fresh sheet's outline: its corners (n, 2) counter-clockwise from the lower left in the
    frame [0, size]^2, and what it is in words ('200 x 200 square')."""

    corners: np.ndarray
    size: float
    words: str


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def _centred(corners: np.ndarray, size: float) -> np.ndarray:
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    shift = (size - (hi - lo)) / 2.0 - lo
    out = corners + shift
    # The frame's sides exactly: no rounding hair outside [0, size] on the long side.
    out[np.abs(out) < 1e-12 * size] = 0.0
    out[np.abs(out - size) < 1e-12 * size] = size
    return out


def rectangle(width: float, height: float, name: str = "") -> Paper:
    w, h = float(width), float(height)
    size = max(w, h)
    corners = _centred(np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]), size)
    kind = "square" if w == h and not name else "rectangle"
    words = f"{_fmt(w)} x {_fmt(h)} {kind}" + (f" ({name})" if name else "")
    return Paper(corners, size, words)


def regular(count: int, size: float, name: str) -> Paper:
    """A regular polygon with `count` corners, its bottom side flat, whose larger extent is size."""
    if count == 4:
        return rectangle(size, size)
    turn = 2.0 * math.pi / count
    # Corner k of a unit-circumradius polygon whose side from corner 0 to corner 1 is at the
    # bottom: corner 0 at angle -pi/2 - turn/2.
    ang = -math.pi / 2 - turn / 2 + turn * np.arange(count)
    pts = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    pts[0, 1] = pts[1, 1]  # the bottom side exactly level
    extent = pts.max(axis=0) - pts.min(axis=0)
    pts = pts * (float(size) / float(extent.max()))
    side = float(np.hypot(*(pts[1] - pts[0])))
    return Paper(_centred(pts, float(size)), float(size), f"regular {name} {_fmt(float(size))} across, side {_fmt(side)}")


def paper_of(shape: str | None, size: float | None = None, height: float | None = None) -> Paper:
    """The outline `new` makes. shape None or 'square': a square of side size; 'rectangle':
    size wide and height high; a PAPERS name or a 'W:H' ratio: that rectangle with its longer
    side `size`; a POLYGONS name: that regular polygon `size` across. size None: the default."""
    s = DEFAULT_SIZE if size is None else float(size)
    if shape is None or shape == "square":
        return rectangle(s, s)
    if shape == "rectangle":
        return rectangle(s, float(height))
    if shape in POLYGONS:
        return regular(POLYGONS[shape], s, shape)
    if shape in PAPERS:
        w, h = PAPERS[shape]
        name = shape
    else:
        ratio = parse_ratio(shape)
        if ratio is None:
            raise ValueError(f"no paper shape {shape!r}")
        w, h = float(ratio[0]), float(ratio[1])
        name = shape
    k = s / max(w, h)
    return rectangle(w * k, h * k, name)


def aspect_error(width: float, height: float) -> str | None:
    """Words refusing a rectangle too thin to fold, else None."""
    long, short = max(width, height), min(width, height)
    if long > MAX_ASPECT * short:
        return (f"a sheet {_fmt(width)} x {_fmt(height)} is too thin: the long side may be at most "
                f"{MAX_ASPECT} times the short one")
    return None
