"""Where a rendered frame goes: each compiled kernel timed alone on the benchmark's frames.

    python -m bench.kernels            # 2, 32, 128, 512, 2048 triangles
    python -m bench.kernels 32 128     # some sizes

For each size, us a frame (the scene's 33 frames drawn in turn, as bench.run draws them; min
over 40 passes, so a busy machine shows up less): `render` (everything), `_jit.frame` (the one
kernel call, Python and numpy left out), `rasterise` alone, and the outlines with compose
(`outline_compose`, or `outlines` + `compose` above fast.DENSE_FACES faces), each fed what the
frame kernel would feed it. pyinstrument (bench.profile) sees a kernel as one call; this splits
it. Needs numba (the kernels).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench import scenes  # noqa: E402
from origami_repl.display import fast  # noqa: E402
from origami_repl.display.outline import COPLANAR  # noqa: E402
from origami_repl.display.render import render  # noqa: E402


def best(work, passes: int = 40) -> float:
    """Seconds of the fastest of `passes` calls of work() (after one to warm up)."""
    work()
    times = []
    for _ in range(passes):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return min(times)


def frame_inputs(s, j: int, K):
    """What `_jit.frame` computes for frame j before it draws: screen coordinates, layer
    offsets, coplanarity and the colour table (the numpy-assisted path's way, the same bits)."""
    scene = s.scene_at(j)
    a = fast.scene_arrays(scene)
    rotation, pivot, scale, cx, cy, half_scale2, scale2, _ = fast._view_of(s.view)
    layer_eps, nudge, _, _ = fast._constants()
    p = rotation @ (s.frames[j] - pivot)
    f, n = a.face_count, p.shape[1]
    X, Y, depth, cross = np.empty(n), np.empty(n), np.empty(n), np.empty((f, 3))
    K.face_cross(p, scale, cx, cy, a.tri, a.tri_face, f, X, Y, depth, cross)
    normals, offset = np.empty((f, 3)), np.empty(f)
    brightness, front = np.empty(f, dtype=np.int64), np.empty(f, dtype=bool)
    K.face_quantities(cross, np.linalg.norm(cross, axis=1), half_scale2, scale2, a.face_area,
                      a.face_layer, layer_eps, nudge, normals, brightness, offset, front)
    coplanar = np.abs(np.einsum("ij,ij->i", normals[a.edge_a], normals[a.edge_b])) > COPLANAR
    colours = fast._palette_colours(s.palette)
    table = np.empty(2 * f + 2, dtype=np.uint16)
    K.colour_table(front, brightness, *colours, table)
    return scene, a, p, (X, Y, depth, offset, coplanar, table)


def measure(size: int) -> dict:
    K = fast.kernels()
    s = scenes.build(size)
    frames = [frame_inputs(s, j, K) for j in range(len(s.frames))]
    buf = fast._Buffers()  # work buffers of our own, as a thread of its own would have
    low = np.empty(fast.SIZE * fast.SIZE // 8, dtype=np.uint64)
    high = np.empty(fast.SIZE * fast.SIZE // 8, dtype=np.uint8)
    layer_eps, nudge, coplanar_limit, _ = fast._constants()
    rotation, pivot, scale, cx, cy, half_scale2, scale2, _ = fast._view_of(s.view)
    colours = fast._palette_colours(s.palette)

    def whole():
        for j in range(len(s.frames)):
            render(s.scene_at(j), s.frames[j], s.view, s.palette)

    def frame_kernel():
        for _, a, p, _ in frames:
            K.frame(p, scale, cx, cy, half_scale2, scale2, a.tri, a.tri_face, a.face_count,
                    a.face_area, a.face_layer, layer_eps, nudge, coplanar_limit, a.edge_a,
                    a.edge_b, a.slot_key, a.slot_start, a.bits, a.dense, buf.classes_of(a, K),
                    a.keys, a.key_edge, a.edge_v, a.edge_creased, a.face_vstart, a.face_verts,
                    colours, True, buf.ids, buf.zbuf, buf.line, low, high, buf.row_lo,
                    buf.row_hi)

    def raster_only():
        for _, a, _, (X, Y, depth, offset, _, _) in frames:
            K.rasterise(X, Y, depth, a.tri, a.tri_face, a.tri_face, offset, buf.ids, buf.zbuf,
                        buf.row_lo, buf.row_hi)

    def raster_and_lines():
        for _, a, _, (X, Y, depth, offset, coplanar, table) in frames:
            K.rasterise(X, Y, depth, a.tri, a.tri_face, a.tri_face, offset, buf.ids, buf.zbuf,
                        buf.row_lo, buf.row_hi)
            if a.bits == 0:
                K.outline_compose(buf.ids, buf.zbuf, a.face_count, a.dense, buf.classes_of(a, K),
                                  a.keys, a.key_edge, coplanar, a.edge_a, a.edge_b, a.edge_v,
                                  a.edge_creased, a.face_vstart, a.face_verts, X, Y, table, low,
                                  high, buf.row_lo, buf.row_hi)
            else:
                K.clear_lines(buf.line, buf.row_lo, buf.row_hi)
                K.outlines(buf.ids, buf.zbuf, a.face_count, a.slot_key, a.slot_start, a.bits,
                           a.keys, a.key_edge, coplanar, a.edge_v, a.edge_creased, X, Y,
                           buf.line, buf.row_lo, buf.row_hi)
                K.compose(buf.ids, buf.line, table, a.face_count, low, high, buf.row_lo,
                          buf.row_hi)

    us = 1e6 / len(s.frames)
    raster = best(raster_only) * us
    return {"render": best(whole) * us, "frame": best(frame_kernel) * us, "rasterise": raster,
            "outlines+compose": best(raster_and_lines) * us - raster}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if fast.kernels() is None:
        print("the compiled kernels are off (numba missing or ORIGAMI_NO_JIT set)")
        return 2
    sizes = [int(a) for a in argv] or list(scenes.SIZES)
    print("us a frame (min of 40 passes over the 33 frames)")
    print("triangles |   render |  _jit.frame | rasterise | outlines+compose")
    for size in sizes:
        m = measure(size)
        print(f"{size:9d} | {m['render']:8.1f} | {m['frame']:11.1f} | {m['rasterise']:9.1f} | "
              f"{m['outlines+compose']:16.1f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
