"""The origami-repl command line: replay, check and show, driven by click's CliRunner."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

from origami_repl import __version__
from origami_repl.exporting import export
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.cli import main

from conftest import SESSIONS

FIG4 = SESSIONS / "fig4_parallel.ori"
FIG5 = SESSIONS / "fig5_diagonal.ori"


@pytest.fixture
def run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def invoke(*args):
        return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)

    return invoke


@pytest.fixture
def bad_session(tmp_path):
    """Six good lines, then an unknown point on line 7."""
    path = tmp_path / "bad.ori"
    path.write_text("# a model with a mistake\nnew 200\npoint E mid A B\npoint F mid D C\n\n"
                    "parallel EF\ndiag A Q\nflip\n")
    return path


def gif_frames(path):
    with Image.open(path) as im:
        return im.n_frames


def test_replay_fig5_to_gif_by_default(run, tmp_path):
    r = run("replay", FIG5)
    assert r.exit_code == 0, r.output
    assert (tmp_path / "fig5_diagonal.gif").is_file()
    assert gif_frames(tmp_path / "fig5_diagonal.gif") == 9
    assert "wrote fig5_diagonal.gif (9 frames)" in r.stdout


def test_replay_without_a_session_uses_the_bundled_one(run, tmp_path):
    from origami_repl.shell.session_files import DEFAULT_SESSION

    r = run("replay")
    assert r.exit_code == 0, r.output
    assert (tmp_path / (Path(DEFAULT_SESSION).stem + ".gif")).is_file()


def test_replay_fig4_to_apng_png_folder_and_text(run, tmp_path):
    r = run("replay", FIG4, "--out", "fold.png", "--delay", 40)
    assert r.exit_code == 0, r.output
    with Image.open(tmp_path / "fold.png") as im:
        assert im.n_frames == 9 and im.size == (256, 256)

    r = run("replay", FIG4, "--out", "frames", "--format", "png", "--scale", 2)
    assert r.exit_code == 0, r.output
    pngs = sorted((tmp_path / "frames").glob("*.png"))
    assert len(pngs) == 9
    with Image.open(pngs[0]) as im:
        assert im.size == (512, 512)
    assert "wrote 9 files" in r.stdout

    r = run("replay", FIG4, "--format", "text")
    assert r.exit_code == 0, r.output
    text = (tmp_path / "fig4_parallel.txt").read_text()
    assert text.count("# frame ") == 9


def test_replay_refuses_to_overwrite_without_force(run, tmp_path):
    assert run("replay", FIG5).exit_code == 0
    r = run("replay", FIG5)
    assert r.exit_code == 1 and "already exists" in r.stderr and "--force" in r.stderr
    assert run("replay", FIG5, "--force").exit_code == 0


def test_frames_override_wins_over_the_sessions_own(run, tmp_path):
    own = tmp_path / "own.ori"
    own.write_text("frames 3\ndiag A C\nframes 5\nflip\n")
    r = run("replay", own, "--frames", 4, "--format", "png", "--out", "f")
    assert r.exit_code == 0, r.output
    assert len(list((tmp_path / "f").glob("*.png"))) == 1 + 3 + 3  # two steps of 4 sharing a key


def test_frames_override_reaches_the_sessions_a_session_loads(run, tmp_path):
    (tmp_path / "inner.ori").write_text("frames 5\ndiag A C\n")
    outer = tmp_path / "outer.ori"
    outer.write_text("load inner.ori\nframes 7\nflip\n")
    r = run("replay", outer, "--frames", 4, "--format", "png", "--out", "f")
    assert r.exit_code == 0, r.output
    assert len(list((tmp_path / "f").glob("*.png"))) == 1 + 3 + 3  # both steps at 4 frames


def test_fit_override_frames_a_small_model_large(run, tmp_path):
    # A square folded in half three times ends an eighth of its size. --fit on frames the whole
    # animation (the flat square sets the scale); --fit follow frames the last step alone, which
    # starts as a quarter square, so the finished model is drawn twice as large.
    small = tmp_path / "small.ori"
    small.write_text("new 200\npoint E mid A B\npoint F mid D C\nparallel EF\npoint G mid E F\n"
                     "point H mid A D\nparallel GH\npoint J mid A E\npoint K mid H G\nparallel JK\n")

    def paper_width(fit):
        r = run("replay", small, "--fit", fit, "--format", "png", "--out", fit, "--view", 0)
        assert r.exit_code == 0, r.output
        last = sorted((tmp_path / fit).glob("*.png"))[-1]
        pixels = np.asarray(Image.open(last).convert("RGB"))
        paper = (pixels != pixels[0, 0]).any(axis=2)  # the corner is background
        columns = np.flatnonzero(paper.any(axis=0))
        return columns[-1] - columns[0]

    assert paper_width("follow") > 1.8 * paper_width("on")
    assert run("replay", small, "--fit", "sideways").exit_code == 2


def test_frames_override_keeps_error_lines(run, bad_session, tmp_path):
    r = run("replay", bad_session, "--frames", 4)
    assert r.exit_code == 2 and f"{bad_session}:7:8:" in r.stderr


def test_view_override(run, tmp_path):
    assert run("replay", FIG5, "--out", "flat.gif").exit_code == 0
    assert run("replay", FIG5, "--out", "tilted.gif", "--view", 60).exit_code == 0
    assert (tmp_path / "flat.gif").read_bytes() != (tmp_path / "tilted.gif").read_bytes()


def test_a_bad_session_is_refused_at_its_line_and_nothing_is_written(run, bad_session, tmp_path):
    r = run("replay", bad_session, "--out", "out.gif")
    assert r.exit_code == 2
    lines = r.stderr.splitlines()
    assert lines[0] == f"{bad_session}:7:8: unknown point 'Q'; known: A B C D E F"
    assert lines[1:3] == ["diag A Q", "       ^"]
    assert not (tmp_path / "out.gif").exists()
    assert list(tmp_path.glob("*.gif")) == []


def test_a_session_that_does_not_parse(run, tmp_path):
    path = tmp_path / "typo.ori"
    path.write_text("new\ndaig A C\n")
    r = run("check", path)
    assert r.exit_code == 2
    assert r.stderr.splitlines()[:3] == [f"{path}:2:1: unknown command 'daig'; did you mean 'diag'?", "daig A C", "^^^^"]


def test_check_json(run):
    r = run("check", FIG5, "--json")
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    assert report["steps"] == 1
    assert report["frames"] == 9
    assert report["max_edge_rel_err"] <= 1e-9
    assert report["interp"] == "conditional"
    assert [s["command"] for s in report["per_step"]] == ["diag A C"]


def test_check_text(run):
    r = run("check", FIG4)
    assert r.exit_code == 0
    assert "1 step, 9 frames, interp conditional" in r.stdout


def test_check_bad_file_exit_2(run, bad_session):
    r = run("check", bad_session)
    assert r.exit_code == 2 and ":7:" in r.stderr


def test_show_prints_a_plain_picture(run):
    r = run("show", FIG5, "1.5", "--plain")
    assert r.exit_code == 0, r.output
    assert r.stdout.splitlines()[-1] == "step 1 frame 5/9: diag A C"
    assert "\x1b[" not in r.stdout and "@" in r.stdout
    assert run("show", FIG5).stdout.splitlines()[-1] == "step 1 frame 9/9: diag A C"


@pytest.mark.parametrize("where, message", [("3", "step 3 does not exist"), ("1.12", "no frame 12"), ("x", "")])
def test_show_refuses_a_frame_that_is_not_there(run, where, message):
    r = run("show", FIG5, where)
    assert r.exit_code == 2 and message in r.stderr


def test_version_and_help_everywhere(run):
    for args in ([], ["replay"], ["check"], ["show"]):
        r = run(*args, "--version")
        assert r.exit_code == 0 and __version__ in r.stdout
        r = run(*args, "--help")
        assert r.exit_code == 0 and "Usage:" in r.stdout


def test_missing_session_file(run):
    r = run("replay", "nowhere.ori")
    assert r.exit_code == 2 and "does not exist" in r.stderr


@pytest.mark.parametrize("session", sorted(SESSIONS.glob("*.ori")), ids=lambda p: p.name)
def test_replay_makes_exactly_the_frames_typing_makes(run, tmp_path, session):
    """Load and replay produce byte for byte the images typing the same lines does."""
    assert run("replay", session, "--format", "png", "--out", "replayed").exit_code == 0
    i = Interpreter()
    for line in session.read_text().splitlines():
        i.run_line(line)
    export(i.document, tmp_path / "typed", "png")
    replayed = sorted((tmp_path / "replayed").iterdir())
    typed = sorted((tmp_path / "typed").iterdir())
    assert [p.name for p in replayed] == [p.name for p in typed] and len(typed) == i.document.frame_count
    for a, b in zip(replayed, typed):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_batch_commands_do_not_import_prompt_toolkit():
    """`replay` starts fast: the REPL's toolkit is loaded only when the REPL runs."""
    code = ("import sys, origami_repl.shell.cli, origami_repl.shell.session_files, origami_repl.exporting;"
            "print('prompt_toolkit' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_the_repl_reads_a_pipe_as_a_script(tmp_path):
    """No terminal on stdin (a pipe, or click's CliRunner): lines run without a prompt, and the
    exit status says whether any was refused."""
    env = {"ORIGAMI_REPL_STATE": str(tmp_path / "state"), "PATH": "/usr/bin:/bin"}
    done = subprocess.run([sys.executable, "-m", "origami_repl"], input="diag A C\ndiag Q C\nsteps\n",
                          capture_output=True, text=True, env=env, timeout=60)
    assert done.returncode == 1
    assert "diag Q C\n     ^\nunknown point 'Q'" in done.stdout
    assert "1 step, 9 frames" in done.stdout
    assert "\x1b[" not in done.stdout  # redirected: plain pictures, no red

    r = CliRunner().invoke(main, [], input="point E mid A B\npoints\n", env=env)
    assert r.exit_code == 0 and "E " in r.stdout


def test_once_a_frame_is_drawn_the_kernels_count_as_compiled():
    """The note looks for the cache of the kernel every frame calls: after a frame is drawn
    here it must be there (a renamed kernel once made every run say it was compiling)."""
    from origami_repl.display import fast
    from origami_repl.shell import first_run

    if fast.kernels() is None:
        pytest.skip("the compiled kernels are off (numba does not import, or ORIGAMI_NO_JIT is set)")
    assert callable(getattr(fast.kernels(), first_run.FRAME_KERNEL))
    import origami_repl.display as display
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, render_ref

    render_ref(Interpreter().document, FrameRef(-1, 1))  # a frame drawn: the kernels compiled or loaded

    if os.access(Path(display.__file__).parent, os.W_OK):  # where numba caches them
        assert not first_run.kernels_uncompiled()


def test_a_first_run_says_it_is_compiling(tmp_path, monkeypatch):
    """With numba's cache empty a replay spends about 15 s compiling before its first
    frame; it says so on stderr instead of looking hung, and only then."""
    from origami_repl.shell import first_run

    package = tmp_path / "display"
    (package / "__pycache__").mkdir(parents=True)
    monkeypatch.delenv("ORIGAMI_NO_JIT", raising=False)
    assert first_run.kernels_uncompiled(package)
    (package / "__pycache__" / f"_jit.{first_run.FRAME_KERNEL}-812.py311.nbi").write_bytes(b"")
    assert not first_run.kernels_uncompiled(package)
    monkeypatch.setenv("ORIGAMI_NO_JIT", "1")
    assert not first_run.kernels_uncompiled(tmp_path / "empty")

    monkeypatch.delenv("ORIGAMI_NO_JIT")
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: True)
    # the drawing kernels go to a second process, waited for before the first frame is drawn
    from origami_repl.display import render as render_module
    from origami_repl.shell import warm_up

    events = []
    monkeypatch.setattr(warm_up, "draw_elsewhere", lambda: events.append("started") or "process")
    monkeypatch.setattr(warm_up, "finish", lambda p: events.append(("finished", p)))
    real_render = render_module.render

    def render(*args, **kwargs):
        events.append("frame")
        return real_render(*args, **kwargs)

    monkeypatch.setattr(render_module, "render", render)
    monkeypatch.setattr("origami_repl.timeline.render", render)
    monkeypatch.chdir(tmp_path)
    r = CliRunner().invoke(main, ["replay", str(FIG5)], catch_exceptions=False)
    assert r.exit_code == 0 and "compiling the folding and drawing kernels, once" in r.stderr
    assert events[:3] == ["started", ("finished", "process"), "frame"]
    events.clear()
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: False)
    r = CliRunner().invoke(main, ["replay", str(FIG5), "--force"], catch_exceptions=False)
    assert r.exit_code == 0 and "compiling" not in r.stderr
    assert events[:2] == [("finished", None), "frame"]  # nothing started, nothing waited for
    # a refused session ends the second process at once; a FOLD export starts none
    monkeypatch.setattr(first_run, "kernels_uncompiled", lambda package=None: True)
    monkeypatch.setattr(warm_up, "stop", lambda p: events.append(("stopped", p)))
    bad = tmp_path / "bad.ori"
    bad.write_text("diag A Q\n")
    events.clear()
    r = CliRunner().invoke(main, ["replay", str(bad)])
    assert r.exit_code == 2 and events == ["started", ("stopped", "process")]
    events.clear()
    r = CliRunner().invoke(main, ["replay", str(FIG5), "-o", "fig5.fold"], catch_exceptions=False)
    assert r.exit_code == 0 and "started" not in events
