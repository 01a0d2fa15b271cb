"""Where errors become words: one boundary for the command line and the REPL.

A person's mistake is an OrigamiError (each kind its own subclass in errors.py, its message
already in the person's words) and prints as that one line. The operating system refusing a
file (a full disk, a read-only folder, a name too long) is an OSError and prints as one line
naming the file and the reason. Anything else is a bug: one line saying "internal error", the
traceback appended to the state folder's errors.log (state.py), never a raw traceback.
"""

from __future__ import annotations

import datetime
import os
import traceback
from pathlib import Path

from .state import log_path, state_dir

# Exit statuses of the command line: a refused session or argument, a failed write, a bug.
EXIT_REFUSED = 2
EXIT_WRITE_FAILED = 1
EXIT_INTERNAL = 2
EXIT_INTERRUPTED = 130  # as a shell reports a command ended by Ctrl-C (128 + SIGINT)


def os_error_text(error: OSError) -> str:
    """'cannot write NAME: No space left on device', in the words the system gives."""
    name = error.filename
    reason = error.strerror or type(error).__name__
    return f"{name}: {reason}" if name else reason


def log_traceback(error: BaseException, context: str, log: Path | None = None) -> Path | None:
    """Append the traceback of `error` (with what was being done) to the log; its path, or None
    if the log cannot be written (a read-only home: the one line still says what happened)."""
    stamp = datetime.datetime.now().isoformat(timespec="seconds")
    text = "".join(traceback.format_exception(type(error), error, error.__traceback__))
    try:
        log = log or log_path(state_dir(os.environ))
        with open(log, "a", encoding="utf-8") as fh:
            fh.write(f"--- {stamp} {context}\n{text}\n")
        return log
    except OSError:
        return None


def internal_text(error: BaseException, log: Path | None) -> str:
    """The one line a bug gets: what broke, and where its traceback went."""
    where = f" (traceback in {log})" if log is not None else ""
    return f"internal error: {type(error).__name__}: {error}{where}"
