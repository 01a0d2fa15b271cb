"""One typed line, start to finish, inside one error boundary: run it, autosave, show the result.

This is the REPL without the prompt: it takes a line of text and writes to a text stream, so
the prompt_toolkit loop, the plain stdin loop and the tests all share it. A person's mistake
(ParseError, CommandError, any OrigamiError) becomes the line, a caret and the message, in red;
anything else is a bug: one red line, the traceback appended to the log, and the document as it
was. Either way the REPL goes on.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, ContextManager, TextIO

from ..errors import OrigamiError, SessionFileError
from ..language import Show, format_error
from ..language.interpreter import Interpreter, Outcome
from .autosave import Autosave
from .boundary import internal_text, log_traceback
from ..display.preview import sample_spacing
from . import pictures

RED, RESET = "\x1b[31m", "\x1b[0m"


@dataclass(frozen=True)
class _Located:
    """An error message placed at a column of the typed line, for format_error's caret."""

    message: str
    column: int
    width: int = 1

    def __str__(self) -> str:
        return self.message


def error_text(line: str, error: OrigamiError) -> str:
    """The line, a caret under the word to blame and the message (just the message when the
    error is about no particular word)."""
    cause = getattr(error, "cause", None)
    if isinstance(cause, SessionFileError) and hasattr(error, "column"):
        # `load bad.ori`: the file's own FILE:LINE:COL is what the person needs to see.
        error = _Located(str(cause), error.column, getattr(error, "width", 1))
    if getattr(error, "column", None) is None:
        return str(error)
    return format_error(line, error)


class Shell:
    """Runs lines against `interp` and prints to `out`.

    size() gives the terminal's (columns, rows); mode is the preview's colour mode ('plain'
    also means no red); quiet() is entered while `play` runs (the REPL turns echo off there).
    """

    def __init__(self, interp: Interpreter, out: TextIO, *, autosave: Autosave, log: Path,
                 size: Callable[[], tuple[int, int]], mode: str, fps: float = pictures.FPS,
                 quiet: Callable[[], ContextManager] = contextlib.nullcontext):
        self.interp = interp
        self.out = out
        self.autosave = autosave
        self.log = log
        self.size = size
        self.mode = mode
        self.fps = fps
        self.quiet = quiet
        self.failures = 0  # lines refused, for a script's exit status

    # ---- output -------------------------------------------------------------------------------
    def say(self, text: str) -> None:
        self.out.write(text if text.endswith("\n") else text + "\n")
        self.out.flush()

    def warn(self, text: str) -> None:
        if self.mode == "plain":  # NO_COLOR or a dumb terminal: no escapes at all
            self.say(text)
        else:
            self.say("\n".join(f"{RED}{t}{RESET}" for t in text.split("\n")))

    def progress(self, done: int, total: int) -> None:
        """Export progress on one line that is redrawn, then erased; only on a terminal, where
        a redrawn line is a line and not a pile of carriage returns in a log."""
        if not getattr(self.out, "isatty", lambda: False)():
            return
        text = f"writing frame {done}/{total}"
        self.out.write("\r" + (text if done < total else " " * len(text) + "\r"))
        self.out.flush()

    # ---- one line -----------------------------------------------------------------------------
    def handle(self, line: str) -> bool:
        """Run one line; False when the person asked to leave."""
        if not line.strip():
            return True
        interp = self.interp
        before = (interp.document, list(interp.undo_stack), list(interp.redo_stack), interp.session_path)
        outcome = self._run(line, before)
        if outcome is None:
            self.failures += 1
            return True
        self._save()
        try:
            self.show(outcome)
        except KeyboardInterrupt:
            self.say("" if self.mode == "plain" else RESET)
            if outcome.changed:
                # Ctrl-C before the new state was shown (the first fold of a new REPL waits for
                # the drawing kernels): the line is cancelled as a whole, not kept unseen.
                self._restore(before)
                self._save()
                self.warn("interrupted; nothing changed")
            # else a slow picture (`show`, `play`) cut short: the command itself stands
        except Exception as e:  # drawing failed, the command stands: say so, keep going
            self._internal(line, e)
        return not outcome.quit

    def _run(self, line: str, before) -> Outcome | None:
        interp = self.interp
        try:
            return interp.run_line(line)
        except OrigamiError as e:  # ParseError and CommandError are OrigamiErrors
            self._restore(before)  # a no-op when the interpreter kept its promise
            self.warn(error_text(line, e))
        except KeyboardInterrupt:
            self._restore(before)
            self.warn("interrupted; nothing changed")
        except Exception as e:
            self._restore(before)
            self._internal(line, e)
        return None

    def _restore(self, before) -> None:
        # The interpreter promises all-or-nothing for errors it knows; for a bug or Ctrl-C in
        # the middle of a command the shell puts back what it saw before the line.
        i = self.interp
        i.document, i.undo_stack[:], i.redo_stack[:], i.session_path = before[0], before[1], before[2], before[3]

    def _internal(self, line: str, error: Exception) -> None:
        self.warn(internal_text(error, log_traceback(error, f"line: {line!r}", self.log)))

    def _save(self) -> None:
        try:
            self.autosave.write(self.interp.document.lines)
        except (OSError, OrigamiError) as e:  # a full disk must not end the session
            self.warn(f"autosave failed: {e}; `save FILE` keeps your work")

    # ---- results ------------------------------------------------------------------------------
    def show(self, outcome: Outcome) -> None:
        doc = self.interp.document
        if outcome.text:
            self.say(outcome.text)
        if outcome.show is not None and (isinstance(outcome.command, Show) or doc.settings.preview):
            self.picture(outcome.show)
        if outcome.picture is not None:  # a picture that is not a frame: the crease pattern
            size = self.size()
            if pictures.fits(size):
                rows = max(1, size[1] - pictures.RESERVED_ROWS)
                store = outcome.picture(sample_spacing(size[0], rows, self.mode))
                self.out.write(pictures.picture_text(doc, store, size, self.mode, pictures.RESERVED_ROWS))
                self.out.flush()
        if outcome.note:
            self.say(outcome.note)
        if outcome.play is not None:
            if not pictures.fits(self.size()):
                self.say("(the terminal is too small to play the animation)")
                return
            with self.quiet():
                ended = pictures.play(doc, outcome.play, self.out, self.size(), self.mode, fps=self.fps)
            self.say(ended)

    def picture(self, ref) -> None:
        size = self.size()
        if not pictures.fits(size):
            self.say(f"(the terminal is too small for a picture: {size[0]} x {size[1]})")
            return
        self.out.write(pictures.draw(self.interp.document, ref, size, self.mode))
        self.out.flush()
