"""The compiled kernels made ready in the background while the REPL waits for the first line.

In a fresh installation the first fold drawn compiles the numba kernels before its picture
shows (about 18 s on two cores), and even with them cached the first fold loads numba and the
kernels (about half a second). At the interactive prompt that wait falls on the first command,
after the user has typed it. `start` instead folds and draws a model in a thread as the prompt
appears (the default session: creases and a collapse), the way typed folds are, so the
compiling or loading happens while the user reads the welcome and types. A command that
comes sooner either waits for the kernel being compiled (numba compiles one at a time) or,
where the warm-up has claimed a kernel it has not finished, runs the numpy code that kernel
repeats: the same pictures bit for bit, only slower that once.

The model is the bundled default session, in a document of its own: nothing the user sees or
undoes is touched. Whatever goes wrong here is ignored, since the foreground runs the same
code and reports its errors where they belong.

numba compiles one kernel at a time in a process, so `replay` and `show` on a fresh
installation hand the drawing kernels to a second process (`draw_elsewhere`, about half the
compiling) while they fold the session themselves, and wait for it before the first frame;
the frames then load the kernels it cached.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path


def _fold_and_draw() -> None:
    """Fold the session `replay` shows when none is named (the preliminary base: creases, then
    a collapse, so the solver's and the layer order's kernels too) and draw two of its frames."""
    from ..display.preview import preview_text
    from ..timeline import FrameRef, render_ref
    from .session_files import default_session, load_session

    with default_session() as path:
        doc = load_session(path)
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


def draw_flat_sheet() -> None:
    """Draw the fresh sheet once with outlines: every drawing kernel compiled (and cached), no
    fold kernel (the sheet is not folded)."""
    from ..document import Document
    from ..display.render import render
    from ..timeline import palette_of, scene_for, view_of

    doc = Document.new()
    render(scene_for(doc.sheet), doc.sheet.positions, view_of(doc), palette_of(doc))


def draw_elsewhere() -> subprocess.Popen | None:
    """`draw_flat_sheet` in a process of its own (its output discarded), or None if it cannot
    start; `finish` waits for it."""
    # This very package, not whatever `origami_repl` the working folder holds (a checkout
    # beside an installed copy: the kernels would be cached in the other one)
    root = str(Path(__file__).resolve().parents[2])
    code = (f"import sys; sys.path.insert(0, {root!r}); "
            "from origami_repl.shell.warm_up import draw_flat_sheet; draw_flat_sheet()")
    try:
        return subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:
        return None


def stop(process: subprocess.Popen | None) -> None:
    """End `draw_elsewhere`'s process when nothing will be drawn (the session was refused)."""
    if process is not None and process.poll() is None:
        process.kill()
        process.wait()


def finish(process: subprocess.Popen | None, timeout: float = 300.0) -> None:
    """Wait for `draw_elsewhere`'s process; whatever it did, the caller draws on (compiling
    for itself whatever the other process did not cache)."""
    if process is None:
        return
    try:
        process.wait(timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
