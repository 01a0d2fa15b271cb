"""Combinators that arrange other elements: Optional, Seq, and Branch (a keyword that picks
which form, and which dataclass, the rest of the line is)."""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product

from .cursor import Element, Expectation, error_at
from .messages import did_you_mean, or_list, quote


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
