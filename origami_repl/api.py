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

from .errors import CommandError, ParseError, ValueRefusal
from .language.interpreter import Interpreter
from .language.messages import format_error
from .language.reports import check_report
from .paper.points import lookup, position
from .timeline import positions_at, render_ref, resolve


class Origami:
    """A model being folded. Each method raises OrigamiError (nothing changed) on bad input."""

    def __init__(self, base_dir: str | Path | None = None):
        self._it = Interpreter(base_dir=Path(base_dir) if base_dir else None)

    @classmethod
    def from_session(cls, path: str | Path) -> "Origami":
        """The model a session file folds (paths in it are relative to its folder)."""
        o = cls(base_dir=Path(path).parent)
        o._it.document = o._it.load_file(Path(path))
        return o

    def run(self, *lines: str) -> "Origami":
        """Run command lines as if typed; a bad line raises with the caret picture as message."""
        for line in lines:
            for part in line.splitlines() or [line]:
                try:
                    self._it.run_line(part)
                except (ParseError, CommandError) as e:
                    raise CommandError(format_error(part, e), cause=e) from None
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

        return export(self.document, Path(path), fmt, **options)

    def check(self) -> dict:
        """The check report: steps, frames, max_edge_rel_err, interp, per_step."""
        return check_report(self.document)

    def save(self, path: str | Path, overwrite: bool = False) -> Path:
        """Write the session file (the command lines so far)."""
        from .language.interpreter import save_session

        return save_session(self.document, Path(path), overwrite=overwrite)

    def _ref(self, step, frame):
        return resolve(self.document, step, frame)  # StepNotFound names the missing step
