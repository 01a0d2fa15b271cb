"""What each model-changing command does to a document: pure functions, Document -> Document.

The fold engine raises in the user's words; nothing here prints. A command either returns the
whole new document or raises, so the document the caller holds is never half changed.
"""

from __future__ import annotations

from fractions import Fraction

from .. import document as d
from ..display.palette import parse_colour
from ..errors import FoldError, LimitError, NameTakenError, StepNotFound, ValueRefusal
from ..paper.collapse import collapse, crease_edges_on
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


def _with_step(doc: d.Document, step, line: str) -> d.Document:
    return _check_limits(doc.with_line(line, sheet=step.end, steps=doc.steps + (step,)))


def _set(doc: d.Document, line: str, **settings) -> d.Document:
    from dataclasses import replace

    return doc.with_line(line, settings=replace(doc.settings, **settings))


def apply(doc: d.Document, cmd: c.Command, line: str) -> d.Document:
    """The document after `cmd` (typed as `line`); raises OrigamiError and changes nothing."""
    s = doc.settings
    text = cmd.to_text()
    if isinstance(cmd, c.New):
        size = d.DEFAULT_SIZE if cmd.size is None else float(cmd.size)
        return d.Document.new(size, s, doc.log.append(line), corners=cmd.corners or ("A", "B", "C", "D"))
    if isinstance(cmd, c.PointOn):
        _free_name(doc, cmd.name)
        p = point_on(doc.sheet, doc.points, cmd.name, cmd.segment[0], cmd.segment[1], Fraction(cmd.t))
        return doc.with_line(line, points={**doc.points, cmd.name: p})
    if isinstance(cmd, c.PointMid):
        _free_name(doc, cmd.name)
        p = point_mid(doc.sheet, doc.points, cmd.name, *cmd.pair)
        return doc.with_line(line, points={**doc.points, cmd.name: p})
    if isinstance(cmd, c.PointCross):
        _free_name(doc, cmd.name)
        p = point_cross(doc.sheet, doc.points, cmd.name, *cmd.first, *cmd.second)
        return doc.with_line(line, points={**doc.points, cmd.name: p})
    if isinstance(cmd, c.PointBisect):
        _free_name(doc, cmd.name)
        p = point_bisect(doc.sheet, doc.points, cmd.name, cmd.first, cmd.vertex, cmd.last, cmd.line)
        return doc.with_line(line, points={**doc.points, cmd.name: p})
    if isinstance(cmd, c.PointSquare):
        _free_name(doc, cmd.name)
        p = point_square(doc.sheet, doc.points, cmd.name, cmd.to, cmd.through, cmd.line)
        return doc.with_line(line, points={**doc.points, cmd.name: p})
    if isinstance(cmd, c.Diag):
        step = basic_fold(doc.sheet, doc.points, fold_spec("diag", *cmd.pair, cmd.options), s.frames, text)
        return _with_step(doc, step, line)
    if isinstance(cmd, c.Parallel):
        step = basic_fold(doc.sheet, doc.points, fold_spec("parallel", *cmd.segment, cmd.options), s.frames, text)
        return _with_step(doc, step, line)
    if isinstance(cmd, c.Flip):
        return _with_step(doc, turn_over(doc.sheet, s.frames, text), line)
    if isinstance(cmd, c.Unfold):
        if not 1 <= cmd.step <= len(doc.steps):
            raise StepNotFound.step(cmd.step, len(doc.steps))
        step = unfold_step(doc.sheet, doc.steps[cmd.step - 1], cmd.step, s.frames, text)
        return _with_step(doc, step, line)
    if isinstance(cmd, c.Compound):
        spec = CompoundSpec(
            drives=tuple(
                Drive(tuple(dr.points), fold_spec(dr.kind, dr.pair[0], dr.pair[1], dr.options)) for dr in cmd.drives
            ),
            solve=tuple(cmd.solve),
            onto=tuple(cmd.onto) if cmd.onto else (),
        )
        return _with_step(doc, compound_fold(doc.sheet, doc.points, spec, s.frames, text), line)
    if isinstance(cmd, c.Collapse):
        return _with_step(doc, _collapse(doc, cmd, text), line)
    if isinstance(cmd, c.Reverse):
        step = reverse_fold(doc.sheet, doc.points, *cmd.segment, cmd.mode == "inside", s.frames, text)
        return _with_step(doc, step, line)
    if isinstance(cmd, c.Squash):
        return _with_step(doc, squash_fold(doc.sheet, doc.points, *cmd.pair, s.frames, text), line)
    if isinstance(cmd, c.Petal):
        return _with_step(doc, petal_fold(doc.sheet, doc.points, cmd.corner, *cmd.segment, s.frames, text), line)
    if isinstance(cmd, c.Rabbit):
        step = rabbit_fold(doc.sheet, doc.points, cmd.first, cmd.ear, cmd.last, cmd.toward, s.frames, text)
        return _with_step(doc, step, line)
    if isinstance(cmd, c.Frames):
        return _set(doc, line, frames=cmd.count)
    if isinstance(cmd, c.View):
        return _set(doc, line, view=float(cmd.theta))
    if isinstance(cmd, c.Interp):
        return _set(doc, line, interp=cmd.mode)
    if isinstance(cmd, c.Colors):
        front = _colour(cmd.front)
        back = _colour(cmd.back)
        bg = s.background if cmd.background is None else _colour(cmd.background)
        return _set(doc, line, front=front, back=back, background=bg)
    if isinstance(cmd, c.Preview):
        return _set(doc, line, preview=cmd.enabled)
    if isinstance(cmd, c.Outlines):
        return _set(doc, line, outlines=cmd.enabled)
    if isinstance(cmd, c.Fit):
        return _set(doc, line, fit=cmd.enabled)
    raise TypeError(f"{type(cmd).__name__} does not change the model")


MODEL_COMMANDS = (
    c.New,
    c.PointOn,
    c.PointMid,
    c.PointCross,
    c.PointBisect,
    c.PointSquare,
    c.Diag,
    c.Parallel,
    c.Flip,
    c.Unfold,
    c.Frames,
    c.View,
    c.Interp,
    c.Colors,
    c.Preview,
    c.Outlines,
    c.Fit,
    c.Compound,
    c.Collapse,
    c.Reverse,
    c.Squash,
    c.Petal,
    c.Rabbit,
)

FOLD_COMMANDS = (c.Diag, c.Parallel, c.Flip, c.Unfold, c.Compound, c.Collapse, c.Reverse, c.Squash, c.Petal, c.Rabbit)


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
