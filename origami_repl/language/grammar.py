"""Argument grammar: the small combinators a command's arguments are declared with.

One declaration in the registry drives everything, so each element knows four things about its
piece of a line: how to parse it from tokens (with the error a person should see), how to print
it back canonically, how to write it in a usage line, and what may be typed at its first token
(for completion). A new command is a new table entry built from these; a new kind of argument
is one new Element subclass.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from itertools import product
from typing import Any, Iterable

from ..errors import ParseError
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

KINDS = ("command", "keyword", "point", "number", "path", "colour", "any")

# Colours are validated by the display; here a colour only has to be one plain word or code.
_COLOUR = re.compile(r"[A-Za-z0-9_-]+")
_STEP_FRAME = re.compile(r"([+-]?[0-9]+)(?:\.([0-9]+))?")


@dataclass(frozen=True)
class Expectation:
    """What may be typed at a position of a line: the pure answer a completer wraps.

    kind:    the main thing expected, one of KINDS; 'any' when nothing specific can be
             suggested (an invalid line, a comment, or nothing more after a complete command;
             see can_end).
    choices: keywords (or command names) valid here, unfiltered; see matching().
    also:    other kinds also valid here, e.g. ('number',) where a fold angle may follow.
    prefix:  the part of the token before the cursor ('' after a space).
    can_end: the line before the cursor is already a complete command.
    hint:    the usage name of what is expected ('T', 'PATH', 'P'), for a toolbar.
    command: the canonical name of the command being typed, if known.
    """

    kind: str
    choices: tuple[str, ...] = ()
    also: tuple[str, ...] = ()
    prefix: str = ""
    can_end: bool = False
    hint: str = ""
    command: str | None = None

    def matching(self) -> tuple[str, ...]:
        """The choices that start with the prefix."""
        return tuple(c for c in self.choices if c.startswith(self.prefix))

    def accepts(self, kind: str) -> bool:
        return kind == self.kind or kind in self.also


def merge(expectations: Iterable[Expectation], *, can_end: bool) -> Expectation:
    """One Expectation for several alternatives (optional arguments, options in any order)."""
    kinds: list[str] = []
    choices: list[str] = []
    hint = ""
    for e in expectations:
        for k in (e.kind, *e.also):
            if k not in kinds and k != "any":
                kinds.append(k)
        choices.extend(c for c in e.choices if c not in choices)
        hint = hint or e.hint
    if not kinds:
        return Expectation("any", can_end=can_end)
    # Completable words come first: after `diag A C valley` the options are the main answer
    # and an angle is also possible, whichever option happens to be declared first.
    kinds.sort(key=lambda k: k not in ("keyword", "command"))
    return Expectation(kinds[0], tuple(choices), tuple(kinds[1:]), can_end=can_end, hint=hint)


class Complete(Exception):
    """Raised in completion mode when parsing reaches the cursor: carries what may come next."""

    def __init__(self, expectation: Expectation):
        super().__init__(expectation.kind)
        self.expectation = expectation


def error_at(tok: Span, message: str) -> ParseError:
    return ParseError(message, column=tok.column, width=tok.width, subject=tok.text)


class Cursor:
    """The tokens after the command word, a read position, and the values bound so far.

    In completion mode running out of tokens is not an error: the element that wanted one
    raises Complete with what it expected, merged with what optional elements offered.
    """

    def __init__(
        self,
        tokens: Iterable[Span],
        *,
        command: str,
        example: str,
        reserved: frozenset[str],
        end_column: int,
        completing: bool = False,
    ):
        self.tokens = tuple(tokens)
        self.pos = 0
        self.roles = [""] * len(self.tokens)
        self.values: dict[str, Any] = {}
        self.cls: type | None = None  # set by a Branch; else the spec's class
        self.reserved = reserved
        self.end_column = end_column
        self.completing = completing
        self.pending: list[Expectation] = []
        # Who is asking for the missing piece, and an example of it: ('diag', 'diag A C'),
        # or ("'move'", 'move A') while inside an option.
        self.who: list[tuple[str, str]] = [(command, example)]

    def at_end(self) -> bool:
        return self.pos >= len(self.tokens)

    def peek(self) -> Span | None:
        return None if self.at_end() else self.tokens[self.pos]

    def take(self, role: str) -> Span:
        tok = self.tokens[self.pos]
        self.roles[self.pos] = role
        self.pos += 1
        return tok

    def offer(self, expectation: Expectation) -> None:
        """An optional element could start here, at the end of the input."""
        if self.completing:
            self.pending.append(expectation)

    def require(self, expectation: Expectation, needs: str) -> Span:
        """The next token, which something needs; at the end: Complete or 'X needs ...'."""
        if not self.at_end():
            return self.tokens[self.pos]
        if self.completing:
            raise Complete(merge([*self.pending, expectation], can_end=False))
        who, example = self.who[-1]
        raise ParseError(f"{who} needs {needs}, e.g. '{example}'", column=self.end_column)

    def consumed(self) -> list[Span]:
        return list(self.tokens[: self.pos])


class Element:
    """One piece of a command's arguments. Subclasses override what applies to them."""

    metavar = ""
    doc = ""

    def parse(self, cur: Cursor) -> None:
        raise NotImplementedError

    def render(self, obj: Any, reserved: frozenset[str]) -> list[str]:
        raise NotImplementedError

    def fields(self) -> tuple[str, ...]:
        return ()

    def accepts(self, tok: Span, cur: Cursor) -> bool:
        """Cheap look-ahead: does `tok` look meant for this element (so an Optional tries it)."""
        return True

    def expectation(self) -> Expectation:
        return Expectation("any")

    def usage(self) -> str:
        return self.metavar

    def usages(self) -> list[tuple[type | None, str]]:
        """Alternative usage texts, each with the class it produces (None: the spec's)."""
        return [(None, self.usage())]

    def words(self) -> set[str]:
        """Keywords this element introduces (they can never be point names)."""
        return set()

    def details(self) -> list[tuple[str, str]]:
        """(usage name, what it means) lines for help."""
        return [(self.usage(), self.doc)] if self.doc else []

    def classes(self) -> list[type]:
        return []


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

    def parse(self, cur):
        tok = cur.require(self.expectation(), self.needs)
        value = tok.value
        if tok.quoted and not value:
            raise error_at(tok, 'the path "" is empty')
        cur.values[self.field] = value
        cur.take("path")

    def render(self, obj, reserved):
        return [_path_text(getattr(obj, self.field))]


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


class Optional(Element):
    """The element, or nothing. It is tried when the next token looks meant for it; anything
    else is left for what follows (or reported as unexpected, with the usage)."""

    def __init__(self, element: Element):
        self.element = element

    def fields(self):
        return self.element.fields()

    def accepts(self, tok, cur):
        return self.element.accepts(tok, cur)

    def expectation(self):
        return self.element.expectation()

    def usage(self):
        return f"[{self.element.usage()}]"

    def words(self):
        return self.element.words()

    def details(self):
        return self.element.details()

    def parse(self, cur):
        if cur.at_end():
            cur.offer(self.element.expectation())
        elif self.element.accepts(cur.peek(), cur):
            self.element.parse(cur)

    def render(self, obj, reserved):
        # `is`, not `in (None, False)`: a value of 0 equals False but is given.
        if all(getattr(obj, f) is None or getattr(obj, f) is False for f in self.element.fields()):
            return []
        return self.element.render(obj, reserved)


class Seq(Element):
    """Elements one after another."""

    def __init__(self, *elements: Element):
        self.elements = elements

    def fields(self):
        return tuple(f for e in self.elements for f in e.fields())

    def parse(self, cur):
        for e in self.elements:
            e.parse(cur)

    def render(self, obj, reserved):
        return [w for e in self.elements for w in e.render(obj, reserved)]

    def expectation(self):
        return self.elements[0].expectation() if self.elements else Expectation("any")

    def usages(self):
        out = []
        for combo in product(*(e.usages() for e in self.elements)):
            cls = next((c for c, _ in combo if c is not None), None)
            out.append((cls, " ".join(t for _, t in combo if t)))
        return out or [(None, "")]

    def usage(self):
        return " | ".join(t for _, t in self.usages())

    def words(self):
        return set().union(*(e.words() for e in self.elements)) if self.elements else set()

    def details(self):
        return [d for e in self.elements for d in e.details()]

    def classes(self):
        return [c for e in self.elements for c in e.classes()]


@dataclass(frozen=True)
class Form:
    """One shape of a command chosen by a keyword (`point NAME on SEG T`): its class, its
    remaining arguments and an example for 'needs' messages."""

    cls: type
    elements: tuple[Element, ...]
    example: str

    @property
    def seq(self) -> Seq:
        return Seq(*self.elements)


class Branch(Element):
    """A keyword that picks which form (and dataclass) the rest of the line is."""

    def __init__(self, forms: dict[str, Form]):
        self.forms = forms

    def expectation(self):
        return Expectation("keyword", tuple(self.forms), hint="|".join(self.forms))

    def words(self):
        return set(self.forms).union(*(f.seq.words() for f in self.forms.values()))

    def fields(self):
        return tuple(f for form in self.forms.values() for f in form.seq.fields())

    def parse(self, cur):
        tok = cur.require(self.expectation(), or_list(self.forms))
        form = self.forms.get(tok.text)
        if form is None:
            raise error_at(
                tok,
                f"expected {or_list(self.forms)}, got {quote(tok.text)}" + did_you_mean(tok.text, self.forms),
            )
        cur.take("keyword")
        cur.cls = form.cls
        cur.who[-1] = (cur.who[-1][0], form.example)
        form.seq.parse(cur)

    def render(self, obj, reserved):
        for word, form in self.forms.items():
            if type(obj) is form.cls:
                return [word, *form.seq.render(obj, reserved)]
        raise ValueError(f"no form for {type(obj).__name__}")

    def usages(self):
        return [
            (form.cls, f"{word} {text}".strip())
            for word, form in self.forms.items()
            for _, text in form.seq.usages()
        ]

    def details(self):
        seen, out = set(), []
        for form in self.forms.values():
            for d in form.seq.details():
                if d not in seen:
                    seen.add(d)
                    out.append(d)
        return out

    def classes(self):
        return [form.cls for form in self.forms.values()]


# ---- options: words in any order, each at most once -------------------------------------------


class Opt:
    """One option inside Options. `key` names what a repeat conflicts with."""

    doc = ""

    def matches(self, tok: Span, cur: Cursor) -> bool:
        raise NotImplementedError

    def parse(self, cur: Cursor) -> None:
        raise NotImplementedError

    def render(self, obj: Any, reserved: frozenset[str]) -> list[str]:
        raise NotImplementedError

    def expectation(self) -> Expectation:
        raise NotImplementedError

    def usage(self) -> str:
        raise NotImplementedError

    def fields(self) -> tuple[str, ...]:
        raise NotImplementedError

    def words(self) -> set[str]:
        return set()

    def repeated(self, tok: Span, first: Span) -> ParseError:
        if tok.text == first.text:
            return error_at(tok, f"{quote(tok.text)} is given twice")
        return error_at(tok, f"{quote(tok.text)} conflicts with {quote(first.text)} given before")


class Choice(Opt):
    """One word of a group (`valley|mountain`), some with a follow-up (`flap [P]`)."""

    def __init__(
        self,
        field: str,
        words: tuple[str, ...],
        *,
        then: dict[str, Element] | None = None,
        metavar: str = "",
        doc: str = "",
    ):
        self.field, self.choices, self.then, self.metavar, self.doc = field, tuple(words), then or {}, metavar, doc

    def matches(self, tok, cur):
        return tok.text in self.choices

    def parse(self, cur):
        word = cur.take("keyword").text
        cur.values[self.field] = word
        if word in self.then:
            self.then[word].parse(cur)

    def render(self, obj, reserved):
        word = getattr(obj, self.field)
        if word is None:
            return []
        if word not in self.choices:
            raise ValueError(f"{self.field} must be one of {self.choices}, not {word!r}")
        return [word, *(self.then[word].render(obj, reserved) if word in self.then else [])]

    def expectation(self):
        return Expectation("keyword", self.choices, hint=self.usage())

    def usage(self):
        if self.metavar:
            return self.metavar
        return "|".join(f"{w} {self.then[w].usage()}" if w in self.then else w for w in self.choices)

    def fields(self):
        return (self.field, *(f for e in self.then.values() for f in e.fields()))

    def words(self):
        return set(self.choices)


class Flag(Opt):
    """A word that is there or not (`unfold`, `force`)."""

    def __init__(self, field: str, word: str, *, doc: str = ""):
        self.field, self.word, self.doc = field, word, doc

    def matches(self, tok, cur):
        return tok.text == self.word

    def parse(self, cur):
        cur.take("keyword")
        cur.values[self.field] = True

    def render(self, obj, reserved):
        return [self.word] if getattr(obj, self.field) else []

    def expectation(self):
        return Expectation("keyword", (self.word,), hint=self.word)

    def usage(self):
        return self.word

    def fields(self):
        return (self.field,)

    def words(self):
        return {self.word}


class Keyed(Opt):
    """A word followed by its value (`move P`, `scale K`)."""

    def __init__(self, word: str, element: Element, *, example: str, doc: str = ""):
        self.word, self.element, self.example, self.doc = word, element, example, doc

    def matches(self, tok, cur):
        return tok.text == self.word

    def parse(self, cur):
        cur.take("keyword")
        cur.who.append((f"'{self.word}'", self.example))
        try:
            self.element.parse(cur)
        finally:
            cur.who.pop()

    def render(self, obj, reserved):
        if all(getattr(obj, f) is None for f in self.element.fields()):
            return []
        return [self.word, *self.element.render(obj, reserved)]

    def expectation(self):
        return Expectation("keyword", (self.word,), hint=self.usage())

    def usage(self):
        return f"{self.word} {self.element.usage()}"

    def fields(self):
        return self.element.fields()

    def words(self):
        return {self.word} | self.element.words()


class Bare(Opt):
    """A value with no word in front, recognised by its look (the fold ANGLE)."""

    def __init__(self, element: Element, *, doc: str = ""):
        self.element, self.doc = element, doc

    def matches(self, tok, cur):
        return self.element.accepts(tok, cur)

    def parse(self, cur):
        self.element.parse(cur)

    def render(self, obj, reserved):
        if all(getattr(obj, f) is None for f in self.element.fields()):
            return []
        return self.element.render(obj, reserved)

    def expectation(self):
        return self.element.expectation()

    def usage(self):
        return self.element.usage()

    def fields(self):
        return self.element.fields()

    def repeated(self, tok, first):
        return error_at(tok, f"a second {self.element.usage()} {quote(tok.text)}; {quote(first.text)} was given before")


class Options(Element):
    """Options in any order, each at most once, printed back in declaration order. Binds its
    fields on the command, or on a value of class `into` stored in the command's `field`.
    It reads to the end of the line, so it is always the last element."""

    def __init__(
        self,
        *options: Opt,
        noun: str,
        into: type | None = None,
        field: str | None = None,
        metavar: str = "",
        doc: str = "",
    ):
        self.options, self.noun, self.into, self.field, self.metavar, self.doc = options, noun, into, field, metavar, doc

    def fields(self):
        if self.into is not None:
            return (self.field,)
        return tuple(f for o in self.options for f in o.fields())

    def usage(self):
        if self.metavar:
            return f"[{self.metavar}]"
        return " ".join(f"[{o.usage()}]" for o in self.options)

    def expectation(self):
        return merge((o.expectation() for o in self.options), can_end=True)

    def words(self):
        return set().union(*(o.words() for o in self.options))

    def details(self):
        return [(o.usage(), o.doc) for o in self.options if o.doc]

    def parse(self, cur):
        outer = cur.values
        if self.into is not None:
            cur.values = {}
        used: dict[int, Span] = {}
        try:
            while not cur.at_end():
                tok = cur.peek()
                index = next((i for i, o in enumerate(self.options) if o.matches(tok, cur)), None)
                if index is None:
                    raise self._unknown(tok)
                if index in used:
                    raise self.options[index].repeated(tok, used[index])
                used[index] = tok
                self.options[index].parse(cur)
            for i, o in enumerate(self.options):
                if i not in used:
                    cur.offer(o.expectation())
            if self.into is not None:
                outer[self.field] = self.into(**cur.values)
        finally:
            cur.values = outer

    def _unknown(self, tok: Span) -> ParseError:
        words = sorted(set().union(*(o.words() for o in self.options)))
        valid = ", ".join(o.usage() for o in self.options)
        return error_at(
            tok, f"unknown {self.noun} {quote(tok.text)}{did_you_mean(tok.text, words)} (valid: {valid})"
        )

    def render(self, obj, reserved):
        target = getattr(obj, self.field) if self.into is not None else obj
        return [w for o in self.options for w in o.render(target, reserved)]
