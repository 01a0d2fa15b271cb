"""The command language: tokens, the command table, parsing, printing, completion, sessions.

Everything a person types at the prompt or writes in a session file goes through here. The
command table (command_table.py, its machinery in registry.py) is the single source for parsing,
printing, help, completion and dispatch.
"""

from . import command_table as _command_table  # noqa: F401  (registers the language's commands)

from .commands import (
    DEFAULT_ANGLE,
    DEFAULT_COUNT,
    DEFAULT_SCOPE,
    DEFAULT_SENSE,
    Check,
    Colors,
    Collapse,
    Command,
    Compound,
    CreaseClause,
    Creases,
    DriveClause,
    Diag,
    Export,
    Fit,
    Construction,
    Flip,
    Fold,
    FoldOptions,
    Frames,
    Help,
    Interp,
    Load,
    New,
    Outlines,
    Parallel,
    Petal,
    Play,
    PointBisect,
    PointCross,
    PointFold,
    PointMid,
    PointOn,
    PointSquare,
    Points,
    Preview,
    Quit,
    Rabbit,
    Redo,
    Reverse,
    Rotate,
    Save,
    Squash,
    Show,
    Steps,
    Turn,
    Undo,
    Unfold,
    View,
)
from .completion import expected_at
from .grammar import Expectation
from .messages import format_error, suggest_name
from .numeric import TypedNumber
from .parser import parse_line, parse_with_comment, span_of, to_text
from .registry import COMMANDS, RESERVED_WORDS, CommandSpec, command_names, lookup, spec_of
from .session_text import MAX_LINE_LENGTH, MAX_SESSION_LINES, SessionLine, parse_session, render_session
from .tokens import Span

from types import ModuleType as _Module

__all__ = sorted(n for n, v in list(globals().items()) if not n.startswith("_") and not isinstance(v, _Module))
