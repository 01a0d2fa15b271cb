"""Colours as the frame store holds them: (R, G, B) levels 0..7, and shading by brightness.

Shading (paper section 5.4): a side of colour c seen at brightness level I (0..7) is drawn as

    L = round(c * I / 7)   per channel,   computed exactly as  L = (2 * c * I + 7) // 14

so I = 7 (the face square to the viewer) shows the colour itself and I = 0 (edge-on) is black.
c * I / 7 is never exactly a half (7 is odd and prime), so there is no rounding tie to break.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from origami_repl.errors import OrigamiError

Colour = tuple[int, int, int]

MAX_LEVEL = 7

# Named colours for people who would rather not type digits. Levels, not 24-bit values.
NAMED_COLOURS: dict[str, Colour] = {
    "red": (7, 0, 0),
    "orange": (7, 3, 0),
    "yellow": (7, 7, 0),
    "green": (0, 6, 0),
    "cyan": (0, 7, 7),
    "blue": (0, 1, 7),
    "purple": (4, 0, 6),
    "pink": (7, 4, 5),
    "white": (7, 7, 7),
    "black": (0, 0, 0),
    "gray": (4, 4, 4),
    "grey": (4, 4, 4),
    "navy": (0, 0, 4),
    "brown": (4, 2, 0),
}


class ColourError(OrigamiError, ValueError):
    """Text that is not a colour. A ValueError too, so plain callers can catch it as one."""


def _check_colour(value: object, what: str) -> Colour:
    if isinstance(value, str):  # text goes through parse_colour, which knows names
        raise ValueError(f"{what} must be three levels (R, G, B), got text {value!r}")
    try:
        colour = tuple(int(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be three levels (R, G, B), got {value!r}") from None
    if len(colour) != 3 or any(not 0 <= v <= MAX_LEVEL for v in colour):
        raise ValueError(f"{what} must be three levels 0..{MAX_LEVEL}, got {value!r}")
    return colour  # type: ignore[return-value]


@dataclass(frozen=True)
class Palette:
    """What each part of a frame is drawn in. crease=None: the face's shade two levels darker."""

    front: Colour = (7, 1, 2)  # a kami red
    back: Colour = (7, 7, 7)  # kami is white on the back
    background: Colour = (1, 1, 2)
    outline: Colour = (0, 0, 0)
    crease: Colour | None = None

    def __post_init__(self) -> None:
        # Normalise lists and numpy ints to plain int tuples so palettes compare and hash sanely.
        for field in fields(self):
            value = getattr(self, field.name)
            if field.name == "crease" and value is None:
                continue
            object.__setattr__(self, field.name, _check_colour(value, field.name))


def shade(colour: Colour, level: int) -> Colour:
    """`colour` seen at brightness `level` 0..7: (2 * c * level + 7) // 14 per channel."""
    if not 0 <= int(level) <= MAX_LEVEL:
        raise ValueError(f"brightness level must be 0..{MAX_LEVEL}, got {level!r}")
    c = _check_colour(colour, "colour")
    return tuple((2 * v * int(level) + MAX_LEVEL) // (2 * MAX_LEVEL) for v in c)  # type: ignore[return-value]


def shade_array(colours: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """Vectorised `shade`: (n, 3) colours at (n,) brightness levels -> (n, 3) uint8 levels."""
    colours = np.asarray(colours, dtype=np.int64)
    levels = np.asarray(levels, dtype=np.int64)[:, None]
    return ((2 * colours * levels + MAX_LEVEL) // (2 * MAX_LEVEL)).astype(np.uint8)


def parse_colour(text: str) -> Colour:
    """A colour typed by a person: three digits 0-7 for R, G, B ("712") or a name ("navy")."""
    word = text.strip().lower()
    if word in NAMED_COLOURS:
        return NAMED_COLOURS[word]
    if len(word) == 3 and all(ch in "01234567" for ch in word):
        return tuple(int(ch) for ch in word)  # type: ignore[return-value]
    names = ", ".join(sorted(NAMED_COLOURS))
    raise ColourError(
        f"not a colour: {text!r}; give three digits 0-7 for red, green, blue (like 712) "
        f"or a name: {names}",
        subject=text,
    )
