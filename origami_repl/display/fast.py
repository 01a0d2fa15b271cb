"""Whether the compiled kernels (_jit.py, numba) are used, and the renderer's fast path.

The numpy code in projection.py, raster.py, outline.py and framestore.py is the reference; the
kernels repeat it operation for operation, so both give the same frame store bit for bit.
The kernels are used when numba imports and ORIGAMI_NO_JIT is unset (or "0"); set
ORIGAMI_NO_JIT=1 to run the numpy reference everywhere. numba is imported on the first frame
drawn, not when the package is imported, so commands that draw nothing never pay for it.
"""

from __future__ import annotations

import os
import threading
import weakref
from dataclasses import dataclass

import numpy as np

from origami_repl.display.scene import Scene

from origami_repl.display.constants import BRIGHTNESS_NUDGE, COPLANAR, FACE_EDGE_ON, SIZE
from origami_repl.display.constants import PAD as _PAD

_kernels = None  # None: not decided yet; False: numpy only; else the _jit module


def kernels():
    """The compiled kernels module, or None when the numpy reference is to be used.

    Whenever numba imports (and ORIGAMI_NO_JIT is unset or "0"): the kernels compute what the
    reference computes with the same elementwise expressions in the same order (no BLAS, no
    numpy reduction whose order is numpy's own), so there is nothing about this machine's BLAS or
    numpy to check first."""
    global _kernels
    if _kernels is None:
        if os.environ.get("ORIGAMI_NO_JIT", "") not in ("", "0"):
            _kernels = False
        else:
            try:
                from origami_repl.display import _jit
            except ImportError:
                _kernels = False
            else:
                _kernels = _jit if _built_with_these_constants(_jit) else False
    return _kernels or None


def _built_with_these_constants(K) -> bool:
    """Whether the kernels (perhaps loaded from numba's cache) were compiled with constants.py's
    values; a stale build is not used, with a warning that says how to clear it."""
    from origami_repl.display import constants

    if K.constants_seen() == constants.kernel_constants():
        return True
    import warnings

    warnings.warn("the compiled drawing kernels were built with other constants than display/constants.py "
                  "(a stale cache in origami_repl/display/__pycache__): drawing with numpy instead; delete "
                  "that folder's *.nbi and *.nbc files to rebuild them", RuntimeWarning, stacklevel=2)
    return False


def use_kernels(enabled: bool) -> None:
    """Switch the compiled kernels on (if numba is there) or off, for this process."""
    global _kernels
    _kernels = None if enabled else False
    if enabled and kernels() is None:
        raise RuntimeError("the compiled kernels need numba, which does not import here")


@dataclass(frozen=True, eq=False)
class SceneArrays:
    """A scene's arrays in the dtypes and layout the kernels take, made once per scene."""

    tri: np.ndarray  # (t, 3) int64
    tri_face: np.ndarray  # (t,) int64
    face_area: np.ndarray  # (f,) float64
    rank_pos: np.ndarray  # (f,) int64: raster.layer_ranks
    rank_neg: np.ndarray  # (f,) int64
    # the face pairs of outline.flat_pairs: interior edges, then shared vertices (V, V)
    edge_a: np.ndarray  # (k,) int64: first face of each pair
    edge_b: np.ndarray  # (k,) int64
    edge_v: np.ndarray  # (k, 2) int64
    edge_creased: np.ndarray  # (k,) bool
    keys: np.ndarray  # (k,) int64: min face * f + max face, sorted
    key_edge: np.ndarray  # (k,) int64: the edge of each sorted key
    slot_key: np.ndarray  # hash of the distinct keys: the key in each slot, -1 if empty
    slot_start: np.ndarray  # the slot's key's first index in keys
    bits: int  # slot count = 2 ** bits; 0: no hash, the dense table instead
    dense: np.ndarray  # (f * f,) int32 when bits == 0: pair (a, b)'s first index in keys, or -1
    face_vstart: np.ndarray  # (f + 1,) int64: face g's vertices are face_verts[start[g]:start[g+1]]
    face_verts: np.ndarray  # the distinct vertices of each face's triangles, face by face
    face_count: int
    # the int64 arrays packed for `_jit.frame_packed` after a header of their sizes (one
    # argument where there were many: a compiled call costs ~75 ns an argument to dispatch;
    # the int64 fields above are views into it)
    ints: np.ndarray


# Up to this many faces the face pairs are a dense (f, f) int32 table (at most 1 MB), above
# it the hash.
DENSE_FACES = 512

_prepared: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def scene_arrays(scene: Scene) -> SceneArrays:
    got = _prepared.get(scene)
    if got is None:
        from origami_repl.display.outline import flat_pairs
        from origami_repl.display.raster import layer_ranks

        f = scene.face_count
        pair_faces, pair_ends, pair_creased = flat_pairs(scene)
        faces = np.ascontiguousarray(pair_faces.reshape(-1, 2))
        keys = faces.min(axis=1) * f + faces.max(axis=1)
        order = np.argsort(keys, kind="stable")
        sorted_keys = np.ascontiguousarray(keys[order])
        if f <= DENSE_FACES:
            # few faces: a dense (f, f) table of each pair's first index in the sorted keys
            bits = 0
            slot_key = slot_start = np.empty(0, dtype=np.int64)
            dense = np.full(f * f, -1, dtype=np.int32)
            distinct, first = np.unique(sorted_keys, return_index=True)
            a, b = distinct // max(f, 1), distinct % max(f, 1)
            dense[a * f + b] = first
            dense[b * f + a] = first
        else:
            bits = 3
            while (1 << bits) < 2 * keys.size:
                bits += 1
            slot_key = np.empty(1 << bits, dtype=np.int64)
            slot_start = np.empty(1 << bits, dtype=np.int64)
            kernels().pair_table(sorted_keys, bits, slot_key, slot_start)
            dense = np.empty(0, dtype=np.int32)
        tri = np.asarray(scene.triangles, dtype=np.int64).reshape(-1, 3)
        tri_face = np.asarray(scene.triangle_face, dtype=np.int64)
        # each face's distinct vertices (face-major, then vertex index), for _jit.classify_pairs
        pairs = np.unique(np.stack([np.repeat(tri_face, 3), tri.ravel()], axis=1), axis=0)
        face_vstart = np.zeros(f + 1, dtype=np.int64)
        np.cumsum(np.bincount(pairs[:, 0], minlength=f), out=face_vstart[1:])
        parts = {
            "tri": tri,
            "tri_face": tri_face,
            "edge_a": faces[:, 0],
            "edge_b": faces[:, 1],
            "edge_v": np.asarray(pair_ends, dtype=np.int64).reshape(-1, 2),
            "keys": sorted_keys,
            "key_edge": order.astype(np.int64),
            "slot_key": slot_key,
            "slot_start": slot_start,
            "face_vstart": face_vstart,
            "face_verts": pairs[:, 1],
        }
        parts["rank_pos"], parts["rank_neg"] = layer_ranks(scene.face_layer)
        ints, views = _pack_ints(parts, f, bits)
        got = SceneArrays(
            face_area=np.ascontiguousarray(np.asarray(scene.face_area, dtype=float).reshape(f)),
            edge_creased=np.ascontiguousarray(np.asarray(pair_creased, dtype=bool).reshape(-1)),
            bits=bits,
            dense=dense,
            face_count=f,
            ints=ints,
            **views,
        )
        _prepared[scene] = got
    return got


# _jit.frame_packed's header of `ints`: triangles, faces, face pairs, bits, hash slots, face
# vertices; then the arrays in this order, each flat
_INT_HEADER = 8
_INT_ORDER = ("tri", "tri_face", "edge_a", "edge_b", "edge_v", "keys", "key_edge", "slot_key",
              "slot_start", "face_vstart", "face_verts", "rank_pos", "rank_neg")


def _pack_ints(parts: dict, face_count: int, bits: int):
    """The int64 scene arrays in one array after their sizes (see _jit.frame_packed), and each
    array as a view into it, in its own shape."""
    sizes = [int(np.asarray(parts[name]).size) for name in _INT_ORDER]
    ints = np.zeros(_INT_HEADER + sum(sizes), dtype=np.int64)
    ints[:6] = (parts["tri"].shape[0], face_count, parts["edge_a"].shape[0], bits,
                parts["slot_key"].shape[0], parts["face_verts"].shape[0])
    views = {}
    at = _INT_HEADER
    for name, size in zip(_INT_ORDER, sizes):
        part = np.asarray(parts[name], dtype=np.int64)
        view = ints[at:at + size].reshape(part.shape)
        view[...] = part
        views[name] = view
        at += size
    return ints, views


_NO_CREASE = np.array([-1, -1, -1], dtype=np.int64)
_colour_cache: dict = {}


def _colours(value) -> np.ndarray:
    """A palette colour as the kernels take it, (3,) int64; None (no crease colour) as -1s."""
    if value is None:
        return _NO_CREASE
    got = _colour_cache.get(value)
    if got is None:
        got = _colour_cache[value] = np.asarray(value, dtype=np.int64)
    return got


class _Buffers(threading.local):
    """Per-thread work buffers, reused between frames (the kernels overwrite them whole)."""

    def __init__(self):
        # ids is -1 outside the columns row_lo..row_hi of each row (see _jit.rasterise), which
        # the kernels keep true from frame to frame; zbuf (int64 depth keys) and line need no
        # initial values. ids and zbuf run PAD entries past the last pixel: the raster walks
        # spans in whole chunks of four samples (see _jit.rasterise), never reading what it
        # left there
        self.ids = np.full(SIZE * SIZE + _PAD, -1, dtype=np.int32)
        self.zbuf = np.empty(SIZE * SIZE + _PAD, dtype=np.int64)
        self.line = np.empty(SIZE * SIZE, dtype=np.uint8)
        self.row_lo = np.full(SIZE, SIZE, dtype=np.int64)
        self.row_hi = np.full(SIZE, -1, dtype=np.int64)
        # each scene's face-pair classes ((f + 1)^2 bytes, see _jit.classify_pairs): written by
        # the kernels every frame, so one per thread
        self.classes = weakref.WeakKeyDictionary()

    def classes_of(self, arrays: "SceneArrays", K) -> np.ndarray:
        got = self.classes.get(arrays)
        if got is None:
            size = (arrays.face_count + 1) ** 2 if arrays.bits == 0 else 0
            got = self.classes[arrays] = np.full(size, K.OUTLINE, dtype=np.uint8)
        return got


_buffers = _Buffers()


_palettes: dict = {}
_consts = None


def _constants():
    """The reference's constants (imported late: render and projection import this module):
    BRIGHTNESS_NUDGE, COPLANAR, FACE_EDGE_ON, view_rotation."""
    global _consts
    if _consts is None:
        from origami_repl.display.projection import view_rotation

        _consts = (BRIGHTNESS_NUDGE, COPLANAR, FACE_EDGE_ON, view_rotation)
    return _consts


def _palette_colours(palette) -> np.ndarray:
    """(5, 3) int64 front, back, background, outline, crease (-1s for none) of a palette."""
    key = (palette.front, palette.back, palette.background, palette.outline, palette.crease)
    got = _palettes.get(key)
    if got is None:
        got = np.ascontiguousarray(np.stack([_colours(v) for v in key]).astype(np.int64))
        if len(_palettes) > 256:
            _palettes.clear()
        _palettes[key] = got
    return got


_packed_views: dict = {}


def _packed_view(view) -> np.ndarray:
    """_jit.project's view argument: the view's rotation R = R_x(theta) R_y(turn) R_z(rotate)
    (9, row-major, projection.view_rotation: the nine floats the reference multiplies by), the
    pivot (3), scale, centre X, centre Y, then the reference's BRIGHTNESS_NUDGE, COPLANAR and
    FACE_EDGE_ON: 18 float64."""
    key = (view.theta_deg, view.rotate_deg, view.turn_deg, view.pivot, view.scale, view.centre)
    got = _packed_views.get(key)
    if got is None:
        nudge, coplanar, edge_on, view_rotation = _constants()
        got = np.concatenate([view_rotation(view).reshape(9), np.asarray(view.pivot),
                              [view.scale, view.centre[0], view.centre[1], nudge, coplanar,
                               edge_on]])
        got = np.ascontiguousarray(got, dtype=np.float64)
        if len(_packed_views) > 256:
            _packed_views.clear()
        _packed_views[key] = got
    return got


def draw_frame(scene: Scene, positions, view, palette, outlines: bool):
    """One frame's stored form (low, high) with one kernel call (`_jit.frame_packed`); the
    buffers keep its ids and depth keys (`frame_buffers`) until this thread draws the next."""
    K = kernels()
    arrays = scene_arrays(scene)
    if type(positions) is not np.ndarray or positions.dtype != np.float64 \
            or not positions.flags.c_contiguous:
        positions = np.ascontiguousarray(positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[0] != 3:
        raise ValueError(f"positions must be a (3, n) matrix, got shape {positions.shape}")
    low = np.empty(SIZE * SIZE // 8, dtype=np.uint64)
    high = np.empty(SIZE * SIZE // 8, dtype=np.uint8)
    buf = _buffers
    status = K.frame_packed(positions, _packed_view(view), arrays.ints, arrays.face_area,
                            arrays.dense, arrays.edge_creased, buf.classes_of(arrays, K),
                            _palette_colours(palette), bool(outlines), buf.ids, buf.zbuf,
                            buf.line, low, high, buf.row_lo, buf.row_hi)
    if status:
        raise ValueError("positions must be finite numbers")
    return low, high


def frame_buffers() -> tuple[np.ndarray, np.ndarray]:
    """(ids, keys) (256, 256) int64 of the frame this thread drew last, as the reference's
    rasterise returns them (copies)."""
    K = kernels()
    buf = _buffers
    keys = np.empty(SIZE * SIZE, dtype=np.int64)
    K.depth_at(buf.ids, buf.zbuf, keys)
    ids = buf.ids[:SIZE * SIZE].astype(np.int64).reshape(SIZE, SIZE)
    return ids, keys.reshape(SIZE, SIZE)


def drew_nothing() -> bool:
    """Whether the frame this thread drew last shows no face on any pixel (as the reference
    asks of its ids; `_jit.drew_any` stops at the first face pixel in the row spans)."""
    buf = _buffers
    return not kernels().drew_any(buf.ids, buf.row_lo, buf.row_hi)
