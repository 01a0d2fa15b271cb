"""Exports as the frame count grows: peak memory, and PNG frames on one core or all of them.

    python -m bench.streaming              # about 2 minutes on 2 cores
    python -m bench.streaming --quick      # 100 and 1,000 frames only

1. Peak memory. A session of `frames N`, `diag A C`, `diag B D` (2N - 1 frames) is exported in a
   fresh process to each format, and the process reports its own peak resident memory (max RSS).
   Every format streams its frames (display/animation_files.py, export.py), so the figures
   should stay flat in N; the FOLD export builds its document whole, so it grows.
2. PNG frames on every core. The same frames written as a PNG sequence by `write_png_sequence`
   with one encoding thread and with one a core, against Pillow encoding the same frames, already
   drawn, on one thread ("bare"): the ratio to bare is what the drawing costs and the second
   core wins back. Runs interleave (bare, one thread, all threads, again), medians of 3.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

FORMATS = ("gif", "apng", "png", "text", "fold")
_SUFFIX = {"gif": ".gif", "apng": ".png", "png": "", "text": ".txt", "fold": ".fold"}

# Run in a fresh process: export one session, report max RSS (Linux: kilobytes).
_EXPORT = """
import json, resource, sys
sys.path.insert(0, sys.argv[4])
from pathlib import Path
from origami_repl.exporting import export
from origami_repl.language.interpreter import Interpreter
session, out, fmt = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3]
doc = Interpreter(base_dir=session.parent).load_file(session)
export(doc, out, fmt, overwrite=True)
print(json.dumps({"frames": doc.frame_count,
                  "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def _session(folder: Path, n: int) -> Path:
    path = folder / f"frames_{n}.ori"
    path.write_text(f"frames {n}\ndiag A C\ndiag B D\n")
    return path


def peak_memory(counts: list[int]) -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for n in counts:
            session = _session(folder, n)
            row = {"frames": None}
            for fmt in FORMATS:
                out = folder / f"out_{n}_{fmt}{_SUFFIX[fmt]}"
                done = subprocess.run([sys.executable, "-c", _EXPORT, str(session), str(out), fmt, str(ROOT)],
                                      capture_output=True, text=True, check=True)
                got = json.loads(done.stdout.strip().splitlines()[-1])
                row["frames"] = got["frames"]
                row[fmt] = got["max_rss_mb"]
            rows.append(row)
            print("  " + f"{row['frames']:>6} frames: " + "  ".join(f"{f} {row[f]:.0f} MB" for f in FORMATS), flush=True)
    return rows


def png_cores(n: int = 600, runs: int = 3) -> dict:
    import io

    from origami_repl.display import export
    from origami_repl.display.export import to_image
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import iter_frames

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        doc = Interpreter(base_dir=folder).load_file(_session(folder, n // 2))
        drawn = list(iter_frames(doc))
        threads = export.encoding_threads()
        real = export.encoding_threads

        def bare() -> float:
            start = time.perf_counter()
            for frame in drawn:
                to_image(frame).save(io.BytesIO(), format="PNG")
            return len(drawn) / (time.perf_counter() - start)

        def replay(k: int) -> float:
            export.encoding_threads = lambda: k
            try:
                out = folder / f"seq_{k}"
                start = time.perf_counter()
                export.write_png_sequence(iter_frames(doc), out, count=doc.frame_count, overwrite=True)
                return doc.frame_count / (time.perf_counter() - start)
            finally:
                export.encoding_threads = real

        one, every = [], []
        for _ in range(runs):
            b = bare()
            one.append(replay(1) / b)
            every.append(replay(threads) / b)
    result = {"frames": doc.frame_count, "threads": threads, "one_thread_of_bare": statistics.median(one),
              "all_threads_of_bare": statistics.median(every), "runs": runs}
    print(f"  PNG frames, {result['frames']} frames: one thread {result['one_thread_of_bare']:.2f} x bare "
          f"encoding, {threads} threads {result['all_threads_of_bare']:.2f} x", flush=True)
    return result


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    counts = [50, 500] if "--quick" in argv else [50, 500, 5000]
    print(f"exports, load {os.getloadavg()[0]:.2f}")
    print("1. peak memory (max RSS of a fresh process exporting the animation)")
    peak_memory(counts)
    print("2. PNG frames on every core")
    png_cores()
    return 0


if __name__ == "__main__":
    sys.exit(main())
