"""Autosave: every change the REPL makes is on disk before the next prompt appears.

One file per interactive REPL run, named by its start time (20261214-071500.ori), holding the
document's lines exactly as `save` would write them, so a crash, a closed terminal or kill -9
loses nothing and `origami-repl --resume` (or `load`) replays it. Writes are atomic: the file is
either the previous complete version or the new one, never half written.

Each file has a lock file beside it (NAME.ori.lock), held (flock) by the REPL writing it for as
long as it runs, so two REPLs never write one file: a second `--resume` of the same session
finds it held and says so. A REPL that is left on purpose (`quit`, Ctrl-D) writes "ended" into
its lock file; one that crashed or was killed leaves it without. So `--resume` takes the newest
session that did not end on purpose (the one a crash interrupted), else the newest; pruning
keeps the KEEP newest and never removes a session that is running or did not end on purpose.
Piped and scripted runs (`origami-repl < moves.txt`) autosave nothing: their input is already a
file, and they must never displace the session a person was typing.
"""

from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Iterable

from ..atomic import atomic_write_text

try:  # POSIX; elsewhere sessions are not locked (and two REPLs could share one)
    import fcntl
except ImportError:  # pragma: no cover - not on the platforms the project runs on
    fcntl = None

KEEP = 20
SUFFIX = ".ori"
LOCK_SUFFIX = ".lock"
ENDED = "ended"


def lock_path(path: Path) -> Path:
    return path.with_name(path.name + LOCK_SUFFIX)


def autosaves(folder: Path) -> list[Path]:
    """Autosave files, most recently written first (a resumed old file counts as recent)."""
    found = []
    for path in Path(folder).glob(f"*{SUFFIX}"):
        with contextlib.suppress(OSError):  # vanished between glob and stat: not ours to list
            found.append((path.stat().st_mtime_ns, path.name, path))
    return [p for _, _, p in sorted(found, reverse=True)]


@dataclass(frozen=True)
class SessionState:
    """What is known of one autosave: whether a REPL holds it now, and whether it ended on
    purpose (False: it crashed or was killed, or is running)."""

    path: Path
    running: bool
    ended: bool

    @property
    def word(self) -> str:
        return "open in another origami-repl" if self.running else ("ended" if self.ended else "interrupted")


def _held(lock: Path) -> bool:
    """Whether a live REPL holds this lock file now."""
    if fcntl is None or not lock.exists():
        return False
    try:
        with open(lock, "a") as fh:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                return True
            fcntl.flock(fh, fcntl.LOCK_UN)
            return False
    except OSError:
        return False


def state_of(path: Path) -> SessionState:
    lock = lock_path(path)
    try:
        text = lock.read_text(encoding="utf-8")
    except OSError:
        text = ENDED  # no lock file: written before sessions were locked, or by hand
    running = _held(lock)
    return SessionState(path, running, not running and text.strip() == ENDED)


def states(folder: Path) -> list[SessionState]:
    """Every autosave's state, the most recently written first."""
    return [state_of(p) for p in autosaves(folder)]


def to_resume(folder: Path) -> tuple[Path | None, list[SessionState]]:
    """The autosave `--resume` continues: the newest not running that did not end on purpose,
    else the newest not running (None if there is none); and the states it chose among."""
    found = states(folder)
    free = [s for s in found if not s.running]
    chosen = next((s for s in free if not s.ended), free[0] if free else None)
    return (chosen.path if chosen else None), found


def newest(folder: Path) -> Path | None:
    files = autosaves(folder)
    return files[0] if files else None


def prune(folder: Path, keep: int = KEEP, protect: Path | None = None) -> list[Path]:
    """Remove the autosaves past the `keep` newest that ended on purpose (never `protect`, a
    running one or one a crash interrupted); returns what was removed."""
    removed = []
    for path in autosaves(folder)[keep:]:
        if protect is not None and path == protect:
            continue
        state = state_of(path)
        if state.running or not state.ended:
            continue
        with contextlib.suppress(FileNotFoundError):
            path.unlink()
            removed.append(path)
        with contextlib.suppress(FileNotFoundError):
            lock_path(path).unlink()
    return removed


def session_text(lines: Iterable[str]) -> str:
    lines = tuple(lines)
    return "\n".join(lines) + ("\n" if lines else "")


class SessionHeld(Exception):
    """The autosave is being written by another REPL right now."""


class Autosave:
    """The autosave file of one interactive REPL run, and the lock that makes it this run's.

    A fresh run creates its file at the first change, so starting and leaving the REPL leaves
    no empty sessions behind. A resumed run takes the file it resumed (and its lock: claim())
    and keeps writing there. close(ended=True) marks a run left on purpose.
    """

    def __init__(self, folder: Path, *, started: datetime | None = None, path: Path | None = None,
                 lines: Iterable[str] = ()):
        self.folder = Path(folder)
        self.started = started or datetime.now()
        self.path = path
        self._written = tuple(lines)
        self._lock = None  # the open lock file, held while this run lives

    def claim(self) -> None:
        """Hold this run's file's lock; SessionHeld if another REPL holds it."""
        if self.path is None or self._lock is not None:
            return
        fh = open(lock_path(self.path), "a+", encoding="utf-8")
        if fcntl is not None:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                fh.close()
                raise SessionHeld(self.path.name) from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"running {os.getpid()}\n")
        fh.flush()
        self._lock = fh

    def holds(self, lines: Iterable[str]) -> None:
        """Say what the file holds now (a resumed file: what it was resumed from)."""
        self._written = tuple(lines)

    def write(self, lines: Iterable[str]) -> Path | None:
        """Write `lines` if they differ from what is on disk; returns the path if written."""
        lines = tuple(lines)
        if lines == self._written:
            return None
        if self.path is None:
            self.path = self._reserve()
            self.claim()
        atomic_write_text(self.path, session_text(lines), overwrite=True)
        self._written = lines
        prune(self.folder, protect=self.path)
        return self.path

    def close(self, *, ended: bool) -> None:
        """Let go of the lock; `ended`: the person left on purpose (not a crash)."""
        fh, self._lock = self._lock, None
        if fh is None:
            return
        with contextlib.suppress(OSError):
            if ended:
                fh.seek(0)
                fh.truncate()
                fh.write(ENDED + "\n")
                fh.flush()
        fh.close()  # closing the file lets go of the flock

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


class NoAutosave:
    """A scripted run's stand-in: nothing is written, nothing displaced."""

    path = None

    def write(self, lines: Iterable[str]) -> None:
        return None

    def close(self, *, ended: bool) -> None:
        return None
