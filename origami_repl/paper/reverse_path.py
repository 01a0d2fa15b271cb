"""The reverse fold of a plain flap (two layers joined along a straight spine) in closed form.

Where the crease meets the spine, at V, four creases meet: the spine toward the body (direction
b), the spine toward the tip (-b), and the crease in each layer (h in the held layer, h' its
mirror in the other). Let beta be the angle between h and b. The sector angles round V are
beta, 180 - beta, 180 - beta, beta, and whichever sectors are smallest decide which crease is the
odd one out when V lies flat (the big-little-big rule: the two creases bounding a strictly
smallest sector fold opposite ways, or the paper passes through itself). For beta < 90 the odd
crease is the body's spine: the tip wraps around the flap, an outside reverse fold. For
beta > 90 it is the tip's spine: the tip goes between the layers, an inside one. Only a crease
square to the spine (beta = 90) can take either. This holds for any paper, rigid or not.
(A crease a hair off square is refused: see check_layers_told.)

The motion (rigid faces): the flap first opens flat about its spine like a book. Then the held
layer's tip turns by gamma about its crease (R_h(gamma)) while the other layer stays the mirror
image of the held one in a plane P through the spine line: P must hold the tip's spine, now
a(gamma) = R_h(gamma)(-b), since both layers' tips share it. P turns from the plane square to
the opened paper by dpsi, tan(dpsi) = cos(beta) tan(gamma / 2), so the other layer's body is
R_b(2 dpsi) of its opened place and its tip R_b(2 dpsi) R_h'(-gamma). At |gamma| = 180 the flap
is closed with the tip reversed. The sign of gamma is the one that brings the other layer back
to the side it opened from; it decides inside or outside together with beta, as above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import vec
from ..errors import FoldError
from .collapse import FoldKinematics
from .geometry import rotation_matrices, unit
from .keyed import Path
from .layers import ties
from .motion import Step
from .sheet import Sheet
from .tolerances import SEAM_DEG

FLAT = 180.0
SQUARE = 1e-12  # |cos(beta)| below this: the crease is square to the spine (as typed fractions give)
NEAR_SQUARE = 1e-3  # up to this (0.057 degrees off square), too near square to tell the layers


@dataclass(frozen=True)
class FlapCorner:
    """Where a reverse fold's crease meets the flap's spine, as vectors in the start state."""

    v: np.ndarray  # (3,) the meeting point
    b: np.ndarray  # unit, along the spine from V into the body
    h: np.ndarray  # unit, along the crease from V into the paper
    into: np.ndarray  # unit, in the paper's plane, square to the spine, toward the flap's paper
    beta: float  # degrees between h and b

    @property
    def cos_beta(self) -> float:
        return float(vec.mm(self.h, self.b))


def flap_corner(sheet: Sheet, moving: np.ndarray, half: dict, crease, root: int, what: str) -> FlapCorner:
    """The crease's meeting point with the spine (the flat fold between the tip's two layers)."""
    angles = sheet.settled_fold_angles()
    spine = [e for e, fs in sheet.edge_faces.items() if len(fs) == 2 and moving[fs[0]] and moving[fs[1]]
             and half[fs[0]] != half[fs[1]] and abs(abs(angles[e]) - FLAT) < SEAM_DEG]
    if not spine:
        raise FoldError(f"{what}: the tip has no folded edge between its layers; a reverse fold needs a flap with a spine")
    i, j = spine[0]
    pos = sheet.positions
    x0, d = pos[:, i], unit(pos[:, j] - pos[:, i])
    u = crease.direction
    if vec.lnorm(np.cross(u, d)) < 1e-9:
        raise FoldError(f"{what}: the crease runs along the flap's folded edge; it must cross it")
    s = vec.lstsq2(np.array([u, -d]).T, x0 - crease.origin)
    v = crease.origin + s[0] * u
    b = d if vec.mm((pos[:, i] + pos[:, j]) / 2 - v, d) < 0 else -d  # the tip's spine lies beyond V
    across = np.cross(sheet.face_normals[root], b)
    tip = sorted({k for f in np.flatnonzero(moving) for k in sheet.faces[f]})
    offsets = vec.mm(across, pos[:, tip] - v[:, None])  # the tip's layers lie on the flap's side of the spine
    into = across if offsets[np.argmax(np.abs(offsets))] > 0 else -across
    h = u if vec.mm(u, into) > 0 else -u
    return FlapCorner(v, b, h, into, float(np.degrees(np.arccos(np.clip(vec.mm(h, b), -1.0, 1.0)))))


def _all_but_square(corner: FlapCorner, what: str) -> FoldError:
    off = abs(corner.beta - 90.0)
    return FoldError(
        f"{what}: the crease is {off:.2g} degrees off square to the flap's folded edge, so the tip lies all but "
        "flat on its layer before the flap closes and rigid paper cannot tell which side of it the tip lands on; "
        "make the crease square to the folded edge (that takes either reverse fold) or lean it further"
    )


def wrong_sense(corner: FlapCorner, inside: bool) -> bool:
    """Whether `check_reverse_sense` refuses this fold for its sense: the crease leans the way
    that takes only the other reverse fold (not square, and not all but square)."""
    c = corner.cos_beta
    return abs(c) >= NEAR_SQUARE and (c < 0) != inside


def check_reverse_sense(corner: FlapCorner, inside: bool, what: str, crease_name: str) -> None:
    """Refuse the reverse fold that would pass the paper through itself at the corner (the rule
    in the module docstring): outside needs beta <= 90, inside beta >= 90. A crease within
    NEAR_SQUARE of square (but not square) is refused either way: see check_layers_told."""
    c = corner.cos_beta
    if abs(c) <= SQUARE:
        return
    if abs(c) < NEAR_SQUARE:
        raise _all_but_square(corner, what)
    if (c < 0) == inside:
        return
    angle = f"{corner.beta:.1f}".rstrip("0").rstrip(".")
    if inside:
        raise FoldError(
            f"{what}: the crease meets the flap's folded edge at {angle} degrees on the body's side, under 90, so the "
            "reversed tip would stick out past that folded edge: pushed in between the layers it would have to pass "
            f"through the fold. This crease takes an outside reverse fold (reverse outside {crease_name})"
        )
    raise FoldError(
        f"{what}: the crease meets the flap's folded edge at {angle} degrees on the body's side, over 90, so the "
        "reversed tip would lie across the flap's open side: wrapped round the outside, its folded edge would have "
        f"to pass through the flap's layers. This crease takes an inside reverse fold (reverse inside {crease_name})"
    )


TIP_SHARE = 2 / 3  # of the closing's progress, for the tip's turn (the rest for the other layer's)


def _progress_angles(p: float, c: float) -> tuple[float, float]:
    """(gamma, dpsi) magnitudes in degrees at progress p in [0, 1] of the closing, where p grows
    as share * gamma / 180 + (1 - share) * dpsi / 90. Timing by gamma alone would jump near a
    square crease, where dpsi stays small until gamma is near 180 and then turns fast. The tip's
    corner moves at a speed in proportion to gamma's, so its larger share (TIP_SHARE) keeps it
    steady: in outside_reverse.ori its fastest move between 128 steps is 3.7 times its median
    move, 4.4 times with equal shares. At a square crease gamma reaches 180 at p = 1/2 (the
    middle key) and only then does the book close (P's turn is free there)."""
    if p >= 1.0:
        return FLAT, 90.0
    c = abs(c) if abs(c) > SQUARE else 0.0
    share = TIP_SHARE if c else 0.5

    def dpsi(g: float) -> float:
        return float(np.degrees(np.arctan2(c * np.sin(np.radians(g) / 2), np.cos(np.radians(g) / 2))))

    lo, hi = 0.0, FLAT
    for _ in range(60):
        mid = (lo + hi) / 2
        if share * mid / FLAT + (1 - share) * dpsi(mid) / 90.0 <= p:
            lo = mid
        else:
            hi = mid
    return (lo, dpsi(lo)) if c else (lo, float(np.clip(180.0 * p - lo / 2, 0.0, 90.0)))


def reverse_keys(sheet: Sheet, moving: np.ndarray, held: np.ndarray, corner: FlapCorner, inside: bool,
                 opened: dict, final: dict, root: int, what: str) -> list[Path]:
    """Three Path keys: the flap opened flat, part way closed, closed with the tip reversed.

    `held` (f,) bool: the faces on the fixed face's side of the spine line (the rest turns about
    it as one piece); `final` the end's fold angles, whose forward kinematics must agree with the
    closed form (a check that the flap is the plain one this module assumes)."""
    x0 = sheet.positions
    v, b, h = corner.v, corner.b, corner.h
    verts = lambda faces: sorted({k for f in np.flatnonzero(faces) for k in sheet.faces[f]})
    other_body, other_tip, held_tip = verts(~held & ~moving), verts(~held & moving), verts(held & moving)
    if not other_tip or not held_tip:
        raise FoldError(f"{what}: the crease must cross both layers of the flap")
    height = sheet.layer * vec.snap_parallel(vec.mm(sheet.face_normals, sheet.face_normals[root]))
    side = np.sign(height[~held].mean() - height[held].mean())
    if side == 0:
        raise FoldError(f"{what}: the flap's layers lie side by side; there is no flap to open")
    lift = side * sheet.face_normals[root]  # where the other layer lies, seen from the held one
    e3 = np.cross(b, corner.into)
    k = 1.0 if vec.mm(e3, lift) > 0 else -1.0  # R_b(k * 90) turns `into` to `lift`: the book opens away
    c = corner.cos_beta
    sign_gamma = -k * np.sign(c) if abs(c) > SQUARE else (k if inside else -k)
    h_other = h - 2 * (vec.mm(h, corner.into)) * corner.into

    def turn(axis, degrees, pts):
        r = rotation_matrices(axis, np.array([np.radians(degrees)]))[0]
        return vec.mm(r, pts - v[:, None]) + v[:, None]

    book = sorted(set(other_body) | set(other_tip))
    at_open = x0.copy()
    at_open[:, book] = turn(b, k * FLAT, x0[:, book])

    def opening(t: float) -> np.ndarray:
        pos = x0.copy()
        pos[:, book] = turn(b, k * FLAT * (1.0 - np.cos(np.pi * t)) / 2, x0[:, book])
        return pos

    def closing(p: float) -> np.ndarray:
        g, d = _progress_angles(p, c)
        gamma, dpsi = sign_gamma * g, -k * d
        pos = at_open.copy()
        pos[:, other_body] = turn(b, 2 * dpsi, at_open[:, other_body])
        pos[:, other_tip] = turn(b, 2 * dpsi, turn(h_other, -gamma, at_open[:, other_tip]))
        pos[:, held_tip] = turn(h, gamma, at_open[:, held_tip])
        return pos

    end, disagreement = FoldKinematics(sheet, root, {e: final[e] - a for e, a in sheet.settled_fold_angles().items() if e in final}).positions_at(1.0)
    if disagreement > sheet.eps * 1e3 or np.max(np.abs(closing(1.0) - end)) > sheet.eps * 1e3:
        raise FoldError(f"{what}: the paper cannot take the fold angles asked for (it would tear or stretch)")
    ease = lambda w: (1.0 - np.cos(np.pi * w)) / 2  # the closing as one smooth motion over both keys
    halfway = closing(0.5)
    return [
        Path(lambda t: at_open if t >= 1.0 else opening(t), opened),
        Path(lambda t: halfway if t >= 1.0 else closing(ease(t / 2)), sheet.fold_angles(halfway)),
        Path(lambda t: end if t >= 1.0 else closing(ease((1.0 + t) / 2)), final),
    ]


def check_layers_told(step: Step, corner: FlapCorner, what: str) -> None:
    """Refuse a crease all but square to the spine (not exactly): its tip comes to rest within a
    hair of flat on its layer while the flap is still closing, and the frame read for the layer
    order (tolerances.APPROACH_LEG) cannot show which side of its layer it came from. Creases closer to
    square than NEAR_SQUARE are refused before folding; this catches what is left (on the square
    folded in half, creases 0.0057 degrees off square left faces unordered, 0.057 did not)."""
    if SQUARE < abs(corner.cos_beta) < 1e-2 and ties(step.end):
        raise _all_but_square(corner, what)
