"""SIGTERM and SIGHUP end an export as Ctrl-C does (issue 18): the temporary file is removed,
nothing sits under the final name, and the command says so (exit 130)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest


def _export_then(signum, tmp_path, out_name: str, *extra: str, first_file: str | None = None):
    session = tmp_path / "long.ori"
    session.write_text("frames 10000\ndiag A C\n")  # long enough to be mid-export when signalled
    out = tmp_path / out_name
    env = {**os.environ, "ORIGAMI_REPL_STATE": str(tmp_path / "state")}
    proc = subprocess.Popen([sys.executable, "-m", "origami_repl", "replay", str(session), "--out", str(out), *extra],
                            stderr=subprocess.PIPE, stdout=subprocess.PIPE, env=env, cwd=tmp_path)
    seen = b""
    while b"writing" not in seen:  # the progress bar's label: encoding has begun
        chunk = proc.stderr.read1(4096)
        assert chunk, f"replay ended before exporting: {seen!r}"
        seen += chunk
    if first_file is not None:  # and the first file is complete
        while not (out / first_file).exists():
            assert proc.poll() is None, "replay ended before its first file"
            time.sleep(0.01)
    proc.send_signal(signum)
    _, rest = proc.communicate(timeout=600)
    return proc.returncode, (seen + rest).decode(), out


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
def test_a_signal_ends_a_gif_export_with_nothing_left(signum, tmp_path):
    code, said, out = _export_then(signum, tmp_path, "anim.gif")
    assert code == 130
    assert f"origami-repl: interrupted: nothing was written to {out}" in said
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".part")] == []


def test_a_signal_ends_a_png_sequence_saying_what_was_written(tmp_path):
    code, said, out = _export_then(signal.SIGTERM, tmp_path, "frames", "--format", "png", first_file="frame_00001.png")
    assert code == 130
    assert "export interrupted:" in said and "of 10000 frames written to" in said
    written = sorted(p.name for p in out.iterdir())
    assert all(name.endswith(".png") for name in written)  # whole frames only, no .part
