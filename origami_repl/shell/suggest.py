"""What to suggest at the cursor: the pure function under the REPL's completer.

The language's expected_at says what kind of word may come next (it runs the parser's own
grammar, so completion never disagrees with parsing); this module turns that into words for
the document at hand: command names, option keywords, the point names that exist right now,
colour names and file paths. Numbers get no suggestions: any number is as good as another.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

from ..display.palette import NAMED_COLOURS
from ..document import Document
from ..language import COMMANDS, Expectation, expected_at

# A run of point names being typed, the last perhaps half done: 'E1F' -> ('E1', 'F').
_RUN_HEAD = re.compile(r"^((?:[A-Za-z][0-9]*)*?)([A-Za-z][0-9]*)$")
# Session files are what `load` and `save` read and write; other files only clutter the menu.
_SESSION_COMMANDS = ("load", "save")
_SESSION_SUFFIX = ".ori"


@dataclass(frozen=True)
class Suggestion:
    """A word that replaces the `prefix` before the cursor. kind: command, keyword, point,
    colour or path; meta: a few words shown beside it in the menu."""

    text: str
    kind: str
    meta: str = ""
    display: str | None = None


def completions_for(document: Document, text_before_cursor: str, base_dir: Path | None = None) -> list[str]:
    """The words that may replace the partial word before the cursor, best first.

    base_dir is where relative paths start (default: the current folder)."""
    return [s.text for s in suggestions(document, text_before_cursor, base_dir)[1]]


def suggestions(document: Document, text_before_cursor: str,
                base_dir: Path | None = None) -> tuple[str, list[Suggestion]]:
    """(the prefix being replaced, the suggestions) for the text before the cursor."""
    e = expected_at(text_before_cursor)
    kinds = (e.kind, *e.also)
    found: list[Suggestion] = []
    if e.kind == "command":
        found += [Suggestion(n, "command", _summary(n)) for n in e.matching()]
    elif e.choices:
        # Keywords lead whenever they are possible at all (see language.grammar.merge).
        words = _formats_by_path(text_before_cursor, e.matching()) if e.command == "export" else e.matching()
        found += [Suggestion(w, "keyword", _keyword_meta(e)) for w in words]
    if "point" in kinds:
        found += _points(document, e)
    if "colour" in kinds:
        found += [Suggestion(n, "colour", "colour") for n in NAMED_COLOURS if n.startswith(e.prefix)]
    if "path" in kinds:
        found += _paths(e.prefix, Path.cwd() if base_dir is None else Path(base_dir), e.command)
    seen: set[str] = set()
    unique = []
    for s in found:
        if s.text not in seen:
            seen.add(s.text)
            unique.append(s)
    return e.prefix, unique


def _formats_by_path(text_before_cursor: str, words: list[str]) -> list[str]:
    """`export anim.gif ` offers gif before png: the format the typed path's suffix asks for
    comes first (the others stay, as they may still be meant)."""
    from ..exporting import SUFFIX_FORMATS
    from ..language.tokens import lex

    tokens = lex(text_before_cursor, lenient=True).tokens
    if len(tokens) < 2:
        return list(words)
    wanted = SUFFIX_FORMATS.get(Path(tokens[1].value if isinstance(tokens[1].value, str) else tokens[1].text).suffix.lower())
    return sorted(words, key=lambda w: w != wanted)


def _summary(name: str) -> str:
    spec = COMMANDS.get(name)
    return spec.summary if spec else ""


def _keyword_meta(e: Expectation) -> str:
    return f"{e.command} option" if e.command else "option"


def name_order(name: str):
    """A, A1, A2, A10, B, ...: letters first, then the number after them as a number."""
    digits = name[1:]
    return (name[:1].upper(), name[:1].islower(), int(digits) if digits.isdigit() else -1, name)


def _points(document: Document, e: Expectation) -> list[Suggestion]:
    names = sorted(document.points, key=name_order)
    if e.hint == "NAME":
        # A new point's name: an existing one would be refused, so offer a free one instead.
        fresh = fresh_name(names, e.prefix)
        return [Suggestion(fresh, "point", "new point")] if fresh else []
    if not e.prefix:
        return [Suggestion(n, "point", _where(document, n)) for n in names]
    m = _RUN_HEAD.match(e.prefix)
    if m is None:
        return []
    # Segments are often typed joined (`EF`): complete the last name of the run.
    head, last = m.groups()
    return [Suggestion(head + n, "point", _where(document, n), display=n) for n in names if n.startswith(last)]


def _where(document: Document, name: str) -> str:
    p = document.points[name]
    return f"point ({p.u:g}, {p.v:g})"


def fresh_name(existing: Iterable[str], prefix: str = "") -> str | None:
    """A point name not in `existing`: the prefix itself if free, else the prefix's letter
    with the smallest free number; with no prefix, the first free capital letter."""
    taken = set(existing)
    if not prefix:
        for letter in "ABCDEFGHIJKLMNOPQRSTUVWXYZ":
            if letter not in taken:
                return letter
        prefix = "P"
    if not re.fullmatch(r"[A-Za-z][0-9]*", prefix):
        return None
    if prefix not in taken:
        return prefix
    n = 1
    while f"{prefix[0]}{n}" in taken:
        n += 1
    return f"{prefix[0]}{n}"


def _needs_quotes(path_text: str) -> bool:
    # The lexer splits words at spaces and starts a comment at '#'.
    return any(c.isspace() or c == "#" for c in path_text)


def _paths(prefix: str, base_dir: Path, command: str | None) -> list[Suggestion]:
    """File names completing `prefix` (maybe an opened quote), through prompt_toolkit's
    PathCompleter so '~', folders and relative paths behave as in other prompt_toolkit tools."""
    from prompt_toolkit.completion import CompleteEvent, PathCompleter
    from prompt_toolkit.document import Document as TextDocument

    quoted = prefix.startswith('"')
    inner = prefix[1:] if quoted else prefix
    if quoted and inner.endswith('"'):
        return []  # the path is closed; nothing to add to it

    def resolve(text: str) -> str:
        return os.path.join(str(base_dir), os.path.expanduser(text))

    def wanted(full_name: str) -> bool:
        return command not in _SESSION_COMMANDS or os.path.isdir(full_name) or full_name.endswith(_SESSION_SUFFIX)

    completer = PathCompleter(expanduser=True, get_paths=lambda: [str(base_dir)], file_filter=wanted)
    typed_name = os.path.basename(inner)
    out = []
    for c in completer.get_completions(TextDocument(inner, len(inner)), CompleteEvent(completion_requested=True)):
        full = inner[: len(inner) + c.start_position] + c.text
        name = os.path.basename(full)
        if name.startswith(".") and not typed_name.startswith("."):
            continue  # hidden files only when asked for, as ls does
        is_dir = os.path.isdir(resolve(full))
        if is_dir:
            full += "/"  # so the next Tab goes on into the folder
        if quoted or _needs_quotes(full):
            full = '"' + full + ("" if is_dir else '"')
        out.append(Suggestion(full, "path", "folder" if is_dir else "file", display=name + ("/" if is_dir else "")))
    out.sort(key=lambda s: (s.meta != "folder", s.text))
    return out
