"""The kernels made ready in the background as the REPL's prompt appears (shell/warm_up.py):
it folds and draws the default session in a document of its own, never touches the user's
model, never reports its own failures, and is off where nothing is compiled; a first replay's
second process draws a flat sheet (drawing kernels only) and is waited for."""

import os
import threading

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.shell import first_run, repl, warm_up
from origami_repl.timeline import FrameRef, render_ref

from conftest import drive, typed

# With ORIGAMI_NO_JIT set there is nothing to compile and no thread (the test of that is below).
needs_the_thread = pytest.mark.skipif(
    os.environ.get("ORIGAMI_NO_JIT", "") not in ("", "0"),
    reason="ORIGAMI_NO_JIT is set: warm_up.start() starts no thread to test")


@needs_the_thread
def test_the_thread_draws_and_ends_without_a_word(monkeypatch):
    drawn = []
    real = warm_up._fold_and_draw
    monkeypatch.setattr(warm_up, "_fold_and_draw", lambda: drawn.append(real()))
    thread = warm_up.start()
    assert thread is not None and thread.daemon  # quitting never waits for it
    thread.join(120)
    assert not thread.is_alive() and drawn == [None]


@needs_the_thread
def test_a_failure_in_the_background_is_not_reported(monkeypatch):
    reported = []
    monkeypatch.setattr(threading, "excepthook", lambda args: reported.append(args))

    ran = []

    def broken():
        ran.append(True)
        raise RuntimeError("numba could not compile")

    monkeypatch.setattr(warm_up, "_fold_and_draw", broken)
    thread = warm_up.start()
    thread.join(120)  # a guard against a hang: the thread raises at once
    assert ran == [True] and not thread.is_alive()  # it failed, and then ...
    assert reported == []  # ... said nothing


def test_nothing_is_started_without_the_kernels(monkeypatch):
    monkeypatch.setenv("ORIGAMI_NO_JIT", "1")
    assert warm_up.start() is None


@needs_the_thread
def test_the_user_model_is_untouched_and_draws_the_same(environ, monkeypatch):
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: False)
    started = []
    real_start = warm_up.start
    monkeypatch.setattr(warm_up, "start", lambda: started.append(real_start()))
    i = Interpreter()
    rc, out = drive(typed("diag A C"), environ, interpreter=i, warm_up=True)
    started[0].join(120)  # (left running, it would fold on into the next tests)
    assert not started[0].is_alive()
    assert rc == 0 and [s.text for s in i.document.steps] == ["diag A C"]
    alone = Interpreter()
    alone.run_line("diag A C")
    ref = FrameRef(0, 5)
    assert np.array_equal(render_ref(i.document, ref).levels(), render_ref(alone.document, ref).levels())


def test_the_prompt_says_it_is_compiling_when_it_is(environ, monkeypatch):
    started = []
    monkeypatch.setattr(warm_up, "start", lambda: started.append(True))
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: True)
    rc, out = drive("", environ, warm_up=True)
    assert started == [True] and repl.WARMING in out
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: False)
    rc, out = drive("", environ, warm_up=True)
    assert repl.WARMING not in out


def test_tests_pipes_start_no_warm_up(environ, monkeypatch):
    started = []
    monkeypatch.setattr(warm_up, "start", lambda: started.append(True))
    drive("", environ)  # input and output given: not a real terminal
    assert started == []


def test_the_flat_sheet_draws_with_no_fold_kernel(monkeypatch):
    # the second process of a first replay compiles the drawing kernels only: the fold
    # engine's kernels (paper/*_jit, the solver's) are the replay's own, which needs them first
    import importlib

    from origami_repl.paper import solver

    asked = []
    for name in ("angles", "clip", "heights", "kinematics", "overlap", "track"):
        module = importlib.import_module(f"origami_repl.paper.{name}_jit")
        real = module.compiled
        monkeypatch.setattr(module, "compiled", lambda real=real, name=name: asked.append(name) or real())
    real_newton = solver._compiled
    monkeypatch.setattr(solver, "_compiled", lambda: asked.append("solver") or real_newton())
    warm_up.draw_flat_sheet()
    assert asked == []
    # (the spies do see folding: the REPL's warm-up, the default session, asks for them)
    warm_up._fold_and_draw()
    assert asked, "the spies saw no fold kernel asked for"


def _hung():
    """A process that never ends by itself: it waits for a line on a pipe nobody writes to.
    (A watchdog closes the pipe after 5 minutes, so that a finish() that waits forever lets the
    process exit 0, and the test fails on that exit code, instead of hanging.)"""
    import subprocess
    import sys

    child = subprocess.Popen([sys.executable, "-c", "import sys; sys.stdin.readline()"], stdin=subprocess.PIPE)
    watchdog = threading.Timer(300, child.stdin.close)
    watchdog.daemon = True
    watchdog.start()
    return child, watchdog


def test_the_second_process_is_waited_for_and_a_hung_one_ended():
    import subprocess
    import sys

    warm_up.finish(None)  # nothing started: nothing to wait for
    quick = subprocess.Popen([sys.executable, "-c", "import sys; sys.exit(7)"])
    warm_up.finish(quick)
    assert quick.returncode == 7  # waited for: it ended by itself
    hung, watchdog = _hung()
    warm_up.finish(hung, timeout=0.5)
    watchdog.cancel()
    assert hung.returncode is not None and hung.returncode < 0  # ended by a signal, not by itself
    # a refused session: the process is ended, not waited for
    warm_up.stop(None)
    refused, watchdog = _hung()
    warm_up.stop(refused)
    watchdog.cancel()
    assert refused.returncode is not None and refused.returncode < 0
    done = subprocess.Popen([sys.executable, "-c", "pass"])
    done.wait()
    warm_up.stop(done)  # already ended: left as it ended
    assert done.returncode == 0


def test_the_second_process_imports_this_package_not_the_working_folder_s(tmp_path, monkeypatch):
    # replay run where another origami_repl sits in the working folder (a checkout beside the
    # installed copy): the second process must cache the kernels of the package in use
    import subprocess
    import sys

    import origami_repl

    decoy = tmp_path / "origami_repl"
    (decoy / "shell").mkdir(parents=True)
    (decoy / "__init__.py").write_text("")
    (decoy / "shell" / "__init__.py").write_text("")
    (decoy / "shell" / "warm_up.py").write_text("raise SystemExit(3)\n")
    monkeypatch.chdir(tmp_path)
    real = subprocess.Popen

    def popen(args, **kwargs):
        # the same command, printing which package it imported instead of drawing
        code = args[-1].replace("draw_flat_sheet()", "print(__import__('origami_repl').__file__)")
        return real([*args[:-1], code], **{**kwargs, "stdout": subprocess.PIPE})

    monkeypatch.setattr(subprocess, "Popen", popen)
    process = warm_up.draw_elsewhere()
    out, _ = process.communicate(timeout=120)
    assert process.returncode == 0
    assert out.decode().strip() == origami_repl.__file__
    assert sys.executable == process.args[0]
