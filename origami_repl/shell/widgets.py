"""The prompt_toolkit pieces of the REPL, each a thin wrapper over a pure function.

OrigamiCompleter wraps suggest.suggestions, OrigamiLexer wraps highlight.highlight, and
toolbar() wraps status.toolbar_text; all three read the interpreter's current document through a
callable, so they follow undo, load and new without being rebuilt. Only the REPL imports this.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from prompt_toolkit.application.current import get_app
from prompt_toolkit.completion import CompleteEvent, Completer, Completion
from prompt_toolkit.document import Document as TextDocument
from prompt_toolkit.lexers import Lexer
from prompt_toolkit.styles import Style

from ..document import Document
from .highlight import highlight
from .status import Status, toolbar_text
from .suggest import suggestions

# Plain ANSI colour names, so the terminal's own theme decides the exact shades.
STYLE = Style.from_dict(
    {
        "prompt": "bold",
        "command": "ansiblue bold",
        "keyword": "ansimagenta",
        "point": "ansigreen bold",
        "point.unknown": "ansiyellow underline",
        "number": "ansicyan",
        "path": "ansiyellow",
        "colour": "ansiyellow",
        "comment": "ansibrightblack italic",
        "error": "ansired bold underline",
        "bottom-toolbar": "reverse",
        "bottom-toolbar.stretched": "reverse ansired",
    }
)

# A last step whose frames change a distance by more than this stretched the paper.
STRETCHED = 1e-6


class OrigamiCompleter(Completer):
    def __init__(self, document: Callable[[], Document], base_dir: Callable[[], Path]):
        self.document = document
        self.base_dir = base_dir

    def get_completions(self, document: TextDocument, complete_event: CompleteEvent):
        prefix, found = suggestions(self.document(), document.text_before_cursor, self.base_dir())
        for s in found:
            yield Completion(s.text, start_position=-len(prefix), display=s.display or s.text, display_meta=s.meta)


class OrigamiLexer(Lexer):
    def __init__(self, points: Callable[[], object]):
        self.points = points

    def lex_document(self, document: TextDocument):
        lines = document.lines
        points = self.points()

        def get_line(n: int):
            return highlight(lines[n], points) if 0 <= n < len(lines) else []

        return get_line


def toolbar(status: Status, document: Callable[[], Document]) -> Callable[[], list]:
    """The bottom_toolbar callable: status and hint, red when the last step stretched the paper."""

    def text():
        app = get_app()
        doc = document()
        width = app.output.get_size().columns
        line = toolbar_text(status, doc, app.current_buffer.document.text_before_cursor, width)
        err = status.isometry_error(doc)
        style = "class:bottom-toolbar.stretched" if err is not None and err > STRETCHED else ""
        return [(style, line)]

    return text
