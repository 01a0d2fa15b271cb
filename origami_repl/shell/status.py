"""The REPL's bottom toolbar as plain text: where the model is, and what to type next.

Left: steps, frames, view angle (and the rotate and turn angles, when not 0), in-betweening
mode and the isometry error of the last step (its frames' largest relative change of a distance
within a face, paper section 4.1): the number that tells at a glance whether the last fold stretched the paper. Right: the usage of
the command being typed, or how to get help and leave.
"""

from __future__ import annotations

from ..document import Document
from ..language import COMMANDS, expected_at
from ..paper.isometry import report

HINT = "help · Ctrl-D quits"


class Status:
    """Toolbar text for a document. The isometry error needs every frame of the last step, so it
    is computed once per document (documents are immutable, so identity is a safe cache key)."""

    def __init__(self):
        self._doc: Document | None = None
        self._error: float | None = None

    def isometry_error(self, doc: Document) -> float | None:
        """Largest relative face-distance error over the last step's frames; None before a step."""
        if doc is not self._doc:
            self._doc = doc
            self._error = None
            if doc.steps:
                step = doc.steps[-1]
                self._error = report(step.start, step.all_frames(doc.settings.interp)).max_rel_err
        return self._error

    def left(self, doc: Document) -> str:
        s = doc.settings
        steps = len(doc.steps)
        err = self.isometry_error(doc)
        iso = "-" if err is None else f"{err:.1e}"
        return (f"{steps} step{'' if steps == 1 else 's'} · {doc.frame_count} frame{'' if doc.frame_count == 1 else 's'}"
                f" · view {s.view:g}°{_turns(s)} · {s.interp} · isometry {iso}")


def _turns(s) -> str:
    """The view's turns beside its tilt, where they are not 0."""
    out = f" rotate {s.rotate:g}°" if s.rotate else ""
    return out + (f" turn {s.turn:g}°" if s.turn else "")


def hint_for(text_before_cursor: str) -> str:
    """The usage of the command being typed (all its forms), else the general hint."""
    e = expected_at(text_before_cursor)
    spec = COMMANDS.get(e.command) if e.command else None
    if spec is None:
        return HINT
    return " | ".join(spec.usages)


def toolbar_text(status: Status, doc: Document, text_before_cursor: str, width: int) -> str:
    """One line of at most `width` characters: status on the left, hint on the right."""
    left = f" {status.left(doc)}"
    right = f"{hint_for(text_before_cursor)} "
    gap = width - len(left) - len(right)
    if gap >= 2:
        return left + " " * gap + right
    if len(left) + 3 <= width:
        return left  # the status matters more than the hint when both do not fit
    return left[: max(0, width - 1)] + "…"
