"""Atomic writes: a file appears under its final name only when it is complete.

Everything origami-repl writes (sessions, images, animations, FOLD files, the autosave) goes
through `atomic_path`: the data is written to a temporary file in the same folder and moved onto
the final name with os.replace, which is atomic on one file system. On any failure, Ctrl-C
included, the temporary file is removed and nothing under the final name has changed.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator

from .errors import FileExistsRefusal, WriteError


def refuse_existing(path: Path, overwrite: bool) -> None:
    if os.path.isdir(path):
        raise WriteError(f"{path} is a folder; name a file to write", subject=str(path))
    if not overwrite and os.path.lexists(path):
        raise FileExistsRefusal(f"{path} already exists; not overwriting it", subject=str(path))


@contextlib.contextmanager
def atomic_path(path, overwrite: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside `path`; move it onto `path` only if the block finishes."""
    path = Path(path)
    refuse_existing(path, overwrite)
    folder = path.parent
    if not folder.is_dir():
        raise WriteError(f"cannot write {path}: folder {folder} does not exist", subject=str(path))
    handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=folder)
    os.close(handle)
    try:
        yield Path(temporary)
        # mkstemp makes the file private (0600); give it the mode any new file would get.
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    except BaseException:
        # BaseException on purpose: Ctrl-C must not leave the temporary file behind either.
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_text(path, text: str, overwrite: bool = False) -> Path:
    """Write `text` (UTF-8) to `path` atomically; returns the path."""
    path = Path(path)
    with atomic_path(path, overwrite) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
    return path
