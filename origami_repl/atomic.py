"""Atomic writes: a file appears under its final name only when it is complete.

Everything origami-repl writes (sessions, images, animations, FOLD files, the autosave) goes
through `atomic_path`: the data is written to a temporary file in the same folder and moved onto
the final name with os.replace, which is atomic on one file system. On any failure, Ctrl-C
included, the temporary file is removed and nothing under the final name has changed.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from pathlib import Path
from typing import Iterator

from .errors import FileExistsRefusal, WriteError


# A file name may be 255 bytes on the common file systems; the temporary name adds a dot, a
# dot and 8 random characters and ".part" to the part of the final name it keeps.
_NAME_BYTES = 255
_TEMPORARY_EXTRA = len("..") + 8 + len(".part")


def refuse_existing(path: Path, overwrite: bool) -> None:
    """Refuse to write where a folder is, or where anything is unless overwrite; even then only
    a regular file is replaced: never a device (a --force aimed at /dev/null), a pipe, a socket."""
    if str(path) == "":
        raise WriteError("no file name given; name a file to write", subject="")
    if os.path.isdir(path):
        raise WriteError(f"{path} is a folder; name a file to write", subject=str(path))
    if not os.path.lexists(path):
        return
    if not overwrite:
        raise FileExistsRefusal(f"{path} already exists; not overwriting it", subject=str(path))
    try:
        mode = os.stat(path).st_mode  # what a link points at: replacing the link is replacing that
    except OSError:
        return  # a dangling link: the link itself is replaced
    if not stat.S_ISREG(mode):
        raise WriteError(f"{path} is not a regular file (a device, a pipe or a socket); "
                         "force replaces files only", subject=str(path))


def _temporary_prefix(name: str) -> str:
    """'.NAME.' for the temporary file, NAME shortened so that the whole temporary name fits
    where the final name does (a legal 250-byte name must be writable too)."""
    room = _NAME_BYTES - _TEMPORARY_EXTRA
    kept = name.encode("utf-8", "surrogateescape")[:room].decode("utf-8", "ignore")
    return f".{kept}."


@contextlib.contextmanager
def atomic_path(path, overwrite: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside `path`; move it onto `path` only if the block finishes."""
    path = Path(path)
    refuse_existing(path, overwrite)
    folder = path.parent
    if not folder.is_dir():
        raise WriteError(f"cannot write {path}: folder {folder} does not exist", subject=str(path))
    try:
        handle, temporary = tempfile.mkstemp(prefix=_temporary_prefix(path.name), suffix=".part", dir=folder)
    except OSError as e:  # a read-only folder, /proc, a full disk: said of the file asked for
        raise _cannot_write(path, e) from None
    os.close(handle)
    try:
        yield Path(temporary)
        # mkstemp makes the file private (0600); give it the mode any new file would get.
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    except BaseException as e:
        # BaseException on purpose: Ctrl-C must not leave the temporary file behind either.
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        if isinstance(e, OSError):  # writing or moving it failed: the disk, not a bug
            raise _cannot_write(path, e) from None
        raise


def _cannot_write(path: Path, error: OSError) -> WriteError:
    """'cannot write PATH: No space left on device': the final name, never the temporary one."""
    return WriteError(f"cannot write {path}: {error.strerror or error or type(error).__name__}", subject=str(path))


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
