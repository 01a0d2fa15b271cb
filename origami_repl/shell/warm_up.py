"""The compiled kernels made ready in the background while the REPL waits for the first line.

In a fresh installation the first fold drawn compiles the numba kernels before its picture
shows (about 20 s on two cores), and even with them cached the first fold loads numba and the
kernels (about half a second). At the interactive prompt that wait falls on the first command,
after the user has typed it. `start` instead folds and draws a small model in a thread as the
prompt appears, the way a typed fold is folded and drawn, so the compiling or loading happens
while the user reads the welcome and types; a command that comes sooner waits only for what is
left (numba compiles one kernel at a time, the foreground takes it over from there).

The model is the REPL's own fresh sheet, in an interpreter of its own: nothing the user sees
or undoes is touched. Whatever goes wrong here is ignored, since the foreground runs the same
code and reports its errors where they belong.
"""

from __future__ import annotations

import os
import threading

# A fold unfolded again (a crease), then a fold across it: the rotation kernels, the layer
# order and the fold angles, then the frame kernels drawing faces with a crease line on them
# (the compound folds' solver compiles on its first use).
LINES = ("diag A C unfold", "diag B D")


def _fold_and_draw() -> None:
    from ..display.preview import preview_text
    from ..language.interpreter import Interpreter
    from ..timeline import FrameRef, render_ref

    interp = Interpreter()
    for line in LINES:
        interp.run_line(line)
    doc = interp.document
    last = len(doc.steps) - 1
    for j in (2, doc.steps[last].frames):  # an in-between frame (tilted faces) and the flat end
        preview_text(render_ref(doc, FrameRef(last, j)), 80, 24, "truecolor")


def _quietly() -> None:
    try:
        _fold_and_draw()
    except Exception:  # the foreground runs the same code and reports its errors itself
        pass


def start() -> threading.Thread | None:
    """Begin the warm-up in a daemon thread (quitting never waits for it); None when there is
    nothing to compile (ORIGAMI_NO_JIT set)."""
    if os.environ.get("ORIGAMI_NO_JIT", "") not in ("", "0"):
        return None
    thread = threading.Thread(target=_quietly, name="origami-warm-up", daemon=True)
    thread.start()
    return thread
