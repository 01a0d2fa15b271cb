"""Wording shared by every error: quoting, 'did you mean', caret pictures, unknown points.

Kept apart from the parser so the REPL and the command line, which only show errors, need not
import the grammar.
"""

from __future__ import annotations

import difflib
import unicodedata
from typing import Iterable

# Wider lines are shown as a window around the caret so the picture still fits a terminal.
_SHOW_WIDTH = 100


def quote(text: str, limit: int = 32) -> str:
    """`text` in single quotes for a message, shortened so a 900-character token stays readable."""
    if len(text) > limit:
        text = text[: limit - 1] + "\u2026"
    return f"'{text}'"


def or_list(words: Iterable[str]) -> str:
    """"'a'", "'a' or 'b'", "'a', 'b' or 'c'"."""
    quoted = [f"'{w}'" for w in words]
    if len(quoted) <= 1:
        return "".join(quoted)
    return ", ".join(quoted[:-1]) + " or " + quoted[-1]


def closest(word: str, choices: Iterable[str]) -> str | None:
    """The choice `word` is most likely a misspelling of, or None. Case is ignored so 'Diag'
    and 'VALLEY' are caught too."""
    choices = list(choices)
    lowered = {c.lower(): c for c in choices}
    if word.lower() in lowered and lowered[word.lower()] != word:
        return lowered[word.lower()]
    found = difflib.get_close_matches(word.lower(), list(lowered), n=1, cutoff=0.6)
    if found:
        return lowered[found[0]]
    # An abbreviation ('cond') is too short for difflib's ratio but unmistakable.
    starts = [c for low, c in lowered.items() if len(word) >= 2 and low.startswith(word.lower())]
    return starts[0] if len(starts) == 1 else None


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """"; did you mean 'x'?" or ''."""
    best = closest(word, choices)
    return f"; did you mean '{best}'?" if best else ""


def _name_order(name: str):
    digits = name[1:]
    return (name[:1], int(digits) if digits.isdigit() else -1, name)


def suggest_name(name: str, known: Iterable[str]) -> str:
    """"unknown point 'Q'; known: A B C D E F", with "; did you mean 'E'?" when one is close.
    The interpreter calls this with the points the model actually has."""
    names = sorted(set(known), key=_name_order)
    message = f"unknown point {quote(name)}"
    if names:
        shown = " ".join(names[:30])
        if len(names) > 30:
            shown += f" \u2026 ({len(names) - 30} more)"
        message += f"; known: {shown}"
    else:
        message += "; no points are defined yet"
    best = _closest_point(name, names)
    if best:
        message += f"; did you mean '{best}'?"
    return message


def _closest_point(name: str, names: list[str]) -> str | None:
    if name in names:
        return None
    same_letters = [n for n in names if n.lower() == name.lower()]
    if same_letters:
        return same_letters[0]
    # Point names are short, so a looser cutoff than for words: 'E3' is close to 'E'.
    found = difflib.get_close_matches(name, names, n=1, cutoff=0.5)
    return found[0] if found else None


def _cell_width(c: str) -> int:
    """Terminal cells a character takes, so carets line up under CJK text too."""
    if unicodedata.combining(c):
        return 0
    return 2 if unicodedata.east_asian_width(c) in ("W", "F") else 1


def _printable(c: str) -> str:
    # A control character is the likely error itself; never send it raw to the terminal.
    if c != "\t" and unicodedata.category(c) in ("Cc", "Cs"):
        return "?"
    return c


def format_error(line_text: str, error) -> str:
    """The line, a caret line with ^ under the offending token (its width in carets), then the
    message. Works for any error with `column` (1-based) and optionally `width`."""
    column = max(1, int(getattr(error, "column", 1) or 1))
    width = max(1, int(getattr(error, "width", 1) or 1))
    line = line_text
    start = column - 1
    # Show a window of a long line, keeping the caret visible.
    left, right = 0, len(line)
    if len(line) > _SHOW_WIDTH:
        left = max(0, min(start - _SHOW_WIDTH // 2, len(line) - _SHOW_WIDTH))
        right = min(len(line), left + _SHOW_WIDTH)
    shown = "".join(_printable(c) for c in line[left:right])
    pad = []
    for c in line[left:min(start, right)]:
        pad.append("\t" if c == "\t" else " " * _cell_width(_printable(c)))
    token = line[start : start + width]
    carets = sum(_cell_width(_printable(c)) for c in token if c != "\t") or 1
    carets = min(carets, max(1, _SHOW_WIDTH))
    prefix = "\u2026" if left > 0 else ""
    suffix = "\u2026" if right < len(line) else ""
    caret_line = (" " if prefix else "") + "".join(pad) + "^" * carets
    return f"{prefix}{shown}{suffix}\n{caret_line}\n{error}"


def counted(count: int, noun: str, plural: str | None = None) -> str:
    """'1 step', '2 steps', '0 steps': a count with its noun in the right number."""
    return f"{count} {noun if count == 1 else plural or noun + 's'}"


def wrapped(text: str, width: int | None = None) -> str:
    """Paragraphs (lines) wrapped at word boundaries to the terminal's width (at most 100), so
    a narrow terminal does not break words in two."""
    import shutil
    import textwrap

    width = width or min(100, shutil.get_terminal_size((80, 24)).columns)
    return "\n".join(textwrap.fill(line, width=max(20, width), break_long_words=False, break_on_hyphens=False)
                     if line else "" for line in text.split("\n"))
