"""An emulation of the paper's 256 x 256 colour frame store of 9 bit-planes (paper section 5).

Each pixel holds R, G and B with 3 bits each, so 8 levels per channel and 512 colours. The nine
bit-planes are the storage itself: everything else (levels, a 24-bit image) is read out of them,
so nothing can show a colour the hardware could not.

Plane k = channel * 3 + bit (channel 0 = R, 1 = G, 2 = B; bit 0 = least significant). A plane is
indexed [Y - 1, X - 1] with Y up as on the paper's screen: row 0 is the BOTTOM row, Y = 1. Only
`to_rgb24` / `from_rgb24` flip rows, because images are stored top row first.

The planes are kept packed, eight pixels to a byte, and interleaved by byte as interleaved
bit-plane hardware holds them: for each row and each group of eight pixels X = 8j+1 .. 8j+8,
the byte of plane 0, of plane 1, ... of plane 7 (one uint64, `_low`), and the byte of plane 8
(`_high`); in each byte pixel 8j+1 is the high bit (np.packbits order). That is exactly the
589,824 bits of the nine planes and nothing else, and the renderer writes a group of one
colour with one store. `planes` unpacks them into (9, 256, 256) bools for whoever asks.
Packing and reading out use the compiled kernels when they are there (display/fast.py), numpy
otherwise; both give the same bits.
"""

from __future__ import annotations

import threading

import numpy as np

from origami_repl.display.constants import SIZE

BITS = 3
LEVELS = 1 << BITS  # 8 levels per channel
PLANES = 3 * BITS

# Level L is shown as round(L * 255 / 7); 255 / 7 is never a half, so integer rounding is exact.
LEVEL_TO_BYTE = ((np.arange(LEVELS) * 255 * 2 + (LEVELS - 1)) // (2 * (LEVELS - 1))).astype(np.uint8)

# The inverse, as a 256-entry table; -1 marks bytes that are not one of the 8 allowed values.
_BYTE_TO_LEVEL = np.full(256, -1, dtype=np.int16)
_BYTE_TO_LEVEL[LEVEL_TO_BYTE] = np.arange(LEVELS)

_SHIFTS = np.arange(BITS, dtype=np.uint8)


class _Scratch(threading.local):
    """Per-thread read-out buffers (FrameStore._rgbx)."""

    def __init__(self):
        self.rgbx = np.empty((SIZE, SIZE, 4), dtype=np.uint8)


_scratch = _Scratch()

# Each 9-bit code's 24-bit colour as the bytes R, G, B, 0 of one native uint32 (for `_rgbx`).
_CODES = np.arange(1 << PLANES)
_WORDS = np.stack([LEVEL_TO_BYTE[(_CODES >> (BITS * c)) & (LEVELS - 1)] for c in range(3)]
                  + [np.zeros(1 << PLANES, dtype=np.uint8)], axis=1).view(np.uint32).reshape(-1)
_IDENTITY = np.arange(LEVELS, dtype=np.uint8)
GROUPS = SIZE * SIZE // 8  # eight-pixel groups: 32 per row


def _kernels():
    from origami_repl.display.fast import kernels

    return kernels()


def _pack(planes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(9, 256, 256) bool planes -> (low (8192,) uint64, high (8192,) uint8), the stored form."""
    packed = np.packbits(planes, axis=-1)  # (9, 256, 32)
    low = np.ascontiguousarray(packed[:PLANES - 1].transpose(1, 2, 0)).view(np.uint64)
    return low.reshape(GROUPS), np.ascontiguousarray(packed[PLANES - 1]).reshape(GROUPS)


def _unpack(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The inverse of `_pack`: (9, 256, 256) bool."""
    low_bytes = low.view(np.uint8).reshape(SIZE, SIZE // 8, PLANES - 1).transpose(2, 0, 1)
    packed = np.concatenate([low_bytes, high.reshape(1, SIZE, SIZE // 8)])
    return np.unpackbits(packed, axis=-1).view(bool)


def _empty() -> tuple[np.ndarray, np.ndarray]:
    return np.empty(GROUPS, dtype=np.uint64), np.empty(GROUPS, dtype=np.uint8)


class FrameStore:
    """Nine 256 x 256 bit-planes. Immutable: the planes are copied in and made read-only."""

    __slots__ = ("_low", "_high")

    def __init__(self, planes: np.ndarray):
        planes = np.asarray(planes)
        if planes.shape != (PLANES, SIZE, SIZE):
            raise ValueError(f"planes must have shape {(PLANES, SIZE, SIZE)}, got {planes.shape}")
        if planes.dtype != np.bool_:
            if not np.isin(planes, (0, 1)).all():
                raise ValueError("bit-planes hold only 0 and 1")
            planes = planes.astype(bool)
        self._set(*_pack(planes))

    def _set(self, low: np.ndarray, high: np.ndarray) -> None:
        low.setflags(write=False)
        high.setflags(write=False)
        self._low = low
        self._high = high

    @property
    def planes(self) -> np.ndarray:
        """(9, 256, 256) bool, read-only: plane k = channel * 3 + bit, indexed [Y - 1, X - 1]."""
        planes = _unpack(self._low, self._high)
        planes.setflags(write=False)
        return planes

    @classmethod
    def _adopt(cls, planes: np.ndarray) -> FrameStore:
        """Wrap (9, 256, 256) bool planes this module just built, packing them."""
        store = cls.__new__(cls)
        store._set(*_pack(planes))
        return store

    @classmethod
    def _from_packed(cls, low: np.ndarray, high: np.ndarray) -> FrameStore:
        """Wrap the stored form (see the module's docstring) a kernel just wrote, as it is."""
        store = cls.__new__(cls)
        store._set(low, high)
        return store

    @classmethod
    def blank(cls, background_levels: tuple[int, int, int]) -> FrameStore:
        """Every pixel set to one colour, given as (R, G, B) levels 0..7."""
        colour = np.asarray(background_levels, dtype=np.int64)
        if colour.shape != (3,):
            raise ValueError(f"a colour is three levels (R, G, B), got {background_levels!r}")
        return cls.from_levels(np.broadcast_to(colour, (SIZE, SIZE, 3)))

    @classmethod
    def from_levels(cls, levels: np.ndarray) -> FrameStore:
        """Pack (256, 256, 3) levels 0..7, indexed [Y - 1, X - 1], into the nine planes."""
        levels = np.asarray(levels)
        if levels.shape != (SIZE, SIZE, 3):
            raise ValueError(f"levels must have shape {(SIZE, SIZE, 3)}, got {levels.shape}")
        if not np.issubdtype(levels.dtype, np.integer):
            raise ValueError(f"levels must be integers, got {levels.dtype}")
        if levels.size and (levels.min() < 0 or levels.max() >= LEVELS):
            raise ValueError(f"levels must be 0..{LEVELS - 1}")
        K = _kernels()
        if K is not None:
            low, high = _empty()
            K.pack_levels(np.ascontiguousarray(levels, dtype=np.uint8), low, high)
            return cls._from_packed(low, high)
        by_channel = levels.astype(np.uint8).transpose(2, 0, 1)  # (3, 256, 256)
        bits = (by_channel[:, None] >> _SHIFTS[None, :, None, None]) & 1  # (3, 3, 256, 256)
        return cls._adopt(bits.reshape(PLANES, SIZE, SIZE).astype(bool))

    @classmethod
    def from_indexed(cls, colours: np.ndarray, index: np.ndarray) -> FrameStore:
        """Pack an indexed image: colours (m, 3) levels 0..7, index (256, 256) ints into them.

        The bits of each of the m colours are worked out once and then looked up per pixel,
        which is how the renderer fills the planes without touching per-pixel levels.
        """
        colours = np.asarray(colours)
        index = np.asarray(index)
        if colours.ndim != 2 or colours.shape[1] != 3 or index.shape != (SIZE, SIZE):
            raise ValueError("from_indexed takes colours (m, 3) and an index of shape (256, 256)")
        if colours.size and (colours.min() < 0 or colours.max() >= LEVELS):
            raise ValueError(f"levels must be 0..{LEVELS - 1}")
        if index.size and (index.min() < 0 or index.max() >= colours.shape[0]):
            raise ValueError("index points outside the colour table")
        K = _kernels()
        if K is not None:
            c = colours.astype(np.uint16)
            codes = np.ascontiguousarray(c[:, 0] | (c[:, 1] << 3) | (c[:, 2] << 6))
            low, high = _empty()
            K.pack_indexed(codes, np.ascontiguousarray(index, dtype=np.int64).reshape(-1), low,
                           high)
            return cls._from_packed(low, high)
        bits = (colours.astype(np.uint8).T[:, None, :] >> _SHIFTS[None, :, None]) & 1  # (3, 3, m)
        table = bits.reshape(PLANES, -1).astype(bool)
        return cls._adopt(np.take(table, index, axis=1))

    @classmethod
    def from_rgb24(cls, image: np.ndarray) -> FrameStore:
        """Inverse of `to_rgb24`: a (256, 256, 3) uint8 image, top row first, of allowed values."""
        image = np.asarray(image)
        if image.shape != (SIZE, SIZE, 3):
            raise ValueError(f"image must have shape {(SIZE, SIZE, 3)}, got {image.shape}")
        if image.dtype != np.uint8:
            raise ValueError(f"image must be uint8, got {image.dtype}")
        levels = _BYTE_TO_LEVEL[image]
        bad = levels < 0
        if bad.any():
            row, col, channel = np.argwhere(bad)[0]
            allowed = ", ".join(str(int(v)) for v in LEVEL_TO_BYTE)
            raise ValueError(
                f"value {int(image[row, col, channel])} at row {row}, column {col} is not one of "
                f"the 8 levels a 3-bit channel can show ({allowed})"
            )
        return cls.from_levels(levels[::-1])

    def _read(self, top_first: bool, lut: np.ndarray) -> np.ndarray | None:
        K = _kernels()
        if K is None:
            return None
        out = np.empty((SIZE, SIZE, 3), dtype=np.uint8)
        K.levels_of(self._low, self._high, top_first, lut, out)
        return out

    def levels(self) -> np.ndarray:
        """(256, 256, 3) uint8 levels 0..7, indexed [Y - 1, X - 1]."""
        fast = self._read(False, _IDENTITY)
        if fast is not None:
            return fast
        bits = self.planes.reshape(3, BITS, SIZE, SIZE).astype(np.uint8)
        by_channel = (bits << _SHIFTS[None, :, None, None]).sum(axis=1, dtype=np.uint8)
        return np.ascontiguousarray(by_channel.transpose(1, 2, 0))

    def _rgbx(self) -> np.ndarray | None:
        """to_rgb24 with a fourth byte 0 per pixel, (256, 256, 4) uint8, from the kernels; None
        without them. Pillow reads such rows ("RGBX") with a plain copy (export.to_image).

        The array is this thread's own, overwritten by its next call: a fresh 256 KB array
        each frame came from the system and was faulted in page by page (~15 us a frame of a
        replay's encoding), and the caller copies it at once anyway."""
        K = _kernels()
        if K is None:
            return None
        out = _scratch.rgbx
        K.words_of(self._low, self._high, _WORDS, out.reshape(-1).view(np.uint32))
        return out

    def to_rgb24(self) -> np.ndarray:
        """(256, 256, 3) uint8 image with row 0 the TOP row (Y = 256); level L as round(L*255/7)."""
        fast = self._read(True, LEVEL_TO_BYTE)
        if fast is not None:
            return fast
        return LEVEL_TO_BYTE[self.levels()[::-1]]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FrameStore):
            return NotImplemented
        return bool(np.array_equal(self._low, other._low)
                    and np.array_equal(self._high, other._high))

    __hash__ = None  # equal by contents, and numpy arrays are not hashable

    def __repr__(self) -> str:
        colours = np.unique(self.levels().reshape(-1, 3), axis=0).shape[0]
        return f"FrameStore({SIZE}x{SIZE}, {PLANES} planes, {colours} colours)"
