"""What the operating system refuses is one line in words, never a traceback (issue 18):
a full disk behind stdout, an ASCII locale meeting other letters, input that is not UTF-8."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from origami_repl.shell.first_run import NOTE

SESSION = str(Path(__file__).resolve().parents[2] / "sessions" / "fig4_parallel.ori")


def _run(args, *, stdin: bytes = b"", env=None, stdout=subprocess.PIPE, tmp_path):
    env = {**os.environ, "ORIGAMI_REPL_STATE": str(tmp_path / "state"), **(env or {})}
    return subprocess.run([sys.executable, "-m", "origami_repl", *args], input=stdin, stdout=stdout,
                          stderr=subprocess.PIPE, env=env, cwd=tmp_path, timeout=600)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="this system has no /dev/full")
@pytest.mark.parametrize("args, stdin", [(["check", SESSION], b""), (["show", SESSION, "--plain"], b""),
                                         ([], b"flip\nsteps\n")], ids=["check", "show", "piped REPL"])
def test_a_full_disk_behind_stdout_is_one_line(args, stdin, tmp_path):
    with open("/dev/full", "wb") as full:
        done = _run(args, stdin=stdin, stdout=full, tmp_path=tmp_path)
    # A first run on a new installation says first that it compiles the kernels: not an error.
    said = [line for line in done.stderr.decode().splitlines() if line != NOTE]
    assert done.returncode == 1
    assert said == ["origami-repl: cannot go on: No space left on device"]


def test_an_ascii_locale_shows_other_letters_escaped(tmp_path):
    done = _run([], stdin="diag A C é\n".encode(), env={"PYTHONIOENCODING": "ascii"}, tmp_path=tmp_path)
    out = done.stdout.decode("ascii")
    assert done.returncode == 1  # the line was refused, as a bad command is
    assert "unknown fold option '\\xe9'" in out and "Traceback" not in done.stderr.decode()


def test_a_line_that_is_not_utf8_is_refused_and_the_rest_runs(tmp_path):
    done = _run([], stdin=b"diag A C\n\xff\xfe bad\nflip\n", tmp_path=tmp_path)
    out = done.stdout.decode()
    assert done.returncode == 1
    assert "line 2 is not UTF-8 text (byte 0xFF); it was not run" in out
    assert "step 2 frame 9/9: flip" in out
