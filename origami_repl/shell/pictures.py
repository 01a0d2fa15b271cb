"""Frames drawn in the terminal: a preview with its caption, and `play`, which animates in place.

The frame store image is turned into text by display.preview; this module only decides how big
(the terminal's size minus the lines the prompt, the toolbar and the caption need), labels it,
and for `play` redraws each frame over the last one (cursor up, ~12 frames a second) until the
animation ends or Ctrl-C stops it.
"""

from __future__ import annotations

import time
from typing import Callable, Iterable, TextIO

from ..display.preview import RESET, preview_text
from ..document import Document
from ..timeline import FrameRef, frame_refs, iter_frames, render_ref

# Rows prompt_toolkit keeps free under the prompt for the completion menu (the REPL sets its
# reserve_space_for_menu to this), so a picture is drawn small enough not to scroll away.
MENU_ROWS = 6
# Lines under a picture that must stay visible: its caption, the prompt, the menu, the toolbar.
RESERVED_ROWS = 3 + MENU_ROWS
FPS = 12
HIDE_CURSOR, SHOW_CURSOR = "\x1b[?25l", "\x1b[?25h"


def caption(doc: Document, ref: FrameRef) -> str:
    """'step 2 frame 5/9', or what frame 1 is before any step."""
    if ref.step < 0:
        return "the flat sheet (no steps yet)"
    step = doc.steps[ref.step]
    return f"step {ref.step + 1} frame {ref.j}/{step.frames}: {step.text}"


def fits(size: tuple[int, int], reserved: int = RESERVED_ROWS) -> bool:
    """Whether a terminal of (columns, rows) has room for at least one row of picture."""
    columns, rows = size
    return columns >= 2 and rows - reserved >= 1


def picture_text(doc: Document, store, size: tuple[int, int], mode: str, reserved: int = RESERVED_ROWS) -> str:
    """The frame as text for a terminal of size (columns, rows), leaving `reserved` rows free."""
    columns, rows = size
    return preview_text(store, columns, max(1, rows - reserved), mode, background=doc.settings.background)


def draw(doc: Document, ref: FrameRef, size: tuple[int, int], mode: str, reserved: int = RESERVED_ROWS) -> str:
    """One frame with its caption, ready to print."""
    return picture_text(doc, render_ref(doc, ref), size, mode, reserved) + caption(doc, ref) + "\n"


def _frames(doc: Document, step: int) -> Iterable[tuple[FrameRef, object]]:
    """(where, frame store) of every frame played: one step (1-based), or all for 0."""
    if step:
        i = step - 1
        for j in range(1, doc.steps[i].frames + 1):
            ref = FrameRef(i, j)
            yield ref, render_ref(doc, ref)
        return
    # iter_frames evaluates each step's frames in one go; frame_refs lists them in that order.
    yield from zip(frame_refs(doc), iter_frames(doc))


def play(doc: Document, step: int, out: TextIO, size: tuple[int, int], mode: str, *, fps: float = FPS,
         clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep) -> str:
    """Animate `step` (0: all) on `out`, each frame over the previous one. Returns how it ended:
    'played N frames' or 'stopped at ...' after Ctrl-C (which it swallows)."""
    height = 0
    shown = 0
    last: FrameRef | None = None
    start = clock()
    out.write(HIDE_CURSOR)
    try:
        for shown, (ref, store) in enumerate(_frames(doc, step), start=1):
            block = picture_text(doc, store, size, mode) + caption(doc, ref) + "\n"
            # Up to the top of the previous frame, then the new one, as one write: Ctrl-C lands
            # between whole frames, so the cursor is always just below a complete picture.
            up = f"\x1b[{height}A\r" if height else ""
            last = ref
            out.write(up + block)
            out.flush()
            height = block.count("\n")
            wait = start + shown / fps - clock()
            if wait > 0:
                sleep(wait)
    except KeyboardInterrupt:
        where = caption(doc, last) if last is not None else "the start"
        return f"stopped at {where}"
    finally:
        out.write(RESET + SHOW_CURSOR)
        out.flush()
    return f"played {shown} frame{'' if shown == 1 else 's'}"
