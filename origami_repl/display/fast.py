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

SIZE = 256  # framestore.SIZE (not imported: framestore imports this module)

_kernels = None  # None: not decided yet; False: numpy only; else the _jit module


def kernels():
    """The compiled kernels module, or None when the numpy reference is to be used."""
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
                _kernels = _jit
                _check_reduction_orders(_jit)
                _check_matmul(_jit)
    return _kernels or None


_fused = False  # whether `_jit.frame` may do the norms and dot products itself


def _check_reduction_orders(K) -> None:
    """Let `_jit.frame` sum the norms and coplanarity dot products itself only if it sums them
    exactly as this numpy does (np.linalg.norm and np.einsum choose their own order)."""
    global _fused
    rng = np.random.default_rng(12345)
    ok = True
    for count in (1, 2, 3, 4, 5, 7, 8, 9, 16, 17, 31, 64, 100, 257, 1000, 4099):
        a = rng.normal(size=(count, 3)) * np.exp(rng.normal(size=(count, 3)) * 4)
        b = rng.normal(size=(count, 3))
        norm = np.empty(count)
        dot = np.empty(count)
        K.reduction_orders(a, b, norm, dot)
        if not (np.array_equal(norm, np.linalg.norm(a, axis=1))
                and np.array_equal(dot, np.einsum("ij,ij->i", a, b))):
            ok = False
            break
    _fused = ok


_matmul = False  # whether `_jit.frame_packed` may do view_space's matmul itself


def _check_matmul(K) -> None:
    """Let `_jit.frame_packed` do view_space's (3, 3) @ (3, n) itself only if it gives this
    numpy's matmul bit for bit (the BLAS numpy calls chooses its own arithmetic: here each
    element is a fused multiply-add chain) on a probe of sizes, rotations and magnitudes."""
    global _matmul
    from origami_repl.display.projection import rotation_x

    rng = np.random.default_rng(54321)
    ok = True
    for count in (1, 2, 3, 4, 5, 6, 7, 8, 9, 15, 16, 17, 25, 31, 33, 64, 81, 100, 257, 289,
                  1000, 1089, 4099):
        for rotation in (rotation_x(float(rng.uniform(-180, 180))), rng.normal(size=(3, 3))):
            positions = rng.normal(size=(3, count)) * np.exp(rng.normal(size=(3, count)) * 3)
            pivot = rng.normal(size=3) * 50
            got = np.empty((3, count))
            K.view_space(positions, rotation, pivot, got)
            if not np.array_equal(got, rotation @ (positions - pivot[:, None])):
                ok = False
                break
        if not ok:
            break
    _matmul = ok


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
    face_layer: np.ndarray  # (f,) float64
    edge_a: np.ndarray  # (k,) int64: first face of each interior edge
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
    # the same arrays packed for `_jit.frame_packed` (one argument where there were many: a
    # compiled call costs ~75 ns an argument to dispatch): the int64 ones after a header of
    # their sizes (the int64 fields above are views into it), and face_area, face_layer
    ints: np.ndarray
    floats: np.ndarray  # (2, f) float64


# Up to this many faces the face pairs are a dense (f, f) int32 table (at most 1 MB), above
# it the hash.
DENSE_FACES = 512

_prepared: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def scene_arrays(scene: Scene) -> SceneArrays:
    got = _prepared.get(scene)
    if got is None:
        f = scene.face_count
        faces = np.ascontiguousarray(np.asarray(scene.edge_faces, dtype=np.int64).reshape(-1, 2))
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
            "edge_v": np.asarray(scene.edge_vertices, dtype=np.int64).reshape(-1, 2),
            "keys": sorted_keys,
            "key_edge": order.astype(np.int64),
            "slot_key": slot_key,
            "slot_start": slot_start,
            "face_vstart": face_vstart,
            "face_verts": pairs[:, 1],
        }
        ints, views = _pack_ints(parts, f, bits)
        floats = np.stack([np.asarray(scene.face_area, dtype=float).reshape(f),
                           np.asarray(scene.face_layer, dtype=float).reshape(f)])
        got = SceneArrays(
            face_area=floats[0],
            face_layer=floats[1],
            edge_creased=np.ascontiguousarray(
                np.asarray(scene.edge_creased, dtype=bool).reshape(-1)),
            bits=bits,
            dense=dense,
            face_count=f,
            ints=ints,
            floats=floats,
            **views,
        )
        _prepared[scene] = got
    return got


# _jit.frame_packed's header of `ints`: triangles, faces, interior edges, bits, hash slots, face
# vertices; then the arrays in this order, each flat
_INT_HEADER = 8
_INT_ORDER = ("tri", "tri_face", "edge_a", "edge_b", "edge_v", "keys", "key_edge", "slot_key",
              "slot_start", "face_vstart", "face_verts")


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
        # the kernels keep true from frame to frame; zbuf and line need no initial values.
        # ids and zbuf run PAD entries past the last pixel: the raster walks spans in whole
        # chunks of four samples (see _jit.rasterise), never reading what it left there
        self.ids = np.full(SIZE * SIZE + _PAD, -1, dtype=np.int32)
        self.zbuf = np.empty(SIZE * SIZE + _PAD, dtype=float)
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


_PAD = 8  # _jit.PAD (not imported: _jit imports numba)
_buffers = _Buffers()


_palettes: dict = {}
_views: dict = {}
_consts = None


def _constants():
    """The reference's constants (imported late: render and projection import this module)."""
    global _consts
    if _consts is None:
        from origami_repl.display.outline import COPLANAR
        from origami_repl.display.projection import BRIGHTNESS_NUDGE, rotation_x
        from origami_repl.display.render import LAYER_EPS

        _consts = (LAYER_EPS, BRIGHTNESS_NUDGE, COPLANAR, rotation_x)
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


def _view_of(view):
    """(R_x(theta) (3, 3), pivot (3, 1), scale, centre X, centre Y, 0.5 scale**2, scale**2,
    pivot (3,)) as view_space and draw_packed compute them."""
    key = (view.theta_deg, view.pivot, view.scale, view.centre)
    got = _views.get(key)
    if got is None:
        rotation_x = _constants()[3]
        pivot = np.asarray(view.pivot)
        got = (rotation_x(view.theta_deg), pivot[:, None], view.scale, view.centre[0],
               view.centre[1], 0.5 * view.scale**2, view.scale**2, np.ascontiguousarray(pivot))
        if len(_views) > 256:
            _views.clear()
        _views[key] = got
    return got


_packed_views: dict = {}


def _packed_view(view) -> np.ndarray:
    """_jit.frame_packed's view argument: R_x(theta) (9, row-major), the pivot (3), scale, centre
    X, centre Y, 0.5 scale**2, scale**2 (as `_view_of` computes them), then the reference's
    LAYER_EPS, BRIGHTNESS_NUDGE and COPLANAR: 20 float64."""
    key = (view.theta_deg, view.pivot, view.scale, view.centre)
    got = _packed_views.get(key)
    if got is None:
        rotation, _, scale, cx, cy, half_scale2, scale2, pivot = _view_of(view)
        layer_eps, nudge, coplanar, _ = _constants()
        got = np.concatenate([rotation.reshape(9), pivot,
                              [scale, cx, cy, half_scale2, scale2, layer_eps, nudge, coplanar]])
        got = np.ascontiguousarray(got, dtype=np.float64)
        if len(_packed_views) > 256:
            _packed_views.clear()
        _packed_views[key] = got
    return got


def draw_frame(scene: Scene, positions, view, palette, outlines: bool):
    """One frame's stored form (low, high) with one kernel call (`_jit.frame`), or None when
    this frame needs `draw_packed` (the reductions' order not confirmed, unusual positions,
    a brightness out of the kernel's range): the same bits either way."""
    if not _fused or type(positions) is not np.ndarray or positions.dtype != np.float64 \
            or positions.ndim != 2 or positions.shape[0] != 3:
        return None
    K = kernels()
    if K is None:
        return None
    arrays = scene_arrays(scene)
    low = np.empty(SIZE * SIZE // 8, dtype=np.uint64)
    high = np.empty(SIZE * SIZE // 8, dtype=np.uint8)
    buf = _buffers
    if _matmul:  # view_space in the kernel, the same bits as numpy's matmul (_check_matmul)
        # C order, as the kernel was compiled for (another layout would compile anew)
        status = K.frame_packed(np.ascontiguousarray(positions), _packed_view(view),
                                arrays.ints, arrays.floats, arrays.dense, arrays.edge_creased,
                                buf.classes_of(arrays, K), _palette_colours(palette),
                                bool(outlines), buf.ids, buf.zbuf, buf.line, low, high, buf.row_lo,
                                buf.row_hi)
    else:
        rotation, pivot, scale, cx, cy, half_scale2, scale2, _ = _view_of(view)
        layer_eps, nudge, coplanar, _ = _constants()
        # view_space, as numpy does
        status = K.frame(rotation @ (positions - pivot), scale, cx, cy, half_scale2, scale2,
                         arrays.tri, arrays.tri_face, arrays.face_count, arrays.face_area,
                         arrays.face_layer, layer_eps, nudge, coplanar, arrays.edge_a,
                         arrays.edge_b, arrays.slot_key, arrays.slot_start, arrays.bits,
                         arrays.dense, buf.classes_of(arrays, K), arrays.keys, arrays.key_edge,
                         arrays.edge_v, arrays.edge_creased, arrays.face_vstart,
                         arrays.face_verts, _palette_colours(palette), bool(outlines), buf.ids,
                         buf.zbuf, buf.line, low, high, buf.row_lo, buf.row_hi)
    if status:
        return None
    return low, high


def drew_nothing() -> bool:
    """Whether the frame this thread drew last shows no face on any pixel (as the reference
    asks of its ids; `_jit.drew_any` stops at the first face pixel in the row spans)."""
    buf = _buffers
    return not kernels().drew_any(buf.ids, buf.row_lo, buf.row_hi)


def draw_packed(scene: Scene, positions: np.ndarray, view, palette, outlines: bool,
                want_buffers: bool = False):
    """One frame into the frame store's stored form (low, high) with the kernels.

    Returns ((low, high), ids, zbuf); ids and zbuf (256, 256) are copies when want_buffers,
    else None.
    The face quantities whose numpy order of summation is an implementation detail (the norms,
    the einsum of coplanarity) are computed here with the very calls the reference makes.
    """
    from origami_repl.display.projection import BRIGHTNESS_NUDGE, MAX_BRIGHTNESS, view_space
    from origami_repl.display.outline import COPLANAR
    from origami_repl.display.render import LAYER_EPS

    K = kernels()
    arrays = scene_arrays(scene)
    f = scene.face_count
    p = view_space(positions, view)
    n = p.shape[1]
    X = np.empty(n)
    Y = np.empty(n)
    depth = np.empty(n)
    face_cross = np.empty((f, 3))
    K.face_cross(p, view.scale, view.centre[0], view.centre[1], arrays.tri, arrays.tri_face, f,
                 X, Y, depth, face_cross)
    # numpy's own norm (its order of summation is numpy's business), the rest per face in the
    # kernel, each step as project_faces and _visible_faces write it.
    length = np.linalg.norm(face_cross, axis=1)
    normals = np.empty((f, 3))
    brightness = np.empty(f, dtype=np.int64)
    face_offset = np.empty(f)
    front = np.empty(f, dtype=np.bool_)
    if not K.face_quantities(face_cross, length, 0.5 * view.scale**2, view.scale**2,
                             arrays.face_area, arrays.face_layer, LAYER_EPS, BRIGHTNESS_NUDGE,
                             normals, brightness, face_offset, front):
        signed_area = 0.5 * view.scale**2 * face_cross[:, 2]
        ratio = np.divide(np.abs(signed_area) / view.scale**2, arrays.face_area,
                          out=np.zeros_like(arrays.face_area), where=arrays.face_area > 0)
        level = np.floor(8 * ratio + BRIGHTNESS_NUDGE).astype(np.int64)
        brightness = np.clip(level, 0, MAX_BRIGHTNESS)

    if outlines and arrays.edge_a.size:
        coplanar = np.abs(np.einsum("ij,ij->i", normals[arrays.edge_a],
                                    normals[arrays.edge_b])) > COPLANAR
    else:
        coplanar = np.zeros(arrays.edge_a.size, dtype=bool)

    table = np.empty(2 * f + 2, dtype=np.uint16)
    K.colour_table(front, brightness, _colours(palette.front), _colours(palette.back),
                   _colours(palette.background), _colours(palette.outline),
                   _colours(palette.crease), table)
    low = np.empty(SIZE * SIZE // 8, dtype=np.uint64)
    high = np.empty(SIZE * SIZE // 8, dtype=np.uint8)
    buf = _buffers
    K.draw(X, Y, depth, arrays.tri, arrays.tri_face, face_offset, f, arrays.slot_key,
           arrays.slot_start, arrays.bits, arrays.dense, buf.classes_of(arrays, K), arrays.keys,
           arrays.key_edge, coplanar, arrays.edge_a, arrays.edge_b, arrays.edge_v,
           arrays.edge_creased, arrays.face_vstart, arrays.face_verts, table, bool(outlines), buf.ids, buf.zbuf, buf.line, low, high,
           buf.row_lo, buf.row_hi)
    if want_buffers:
        zbuf = np.empty(SIZE * SIZE)
        K.depth_at(buf.ids, buf.zbuf, zbuf)
        ids = buf.ids[:SIZE * SIZE].astype(np.int64).reshape(SIZE, SIZE)
        return (low, high), ids, zbuf.reshape(SIZE, SIZE)
    return (low, high), None, None
