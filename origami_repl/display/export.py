"""Frame stores written out as PNG, numbered PNG sequences, GIF and APNG, each write atomic.

Every file is written to a temporary name in its own folder and moved onto its final name with
os.replace only once complete, so no half-written file ever sits under a final name, whatever
goes wrong (an error, a full disk, Ctrl-C). Existing files are kept unless overwrite=True.

A frame store holds at most 512 colours, each exactly representable in 24 bits, so PNG and APNG
are exact. GIF gets a palette built from the colours the frames actually use, never dithered or
approximated; more than 256 distinct colours cannot be a GIF and fail with a LimitError.

Animations: `delay_ms` per frame (one for all, or one for each frame, as `export ... hold MS`
gives key frames longer); `loop` is how many times the animation plays, 0 = forever.
GIF stores delays in hundredths of a second, so its delay is rounded to the nearest 10 ms.
Pillow merges a frame identical to the one before it into that frame, adding their delays:
the file has fewer frames but plays exactly the same.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path

import numpy as np
from PIL import Image

from origami_repl.display.framestore import LEVEL_TO_BYTE, LEVELS, FrameStore
from origami_repl.atomic import atomic_path, refuse_existing
from origami_repl.errors import LimitError, OrigamiError

MAX_SCALE = 16
GIF_COLOURS = 256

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


def _frames_list(frames: Iterable[FrameStore]) -> list[FrameStore]:
    frames = list(frames)
    if not frames:
        raise ValueError("no frames to write")
    for frame in frames:
        if not isinstance(frame, FrameStore):
            raise TypeError(f"frames must be FrameStore objects, got {type(frame).__name__}")
    return frames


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


def sequence_names(count: int, prefix: str = "frame") -> list[str]:
    """prefix_0001.png ... : at least 4 digits, more if needed, so names sort in frame order."""
    digits = max(4, len(str(count)))
    return [f"{prefix}_{i:0{digits}d}.png" for i in range(1, count + 1)]


def write_png_sequence(frames: Iterable[FrameStore], directory, prefix: str = "frame",
                       scale: int = 1, progress: Progress | None = None, *,
                       overwrite: bool = False) -> list[Path]:
    """Write frames as numbered PNGs in `directory` (created if missing); returns their paths.

    Every name is checked before anything is written, so a refusal leaves nothing half-done.
    On Ctrl-C the frame in progress is discarded and ExportInterrupted carries the finished
    files; any other error propagates as it is, the files written before it complete.
    """
    frames = _frames_list(frames)
    scale = _check_scale(scale)
    folder = Path(directory)
    paths = [folder / name for name in sequence_names(len(frames), prefix)]
    for path in paths:
        refuse_existing(path, overwrite)
    folder.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    try:
        for frame, path in zip(frames, paths):
            write_png(frame, path, scale, overwrite=overwrite)
            written.append(path)
            _report(progress, len(written), len(paths))
    except KeyboardInterrupt as interrupt:
        raise ExportInterrupted(
            f"export interrupted: {len(written)} of {len(paths)} frames written to {folder}",
            written=written,
        ) from interrupt
    return written


def _colour_codes(store: FrameStore) -> np.ndarray:
    """(256, 256) 9-bit colour code R*64 + G*8 + B per pixel, top row first."""
    levels = store.levels()[::-1].astype(np.int64)
    return levels[..., 0] * LEVELS * LEVELS + levels[..., 1] * LEVELS + levels[..., 2]


def _gif_palette(codes: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The exact palette of all frames: (colours (m,) codes used, lookup code -> index)."""
    used = np.flatnonzero(np.bincount(np.concatenate([c.ravel() for c in codes]),
                                      minlength=LEVELS**3))
    if used.size > GIF_COLOURS:
        raise LimitError(
            f"these frames use {used.size} colours and a GIF holds at most {GIF_COLOURS}; "
            "export PNG or APNG instead"
        )
    lookup = np.zeros(LEVELS**3, dtype=np.uint8)
    lookup[used] = np.arange(used.size)
    return used, lookup


def write_gif(frames: Iterable[FrameStore], path, delay_ms: int | Sequence[int] = 80, loop: int = 0,
              scale: int = 1, progress: Progress | None = None, *,
              overwrite: bool = False) -> Path:
    """Write frames as an animated GIF with an exact palette; returns the path written.

    `progress(done, total)` is called as each frame has been converted for the encoder.
    """
    frames = _frames_list(frames)
    scale = _check_scale(scale)
    delays = _check_timing(delay_ms, loop, len(frames))
    hundredths = [max(1, (d + 5) // 10) for d in delays]  # nearest hundredth, halves rounded up
    codes = [_colour_codes(frame) for frame in frames]
    used, lookup = _gif_palette(codes)
    rgb = np.stack([LEVEL_TO_BYTE[(used >> 6) & 7], LEVEL_TO_BYTE[(used >> 3) & 7],
                    LEVEL_TO_BYTE[used & 7]], axis=1)
    flat_palette = rgb.astype(np.uint8).ravel().tolist()
    images = []
    for done, code in enumerate(codes, start=1):
        pixels = _scaled(lookup[code], scale)
        image = Image.frombytes("P", (pixels.shape[1], pixels.shape[0]), pixels.tobytes())
        image.putpalette(flat_palette)
        images.append(image)
        _report(progress, done, len(codes))
    # optimize=False: write the palette exactly as built here rather than let Pillow remap it.
    options = {"save_all": True, "append_images": images[1:], "duration": [h * 10 for h in hundredths],
               "optimize": False}
    # GIF's loop count is extra plays after the first; no count at all means play once.
    if loop == 0:
        options["loop"] = 0
    elif loop > 1:
        options["loop"] = loop - 1
    path = Path(path)
    with atomic_path(path, overwrite) as temporary:
        images[0].save(temporary, format="GIF", **options)
    return path


def write_apng(frames: Iterable[FrameStore], path, delay_ms: int | Sequence[int] = 80, loop: int = 0,
               scale: int = 1, progress: Progress | None = None, *,
               overwrite: bool = False) -> Path:
    """Write frames as an animated PNG (exact colours) via Pillow; returns the path written.

    `progress(done, total)` is called as each frame has been converted for the encoder.
    """
    frames = _frames_list(frames)
    scale = _check_scale(scale)
    delays = _check_timing(delay_ms, loop, len(frames))
    images = []
    for done, frame in enumerate(frames, start=1):
        images.append(to_image(frame, scale))
        _report(progress, done, len(frames))
    path = Path(path)
    with atomic_path(path, overwrite) as temporary:
        images[0].save(temporary, format="PNG", save_all=True, append_images=images[1:],
                       duration=delays, loop=loop, default_image=False)
    return path
