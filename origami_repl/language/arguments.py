"""Argument kinds that read one or two tokens: point names, pairs and segments, numbers,
keywords, colours, paths, STEP[.FRAME] and command names."""

from __future__ import annotations

import re
from typing import Any

from .cursor import Cursor, Element, Expectation, error_at
from .messages import did_you_mean, or_list, quote
from .numeric import (
    describe_range,
    format_number,
    in_range,
    looks_numeric,
    read_integer,
    read_number,
    refuse_odd,
)
from .tokens import Span, is_point_name, split_names

# Colours are validated by the display; here a colour only has to be one plain word or code.
_COLOUR = re.compile(r"[A-Za-z0-9_-]+")
_STEP_FRAME = re.compile(r"([+-]?[0-9]+)(?:\.([0-9]+))?")


def _check_point(tok: Span, cur: Cursor, needs: str) -> str:
    """The point name in `tok`, or the error saying why it is not one."""
    text = tok.text
    if text in cur.reserved:
        raise error_at(tok, f"expected {needs}, got the keyword {quote(text)}")
    if is_point_name(text):
        return text
    names = split_names(text)
    if names:
        raise error_at(
            tok, f"{quote(text)} is {len(names)} points ({' '.join(names)}); expected {needs}"
        )
    if looks_numeric(text):
        raise error_at(tok, f"expected {needs}, got the number {quote(text)}")
    raise error_at(
        tok, f"expected {needs} (a letter, then optional digits, like E or E1), got {quote(text)}"
    )


def _need_name(value: Any) -> str:
    if not isinstance(value, str) or not is_point_name(value):
        raise ValueError(f"not a point name: {value!r}")
    return value


class Point(Element):
    """One point name, e.g. the P of `move P` or the NAME of `point NAME ...`."""

    def __init__(self, field: str, metavar: str = "P", *, needs: str = "a point name", doc: str = ""):
        self.field, self.metavar, self.needs, self.doc = field, metavar, needs, doc

    def fields(self):
        return (self.field,)

    def accepts(self, tok, cur):
        return is_point_name(tok.text) and tok.text not in cur.reserved

    def expectation(self):
        return Expectation("point", hint=self.metavar)

    def parse(self, cur):
        tok = cur.require(self.expectation(), self.needs)
        cur.values[self.field] = _check_point(tok, cur, self.needs)
        cur.take("point")

    def render(self, obj, reserved):
        return [_need_name(getattr(obj, self.field))]


class Pair(Element):
    """Two point names, typed `AC` (one token that splits into exactly two) or `A C`.
    Printed apart; a Segment prints joined (`EF`) when both names are single letters."""

    joined = False

    def __init__(self, field: str, metavar: str = "PAIR", *, needs: str = "two points", doc: str = ""):
        self.field, self.metavar, self.needs, self.doc = field, metavar, needs, doc

    def fields(self):
        return (self.field,)

    def accepts(self, tok, cur):
        names = split_names(tok.text)
        return bool(names) and len(names) <= 2 and tok.text not in cur.reserved

    def expectation(self):
        return Expectation("point", hint=self.metavar)

    def parse(self, cur):
        tok = cur.require(self.expectation(), self.needs)
        if tok.text in cur.reserved:
            raise error_at(tok, f"expected {self.needs}, got the keyword {quote(tok.text)}")
        names = split_names(tok.text)
        if names and len(names) == 2:
            cur.take("pair")
            cur.values[self.field] = (names[0], names[1])
        elif names and len(names) == 1:
            cur.take("point")
            second = cur.require(self.expectation(), self.needs)
            cur.values[self.field] = (names[0], _check_point(second, cur, "a second point"))
            cur.take("point")
        elif names:
            raise error_at(
                tok,
                f"{quote(tok.text)} is {len(names)} points ({' '.join(names)}); "
                f"expected {self.needs}, like 'AB' or 'A B'",
            )
        else:
            _check_point(tok, cur, self.needs)  # always raises: not a point name
            raise AssertionError("unreachable")

    def render(self, obj, reserved):
        a, b = getattr(obj, self.field)
        a, b = _need_name(a), _need_name(b)
        # `on` would read as the keyword, not the points o and n.
        if self.joined and len(a) == 1 and len(b) == 1 and a + b not in reserved:
            return [a + b]
        return [a, b]


class Segment(Pair):
    """The line (or direction) from a first to a second point."""

    joined = True

    def __init__(self, field: str, metavar: str = "SEG", *, needs: str = "two points", doc: str = ""):
        super().__init__(field, metavar, needs=needs, doc=doc)


class Number(Element):
    """An exact number (fractions.Fraction that remembers its text) within a range."""

    def __init__(
        self,
        field: str,
        metavar: str,
        *,
        noun: str,
        lo=None,
        hi=None,
        lo_open: bool = False,
        hi_open: bool = False,
        unit: str = "",
        doc: str = "",
    ):
        self.field, self.metavar, self.noun, self.doc = field, metavar, noun, doc
        self.lo, self.hi, self.lo_open, self.hi_open, self.unit = lo, hi, lo_open, hi_open, unit

    def fields(self):
        return (self.field,)

    def accepts(self, tok, cur):
        return looks_numeric(tok.text)

    def expectation(self):
        return Expectation("number", hint=self.metavar)

    def range_text(self) -> str:
        text = describe_range(self.lo, self.hi, self.lo_open, self.hi_open)
        return f"{text} {self.unit}" if self.unit else text

    def _read(self, tok: Span):
        return read_number(tok, self.noun)

    def parse(self, cur):
        tok = cur.require(self.expectation(), f"{self.noun} ({self.range_text()})")
        value = self._read(tok)
        if not in_range(value, self.lo, self.hi, self.lo_open, self.hi_open):
            raise error_at(tok, f"{self.noun} must be {self.range_text()}, got {quote(tok.text)}")
        cur.values[self.field] = value
        cur.take("number")

    def render(self, obj, reserved):
        return [format_number(getattr(obj, self.field))]

    def details(self):
        if not self.doc:
            return []
        return [(self.usage(), f"{self.doc}; {self.range_text()}")]


class Integer(Number):
    """A whole number within a range (counts, step numbers, milliseconds)."""

    def _read(self, tok):
        return read_integer(tok, self.noun)

    def render(self, obj, reserved):
        value = getattr(obj, self.field)
        if not isinstance(value, int) or isinstance(value, bool):
            raise ValueError(f"{self.field} must be an int, not {value!r}")
        return [str(value)]

    def details(self):
        if not self.doc:
            return []
        return [(self.usage(), f"{self.doc}; a whole number {self.range_text()}")]


class Keyword(Element):
    """One of a few fixed words, optionally mapped to values (`on` -> True)."""

    def __init__(
        self,
        field: str,
        choices: tuple[str, ...],
        *,
        values: dict[str, Any] | None = None,
        metavar: str = "",
        doc: str = "",
    ):
        self.field, self.choices, self.doc = field, tuple(choices), doc
        self.values = values or {c: c for c in self.choices}
        self.metavar = metavar or "|".join(self.choices)

    def fields(self):
        return (self.field,)

    def accepts(self, tok, cur):
        return tok.text in self.choices

    def expectation(self):
        return Expectation("keyword", self.choices, hint=self.metavar)

    def words(self):
        return set(self.choices)

    def parse(self, cur):
        tok = cur.require(self.expectation(), or_list(self.choices))
        if tok.text not in self.choices:
            raise error_at(
                tok,
                f"expected {or_list(self.choices)}, got {quote(tok.text)}"
                + did_you_mean(tok.text, self.choices),
            )
        cur.values[self.field] = self.values[tok.text]
        cur.take("keyword")

    def render(self, obj, reserved):
        value = getattr(obj, self.field)
        for word, v in self.values.items():
            if v == value and type(v) is type(value):
                return [word]
        raise ValueError(f"{self.field} must be one of {self.choices}, not {value!r}")

    def details(self):
        if not self.doc:
            return []
        name = self.usage()
        if name == "|".join(self.choices):
            return [(name, self.doc)]
        return [(name, f"{self.doc}: {or_list(self.choices)}")]


class Word(Element):
    """A fixed word that joins two arguments and carries no value (`through` in
    `point Z square BO through O`)."""

    def __init__(self, word: str):
        self.word = word
        self.metavar = word

    def accepts(self, tok, cur):
        return tok.text == self.word

    def expectation(self):
        return Expectation("keyword", (self.word,), hint=self.word)

    def words(self):
        return {self.word}

    def parse(self, cur):
        tok = cur.require(self.expectation(), quote(self.word))
        if tok.text != self.word:
            raise error_at(tok, f"expected {quote(self.word)}, got {quote(tok.text)}"
                           + did_you_mean(tok.text, (self.word,)))
        cur.take("keyword")

    def render(self, obj, reserved):
        return [self.word]


class Colour(Element):
    """A colour as typed: a code like 712 or a word; the display says which exist."""

    def __init__(self, field: str, metavar: str, *, needs: str, doc: str = ""):
        self.field, self.metavar, self.needs, self.doc = field, metavar, needs, doc

    def fields(self):
        return (self.field,)

    def accepts(self, tok, cur):
        return _COLOUR.fullmatch(tok.text) is not None

    def expectation(self):
        return Expectation("colour", hint=self.metavar)

    def parse(self, cur):
        tok = cur.require(self.expectation(), self.needs)
        if not _COLOUR.fullmatch(tok.text):
            raise error_at(
                tok, f"expected {self.needs} (a code like 712 or a colour word), got {quote(tok.text)}"
            )
        cur.values[self.field] = tok.text
        cur.take("colour")

    def render(self, obj, reserved):
        value = getattr(obj, self.field)
        if not isinstance(value, str) or not _COLOUR.fullmatch(value):
            raise ValueError(f"not a colour word or code: {value!r}")
        return [value]


def _path_text(path: Any) -> str:
    """A path as it must be typed: bare unless it holds a space or '#', then in quotes."""
    if (
        not isinstance(path, str)
        or not path
        or '"' in path
        or any(c in "\r\n" or (ord(c) < 32 and c != "\t") or ord(c) == 127 for c in path)
    ):
        raise ValueError(f"a path that cannot be typed: {path!r}")
    if any(c.isspace() or c == "#" for c in path):
        return f'"{path}"'
    return path


class Path(Element):
    """A file path: one bare token (letters, digits, / . - _ ~ and the like) or "in quotes"."""

    def __init__(self, field: str, metavar: str = "PATH", *, needs: str = "a file path", doc: str = ""):
        self.field, self.metavar, self.needs, self.doc = field, metavar, needs, doc

    def fields(self):
        return (self.field,)

    def expectation(self):
        return Expectation("path", hint=self.metavar)

    def accepts(self, tok, cur):
        # Where a path is optional, an option word after the command is the option, not a file
        # (a file named like one can be given in quotes).
        return tok.quoted or tok.text not in cur.reserved

    def parse(self, cur):
        tok = cur.require(self.expectation(), self.needs)
        value = tok.value
        if tok.quoted and not value:
            raise error_at(tok, 'the path "" is empty')
        cur.values[self.field] = value
        cur.take("path")

    def render(self, obj, reserved):
        text = _path_text(getattr(obj, self.field))
        return [f'"{text}"' if text in reserved else text]


class StepFrame(Element):
    """`STEP` or `STEP.FRAME`, both whole numbers from 1 (e.g. `3` or `3.5`)."""

    metavar = "STEP[.FRAME]"

    def __init__(self, step_field: str, frame_field: str, *, doc: str = ""):
        self.step_field, self.frame_field, self.doc = step_field, frame_field, doc

    def fields(self):
        return (self.step_field, self.frame_field)

    def accepts(self, tok, cur):
        return looks_numeric(tok.text)

    def expectation(self):
        return Expectation("number", hint=self.metavar)

    def parse(self, cur):
        tok = cur.require(self.expectation(), "a step number")
        refuse_odd(tok, "the step")
        m = _STEP_FRAME.fullmatch(tok.text)
        if not m:
            raise error_at(
                tok, f"expected STEP or STEP.FRAME in whole numbers, like 3 or 3.5, got {quote(tok.text)}"
            )
        step = int(m[1])
        frame = None if m[2] is None else int(m[2])
        if step < 1:
            raise error_at(tok, f"the step number must be at least 1, got {quote(tok.text)}")
        if frame is not None and frame < 1:
            raise error_at(tok, f"the frame number must be at least 1, got {quote(tok.text)}")
        cur.values[self.step_field] = step
        cur.values[self.frame_field] = frame
        cur.take("number")

    def render(self, obj, reserved):
        step, frame = getattr(obj, self.step_field), getattr(obj, self.frame_field)
        if not isinstance(step, int) or (frame is not None and not isinstance(frame, int)):
            raise ValueError(f"not a step/frame: {step!r}.{frame!r}")
        return [str(step) if frame is None else f"{step}.{frame}"]


class Topic(Element):
    """A command name (for `help`); aliases are accepted and stored as the canonical name."""

    metavar = "COMMAND"

    def __init__(self, field: str, *, doc: str = ""):
        self.field, self.doc = field, doc

    def fields(self):
        return (self.field,)

    def expectation(self):
        from .registry import command_names  # the table is built from these elements

        return Expectation("command", tuple(command_names()), hint=self.metavar)

    def parse(self, cur):
        from .registry import lookup, unknown_command

        tok = cur.require(self.expectation(), "a command name")
        spec = lookup(tok.text)
        if spec is None:
            raise unknown_command(tok)
        cur.values[self.field] = spec.name
        cur.take("keyword")

    def render(self, obj, reserved):
        from .registry import lookup

        spec = lookup(getattr(obj, self.field))
        if spec is None:
            raise ValueError(f"no command {getattr(obj, self.field)!r}")
        return [spec.name]


class Corners(Element):
    """`corners P Q R ...`: names for the sheet's corners, counter-clockwise from the lower left,
    exactly as many as the sheet has (the shape parsed before it says how many)."""

    metavar = "corners P Q R ..."
    doc = ("names for the corners, counter-clockwise from the lower left, one a corner "
           "(default A B C D ...)")

    def __init__(self, field: str = "corners"):
        self.field = field

    def fields(self):
        return (self.field,)

    def accepts(self, tok, cur):
        return tok.text == "corners"

    def words(self):
        return {"corners"}

    def expectation(self):
        return Expectation("keyword", ("corners",), hint=self.metavar)

    def parse(self, cur):
        from ..paper.shapes import corner_count, corner_names

        shape = cur.values.get("shape")
        count = corner_count(shape)
        what = f"a {shape or 'square'}" if shape in (None, "square", "triangle", "pentagon", "hexagon", "octagon") \
            else "a rectangle"
        needs = f"{count} corner names ({what} has {count} corners)"
        cur.who[-1] = (cur.who[-1][0], f"new {shape or 'square'} corners {' '.join(corner_names(count))}"
                       if shape != "rectangle" else f"new 297 210 corners {' '.join(corner_names(count))}")
        first = cur.take("keyword")
        names: list[str] = []
        tok = first
        while len(names) < count or not cur.at_end():
            tok = cur.require(Expectation("point", hint="P"), needs)
            got = split_names(tok.text) if tok.text not in cur.reserved else None
            if not got:
                raise error_at(tok, f"expected a corner name, like A or E1, got {quote(tok.text)}")
            if len(names) + len(got) > count:
                raise error_at(tok, f"{what} has {count} corners, so 'corners' takes {count} names, "
                                    f"got more: {' '.join(names + got)}")
            cur.take("pair" if len(got) > 1 else "point")
            names.extend(got)
        if len(set(names)) != count:
            raise error_at(tok, f"the {count} corners need {count} different names, got {' '.join(names)}")
        cur.values[self.field] = tuple(names)

    def render(self, obj, reserved):
        return ["corners", *getattr(obj, self.field)]


class SheetShape(Element):
    """What `new` makes: nothing or SIZE (a square), W H (a rectangle), `rectangle W H`, a named
    paper or a W:H ratio with an optional longer side, or a regular polygon with an optional
    size across. Fields: shape (None for the plain square), size, height (rectangles)."""

    def __init__(self, *, lo):
        from ..paper.shapes import PAPERS, POLYGONS

        self.lo = lo
        self.papers = tuple(PAPERS)
        self.polygons = tuple(POLYGONS)
        self.size = Number("size", "SIZE", noun="the sheet size", lo=lo,
                           doc="the square's side; a named paper's or ratio's longer side; a polygon's "
                               "larger width or height (default 200)")
        self.width = Number("size", "W", noun="the sheet's width", lo=lo, doc="a rectangle's width")
        self.height = Number("height", "H", noun="the sheet's height", lo=lo, doc="a rectangle's height")
        self.metavar = "SIZE"

    @property
    def choices(self) -> tuple[str, ...]:
        return ("rectangle", *self.papers, *self.polygons)

    def fields(self):
        return ("shape", "size", "height")

    def words(self):
        # A4 could be a point name, so it is not reserved; the words are.
        return {w for w in self.choices if w != "A4"}

    def expectation(self):
        return Expectation("keyword", self.choices, also=("number",), hint="SIZE|W H|PAPER|POLYGON")

    def usage(self):
        # One line: the forms all parse to New, and an error quotes the usage on one line.
        return "[SIZE | W H | rectangle W H | PAPER [SIZE] | POLYGON [SIZE]]"

    def details(self):
        return [
            ("SIZE", self.size.doc + "; " + self.size.range_text()),
            ("W H", "a rectangle's width and height; " + self.size.range_text() + " each"),
            ("PAPER", "A4 (1:sqrt 2, upright), letter (8.5 x 11, upright), dollar (a bill, lying "
                      "long), or a ratio W:H such as 1:2 or 1:3"),
            ("POLYGON", "a regular triangle, square, pentagon, hexagon or octagon, bottom side flat"),
        ]

    def _optional_size(self, cur):
        if cur.at_end():
            cur.offer(self.size.expectation())
        elif self.size.accepts(cur.peek(), cur):
            self.size.parse(cur)

    def _check_aspect(self, cur, tok, width, height):
        from ..paper.shapes import aspect_error

        message = aspect_error(float(width), float(height))
        if message:
            raise error_at(tok, message)

    def parse(self, cur):
        from ..paper.shapes import parse_ratio

        cur.values.update(shape=None, size=None, height=None)
        if cur.at_end():
            cur.offer(self.expectation())
            return
        tok = cur.peek()
        if tok.text == "corners":
            return
        word = "A4" if tok.text.lower() == "a4" else tok.text
        ratio = parse_ratio(tok.text)
        if ratio is not None:
            self._check_aspect(cur, tok, *ratio)
            cur.values["shape"] = tok.text
            cur.take("number")  # a ratio W:H is a number, as the expectation says (also: number)
            self._optional_size(cur)
        elif looks_numeric(tok.text):
            self.size.parse(cur)  # a square's side, or a rectangle's width when H follows
            if not cur.at_end() and self.height.accepts(cur.peek(), cur):
                htok = cur.peek()
                self.height.parse(cur)
                self._check_aspect(cur, htok, cur.values["size"], cur.values["height"])
                cur.values["shape"] = "rectangle"
            elif cur.at_end():
                cur.offer(self.height.expectation())
        elif word == "rectangle":
            cur.take("keyword")
            self.width.parse(cur)
            cur.who[-1] = (cur.who[-1][0], "new rectangle 297 210")
            htok = cur.require(self.height.expectation(), "the sheet's width and height")
            self.height.parse(cur)
            self._check_aspect(cur, htok, cur.values["size"], cur.values["height"])
            cur.values["shape"] = "rectangle"
        elif word in self.choices:
            cur.values["shape"] = word
            cur.take("keyword")
            self._optional_size(cur)
        else:
            raise error_at(tok, f"expected a size, W H, a paper ({or_list(self.papers + ('W:H',))}) or a polygon "
                                f"({or_list(self.polygons)}), got {quote(tok.text)}"
                                + did_you_mean(tok.text, self.choices))

    def render(self, obj, reserved):
        shape, size, height = obj.shape, obj.size, obj.height
        if shape is None:
            return [] if size is None else [format_number(size)]
        if shape == "rectangle":
            return [format_number(size), format_number(height)]
        return [shape] + ([] if size is None else [format_number(size)])
