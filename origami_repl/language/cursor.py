"""The core of the argument grammar: the Cursor that elements read tokens from, the Element
interface every argument kind implements, and the Expectation completion reports.

Each element knows four things about its piece of a line: how to parse it from tokens (with the
error a person should see), how to print it back canonically, how to write it in a usage line,
and what may be typed at its first token. Parsing and completion run the very same code; in
completion mode running out of tokens reports what was wanted instead of failing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

from ..errors import ParseError
from .tokens import Span

KINDS = ("command", "keyword", "point", "number", "path", "colour", "any")


@dataclass(frozen=True)
class Expectation:
    """What may be typed at a position of a line: the pure answer a completer wraps.

    kind:    the main thing expected, one of KINDS; 'any' when nothing specific can be
             suggested (an invalid line, a comment, or nothing more after a complete command;
             see can_end).
    choices: keywords (or command names) valid here, unfiltered; see matching().
    also:    other kinds also valid here, e.g. ('number',) where a fold angle may follow.
    prefix:  the part of the token before the cursor ('' after a space).
    can_end: the whole tokens before the cursor already make a complete command.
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
