"""A new command is one declaration (issue 15).

This module adds `book [valley|mountain]` (fold the sheet in half like a book, the right edge
onto the left) to the language with one CommandSpec beside its dataclass, and nothing else:
then it parses, prints, completes, has help, and runs at the prompt, in a session file and
through the API, with undo, as the built-in commands do.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from prompt_toolkit.completion import CompleteEvent
from prompt_toolkit.document import Document as TextDocument

from origami_repl import Origami
from origami_repl.language import Command, FoldOptions, parse_line, to_text
from origami_repl.language.apply import add_step, fold_spec
from origami_repl.language.grammar import Keyword, Optional
from origami_repl.language.interpreter import Interpreter
from origami_repl.language.registry import CommandSpec, register, unregister
from origami_repl.paper.folds import basic_fold
from origami_repl.shell.widgets import OrigamiCompleter

from conftest import drive, typed


@dataclass(frozen=True)
class Book(Command):
    sense: str | None = None


def _book(doc, cmd: Book, line: str):
    spec = fold_spec("diag", "B", "A", FoldOptions(sense=cmd.sense))  # B onto A: the right half over
    return add_step(doc, basic_fold(doc.sheet, doc.points, spec, doc.settings.frames, cmd.to_text()), line)


BOOK = CommandSpec(
    "book",
    "Fold the sheet in half like a book, the right edge onto the left.",
    "Folds corner B onto corner A along the vertical midline.\nExample: book mountain",
    "book",
    Book,
    (Optional(Keyword("sense", ("valley", "mountain"), doc="valley (default) or mountain")),),
    effect=_book,
    shows=True,
)


@pytest.fixture
def book():
    register(BOOK)
    yield BOOK
    unregister("book")


def _corner_b(it_or_api) -> np.ndarray:
    from origami_repl.paper.points import lookup, position
    from origami_repl.timeline import positions_at, resolve

    doc = it_or_api.document
    mesh, pos, _ = positions_at(doc, resolve(doc, None, None))
    return position(mesh, lookup(doc.points, "B"), pos)


def test_it_parses_prints_and_has_help(book):
    assert parse_line("book mountain") == Book(sense="mountain")
    assert to_text(Book()) == "book"
    out = Interpreter().run_line("help book").text
    assert "like a book" in out and "book mountain" in out
    assert "book" in Interpreter().run_line("help").text


def test_it_runs_at_the_prompt_with_completion_and_undo(book, environ):
    it = Interpreter()
    rc, out = drive(typed("book", "undo", "book mountain"), environ, interpreter=it)
    assert rc == 0 and "undid 1 command" in out
    assert len(it.document.steps) == 1 and it.document.lines[-1] == "book mountain"
    # Corner B (lower right) lands on corner A (lower left, the origin).
    size = it.document.sheet.size
    assert np.allclose(_corner_b(it), [0, 0, 0], atol=1e-9 * size)
    completer = OrigamiCompleter(lambda: it.document, lambda: it.base_dir)
    assert "book" in [c.text for c in completer.get_completions(TextDocument("bo"), CompleteEvent())]
    assert [c.text for c in completer.get_completions(TextDocument("book "), CompleteEvent())] == ["valley", "mountain"]


def test_it_runs_in_a_session_file(book, tmp_path):
    session = tmp_path / "book.ori"
    session.write_text("# half like a book\nbook\n")
    doc = Interpreter(base_dir=tmp_path).load_file(session)
    assert len(doc.steps) == 1 and doc.steps[0].text == "book"


def test_it_runs_through_the_api(book):
    o = Origami().run("book")
    assert o.steps == 1
    assert np.allclose(o.point("B"), o.point("A"), atol=1e-9)


def test_without_its_declaration_it_is_unknown():
    from origami_repl.errors import ParseError

    with pytest.raises(ParseError, match="unknown command 'book'"):
        parse_line("book")
