"""Autosave: every change the REPL makes is on disk before the next prompt appears.

One file per REPL run, named by its start time (20261214-071500.ori), holding the document's
lines exactly as `save` would write them, so a crash, a closed terminal or kill -9 loses
nothing and `origami-repl --resume` (or `load`) replays it. Writes are atomic: the file is
either the previous complete version or the new one, never half written. Only the newest
KEEP files are kept.
"""

from __future__ import annotations

import contextlib
import os
from datetime import datetime
from pathlib import Path
from typing import Iterable

from ..atomic import atomic_write_text

KEEP = 20
SUFFIX = ".ori"


def autosaves(folder: Path) -> list[Path]:
    """Autosave files, most recently written first (a resumed old file counts as recent)."""
    found = []
    for path in Path(folder).glob(f"*{SUFFIX}"):
        with contextlib.suppress(OSError):  # vanished between glob and stat: not ours to list
            found.append((path.stat().st_mtime_ns, path.name, path))
    return [p for _, _, p in sorted(found, reverse=True)]


def newest(folder: Path) -> Path | None:
    files = autosaves(folder)
    return files[0] if files else None


def prune(folder: Path, keep: int = KEEP, protect: Path | None = None) -> list[Path]:
    """Remove all but the `keep` newest autosaves (never `protect`); returns what was removed."""
    removed = []
    for path in autosaves(folder)[keep:]:
        if protect is not None and path == protect:
            continue
        with contextlib.suppress(FileNotFoundError):
            path.unlink()
            removed.append(path)
    return removed


def session_text(lines: Iterable[str]) -> str:
    lines = tuple(lines)
    return "\n".join(lines) + ("\n" if lines else "")


class Autosave:
    """The autosave file of one REPL run.

    A fresh run creates its file at the first change, so starting and leaving the REPL leaves
    no empty sessions behind. A resumed run passes the file it resumed and keeps writing there.
    """

    def __init__(self, folder: Path, *, started: datetime | None = None, path: Path | None = None,
                 lines: Iterable[str] = ()):
        self.folder = Path(folder)
        self.started = started or datetime.now()
        self.path = path
        self._written = tuple(lines)

    def write(self, lines: Iterable[str]) -> Path | None:
        """Write `lines` if they differ from what is on disk; returns the path if written."""
        lines = tuple(lines)
        if lines == self._written:
            return None
        if self.path is None:
            self.path = self._reserve()
        atomic_write_text(self.path, session_text(lines), overwrite=True)
        self._written = lines
        prune(self.folder, protect=self.path)
        return self.path

    def _reserve(self) -> Path:
        """A new file named by the start time; -2, -3 ... when another run started that second.
        Created exclusively so two REPLs started together never share (and clobber) one file."""
        self.folder.mkdir(parents=True, exist_ok=True)
        stem = self.started.strftime("%Y%m%d-%H%M%S")
        n = 1
        while True:
            path = self.folder / (f"{stem}{SUFFIX}" if n == 1 else f"{stem}-{n}{SUFFIX}")
            try:
                os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644))
                return path
            except FileExistsError:
                n += 1
