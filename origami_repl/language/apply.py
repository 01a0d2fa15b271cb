"""What each model-changing command does to a document: pure functions, Document -> Document.

Each is named as its command's `effect` in command_table.py; `apply` runs the one a command's
spec names.

The fold engine raises in the user's words; nothing here prints. A command either returns the
whole new document or raises, so the document the caller holds is never half changed.
"""

from __future__ import annotations

from fractions import Fraction

from .. import document as d
from ..display.palette import parse_colour
from ..errors import FoldError, LimitError, NameTakenError, StepNotFound, ValueRefusal
from ..paper.collapse import collapse, crease_edges_on
from ..paper.construct import CREASE_ENDS, fold_crease, point_crossing
from ..paper.compound import CompoundSpec, Drive, compound_fold
from ..paper.folds import FoldSpec, basic_fold, turn_over
from ..paper.points import lookup, point_bisect, point_cross, point_mid, point_on, point_square
from ..paper.rabbit_ear import rabbit_fold
from ..paper.traditional import petal_fold, reverse_fold, squash_fold
from ..paper.unfold import unfold_step
from . import commands as c


def fold_spec(kind: str, a: str, b: str, options: c.FoldOptions) -> FoldSpec:
    """The engine's FoldSpec for a diag/parallel command's options, with the language defaults."""
    return FoldSpec(
        kind=kind,
        a=a,
        b=b,
        sense=options.resolved_sense,
        angle=float(options.resolved_angle),
        move=options.move,
        flap=options.resolved_scope == "flap",
        flap_point=options.flap_point,
        unfold=options.unfold,
    )


def _check_limits(doc: d.Document) -> d.Document:
    if len(doc.steps) > d.MAX_STEPS:
        raise LimitError(f"a session holds at most {d.MAX_STEPS} steps")
    if doc.sheet.face_count > d.MAX_FACES:
        raise LimitError(
            f"this fold would make {doc.sheet.face_count} faces; a model holds at most {d.MAX_FACES}"
        )
    if doc.frame_count > d.MAX_TOTAL_FRAMES:
        raise LimitError(f"the animation would have {doc.frame_count} frames; the limit is {d.MAX_TOTAL_FRAMES}")
    return doc


def add_step(doc: d.Document, step, line: str) -> d.Document:
    """The document with `step` made by `line` appended, within the session's limits."""
    return _check_limits(doc.with_line(line, sheet=step.end, steps=doc.steps + (step,)))


def _set(doc: d.Document, line: str, **settings) -> d.Document:
    from dataclasses import replace

    return doc.with_line(line, settings=replace(doc.settings, **settings))


def apply(doc: d.Document, cmd: c.Command, line: str) -> d.Document:
    """The document after `cmd` (typed as `line`); raises OrigamiError and changes nothing."""
    from .registry import spec_of

    effect = spec_of(cmd).effect
    if effect is None:
        raise TypeError(f"{type(cmd).__name__} does not change the model")
    return effect(doc, cmd, line)


# ---- each command's effect, named in its CommandSpec (command_table.py) ----------------------
def new_sheet(doc: d.Document, cmd: c.New, line: str) -> d.Document:
    from ..paper.shapes import paper_of

    paper = paper_of(cmd.shape, None if cmd.size is None else float(cmd.size),
                     None if cmd.height is None else float(cmd.height))
    return d.Document.new(paper.size, doc.settings, doc.log.append(line), corners=cmd.corners, paper=paper)


# How each form of `point` places its point (one command, five forms).
_PLACE = {
    c.PointOn: lambda doc, cmd: point_on(doc.sheet, doc.points, cmd.name, cmd.segment[0], cmd.segment[1], Fraction(cmd.t)),
    c.PointMid: lambda doc, cmd: point_mid(doc.sheet, doc.points, cmd.name, *cmd.pair),
    c.PointCross: lambda doc, cmd: point_cross(doc.sheet, doc.points, cmd.name, *cmd.first, *cmd.second),
    c.PointBisect: lambda doc, cmd: point_bisect(doc.sheet, doc.points, cmd.name, cmd.first, cmd.vertex, cmd.last, cmd.line),
    c.PointSquare: lambda doc, cmd: point_square(doc.sheet, doc.points, cmd.name, cmd.to, cmd.through, cmd.line),
    c.PointFold: lambda doc, cmd: point_crossing(doc.sheet, doc.points, cmd.name, cmd.construction, cmd.line),
}


def new_point(doc: d.Document, cmd, line: str) -> d.Document:
    _free_name(doc, cmd.name)
    p = _PLACE[type(cmd)](doc, cmd)
    return doc.with_line(line, points={**doc.points, cmd.name: p})


def diag(doc: d.Document, cmd: c.Diag, line: str) -> d.Document:
    step = basic_fold(doc.sheet, doc.points, fold_spec("diag", *cmd.pair, cmd.options), doc.settings.frames, cmd.to_text())
    return add_step(doc, step, line)


def parallel(doc: d.Document, cmd: c.Parallel, line: str) -> d.Document:
    spec = fold_spec("parallel", *cmd.segment, cmd.options)
    return add_step(doc, basic_fold(doc.sheet, doc.points, spec, doc.settings.frames, cmd.to_text()), line)


def fold(doc: d.Document, cmd: c.Fold, line: str) -> d.Document:
    """A basic fold along a crease stated by a construction (issue 16): the crease is worked
    on the flat sheet and folded as `parallel` through two points on it, the side of the point
    that lands moving (unless `move P` or `flap P` says otherwise)."""
    points, mover = fold_crease(doc.sheet, doc.points, cmd.construction)
    spec = fold_spec("parallel", *CREASE_ENDS, cmd.options)
    if spec.move is None and mover is not None and not (spec.flap and spec.flap_point):
        from dataclasses import replace

        spec = replace(spec, move=mover)
    return add_step(doc, basic_fold(doc.sheet, points, spec, doc.settings.frames, cmd.to_text()), line)


def flip(doc: d.Document, cmd: c.Flip, line: str) -> d.Document:
    return add_step(doc, turn_over(doc.sheet, doc.settings.frames, cmd.to_text()), line)


def unfold(doc: d.Document, cmd: c.Unfold, line: str) -> d.Document:
    if not 1 <= cmd.step <= len(doc.steps):
        raise StepNotFound.step(cmd.step, len(doc.steps))
    step = unfold_step(doc.sheet, doc.steps[cmd.step - 1], cmd.step, doc.settings.frames, cmd.to_text())
    return add_step(doc, step, line)


def compound(doc: d.Document, cmd: c.Compound, line: str) -> d.Document:
    spec = CompoundSpec(
        drives=tuple(
            Drive(tuple(dr.points), fold_spec(dr.kind, dr.pair[0], dr.pair[1], dr.options)) for dr in cmd.drives
        ),
        solve=tuple(cmd.solve),
        onto=tuple(cmd.onto) if cmd.onto else (),
    )
    return add_step(doc, compound_fold(doc.sheet, doc.points, spec, doc.settings.frames, cmd.to_text()), line)


def collapse_creases(doc: d.Document, cmd: c.Collapse, line: str) -> d.Document:
    return add_step(doc, _collapse(doc, cmd, cmd.to_text()), line)


def reverse(doc: d.Document, cmd: c.Reverse, line: str) -> d.Document:
    step = reverse_fold(doc.sheet, doc.points, *cmd.segment, cmd.mode == "inside", doc.settings.frames, cmd.to_text())
    return add_step(doc, step, line)


def squash(doc: d.Document, cmd: c.Squash, line: str) -> d.Document:
    return add_step(doc, squash_fold(doc.sheet, doc.points, *cmd.pair, doc.settings.frames, cmd.to_text()), line)


def petal(doc: d.Document, cmd: c.Petal, line: str) -> d.Document:
    step = petal_fold(doc.sheet, doc.points, cmd.corner, *cmd.segment, doc.settings.frames, cmd.to_text())
    return add_step(doc, step, line)


def rabbit(doc: d.Document, cmd: c.Rabbit, line: str) -> d.Document:
    step = rabbit_fold(doc.sheet, doc.points, cmd.first, cmd.ear, cmd.last, cmd.toward, doc.settings.frames, cmd.to_text())
    return add_step(doc, step, line)


def frames(doc: d.Document, cmd: c.Frames, line: str) -> d.Document:
    return _set(doc, line, frames=cmd.count)


def view(doc: d.Document, cmd: c.View, line: str) -> d.Document:
    return _set(doc, line, view=float(cmd.theta))


def rotate(doc: d.Document, cmd: c.Rotate, line: str) -> d.Document:
    return _set(doc, line, rotate=float(cmd.degrees))


def turn(doc: d.Document, cmd: c.Turn, line: str) -> d.Document:
    return _set(doc, line, turn=float(cmd.degrees))


def interp(doc: d.Document, cmd: c.Interp, line: str) -> d.Document:
    return _set(doc, line, interp=cmd.mode)


def colors(doc: d.Document, cmd: c.Colors, line: str) -> d.Document:
    front, back = _colour(cmd.front), _colour(cmd.back)
    background = doc.settings.background if cmd.background is None else _colour(cmd.background)
    return _set(doc, line, front=front, back=back, background=background)


def preview(doc: d.Document, cmd: c.Preview, line: str) -> d.Document:
    return _set(doc, line, preview=cmd.enabled)


def outlines(doc: d.Document, cmd: c.Outlines, line: str) -> d.Document:
    return _set(doc, line, outlines=cmd.enabled)


def fit(doc: d.Document, cmd: c.Fit, line: str) -> d.Document:
    return _set(doc, line, fit=cmd.enabled)


def _collapse(doc: d.Document, cmd: c.Collapse, text: str):
    """The collapse step: the named creases (or every flat remembered one) to +-180 degrees."""
    sheet = doc.sheet
    angles = sheet.fold_angles()
    targets: dict = {}
    if not cmd.creases:
        for e, sense in sheet.creases.items():
            if e in angles and abs(angles[e]) < 1e-6:
                targets[e] = 180.0 if sense == "V" else -180.0
        if not targets:
            raise FoldError("there are no flat creases to collapse; make some first with fold-and-unfold")
    for clause in cmd.creases:
        a, b = (lookup(doc.points, n) for n in clause.segment)
        if clause.segment[0] == clause.segment[1]:
            raise FoldError("a crease needs two different points", subject=clause.segment[1])
        edges = crease_edges_on(sheet, a.uv, b.uv)
        known = [e for e in edges if e in sheet.creases]
        if not known and clause.sense is None:
            name = "".join(clause.segment)
            raise FoldError(
                f"there is no crease along {name}; crease it first (e.g. 'parallel {name} unfold') or give its sense",
                subject=clause.segment[0],
            )
        for e in edges if clause.sense else known:
            sense = clause.sense or ("valley" if sheet.creases[e] == "V" else "mountain")
            targets[e] = 180.0 if sense == "valley" else -180.0
    return collapse(sheet, doc.points, targets, cmd.fix, doc.settings.frames, text, what="these creases")


def _colour(text: str):
    try:
        return parse_colour(text)
    except ValueError as e:
        raise ValueRefusal(str(e), subject=text) from None


def _free_name(doc: d.Document, name: str) -> None:
    if name in doc.points:
        raise NameTakenError(f"point {name} already exists; choose another name", subject=name)


# ---- what a setting command says it set (its CommandSpec's `says`) ---------------------------
def _onoff(value) -> str:
    return {True: "on", False: "off"}.get(value, str(value))


def _code(colour) -> str:
    return "".join(str(int(c)) for c in colour)


SETTING_WORDS = {
    "frames": lambda s: f"frames: {s.frames} images a step, from the next step on",
    "view": lambda s: f"view: tilted {s.view:g} degrees about the screen's x axis, for the whole animation",
    "rotate": lambda s: f"rotate: turned {s.rotate:g} degrees in the paper's plane, for the whole animation",
    "turn": lambda s: f"turn: turned {s.turn:g} degrees about the vertical axis, for the whole animation",
    "interp": lambda s: f"interp: {s.interp}, for the whole animation",
    "colors": lambda s: f"colors: front {_code(s.front)}, back {_code(s.back)}, background {_code(s.background)}",
    "preview": lambda s: f"preview: {_onoff(s.preview)}",
    "outlines": lambda s: f"outlines: {_onoff(s.outlines)}",
    "fit": lambda s: f"fit: {_onoff(s.fit)}",
}


def setting_said(name: str):
    """The `says` of setting command `name`: (new document, command) -> what it now is."""
    words = SETTING_WORDS[name]
    return lambda doc, cmd: words(doc.settings)
