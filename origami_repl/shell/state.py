"""Where the REPL keeps what must outlive one run: history, autosaved sessions, the error log.

The folder is $ORIGAMI_REPL_STATE if set (tests point it at a temporary folder), else
$XDG_STATE_HOME/origami-repl, else ~/.local/state/origami-repl, following the XDG base
directory spec: history and autosaves are state, not configuration and not cache.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

APP = "origami-repl"


def state_dir(environ: Mapping[str, str] | None = None, *, create: bool = True) -> Path:
    """The state folder, created (with its parents) unless create=False."""
    env = os.environ if environ is None else environ
    override = env.get("ORIGAMI_REPL_STATE", "")
    if override:
        folder = Path(os.path.expanduser(override))
    else:
        xdg = env.get("XDG_STATE_HOME", "")
        # The spec says a relative XDG path is invalid and must be ignored.
        base = Path(xdg) if xdg and os.path.isabs(xdg) else Path(os.path.expanduser("~")) / ".local" / "state"
        folder = base / APP
    if create:
        folder.mkdir(parents=True, exist_ok=True)
    return folder


def history_path(folder: Path) -> Path:
    return folder / "history"


def log_path(folder: Path) -> Path:
    """Tracebacks of internal errors go here; the person sees one red line."""
    return folder / "errors.log"


def sessions_dir(folder: Path, *, create: bool = True) -> Path:
    path = folder / "sessions"
    if create:
        path.mkdir(parents=True, exist_ok=True)
    return path
