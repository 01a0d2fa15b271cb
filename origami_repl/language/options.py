"""Options: words in any order, each at most once, printed back in a fixed order.

Choice (`valley|mountain`, `all|flap [P]`), Flag (`unfold`), Keyed (`move P`, `scale K`) and
Bare (a value recognised by its look, the fold ANGLE) are collected by one Options element.
"""

from __future__ import annotations

from typing import Any

from ..errors import ParseError
from .cursor import Cursor, Element, Expectation, error_at, merge
from .messages import did_you_mean, quote
from .tokens import Span


class Opt:
    """One option inside Options: how to recognise its first token, parse, print and offer it.
    A second use of the same Opt (a repeat, or the other word of a Choice) is an error."""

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
