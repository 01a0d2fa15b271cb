"""Profile the renderer or a session's replay with pyinstrument (pip install '.[bench]').

    python -m bench.profile render 32      # render every frame of the 32-triangle scene
    python -m bench.profile replay fig6_squash.ori
    python -m bench.profile latency        # fold commands on the 100-face model

Prints pyinstrument's call tree; ORIGAMI_NO_JIT=1 profiles the numpy reference instead.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def main(argv=None) -> int:
    from pyinstrument import Profiler

    from bench import run, scenes
    from origami_repl.display.render import render

    argv = sys.argv[1:] if argv is None else argv
    what = argv[0] if argv else "render"
    if what == "render":
        s = scenes.build(int(argv[1]) if len(argv) > 1 else 32)
        render(s.scene, s.frames[0], s.view, s.palette)  # load the kernels first

        def work():
            for j in range(len(s.frames)):
                render(s.scene_at(j), s.frames[j], s.view, s.palette)
    elif what == "replay":
        path = ROOT / "sessions" / (argv[1] if len(argv) > 1 else "fig6_squash.ori")
        run.replay_stages(path)

        def work():
            run.replay_stages(path)
    elif what == "latency":
        import argparse

        cfg = argparse.Namespace(commands=8)

        def work():
            run.bench_latency(cfg)
    else:
        print(__doc__)
        return 2
    profiler = Profiler(interval=0.0002)
    profiler.start()
    end = time.perf_counter() + 3.0
    while time.perf_counter() < end:
        work()
    profiler.stop()
    print(profiler.output_text(unicode=True, color=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
