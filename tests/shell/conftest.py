"""Shared helpers for the shell tests: a state folder per test, the REPL driven through a pipe."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"

ENTER, CTRL_C, CTRL_D = "\r", "\x03", "\x04"


@pytest.fixture
def state(tmp_path) -> Path:
    return tmp_path / "state"


@pytest.fixture
def environ(state) -> dict:
    # NO_COLOR: previews in plain characters and errors without escapes, easy to assert on.
    return {"ORIGAMI_REPL_STATE": str(state), "NO_COLOR": "1", "TERM": "xterm-256color"}


def drive(keys: str, environ: dict, *, resume: bool = False, interpreter=None,
          warm_up: bool | None = None) -> tuple[int, str]:
    """Run the REPL on `keys` (typed input; ends with Ctrl-D unless it leaves by itself) with no
    terminal: a pipe for input, DummyOutput for the prompt, a StringIO for what is printed."""
    from prompt_toolkit.application import create_app_session
    from prompt_toolkit.input import create_pipe_input
    from prompt_toolkit.output import DummyOutput

    from origami_repl.shell.repl import run_repl

    out = io.StringIO()
    with create_pipe_input() as inp:
        inp.send_text(keys + CTRL_D)
        output = DummyOutput()
        with create_app_session(input=inp, output=output):
            rc = run_repl(resume=resume, input=inp, output=output, stdout=out, environ=environ,
                          fps=1000, interpreter=interpreter, warm_up=warm_up)
    return rc, out.getvalue()


def typed(*lines: str) -> str:
    return "".join(line + ENTER for line in lines)
