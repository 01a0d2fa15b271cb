"""Compiled (numba) kernels for the renderer's per-pixel work and the frame store's bit-planes.

Every kernel repeats, operation for operation, the numpy reference it stands for (projection.py,
raster.py, outline.py, framestore.py): the same IEEE operations on the same operands in the same
order, no fast-math (so no fused multiply-add contraction), so results are bit-for-bit those of
the reference, not merely close. The reference writes its arithmetic out elementwise in a fixed
order (no BLAS matmul, no einsum, no np.linalg.norm or hypot, whose order or rounding is a
library's choice), so the two agree by construction on any CPU and any BLAS; the raster's and
the outlines' decisions are integer arithmetic on snapped coordinates. The reference stays the
specification; tests/display/test_fast_render.py checks the two against each other.

This module imports numba; `origami_repl.display.fast` decides whether it is used at all.
Compiled code is cached next to this file (cache=True), so only the first run on a machine pays
for compilation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.cpython.unsafe.numbers import trailing_zeros
from numba.extending import intrinsic
from llvmlite import ir

# The renderer's numbers, from their one definition (frozen into each kernel as it compiles;
# constants_seen below reports them, and fast.kernels() checks them before use).
from origami_repl.display.constants import (DEPTH_BITS, DEPTH_LIMIT, DEPTH_SCALE, EMPTY, GUARD, MAX_BRIGHTNESS,
                                            ON_EDGE, PAD, RANK_BITS, SIZE, SLOPE_LIMIT, SUBPIXEL)

_M1 = np.uint64(0x00AA00AA00AA00AA)
_M2 = np.uint64(0x0000CCCC0000CCCC)
_M3 = np.uint64(0x00000000F0F0F0F0)
_PACK = np.uint64(0x8040201008040201)
_BYTE = np.uint64(0xFF)
_HASH = np.uint64(0x9E3779B97F4A7C15)  # Fibonacci hashing of face-pair keys
_LOW7 = np.uint64(0x7F7F7F7F7F7F7F7F)  # each byte's bits 0-6 (words_of: a byte all 0s or 1s)
_LSB = np.uint64(0x0101010101010101)  # each byte's bit 0
_GATHER = np.uint64(0x0102040810204080)  # bit 8 k -> bit 56 + k under multiplication
_ONES = np.uint64(0x0101010101010101)  # one in each byte


def _set_bit_positions():
    """For each 8-bit mask, the positions of its set bits as bytes 0, 1, ... of a uint64."""
    out = np.zeros(256, dtype=np.uint64)
    for mask in range(256):
        value = 0
        for n, k in enumerate(b for b in range(8) if mask >> b & 1):
            value |= k << (8 * n)
        out[mask] = value
    return out


_POSITIONS = _set_bit_positions()


@intrinsic
def _popcount(typingctx, x):
    """The number of bits set in a uint64 (LLVM's ctpop: one instruction where the CPU has it)."""
    sig = types.uint64(types.uint64)

    def codegen(context, builder, signature, args):
        return builder.ctpop(args[0])

    return sig, codegen


@intrinsic
def _store8(typingctx, array, index, value):
    """Store value's 8 bytes (little-endian) at array[index:index + 8] of a uint8 array, any
    alignment; the caller keeps index + 8 within the array."""
    if not (isinstance(array, types.Array) and array.dtype == types.uint8):
        return None
    sig = types.void(array, types.uint64, types.uint64)

    def codegen(context, builder, signature, args):
        arr = context.make_array(signature.args[0])(context, builder, args[0])
        ptr = builder.gep(arr.data, [args[1]])
        ptr = builder.bitcast(ptr, ir.IntType(64).as_pointer())
        builder.store(args[2], ptr, align=1)
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _differ8(typingctx, ids, a, b):
    """Bit k set iff ids[a + k] != ids[b + k], k < 8 (int32 ids; the caller keeps both eight
    within the array): one compare of eight lanes where the CPU has vectors."""
    if not (isinstance(ids, types.Array) and ids.dtype == types.int32):
        return None
    sig = types.uint64(ids, types.uint64, types.uint64)

    def codegen(context, builder, signature, args):
        lanes = ir.VectorType(ir.IntType(32), 8)
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        x = builder.load(builder.bitcast(builder.gep(data, [args[1]]), lanes.as_pointer()),
                         align=4)
        y = builder.load(builder.bitcast(builder.gep(data, [args[2]]), lanes.as_pointer()),
                         align=4)
        bits = builder.bitcast(builder.icmp_unsigned("!=", x, y), ir.IntType(8))
        return builder.zext(bits, ir.IntType(64))

    return sig, codegen


@njit(cache=True, nogil=True, inline="always")
def _snap(v):
    """projection.snap of one coordinate: clamped to +-GUARD (NaN to -GUARD), then
    floor(v SUBPIXEL + 0.5) as int64."""
    v = v if v >= -GUARD else -GUARD
    v = GUARD if v > GUARD else v
    return np.int64(np.floor(v * SUBPIXEL + 0.5))


@njit(cache=True, nogil=True, inline="always")
def _quantise(v, limit):
    """projection._quantise: v clamped to +-limit (NaN to 0), in units of 2^-DEPTH_BITS,
    rounded to an int64."""
    v = v if v >= -limit else (-limit if v < -limit else 0.0)
    v = limit if v > limit else v
    return np.int64(np.floor(v * DEPTH_SCALE + 0.5))


@njit(cache=True, nogil=True)
def project(positions, view, tri, tri_face, face_count, face_area, face_vstart, face_verts,
            rank_pos, rank_neg, p, X, Y, xi, yi, fc, normals, side, brightness, plane, rank):
    """projection.project_faces and the layer ranks of render._visible_faces, the same
    expressions in the same order (no FMA contraction without fastmath: the same bits).

    view (18,): the view's rotation R = R_x(theta) R_y(turn) R_z(rotate), row-major (9, as
    projection.view_rotation composes it: the reference multiplies by the same nine floats),
    the pivot (3), scale, centre X, centre Y, BRIGHTNESS_NUDGE, COPLANAR, FACE_EDGE_ON
    (fast._packed_view). Out: p (3, n) view space;
    X, Y (n,) the snapped screen coordinates as floats, xi, yi (n,) as int64; fc, normals
    (f, 3); side, brightness (f,) int64; plane (f, 3) int64; rank (f,) int64.
    """
    n = positions.shape[1]
    scale = view[12]
    cx = view[13]
    cy = view[14]
    nudge = view[15]
    edge_on = view[17]
    depth = np.empty(n)
    Xf = np.empty(n)
    Yf = np.empty(n)
    for v in range(n):
        d0 = positions[0, v] - view[9]
        d1 = positions[1, v] - view[10]
        d2 = positions[2, v] - view[11]
        p0 = view[0] * d0 + view[1] * d1 + view[2] * d2
        p1 = view[3] * d0 + view[4] * d1 + view[5] * d2
        p2 = view[6] * d0 + view[7] * d1 + view[8] * d2
        p[0, v] = p0
        p[1, v] = p1
        p[2, v] = p2
        xv = scale * p0 + cx
        yv = scale * p1 + cy
        Xf[v] = xv
        Yf[v] = yv
        depth[v] = scale * p2
        xi[v] = _snap(xv)
        yi[v] = _snap(yv)
        X[v] = xi[v] / float(SUBPIXEL)
        Y[v] = yi[v] / float(SUBPIXEL)
    f = face_count
    for g in range(f):
        fc[g, 0] = 0.0
        fc[g, 1] = 0.0
        fc[g, 2] = 0.0
    for t in range(tri.shape[0]):
        a, b, c = tri[t, 0], tri[t, 1], tri[t, 2]
        u0 = p[0, b] - p[0, a]
        u1 = p[1, b] - p[1, a]
        u2 = p[2, b] - p[2, a]
        v0 = p[0, c] - p[0, a]
        v1 = p[1, c] - p[1, a]
        v2 = p[2, c] - p[2, a]
        g = tri_face[t]
        fc[g, 0] += u1 * v2 - u2 * v1
        fc[g, 1] += u2 * v0 - u0 * v2
        fc[g, 2] += u0 * v1 - u1 * v0
    for g in range(f):
        fx = fc[g, 0]
        fy = fc[g, 1]
        fz = fc[g, 2]
        length = math.sqrt(fx * fx + fy * fy + fz * fz)
        for i in range(3):
            normals[g, i] = fc[g, i] / length if length > 0 else 0.0
        nz = normals[g, 2]
        s = 1 if nz > edge_on else (-1 if nz < -edge_on else 0)
        side[g] = s
        area = face_area[g]
        ratio = (0.5 * abs(fz)) / area if area > 0 else 0.0
        level = 8 * ratio + nudge
        level = level if level >= 0.0 else 0.0
        level = float(MAX_BRIGHTNESS) if level > MAX_BRIGHTNESS else level
        brightness[g] = np.int64(np.floor(level))
        if s != 0:
            A = -fx / fz
            B = -fy / fz
            w = face_verts[face_vstart[g]]
            C = (depth[w] - A * Xf[w]) - B * Yf[w]
        else:
            A = 0.0
            B = 0.0
            C = 0.0
        plane[g, 0] = _quantise(A, SLOPE_LIMIT)
        plane[g, 1] = _quantise(B, SLOPE_LIMIT)
        plane[g, 2] = _quantise(C, DEPTH_LIMIT)
        rank[g] = rank_pos[g] if s > 0 else rank_neg[g]


@njit(cache=True, nogil=True, inline="always")
def _floor_div_near(num, m):
    """floor(num / m) for m > 0 exactly when it lies within -3..SIZE + 3, else some value
    beyond that end (the caller clips): a float estimate, within 1e-13 of num / m there, put
    right by one exact integer test each way (no integer division: those do not vectorise)."""
    q = float(num) / float(m)
    q = q if q >= -3.0 else -3.0
    q = SIZE + 3.0 if q > SIZE + 3.0 else q
    k = np.int64(np.floor(q))
    k = k + 1 if m * (k + 1) <= num else k
    k = k - 1 if m * k > num else k
    return k


@njit(cache=True, nogil=True, error_model="numpy")
def rasterise(xi, yi, tri, tri_face, side, plane, rank, ids, zbuf, row_lo, row_hi):
    """Z-buffer the triangles into flat ids (int32) and zbuf (int64 depth keys), in place.

    Reference: raster.rasterise and raster.row_spans (the same integers: the edge functions at
    pixel centres with the top-left rule, each row's span exactly, the key (A X + B Y + C)
    2^16 + layer rank). Triangles of edge-on faces (side 0) and of zero snapped area are left
    out. The largest key wins; on equal keys the larger id, as the reference's two
    np.maximum.at passes decide.

    The previous frame's rows cleared first (`_clear_rows`); then per triangle its corners and
    rows (`_triangle_rows`), every row's span (`_row_spans`: one exact floor per edge and row,
    `_floor_div_near`, no branch, so LLVM does several rows at once), then the spans' samples
    (`_sample_spans`), all inlined (inline="always"), each span walked in whole chunks of four
    samples, the lanes beyond the span writing back what they read (ids and zbuf hold the
    65536 pixels and at least PAD more, never read), so there is no scalar remainder loop. zbuf is only meaningful where ids >= 0 (it is never cleared); `depth_at`
    reads it as EMPTY elsewhere, as the reference's buffer holds it.

    row_lo, row_hi (256,) int64: on entry the columns (0-based, inclusive) of each row the
    previous frame may have drawn in (ids is -1 everywhere else), which are cleared; on return
    the same for this frame, so later passes skip what no triangle reached. An empty row has
    lo > hi.
    """
    span_lo = np.empty(SIZE + 8, dtype=np.int64)
    span_hi = np.empty(SIZE + 8, dtype=np.int64)
    _clear_rows(ids, row_lo, row_hi)
    for t in range(tri.shape[0]):
        g = tri_face[t]
        if side[g] == 0:
            continue
        x0, y0, x1, y1, x2, y2, row0, row1 = _triangle_rows(xi, yi, tri, t)
        if row0 > row1:
            continue
        _row_spans(x0, y0, x1, y1, x2, y2, row0, row1, span_lo, span_hi)
        _sample_spans(g, plane, rank, row0, row1, span_lo, span_hi, ids, zbuf, row_lo, row_hi)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _clear_rows(ids, row_lo, row_hi):
    """rasterise's start: ids back to -1 in the row spans the previous frame drew in, and the
    spans emptied (lo > hi) for this frame's triangles to widen."""
    for r in range(SIZE):
        for i in range(np.uint64(r * SIZE + row_lo[r]), np.uint64(r * SIZE + row_hi[r] + 1)):
            ids[i] = -1
        row_lo[r] = SIZE
        row_hi[r] = -1


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _triangle_rows(xi, yi, tri, t):
    """Triangle t's snapped corners, clockwise on the screen (x0, y0, x1, y1, x2, y2), and the
    rows (1-based, inclusive) whose pixel centres it may cover, row0 > row1 when none (also
    for zero snapped area)."""
    v0, v1, v2 = tri[t, 0], tri[t, 1], tri[t, 2]
    x0, x1, x2 = xi[v0], xi[v1], xi[v2]
    y0, y1, y2 = yi[v0], yi[v1], yi[v2]
    area2 = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if area2 == 0:
        return x0, y0, x1, y1, x2, y2, np.int64(1), np.int64(0)
    if area2 < 0:  # counter-clockwise
        x1, x2 = x2, x1
        y1, y2 = y2, y1
    ymin = min(y0, min(y1, y2))
    ymax = max(y0, max(y1, y2))
    row0 = -((-ymin) >> np.int64(8))  # ceil(ymin / 256): SUBPIXEL is 2^8
    row1 = ymax >> np.int64(8)
    row0 = max(row0, np.int64(1))
    row1 = min(row1, np.int64(SIZE))
    return x0, y0, x1, y1, x2, y2, row0, row1


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _row_spans(x0, y0, x1, y1, x2, y2, row0, row1, span_lo, span_hi):
    """Each row's span of a clockwise triangle, span_lo[r]..span_hi[r] (1-based columns, empty
    when lo > hi), rows row0..row1: raster.row_spans' exact bounds, one `_floor_div_near` per
    edge and row and no branch, so LLVM does several rows at once."""
    S = np.int64(SUBPIXEL)
    # the edges a -> b: 0 -> 1, 1 -> 2, 2 -> 0; per edge c(Y) = c0 + k Y, the bound's
    # numerator sign * c + u and divisor m (see raster.row_spans)
    dx0 = x1 - x0
    dy0 = y1 - y0
    dx1 = x2 - x1
    dy1 = y2 - y1
    dx2 = x0 - x2
    dy2 = y0 - y2
    t0 = np.int64((dy0 < 0) | ((dy0 == 0) & (dx0 < 0)))
    t1 = np.int64((dy1 < 0) | ((dy1 == 0) & (dx1 < 0)))
    t2 = np.int64((dy2 < 0) | ((dy2 == 0) & (dx2 < 0)))
    c00 = dy0 * x0 - dx0 * y0
    c01 = dy1 * x1 - dx1 * y1
    c02 = dy2 * x2 - dx2 * y2
    k0 = S * dx0
    k1 = S * dx1
    k2 = S * dx2
    m0 = S * abs(dy0) if dy0 != 0 else S
    m1 = S * abs(dy1) if dy1 != 0 else S
    m2 = S * abs(dy2) if dy2 != 0 else S
    for r in range(row0, row1 + 1):
        lo = np.int64(1)
        hi = np.int64(SIZE)
        c = c00 + k0 * r
        q = _floor_div_near(c + t0 - 1 if dy0 > 0 else -c - t0, m0)
        hi = min(hi, q) if dy0 > 0 else hi
        lo = max(lo, q + 1) if dy0 < 0 else lo
        lo = SIZE + 1 if (dy0 == 0) & (c + t0 <= 0) else lo
        c = c01 + k1 * r
        q = _floor_div_near(c + t1 - 1 if dy1 > 0 else -c - t1, m1)
        hi = min(hi, q) if dy1 > 0 else hi
        lo = max(lo, q + 1) if dy1 < 0 else lo
        lo = SIZE + 1 if (dy1 == 0) & (c + t1 <= 0) else lo
        c = c02 + k2 * r
        q = _floor_div_near(c + t2 - 1 if dy2 > 0 else -c - t2, m2)
        hi = min(hi, q) if dy2 > 0 else hi
        lo = max(lo, q + 1) if dy2 < 0 else lo
        lo = SIZE + 1 if (dy2 == 0) & (c + t2 <= 0) else lo
        span_lo[r] = min(max(lo, np.int64(1)), np.int64(SIZE + 1))
        span_hi[r] = min(max(hi, np.int64(0)), np.int64(SIZE))


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _sample_spans(g, plane, rank, row0, row1, span_lo, span_hi, ids, zbuf, row_lo, row_hi):
    """Face g's samples in the spans of rows row0..row1 (`_row_spans`) into ids and zbuf where
    its key wins, and row_lo, row_hi widened to them: each span in whole chunks of four
    samples, the lanes beyond it writing back what they read (no scalar remainder loop)."""
    ak = plane[g, 0] << np.int64(RANK_BITS)
    bp = plane[g, 1]
    cp = plane[g, 2]
    rk = rank[g]
    sid = np.int32(g)
    for r in range(row0, row1 + 1):
        col0 = span_lo[r]
        col1 = span_hi[r]
        if col0 > col1:
            continue
        if col0 - 1 < row_lo[r - 1]:
            row_lo[r - 1] = col0 - 1
        if col1 - 1 > row_hi[r - 1]:
            row_hi[r - 1] = col1 - 1
        rowkey = ((bp * r + cp) << np.int64(RANK_BITS)) + rk
        base = np.uint64((r - 1) * SIZE - 1)
        # whole chunks of four: lanes past col1 (at most three, into the padding or the
        # next row) keep their pixel as it is
        stop = col0 + ((col1 - col0 + 4) & ~np.int64(3))
        for c in range(col0, stop):
            key = rowkey + ak * c
            pix = base + np.uint64(c)
            ic = ids[pix]
            zr = zbuf[pix]  # read whatever it holds: a select, not a masked load
            zc = zr if ic >= 0 else EMPTY
            take = (c <= col1) & ((key > zc) | ((key == zc) & (sid > ic)))
            zbuf[pix] = key if take else zr
            ids[pix] = sid if take else ic


@njit(cache=True, nogil=True)
def drew_any(ids, row_lo, row_hi):
    """Whether any pixel shows a face: ids >= 0 somewhere in rasterise's row spans (ids is -1
    outside them). A span alone is not enough: a sliver triangle's row can span columns whose
    centres none of it covers (the model one ulp from edge-on, mid-flip)."""
    for r in range(SIZE):
        for c in range(row_lo[r], row_hi[r] + 1):
            if ids[r * SIZE + c] >= 0:
                return True
    return False


@njit(cache=True, nogil=True)
def depth_at(ids, zbuf, out):
    """The reference's depth-key buffer: zbuf where a face is drawn, EMPTY elsewhere."""
    for i in range(SIZE * SIZE):
        out[i] = zbuf[i] if ids[i] >= 0 else EMPTY


@njit(cache=True, nogil=True, inline="always")
def _within_one(qx, qy):
    """qx^2 + qy^2 <= ON_EDGE^2, as outline._segment_distance2 decides it (no hypot)."""
    return qx * qx + qy * qy <= ON_EDGE * ON_EDGE


@njit(cache=True, nogil=True)
def pair_table(keys, bits, slot_key, slot_start):
    """Open-addressing hash of the sorted face-pair keys: slot -> (key, first index in keys)."""
    mask = slot_key.shape[0] - 1
    for i in range(slot_key.shape[0]):
        slot_key[i] = -1
        slot_start[i] = 0
    for i in range(keys.shape[0]):
        if i > 0 and keys[i - 1] == keys[i]:
            continue
        h = np.int64((np.uint64(keys[i]) * _HASH) >> np.uint64(64 - bits))
        while slot_key[h] != -1:
            h = (h + 1) & mask
        slot_key[h] = keys[i]
        slot_start[h] = i


@njit(cache=True, nogil=True, inline="always")
def _pair_start(slot_key, slot_start, bits, want):
    """Index of the first key == want in the sorted keys, or -1 (no interior edge)."""
    mask = slot_key.shape[0] - 1
    h = np.int64((np.uint64(want) * _HASH) >> np.uint64(64 - bits))
    while True:
        k = slot_key[h]
        if k == want:
            return slot_start[h]
        if k == -1:
            return -1
        h = (h + 1) & mask


@njit(cache=True, nogil=True, inline="always")
def _flat_edge(start, want, mid_x, mid_y, keys, key_edge, coplanar, edge_v, edge_creased, X, Y):
    """OUTLINE: not on a flat edge of the pair; HIDDEN: on one; CREASE_LINE, CREASE_RISING or
    CREASE_LEVEL (`_crease_class`): on one that is creased.

    Reference: outline._flat_edges and outline._segment_distance2.
    """
    hidden = False
    crease = 0
    i = start
    while i < keys.shape[0] and keys[i] == want:
        e = key_edge[i]
        i += 1
        if not coplanar[e]:
            continue
        ax, ay = X[edge_v[e, 0]], Y[edge_v[e, 0]]
        bx, by = X[edge_v[e, 1]], Y[edge_v[e, 1]]
        vx = bx - ax
        vy = by - ay
        length2 = vx * vx + vy * vy
        t = ((mid_x - ax) * vx + (mid_y - ay) * vy) / length2 if length2 > 0 else 0.0
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
        if _within_one(mid_x - (ax + t * vx), mid_y - (ay + t * vy)):
            if edge_creased[e]:
                crease = _crease_class(vx, vy)
            else:
                hidden = True
    if crease != 0:
        return crease
    return HIDDEN if hidden else OUTLINE


@njit(cache=True, nogil=True, inline="always")
def _crease_class(vx, vy):
    """The class of a crease line on an edge of snapped screen direction (vx, vy), by the side
    it goes on (outline.crease_side): CREASE_RISING (p of a lower-upper pair, q of a left-right
    one), CREASE_LEVEL (p of both), CREASE_LINE (q of both)."""
    if vx * vy > 0:
        return CREASE_RISING
    if vy == 0 and vx != 0:
        return CREASE_LEVEL
    return CREASE_LINE


@njit(cache=True, nogil=True, inline="always")
def _band_class(band, band_value, k, mid_x, mid_y):
    """The class of a boundary of midpoint (mid_x, mid_y) of the pair of band record k (uint64):
    the pair's flat class if the midpoint projects within the record's bounds (see
    classify_pairs), else TEST_EACH."""
    along = (mid_x - band[k, 0]) * band[k, 2] + (mid_y - band[k, 1]) * band[k, 3]
    inside = (along >= band[k, 4]) & (along <= band[k, 5])
    return np.int64(band_value[k]) if inside else TEST_EACH


# Per-pair classes of `classify_pairs`: what every boundary between two faces is, this frame.
OUTLINE, HIDDEN, CREASE_LINE, TEST_EACH = 0, 1, 3, 4
CREASE_LEVEL = 6  # a crease line on a horizontal edge (bit 2 a crease line, as CREASE_LINE's)
CREASE_RISING = 7  # a crease line on an edge rising left to right (bit 4 on CREASE_LINE)
# BAND + k: a pair decided by band record k (see classify_pairs), one of BANDS at most a frame
BAND = 8
BANDS = 256 - BAND
# the mark a boundary of each class gets: bit 1 an outline, bit 2 a crease line, 0 none (or
# none yet: TEST_EACH and BAND + k are decided boundary by boundary)
_MARKS_OF = np.zeros(256, dtype=np.uint8)
_MARKS_OF[OUTLINE] = 1
_MARKS_OF[CREASE_LINE] = 2
_MARKS_OF[CREASE_RISING] = 2
_MARKS_OF[CREASE_LEVEL] = 2
# whether a crease line of each class goes on pixel p: [class] of a left-right pair (half 0),
# [256 + class] of a lower-upper pair (half 1) (outline.crease_side)
_ON_P = np.zeros(512, dtype=np.uint8)
_ON_P[CREASE_LEVEL] = 1
_ON_P[256 + CREASE_RISING] = 1
_ON_P[256 + CREASE_LEVEL] = 1
# A BAND pair's one edge UV is at least this long (squared, screen units), so the rounding of a
# boundary's projection onto it stays far below the half pixel of slack (see classify_pairs).
BAND_MIN_LENGTH2 = 1e-2
# Screen coordinates beyond this leave the pair test to each boundary (see classify_pairs).
PAIR_COORD_LIMIT = 1e6
PAIR_TOL = 1e-6  # screen units a face's vertex may lie beyond the edge's band or line


@njit(cache=True, nogil=True)
def classify_pairs(classes, face_count, keys, key_edge, coplanar, edge_a, edge_b, edge_v,
                   edge_creased, face_vstart, face_verts, X, Y, band, band_value):
    """Each face pair with an interior edge, its class this frame in classes ((f + 1)^2,)
    uint8, indexed (a + 1) (f + 1) + (b + 1) with -1 the background. The other entries stay
    OUTLINE: a boundary between faces that share no edge, or with the background, is always
    one.

    What every boundary between the two faces of a pair is: OUTLINE when none of the pair's
    edges is coplanar (the reference then never hides a boundary of it), HIDDEN / CREASE_LINE
    when every boundary of the pair is provably on its one flat edge, BAND + k when every
    boundary whose midpoint projects onto that edge (within half a pixel past its ends)
    provably is (`_band_class`), TEST_EACH otherwise (each boundary tested as the reference
    does, `_flat_edge`). Band record k (k < BANDS, in the order met; later such pairs are
    TEST_EACH) is band[k] ((BANDS, 6) float64: U, V - U, and the bounds of (M - U) . (V - U)
    for a midpoint M) and the class of the boundaries within the bounds, band_value[k]
    (uint8).

    Why a whole pair can be decided at once: let the pair share exactly one edge UV, coplanar,
    face a lie (all its vertices, within PAIR_TOL) on one side of line UV and b on the other,
    and every vertex of both project onto UV within [U, V] (within PAIR_TOL). A pixel showing
    a has its centre in one of a's triangles (exactly: the raster's coverage is an integer test
    on the same snapped coordinates these X, Y are), so in the band over UV on a's side; likewise q for b on the other side. The centres p, q of a
    boundary are 1 apart, so the segment pq crosses line UV inside the band, within 0.5 of its
    midpoint: the midpoint is within 0.5 + 0.02 of segment UV, and the reference's test
    (distance <= ON_EDGE = 1) holds for every such boundary.

    When only the sides hold (a vertex projects beyond U or V, as a triangle's apex does over
    its short side), the midpoint of every boundary of the pair is still within 0.52 of line
    UV. If its projection (M - U) . (V - U), computed with an error below 1e-3 (|M| <= 256,
    coordinates below PAIR_COORD_LIMIT), lies within half a pixel times |V - U| of [0, |V -
    U|^2], M is within 0.51 along and 0.52 across of segment UV, so within 0.73 of it, and
    the reference's test holds again: that pair is BAND (its edge at least
    sqrt(BAND_MIN_LENGTH2) long, so the 1e-3 is below 0.01 pixel along the edge).

    The pair's run of keys is `_pair_run`, where its faces lie against the edge `_edge_sides`
    (each face's extent across and along it, `_face_extent`), a band record `_band_record`,
    all inlined (inline="always"); what the one-edge pair's class then is stays written out in
    the loop. As calls, numba counted the references of a helper's dozen array arguments at
    every call (~120 ns a pair, 21 us a frame at 128 triangles, against ~1 us without
    deciding); inlined, one helper for the whole one-edge decision (its eleven arrays) still
    cost about that (512 triangles: the outlines 110 -> 330 us a frame), these do not.
    """
    n = keys.shape[0]
    f1 = np.uint64(face_count + 1)
    bands = 0
    for i in range(n):
        if i > 0 and keys[i - 1] == keys[i]:
            continue  # a pair's first key stands for all of its keys
        value = TEST_EACH
        j, flat = _pair_run(keys, key_edge, coplanar, i, n)
        if flat == 0:
            value = OUTLINE
        elif j - i == 1:
            # the one edge UV's band (see above)
            e = key_edge[i]
            u = edge_v[e, 0]
            v = edge_v[e, 1]
            ux = X[u]
            uy = Y[u]
            vx = X[v] - ux
            vy = Y[v] - uy
            length2 = vx * vx + vy * vy
            if (abs(ux) < PAIR_COORD_LIMIT and abs(uy) < PAIR_COORD_LIMIT
                    and abs(X[v]) < PAIR_COORD_LIMIT and abs(Y[v]) < PAIR_COORD_LIMIT
                    and length2 > 1e-6):
                tol = PAIR_TOL * math.sqrt(length2)  # PAIR_TOL screen units, times |V - U|
                apart, within = _edge_sides(e, edge_a, edge_b, face_vstart, face_verts, X, Y, ux,
                                            uy, vx, vy, length2, tol)
                if apart:
                    if not edge_creased[e]:
                        flat_value = HIDDEN
                    else:
                        flat_value = _crease_class(vx, vy)
                    if within:
                        value = flat_value
                    elif length2 >= BAND_MIN_LENGTH2 and bands < BANDS:
                        value = BAND + bands
                        _band_record(band, band_value, bands, ux, uy, vx, vy, length2, flat_value)
                        bands += 1
        # the pair's two faces, off its first edge (not keys[i] // f and % f: two divisions)
        a = np.uint64(edge_a[key_edge[i]] + 1)
        b = np.uint64(edge_b[key_edge[i]] + 1)
        classes[a * f1 + b] = value
        classes[b * f1 + a] = value


@njit(cache=True, nogil=True, inline="always")
def _pair_run(keys, key_edge, coplanar, i, n):
    """(j, flat): the pair of keys[i] has keys i..j - 1 (its edges), flat of them coplanar."""
    want = keys[i]
    j = i
    flat = 0
    while j < n and keys[j] == want:
        if coplanar[key_edge[j]]:
            flat += 1
        j += 1
    return j, flat


@njit(cache=True, nogil=True, inline="always")
def _edge_sides(e, edge_a, edge_b, face_vstart, face_verts, X, Y, ux, uy, vx, vy, length2, tol):
    """(apart, within) of edge e = UV, V - U = (vx, vy), and its two faces (see
    classify_pairs): apart when every vertex of both is below PAIR_COORD_LIMIT and the faces
    lie on the two sides of line UV (within tol), within when every vertex also projects
    within [U, V] (`_face_extent`)."""
    # each face's vertices W: side = (V - U) x (W - U), along = (V - U) . (W - U),
    # both |V - U| times the distance they stand for
    coords = True  # every vertex of both faces below PAIR_COORD_LIMIT
    within = True  # ... and projecting within [U, V]
    sa0 = sb0 = np.inf
    sa1 = sb1 = -np.inf
    for side_of in range(2):
        g = edge_a[e] if side_of == 0 else edge_b[e]
        inside, s0, s1, a0, a1 = _face_extent(g, face_vstart, face_verts, X, Y, ux, uy, vx, vy)
        coords = coords and inside
        within = within and a0 >= -tol and a1 <= length2 + tol
        if side_of == 0:
            sa0, sa1 = s0, s1
        else:
            sb0, sb1 = s0, s1
    apart = coords and ((sa0 >= -tol and sb1 <= tol) or (sa1 <= tol and sb0 >= -tol))
    return apart, within


@njit(cache=True, nogil=True, inline="always")
def _face_extent(g, face_vstart, face_verts, X, Y, ux, uy, vx, vy):
    """(coords, side min, side max, along min, along max) of face g's vertices W against the
    edge U, U + (vx, vy) (see classify_pairs): coords whether every W is below
    PAIR_COORD_LIMIT; side = (V - U) x (W - U), along = (V - U) . (W - U)."""
    coords = True
    s0 = np.inf
    s1 = -np.inf
    a0 = np.inf
    a1 = -np.inf
    for k in range(face_vstart[g], face_vstart[g + 1]):
        w = face_verts[k]
        wx = X[w]
        wy = Y[w]
        coords = coords and abs(wx) < PAIR_COORD_LIMIT and abs(wy) < PAIR_COORD_LIMIT
        side = vx * (wy - uy) - vy * (wx - ux)
        along = vx * (wx - ux) + vy * (wy - uy)
        s0 = min(s0, side)
        s1 = max(s1, side)
        a0 = min(a0, along)
        a1 = max(a1, along)
    return coords, s0, s1, a0, a1


@njit(cache=True, nogil=True, inline="always")
def _band_record(band, band_value, k, ux, uy, vx, vy, length2, flat_value):
    """Band record k (see classify_pairs): U, V - U, the bounds of (M - U) . (V - U) half a
    pixel past the edge's ends, and the class flat_value of the boundaries within them."""
    slack = 0.5 * math.sqrt(length2)  # half a pixel, times |V - U|
    band[k, 0] = ux
    band[k, 1] = uy
    band[k, 2] = vx
    band[k, 3] = vy
    band[k, 4] = -slack
    band[k, 5] = length2 + slack
    band_value[k] = flat_value


@njit(cache=True, nogil=True, inline="always")
def _boundary_columns(row_lo, row_hi, r, half):
    """(lo, hi): the columns (0-based, inclusive) whose boundaries may differ within row r
    (half 0: with the pixel to the right) or between rows r and r + 1 (half 1), from
    rasterise's row spans (ids is -1 beyond them); lo > hi when there are none."""
    if half == 0:
        lo = row_lo[r] - 1 if row_lo[r] > 0 else 0
        hi = row_hi[r]
    else:
        lo = min(row_lo[r], row_lo[r + 1])
        hi = max(row_hi[r], row_hi[r + 1])
    return lo, hi


@njit(cache=True, nogil=True)
def outlines(ids, zbuf, face_count, slot_key, slot_start, bits, keys, key_edge, coplanar, edge_v,
             edge_creased, X, Y, line, row_lo, row_hi):
    """Mark outline (bit 1) and crease-line (bit 2) pixels in line (65536,) uint8, for scenes
    whose face pairs are in the hash (bits > 0: more than fast.DENSE_FACES faces; fewer go to
    `outline_compose`).

    Reference: outline.outline_masks. Between two 4-neighbours showing different faces the
    nearer pixel carries the mark (on an exact tie the larger id); a boundary on a flat interior
    edge of the two faces is no outline, but a crease line if the edge is creased. Each row's
    boundaries are found with a vectorised comparison into a row of flags, then visited one
    flag at a time (trailing zeros of eight flags as a word). Only the words of each row that
    rasterise's row_lo..row_hi reach are looked at (ids is -1 beyond them, so no face changes
    there); line must be zero in the groups of eight pixels those spans touch (`clear_lines`).
    Each boundary of a pair with an interior edge is tested against the pair's flat edges.
    (Kept apart from outline_compose: there, numba counted references around the hash's calls
    at every boundary, 2048 triangles 384 -> 865 us.)
    """
    flags = np.zeros(SIZE, dtype=np.uint8)
    words = flags.view(np.uint64)
    last_want = np.int64(-1)
    last_start = np.int64(-1)
    for half in range(2):
        step = 1 if half == 0 else SIZE
        rows = SIZE if half == 0 else SIZE - 1
        for r in range(rows):
            base = r * SIZE
            lo, hi = _boundary_columns(row_lo, row_hi, r, half)
            if lo > hi:
                continue
            w0 = lo // 8
            w1 = hi // 8
            # unsigned indices: no wraparound test, so the comparisons are vectorised
            c0 = np.uint64(8 * w0)
            if half == 0:
                c1 = np.uint64(min(8 * w1 + 8, SIZE - 1))
                ub = np.uint64(base)
                for c in range(c0, c1):
                    flags[c] = ids[ub + c] != ids[ub + c + np.uint64(1)]
                flags[SIZE - 1] = 0
            else:
                c1 = np.uint64(8 * w1 + 8)
                ub = np.uint64(base)
                ub2 = np.uint64(base + SIZE)
                for c in range(c0, c1):
                    flags[c] = ids[ub + c] != ids[ub2 + c]
            for wj in range(w0, w1 + 1):
                w = words[wj]
                while w != 0:
                    b = np.int64(trailing_zeros(w)) >> 3
                    w &= w - np.uint64(1)  # each flag is 0 or 1: this clears flag b
                    c = wj * 8 + b
                    # unsigned pixel indices: no wraparound tests
                    p = np.uint64(base + c)
                    q = p + np.uint64(step)
                    ip, iq = ids[p], ids[q]
                    zp = zbuf[p] if ip >= 0 else EMPTY
                    zq = zbuf[q] if iq >= 0 else EMPTY
                    mark = p if (zp > zq or (zp == zq and ip > iq)) else q
                    found = OUTLINE
                    if ip >= 0 and iq >= 0:
                        want = min(ip, iq) * np.int64(face_count) + max(ip, iq)
                        if want != last_want:  # boundaries come in runs of one pair
                            last_want = want
                            last_start = _pair_start(slot_key, slot_start, bits, want)
                        start = last_start
                        if start >= 0:
                            found = TEST_EACH
                        if found == TEST_EACH:
                            mid_x = c + 1.5 if half == 0 else c + 1.0
                            mid_y = r + 1.0 if half == 0 else r + 1.5
                            found = _flat_edge(start, want, mid_x, mid_y, keys, key_edge,
                                               coplanar, edge_v, edge_creased, X, Y)
                    if found == OUTLINE:
                        line[mark] |= 1
                    elif found & 2:
                        # in one plane the line keeps to the left of its edge (outline_masks)
                        line[p if _ON_P[found + 256 * half] else q] |= 2


@njit(cache=True, nogil=True)
def outline_compose(ids, zbuf, face_count, dense, classes, keys, key_edge, coplanar, edge_a,
                    edge_b, edge_v, edge_creased, face_vstart, face_verts, X, Y, table, low, high,
                    row_lo, row_hi):
    """The outlines (as `outlines` marks them) and `compose`, row by row in one pass: the marks
    of row r are final once its own boundaries and those with rows r - 1 and r + 1 are
    visited, so row r is composed right then, while its ids are in cache, and the marks need
    only two rows of bytes (no 65536-byte line buffer to clear and walk again). The same marks
    as `outlines` (each is an or of bits, so the order of the visits does not matter) and the
    same planes as `compose`; a group's "all eight ids equal" is read off the row's flags.

    For scenes of up to fast.DENSE_FACES faces (dense (f * f,) int32: the first index in keys
    of face pair (a, b) at a f + b and b f + a, -1 where the pair has no edge). classes
    ((f + 1)^2,) uint8 (see classify_pairs; OUTLINE outside the edge pairs, which it sets
    each frame): one load decides most boundaries, background ones included, without a
    branch on which. An edge pair's class is worked out once a frame (`classify_pairs`); a
    BAND pair's boundaries are decided from its band record (`_band_class`), and only those
    it leaves, and a TEST_EACH pair's, are tested one by one (`_flat_edge`). Both kinds are
    visited after a row's others, from a list, so the common visit has no branch.
    A group not of one face is drawn from `pixel_tables` (one load a pixel and plane set).

    Row by row: its boundaries listed (`_row_boundaries`), the common ones marked
    (`_mark_common`), then the rare ones (`_mark_rare`), then the row composed
    (`_compose_row`); all inlined (inline="always"), so a row costs no call.
    """
    f = face_count
    band = np.empty((BANDS, 6))
    band_value = np.empty(BANDS, dtype=np.uint8)
    classify_pairs(classes, f, keys, key_edge, coplanar, edge_a, edge_b, edge_v, edge_creased,
                   face_vstart, face_verts, X, Y, band, band_value)
    uniform_low, uniform_high, shift, pixel_low, pixel_high = _group_tables(table, f)
    # the boundary flags within row r, eight columns a byte (bit k: column 8 j + k and the next)
    inner = np.zeros(SIZE // 8, dtype=np.uint8)
    lines = np.zeros(2 * SIZE, dtype=np.uint8)  # the marks of rows r (cur) and r + 1 (nxt)
    lw = lines.view(np.uint64)
    pos = np.empty(2 * SIZE + 8, dtype=np.uint8)  # the columns of a row's flags set
    rares = np.empty(2 * SIZE, dtype=np.uint16)  # ... where in pos the BAND, TEST_EACH ones
    glist = np.empty(SIZE // 8, dtype=np.uint64)  # the groups of a row not of one face
    f1 = np.uint64(f + 1)
    for r in range(SIZE):
        cur = np.uint64((r & 1) * SIZE)
        nxt = np.uint64(SIZE) - cur
        base = np.uint64(r * SIZE)
        n, n0 = _row_boundaries(ids, row_lo, row_hi, r, base, inner, pos)
        rare = _mark_common(ids, zbuf, classes, f1, base, cur, nxt, n, n0, pos, rares, lines)
        _mark_rare(ids, zbuf, f, classes, f1, r, base, cur, nxt, n0, pos, rares, rare, band,
                   band_value, dense, keys, key_edge, coplanar, edge_v, edge_creased, X, Y,
                   lines)
        # row r's marks are final: compose it
        _compose_row(ids, f, r, row_lo, row_hi, cur, inner, lines, lw, glist, uniform_low,
                     uniform_high, shift, pixel_low, pixel_high, low, high)


@njit(cache=True, nogil=True, inline="always")
def _row_boundaries(ids, row_lo, row_hi, r, base, inner, pos):
    """(n, n0): the boundaries within row r (half 0), then those between rows r and r + 1
    (half 1), as the columns of their flags in pos[:n], half 0's first (n0 of them); row r's
    own flags in inner, eight columns a byte (bit k: column 8 j + k and the next).

    The columns of the flags set are listed without a branch on any flag (a test per word of
    flags was a mispredicted branch at about every boundary), to be visited in one loop
    (fewer short loops a row)."""
    n = np.uint64(0)
    n0 = np.uint64(0)
    for half in range(2):
        if (half == 0) & (row_lo[r] > row_hi[r]) | (half == 1) & (r == SIZE - 1):
            continue
        lo, hi = _boundary_columns(row_lo, row_hi, r, half)
        if lo > hi:
            continue
        w0 = lo // 8
        w1 = hi // 8
        step = np.uint64(1 if half == 0 else SIZE)
        for wj in range(np.uint64(w0), np.uint64(w1 + 1)):
            # eight columns' flags as 8 bits (pixel 255 has no right neighbour), their
            # columns as bytes from a table, all 8 stored at once (the bytes past the
            # count are overwritten or never read)
            a = base + np.uint64(8) * wj
            bits = _differ8(ids, a, a + step)
            bits &= np.uint64(0x7F) if (half == 0) & (wj == SIZE // 8 - 1) else _BYTE
            if half == 0:
                inner[wj] = np.uint8(bits)
            _store8(pos, n, _POSITIONS[bits] + _ONES * (np.uint64(8) * wj))
            n += _popcount(bits)
        if half == 0:
            n0 = n
    return n, n0


@njit(cache=True, nogil=True, inline="always")
def _mark_common(ids, zbuf, classes, f1, base, cur, nxt, n, n0, pos, rares, lines):
    """The marks of row r's boundaries pos[:n] (`_row_boundaries`) whose class decides them,
    into lines, with no branch; returns how many are left, the rarer pairs' (BAND,
    TEST_EACH), their indices in pos listed in rares for `_mark_rare`.

    Half 0: q = p + 1, its mark byte cur + c + 1; half 1: q = p + SIZE, mark byte nxt + c."""
    lq0 = cur + np.uint64(1)
    lq_step = nxt - lq0  # unsigned: wraps, and so does lq0 + lq_step
    rare = np.uint64(0)
    for i in range(n):
        cu = np.uint64(pos[i])
        h = np.uint64(i >= n0)
        p = base + cu
        q = p + np.uint64(1) + h * np.uint64(SIZE - 1)
        lq = lq0 + h * lq_step
        ip = np.int64(ids[p])
        iq = np.int64(ids[q])
        # both depth keys read whatever they hold, then the background's EMPTY
        # selected: no branches
        zp = zbuf[p]
        zq = zbuf[q]
        zp = zp if ip >= 0 else EMPTY
        zq = zq if iq >= 0 else EMPTY
        nearer = np.uint64((zp > zq) | ((zp == zq) & (ip > iq)))  # p carries it
        # one byte per ordered pair, the background included: OUTLINE unless
        # the pair has an edge (see classify_pairs)
        slot = np.uint64(ip + 1) * f1 + np.uint64(iq + 1)
        found = classes[slot]
        rares[rare] = np.uint16(i)
        rare += np.uint64(found >= TEST_EACH)
        # OUTLINE -> bit 1, HIDDEN -> nothing, CREASE_LINE / _RISING -> bit 2,
        # TEST_EACH and BAND + k -> nothing yet: a table, not selects (LLVM made
        # them a branch, mispredicted at about every BAND boundary)
        bits = np.uint64(_MARKS_OF[found])
        crease = bits >> np.uint64(1)
        # a crease line in one plane keeps to the left of its edge (outline_masks):
        # on the side outline.crease_side says (a table by class and half)
        rising = np.uint64(_ON_P[np.uint64(found) + h * np.uint64(256)])
        on_p = (crease & rising) | ((crease ^ np.uint64(1)) & nearer)
        lines[lq + cu - on_p * (lq - cur)] |= np.uint8(bits)
    return rare


@njit(cache=True, nogil=True, inline="always")
def _mark_rare(ids, zbuf, f, classes, f1, r, base, cur, nxt, n0, pos, rares, rare, band,
               band_value, dense, keys, key_edge, coplanar, edge_v, edge_creased, X, Y, lines):
    """The marks of the boundaries `_mark_common` left (rares[:rare]), into lines: a BAND
    pair's from its band record (`_band_class`), those it leaves and a TEST_EACH pair's
    tested one by one (`_flat_edge`)."""
    for k in range(rare):
        i = np.uint64(rares[k])
        cu = np.uint64(pos[i])
        c = np.int64(cu)
        half0 = i < n0
        p = base + cu
        q = p + (np.uint64(1) if half0 else np.uint64(SIZE))
        lq = cur + np.uint64(1) if half0 else nxt
        ip = np.int64(ids[p])
        iq = np.int64(ids[q])
        zp = zbuf[p]
        zq = zbuf[q]
        # both are faces here (a pair with an edge)
        mark = cur + cu if (zp > zq) | ((zp == zq) & (ip > iq)) else lq + cu
        found = np.int64(classes[np.uint64(ip + 1) * f1 + np.uint64(iq + 1)])
        mid_x = c + 1.5 if half0 else c + 1.0
        mid_y = r + 1.0 if half0 else r + 1.5
        if found >= BAND:
            found = _band_class(band, band_value, np.uint64(found - BAND), mid_x, mid_y)
        if found == TEST_EACH:
            start = np.int64(dense[np.uint64(ip * np.int64(f) + iq)])
            want = min(ip, iq) * np.int64(f) + max(ip, iq)
            found = _flat_edge(start, want, mid_x, mid_y, keys, key_edge, coplanar,
                               edge_v, edge_creased, X, Y)
        crease_mark = cur + cu if _ON_P[found + (0 if half0 else 256)] else lq + cu
        mark = crease_mark if found & 2 else mark
        lines[mark] |= np.uint8(found == OUTLINE) | np.uint8(found & 2)


@njit(cache=True, nogil=True, inline="always")
def _compose_row(ids, f, r, row_lo, row_hi, cur, inner, lines, lw, glist, uniform_low,
                 uniform_high, shift, pixel_low, pixel_high, low, high):
    """Row r into the planes low, high once its marks (lines[cur:cur + SIZE]) are final, as
    `compose` draws it: the background outside the row's span, every group as if of one
    face, those with a mark or a boundary inside listed (glist) and drawn pixel by pixel
    from `pixel_tables`; then the row's marks cleared (its bytes become row r + 2's). lw:
    lines as uint64 words."""
    groups = SIZE // 8
    background = np.int64(2 * f)
    bg_low = uniform_low[background]
    bg_high = uniform_high[background]
    g0, g1 = _row_groups(row_lo, row_hi, r, low, high, bg_low, bg_high)
    lrow = cur // np.uint64(8)
    bg = np.uint64(background)
    rowg = np.uint64(r * groups)
    # every group as if of one face, the others listed (no branch on which: that was a
    # mispredicted branch at about every group with a boundary), then drawn pixel by pixel
    m = np.uint64(0)
    for j in range(np.uint64(g0), np.uint64(g1 + 1)):
        gu = rowg + j
        k = ids[np.uint64(8) * gu]
        index = np.uint64(k) if k >= 0 else bg
        low[gu] = uniform_low[index]
        high[gu] = uniform_high[index]
        glist[m] = j
        # no mark, and no boundary inside the group (all eight ids equal): one face
        m += np.uint64((lw[lrow + j] | np.uint64(inner[j] & np.uint8(0x7F))) != 0)
    for i in range(m):
        j = glist[i]
        gu = rowg + j
        pb = np.uint64(8) * gu
        lb = cur + np.uint64(8) * j
        x, h = _pixel_group(ids, pb, lines, lb, shift, pixel_low, pixel_high)
        low[gu] = x
        high[gu] = np.uint8(h)
    for j in range(np.uint64(g0), np.uint64(g1 + 1)):
        lw[lrow + j] = 0  # row r's bytes become row r + 2's


@njit(cache=True, nogil=True, inline="always")
def _shade_codes(side, level, crease):
    """A face's shade and crease shade as 9-bit codes, for its side's colour and its level."""
    dark = level - 2 if level > 2 else 0
    code = 0
    dcode = 0
    for ch in range(3):
        code |= ((2 * side[ch] * level + 7) // 14) << (3 * ch)
        if crease[0] < 0:
            dcode |= ((2 * side[ch] * dark + 7) // 14) << (3 * ch)
        else:
            dcode |= crease[ch] << (3 * ch)
    return code, dcode


@njit(cache=True, nogil=True)
def colour_table(front_facing, brightness, front, back, background, outline, crease, table):
    """The render's colour table as 9-bit plane codes (reference: render.render).

    Rows 0..f-1: each face's shade; f..2f-1: its crease shade; 2f: background; 2f+1: outline.
    A code's bit k is plane k = channel * 3 + bit. crease[0] < 0 means "two levels darker".
    brightness is 0..7 (face_quantities and the numpy path both clip it). The codes of both
    sides at the eight levels are worked out once, then looked up per face (six divisions a
    face were ~11 ns at 128 faces).
    """
    f = brightness.shape[0]
    codes = np.empty(32, dtype=np.int64)  # [side * 8 + level]: shade; 16 + the same: crease
    for level in range(8):
        c, d = _shade_codes(front, level, crease)
        codes[level] = c
        codes[16 + level] = d
        c, d = _shade_codes(back, level, crease)
        codes[8 + level] = c
        codes[24 + level] = d
    for i in range(f):
        level = min(max(brightness[i], 0), 7)  # (already: no read outside codes regardless)
        at = level if front_facing[i] else 8 + level
        table[i] = codes[at]
        table[f + i] = codes[16 + at]
    table[2 * f] = background[0] | (background[1] << 3) | (background[2] << 6)
    table[2 * f + 1] = outline[0] | (outline[1] << 3) | (outline[2] << 6)


@njit(cache=True, nogil=True)
def _transpose8(x):
    """8 x 8 bit transpose of a uint64 (bit 8 r + c -> bit 8 c + r), Hacker's Delight 7-3."""
    t = (x ^ (x >> np.uint64(7))) & _M1
    x = x ^ t ^ (t << np.uint64(7))
    t = (x ^ (x >> np.uint64(14))) & _M2
    x = x ^ t ^ (t << np.uint64(14))
    t = (x ^ (x >> np.uint64(28))) & _M3
    x = x ^ t ^ (t << np.uint64(28))
    return x


@njit(cache=True, nogil=True, inline="always")
def _pack_group(c0, c1, c2, c3, c4, c5, c6, c7, low, high, g):
    """Eight 9-bit codes (pixels X = 8j+1 .. 8j+8 of a row) into group g of the planes.

    low[g] (uint64): byte k is plane k's byte, pixel 8j+1 its high bit; high[g]: plane 8's.
    """
    # pixel i in byte 7 - i, so after the transpose it is bit 7 - i of each plane's byte
    x = ((np.uint64(c0 & 0xFF) << np.uint64(56)) | (np.uint64(c1 & 0xFF) << np.uint64(48))
         | (np.uint64(c2 & 0xFF) << np.uint64(40)) | (np.uint64(c3 & 0xFF) << np.uint64(32))
         | (np.uint64(c4 & 0xFF) << np.uint64(24)) | (np.uint64(c5 & 0xFF) << np.uint64(16))
         | (np.uint64(c6 & 0xFF) << np.uint64(8)) | np.uint64(c7 & 0xFF))
    h = ((c0 >> 8) << 7) | ((c1 >> 8) << 6) | ((c2 >> 8) << 5) | ((c3 >> 8) << 4) \
        | ((c4 >> 8) << 3) | ((c5 >> 8) << 2) | ((c6 >> 8) << 1) | (c7 >> 8)
    low[g] = _transpose8(x)
    high[g] = np.uint8(h & 0xFF)


@njit(cache=True, nogil=True)
def spread_table(table, uniform_low, uniform_high):
    """For each 9-bit code of a colour table, the group of eight pixels all of that colour."""
    for i in range(table.shape[0]):
        c = np.uint64(table[i])
        x = np.uint64(0)
        for k in range(8):
            if (c >> np.uint64(k)) & np.uint64(1):
                x |= _BYTE << np.uint64(8 * k)
        uniform_low[i] = x
        uniform_high[i] = np.uint8(0xFF) if (c >> np.uint64(8)) & np.uint64(1) else np.uint8(0)


@njit(cache=True, nogil=True, inline="always")
def _bit_length(v):
    """The number of bits of a positive int (v < 2^k iff k >= this)."""
    k = 0
    while (v >> k) != 0:
        k += 1
    return k


@njit(cache=True, nogil=True)
def pixel_tables(uniform_low, uniform_high, face_count, shift, pixel_low, pixel_high):
    """A pixel's contribution to its group's planes by its mark m (0..3) and face id k (-1 for
    the background), at (m << shift) + k + 1 (shift: k + 1 < 2^shift): pixel_low has bit k of
    its 9-bit code at bit 0 of byte k, pixel_high bit 8 at bit 0, so pixel e of a group is the
    or of these shifted left by 7 - e (as `_mixed_group` packs it, its reference). The colour
    `_mixed_group` selects: the outline on a mark with bit 1, else the background where no face
    is, else the face's crease shade on bit 2, else its shade (uniform_low / uniform_high:
    `spread_table`'s groups of one colour, 0xFF in byte k for bit k)."""
    f = face_count
    for m in range(4):
        for k1 in range(f + 1):
            k = k1 - 1
            index = k + (f if m & 2 else 0)
            index = 2 * f if k < 0 else index
            index = 2 * f + 1 if m & 1 else index
            pixel_low[(m << shift) + k1] = uniform_low[index] & _ONES
            pixel_high[(m << shift) + k1] = uniform_high[index] & np.uint8(1)


@njit(cache=True, nogil=True)
def clear_lines(line, row_lo, row_hi):
    """Zero line in the groups of eight pixels each row's span touches."""
    for r in range(SIZE):
        if row_lo[r] <= row_hi[r]:
            for i in range(np.uint64(r * SIZE + 8 * (row_lo[r] // 8)),
                           np.uint64(r * SIZE + 8 * (row_hi[r] // 8) + 8)):
                line[i] = 0


@njit(cache=True, nogil=True, inline="always")
def _group_tables(table, face_count):
    """(uniform_low, uniform_high, shift, pixel_low, pixel_high): the colour table spread to
    whole groups of one code (`spread_table`) and to single pixels by mark and id
    (`pixel_tables`, ids + 1 below bit shift), as compose and outline_compose draw from."""
    n = table.shape[0]
    uniform_low = np.empty(n, dtype=np.uint64)
    uniform_high = np.empty(n, dtype=np.uint8)
    spread_table(table, uniform_low, uniform_high)
    shift = np.uint64(_bit_length(face_count + 1))
    pixel_low = np.empty(4 << shift, dtype=np.uint64)
    pixel_high = np.empty(4 << shift, dtype=np.uint8)
    pixel_tables(uniform_low, uniform_high, face_count, shift, pixel_low, pixel_high)
    return uniform_low, uniform_high, shift, pixel_low, pixel_high


@njit(cache=True, nogil=True, inline="always")
def _row_groups(row_lo, row_hi, r, low, high, bg_low, bg_high):
    """(g0, g1): the groups of eight (within row r) that row r's span reaches (see rasterise;
    g0 > g1 for an empty row); the row's other groups set to the background's planes."""
    groups = SIZE // 8
    if row_lo[r] <= row_hi[r]:
        g0 = row_lo[r] // 8
        g1 = row_hi[r] // 8
    else:
        g0 = groups
        g1 = groups - 1
    for g in range(np.uint64(r * groups), np.uint64(r * groups + g0)):
        low[g] = bg_low
        high[g] = bg_high
    for g in range(np.uint64(r * groups + g1 + 1), np.uint64((r + 1) * groups)):
        low[g] = bg_low
        high[g] = bg_high
    return g0, g1


@njit(cache=True, nogil=True, inline="always")
def _pixel_group(ids, pb, line, lb, shift, pixel_low, pixel_high):
    """(low, high) planes of the eight pixels of ids[pb:pb + 8] with the marks of
    line[lb:lb + 8], pixel by pixel from `pixel_tables`: each pixel's planes, already spread
    to bit 0 of each byte, by its mark and id."""
    x = np.uint64(0)
    h = np.uint64(0)
    for e in range(8):
        at = ((np.uint64(line[lb + np.uint64(e)]) << shift)
              + np.uint64(np.int64(ids[pb + np.uint64(e)]) + 1))
        x |= pixel_low[at] << np.uint64(7 - e)
        h |= np.uint64(pixel_high[at]) << np.uint64(7 - e)
    return x, h


@njit(cache=True, nogil=True)
def compose(ids, line, table, face_count, low, high, row_lo, row_hi):
    """Per pixel colour from the face id and the line marks, packed into the planes.

    Reference: render.render: the face's shade (table row id), its crease shade (id + f) on a
    crease line, the background (2f) where no face is, the outline colour (2f + 1) on an
    outline whatever else. low (8192,) uint64 and high (8192,) uint8 are the planes' groups.
    A group of eight pixels of one face and no line (most of them) is one table look-up, the
    others are drawn pixel by pixel from `pixel_tables`; groups beyond a row's span
    (row_lo..row_hi, see rasterise) are background without a look.
    """
    uniform_low, uniform_high, shift, pixel_low, pixel_high = _group_tables(table, face_count)
    background = np.int64(2 * face_count)
    iw = ids.view(np.uint64)
    lw = line.view(np.uint64)
    bg_low = uniform_low[background]
    bg_high = uniform_high[background]
    groups = SIZE // 8
    for r in range(SIZE):
        g0, g1 = _row_groups(row_lo, row_hi, r, low, high, bg_low, bg_high)
        _compose_groups(ids, line, low, high, iw, lw, uniform_low, uniform_high, pixel_low,
                        pixel_high, shift, background, np.uint64(r * groups + g0),
                        np.uint64(r * groups + g1 + 1))


@njit(cache=True, nogil=True, inline="always")
def _compose_groups(ids, line, low, high, iw, lw, uniform_low, uniform_high, pixel_low,
                    pixel_high, shift, background, g_start, g_stop):
    # unsigned indices throughout: no wraparound tests, fewer registers in the common path
    bg = np.uint64(background)
    for gu in range(g_start, g_stop):
        w0 = iw[np.uint64(4) * gu]
        # one test, no short-circuit branches: no line, and all eight ids equal
        if (lw[gu] | (iw[np.uint64(4) * gu + np.uint64(1)] ^ w0)
                | (iw[np.uint64(4) * gu + np.uint64(2)] ^ w0)
                | (iw[np.uint64(4) * gu + np.uint64(3)] ^ w0)
                | ((w0 >> np.uint64(32)) ^ (w0 & np.uint64(0xFFFFFFFF)))) == 0:
            k = ids[np.uint64(8) * gu]
            index = np.uint64(k) if k >= 0 else bg
            low[gu] = uniform_low[index]
            high[gu] = uniform_high[index]
        else:
            # pixel by pixel, as _mixed_group does it (see pixel_tables)
            pb = np.uint64(8) * gu
            x, h = _pixel_group(ids, pb, line, pb, shift, pixel_low, pixel_high)
            low[gu] = x
            high[gu] = np.uint8(h)


@njit(cache=True, nogil=True, inline="always")
def _mixed_group(ids, line, table, face_count, low, high, background, outline, gu):
    """A group of eight pixels not all of one face, or with a line: pixel by pixel, each
    pixel's colour picked and packed one at a time (the reference of `pixel_tables`, which
    the kernels draw such groups from)."""
    x = np.uint64(0)
    h = np.uint64(0)
    b = np.uint64(8) * gu
    for i in range(8):
        m = np.int64(line[b + np.uint64(i)])
        k = np.int64(ids[b + np.uint64(i)])
        # selects, not branches: outline, else background, else crease shade, else shade
        index = k + (face_count if m & 2 else 0)
        index = background if k < 0 else index
        index = outline if m & 1 else index
        code = np.uint64(table[np.uint64(index)])
        # packed as _pack_group does: pixel i in byte 7 - i, its bit 8 at bit 7 - i
        x |= (code & _BYTE) << np.uint64(56 - 8 * i)
        h |= (code >> np.uint64(8)) << np.uint64(7 - i)
    low[gu] = _transpose8(x)
    high[gu] = np.uint8(h & _BYTE)


@njit(cache=True, nogil=True)
def pack_codes(codes, low, high):
    """(65536,) 9-bit codes (row 0 = Y 1) -> the planes' groups (reference: from_indexed)."""
    for g in range(SIZE * SIZE // 8):
        b = 8 * g
        _pack_group(codes[b], codes[b + 1], codes[b + 2], codes[b + 3], codes[b + 4],
                    codes[b + 5], codes[b + 6], codes[b + 7], low, high, g)


@njit(cache=True, nogil=True)
def unpack_codes(low, high, codes):
    """The planes' groups -> (65536,) 9-bit codes uint16; the inverse of pack_codes."""
    for g in range(SIZE * SIZE // 8):
        x = _transpose8(low[g])
        hb = high[g]
        for i in range(8):
            lo = (x >> np.uint64(8 * (7 - i))) & _BYTE
            codes[8 * g + i] = np.uint16(lo) | (np.uint16((hb >> (7 - i)) & 1) << 8)


@njit(cache=True, nogil=True)
def levels_of(low, high, top_first, lut, out):
    """The planes -> (256, 256, 3) uint8 lut[level] per channel; rows flipped if top_first."""
    codes = np.empty(SIZE * SIZE, dtype=np.uint16)
    unpack_codes(low, high, codes)
    for r in range(SIZE):
        row = SIZE - 1 - r if top_first else r
        for c in range(SIZE):
            code = codes[r * SIZE + c]
            out[row, c, 0] = lut[code & 7]
            out[row, c, 1] = lut[(code >> 3) & 7]
            out[row, c, 2] = lut[(code >> 6) & 7]


@njit(cache=True, nogil=True)
def words_of(low, high, words, out):
    """The planes -> (65536,) uint32 words[code] per pixel, top row first (the 24-bit view
    as RGBX: `words` holds each 9-bit code's bytes R, G, B, 0, see FrameStore._rgbx).

    The same codes as levels_of (unpack_codes' bit order), one word stored per pixel instead of
    three bytes, so Pillow takes the rows without unpacking 3-byte pixels. A group of eight
    pixels of one colour (most of a frame: background and face interiors) has every plane byte
    0x00 or 0xFF; its code is read off the bytes' low bits with one multiply (bit 8 k moves to
    bit 56 + k, no two partial products meet) and stored eight times, without the transpose.
    """
    groups = SIZE // 8
    for r in range(SIZE):
        row = (SIZE - 1 - r) * SIZE
        for j in range(groups):
            v = low[r * groups + j]
            hb = np.uint64(high[r * groups + j])
            o = row + 8 * j
            if ((v ^ (v >> np.uint64(1))) & _LOW7) == 0 and (hb == 0 or hb == _BYTE):
                b = ((v & _LSB) * _GATHER) >> np.uint64(56)
                w = words[np.int64(b | ((hb & np.uint64(1)) << np.uint64(8)))]
                for i in range(8):
                    out[o + i] = w
                continue
            x = _transpose8(v)
            for i in range(8):
                lo = (x >> np.uint64(8 * (7 - i))) & _BYTE
                code = lo | (((hb >> np.uint64(7 - i)) & np.uint64(1)) << np.uint64(8))
                out[o + i] = words[np.int64(code)]


@njit(cache=True, nogil=True)
def pack_levels(levels, low, high):
    """(256, 256, 3) levels 0..7, row 0 = Y 1 -> the planes (reference: from_levels)."""
    codes = np.empty(SIZE * SIZE, dtype=np.uint16)
    for r in range(SIZE):
        for c in range(SIZE):
            codes[r * SIZE + c] = (np.uint16(levels[r, c, 0]) | (np.uint16(levels[r, c, 1]) << 3)
                                   | (np.uint16(levels[r, c, 2]) << 6))
    pack_codes(codes, low, high)


@njit(cache=True, nogil=True)
def pack_indexed(table, index, low, high):
    """Colour table (m,) 9-bit codes and (65536,) indices into it -> the planes."""
    codes = np.empty(SIZE * SIZE, dtype=np.uint16)
    for i in range(SIZE * SIZE):
        codes[i] = table[index[i]]
    pack_codes(codes, low, high)


@njit(cache=True, nogil=True)
def draw(xi, yi, X, Y, tri, tri_face, side, plane, rank, face_count, slot_key, slot_start, bits,
         dense, classes, keys, key_edge, coplanar, edge_a, edge_b, edge_v, edge_creased,
         face_vstart, face_verts, table, with_outlines, ids, zbuf, line, low, high, row_lo,
         row_hi):
    """One frame into the planes: rasterise, outline, look up colours, pack.

    xi, yi (n,) int64 the snapped screen coordinates, X, Y the same as floats (what the
    outline tests read); side, plane, rank per face (`project`). ids (65536 + PAD,) int32,
    zbuf (65536 + PAD,) int64 and line (65536,) uint8 are work buffers kept from frame to
    frame with row_lo, row_hi (256,) int64 (see rasterise: ids must be -1 outside the spans
    they give); low (8192,) uint64 and high (8192,) uint8 receive the planes. With outlines,
    scenes of up to fast.DENSE_FACES faces go through `outline_compose` (classes: their
    face-pair classes, kept per thread, see classify_pairs), larger ones through `outlines`
    (the face pairs' hash) and `compose`.
    """
    rasterise(xi, yi, tri, tri_face, side, plane, rank, ids, zbuf, row_lo, row_hi)
    if with_outlines and bits == 0:
        outline_compose(ids, zbuf, face_count, dense, classes, keys, key_edge, coplanar, edge_a,
                        edge_b, edge_v, edge_creased, face_vstart, face_verts, X, Y, table, low,
                        high, row_lo, row_hi)
    else:
        clear_lines(line, row_lo, row_hi)
        if with_outlines:
            outlines(ids, zbuf, face_count, slot_key, slot_start, bits, keys, key_edge, coplanar,
                     edge_v, edge_creased, X, Y, line, row_lo, row_hi)
        compose(ids, line, table, face_count, low, high, row_lo, row_hi)


@njit(cache=True, nogil=True)
def frame_packed(positions, view, ints, face_area, dense, edge_creased, classes, colours,
                 with_outlines, ids, zbuf, line, low, high, row_lo, row_hi):
    """One whole frame from model positions (3, n): `project` (view space, snapping, the face
    quantities and planes), the coplanarity of each face pair's normals, colour_table, then
    `draw`, in one call (a compiled call from Python costs ~75 ns an argument to dispatch, so
    the scene's arrays come packed).

    view (18,) float64: see `project` (fast._packed_view). ints (int64): triangles, faces,
    face pairs (interior edges and shared vertices, outline.flat_pairs), bits, hash slots,
    face vertices, two zeros; then tri (t, 3), tri_face (t), edge_a, edge_b (k), edge_v (k, 2),
    keys, key_edge (k), slot_key, slot_start (slots), face_vstart (f + 1), face_verts,
    rank_pos, rank_neg (f), each flat (fast._pack_ints). face_area (f,) float64.
    colours (5, 3) int64: front, back, background, outline, crease (-1s: none).
    Returns 0 when the frame is drawn, 2 when the positions are not all finite (nothing is
    drawn: the caller raises the reference's error).
    """
    t = ints[0]
    f = ints[1]
    k = ints[2]
    bits = ints[3]
    slots = ints[4]
    verts = ints[5]
    o = 8
    tri = ints[o:o + 3 * t].reshape((t, 3))
    o += 3 * t
    tri_face = ints[o:o + t]
    o += t
    edge_a = ints[o:o + k]
    o += k
    edge_b = ints[o:o + k]
    o += k
    edge_v = ints[o:o + 2 * k].reshape((k, 2))
    o += 2 * k
    keys = ints[o:o + k]
    o += k
    key_edge = ints[o:o + k]
    o += k
    slot_key = ints[o:o + slots]
    o += slots
    slot_start = ints[o:o + slots]
    o += slots
    face_vstart = ints[o:o + f + 1]
    o += f + 1
    face_verts = ints[o:o + verts]
    o += verts
    rank_pos = ints[o:o + f]
    o += f
    rank_neg = ints[o:o + f]
    n = positions.shape[1]
    for i in range(3):
        for v in range(n):
            if not np.isfinite(positions[i, v]):
                return 2
    # the per-vertex and per-face floats in one allocation, the ints in another (each
    # allocation costs ~50-80 ns)
    work = np.empty(5 * n + 6 * f)
    p = work[0:3 * n].reshape((3, n))
    X = work[3 * n:4 * n]
    Y = work[4 * n:5 * n]
    fc = work[5 * n:5 * n + 3 * f].reshape((f, 3))
    normals = work[5 * n + 3 * f:5 * n + 6 * f].reshape((f, 3))
    iwork = np.empty(2 * n + 6 * f, dtype=np.int64)
    xi = iwork[0:n]
    yi = iwork[n:2 * n]
    side = iwork[2 * n:2 * n + f]
    brightness = iwork[2 * n + f:2 * n + 2 * f]
    rank = iwork[2 * n + 2 * f:2 * n + 3 * f]
    plane = iwork[2 * n + 3 * f:2 * n + 6 * f].reshape((f, 3))
    project(positions, view, tri, tri_face, f, face_area, face_vstart, face_verts, rank_pos,
            rank_neg, p, X, Y, xi, yi, fc, normals, side, brightness, plane, rank)
    coplanar = np.zeros(k, dtype=np.bool_)
    if with_outlines:
        limit = view[16]
        for e in range(k):
            a = edge_a[e]
            b = edge_b[e]
            d = normals[a, 0] * normals[b, 0] + normals[a, 1] * normals[b, 1] \
                + normals[a, 2] * normals[b, 2]
            coplanar[e] = abs(d) > limit
    front = np.empty(f, dtype=np.bool_)
    for g in range(f):
        front[g] = side[g] > 0
    table = np.empty(2 * f + 2, dtype=np.uint16)
    colour_table(front, brightness, colours[0], colours[1], colours[2], colours[3], colours[4],
                 table)
    draw(xi, yi, X, Y, tri, tri_face, side, plane, rank, f, slot_key, slot_start, bits, dense,
         classes, keys, key_edge, coplanar, edge_a, edge_b, edge_v, edge_creased, face_vstart,
         face_verts, table, with_outlines, ids, zbuf, line, low, high, row_lo, row_hi)
    return 0


@njit(cache=True)
def constants_seen():
    """The constants as this compiled code has them (constants.KERNEL_CONSTANTS' order): a
    cached build from before a constant changed would disagree with constants.py."""
    return (SIZE, SUBPIXEL, GUARD, DEPTH_BITS, DEPTH_SCALE, SLOPE_LIMIT, DEPTH_LIMIT, RANK_BITS, MAX_BRIGHTNESS,
            EMPTY, ON_EDGE, PAD)
