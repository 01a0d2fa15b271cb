"""Numbers as typed: exact fractions that remember their spelling.

`90`, `0.5`, `1e-3` and `1/3` all become fractions.Fraction values, so `point E on AB 1/3` is
exactly one third and nothing is lost to binary floating point. The original text is kept so a
command prints back the way it was written (`0.50` stays `0.50`).
"""

from __future__ import annotations

import re
from fractions import Fraction

from ..errors import ParseError
from .messages import quote
from .tokens import Span

# Longer "numbers" are almost certainly a paste accident; refusing them also bounds the cost of
# building the fraction.
MAX_NUMBER_LENGTH = 40
# 1e999999999 is short but would build a billion-digit integer; no origami quantity needs more.
MAX_EXPONENT = 100

# ASCII digits only: Python's \d would also accept Arabic-Indic and other Unicode digits.
_DECIMAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE](?P<exp>[+-]?[0-9]+))?")
_RATIO = re.compile(r"(?P<num>[+-]?[0-9]+)/(?P<den>[0-9]+)")
_INTEGER = re.compile(r"[+-]?[0-9]+")
_NONFINITE = {"nan", "inf", "infinity"}


class TypedNumber(Fraction):
    """A Fraction that remembers how it was typed. Compares and hashes as its exact value, so
    `TypedNumber('0.5') == Fraction(1, 2)`; str() gives the text as typed."""

    __slots__ = ("text",)

    def __new__(cls, text: str):
        value = _value_of(text)
        self = super().__new__(cls, value.numerator, value.denominator)
        self.text = text
        return self

    def __repr__(self) -> str:
        return f"TypedNumber({self.text!r})"

    def __str__(self) -> str:
        return self.text

    # Fraction's own copy/pickle support would rebuild us from (numerator, denominator).
    def __reduce__(self):
        return (type(self), (self.text,))

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self


def _value_of(text: str) -> Fraction:
    """The exact value of a number literal; ValueError if `text` is not one."""
    m = _RATIO.fullmatch(text)
    if m:
        den = int(m["den"])
        if den == 0:
            raise ValueError("division by zero")
        return Fraction(int(m["num"]), den)
    m = _DECIMAL.fullmatch(text)
    if m:
        if m["exp"] is not None and abs(int(m["exp"])) > MAX_EXPONENT:
            raise ValueError("exponent out of range")
        return Fraction(text)
    raise ValueError(f"not a number: {text!r}")


def format_number(value) -> str:
    """The text of a number: as typed if it was typed, else its exact value ('1/3', '90')."""
    if isinstance(value, TypedNumber):
        return value.text
    if isinstance(value, int):
        return str(value)
    return str(Fraction(value))


def looks_numeric(text: str) -> bool:
    """Whether a token was meant as a number (so it gets a number's error message)."""
    if not text:
        return False
    return text[0] in "0123456789+-." or text.lower().lstrip("+-") in _NONFINITE


def refuse_odd(span: Span, noun: str) -> None:
    """The errors every number shares: too long, not finite."""
    if len(span.text) > MAX_NUMBER_LENGTH:
        raise ParseError(
            f"{quote(span.text, 16)} is too long for a number (more than {MAX_NUMBER_LENGTH} characters)",
            column=span.column,
            width=span.width,
            subject=span.text,
        )
    if span.text.lower().lstrip("+-") in _NONFINITE:
        raise ParseError(
            f"{noun} must be a finite number, got {quote(span.text)}",
            column=span.column,
            width=span.width,
            subject=span.text,
        )


def read_number(span: Span, noun: str) -> TypedNumber:
    """The exact number typed in `span`; ParseError (at the span) naming `noun` otherwise."""
    refuse_odd(span, noun)
    try:
        return TypedNumber(span.text)
    except ValueError as e:
        if "division" in str(e):
            why = f"{quote(span.text)} divides by zero"
        elif "exponent" in str(e):
            why = f"{quote(span.text)} is out of range (exponents go up to {MAX_EXPONENT})"
        else:
            why = f"expected {noun} (a number like 90, 0.5 or 1/3), got {quote(span.text)}"
        raise ParseError(why, column=span.column, width=span.width, subject=span.text) from None


def read_integer(span: Span, noun: str) -> int:
    """The whole number typed in `span` (a sign is allowed so `-1` gets a range message)."""
    refuse_odd(span, noun)
    if not _INTEGER.fullmatch(span.text):
        raise ParseError(
            f"expected {noun} (a whole number), got {quote(span.text)}",
            column=span.column,
            width=span.width,
            subject=span.text,
        )
    return int(span.text)


def _shown(bound):
    """A bound as a user types it: a fraction with a short decimal form as that decimal (1/1000
    as 0.001), anything else as it is."""
    if isinstance(bound, Fraction) and bound.denominator != 1:
        decimal = repr(float(bound))
        if Fraction(decimal) == bound:
            return decimal
    return bound


def describe_range(lo, hi, lo_open: bool = False, hi_open: bool = False) -> str:
    """'from 2 to 10000', 'greater than 0 and at most 180', 'at least 1', ..."""
    lo, hi = _shown(lo), _shown(hi)
    if lo is not None and hi is not None and not lo_open and not hi_open:
        return f"from {lo} to {hi}"
    parts = []
    if lo is not None:
        parts.append(f"greater than {lo}" if lo_open else f"at least {lo}")
    if hi is not None:
        parts.append(f"less than {hi}" if hi_open else f"at most {hi}")
    return " and ".join(parts) or "any number"


def in_range(value, lo, hi, lo_open: bool = False, hi_open: bool = False) -> bool:
    if lo is not None and (value <= lo if lo_open else value < lo):
        return False
    if hi is not None and (value >= hi if hi_open else value > hi):
        return False
    return True
