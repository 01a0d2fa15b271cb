"""The kernels made ready in the background as the REPL's prompt appears (shell/warm_up.py):
it folds and draws on its own fresh sheet, never touches the user's model, never reports its
own failures, and is off where nothing is compiled."""

import threading

import numpy as np

from origami_repl.language.interpreter import Interpreter
from origami_repl.shell import first_run, repl, warm_up
from origami_repl.timeline import FrameRef, render_ref

from conftest import drive, typed


def test_the_warm_up_folds_are_real_folds_on_the_fresh_sheet():
    # _quietly swallows errors, so a line that stopped being valid would warm up nothing
    i = Interpreter()
    for line in warm_up.LINES:
        i.run_line(line)
    assert [s.text for s in i.document.steps] == list(warm_up.LINES)
    # the second fold crosses the first's crease: a frame with a crease line on turned faces
    assert i.document.steps[0].end.creases and len(i.document.steps) == 2


def test_the_thread_draws_and_ends_without_a_word(monkeypatch):
    drawn = []
    real = warm_up._fold_and_draw
    monkeypatch.setattr(warm_up, "_fold_and_draw", lambda: drawn.append(real()))
    thread = warm_up.start()
    assert thread is not None and thread.daemon  # quitting never waits for it
    thread.join(120)
    assert not thread.is_alive() and drawn == [None]


def test_a_failure_in_the_background_is_not_reported(monkeypatch):
    reported = []
    monkeypatch.setattr(threading, "excepthook", lambda args: reported.append(args))

    def broken():
        raise RuntimeError("numba could not compile")

    monkeypatch.setattr(warm_up, "_fold_and_draw", broken)
    thread = warm_up.start()
    thread.join(10)
    assert reported == []


def test_nothing_is_started_without_the_kernels(monkeypatch):
    monkeypatch.setenv("ORIGAMI_NO_JIT", "1")
    assert warm_up.start() is None


def test_the_user_model_is_untouched_and_draws_the_same(environ, monkeypatch):
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: False)
    i = Interpreter()
    rc, out = drive(typed("diag A C"), environ, interpreter=i, warm_up=True)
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
