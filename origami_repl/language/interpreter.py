"""The one execute path shared by the REPL, replay and check: a line in, a new document out.

The interpreter holds the document, the undo and redo stacks and where relative paths start.
Every line either applies whole or raises a CommandError (or ParseError) carrying the column of
the word to blame, and the document is then exactly what it was. Nothing here prints: results
come back as an Outcome for the shell to show.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path
from typing import Callable


from ..document import Document
from ..errors import (CommandError, FileExistsRefusal, LimitError, OrigamiError, ParseError, SessionFileError,
                      UnknownPointError)
from . import commands as c
from .messages import suggest_name
from .outcome import Outcome
from .parser import parse_with_comment, span_of
from .registry import spec_of
from .session_text import parse_session, read_session_file
from ..timeline import resolve

MAX_LOAD_DEPTH = 8  # a session loading a session loading ... ends here, not in a loop
# Commands one replay runs at most, those of every session it loads included: as many as one
# session can hold lines, so any single session replays, while a file of 20,000 `load crane.ori`
# lines (a million folds) or sessions loading each other ten times over stop at once.
MAX_REPLAY_COMMANDS = 20000


class _Budget:
    """The commands left to one replay, shared by every session it loads."""

    def __init__(self, total: int = MAX_REPLAY_COMMANDS):
        self.left = total

    def spend(self) -> None:
        if self.left <= 0:
            raise LimitError(f"a replay runs at most {MAX_REPLAY_COMMANDS:,} commands, those of the sessions "
                             "it loads included")
        self.left -= 1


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
        self._budget: _Budget | None = None  # set while a session replays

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

    def commit(self, new: Document) -> None:
        """Make `new` the document, the old one the last undo."""
        self.undo_stack.append(self.document)
        self.redo_stack.clear()
        self.document = new

    def _execute(self, cmd: c.Command, line: str) -> Outcome:
        spec = spec_of(cmd)
        if spec.effect is None:
            return spec.action(self, cmd, line)
        doc = self.document
        new = spec.effect(doc, cmd, line)
        self.commit(new)
        grew = len(new.steps) > len(doc.steps)
        note = new.steps[-1].info.get("note", "") if grew else ""
        text = spec.says(new, cmd) if spec.says is not None else ""
        return Outcome(changed=True, show=resolve(new, None, None) if spec.shows else None, command=cmd, note=note,
                       text=text)

    def path(self, text: str) -> Path:
        """A path as typed, from this interpreter's folder (~ expanded)."""
        p = Path(os.path.expanduser(text))
        return p if p.is_absolute() else self.base_dir / p

    # ---- whole sessions -----------------------------------------------------------------------
    def load_file(self, path: Path, base_dir: Path | None = None) -> Document:
        """The document a session file builds, from a fresh sheet. Raises SessionFileError."""
        return self.load_text(read_session_file(path), path, base_dir)

    def resume_file(self, path: Path, base_dir: Path | None = None) -> Document:
        """Continue a session file as if its lines had been typed here: its document becomes
        this interpreter's, and `undo` steps back through its commands one by one (as after
        typing them; `load` undoes as one command). Raises SessionFileError, changing nothing."""
        sub = self._replayed(read_session_file(path), path, base_dir)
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
        sub._budget = self._budget or _Budget()
        for sl in lines:
            replayed = spec_of(sl.command).replayed if sl.command is not None else "skip"
            if replayed == "skip":
                # Comments, views of the model and writes: a session file is data and writes
                # nothing when it is replayed (exports are asked for at the prompt or with
                # replay --out); the line is kept as written.
                sub.document = sub.document.with_line(sl.text)
                continue
            if replayed == "stop":
                break
            try:
                sub._budget.spend()
                sub.execute(sl.command, sl.text)
            except (CommandError, ParseError, LimitError) as e:
                raise SessionFileError(e.message, path=str(path), line=sl.number, column=getattr(e, "column", 1),
                                       text=sl.text) from None
        return sub


def save_session(doc: Document, path: Path, overwrite: bool = False) -> Path:
    """Write the document's lines as a session file, atomically."""
    from ..atomic import atomic_write_text

    return atomic_write_text(path, "\n".join(doc.lines) + ("\n" if doc.lines else ""), overwrite=overwrite)
