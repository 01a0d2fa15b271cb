"""Session files: a text file of commands, one a line, with comments and blank lines.

parse_session refuses a file at its first bad line with FILE:LINE:COL, so a person can open the
file at the right place; render_session writes lines back exactly (comments, blank lines and
spacing as they were), so load then save changes nothing.
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass

from ..errors import ParseError, ReadError, SessionFileError, UnknownCommandError
from .commands import Command
from .parser import parse_with_comment, to_text
from .tokens import MAX_LINE_LENGTH

# A session is typed by a person; 20000 lines is far beyond any model and bounds replay time.
MAX_SESSION_LINES = 20000
# The most bytes a session can hold: every line at its longest, each character four UTF-8 bytes,
# a line break (CR LF) after each, and a byte-order mark. Reading stops one byte past it.
MAX_SESSION_BYTES = MAX_SESSION_LINES * (4 * MAX_LINE_LENGTH + 2) + 3

__all__ = ["MAX_LINE_LENGTH", "MAX_SESSION_BYTES", "MAX_SESSION_LINES", "SessionLine", "parse_session",
           "read_session_file", "render_session"]

_BOM = "\ufeff"


@dataclass(frozen=True)
class SessionLine:
    """One line of a session file: its 1-based number, its text as written (no line break),
    its command (None for blank and comment-only lines) and its comment (text after '#')."""

    number: int
    text: str
    command: Command | None = None
    comment: str | None = None

    @classmethod
    def from_command(cls, number: int, command: Command, comment: str | None = None) -> "SessionLine":
        """A line for a command typed at the prompt, in canonical spelling."""
        text = to_text(command)
        if comment is not None:
            text += f"  # {comment}" if comment else "  #"
        return cls(number, text, command, comment)


def read_session_file(path, name: str | None = None) -> bytes:
    """The bytes of a session file, read only from a regular file and only up to the most a
    session can hold. A folder, a device, a pipe or a socket is refused at once, saying which it
    is, without reading from it (a FIFO would block, /dev/zero never end); so is a file too
    large to be a session. `name` is how messages name the file (default: the path)."""
    name = os.fspath(path) if name is None else name
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        raise ReadError(f"cannot read {name}: no such file", subject=name) from None
    except OSError as e:
        raise ReadError(f"cannot read {name}: {e.strerror or e}", subject=name) from None
    if stat.S_ISDIR(mode):
        raise ReadError(f"{name} is a folder; name a session file", subject=name)
    if not stat.S_ISREG(mode):
        kind = "a pipe" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) else "a device"
        raise ReadError(f"{name} is {kind}, not a file; name a session file", subject=name)
    try:
        # O_NONBLOCK: should the name have become a pipe since the check, opening it cannot hang.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fh.fileno()).st_mode):
                raise ReadError(f"{name} is not a regular file; name a session file", subject=name)
            data = fh.read(MAX_SESSION_BYTES + 1)
    except OSError as e:
        raise ReadError(f"cannot read {name}: {e.strerror or e}", subject=name) from None
    if len(data) > MAX_SESSION_BYTES:
        raise ReadError(f"{name} is larger than a session can be ({MAX_SESSION_BYTES:,} bytes at most)", subject=name)
    return data


def parse_session(data: str | bytes, path) -> list[SessionLine]:
    """Every line of a session file (text, or bytes that must be UTF-8; a BOM is tolerated).
    Raises SessionFileError at the first bad line: a parse error, bytes that are not UTF-8,
    a NUL byte, a line over MAX_LINE_LENGTH, or more than MAX_SESSION_LINES lines."""
    path = os.fspath(path) if not isinstance(path, str) else path
    if isinstance(data, (bytes, bytearray, memoryview)):
        raw = bytes(data)
        if raw.startswith(b"\xef\xbb\xbf"):
            raw = raw[3:]
        pieces: list = raw.split(b"\n")
    elif isinstance(data, str):
        pieces = (data[1:] if data.startswith(_BOM) else data).split("\n")
    else:
        raise TypeError(f"a session is str or bytes, not {type(data).__name__}")
    if pieces and not pieces[-1]:
        pieces.pop()  # the final line break ends the last line; it does not start a new one
    lines = []
    for number, piece in enumerate(pieces, start=1):
        if number > MAX_SESSION_LINES:
            raise SessionFileError(
                f"a session has at most {MAX_SESSION_LINES} lines", path=path, line=number, column=1
            )
        text = _decode(piece, path, number) if isinstance(piece, bytes) else piece
        if text.endswith("\r"):
            text = text[:-1]  # written on Windows
        nul = text.find("\0")
        if nul >= 0:
            raise _nul(path, number, nul + 1)
        try:
            command, comment = parse_with_comment(text)
        except UnknownCommandError as e:
            if not any(line.command for line in lines) and e.close is None:
                # Its first line is no command, nor a typo of one: not a session at all. Say so
                # without quoting it (`load /etc/passwd` must not show what the file holds).
                raise SessionFileError("this is not a session file: its first line is no command of the language",
                                       path=path, line=number, column=1) from None
            raise SessionFileError(e.message, path=path, line=number, column=e.column, text=text) from e
        except ParseError as e:
            raise SessionFileError(e.message, path=path, line=number, column=e.column, text=text) from e
        lines.append(SessionLine(number, text, command, comment))
    return lines


def _nul(path: str, line: int, column: int) -> SessionFileError:
    return SessionFileError(
        "the file has a NUL byte, so it is not a text session file", path=path, line=line, column=column
    )


def _decode(piece: bytes, path: str, number: int) -> str:
    """One line's bytes as text; errors point at the first bad byte's character column."""
    nul = piece.find(b"\0")
    try:
        text = piece.decode("utf-8")
    except UnicodeDecodeError as e:
        if 0 <= nul < e.start:
            raise _nul(path, number, len(piece[:nul].decode("utf-8")) + 1) from None
        column = len(piece[: e.start].decode("utf-8")) + 1
        raise SessionFileError(
            f"the file is not UTF-8 text (byte 0x{piece[e.start]:02X} here); save it as UTF-8",
            path=path,
            line=number,
            column=column,
        ) from None
    return text


def render_session(lines) -> str:
    """The text of a session file: each line's text as it was, one per line, ending in a line
    break. Lines written on Windows come back with plain line breaks."""
    out = []
    for line in lines:
        if "\n" in line.text or "\r" in line.text:
            raise ValueError(f"line {line.number} holds a line break")
        out.append(line.text + "\n")
    return "".join(out)
