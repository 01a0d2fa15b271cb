"""Syntax highlighting of a typed line, as (style class, text) fragments: a pure function.

A line that parses is coloured by the roles the parser gave its tokens. A line that does not
(yet) parse is coloured up to the parse error by asking expected_at what each token's position
wanted, and the token the ParseError points at is shown as an error, unless it is the word
being typed and could still become right (`dia` on its way to `diag`): red while typing a
correct word would be noise. Point names the model does not have are marked too, so a fold
that would be refused shows before Enter.
"""

from __future__ import annotations

import re
from collections.abc import Collection

from ..errors import ParseError
from ..language import New, PointBisect, PointCross, PointSquare, PointMid, PointOn, expected_at, lookup, parse_line
from ..language.tokens import Span, lex, split_names

# Style class names; the REPL's style gives each a colour (widgets.STYLE).
COMMAND, KEYWORD, POINT, UNKNOWN_POINT = "command", "keyword", "point", "point.unknown"
NUMBER, PATH, COLOUR, COMMENT, ERROR = "number", "path", "colour", "comment", "error"

_ROLE_STYLE = {"command": COMMAND, "keyword": KEYWORD, "point": POINT, "pair": POINT,
               "number": NUMBER, "path": PATH, "colour": COLOUR}
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:/\d+)?")
_NUMBER_SO_FAR = re.compile(r"[-+]?\d*(?:\.\d*)?(?:/\d*)?")


def highlight(line: str, points: Collection[str] | None = None) -> list[tuple[str, str]]:
    """Fragments covering `line` exactly; style '' for spaces and unclassified text.

    points: the names that exist now (None: don't mark unknown points)."""
    styles = [""] * len(line)
    lexed = lex(line, lenient=True)
    try:
        command = parse_line(line)
        error = None
    except ParseError as e:
        command, error = None, e
    if command is not None:
        defined = _defining_spans(command)
        for k, span in enumerate(command.spans):
            if span.role in ("point", "pair") and points is not None and k not in defined:
                _paint_points(styles, span, points)
            else:
                _paint(styles, span.column, span.width, _ROLE_STYLE.get(span.role, ""))
    elif error is not None:
        _paint_before_error(styles, line, lexed.tokens, error, points)
    if lexed.comment is not None:
        start = len(line) - len(lexed.comment) - 1
        _paint(styles, start + 1, len(line) - start, COMMENT)
    return _fragments(line, styles)


def _defining_spans(command) -> set[int]:
    """Indexes of spans naming points that the command creates (not ones it uses)."""
    if isinstance(command, New):
        return {k for k, s in enumerate(command.spans) if s.role == "point"}
    if isinstance(command, (PointOn, PointMid, PointCross, PointBisect, PointSquare)):
        return {1}
    return set()


def _paint_before_error(styles, line, tokens, error: ParseError, points) -> None:
    bad_start = error.column - 1
    for k, tok in enumerate(tokens):
        if tok.column - 1 >= bad_start:
            break
        if k == 0:
            _paint(styles, tok.column, tok.width, COMMAND if lookup(tok.text) else "")
            continue
        e = expected_at(line, tok.column - 1)
        if tok.text in e.choices:
            style = KEYWORD
        elif e.accepts("point") and split_names(tok.text):
            if points is not None and e.hint != "NAME" and e.command != "new":
                _paint_points(styles, tok, points)
                continue
            style = POINT
        elif e.accepts("number") and _NUMBER.fullmatch(tok.text):
            style = NUMBER
        elif e.accepts("path"):
            style = PATH
        elif e.accepts("colour"):
            style = COLOUR
        else:
            style = ""
        _paint(styles, tok.column, tok.width, style)
    if not _still_typing(line, tokens, error):
        _paint(styles, error.column, error.width, ERROR)


def _still_typing(line: str, tokens, error: ParseError) -> bool:
    """The error is at the last word, the cursor is (likely) at its end and the word can still
    grow into something valid: a command or keyword prefix, or a number half typed."""
    if not tokens or line != line.rstrip():
        return False
    last = tokens[-1]
    if last.column != error.column or last.end != len(line) + 1:
        return False
    e = expected_at(line)
    if e.prefix != last.text:
        return False
    if e.matching():
        return True
    return e.accepts("number") and bool(_NUMBER_SO_FAR.fullmatch(last.text)) and not _NUMBER.fullmatch(last.text)


def _paint_points(styles, span: Span, points: Collection[str]) -> None:
    names = split_names(span.text) or [span.text]
    column = span.column
    for name in names:
        _paint(styles, column, len(name), POINT if name in points else UNKNOWN_POINT)
        column += len(name)


def _paint(styles: list[str], column: int, width: int, style: str) -> None:
    for i in range(max(0, column - 1), min(len(styles), column - 1 + width)):
        styles[i] = style


def _fragments(line: str, styles: list[str]) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    for ch, style in zip(line, styles):
        cls = f"class:{style}" if style else ""
        if out and out[-1][0] == cls:
            out[-1] = (cls, out[-1][1] + ch)
        else:
            out.append((cls, ch))
    return out
