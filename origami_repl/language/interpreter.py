"""The one execute path shared by the REPL, replay and check: a line in, a new document out.

The interpreter holds the document, the undo and redo stacks and where relative paths start.
Every line either applies whole or raises a CommandError (or ParseError) carrying the column of
the word to blame, and the document is then exactly what it was. Nothing here prints: results
come back as an Outcome for the shell to show.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable

import numpy as np

from ..document import Document
from ..errors import (CommandError, ExportError, FileExistsRefusal, HistoryError, LimitError, OrigamiError, ParseError,
                      ReadError, SessionFileError, StepNotFound, UnknownPointError)
from . import commands as c
from .apply import FOLD_COMMANDS, MODEL_COMMANDS, apply
from .messages import suggest_name
from .parser import parse_with_comment, span_of
from .reports import check_report, check_text, help_text, points_text, steps_text
from .session_text import parse_session
from ..timeline import FrameRef, resolve

MAX_LOAD_DEPTH = 8  # a session loading a session loading ... ends here, not in a loop


def _commands(n: int) -> str:
    return f"{n} command{'' if n == 1 else 's'}"


@dataclass
class Outcome:
    """What a line did, for the shell to show.

    text: a report to print; show: a frame to preview; play: a step (1-based) or 0 for all;
    changed: the document changed; quit: the person asked to leave; written: files written;
    note: what a fold did beyond what it was told, said after its picture (a flap taking the
    layers lying over it).
    """

    text: str = ""
    show: FrameRef | None = None
    play: int | None = None
    changed: bool = False
    quit: bool = False
    written: list[Path] = field(default_factory=list)
    command: c.Command | None = None
    # A picture that is not a frame (the crease pattern): called with the preview's sample
    # spacing in pixels, so thin lines can be drawn wide enough to survive it.
    picture: Callable[[float], object] | None = None
    note: str = ""


class Interpreter:
    """Runs command lines against a document with undo and redo.

    base_dir: where relative paths in commands start (a session file's folder while it runs).
    progress: called as progress(done, total) during exports.
    frames: if given, every step has this many frames whatever `frames` commands say, in this
        interpreter and in the sessions it loads (`replay --frames N`).
    """

    def __init__(self, document: Document | None = None, base_dir: Path | None = None, progress: Callable | None = None,
                 frames: int | None = None):
        self.frames = frames
        self.document = document or Document.new()
        if frames is not None:
            self.document = self.document.with_(settings=replace(self.document.settings, frames=frames))
        self.base_dir = Path(base_dir) if base_dir is not None else Path.cwd()
        self.progress = progress
        self.undo_stack: list[Document] = []
        self.redo_stack: list[Document] = []
        self.session_path: Path | None = None
        self._depth = 0

    # ---- one line -----------------------------------------------------------------------------
    def run_line(self, line: str) -> Outcome:
        """Parse and execute one line. Raises ParseError/CommandError; then nothing changed."""
        command, _comment = parse_with_comment(line)
        if command is None:
            if line.strip():
                self.document = self.document.with_line(line.rstrip("\n"))
            return Outcome()
        return self.execute(command, line.rstrip("\n"))

    def execute(self, command: c.Command, line: str) -> Outcome:
        if self.frames is not None and isinstance(command, c.Frames):
            command = replace(command, count=self.frames)  # the line keeps its text
        try:
            return self._execute(command, line)
        except (ParseError, CommandError):
            raise
        except OrigamiError as e:
            raise self._locate(command, line, e) from None

    def _locate(self, command: c.Command, line: str, e: OrigamiError) -> CommandError:
        """Put the caret under the word the error is about (a point, a number), else the command."""
        message = e.message
        col, width = 1, len(command.spans[0].text) if command.spans else 1
        if e.subject:
            where = span_of(command, e.subject, getattr(e, "occurrence", 1))
            if where is None:
                for span in command.spans:
                    if span.value == e.subject or span.text == e.subject:
                        where = (span.column, span.width)
                        break
            if where is not None:
                col, width = where
        if isinstance(e, FileExistsRefusal):
            message += " (add 'force' to replace it)"
        if isinstance(e, UnknownPointError) and e.subject:
            message = suggest_name(e.subject, self.document.points)
        if isinstance(e, SessionFileError):
            # The file's own place first (FILE:LINE:COL), the caret under the path typed here.
            message = str(e)
            path = next((s for s in command.spans if s.role == "path"), None)
            if path is not None:
                col, width = path.column, path.width
        return CommandError(message, column=col, width=width, cause=e)

    def _commit(self, new: Document) -> None:
        self.undo_stack.append(self.document)
        self.redo_stack.clear()
        self.document = new

    def _execute(self, cmd: c.Command, line: str) -> Outcome:
        doc = self.document
        if isinstance(cmd, MODEL_COMMANDS):
            new = apply(doc, cmd, line)
            self._commit(new)
            ref = resolve(new, None, None)
            grew = len(new.steps) > len(doc.steps)
            note = new.steps[-1].info.get("note", "") if grew else ""
            return Outcome(changed=True, show=ref if isinstance(cmd, FOLD_COMMANDS + (c.New,)) else None, command=cmd,
                           note=note)
        if isinstance(cmd, c.Undo):
            n = cmd.times
            if n > len(self.undo_stack):
                raise HistoryError("nothing to undo" if not self.undo_stack else f"only {_commands(len(self.undo_stack))} can be undone", subject=str(n))
            for _ in range(n):
                self.redo_stack.append(self.document)
                self.document = self.undo_stack.pop()
            return Outcome(changed=True, text=f"undid {n} command{'s' if n > 1 else ''}", show=resolve(self.document, None, None), command=cmd)
        if isinstance(cmd, c.Redo):
            n = cmd.times
            if n > len(self.redo_stack):
                raise HistoryError("nothing to redo" if not self.redo_stack else f"only {_commands(len(self.redo_stack))} can be redone", subject=str(n))
            for _ in range(n):
                self.undo_stack.append(self.document)
                self.document = self.redo_stack.pop()
            return Outcome(changed=True, text=f"redid {n} command{'s' if n > 1 else ''}", show=resolve(self.document, None, None), command=cmd)
        if isinstance(cmd, c.Show):
            try:
                ref = resolve(doc, cmd.step, cmd.frame)
            except StepNotFound as e:
                where = next((s.text for s in cmd.spans[1:]), None)  # the STEP[.FRAME] as typed
                raise StepNotFound(e.message, subject=where) from None
            return Outcome(show=ref, command=cmd)
        if isinstance(cmd, c.Play):
            if cmd.step is not None and not 1 <= cmd.step <= len(doc.steps):
                raise StepNotFound.step(cmd.step, len(doc.steps))
            return Outcome(play=cmd.step or 0, command=cmd)
        if isinstance(cmd, c.Steps):
            return Outcome(text=steps_text(doc), command=cmd)
        if isinstance(cmd, c.Check):
            return Outcome(text=check_text(check_report(doc)), command=cmd)
        if isinstance(cmd, c.Points):
            return Outcome(text=points_text(doc), command=cmd)
        if isinstance(cmd, c.Help):
            return Outcome(text=help_text(cmd.topic), command=cmd)
        if isinstance(cmd, c.Quit):
            return Outcome(quit=True, command=cmd)
        if isinstance(cmd, c.Export):
            from ..exporting import export

            path = self._path(cmd.path)
            try:
                written = export(doc, path, cmd.format, scale=cmd.scale, delay=cmd.delay, hold=cmd.hold, loop=cmd.loop,
                                 overwrite=cmd.force, progress=self.progress)
            except KeyboardInterrupt:
                # Single-file writers remove their temporary file; nothing sits under the name.
                raise ExportError(f"export interrupted: nothing was written to {cmd.path}", subject=cmd.path) from None
            return Outcome(text=_written_text(written), written=written, command=cmd)
        if isinstance(cmd, c.Creases):
            from ..display.crease_pattern import render_crease_pattern, sheet_crease_edges
            from ..display.export import write_png

            sheet = doc.sheet
            edges = sheet_crease_edges(sheet)
            if cmd.path is None:
                n = len(sheet.creases)

                def picture(spacing: float, sheet=sheet, edges=edges, bg=doc.settings.background):
                    # Terminal cells sample the picture sparsely: lines as wide as the spacing.
                    return render_crease_pattern(sheet.paper, sheet.size, edges, bg, width=max(1, int(np.ceil(spacing))))

                return Outcome(text=f"crease pattern: {n} crease edge{'s' if n != 1 else ''}", picture=picture, command=cmd)
            path = self._path(cmd.path)
            store = render_crease_pattern(sheet.paper, sheet.size, edges, doc.settings.background)
            write_png(store, path, cmd.scale or 1, overwrite=cmd.force)
            return Outcome(text=f"wrote {cmd.path}", written=[path], command=cmd)
        if isinstance(cmd, c.Save):
            path = self._path(cmd.path)
            own = self.session_path is not None and path.resolve() == self.session_path.resolve()
            save_session(doc, path, overwrite=cmd.force or own)
            self.session_path = path
            return Outcome(text=f"saved {len(doc.lines)} lines to {cmd.path}", written=[path], command=cmd)
        if isinstance(cmd, c.Load):
            path = self._path(cmd.path)
            if not path.is_file():
                raise ReadError(f"cannot read {cmd.path}: no such file", subject=cmd.path)
            new = self.load_file(path)
            self._commit(new)
            self.session_path = path
            return Outcome(changed=True, text=f"loaded {cmd.path}: {len(new.steps)} steps, {new.frame_count} frames",
                           show=resolve(new, None, None), command=cmd)
        raise CommandError(f"'{cmd.spans[0].text if cmd.spans else type(cmd).__name__}' cannot run here")

    def _path(self, text: str) -> Path:
        p = Path(os.path.expanduser(text))
        return p if p.is_absolute() else self.base_dir / p

    # ---- whole sessions -----------------------------------------------------------------------
    def load_file(self, path: Path, base_dir: Path | None = None) -> Document:
        """The document a session file builds, from a fresh sheet. Raises SessionFileError."""
        return self.load_text(_read(path), path, base_dir)

    def resume_file(self, path: Path, base_dir: Path | None = None) -> Document:
        """Continue a session file as if its lines had been typed here: its document becomes
        this interpreter's, and `undo` steps back through its commands one by one (as after
        typing them; `load` undoes as one command). Raises SessionFileError, changing nothing."""
        sub = self._replayed(_read(path), path, base_dir)
        self.document, self.undo_stack, self.redo_stack = sub.document, sub.undo_stack, []
        return self.document

    def load_text(self, data: str | bytes, path, base_dir: Path | None = None) -> Document:
        """Run a session's text in a fresh interpreter; the whole file applies or none of it.
        Paths inside are relative to `base_dir`, by default the session file's folder."""
        return self._replayed(data, path, base_dir).document

    def _replayed(self, data: str | bytes, path, base_dir: Path | None) -> "Interpreter":
        """The fresh interpreter that ran a session's text (see load_text)."""
        if self._depth >= MAX_LOAD_DEPTH:
            raise LimitError(f"sessions load each other more than {MAX_LOAD_DEPTH} deep")
        lines = parse_session(data, path)
        sub = Interpreter(base_dir=Path(path).parent if base_dir is None else base_dir, progress=self.progress, frames=self.frames)
        sub._depth = self._depth + 1
        for sl in lines:
            if sl.command is None:
                sub.document = sub.document.with_line(sl.text)
                continue
            if isinstance(sl.command, (c.Show, c.Play, c.Steps, c.Check, c.Points, c.Help, c.Export, c.Save, c.Creases)):
                # Views of the model, and writes: a session file is data and writes nothing when
                # it is replayed (exports are asked for at the prompt or with replay --out).
                sub.document = sub.document.with_line(sl.text)
                continue
            if isinstance(sl.command, c.Quit):
                break
            try:
                sub.execute(sl.command, sl.text)
            except (CommandError, ParseError) as e:
                raise SessionFileError(e.message, path=str(path), line=sl.number, column=e.column) from None
        return sub


def _read(path) -> bytes:
    try:
        return Path(path).read_bytes()
    except OSError as e:
        raise ReadError(f"cannot read {path}: {e.strerror or e}") from None


def _written_text(paths: list[Path]) -> str:
    if not paths:
        return "nothing written"
    if len(paths) == 1:
        return f"wrote {paths[0]}"
    return f"wrote {len(paths)} files: {paths[0].name} .. {paths[-1].name} in {paths[0].parent}"


def save_session(doc: Document, path: Path, overwrite: bool = False) -> Path:
    """Write the document's lines as a session file, atomically."""
    from ..atomic import atomic_write_text

    return atomic_write_text(path, "\n".join(doc.lines) + ("\n" if doc.lines else ""), overwrite=overwrite)
