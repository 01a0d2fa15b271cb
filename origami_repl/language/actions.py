"""What each session command does: undo and redo, reports, pictures, files.

Each function is named as its command's `action` in command_table.py and is called as
action(interpreter, command, line) -> Outcome. Unlike a fold's effect (apply.py), an action works
on the session rather than the model: the undo history, the files on disk, what to show. It
raises an OrigamiError subclass in the person's words and then has changed nothing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import ExportError, HistoryError, StepNotFound
from ..timeline import resolve
from . import commands as c
from .messages import counted
from .outcome import Outcome


def _commands(n: int) -> str:
    return counted(n, "command")


def _taken_back(before, after) -> str:
    """The command lines one document has and the other has not: what undo or redo moved."""
    lines = before.lines[len(after.lines):] if len(before.lines) > len(after.lines) else after.lines[len(before.lines):]
    shown = [line for line in lines if line.strip() and not line.lstrip().startswith("#")]
    return ", ".join(f"'{line.strip()}'" for line in shown[-3:]) + (" and more" if len(shown) > 3 else "")


def _written_text(paths: list[Path]) -> str:
    if not paths:
        return "nothing written"
    if len(paths) == 1:
        return f"wrote {paths[0]}"
    return f"wrote {len(paths)} files: {paths[0].name} .. {paths[-1].name} in {paths[0].parent}"


# verb -> (its past, its participle), for what undo and redo say
_HISTORY_WORDS = {"undo": ("undid", "undone"), "redo": ("redid", "redone")}


def _step_history(it, n: int, source: list, target: list, verb: str) -> Outcome:
    """Move `n` documents from one history stack to the other (undo: from the undo stack to
    the redo stack; redo the other way), saying which commands moved."""
    past, participle = _HISTORY_WORDS[verb]
    if n > len(source):
        said = f"nothing to {verb}" if not source else f"only {_commands(len(source))} can be {participle}"
        raise HistoryError(said, subject=str(n))
    was = it.document
    for _ in range(n):
        target.append(it.document)
        it.document = source.pop()
    what = _taken_back(was, it.document)
    return Outcome(changed=True, text=f"{past} {_commands(n)}" + (f": {what}" if what else ""),
                   show=resolve(it.document, None, None))


def undo(it, cmd: c.Undo, line: str) -> Outcome:
    outcome = _step_history(it, cmd.times, it.undo_stack, it.redo_stack, "undo")
    outcome.command = cmd
    return outcome


def redo(it, cmd: c.Redo, line: str) -> Outcome:
    outcome = _step_history(it, cmd.times, it.redo_stack, it.undo_stack, "redo")
    outcome.command = cmd
    return outcome


def show(it, cmd: c.Show, line: str) -> Outcome:
    try:
        ref = resolve(it.document, cmd.step, cmd.frame)
    except StepNotFound as e:
        where = next((s.text for s in cmd.spans[1:]), None)  # the STEP[.FRAME] as typed
        raise StepNotFound(e.message, subject=where) from None
    return Outcome(show=ref, command=cmd)


def play(it, cmd: c.Play, line: str) -> Outcome:
    if cmd.step is not None and not 1 <= cmd.step <= len(it.document.steps):
        raise StepNotFound.step(cmd.step, len(it.document.steps))
    return Outcome(play=cmd.step or 0, command=cmd)


def steps(it, cmd: c.Steps, line: str) -> Outcome:
    from .reports import steps_text

    return Outcome(text=steps_text(it.document), command=cmd)


def check(it, cmd: c.Check, line: str) -> Outcome:
    from .reports import check_report, check_text

    return Outcome(text=check_text(check_report(it.document)), command=cmd)


def points(it, cmd: c.Points, line: str) -> Outcome:
    from .reports import points_text

    return Outcome(text=points_text(it.document), command=cmd)


def help_(it, cmd: c.Help, line: str) -> Outcome:
    from .reports import help_text

    return Outcome(text=help_text(cmd.topic), command=cmd)


def quit_(it, cmd: c.Quit, line: str) -> Outcome:
    return Outcome(quit=True, command=cmd)


def export(it, cmd: c.Export, line: str) -> Outcome:
    from ..exporting import export as write

    path = it.path(cmd.path)
    try:
        written = write(it.document, path, cmd.format, scale=cmd.scale, delay=cmd.delay, hold=cmd.hold, loop=cmd.loop,
                        overwrite=cmd.force, progress=it.progress)
    except KeyboardInterrupt:
        # Single-file writers remove their temporary file; nothing sits under the name.
        raise ExportError(f"export interrupted: nothing was written to {cmd.path}", subject=cmd.path) from None
    return Outcome(text=_written_text(written), written=written, command=cmd)


def creases(it, cmd: c.Creases, line: str) -> Outcome:
    from ..display.crease_pattern import render_crease_pattern, sheet_crease_edges
    from ..display.export import write_png

    doc = it.document
    sheet = doc.sheet
    edges = sheet_crease_edges(sheet)
    if cmd.path is None:
        n = len(sheet.creases)

        def picture(spacing: float, sheet=sheet, edges=edges, bg=doc.settings.background):
            # Terminal cells sample the picture sparsely: lines as wide as the spacing.
            return render_crease_pattern(sheet.paper, sheet.size, edges, bg, width=max(1, int(np.ceil(spacing))))

        return Outcome(text=f"crease pattern: {n} crease edge{'s' if n != 1 else ''}", picture=picture, command=cmd)
    path = it.path(cmd.path)
    store = render_crease_pattern(sheet.paper, sheet.size, edges, doc.settings.background)
    write_png(store, path, cmd.scale or 1, overwrite=cmd.force)
    return Outcome(text=f"wrote {cmd.path}", written=[path], command=cmd)


def save(it, cmd: c.Save, line: str) -> Outcome:
    from .interpreter import save_session

    doc = it.document
    path = it.path(cmd.path)
    own = it.session_path is not None and path.resolve() == it.session_path.resolve()
    save_session(doc, path, overwrite=cmd.force or own)
    it.session_path = path
    return Outcome(text=f"saved {counted(len(doc.lines), 'line')} to {cmd.path}", written=[path], command=cmd)


def load(it, cmd: c.Load, line: str) -> Outcome:
    path = it.path(cmd.path)
    new = it.load_file(path)  # a missing file, a folder, a device or a pipe: refused by name
    it.commit(new)
    it.session_path = path
    return Outcome(changed=True, text=f"loaded {cmd.path}: {counted(len(new.steps), 'step')}, {counted(new.frame_count, 'frame')}",
                   show=resolve(new, None, None), command=cmd)
