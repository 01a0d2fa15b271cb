"""Text a person reads: the step table, the check report, the point list and help.

Pure functions from a document (or the command table) to strings and plain dicts; the REPL and
the command line print them, the JSON form of `check` is the same dict.
"""

from __future__ import annotations

import numpy as np

from ..display.projection import adjacent_overlap
from ..document import Document
from ..paper.compound import vertex_names
from ..paper.isometry import face_pairs, relative_errors
from ..paper.points import position
from ..timeline import scene_for, steps_table, view_of
from .messages import counted, wrapped
from .registry import COMMANDS


def check_report(doc: Document) -> dict:
    """Per step and overall: frames, the largest relative adjacent-distance error and its pair,
    adjacent faces folded over one another (the paper's 5.5 sign test), interpolation mode."""
    view = view_of(doc)
    rows = []
    worst, worst_pair, worst_step = 0.0, None, None
    for i, step in enumerate(doc.steps, start=1):
        frames = step.all_frames(doc.settings.interp)
        pairs = face_pairs(step.start)
        err = relative_errors(step.start, frames, pairs)
        k = int(np.argmax(err)) if err.size else 0
        f, p = divmod(k, err.shape[1]) if err.size else (0, 0)
        e = float(err.flat[k]) if err.size else 0.0
        names = vertex_names(step.start, doc.points)
        pair = [names.get(int(v), _where_on_sheet(step.start, int(v))) for v in pairs[p]] if err.size else []
        scene = scene_for(step.start, step.end.layer)
        over = [int((adjacent_overlap(scene, fr, view) < 0).sum()) for fr in frames]
        rows.append(
            {
                "step": i,
                "command": step.text,
                "frames": step.frames,
                "max_edge_rel_err": e,
                "worst_pair": pair,
                "worst_frame": f + 1,
                "overlaps": over,
                "faces": step.end.face_count,
            }
        )
        if e >= worst:
            worst, worst_pair, worst_step = e, pair, i
    return {
        "steps": len(doc.steps),
        "frames": doc.frame_count,
        "max_edge_rel_err": worst,
        "worst_pair": worst_pair,
        "worst_step": worst_step,
        "interp": doc.settings.interp,
        "per_step": rows,
    }


def _where_on_sheet(sheet, vertex: int) -> str:
    """A vertex no named point marks, by where it lies on the flat sheet: '(141.4, 58.58)'
    (an internal number such as v7 would tell the person nothing)."""
    u, v = sheet.paper[vertex]
    return f"({u:.4g}, {v:.4g})"


def check_text(report: dict) -> str:
    pairs = ["-".join(r["worst_pair"]) for r in report["per_step"]]
    width = max([7, *map(len, pairs)])  # the column as wide as its widest pair
    lines = [f"{'step':>4}  {'frames':>6}  {'max rel err':>11}  {'pair':<{width}} {'overlaps':>8}  command"]
    for r, pair in zip(report["per_step"], pairs):
        lines.append(
            f"{r['step']:>4}  {r['frames']:>6}  {r['max_edge_rel_err']:>11.2e}  {pair:<{width}} {max(r['overlaps'] or [0]):>8}  {r['command']}"
        )
    pair = "-".join(report["worst_pair"] or [])
    lines.append(
        f"{counted(report['steps'], 'step')}, {counted(report['frames'], 'frame')}, interp {report['interp']}: "
        f"largest relative distance error {report['max_edge_rel_err']:.2e}" + (f" ({pair}, step {report['worst_step']})" if pair else "")
    )
    return "\n".join(lines)


def steps_text(doc: Document) -> str:
    if not doc.steps:
        return "no steps yet: the flat sheet is frame 1"
    lines = [f"{'step':>4}  {'frames':>6}  {'animation frames':<16}  command"]
    for i, text, n, first in steps_table(doc):
        lines.append(f"{i:>4}  {n:>6}  {f'{first}-{first + n - 1}':<16}  {text}")
    lines.append(f"{counted(len(doc.steps), 'step')}, {counted(doc.frame_count, 'frame')} (steps share their key frames)")
    return "\n".join(lines)


def points_text(doc: Document) -> str:
    lines = [f"{'name':<5} {'on the flat sheet':<22} now (x, y, z)"]
    for name in sorted(doc.points, key=lambda n: (n[0].lower(), n[0].islower(), len(n), n)):
        p = doc.points[name]
        x = position(doc.sheet, p)
        lines.append(f"{name:<5} ({p.u:8.3f}, {p.v:8.3f})    ({x[0]:8.3f}, {x[1]:8.3f}, {x[2]:8.3f})")
    return "\n".join(lines)


def help_text(topic: str | None) -> str:
    if topic is None:
        width = max(len(name) for name in COMMANDS)
        body = [f"  {name:<{width}}  {spec.summary}" for name, spec in COMMANDS.items()]
        return "Commands (help NAME for one):\n" + "\n".join(body)
    spec = COMMANDS[topic]
    usage = "\n".join(f"  {u}" for u in spec.usages)
    return f"{wrapped(spec.summary)}\nusage:\n{usage}\n{wrapped(spec.help)}"
