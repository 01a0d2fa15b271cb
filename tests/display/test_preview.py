"""Terminal previews read out of the frame store (paper section 5: the 256 x 256 display).

The stored plain preview (tests/display/data/creased_square_plain.txt) is only compared here;
regenerate it on purpose with `python -m tests.regen_goldens --only creased_square_plain`.
"""

import re

import numpy as np
import pytest

from origami_repl.display.framestore import FrameStore
from origami_repl.display.palette import Palette
from origami_repl.display.preview import RAMP, detect_colour_mode, preview_text
from goldens import check_text, creased_square, creased_square_plain

ESCAPE = re.compile(r"\x1b\[[0-9;]*m")


def visible_lines(text: str) -> list[str]:
    return ESCAPE.sub("", text).splitlines()


@pytest.mark.parametrize("columns, rows", [(80, 24), (120, 40), (33, 70), (300, 200), (2, 1)])
def test_truecolor_fits_and_uses_24_bit_escapes(columns, rows):
    """Half blocks: N columns x N/2 rows show N x N square pixels, inside the terminal."""
    text = preview_text(creased_square(), columns, rows, "truecolor")
    lines = visible_lines(text)
    side = min(columns, 2 * rows) // 2 * 2
    assert len(lines) == side // 2 <= rows
    assert all(len(line) == side <= columns for line in lines)
    assert set("".join(lines)) == {"\u2580"}
    assert "\x1b[38;2;" in text and "\x1b[38;5;" not in text
    assert all(line.endswith("\x1b[0m") for line in text.splitlines())


def test_truecolor_colours_are_the_stores_24_bit_values():
    """Every escape names a colour of the store: level L shown as round(L * 255 / 7)."""
    text = preview_text(FrameStore.blank((7, 1, 2)), 8, 4, "truecolor")
    assert "\x1b[38;2;255;36;73;48;2;255;36;73m" in text


def test_256_colour_cube_mapping():
    """256 mode: level L -> round(L * 5 / 7) in the 6x6x6 cube, index 16 + 36 r + 6 g + b."""
    text = preview_text(FrameStore.blank((7, 1, 2)), 8, 4, "256")
    assert "\x1b[38;5;203;48;5;203m" in text  # (5, 1, 1) -> 16 + 180 + 6 + 1
    assert "38;2;" not in text
    levels = np.zeros((256, 256, 3), dtype=np.uint8)
    levels[:128] = (0, 3, 6)  # bottom half: cube steps (0, 2, 4) -> 16 + 12 + 4 = 32
    text = preview_text(FrameStore.from_levels(levels), 4, 2, "256")
    assert "\x1b[38;5;16;48;5;16m" in text.splitlines()[0]  # the top is black
    assert "\x1b[38;5;32;48;5;32m" in text.splitlines()[1]


def test_colour_runs_share_one_escape():
    """A row of one colour sends one escape, not one per cell."""
    text = preview_text(FrameStore.blank((1, 1, 2)), 40, 20, "truecolor")
    assert all(line.count("\x1b[38;2;") == 1 for line in text.splitlines())


@pytest.mark.parametrize("columns, rows", [(80, 24), (40, 40), (7, 3)])
def test_plain_has_no_escapes_and_corrects_the_aspect(columns, rows):
    """Plain: one character per pixel, twice as many columns as rows, ramp and blanks only."""
    text = preview_text(creased_square(), columns, rows, "plain")
    assert "\x1b" not in text
    lines = text.splitlines()
    height = min(rows, columns // 2)
    assert len(lines) == height and all(len(line) == 2 * height for line in lines)
    assert set(text) <= set(RAMP) | {" ", "\n"}


def test_plain_shows_brightness_and_background():
    """Plain: background blank, other pixels by their brightness level max(R, G, B)."""
    palette = Palette()
    assert preview_text(FrameStore.blank(palette.background), 4, 2, "plain") == "    \n    \n"
    assert preview_text(FrameStore.blank((2, 5, 1)), 4, 2, "plain") == "****\n****\n"
    # The background can be named when the palette is not the default one.
    assert preview_text(FrameStore.blank((2, 5, 1)), 4, 2, "plain",
                        background=(2, 5, 1)) == "    \n    \n"


def test_plain_text_of_a_creased_square_matches_the_stored_text(tmp_path):
    """A known scene's plain preview at 64 x 32, kept under tests/display/data."""
    text = creased_square_plain()
    check_text("creased_square_plain", text, tmp_path / "golden-diff")
    lines = text.splitlines()
    assert len(lines) == 32 and set(text) - {" ", "\n"}  # the square shows, not only background


def test_preview_refuses_bad_mode_and_tiny_terminal():
    """Only the three modes exist, and a preview needs at least one text row."""
    store = creased_square()
    with pytest.raises(ValueError, match="plain"):
        preview_text(store, 80, 24, "sixel")
    with pytest.raises(ValueError):
        preview_text(store, 1, 24, "plain")
    with pytest.raises(ValueError):
        preview_text(store, 80, 0, "truecolor")


@pytest.mark.parametrize("environ, mode", [
    ({"TERM": "xterm-256color", "COLORTERM": "truecolor"}, "truecolor"),
    ({"TERM": "xterm-256color", "COLORTERM": "24bit"}, "truecolor"),
    ({"TERM": "xterm-256color"}, "256"),
    ({"TERM": "screen", "COLORTERM": "yes"}, "256"),
    ({"TERM": "xterm", "NO_COLOR": "1", "COLORTERM": "truecolor"}, "plain"),
    ({"TERM": "xterm", "NO_COLOR": ""}, "256"),
    ({"TERM": "dumb", "COLORTERM": "truecolor"}, "plain"),
    ({"TERM": ""}, "plain"),
    ({}, "plain"),
])
def test_detect_colour_mode(environ, mode):
    """The richest mode the environment allows; NO_COLOR and a dumb terminal win."""
    assert detect_colour_mode(environ) == mode
