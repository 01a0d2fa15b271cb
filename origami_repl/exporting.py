"""Exporting a document's animation: PNG sequences, GIF, APNG, plain text and FOLD.

The format comes from the command (`export PATH FORMAT`) or from PATH: `.gif`, `.apng` or `.png`
(an animated PNG), `.fold`, `.txt` (the plain-text preview of every frame); a folder, or a path
without a suffix, receives a numbered PNG sequence. Every file is written atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from .atomic import atomic_path
from .display import export as images
from .display.preview import preview_text
from .document import Document
from .errors import ExportError, LimitError
from .timeline import frame_refs, iter_frames

FORMATS = ("png", "gif", "apng", "fold", "text")
DEFAULT_DELAY_MS = 80
MAX_EXPORT_FRAMES = 20000  # frames per export: ~12 GB of planes; beyond this refuse early
MAX_EXPORT_PIXELS = 4096  # scale * 256 at most this wide


# The format a file name's suffix asks for (a name without one is a PNG sequence's folder).
SUFFIX_FORMATS = {".gif": "gif", ".apng": "apng", ".png": "apng", ".fold": "fold", ".txt": "text"}


def format_for(path: Path, fmt: str | None) -> str:
    """The export format a path asks for."""
    if fmt is not None:
        return fmt
    suffix = path.suffix.lower()
    if suffix in SUFFIX_FORMATS:
        return SUFFIX_FORMATS[suffix]
    if suffix == "" or path.is_dir():
        return "png"
    raise ExportError(
        f"cannot tell the format of '{path.name}'; end it in .gif, .apng, .png, .fold or .txt, "
        "give a folder for a PNG sequence, or name the format: export PATH gif",
        subject=str(path),
    )


def key_frame_delays(doc: Document, delay: int, hold: int | None) -> list[int]:
    """Milliseconds for each frame in order: `delay`, plus `hold` on each key frame (the first
    frame and every step's last)."""
    extra = 0 if hold is None else hold
    if isinstance(extra, bool) or not isinstance(extra, int) or extra < 0:
        raise ValueError(f"hold must be a whole number of milliseconds >= 0, got {hold!r}")
    return [delay + (extra if ref.step < 0 or ref.j in (1, doc.steps[ref.step].frames) else 0)
            for ref in frame_refs(doc)]


def export(
    doc: Document,
    path: Path,
    fmt: str | None = None,
    *,
    scale: int | None = None,
    delay: int | None = None,
    hold: int | None = None,
    loop: int | None = None,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> list[Path]:
    """Write the whole animation to `path`; returns the files written. `hold` (milliseconds,
    GIF and APNG) is added to every key frame's delay: the flat sheet and each step's end stay
    on screen a while, as a book's diagrams do, before the next fold starts."""
    path = Path(path)
    fmt = format_for(path, fmt)
    scale = 1 if scale is None else scale
    if scale * 256 > MAX_EXPORT_PIXELS:
        raise LimitError(f"scale {scale} would make {scale * 256} px frames; the limit is {MAX_EXPORT_PIXELS // 256}", subject=str(scale))
    if doc.frame_count > MAX_EXPORT_FRAMES:
        raise LimitError(f"the animation has {doc.frame_count} frames; an export holds at most {MAX_EXPORT_FRAMES}")
    delay = DEFAULT_DELAY_MS if delay is None else delay
    loop = 0 if loop is None else loop
    if hold is not None and fmt not in ("gif", "apng"):
        raise ExportError(f"hold is for animations (gif, apng); a {fmt} export has no frame timing",
                          subject="hold")
    if fmt == "fold":
        from .fold_export import write_fold

        return [write_fold(doc, path, overwrite=overwrite)]
    frames = iter_frames(doc)
    if fmt == "text":
        # Frame by frame into the temporary file: the text is never all in memory at once.
        with atomic_path(path, overwrite) as temporary:
            with open(temporary, "w", encoding="utf-8", newline="\n") as fh:
                _write_text(doc, fh, progress)
        return [path]
    try:
        if fmt == "png":
            if path.exists() and not path.is_dir():
                raise ExportError(f"{path} is a file; a PNG sequence needs a folder", subject=str(path))
            return images.write_png_sequence(frames, path, scale=scale, progress=progress, overwrite=overwrite,
                                             count=doc.frame_count)
        delays = key_frame_delays(doc, delay, hold)
        if fmt == "gif":
            return [images.write_gif(frames, path, delay_ms=delays, loop=loop, scale=scale, progress=progress, overwrite=overwrite)]
        if fmt == "apng":
            return [images.write_apng(frames, path, delay_ms=delays, loop=loop, scale=scale, progress=progress, overwrite=overwrite)]
    except ValueError as e:  # the writers' own argument checks
        raise ExportError(str(e)) from None
    raise ExportError(f"unknown export format '{fmt}'; use one of {', '.join(FORMATS)}", subject=fmt)


STREAM_FORMATS = ("text", "fold")


def _write_text(doc: Document, stream, progress=None) -> None:
    """Every frame as plain characters, a '# frame N' line before each, drawn one at a time."""
    for i, store in enumerate(iter_frames(doc), start=1):
        stream.write(f"# frame {i}\n" + preview_text(store, 64, 32, "plain", background=doc.settings.background))
        if progress:
            progress(i, doc.frame_count)


def export_to_stream(doc: Document, fmt: str, stream) -> None:
    """The text or FOLD export written to an open text stream (`replay --out -`: stdout)."""
    if fmt == "text":
        _write_text(doc, stream)
    elif fmt == "fold":
        from .fold_export import dump_fold, fold_document

        dump_fold(fold_document(doc), stream)
    else:
        raise ExportError(f"only {' and '.join(STREAM_FORMATS)} exports can go to standard output, not {fmt}",
                          subject=fmt)
