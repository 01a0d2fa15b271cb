"""Frame stores written out as PNG, numbered PNG sequences, GIF and APNG, each write atomic.

Every file is written to a temporary name in its own folder and moved onto its final name with
os.replace only once complete, so no half-written file ever sits under a final name, whatever
goes wrong (an error, a full disk, Ctrl-C). Existing files are kept unless overwrite=True.

A frame store holds at most 512 colours, each exactly representable in 24 bits, so PNG and APNG
are exact. A GIF frame gets a palette of the colours it actually uses, never dithered or
approximated; a frame changing more than 256 distinct colours at once cannot be a GIF and fails
with a LimitError. Animations are written one frame at a time (animation_files.py): memory stays
flat however many frames there are.

Animations: `delay_ms` per frame (one for all, or one for each frame, as `export ... hold MS`
gives key frames longer); `loop` is how many times the animation plays, 0 = forever.
GIF stores delays in hundredths of a second, so its delay is rounded to the nearest 10 ms.
A frame identical to the one before it is merged into that frame, adding their delays: the file
has fewer frames but plays exactly the same.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
from PIL import Image

from origami_repl.display.animation_files import GifStream, ApngStream
from origami_repl.display.framestore import LEVELS, FrameStore
from origami_repl.atomic import atomic_path, refuse_existing
from origami_repl.errors import OrigamiError

MAX_SCALE = 16

# Pillow hands an image's memory back to the system when the image goes (its block cache holds
# none by default), so each frame's image was fresh memory faulted in page by page: about 60 us
# of a 256 x 256 frame's 1.4 ms of PNG encoding. One freed block kept lets the next frame reuse
# it (at most one block, 16 MB by default, stays). This is Pillow's setting for the whole
# process, a program importing origami_repl included; one already higher is left as it is.
if hasattr(Image.core, "get_blocks_max") and Image.core.get_blocks_max() < 1:
    Image.core.set_blocks_max(1)

Progress = Callable[[int, int], None]


class ExportInterrupted(OrigamiError):
    """Ctrl-C during a PNG sequence. `written` lists the files completed before it (each whole)."""

    def __init__(self, message: str, *, written: list[Path]):
        super().__init__(message)
        self.written = written


def _check_scale(scale: int) -> int:
    if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)) or \
            not 1 <= scale <= MAX_SCALE:
        raise ValueError(f"scale must be a whole number 1..{MAX_SCALE}, got {scale!r}")
    return int(scale)


def _scaled(pixels: np.ndarray, scale: int) -> np.ndarray:
    """Nearest-neighbour upscale of an (h, w, ...) array by an integer factor."""
    if scale == 1:
        return pixels
    return np.repeat(np.repeat(pixels, scale, axis=0), scale, axis=1)


def to_image(store: FrameStore, scale: int = 1) -> Image.Image:
    """The frame as a Pillow RGB image, top row first, each pixel a scale x scale block."""
    scale = _check_scale(scale)
    words = store._rgbx()
    if words is None:
        return Image.fromarray(_scaled(store.to_rgb24(), scale))
    # Four bytes a pixel: Pillow copies the rows in, where three would be unpacked pixel by
    # pixel (about 90 us a frame less, on a replay's ~1.3 ms of PNG encoding).
    pixels = np.ascontiguousarray(_scaled(words, scale))
    return Image.frombytes("RGB", (pixels.shape[1], pixels.shape[0]), pixels, "raw", "RGBX")


def _check_timing(delay_ms, loop: int, count: int) -> list[int]:
    """Each frame's delay in milliseconds: `delay_ms` is one for every frame, or one per frame
    (a longer one holds a key frame on screen)."""
    delays = [delay_ms] * count if isinstance(delay_ms, (int, np.integer, bool)) else list(delay_ms)
    for d in delays:
        if isinstance(d, bool) or not isinstance(d, (int, np.integer)) or d < 1:
            raise ValueError(f"delay_ms must be a whole number of milliseconds >= 1, got {d!r}")
    if len(delays) != count:
        raise ValueError(f"delay_ms lists {len(delays)} delays for {count} frames")
    if isinstance(loop, bool) or not isinstance(loop, (int, np.integer)) or loop < 0:
        raise ValueError(f"loop must be a whole number >= 0 (0 = forever), got {loop!r}")
    return [int(d) for d in delays]


def _report(progress: Progress | None, done: int, total: int) -> None:
    if progress is not None:
        progress(done, total)


def write_png(store: FrameStore, path, scale: int = 1, *, overwrite: bool = False) -> Path:
    """Write one frame as a PNG; returns the path written."""
    image = to_image(store, scale)
    path = Path(path)
    with atomic_path(path, overwrite) as temporary:
        image.save(temporary, format="PNG")
    return path


def encoding_threads() -> int:
    """Threads that encode frames beside the one drawing them: one for each core this process
    may use (at least 1, at most 8)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(8, cores))


def in_order(work: Callable, items: Iterable, threads: int | None = None):
    """work(item) for each item on a pool of threads, the results yielded in the items' order;
    at most twice as many items in flight as threads, so memory does not grow with their number.
    On any exception (Ctrl-C included) the items already handed on are finished (a few frames'
    encoding) and no more are taken, so no thread is left writing once this returns and what
    was written is every item up to the interruption. One thread: all of it on the caller's."""
    threads = threads or encoding_threads()
    if threads == 1:
        for item in items:
            yield work(item)
        return
    pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="origami-encode")
    pending: deque = deque()
    try:
        for item in items:
            pending.append(pool.submit(work, item))
            if len(pending) >= 2 * threads:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()
    finally:
        pool.shutdown(wait=True)


def sequence_names(count: int, prefix: str = "frame") -> list[str]:
    """prefix_0001.png ... : at least 4 digits, more if needed, so names sort in frame order."""
    digits = max(4, len(str(count)))
    return [f"{prefix}_{i:0{digits}d}.png" for i in range(1, count + 1)]


def write_png_sequence(frames: Iterable[FrameStore], directory, prefix: str = "frame",
                       scale: int = 1, progress: Progress | None = None, *,
                       overwrite: bool = False, count: int | None = None) -> list[Path]:
    """Write frames as numbered PNGs in `directory` (created if missing); returns their paths.

    `frames` may be a generator drawing them, one at a time, if `count` says how many it gives
    (the names' width depends on it). Every name is checked before anything is written or
    drawn, so a refusal leaves nothing half-done. On Ctrl-C the frame in progress is discarded
    and ExportInterrupted carries the finished files; any other error propagates as it is, the
    files written before it complete.
    """
    if count is None:
        frames = list(frames)
        count = len(frames)
    if count < 1:
        raise ValueError("no frames to write")
    scale = _check_scale(scale)
    folder = Path(directory)
    paths = [folder / name for name in sequence_names(count, prefix)]
    for path in paths:
        refuse_existing(path, overwrite)
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []

    def checked():
        for frame in frames:
            if not isinstance(frame, FrameStore):
                raise TypeError(f"frames must be FrameStore objects, got {type(frame).__name__}")
            yield frame

    # Frames are drawn here, in order, while other threads encode and write the ones before
    # (Pillow's encoder lets go of the GIL): both cores busy, memory bounded by the few frames
    # in flight, files named in frame order whatever finishes first.
    finished: set[Path] = set()  # by whichever thread wrote them (set.add is atomic)

    def write(job) -> Path:
        written_path = write_png(job[0], job[1], scale, overwrite=overwrite)
        finished.add(written_path)
        return written_path

    try:
        for path in in_order(write, zip(checked(), paths)):
            written.append(path)
            _report(progress, len(written), len(paths))
    except KeyboardInterrupt as interrupt:
        # in_order has waited for the frames already being written: each is whole.
        done = [path for path in paths if path in finished]
        raise ExportInterrupted(
            f"export interrupted: {len(done)} of {len(paths)} frames written to {folder}",
            written=done,
        ) from interrupt
    return written


def _colour_codes(store: FrameStore) -> np.ndarray:
    """(256, 256) 9-bit colour code R*64 + G*8 + B per pixel, top row first."""
    levels = store.levels()[::-1].astype(np.int64)
    return levels[..., 0] * LEVELS * LEVELS + levels[..., 1] * LEVELS + levels[..., 2]


def _delays(delay_ms, loop: int, count: int | None):
    """Each frame's delay: `delay_ms` for every frame, or one for each (then the count)."""
    if isinstance(delay_ms, (int, np.integer, bool)):
        _check_timing(delay_ms, loop, 1)
        return None, int(delay_ms)
    delays = list(delay_ms)
    return _check_timing(delays, loop, len(delays) if count is None else count), None


def _stream(kind, frames: Iterable[FrameStore], path, delay_ms, loop: int, scale: int,
            progress: Progress | None, overwrite: bool, count: int | None) -> Path:
    """Draw, compare and encode the frames one at a time into a GifStream or ApngStream."""
    scale = _check_scale(scale)
    if count is None and hasattr(frames, "__len__"):
        count = len(frames)
    delays, every = _delays(delay_ms, loop, count)
    total = len(delays) if delays is not None else (count if count is not None else
                                                    (len(frames) if hasattr(frames, "__len__") else 0))
    path = Path(path)
    with atomic_path(path, overwrite) as temporary:  # an existing file is refused before any work
        with open(temporary, "wb") as fh:
            stream = None
            done = 0
            for done, frame in enumerate(frames, start=1):
                if not isinstance(frame, FrameStore):
                    raise TypeError(f"frames must be FrameStore objects, got {type(frame).__name__}")
                if delays is not None and done > len(delays):
                    raise ValueError(f"delay_ms lists {len(delays)} delays for more than {len(delays)} frames")
                codes = _colour_codes(frame)
                if stream is None:
                    stream = kind(fh, (codes.shape[1], codes.shape[0]), scale, loop)
                stream.add(codes, every if delays is None else delays[done - 1])
                _report(progress, done, max(total, done))
            if stream is None:
                raise ValueError("no frames to write")
            if delays is not None and done != len(delays):
                raise ValueError(f"delay_ms lists {len(delays)} delays for {done} frames")
            stream.close()
    return path


def write_gif(frames: Iterable[FrameStore], path, delay_ms: int | Sequence[int] = 80, loop: int = 0,
              scale: int = 1, progress: Progress | None = None, *,
              overwrite: bool = False, count: int | None = None) -> Path:
    """Write frames as an animated GIF with exact colours, one frame at a time (memory does not
    grow with their number); returns the path written. `frames` may be any iterable, a
    generator drawing them included; `count` says how many there are for `progress(done,
    total)`, called as each frame is encoded, when neither the frames nor delay_ms tell.
    """
    return _stream(GifStream, frames, path, delay_ms, loop, scale, progress, overwrite, count)


def write_apng(frames: Iterable[FrameStore], path, delay_ms: int | Sequence[int] = 80, loop: int = 0,
               scale: int = 1, progress: Progress | None = None, *,
               overwrite: bool = False, count: int | None = None) -> Path:
    """Write frames as an animated PNG (exact colours), one frame at a time; as write_gif."""
    return _stream(ApngStream, frames, path, delay_ms, loop, scale, progress, overwrite, count)
