"""The REPL in a real pseudo-terminal, as a person meets it: prompt, preview, Tab, Ctrl-C,
Ctrl-D, and kill -9 losing nothing."""

import os
import signal
import sys

import pytest

pexpect = pytest.importorskip("pexpect")

from origami_repl.shell.autosave import autosaves  # noqa: E402

PROMPT = "origami>"
UPPER_HALF = "\u2580"


@pytest.fixture
def spawn(state):
    children = []

    def start(*args, preexec_fn=None):
        env = {k: v for k, v in os.environ.items() if k not in ("NO_COLOR", "COLORTERM")}
        env.update(ORIGAMI_REPL_STATE=str(state), TERM="xterm-256color")
        child = pexpect.spawn(sys.executable, ["-m", "origami_repl", *args], env=env, encoding="utf-8",
                              # Ctrl-C may cut a half-block character in two mid-play.
                              codec_errors="replace", dimensions=(40, 100), preexec_fn=preexec_fn,
                              timeout=120)  # a guard against a hang, not a measure of speed
        children.append(child)
        child.expect_exact(PROMPT)
        return child

    yield start
    for child in children:
        if child.isalive():
            child.kill(signal.SIGKILL)
        child.close(force=True)


def test_fold_shows_a_colour_preview_and_ctrl_d_leaves(spawn):
    child = spawn()
    child.sendline("diag A C")
    child.expect_exact("step 1 frame 9/9: diag A C")
    assert UPPER_HALF in child.before and "\x1b[38;5;" in child.before  # 256-colour half blocks
    child.expect_exact(PROMPT)
    child.sendcontrol("d")
    child.expect_exact("bye")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0


def test_tab_completes_a_command(spawn):
    child = spawn()
    child.send("di")
    child.send("\t")
    child.expect_exact("diag")
    child.send(" A C\r")
    child.expect_exact("step 1 frame 9/9: diag A C")


def _ignoring_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@pytest.mark.parametrize("started", ["plainly", "ignoring SIGINT"])
def test_ctrl_c_stops_play_and_the_prompt_comes_back(spawn, started):
    """Ctrl-C mid-play stops it at the frame it reached. The play cannot end first whatever the
    machine's load: each frame's colour picture is kilobytes, so once the test stops reading
    the terminal, the REPL's next writes block (the pty's buffer is full) until Ctrl-C. Also
    when the REPL was started with SIGINT ignored, as a script's background job (`nohup cmd &`)
    starts its children: at a terminal, Ctrl-C is still the person's."""
    child = spawn(preexec_fn=_ignoring_sigint if started == "ignoring SIGINT" else None)
    child.sendline("frames 400")
    child.expect_exact(PROMPT)
    child.sendline("diag A C")
    child.expect_exact(PROMPT)
    child.sendline("play")
    child.expect_exact("step 1 frame 1/400: diag A C")  # playing; from here on nothing is read
    child.sendintr()
    child.expect(r"stopped at step 1 frame (\d+)/400")
    stopped = int(child.match.group(1))
    assert 1 <= stopped < 400 and "played 400 frames" not in child.before
    child.expect_exact(PROMPT)
    child.sendline("steps")
    child.expect_exact("1 step, 400 frames")


def test_kill_9_loses_nothing(spawn, state):
    child = spawn()
    child.sendline("diag A C")
    child.expect_exact("frame 9/9")
    child.sendline("flip")
    child.expect_exact("step 2 frame 9/9: flip")  # a command's picture is shown after its autosave

    def saved():
        files = autosaves(state / "sessions")
        return files and files[0].read_text() == "diag A C\nflip\n"

    assert saved()
    os.kill(child.pid, signal.SIGKILL)
    child.expect(pexpect.EOF)
    assert saved()

    again = spawn("--resume")
    assert "resumed" in again.before and "2 lines, 2 steps, 17 frames" in again.before
    again.sendline("steps")
    again.expect_exact("2 steps, 17 frames")
    assert "diag A C" in again.before and "flip" in again.before


def test_sigterm_ends_the_repl(spawn, state):
    """`kill` ends a REPL (only exports turn SIGTERM into an interruption); what was typed is
    autosaved already and its session counts as cut off, for --resume."""
    child = spawn()
    child.sendline("diag A C")
    child.expect_exact("step 1 frame 9/9: diag A C")
    child.kill(signal.SIGTERM)
    child.expect(pexpect.EOF)
    child.close()
    assert child.signalstatus == signal.SIGTERM or child.exitstatus == 128 + signal.SIGTERM
    (saved,) = autosaves(state / "sessions")
    assert saved.read_text() == "diag A C\n"
