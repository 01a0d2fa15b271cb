"""Text to command and back: parse_line, to_text, and where a point name was typed.

parse_line never checks point names against a model and never fills in defaults; it only says
whether the line is a well-formed command, and if not, which token is wrong and why.
"""

from __future__ import annotations

from dataclasses import replace

from ..errors import ParseError
from .commands import Command
from .grammar import Cursor, error_at
from .messages import quote
from .registry import RESERVED_WORDS, lookup, spec_of, unknown_command
from .tokens import MAX_LINE_LENGTH, Lexed, lex, split_names

# How much of the line an "unexpected 'x' after ..." message repeats.
_AFTER_LIMIT = 40


def parse_with_comment(text: str) -> tuple[Command | None, str | None]:
    """(command or None, comment or None) for one line; the comment is the text after '#',
    without surrounding spaces. Raises ParseError like parse_line."""
    if not isinstance(text, str):
        raise TypeError(f"a line of text is a str, not {type(text).__name__}")
    if len(text) > MAX_LINE_LENGTH:
        raise ParseError(
            f"the line is longer than {MAX_LINE_LENGTH} characters",
            column=MAX_LINE_LENGTH + 1,
            width=len(text) - MAX_LINE_LENGTH,
        )
    lexed = lex(text)
    comment = None if lexed.comment is None else lexed.comment.strip()
    if not lexed.tokens:
        return None, comment
    return _command(lexed), comment


def parse_line(text: str) -> Command | None:
    """The command on one line; None for a blank or comment-only line. A trailing comment is
    allowed and dropped. Raises ParseError (1-based column and width of the bad token)."""
    return parse_with_comment(text)[0]


def _command(lexed: Lexed) -> Command:
    head, *rest = lexed.tokens
    spec = lookup(head.text)
    if spec is None:
        raise unknown_command(head)
    cur = Cursor(
        rest,
        command=spec.name,
        example=spec.example,
        reserved=RESERVED_WORDS,
        end_column=lexed.tokens[-1].end,
    )
    spec.grammar.parse(cur)
    if not cur.at_end():
        tok = cur.peek()
        before = " ".join(t.text for t in (head, *cur.consumed()))
        if len(before) > _AFTER_LIMIT:
            before = "\u2026" + before[-_AFTER_LIMIT:]
        why = f"{spec.name} takes no arguments" if not spec.takes_arguments else f"usage: {spec.usage_for(cur.cls)}"
        raise error_at(tok, f"unexpected {quote(tok.text)} after '{before}' ({why})")
    cls = cur.cls or spec.cls
    spans = (replace(head, role="command"), *(replace(t, role=r) for t, r in zip(cur.tokens, cur.roles)))
    return cls(**cur.values, spans=spans)


def to_text(command: Command) -> str:
    """The canonical line: single spaces, options in a fixed order, numbers as typed, segments
    joined when both names are single letters (`EF`), pairs apart (`A C`)."""
    spec = spec_of(command)
    return " ".join([spec.name, *spec.grammar.render(command, RESERVED_WORDS)])


def span_of(command: Command, point_name: str, occurrence: int = 1) -> tuple[int, int] | None:
    """(column, width) where `point_name` was typed (the `occurrence`-th time, or the last time
    if fewer) in the line `command` was parsed from; inside a joined token like `AB`, B is at the
    token's column + 1. None if the name is not in the line (or the command was built, not parsed)."""
    found = []
    for span in command.spans:
        if span.role == "point" and span.text == point_name:
            found.append((span.column, span.width))
        if span.role == "pair":
            offset = 0
            for name in split_names(span.text) or ():
                if name == point_name:
                    found.append((span.column + offset, len(name)))
                offset += len(name)
    return found[min(occurrence, len(found)) - 1] if found else None
