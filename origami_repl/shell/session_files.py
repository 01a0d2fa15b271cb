"""Session files for the command line: the embedded default session, replay with overrides,
and refusals shown the way compilers show them (FILE:LINE:COL: message, the line, a caret).

Replay goes through Interpreter.load_text, the same path as `load` at the prompt, so a replayed
session makes exactly the frames typing it would. `--frames N` must change every step, and a
step's frame count is fixed when the step is made, so the override is written into the text:
`frames N` before the first line and in place of each of the session's own `frames` lines
(one line for one line, so every other line keeps its number and its columns).
"""

from __future__ import annotations

import contextlib
import importlib.resources
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Iterator

from ..document import Document
from ..errors import ReadError, SessionFileError
from ..language import format_error
from ..language.interpreter import Interpreter
from ..language.session_text import read_session_file
from ..language.tokens import lex

DEFAULT_SESSION = "preliminary_base.ori"


@contextlib.contextmanager
def default_session() -> Iterator[Path]:
    """A file path to the session `replay` uses when none is named (package data
    origami_repl.sessions)."""
    try:
        root = importlib.resources.files("origami_repl.sessions")
    except ModuleNotFoundError:
        # Run from a checkout (python -m pytest in the repository), the source package shadows
        # the installed one and has no sessions subpackage: the top-level folder is the same data.
        root = Path(__file__).resolve().parents[2] / "sessions"
    resource = root / DEFAULT_SESSION
    if not resource.is_file():
        raise ReadError(f"the default session {DEFAULT_SESSION} is not installed; name a session file")
    with importlib.resources.as_file(resource) as path:
        yield path


def load_session(path: Path, name: str | None = None, *, frames: int | None = None,
                 view: float | None = None, fit: bool | str | None = None,
                 rotate: float | None = None, turn: float | None = None) -> Document:
    """The document a session file builds; `name` is how errors name the file (default: path).
    frames/view/rotate/turn/fit override the session's own settings (fit as the `fit` command sets it:
    True, False or "follow"). Raises SessionFileError or OrigamiError."""
    name = str(path) if name is None else name
    data = read_session_file(path, name)
    # An override reaches every step, also those of sessions this one loads.
    doc = Interpreter(base_dir=Path(path).parent, frames=frames).load_text(data, name)
    if view is not None:
        doc = doc.with_(settings=replace(doc.settings, view=float(view)))
    if rotate is not None:
        doc = doc.with_(settings=replace(doc.settings, rotate=float(rotate)))
    if turn is not None:
        doc = doc.with_(settings=replace(doc.settings, turn=float(turn)))
    if fit is not None:
        doc = doc.with_(settings=replace(doc.settings, fit=fit))
    return doc


@dataclass(frozen=True)
class _At:
    message: str
    column: int
    width: int

    def __str__(self) -> str:
        return self.message


def refusal_text(error: SessionFileError, path: Path | None = None) -> str:
    """'FILE:LINE:COL: message', then the line and a caret under the word, when the error
    carries its line (it does not for a file that is no session: nothing of it is shown)."""
    head = str(error)
    if error.text is None:
        return head
    text = error.text
    width = 1
    for tok in lex(text, lenient=True).tokens:
        if tok.column == error.column:
            width = tok.width
            break
    picture = format_error(text, _At(error.message, error.column, width)).split("\n")[:2]
    return "\n".join([head, *picture])
