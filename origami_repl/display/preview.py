"""A frame store shown as terminal text, in 24-bit colour, 256 colours, or plain characters.

Terminal cells are about twice as tall as wide. The colour modes draw two pixels per cell with
the upper half block '▀' (foreground = upper pixel, background = lower pixel), so N columns by
N / 2 rows show N x N square pixels. Plain mode draws one character per pixel and samples twice
as many columns as rows for the same reason. Sampling is nearest-neighbour at cell centres, and
everything is read out of the FrameStore (its 24-bit image), never from the scene.
"""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from origami_repl.display.framestore import LEVEL_TO_BYTE, SIZE, FrameStore
from origami_repl.display.palette import Palette

MODES = ("truecolor", "256", "plain")
RAMP = ".:-=+*#@"  # plain mode: brightness max(R, G, B) level 0..7, darkest first
UPPER_HALF = "\u2580"
RESET = "\x1b[0m"

# Level L -> xterm colour-cube step round(L * 5 / 7), exact as (10 L + 7) // 14 (never a tie).
_CUBE_STEP = (10 * np.arange(8) + 7) // 14


def detect_colour_mode(environ: Mapping[str, str] | None = None) -> str:
    """The richest mode the environment promises: "truecolor", "256" or "plain".

    A user's NO_COLOR (non-empty, see no-color.org) and a dumb or missing TERM are checked
    first: they describe what must not be sent, while COLORTERM only says what could be.
    """
    env = os.environ if environ is None else environ
    term = env.get("TERM", "")
    if env.get("NO_COLOR", "") != "" or term in ("", "dumb"):
        return "plain"
    if env.get("COLORTERM", "").lower() in ("truecolor", "24bit"):
        return "truecolor"
    return "256"


def _sample(count: int) -> np.ndarray:
    """Pixel indices 0..255 at the centres of `count` equal cells across the screen."""
    return ((np.arange(count) + 0.5) * SIZE / count).astype(np.int64)


def _join(cells: np.ndarray) -> str:
    """(rows, columns) array of str -> text, each row reset and ended."""
    return "".join("".join(row) + RESET + "\n" for row in cells.tolist())


def _half_block_text(levels: np.ndarray, mode: str) -> str:
    """levels (2 r, c, 3), top row first -> r lines of half blocks with colour escapes."""
    levels = levels.astype(np.int64)  # 9-bit codes do not fit the store's uint8 levels
    upper, lower = levels[0::2], levels[1::2]
    # One key per (upper colour, lower colour) pair; escapes are made once per distinct pair.
    code_u = upper[..., 0] * 64 + upper[..., 1] * 8 + upper[..., 2]
    code_l = lower[..., 0] * 64 + lower[..., 1] * 8 + lower[..., 2]
    key = code_u * 512 + code_l
    pairs, inverse = np.unique(key, return_inverse=True)
    escapes = np.array([_escape(int(k) // 512, int(k) % 512, mode) + UPPER_HALF for k in pairs],
                       dtype=object)
    cells = escapes[inverse.reshape(key.shape)]
    # A cell with the same colours as the one to its left needs no escape of its own.
    repeat = np.zeros(key.shape, dtype=bool)
    repeat[:, 1:] = key[:, 1:] == key[:, :-1]
    cells[repeat] = UPPER_HALF
    return _join(cells)


def _escape(upper: int, lower: int, mode: str) -> str:
    """SGR escape setting foreground to colour code `upper`, background to `lower` (9-bit)."""
    fg = ((upper >> 6) & 7, (upper >> 3) & 7, upper & 7)
    bg = ((lower >> 6) & 7, (lower >> 3) & 7, lower & 7)
    if mode == "truecolor":
        f = ";".join(str(int(LEVEL_TO_BYTE[v])) for v in fg)
        b = ";".join(str(int(LEVEL_TO_BYTE[v])) for v in bg)
        return f"\x1b[38;2;{f};48;2;{b}m"
    f_index = 16 + 36 * _CUBE_STEP[fg[0]] + 6 * _CUBE_STEP[fg[1]] + _CUBE_STEP[fg[2]]
    b_index = 16 + 36 * _CUBE_STEP[bg[0]] + 6 * _CUBE_STEP[bg[1]] + _CUBE_STEP[bg[2]]
    return f"\x1b[38;5;{f_index};48;5;{b_index}m"


def _plain_text(levels: np.ndarray, background: tuple[int, int, int]) -> str:
    """levels (r, c, 3), top row first -> r lines of ramp characters, background as ' '."""
    chars = np.array(list(RAMP) + [" "], dtype=object)
    index = levels.max(axis=2).astype(np.int64)
    index[(levels == np.asarray(background)).all(axis=2)] = len(RAMP)
    return "".join("".join(row) + "\n" for row in chars[index].tolist())


def sample_spacing(columns: int, rows: int, mode: str) -> float:
    """Pixels between neighbouring samples of a preview of that size: a line drawn at least
    this wide cannot fall between the samples."""
    if mode == "plain":
        text_rows = max(1, min(int(rows), int(columns) // 2))
        return SIZE / text_rows
    side = max(2, min(int(columns), 2 * int(rows)))
    return SIZE / side


def preview_text(store: FrameStore, columns: int, rows: int, mode: str = "truecolor", *,
                 background: tuple[int, int, int] | None = None) -> str:
    """The frame as text fitting in `columns` x `rows` terminal cells, square pixels square.

    Each line ends in a newline (colour modes reset their colours first). `background` is the
    colour plain mode leaves blank; None means the default palette's background.
    """
    if mode not in MODES:
        raise ValueError(f"unknown preview mode {mode!r}; use one of: {', '.join(MODES)}")
    if mode == "plain":
        text_rows = min(int(rows), int(columns) // 2)
        text_columns = 2 * text_rows
        sample_rows, sample_columns = text_rows, text_columns
    else:
        side = min(int(columns), 2 * int(rows))
        side -= side % 2  # an even number of pixel rows fills whole cells
        text_rows = side // 2
        sample_rows, sample_columns = side, side
    if text_rows < 1:
        raise ValueError(f"a {columns} x {rows} terminal is too small for a preview")
    image = store.levels()[::-1]  # top row first, as text is written
    levels = image[_sample(sample_rows)][:, _sample(sample_columns)]
    if mode == "plain":
        return _plain_text(levels, Palette().background if background is None else background)
    return _half_block_text(levels, mode)
