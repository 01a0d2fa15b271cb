"""Basic folds (the paper's section 4.2) and the turn-over, as keyframe steps.

Both of the paper's basic folds are one operation: the paper on one side of a crease turns about
the crease line by an angle that grows uniformly over the step (eq. 9). `diag X Y` creases along
the perpendicular bisector of X and Y so that X lands on Y (for the square's A and C that is the
diagonal BD, Fig. 5); `parallel P Q` creases along the line PQ (Fig. 4's EF).

Conventions (the README repeats them):
- valley means the moving side turns toward the viewer (up, +z) and lands on top; mountain
  means it turns away and lands underneath.
- the moving side is the side holding the point given with `move P` (or `flap P`); without one,
  `diag X Y` moves X's side, and `parallel P Q` moves the side holding less paper, or on a tie
  the side on the left of P -> Q seen from the viewer.
- all layers the crease crosses move (every face on the moving side joined to the crease), or
  with `flap P` only the flap holding P: the faces joined to P's face on the moving side, and
  the layers lying on it the way it turns, which it cannot pass through and so takes along.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from . import vec
from ..errors import FoldError
from .geometry import overlapping_polygons, rotate, unit, viewer_facing
from .layers import in_plane, plane_groups, settle
from .motion import Step, Turn
from .points import PaperPoint, faces_holding, lookup, position
from .sheet import Sheet, edge_key
from .split import split_faces
from .tolerances import APPROACH_TURN, ON_LINE

VALLEY_SENSE, MOUNTAIN_SENSE = "valley", "mountain"


@dataclass(frozen=True)
class FoldSpec:
    """A basic fold as the language states it."""

    kind: str  # "diag" (fold a onto b) or "parallel" (crease through a and b)
    a: str
    b: str
    sense: str = VALLEY_SENSE
    angle: float = 180.0  # degrees, in (0, 180]
    move: str | None = None
    flap: bool = False
    flap_point: str | None = None
    unfold: bool = False

    @property
    def crease_name(self) -> str:
        return f"{self.a}{self.b}" if len(self.a) == len(self.b) == 1 else f"{self.a} {self.b}"


@dataclass(frozen=True, eq=False)
class Crease:
    """A crease line in space with the plane of paper it lies in."""

    origin: np.ndarray  # (3,) a point of the crease line
    direction: np.ndarray  # (3,) unit, along the crease
    normal: np.ndarray  # (3,) unit normal of the paper's plane there, toward the viewer

    def distance(self, pts: np.ndarray) -> np.ndarray:
        """(k,) distances of (3, k) points from the crease line."""
        rel = pts - self.origin[:, None]
        along = vec.mm(self.direction, rel)
        return vec.lnorm(rel - np.outer(self.direction, along), axis=0)


def _paper_plane_normal(sheet: Sheet, held: PaperPoint, others: list[np.ndarray], what: str,
                        also: PaperPoint | None = None) -> np.ndarray:
    """Normal of a face holding `held` whose plane also contains `others`: first of a face
    holding `also` too (the crease's other end), since a line can lie in two planes of paper
    (a dart's wing lifted about the line its other wing hinges on)."""
    eps = sheet.eps * ON_LINE
    normals = sheet.face_normals
    candidates = faces_holding(sheet, held.uv)
    both = [f for f in faces_holding(sheet, also.uv) if f in candidates] if also is not None else []
    for f in both + candidates + list(range(sheet.face_count)):
        x0 = sheet.positions[:, sheet.faces[f][0]]
        if all(abs(vec.mm(normals[f], o - x0)) <= eps for o in others):
            return viewer_facing(normals[f])
    raise FoldError(f"{what} does not lie in the plane of the paper")


def resolve_crease(sheet: Sheet, points: Mapping[str, PaperPoint], spec: FoldSpec) -> tuple[Crease, np.ndarray]:
    """The crease of a fold, and a point (3,) on the side that moves by default."""
    pa, pb = lookup(points, spec.a), lookup(points, spec.b)
    xa, xb = position(sheet, pa), position(sheet, pb)
    if spec.kind == "diag":
        if spec.a == spec.b:
            raise FoldError(f"a point cannot fold onto itself: diag {spec.a} {spec.b}", subject=spec.b)
        if vec.lnorm(xb - xa) <= sheet.eps:
            raise FoldError(f"{spec.a} already lies on {spec.b}; there is nothing to fold", subject=spec.b)
        n = _paper_plane_normal(sheet, pa, [xa, xb], f"the fold of {spec.a} onto {spec.b}", pb)
        d = xb - xa
        if abs(vec.mm(n, unit(d))) > 1e-6:
            raise FoldError(f"{spec.a} and {spec.b} are not on one plane of paper; cannot fold one onto the other", subject=spec.b)
        return Crease((xa + xb) / 2.0, unit(np.cross(n, d)), n), xa
    if spec.a == spec.b or vec.lnorm(xb - xa) <= sheet.eps:
        raise FoldError(
            f"crease {spec.crease_name} needs two points apart; {spec.a} and {spec.b} lie on each other", subject=spec.b
        )
    n = _paper_plane_normal(sheet, pa, [xa, xb], f"crease {spec.crease_name}", pb)
    u = unit(xb - xa)
    return Crease(xa, u, n), xa + np.cross(n, u)


def _components(sheet: Sheet, allowed: np.ndarray, seeds: list[int], blocked=frozenset()) -> np.ndarray:
    """bool (f,): faces joined to `seeds` through shared edges (not those in `blocked`), moving
    only through `allowed`."""
    neighbours: dict[int, list[int]] = {}
    for e, fs in sheet.edge_faces.items():
        if len(fs) == 2 and e not in blocked:
            neighbours.setdefault(fs[0], []).append(fs[1])
            neighbours.setdefault(fs[1], []).append(fs[0])
    seen = np.zeros(sheet.face_count, dtype=bool)
    stack = [s for s in seeds if allowed[s]]
    while stack:
        f = stack.pop()
        if seen[f]:
            continue
        seen[f] = True
        stack.extend(g for g in neighbours.get(f, []) if allowed[g] and not seen[g])
    return seen


def _lying_over(sheet: Sheet, chosen: np.ndarray, others: np.ndarray, toward: np.ndarray) -> np.ndarray:
    """bool (f,): the faces of `others` lying on a face of `chosen` on the side `toward` (the
    way the chosen faces are about to turn), sharing area with it: they would be passed through.

    The pairs of layers.overlapping_pairs that could answer yes (a chosen face under another
    along `toward`, in one plane) are the only ones tested for shared area: most pairs of a
    stack are two chosen faces or two others.
    """
    out = np.zeros(sheet.face_count, dtype=bool)
    height = sheet.layer * vec.snap_parallel(vec.mm(sheet.face_normals, toward))
    for members, gn in plane_groups(sheet, sheet.positions, sheet.face_normals):
        if len(members) < 2:
            continue
        c, o, h = chosen[members], others[members], height[members]
        under = c[:, None] & o[None, :] & (h[None, :] > h[:, None])  # [i, j]: i chosen, j others above it
        if not under.any():
            continue
        # Only the faces of such pairs are laid flat, in the plane coordinates of the whole
        # group (in_plane's frame is its first face's).
        use = np.flatnonzero(under.any(axis=1) | under.any(axis=0))
        flat = in_plane(sheet, sheet.positions, members, gn, only=members[use])
        wanted = under[np.ix_(use, use)]
        for i, j in overlapping_polygons([flat[int(members[u])] for u in use], sheet.eps, wanted):
            for a, b in ((i, j), (j, i)):
                if wanted[a, b]:  # a chosen, b lying over it
                    out[int(members[use[b]])] = True
    return out


def _with_layers_over(sheet: Sheet, chosen: np.ndarray, plus: np.ndarray, toward: np.ndarray, hinge) -> np.ndarray:
    """`chosen` with every face of `plus` it would push along turning `toward`: the layers
    lying over it, each with what is joined to it short of the hinge, until none is left."""
    while (over := _lying_over(sheet, chosen, plus & ~chosen, toward)).any():
        chosen = chosen | _components(sheet, plus, [int(f) for f in np.flatnonzero(over)], hinge)
    return chosen


def _touching(sheet: Sheet, crease: Crease) -> np.ndarray:
    """bool (f,): faces with an edge lying on the crease line."""
    on_line = crease.distance(sheet.positions) <= sheet.eps * ON_LINE
    out = np.zeros(sheet.face_count, dtype=bool)
    for (i, j), fs in sheet.edge_faces.items():
        if on_line[i] and on_line[j]:
            out[list(fs)] = True
    return out


def basic_fold(sheet: Sheet, points: Mapping[str, PaperPoint], spec: FoldSpec, frames: int, text: str = "") -> Step:
    """The step folding `sheet` as `spec` says; raises FoldError (and changes nothing) if it can't."""
    if not 0.0 < spec.angle <= 180.0:
        raise FoldError(f"fold angle {spec.angle:g} is outside (0, 180] degrees", subject=f"{spec.angle:g}")
    crease, default_side = resolve_crease(sheet, points, spec)
    cut_normal = unit(np.cross(crease.normal, crease.direction))  # across the crease, in the paper
    mover = spec.flap_point if spec.flap and spec.flap_point else spec.move
    if spec.flap and spec.flap_point and spec.move and spec.move != spec.flap_point:
        side_move = _side(sheet, points, spec.move, crease, cut_normal)
        side_flap = _side(sheet, points, spec.flap_point, crease, cut_normal)
        if side_move != side_flap:
            raise FoldError(f"move {spec.move} and flap {spec.flap_point} are on opposite sides of the crease", subject=spec.flap_point)
    if mover is not None:
        side = _side(sheet, points, mover, crease, cut_normal)
    elif spec.kind == "diag":
        side = 1.0 if vec.mm(cut_normal, default_side - crease.origin) > 0 else -1.0
    else:
        side = _lighter_side(sheet, crease, cut_normal)
    cut_normal = cut_normal * side

    trial = split_faces(sheet, crease.origin, cut_normal)
    plus = trial.side > 0
    # A flap may turn about a line the rest of the model lies wholly on one side of (a wing
    # folded down onto the body and lifted again); a whole fold needs paper on both sides.
    if not plus.any() or not ((trial.side < 0).any() or spec.flap):
        raise FoldError(f"the crease {_crease_words(spec)} does not cross the paper", subject=spec.b)
    if spec.flap:
        flap_name = spec.flap_point or mover or spec.a
        seeds = [f for f in faces_holding(trial.sheet, lookup(points, flap_name).uv) if plus[f]]
        if not seeds:
            raise FoldError(f"point {flap_name} is not on the side that moves", subject=flap_name)
        seeds = [max(seeds, key=lambda f: trial.sheet.layer[f] * float(vec.snap_parallel(vec.mm(trial.sheet.face_normals[f], crease.normal))))]
        # A flap is what turns about the crease: never what lies beyond its hinge. (Folded over
        # onto the moving side earlier, the rest of the model is on that side too: a wing spread
        # again along the line it was folded down on.)
        on_line = crease.distance(trial.sheet.positions) <= trial.sheet.eps * ON_LINE
        hinge = frozenset(e for e in trial.sheet.edge_faces if on_line[e[0]] and on_line[e[1]])
    else:
        seeds = list(np.flatnonzero(_touching(trial.sheet, crease) & plus))
        hinge = frozenset()
    chosen = _components(trial.sheet, plus, seeds, hinge)
    sense = 1.0 if spec.sense == VALLEY_SENSE else -1.0
    toward = crease.normal * sense
    carried = ""
    if spec.flap:
        # A flap that would turn up through layers lying over it takes them with it, as a hand
        # turning a flap takes the pages lying on it (a dart's wing with the corner flaps
        # folded onto it), each with what is joined to it on this side short of the hinge,
        # until nothing on this side lies over what turns. Each of them meets the still part
        # of the model only along the crease, so it turns about it with the flap. (Not all
        # that is joined to the flap beyond its hinge: where the rest of the model lies on
        # this side too, that is all of it: a wing lifted again takes only its own layers.)
        alone = chosen
        chosen = _with_layers_over(trial.sheet, alone, plus, toward, hinge)
    if spec.flap and (chosen != alone).any():
        if chosen.all():
            where, way, other = ("under", "toward the viewer", "mountain") if sense > 0 else ("on", "away from the viewer", "valley")
            if _with_layers_over(trial.sheet, alone, plus, -toward, hinge).all():  # a letter fold's inner panel
                message = (f"the flap holding {flap_name} lies between layers of the rest of the model: turned either way "
                           f"it would push all of it along; unfold or lift the layers around it first")
            else:
                message = (f"the flap holding {flap_name} lies {where} the rest of the model: turned {way} it would push "
                           f"all of it along; fold it the other way ({other}), or turn the model over first")
            raise FoldError(message, subject=flap_name)
        on = "over" if sense > 0 else "under"
        carried = (f"the flap holding {flap_name} takes the layers lying {on} it on this side of the crease "
                   f"(it cannot pass through them); to leave them, fold it the other way or move them first")
    if not chosen.any():
        raise FoldError(f"the crease {_crease_words(spec)} does not cross the paper", subject=spec.b)
    if chosen.all():
        raise FoldError(f"the crease {_crease_words(spec)} has the whole model on one side: nothing would stay still", subject=spec.b)

    # Split only the faces whose moving part turns: the layers the crease does not fold stay whole.
    keys = {(int(o), 1) for o in trial.origin[chosen]}
    result = split_faces(sheet, crease.origin, cut_normal, only={k[0] for k in keys})
    start = result.sheet
    moving = np.array([(int(o), int(s)) in keys for o, s in zip(result.origin, result.side)])
    _refuse_tears(start, moving, crease, spec)

    step = turn_faces(start, moving, crease, cut_normal, sense * math.radians(spec.angle), frames, text, spec.unfold)
    step.info.update(crease=spec.crease_name, moving_region=[start.paper[list(start.faces[f])] for f in np.flatnonzero(moving)])
    if carried:
        step.info["note"] = carried
    return step


def turn_faces(
    start: Sheet,
    moving: np.ndarray,
    crease: Crease,
    cut_normal: np.ndarray,
    angle: float,
    frames: int,
    text: str,
    there_and_back: bool = False,
    kind: str = "fold",
) -> Step:
    """The step turning faces `moving` (bool (f,)) about `crease` by `angle` radians.

    `cut_normal` points from the crease into the moving side; a positive angle turns the moving
    side toward the crease's paper normal (a valley as the viewer sees it). The creases on the line
    are remembered with their sense relative to the paper's front.
    """
    still_vertices = {v for f, cyc in enumerate(start.faces) if not moving[f] for v in cyc}
    turning = np.array(sorted({v for f, cyc in enumerate(start.faces) if moving[f] for v in cyc} - still_vertices), dtype=int)
    axis = unit(np.cross(cut_normal, crease.normal))  # turns the moving side toward the viewer
    turn = Turn(turning, crease.origin, axis, angle, there_and_back=there_and_back)

    folded = start.positions.copy()
    folded[:, turning] = rotate(start.positions[:, turning], crease.origin, axis, angle)
    approach = start.positions.copy()
    approach[:, turning] = rotate(start.positions[:, turning], crease.origin, axis, angle * APPROACH_TURN)
    folded_layer = settle(start, folded, moving, approach)
    # A fold-and-unfold passes through the folded state and ends where it began.
    end_pos, layer = (start.positions, start.layer) if there_and_back else (folded, folded_layer)
    creases = dict(start.creases)
    normals = start.face_normals
    on_line = crease.distance(start.positions) <= start.eps * ON_LINE
    crease_edges = []
    for e, fs in start.edge_faces.items():
        if len(fs) == 2 and moving[fs[0]] != moving[fs[1]] and on_line[e[0]] and on_line[e[1]]:
            still = fs[0] if not moving[fs[0]] else fs[1]
            front_up = vec.mm(normals[still], crease.normal) > 0
            if abs(angle) > 1e-12:
                creases[e] = "V" if (angle > 0) == front_up else "M"
            crease_edges.append(e)
    end = Sheet(start.size, start.paper, end_pos, start.faces, layer, creases)
    info = {"moving_faces": int(moving.sum()), "crease_edges": crease_edges}
    return Step(kind, text, start, end, (turn,), frames, info=info, mid_layer=folded_layer if there_and_back else None)


def _crease_words(spec: FoldSpec) -> str:
    return f"folding {spec.a} onto {spec.b}" if spec.kind == "diag" else spec.crease_name


def _side(sheet: Sheet, points, name: str, crease: Crease, cut_normal: np.ndarray) -> float:
    x = position(sheet, lookup(points, name))
    s = vec.mm(cut_normal, x - crease.origin)
    if abs(s) <= sheet.eps * ON_LINE:
        raise FoldError(f"point {name} is on the crease; name a point on the side that should move", subject=name)
    return 1.0 if s > 0 else -1.0


def _lighter_side(sheet: Sheet, crease: Crease, cut_normal: np.ndarray) -> float:
    """+1 if the left side (along cut_normal) holds no more paper than the right, else -1."""
    trial = split_faces(sheet, crease.origin, cut_normal)
    areas = trial.sheet.face_areas
    left, right = areas[trial.side > 0].sum(), areas[trial.side < 0].sum()
    return 1.0 if left <= right + sheet.eps * sheet.size else -1.0


def _refuse_tears(sheet: Sheet, moving: np.ndarray, crease: Crease, spec: FoldSpec) -> None:
    on_line = crease.distance(sheet.positions) <= sheet.eps * ON_LINE
    for (i, j), fs in sheet.edge_faces.items():
        if len(fs) == 2 and moving[fs[0]] != moving[fs[1]] and not (on_line[i] and on_line[j]):
            hint = " fold one flap with 'flap P'," if not spec.flap else ""
            raise FoldError(
                f"the fold {_crease_words(spec)} would tear the paper: the moving layers are joined to the rest "
                f"away from the crease;{hint} or choose another crease",
                subject=spec.b,
            )


def turn_over(sheet: Sheet, frames: int, text: str = "flip") -> Step:
    """The paper's 裏返し: the whole model turns 180 degrees about the screen's vertical axis.

    The turn is about the vertical line through the centre of the model's bounding box, so the
    model stays where it was on the screen; every face's front and back swap toward the viewer,
    which reverses the layer order with no bookkeeping (layers.py).
    """
    pos = sheet.positions
    centre = (pos.min(axis=1) + pos.max(axis=1)) / 2.0
    axis = np.array([0.0, 1.0, 0.0])
    everyone = np.arange(sheet.vertex_count)
    end_pos = rotate(pos, centre, axis, math.pi)
    end = Sheet(sheet.size, sheet.paper, end_pos, sheet.faces, sheet.layer, sheet.creases)
    return Step("flip", text, sheet, end, (Turn(everyone, centre, axis, math.pi),), frames)
