"""Unfolding a fold made at an earlier step (undo goes back in time; unfold moves the paper).

The fold of step k is found again in the current state by what the paper remembers: the crease
edges that step made (vertex ids are stable) and the region of the sheet that turned (in flat-sheet
coordinates, which never change). That region turns back about the crease's present line by the
crease's present angle. It can only do so if the crease is still one straight hinge and nothing
made later joins the flap to the rest away from it; otherwise the fold is trapped and refused.
"""

from __future__ import annotations

import numpy as np

from . import vec
from ..errors import FoldError
from .folds import Crease, turn_faces
from .geometry import point_in_convex, unit
from .motion import Step
from .sheet import Sheet, signed_fold_angle
from .tolerances import ON_LINE, SEAM_DEG


def _on_paper_segment(paper: np.ndarray, a: np.ndarray, b: np.ndarray, eps: float) -> np.ndarray:
    """bool (n,): vertices whose flat-sheet place lies on the line through a and b."""
    d = unit(np.append(b - a, 0.0))[:2]
    rel = paper - a[None]
    return np.abs(rel[:, 0] * d[1] - rel[:, 1] * d[0]) <= eps


def unfold_step(sheet: Sheet, fold: Step, number: int, frames: int, text: str) -> Step:
    """The step that unfolds `fold` (made at step `number`) in the current `sheet`."""
    edges = fold.info.get("crease_edges")
    region = fold.info.get("moving_region")
    if fold.kind != "fold" or not edges or region is None:
        raise FoldError(f"step {number} is not a fold; only folds can be unfolded", subject=str(number))
    eps = sheet.eps * ON_LINE
    a, b = sheet.paper[edges[0][0]], sheet.paper[edges[0][1]]
    on_crease = _on_paper_segment(sheet.paper, a, b, eps)
    pts = sheet.positions[:, on_crease]
    # The crease's line now: through its two points farthest apart (a later fold may have laid
    # one part of it on another, so its first edge alone may have no length left).
    far = np.argmax(vec.lnorm(pts - pts[:, :1], axis=0))
    span = pts[:, far] - pts[:, 0]
    if vec.lnorm(span) <= eps:
        raise FoldError(
            f"step {number} cannot be unfolded: its crease has been folded since; unfold the later folds first",
            subject=str(number),
        )
    line = Crease(pts[:, 0], unit(span), np.zeros(3))
    if np.any(line.distance(pts) > eps):
        raise FoldError(
            f"step {number} cannot be unfolded: its crease has been folded since; unfold the later folds first",
            subject=str(number),
        )
    centroids = [sheet.paper[list(c)].mean(axis=0) for c in sheet.faces]
    moving = np.array([any(point_in_convex(poly, c, sheet.eps) for poly in region) for c in centroids])
    # The crease edges now, and the angle across them.
    hinge = []
    for (i, j), fs in sheet.edge_faces.items():
        if len(fs) == 2 and moving[fs[0]] != moving[fs[1]]:
            if not (on_crease[i] and on_crease[j]):
                raise FoldError(
                    f"step {number} cannot be unfolded: a later fold holds its flap to the rest of the paper",
                    subject=str(number),
                )
            hinge.append(((i, j), fs))
    if not hinge:
        raise FoldError(f"step {number} has nothing left to unfold", subject=str(number))
    angles = [signed_fold_angle(sheet.positions, sheet.faces[f], sheet.faces[g], e) for e, (f, g) in hinge]
    if max(_world_turns(sheet, hinge, moving, span)) - min(_world_turns(sheet, hinge, moving, span)) > 1e-6:
        raise FoldError(
            f"step {number} cannot be unfolded: its crease has been folded since; unfold the later folds first",
            subject=str(number),
        )
    if abs(angles[0]) < 1e-9:
        raise FoldError(f"step {number} is already unfolded", subject=str(number))
    still = hinge[0][1][0] if not moving[hinge[0][1][0]] else hinge[0][1][1]
    turner = hinge[0][1][1] if still == hinge[0][1][0] else hinge[0][1][0]
    normal = sheet.face_normals[still]
    direction = line.direction
    cut = unit(np.cross(normal, direction))
    centre = sheet.positions[:, list(sheet.faces[still])].mean(axis=1)
    if vec.mm(cut, centre - line.origin) > 0:
        cut = -cut  # cut_normal must point away from the still side, into where the flap starts flat
    crease = Crease(line.origin, direction, normal)
    # Try both ways; the right one lays the flap back into the still face's plane, beside it.
    for sign in (1.0, -1.0):
        angle = sign * np.radians(abs(angles[0]))
        step = turn_faces(sheet, moving, crease, cut, angle, frames, text, kind="unfold")
        e, (f, g) = hinge[0]
        if abs(signed_fold_angle(step.end.positions, sheet.faces[f], sheet.faces[g], e)) < SEAM_DEG:
            step.info.update(unfolds=number)
            return _keep_senses(sheet, step)
    raise FoldError(f"step {number} cannot be unfolded here", subject=str(number))


def _world_turns(sheet: Sheet, hinge, moving, along: np.ndarray) -> list[float]:
    """For each hinge edge (e, (f, g)), the turn (degrees) about the direction `along` of the
    crease line that lays its moving face back flat: all the same when the flap can unfold as one
    rigid piece. The fold angle is measured about the edge as it runs in face f, and its sense
    where it lies flat is the layers' (settled_fold_angles), not the +-180 of rounding; a valley
    rho unfolds by turning g by +rho about that direction (f by -rho)."""
    settled = sheet.settled_fold_angles()
    out = []
    for e, (f, g) in hinge:
        cf = list(sheet.faces[f])
        i = cf.index(e[0])
        a, b = (e[0], e[1]) if cf[(i + 1) % len(cf)] == e[1] else (e[1], e[0])
        runs = 1.0 if vec.dot(sheet.positions[:, b] - sheet.positions[:, a], along) > 0 else -1.0
        out.append(settled[e] * runs * (1.0 if moving[g] else -1.0))
    return out


def _keep_senses(before: Sheet, step: Step) -> Step:
    """The unfold step with the creases' senses as they were (unfolding does not re-crease)."""
    end = Sheet(step.end.size, step.end.paper, step.end.positions, step.end.faces, step.end.layer, before.creases)
    return Step(step.kind, step.text, step.start, end, step.turns, step.frames, info=step.info)
