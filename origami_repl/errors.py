"""Typed errors that carry the user's words.

The core (paper, display, language) raises these; only the REPL and the command line turn them
into text for a person. `subject` names what the error is about (a point name, an option word,
a number as typed) so the interpreter can put a caret under it in the typed line; `occurrence`
says which time it was typed, when a line names it more than once (`rabbit A B A`).
"""

from __future__ import annotations


class OrigamiError(Exception):
    """Base of every error a user can cause. `message` is already in the user's words."""

    def __init__(self, message: str, *, subject: str | None = None, occurrence: int = 1):
        super().__init__(message)
        self.message = message
        self.subject = subject
        self.occurrence = occurrence

    def __str__(self) -> str:
        return self.message


class UnknownPointError(OrigamiError):
    """A point name that is not defined."""


class FoldError(OrigamiError):
    """A fold the paper cannot make: a crease missing the paper, a tear, a point onto itself."""


class SolveError(OrigamiError):
    """A compound fold whose solved points have no position that keeps the paper unstretched."""


class ParseError(OrigamiError):
    """A line that is not a command. `column` is 1-based, `width` the length of the bad token."""

    def __init__(self, message: str, *, column: int, width: int = 1, subject: str | None = None):
        super().__init__(message, subject=subject)
        self.column = column
        self.width = max(1, width)


class UnknownCommandError(ParseError):
    """A line whose first word is no command. `close` is the command it is probably a typo of
    (None when none is near): a file whose first line is such a line is likely no session."""

    def __init__(self, message: str, *, column: int, width: int = 1, subject: str | None = None,
                 close: str | None = None):
        super().__init__(message, column=column, width=width, subject=subject)
        self.close = close


class SessionFileError(OrigamiError):
    """An error at a line of a session file: FILE:LINE:COL: message."""

    def __init__(self, message: str, *, path: str, line: int, column: int, text: str | None = None):
        super().__init__(message)
        self.path = path
        self.line = line
        self.column = column
        self.text = text  # the line as written, for a picture with a caret; None: not to be shown

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}: {self.message}"


class FileExistsRefusal(OrigamiError):
    """A write refused because the file is there already; each boundary says how to force it."""


class LimitError(OrigamiError):
    """A documented limit (frames per step, faces, steps, export size) was passed."""


class CommandError(OrigamiError):
    """A command that parsed but cannot be carried out, located in its line for a caret."""

    def __init__(self, message: str, *, column: int = 1, width: int = 1, cause: OrigamiError | None = None):
        super().__init__(message, subject=getattr(cause, "subject", None))
        self.column = column
        self.width = max(1, width)
        self.cause = cause


class ExportError(OrigamiError):
    """An export that cannot be written as asked (format, path)."""


def _there_are(count: int) -> str:
    return "there are no steps yet" if count == 0 else ("there is 1 step" if count == 1 else f"there are {count} steps")


class StepNotFound(OrigamiError):
    """A step or frame number that the session does not have (`show 9`, `unfold 4`, `play 7`).
    Its messages are written here once, for every command and the API that name a step."""

    @classmethod
    def step(cls, step: int, count: int, *, subject: str | None = None) -> "StepNotFound":
        return cls(f"step {step} does not exist; {_there_are(count)}", subject=subject or str(step))

    @classmethod
    def frame(cls, step: int, frames: int, frame: int, *, subject: str | None = None) -> "StepNotFound":
        return cls(f"step {step} has frames 1..{frames}; there is no frame {frame}", subject=subject)

    @classmethod
    def only_the_sheet(cls, *, subject: str | None = None) -> "StepNotFound":
        return cls("there are no steps yet; only the flat sheet can be shown", subject=subject)


class HistoryError(OrigamiError):
    """`undo` or `redo` asked for more commands than there are to take back or bring back."""


class NameTakenError(OrigamiError):
    """A new point given a name that is already in use."""


class ReadError(OrigamiError):
    """A file that cannot be read: missing, a folder, unreadable, too big to be a session."""


class WriteError(OrigamiError):
    """A file that cannot be written: its folder is missing or read-only, the disk is full."""


class ValueRefusal(OrigamiError):
    """A setting's value out of its range or not of its kind (a colour, a scale, a mode)."""


class ArgumentError(OrigamiError):
    """An argument of the Python API of the wrong kind (a number where a line of text goes)."""
