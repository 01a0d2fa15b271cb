"""Colours and shading by brightness level (paper section 5.4)."""

from fractions import Fraction

import pytest

from origami_repl.display.palette import NAMED_COLOURS, Palette, parse_colour, shade
from origami_repl.errors import OrigamiError


def test_shade_is_round_c_times_i_over_7():
    """Section 5.4: level I scales each channel by I/7, rounded (never a tie)."""
    for c in range(8):
        for level in range(8):
            exact = Fraction(c * level, 7)
            assert exact.denominator != 2
            assert shade((c, c, c), level) == (round(exact),) * 3


def test_shade_ends():
    """Section 5.4: I = 7 is the colour itself, I = 0 is black."""
    assert shade((7, 1, 2), 7) == (7, 1, 2)
    assert shade((7, 1, 2), 0) == (0, 0, 0)
    assert shade((7, 1, 2), 6) == (6, 1, 2)
    assert shade((7, 1, 2), 4) == (4, 1, 1)
    with pytest.raises(ValueError):
        shade((7, 1, 2), 8)


def test_default_palette_is_kami():
    """Section 5.3 draws front and back differently: red kami with a white back."""
    palette = Palette()
    assert palette.front == (7, 1, 2)
    assert palette.back == (7, 7, 7)
    assert palette.background == (1, 1, 2)
    assert palette.outline == (0, 0, 0)
    assert palette.crease is None


def test_palette_normalises_and_validates():
    """Colours are three levels 0..7; lists become tuples so palettes compare equal."""
    assert Palette(front=[1, 2, 3]) == Palette(front=(1, 2, 3))
    with pytest.raises(ValueError):
        Palette(back=(8, 0, 0))
    with pytest.raises(ValueError):
        Palette(outline=(1, 2))
    with pytest.raises(ValueError):
        Palette(front="712")


def test_parse_colour_digits_and_names():
    """Colours typed at the prompt: three digits 0-7 or a name."""
    assert parse_colour("712") == (7, 1, 2)
    assert parse_colour(" 000 ") == (0, 0, 0)
    assert parse_colour("Navy") == NAMED_COLOURS["navy"]
    assert parse_colour("grey") == parse_colour("gray")
    for name in ("red", "orange", "yellow", "green", "cyan", "blue", "purple", "pink",
                 "white", "black", "gray", "grey", "navy", "brown"):
        assert all(0 <= v <= 7 for v in parse_colour(name))


@pytest.mark.parametrize("text", ["812", "71", "7123", "mauve", "", "7 1 2"])
def test_parse_colour_rejects_with_the_forms(text):
    """A bad colour says what forms are accepted, as a ValueError and a user error."""
    with pytest.raises(ValueError, match="three digits 0-7") as caught:
        parse_colour(text)
    assert isinstance(caught.value, OrigamiError)
    assert "navy" in str(caught.value)
    assert caught.value.subject == text
