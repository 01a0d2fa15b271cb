"""The Python API, for people who script instead of type: variables, loops, and the same
semantics as the REPL (every call runs through the same interpreter).

    from origami_repl import Origami

    o = Origami()
    o.run("point E mid A B", "point F mid D C")
    for k in range(3):
        o.run("parallel EF" if k % 2 == 0 else "diag B C flap")
    o.positions(step=1, frame=5)      # (3, n) vertex positions
    o.point("A")                      # where A is now, (3,)
    o.image(step=1, frame=5, scale=2)  # a PIL image read out of the frame store
    o.export("folds.gif")
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import os

from .errors import ArgumentError, CommandError, ParseError, ValueRefusal
from .language.interpreter import Interpreter
from .language.messages import format_error
from .language.reports import check_report
from .paper.points import lookup, position
from .timeline import positions_at, render_ref, resolve


def _path(value, what: str) -> Path:
    if isinstance(value, (str, os.PathLike)) and not isinstance(value, bytes) and str(value) != "":
        return Path(value)
    raise ArgumentError(f"{what} must be a path (a str or a pathlib.Path), not {type(value).__name__}")


def _flag(value, what: str) -> bool:
    if isinstance(value, bool):
        return value
    raise ArgumentError(f"{what} must be True or False, not {value!r}")


class Origami:
    """A model being folded. Each method raises OrigamiError (nothing changed) on bad input,
    an ArgumentError for an argument of the wrong kind."""

    def __init__(self, base_dir: str | Path | None = None):
        self._it = Interpreter(base_dir=None if base_dir is None else _path(base_dir, "base_dir"))

    @classmethod
    def from_session(cls, path: str | Path) -> "Origami":
        """The model a session file folds (paths in it are relative to its folder)."""
        path = _path(path, "the session's path")
        o = cls(base_dir=path.parent)
        o._it.document = o._it.load_file(path)
        return o

    def run(self, *lines: str) -> "Origami":
        """Run command lines as if typed, all of them or none: a bad line raises with the caret
        picture as its message, and the model is then as it was before the call."""
        for line in lines:
            if not isinstance(line, str):
                raise ArgumentError(f"run takes lines of text (str), not {type(line).__name__}")
        it = self._it
        before = (it.document, list(it.undo_stack), list(it.redo_stack), it.session_path)
        try:
            for line in lines:
                for part in line.splitlines() or [line]:
                    try:
                        it.run_line(part)
                    except (ParseError, CommandError) as e:
                        raise CommandError(format_error(part, e), cause=e) from None
        except BaseException:
            it.document, it.undo_stack[:], it.redo_stack[:], it.session_path = before[0], before[1], before[2], before[3]
            raise
        return self

    @property
    def document(self):
        return self._it.document

    @property
    def steps(self) -> int:
        return len(self._it.document.steps)

    @property
    def frame_count(self) -> int:
        return self._it.document.frame_count

    def positions(self, step: int | None = None, frame: int | None = None) -> np.ndarray:
        """(3, n) vertex positions of STEP.FRAME (1-based; None = the last)."""
        _, pos, _ = positions_at(self.document, self._ref(step, frame))
        return pos

    def point(self, name: str, step: int | None = None, frame: int | None = None) -> np.ndarray:
        """(3,) position of a named point in STEP.FRAME (default: the end of the last step)."""
        if not isinstance(name, str):
            raise ArgumentError(f"a point's name is text (str), not {type(name).__name__}")
        mesh, pos, _ = positions_at(self.document, self._ref(step, frame))
        return position(mesh, lookup(self.document.points, name), pos)

    def render(self, step: int | None = None, frame: int | None = None):
        """The frame store image (9 bit-planes) of STEP.FRAME."""
        return render_ref(self.document, self._ref(step, frame))

    def image(self, step: int | None = None, frame: int | None = None, scale: int = 1):
        """STEP.FRAME as a PIL RGB image, upscaled by an integer factor."""
        from .display.export import to_image

        try:
            return to_image(self.render(step, frame), scale)
        except ValueError as e:  # the scale's own check
            raise ValueRefusal(str(e)) from None

    def export(self, path: str | Path, fmt: str | None = None, **options) -> list[Path]:
        """Export the animation (png folder, gif, apng, fold, text); see `export` in the README."""
        from .exporting import export

        if "overwrite" in options:
            options["overwrite"] = _flag(options["overwrite"], "overwrite")
        return export(self.document, _path(path, "the export's path"), fmt, **options)

    def check(self) -> dict:
        """The check report: steps, frames, max_edge_rel_err, interp, per_step."""
        return check_report(self.document)

    def save(self, path: str | Path, overwrite: bool = False) -> Path:
        """Write the session file (the command lines so far)."""
        from .language.interpreter import save_session

        return save_session(self.document, _path(path, "the session's path"), overwrite=_flag(overwrite, "overwrite"))

    def _ref(self, step, frame):
        for value, what in ((step, "step"), (frame, "frame")):
            if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
                raise ArgumentError(f"{what} must be a whole number or None, not {value!r}")
        return resolve(self.document, step, frame)  # StepNotFound names the missing step
