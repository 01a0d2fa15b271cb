"""origami-repl's benchmark suite: one table, printed and written as JSON. See bench/README.md.

    python -m bench.run                 # the full run (a few minutes on 2 cores)
    python -m bench.run --quick         # a fast pass: fewer repeats, fewer commands
    python -m bench.run --render-only   # sections 1-2 only (render against the baselines)
    python -m bench.run --json PATH     # where the JSON goes (default bench/results/latest.json)

Every measurement is repeated (5 runs, 3 with --quick) and reported as the median with min and
max. Nothing here is a test: no timing lives in the test suite.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # `python bench/run.py` as well as `python -m bench.run`
    sys.path.insert(0, str(ROOT))

from bench import baselines, scenes  # noqa: E402
from bench.timing import rate  # noqa: E402
from origami_repl.display.export import to_image  # noqa: E402
from origami_repl.display.render import render  # noqa: E402

SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


# ---- measuring ---------------------------------------------------------------------------------
def spread(values: list[float]) -> dict:
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "runs": len(values)}


def repeat(measure, runs: int) -> dict:
    return spread([measure() for _ in range(runs)])


# ---- 1, 2: render only, against matplotlib and Pillow -----------------------------------------
def bench_render(cfg) -> list[dict]:
    rows = []
    for size in scenes.SIZES:
        s = scenes.build(size)
        items = [(s.scene_at(j), s.frames[j]) for j in range(len(s.frames))]
        F = len(items)

        def ours():
            for scene, positions in items:
                render(scene, positions, s.view, s.palette)

        mpl = baselines.MatplotlibRenderer(s)
        pil = baselines.PillowPainter(s)
        seconds = cfg.seconds
        row = {
            "triangles": size,
            "frames": F,
            "ours_fps": repeat(lambda: rate(ours, F, seconds), cfg.runs),
            "matplotlib_draw_fps": repeat(lambda: rate(mpl.draw_all, F, seconds), cfg.runs),
            "matplotlib_png_fps": repeat(lambda: rate(mpl.png_all, F, seconds), cfg.runs),
            "pillow_painter_fps": repeat(lambda: rate(pil.draw_all, F, seconds), cfg.runs),
        }
        mpl.close()
        ours_m = row["ours_fps"]["median"]
        row["x_matplotlib_draw"] = ours_m / row["matplotlib_draw_fps"]["median"]
        row["x_matplotlib_png"] = ours_m / row["matplotlib_png_fps"]["median"]
        row["x_pillow_painter"] = ours_m / row["pillow_painter_fps"]["median"]
        rows.append(row)
        print(f"  render {size:5d} triangles: {ours_m:8.0f} frames/s", flush=True)
    return rows


# ---- 3: the whole pipeline ---------------------------------------------------------------------
def replay_stages(path: Path) -> tuple[int, dict]:
    """One replay of a session to PNG bytes, timing engine, render and encode separately.

    The loop is timeline.iter_frames written out so each stage can be timed: the engine parses
    and evaluates the session and computes each step's frames; render builds the step's scenes
    and draws every frame into the frame store; encode reads the store out (to_image) and
    writes the PNG (Pillow, as export.write_png does).
    """
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, palette_of, scene_for, view_at

    t = {"engine": 0.0, "render": 0.0, "encode": 0.0}
    c0 = time.perf_counter()
    doc = Interpreter(base_dir=path.parent).load_file(path)
    pal = palette_of(doc)
    # Each frame's view, as iter_frames draws it (one view, or `fit follow`'s camera).
    views = [[view_at(doc, FrameRef(i, j + 1)) for j in range(step.frames)]
             for i, step in enumerate(doc.steps)]
    c1 = time.perf_counter()
    t["engine"] += c1 - c0
    frames = 0
    for i, step in enumerate(doc.steps):
        c0 = time.perf_counter()
        poses = step.all_frames(doc.settings.interp)
        c1 = time.perf_counter()
        start_scene = scene_for(step.start, step.start.layer)
        end_scene = scene_for(step.end, step.end.layer)
        stores = []
        for j in range(0 if i == 0 else 1, step.frames):
            scene = end_scene if j == step.frames - 1 else start_scene
            stores.append(render(scene, poses[j], views[i][j], pal, outlines=doc.settings.outlines))
        c2 = time.perf_counter()
        for store in stores:
            to_image(store).save(io.BytesIO(), format="PNG")
        c3 = time.perf_counter()
        t["engine"] += c1 - c0
        t["render"] += c2 - c1
        t["encode"] += c3 - c2
        frames += len(stores)
    return frames, t


def replay_public(path: Path, folder: Path) -> int:
    """One replay through the public functions: load_file, iter_frames, write_png_sequence."""
    from origami_repl.display.export import write_png_sequence
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import iter_frames

    doc = Interpreter(base_dir=path.parent).load_file(path)
    return len(write_png_sequence(iter_frames(doc), folder, overwrite=True))


def bench_pipeline(cfg) -> list[dict]:
    """Each session: the replay to PNG bytes (stages timed), bare encoding of the same frames
    and the replay to files, each run measuring them back to back.

    "of bare" is the median over runs of each run's pipeline rate over its bare encode rate;
    within a run each replay is followed by the bare encoding of the same frames, in turn, so a
    burst of other work on the machine slows both sides of the ratio it lands in, instead of
    one of two medians taken apart (or one of two seconds measured one after the other).
    """
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import iter_frames

    rows = []
    for path in SESSIONS:
        stages_runs, fps_runs, files_runs, bare_runs = [], [], [], []
        doc = Interpreter(base_dir=path.parent).load_file(path)
        images = [to_image(store) for store in iter_frames(doc)]
        with tempfile.TemporaryDirectory() as tmp:
            for _ in range(cfg.runs):
                total = {"engine": 0.0, "render": 0.0, "encode": 0.0}
                frames = bare_frames = 0
                bare = 0.0
                start = time.perf_counter()
                # one replay, then the bare encoding of the same frames, in turn: a burst of
                # other work lands on both sides of the ratio, not on a second of one of them
                while time.perf_counter() - start < 2 * cfg.seconds:
                    n, t = replay_stages(path)
                    frames += n
                    for key in total:
                        total[key] += t[key]
                    c0 = time.perf_counter()
                    for im in images:
                        im.save(io.BytesIO(), format="PNG")
                    bare += time.perf_counter() - c0
                    bare_frames += len(images)
                spent = sum(total.values())
                fps_runs.append(frames / spent)
                stages_runs.append({key: total[key] / spent for key in total})
                bare_runs.append(bare_frames / bare)
                files_runs.append(rate(lambda: replay_public(path, Path(tmp)), len(images),
                                       cfg.seconds))
        row = {
            "session": path.name,
            "frames": len(images),
            "pipeline_fps": spread(fps_runs),
            "share": {key: statistics.median(r[key] for r in stages_runs)
                      for key in ("engine", "render", "encode")},
            "pipeline_files_fps": spread(files_runs),
            "bare_png_encode_fps": spread(bare_runs),
            "of_bare_encode_runs": spread([p / b for p, b in zip(fps_runs, bare_runs)]),
            "files_of_bare_encode_runs": spread([f / b for f, b in zip(files_runs, bare_runs)]),
        }
        row["of_bare_encode"] = row["of_bare_encode_runs"]["median"]
        row["files_of_bare_encode"] = row["files_of_bare_encode_runs"]["median"]
        rows.append(row)
        print(f"  pipeline {path.name}: {row['pipeline_fps']['median']:.0f} frames/s", flush=True)
    return rows


# ---- 4: the compound-fold solver against scipy.optimize.fsolve ---------------------------------
def bench_solver(cfg) -> list[dict]:
    from bench import solver_systems

    rows = []
    base = solver_systems.squash_systems()
    for frames in cfg.solver_frames:
        for copies in cfg.solver_copies:
            system = solver_systems.batched(base, frames, copies)
            ours = repeat(lambda: solver_systems.time_ours(system, cfg.seconds), cfg.runs)
            theirs = repeat(lambda: solver_systems.time_fsolve(system, cfg.seconds), cfg.runs)
            agree = solver_systems.agreement(system)
            row = {
                "frames": frames,
                "solved_points": copies,
                "ours_us_per_point_frame": ours,
                "fsolve_us_per_point_frame": theirs,
                "x_fsolve": theirs["median"] / ours["median"],
                "max_difference": agree,
            }
            rows.append(row)
            print(f"  solver {frames} frames x {copies} points: {row['x_fsolve']:.1f}x fsolve",
                  flush=True)
    path_row = solver_systems.path_build(cfg)
    rows.append(path_row)
    return rows


# ---- 5: interactive latency --------------------------------------------------------------------
MODEL_100 = (["new 200"]
             + [f"point P{i} on AB {i}/10" for i in range(1, 10)]
             + [f"point Q{i} on DC {i}/10" for i in range(1, 10)]
             + [f"point R{i} on AD {i}/10" for i in range(1, 10)]
             + [f"point S{i} on BC {i}/10" for i in range(1, 10)]
             + [f"parallel P{i}Q{i} unfold" for i in range(1, 10)]
             + [f"parallel R{i}S{i} unfold" for i in range(1, 10)])
FOLDS = ["diag A C", "diag B D", "parallel P5Q5", "parallel R5S5", "diag C A mountain",
         "parallel P3Q3 move A", "diag B D 90", "parallel R7S7 mountain"]


def bench_latency(cfg) -> dict:
    from origami_repl.display.preview import preview_text
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import render_ref

    it = Interpreter()
    for line in MODEL_100:
        it.run_line(line)
    faces = it.document.steps[-1].end.face_count
    stages = {"parse_evaluate": [], "render": [], "preview": [], "total": []}
    for n in range(cfg.commands + len(FOLDS)):
        line = FOLDS[n % len(FOLDS)]
        c0 = time.perf_counter()
        outcome = it.run_line(line)
        c1 = time.perf_counter()
        store = render_ref(it.document, outcome.show)
        c2 = time.perf_counter()
        preview_text(store, 80, 24, "truecolor")
        c3 = time.perf_counter()
        it.run_line("undo")
        if n < len(FOLDS):
            continue  # the first round warms up
        stages["parse_evaluate"].append(c1 - c0)
        stages["render"].append(c2 - c1)
        stages["preview"].append(c3 - c2)
        stages["total"].append(c3 - c0)
    out = {"faces": faces, "commands": len(stages["total"]), "folds": FOLDS}
    for key, values in stages.items():
        ms = np.array(values) * 1e3
        out[key + "_ms"] = {"median": float(np.median(ms)), "p95": float(np.percentile(ms, 95)),
                            "min": float(ms.min()), "max": float(ms.max())}
    print(f"  latency: p95 {out['total_ms']['p95']:.1f} ms on {faces} faces", flush=True)
    return out


# ---- 6: peak memory, and what numba costs at start --------------------------------------------
MEMORY_SCRIPT = r"""
import io, json, resource, sys, tracemalloc
from pathlib import Path
sys.path.insert(0, sys.argv[2])
from origami_repl.display.export import to_image
from origami_repl.language.interpreter import Interpreter
from origami_repl.timeline import iter_frames
path = Path(sys.argv[1])
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
tracemalloc.start()
doc = Interpreter(base_dir=path.parent).load_file(path)
frames = 0
for store in iter_frames(doc):
    to_image(store).save(io.BytesIO(), format="PNG")
    frames += 1
current, peak = tracemalloc.get_traced_memory()
print(json.dumps({"frames": frames, "traced_peak_mb": peak / 2**20,
                  "rss_before_replay_mb": base / 1024,
                  "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""

STARTUP_SCRIPT = r"""
import json, sys, time
t0 = time.perf_counter()
sys.path.insert(0, sys.argv[1])
import numpy as np
from origami_repl.display.render import render
from origami_repl.display.projection import View
from origami_repl.display.scene import Scene
from origami_repl.display import fast
t1 = time.perf_counter()
scene = Scene(np.array([[0, 1, 2]]), np.array([0]), np.array([0.5]), np.zeros(1),
              np.zeros((0, 2), int), np.zeros((0, 2), int), np.zeros(0, bool))
positions = np.array([[0.0, 1, 0], [0, 0, 1], [0, 0, 0]])
view = View(scale=100.0)
kernels = fast.kernels()
t2 = time.perf_counter()
render(scene, positions, view)
t3 = time.perf_counter()
render(scene, positions, view)
t4 = time.perf_counter()
print(json.dumps({"jit": kernels is not None, "import_s": t1 - t0, "numba_import_s": t2 - t1,
                  "first_frame_s": t3 - t2, "second_frame_s": t4 - t3}))
"""


def _subprocess_json(script: str, *args: str, env: dict | None = None) -> dict:
    out = subprocess.run([sys.executable, "-c", script, *args], capture_output=True, text=True,
                         check=True, env={**os.environ, **(env or {})})
    return json.loads(out.stdout.strip().splitlines()[-1])


def bench_memory() -> dict:
    from origami_repl.language.interpreter import Interpreter

    sizes = {p: Interpreter(base_dir=p.parent).load_file(p).frame_count for p in SESSIONS}
    largest = max(SESSIONS, key=lambda p: (sizes[p], p.name))
    got = _subprocess_json(MEMORY_SCRIPT, str(largest), str(ROOT))
    got["session"] = largest.name
    print(f"  memory: {got['max_rss_mb']:.0f} MB max RSS replaying {largest.name}", flush=True)
    return got


def bench_startup(cfg) -> dict:
    warm = [_subprocess_json(STARTUP_SCRIPT, str(ROOT)) for _ in range(cfg.runs)]
    out = {key: spread([w[key] for w in warm])
           for key in ("import_s", "numba_import_s", "first_frame_s", "second_frame_s")}
    out["jit"] = warm[0]["jit"]
    with tempfile.TemporaryDirectory() as cache:  # an empty cache: what the first run pays
        out["cold_compile"] = _subprocess_json(STARTUP_SCRIPT, str(ROOT),
                                               env={"NUMBA_CACHE_DIR": cache})
    numpy_only = _subprocess_json(STARTUP_SCRIPT, str(ROOT), env={"ORIGAMI_NO_JIT": "1"})
    out["numpy_only_first_frame_s"] = numpy_only["first_frame_s"]
    print(f"  startup: first frame {out['first_frame_s']['median'] * 1e3:.0f} ms (cached), "
          f"{out['cold_compile']['first_frame_s']:.1f} s compiling", flush=True)
    return out


# ---- the machine and the table -----------------------------------------------------------------
def machine() -> dict:
    import matplotlib
    import numba
    import PIL
    import scipy

    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "system": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "pillow": PIL.__version__,
        "matplotlib": matplotlib.__version__,
        "scipy": scipy.__version__,
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        "jit": __import__("origami_repl.display.fast", fromlist=["kernels"]).kernels() is not None,
    }


def fmt(m: dict, scale: float = 1.0, digits: int = 0) -> str:
    return (f"{m['median'] * scale:,.{digits}f} "
            f"[{m['min'] * scale:,.{digits}f}-{m['max'] * scale:,.{digits}f}]")


def table(result: dict) -> str:
    m = result["machine"]
    lines = [
        f"origami-repl benchmark ({'quick' if result['quick'] else 'full'} run, "
        f"{result['runs']} runs each: median [min-max])",
        f"machine: {m['cpu']}, {m['cores']} cores, {m['system']}, load {m['load_average']}",
        f"python {m['python']}, numpy {m['numpy']}, numba {m['numba']} (jit "
        f"{'on' if m['jit'] else 'OFF'}), Pillow {m['pillow']}, matplotlib {m['matplotlib']}, "
        f"scipy {m['scipy']}",
        "",
        "1-2. Render only, frames/s (256x256, same folded grid frames for every renderer)",
        f"{'triangles':>9} | {'origami-repl':>24} | {'mpl draw':>18} | {'mpl PNG':>16} | "
        f"{'Pillow painter':>20} | {'x mpl':>6} | {'x Pillow':>8}",
    ]
    for r in result["render"]:
        lines.append(f"{r['triangles']:>9} | {fmt(r['ours_fps']):>24} | "
                     f"{fmt(r['matplotlib_draw_fps']):>18} | {fmt(r['matplotlib_png_fps']):>16} |"
                     f" {fmt(r['pillow_painter_fps']):>20} | {r['x_matplotlib_draw']:>6.1f} | "
                     f"{r['x_pillow_painter']:>8.2f}")
    if "pipeline" not in result:  # --render-only
        return "\n".join(lines)
    lines += ["", "3. Whole pipeline: replay to PNG (engine + render + encode), frames/s",
              f"{'session':>27} | {'frames':>6} | {'pipeline':>20} | {'engine/render/encode':>20}"
              f" | {'bare PNG encode':>20} | {'of bare, per run':>16} | {'to files':>8}"]
    for r in result["pipeline"]:
        sh = r["share"]
        shares = f"{sh['engine']:.0%}/{sh['render']:.0%}/{sh['encode']:.0%}"
        ratio = r.get("of_bare_encode_runs")
        ratio = (f"{ratio['median']:.0%} [{ratio['min']:.0%}-{ratio['max']:.0%}]" if ratio
                 else f"{r['of_bare_encode']:.0%}")
        lines.append(f"{r['session']:>27} | {r['frames']:>6} | {fmt(r['pipeline_fps']):>20} | "
                     f"{shares:>20} | {fmt(r['bare_png_encode_fps']):>20} | "
                     f"{ratio:>16} | {r['files_of_bare_encode']:>8.0%}")
    lines += ["", "4. Compound-fold solver: us per solved point per frame (squash step's systems)",
              f"{'frames':>6} | {'points':>6} | {'newton_batch':>22} | {'scipy fsolve':>22} | "
              f"{'x fsolve':>8} | {'max diff':>8}"]
    for r in result["solver"]:
        lines.append(f"{r['frames']:>6} | {r['solved_points']:>6} | "
                     f"{fmt(r['ours_us_per_point_frame'], digits=1):>22} | "
                     f"{fmt(r['fsolve_us_per_point_frame'], digits=1):>22} | "
                     f"{r['x_fsolve']:>8.1f} | {r['max_difference']:>8.1e}")
    lat = result["latency"]
    lines += ["", f"5. Interactive latency: fold command -> preview text ready, "
                  f"{lat['faces']}-face model, {lat['commands']} commands, ms",
              f"{'stage':>15} | {'median':>7} | {'p95':>7} | {'max':>7}"]
    for key in ("parse_evaluate", "render", "preview", "total"):
        v = lat[key + "_ms"]
        lines.append(f"{key:>15} | {v['median']:>7.2f} | {v['p95']:>7.2f} | {v['max']:>7.2f}")
    mem, st = result["memory"], result["startup"]
    lines += ["", f"6. Peak memory replaying {mem['session']} ({mem['frames']} frames to PNG): "
                  f"{mem['traced_peak_mb']:.1f} MB traced (tracemalloc), "
                  f"{mem['max_rss_mb']:.0f} MB max RSS ({mem['rss_before_replay_mb']:.0f} MB "
                  f"before the replay)",
              f"   Start: import {fmt(st['import_s'], 1e3)} ms, numba import "
              f"{fmt(st['numba_import_s'], 1e3)} ms, first frame {fmt(st['first_frame_s'], 1e3)}"
              f" ms (kernels cached), {st['cold_compile']['first_frame_s']:.1f} s with an empty "
              f"cache; numpy-only first frame {st['numpy_only_first_frame_s'] * 1e3:.0f} ms"]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, shorter timings")
    parser.add_argument("--render-only", action="store_true",
                        help="only sections 1-2 (render against matplotlib and Pillow)")
    parser.add_argument("--json", type=Path, default=ROOT / "bench" / "results" / "latest.json",
                        help="where to write the JSON (default bench/results/latest.json)")
    args = parser.parse_args(argv)
    cfg = argparse.Namespace(
        runs=3 if args.quick else 5,
        seconds=0.2 if args.quick else 0.6,
        commands=24 if args.quick else 200,
        solver_frames=(9, 100) if args.quick else (9, 33, 100),
        solver_copies=(1, 8) if args.quick else (1, 4, 16),
    )
    print("origami-repl benchmark: measuring ...", flush=True)
    result = {"quick": args.quick, "runs": cfg.runs, "command": "python -m bench.run"
              + (" --quick" if args.quick else "")
              + (" --render-only" if args.render_only else ""), "machine": machine()}
    started = time.perf_counter()
    result["render"] = bench_render(cfg)
    if not args.render_only:
        result["pipeline"] = bench_pipeline(cfg)
        result["solver"] = bench_solver(cfg)
        result["latency"] = bench_latency(cfg)
        result["memory"] = bench_memory()
        result["startup"] = bench_startup(cfg)
    result["seconds"] = time.perf_counter() - started
    result["machine"]["load_average_end"] = (list(os.getloadavg()) if hasattr(os, "getloadavg")
                                             else None)
    text = table(result)
    result["table"] = text
    print()
    print(text)
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(result, indent=1) + "\n")
    print(f"\nwritten to {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
