"""Each compiled kernel is compiled once: a new installation's first replay compiles every
kernel it calls (seconds each for the frame kernels), and an argument that arrives read-only
in one call and writable in another (a frozen sheet's array against a fresh one) makes numba
compile that kernel a second time. Replaying shipped sessions of every kind of fold, in a
process of their own, must leave one signature per kernel."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

SCRIPT = r"""
import gc, json, sys
from pathlib import Path
from origami_repl.display import fast
from origami_repl.language.interpreter import Interpreter
from origami_repl.timeline import iter_frames
from origami_repl.shell import warm_up

if fast.kernels() is None:
    print(json.dumps(None)); sys.exit(0)
warm_up._fold_and_draw()
for name in sys.argv[1:]:
    path = Path(name)
    doc = Interpreter(base_dir=path.parent).load_file(path)
    for store in iter_frames(doc):
        pass
from numba.core.registry import CPUDispatcher
twice = {}
for obj in gc.get_objects():
    try:
        if type(obj) is not CPUDispatcher or not obj.py_func.__module__.startswith("origami_repl"):
            continue
        if len(obj.signatures) > 1:
            twice[obj.py_func.__module__ + "." + obj.py_func.__name__] = [
                [str(t) for t in s] for s in obj.signatures]
    except ReferenceError:
        continue
print(json.dumps(twice))
"""

# a basic fold and unfold, a collapse, squash, petal, rabbit ear, inside and outside reverse
SESSIONS = ["preliminary_base", "fig6_squash", "bird_base", "rabbit_ear", "inside_reverse",
            "outside_reverse", "crane"]


def test_every_kernel_a_replay_calls_is_compiled_once():
    env = dict(os.environ)
    env.pop("ORIGAMI_NO_JIT", None)
    paths = [str(ROOT / "sessions" / f"{name}.ori") for name in SESSIONS]
    done = subprocess.run([sys.executable, "-c", SCRIPT, *paths], capture_output=True, text=True,
                          env=env, cwd=ROOT, timeout=900)
    assert done.returncode == 0, done.stderr
    twice = json.loads(done.stdout.strip().splitlines()[-1])
    if twice is None:
        pytest.skip("numba is not installed: nothing is compiled")
    assert twice == {}, "compiled more than once: " + ", ".join(twice)
