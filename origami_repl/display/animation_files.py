"""Animated GIF and APNG files written one frame at a time, so memory never grows with the count.

Pillow's own animated writers take every frame at once (they compare each frame with the next
before writing anything), so an export of N frames held N images: about 1.1 MB a frame, 9 GB for
8,000. These writers keep two frames: the one last written, which the next is compared with,
and the one waiting to be written, whose delay may still grow. What they share:

- A frame identical to the one before it is not written again: the one before it is held on
  screen that much longer (its delay grows), so the file plays exactly the same.
- Every later frame stores only the rectangle in which it differs from the frame before it,
  drawn over that frame (GIF disposal 1, "leave in place"; APNG dispose 0, blend 0, "replace").
- Delays are each format's unit: GIF hundredths of a second (a delay rounded to the nearest
  10 ms, halves up), APNG milliseconds. A delay longer than the format's counter holds is split
  over two copies of the same picture.

Frames arrive as (256, 256) arrays of 9-bit colour codes R*64 + G*8 + B, top row first, and are
enlarged `scale` times. Colours are exact: a GIF frame's rectangle gets a local colour table of
exactly the colours it uses (at most 256 in one rectangle, else LimitError); APNG is RGB.
Pillow encodes each rectangle's pixels (LZW for GIF, deflate for PNG); the containers are
written here, to an open binary file.
"""

from __future__ import annotations

import io
import struct
import zlib
from typing import BinaryIO

import numpy as np
from PIL import GifImagePlugin, Image

from origami_repl.display.framestore import LEVEL_TO_BYTE, LEVELS
from origami_repl.errors import LimitError

GIF_COLOURS = 256
GIF_MAX_HUNDREDTHS = 0xFFFF
APNG_MAX_MS = 0xFFFF  # fcTL's delay numerator over a denominator of 1000

# code -> (R, G, B) bytes
_CODE_RGB = np.stack(
    [LEVEL_TO_BYTE[(np.arange(LEVELS**3) >> 6) & 7], LEVEL_TO_BYTE[(np.arange(LEVELS**3) >> 3) & 7],
     LEVEL_TO_BYTE[np.arange(LEVELS**3) & 7]], axis=1).astype(np.uint8)


def _changed_box(a: np.ndarray, b: np.ndarray) -> tuple[int, int, int, int] | None:
    """(top, bottom, left, right), half open, of where `b` differs from `a`; None if nowhere."""
    differ = a != b
    rows = np.flatnonzero(differ.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(differ.any(axis=0))
    return int(rows[0]), int(rows[-1]) + 1, int(cols[0]), int(cols[-1]) + 1


class _Stream:
    """What both formats share: the held frame, merging, rectangles, scaling."""

    max_delay: int  # in the format's unit

    def __init__(self, fh: BinaryIO, scale: int, loop: int):
        self.fh = fh
        self.scale = scale
        self.loop = loop
        self.written = None  # codes of the last frame written
        self.pending = None  # (codes, box, delay in the format's unit) waiting to be written
        self.frames_written = 0

    def _unit(self, delay_ms: int) -> int:
        raise NotImplementedError

    def add(self, codes: np.ndarray, delay_ms: int) -> None:
        delay = self._unit(delay_ms)
        if self.pending is not None:
            held, box, waiting = self.pending
            if np.array_equal(held, codes):
                if waiting + delay <= self.max_delay:
                    self.pending = (held, box, waiting + delay)
                    return
                # Past the format's counter: the same picture again, as a one-pixel rectangle.
                self._flush()
                self.pending = (codes, (0, 1, 0, 1), delay)
                return
            self._flush()
        box = None if self.written is None else _changed_box(self.written, codes)
        self.pending = (codes, box, delay)

    def _flush(self) -> None:
        codes, box, delay = self.pending
        top, bottom, left, right = box or (0, codes.shape[0], 0, codes.shape[1])
        part = codes[top:bottom, left:right]
        if self.scale > 1:
            part = np.repeat(np.repeat(part, self.scale, axis=0), self.scale, axis=1)
        self._frame(part, left * self.scale, top * self.scale, delay)
        self.written, self.pending = codes, None
        self.frames_written += 1

    def close(self) -> None:
        if self.pending is not None:
            self._flush()
        if self.frames_written == 0:
            raise ValueError("no frames to write")
        self._end()

    def _frame(self, part: np.ndarray, x: int, y: int, delay: int) -> None:
        raise NotImplementedError

    def _end(self) -> None:
        raise NotImplementedError


class GifStream(_Stream):
    """An animated GIF: `loop` plays (0 = forever), frames added with add(codes, delay_ms)."""

    max_delay = GIF_MAX_HUNDREDTHS

    def __init__(self, fh: BinaryIO, size: tuple[int, int], scale: int = 1, loop: int = 0):
        super().__init__(fh, scale, loop)
        width, height = size[0] * scale, size[1] * scale
        # No global colour table: every frame brings its own exact one.
        fh.write(b"GIF89a" + struct.pack("<HHBBB", width, height, 0x70, 0, 0))
        # GIF counts plays after the first; no count at all means play once.
        plays = 0 if loop == 0 else loop - 1
        if loop != 1:
            fh.write(b"!\xff\x0bNETSCAPE2.0\x03\x01" + struct.pack("<H", plays) + b"\x00")

    def _unit(self, delay_ms: int) -> int:
        return max(1, (delay_ms + 5) // 10)  # nearest hundredth, halves rounded up

    def _frame(self, part: np.ndarray, x: int, y: int, delay: int) -> None:
        used = np.unique(part)
        if used.size > GIF_COLOURS:
            raise LimitError(
                f"frame {self.frames_written + 1} uses {used.size} colours and a GIF frame holds at most "
                f"{GIF_COLOURS}; export PNG or APNG instead"
            )
        index = np.searchsorted(used, part).astype(np.uint8)
        image = Image.frombytes("P", (index.shape[1], index.shape[0]), np.ascontiguousarray(index).tobytes())
        image.putpalette(_CODE_RGB[used].ravel().tobytes())
        # Pillow's GIF frame encoder (documented among its GIF utilities): the graphic control
        # extension (delay, disposal 1: leave in place), the image descriptor with its local
        # colour table, and the LZW data.
        for chunk in GifImagePlugin.getdata(image, (x, y), duration=delay * 10, disposal=1,
                                            include_color_table=True):
            self.fh.write(chunk)

    def _end(self) -> None:
        self.fh.write(b";")


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def _idat(image: Image.Image) -> bytes:
    """The deflated pixel data Pillow writes for `image` as a PNG (its IDAT chunks joined)."""
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    data, at, parts = buffer.getvalue(), 8, []
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        if kind == b"IDAT":
            parts.append(data[at + 8:at + 8 + length])
        at += 12 + length
    return b"".join(parts)


class ApngStream(_Stream):
    """An animated PNG in RGB: `loop` plays (0 = forever), frames added with add(codes, delay_ms).
    The file must be seekable: the frame count in its header is filled in by close()."""

    max_delay = APNG_MAX_MS

    def __init__(self, fh: BinaryIO, size: tuple[int, int], scale: int = 1, loop: int = 0):
        super().__init__(fh, scale, loop)
        width, height = size[0] * scale, size[1] * scale
        fh.write(b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        self.count_at = fh.tell()
        fh.write(_chunk(b"acTL", struct.pack(">II", 0, loop)))  # the count comes at close()
        self.sequence = 0

    def _unit(self, delay_ms: int) -> int:
        return delay_ms

    def _next(self) -> int:
        self.sequence += 1
        return self.sequence - 1

    def _frame(self, part: np.ndarray, x: int, y: int, delay: int) -> None:
        rgb = np.ascontiguousarray(_CODE_RGB[part])
        height, width = part.shape
        self.fh.write(_chunk(b"fcTL", struct.pack(">IIIIIHHBB", self._next(), width, height, x, y, delay, 1000, 0, 0)))
        data = _idat(Image.frombytes("RGB", (width, height), rgb.tobytes()))
        if self.frames_written == 0:  # the first frame is the default image too
            self.fh.write(_chunk(b"IDAT", data))
        else:
            self.fh.write(_chunk(b"fdAT", struct.pack(">I", self._next()) + data))

    def _end(self) -> None:
        self.fh.write(_chunk(b"IEND", b""))
        end = self.fh.tell()
        self.fh.seek(self.count_at)
        self.fh.write(_chunk(b"acTL", struct.pack(">II", self.frames_written, self.loop)))
        self.fh.seek(end)
