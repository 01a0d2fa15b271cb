"""What may be typed at the cursor: the pure function a prompt completer wraps.

It runs the same grammar as the parser over the complete tokens before the cursor, in a mode
where reaching the end reports what was expected instead of failing, so completion can never
disagree with parsing.
"""

from __future__ import annotations

from dataclasses import replace

from ..errors import ParseError
from .grammar import Complete, Cursor, Expectation, merge
from .registry import RESERVED_WORDS, command_names, lookup
from .tokens import MAX_LINE_LENGTH, lex

_NOTHING = Expectation("any")


def expected_at(line_text: str, cursor_column: int | None = None) -> Expectation:
    """What may be typed at the cursor of a (possibly half-typed or invalid) line. The cursor
    is the number of characters before it, as prompt_toolkit's cursor_position_col (default:
    end of line); text after it is ignored. A line that cannot be read (not a string, a cursor
    that is not a number, a ParseError of the lexer or grammar) gives kind 'any'; any other
    error is a bug of the grammar and is raised, not hidden."""
    try:
        return _expected_at(line_text, cursor_column)
    except ParseError:  # the grammar's own word for a line it cannot read
        return _NOTHING


def _expected_at(line_text: str, cursor_column: int | None) -> Expectation:
    if not isinstance(line_text, str):
        return _NOTHING
    if cursor_column is None:
        n = len(line_text)
    else:
        try:
            n = max(0, min(int(cursor_column), len(line_text)))
        except (TypeError, ValueError, OverflowError):  # not a number, nan, infinite
            return _NOTHING
    before = line_text[:n]
    if len(before) > MAX_LINE_LENGTH:
        return _NOTHING
    lexed = lex(before, lenient=True)
    if lexed.comment is not None:
        return _NOTHING
    tokens = list(lexed.tokens)
    prefix = ""
    if tokens and tokens[-1].end == len(before) + 1:  # the cursor touches the last token
        prefix = tokens.pop().text
    if not tokens:
        return Expectation("command", tuple(command_names()), prefix=prefix, hint="COMMAND")
    spec = lookup(tokens[0].text)
    if spec is None:
        return _NOTHING
    cur = Cursor(
        tokens[1:],
        command=spec.name,
        example=spec.example,
        reserved=RESERVED_WORDS,
        end_column=tokens[-1].end,
        completing=True,
    )
    try:
        spec.grammar.parse(cur)
    except Complete as done:
        return replace(done.expectation, prefix=prefix, command=spec.name)
    except ParseError:
        return replace(_NOTHING, command=spec.name)
    if not cur.at_end():
        return replace(_NOTHING, command=spec.name)
    return replace(merge(cur.pending, can_end=True), prefix=prefix, command=spec.name)
