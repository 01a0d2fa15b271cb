"""Where a rendered frame goes: each compiled kernel timed alone on the benchmark's frames.

    python -m bench.kernels            # 2, 32, 128, 512, 2048 triangles
    python -m bench.kernels 32 128     # some sizes

For each size, us a frame (the scene's 33 frames drawn in turn, as bench.run draws them; min
over 40 passes, so a busy machine shows up less): `render` (everything), `_jit.frame` (the one
kernel call, `_jit.frame_packed`, Python left out), `rasterise` alone, and the outlines with compose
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
    """What `_jit.frame_packed` computes for frame j before it draws (`_jit.project`): snapped
    screen coordinates, face sides, planes, layer ranks, coplanarity and the colour table."""
    scene = s.scene_at(j)
    a = fast.scene_arrays(scene)
    positions = np.ascontiguousarray(s.frames[j])
    view = fast._packed_view(s.view)
    f, n = a.face_count, positions.shape[1]
    p, X, Y = np.empty((3, n)), np.empty(n), np.empty(n)
    xi, yi = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    cross, normals = np.empty((f, 3)), np.empty((f, 3))
    side, brightness = np.empty(f, dtype=np.int64), np.empty(f, dtype=np.int64)
    plane, rank = np.empty((f, 3), dtype=np.int64), np.empty(f, dtype=np.int64)
    K.project(positions, view, a.tri, a.tri_face, f, a.face_area, a.face_vstart, a.face_verts,
              a.rank_pos, a.rank_neg, p, X, Y, xi, yi, cross, normals, side, brightness, plane,
              rank)
    na, nb = normals[a.edge_a], normals[a.edge_b]
    coplanar = np.abs(na[:, 0] * nb[:, 0] + na[:, 1] * nb[:, 1] + na[:, 2] * nb[:, 2]) > COPLANAR
    colours = fast._palette_colours(s.palette)
    table = np.empty(2 * f + 2, dtype=np.uint16)
    K.colour_table(side > 0, brightness, *colours, table)
    return scene, a, positions, (xi, yi, X, Y, side, plane, rank, coplanar, table)


def measure(size: int) -> dict:
    K = fast.kernels()
    s = scenes.build(size)
    frames = [frame_inputs(s, j, K) for j in range(len(s.frames))]
    buf = fast._Buffers()  # work buffers of our own, as a thread of its own would have
    low = np.empty(fast.SIZE * fast.SIZE // 8, dtype=np.uint64)
    high = np.empty(fast.SIZE * fast.SIZE // 8, dtype=np.uint8)
    view = fast._packed_view(s.view)
    colours = fast._palette_colours(s.palette)

    def whole():
        for j in range(len(s.frames)):
            render(s.scene_at(j), s.frames[j], s.view, s.palette)

    def frame_kernel():
        for _, a, positions, _ in frames:
            K.frame_packed(positions, view, a.ints, a.face_area, a.dense, a.edge_creased,
                           buf.classes_of(a, K), colours, True, buf.ids, buf.zbuf, buf.line, low,
                           high, buf.row_lo, buf.row_hi)

    def raster_only():
        for _, a, _, (xi, yi, _, _, side, plane, rank, _, _) in frames:
            K.rasterise(xi, yi, a.tri, a.tri_face, side, plane, rank, buf.ids, buf.zbuf,
                        buf.row_lo, buf.row_hi)

    def raster_and_lines():
        for _, a, _, (xi, yi, X, Y, side, plane, rank, coplanar, table) in frames:
            K.rasterise(xi, yi, a.tri, a.tri_face, side, plane, rank, buf.ids, buf.zbuf,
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
