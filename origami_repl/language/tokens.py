"""Split one typed line into tokens: bare words, "quoted paths" and a trailing # comment.

Columns are 1-based character positions in the line exactly as given, so an error can put a
caret under the offending token. Nothing here knows which command a token belongs to.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass

from ..errors import ParseError
from .messages import quote

# A line longer than this is refused before it is looked at (error at column MAX + 1): long
# enough for any real command with a quoted path, short enough that nothing downstream has to
# think about pathological input.
MAX_LINE_LENGTH = 1000

# A point name is one letter then optional digits, so a run of names like `E1F2` splits one way.
POINT_NAME = re.compile(r"[A-Za-z][0-9]*")
_POINT_RUN = re.compile(r"(?:[A-Za-z][0-9]*)+")


@dataclass(frozen=True)
class Span:
    """One token as typed: its text (quotes included), 1-based column, width, and the role the
    parser gave it ('command', 'point', 'pair', 'number', 'keyword', 'path', 'colour'), if any."""

    text: str
    column: int
    width: int
    role: str = ""

    @property
    def end(self) -> int:
        """The column just after the token."""
        return self.column + self.width

    @property
    def quoted(self) -> bool:
        return len(self.text) >= 2 and self.text[0] == '"' and self.text[-1] == '"'

    @property
    def value(self) -> str:
        """The text with surrounding quotes removed."""
        return self.text[1:-1] if self.quoted else self.text


@dataclass(frozen=True)
class Lexed:
    """A line split into tokens; `comment` is the text after '#' (None when there is no '#')."""

    tokens: tuple[Span, ...]
    comment: str | None = None


def split_names(text: str) -> list[str] | None:
    """['E1', 'F2'] for 'E1F2'; None unless the whole text is a run of point names."""
    if not _POINT_RUN.fullmatch(text):
        return None
    return POINT_NAME.findall(text)


def is_point_name(text: str) -> bool:
    return POINT_NAME.fullmatch(text) is not None


def check_characters(line: str) -> None:
    """Refuse control characters (except tab) and lone surrogates anywhere, comments included:
    they are invisible at the prompt and a saved session would carry them into a terminal."""
    for i, c in enumerate(line):
        if c != "\t" and unicodedata.category(c) in ("Cc", "Cs"):
            raise ParseError(
                f"control character U+{ord(c):04X} is not allowed in a command line",
                column=i + 1,
                subject=c,
            )


def lex(line: str, *, lenient: bool = False) -> Lexed:
    """Tokens of `line`. Strict mode raises ParseError at the first bad character or quote;
    lenient mode (for completion of half-typed lines) never raises and treats odd quotes as
    ordinary characters, an unterminated quote as running to the end of the line."""
    if not lenient:
        check_characters(line)
    tokens: list[Span] = []
    i, n = 0, len(line)
    while i < n:
        c = line[i]
        if c.isspace():
            i += 1
            continue
        if c == "#":
            return Lexed(tuple(tokens), line[i + 1 :])
        start = i
        if c == '"':
            close = line.find('"', i + 1)
            if close < 0:
                if lenient:
                    tokens.append(Span(line[i:], i + 1, n - i))
                    break
                raise ParseError(
                    'unterminated quote: a quoted path needs a closing "',
                    column=i + 1,
                    width=n - i,
                )
            i = close + 1
            if i < n and not line[i].isspace() and line[i] != "#":
                if not lenient:
                    raise ParseError(
                        f"expected a space after the closing quote, got {quote(line[i])}",
                        column=i + 1,
                    )
                i = _run_end(line, i, stop_at_quote=False)
        else:
            i = _run_end(line, i, stop_at_quote=not lenient)
            if i < n and line[i] == '"':
                raise ParseError(
                    f"unexpected '\"' inside {quote(line[start:i])}; "
                    'quote the whole path, e.g. "my file.ori"',
                    column=i + 1,
                )
        tokens.append(Span(line[start:i], start + 1, i - start))
    return Lexed(tuple(tokens))


def _run_end(line: str, i: int, *, stop_at_quote: bool) -> int:
    """Index just after a bare word starting at i: it ends at whitespace or a comment."""
    n = len(line)
    while i < n and not line[i].isspace() and line[i] != "#":
        if stop_at_quote and line[i] == '"':
            break
        i += 1
    return i
