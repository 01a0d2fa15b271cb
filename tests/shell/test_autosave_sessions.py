"""One autosave per interactive REPL, held while it runs (issue 18): two REPLs never write one
file, `--resume` continues the session a crash interrupted, scripted runs displace nothing, and
pruning never deletes a session that did not end on purpose."""

from __future__ import annotations

import io
import os
import re
import sys

from click.testing import CliRunner

from origami_repl.shell.autosave import Autosave, autosaves, lock_path, prune, state_of
from origami_repl.shell.cli import main
from origami_repl.shell.repl import run_repl

from conftest import drive, typed


def _session(folder, name: str, lines: str, *, ended: bool, age: int):
    """An autosave as a finished run leaves it: `ended` on purpose, or cut off by a crash."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.ori"
    path.write_text(lines)
    lock_path(path).write_text("ended\n" if ended else "running 99999\n")
    stamp = 1_700_000_000 + age
    os.utime(path, (stamp, stamp))
    return path


def test_resume_continues_the_session_a_crash_interrupted(environ, state):
    sessions = state / "sessions"
    _session(sessions, "20261201-090000", "diag A C\n", ended=False, age=0)  # crashed, older
    _session(sessions, "20261201-100000", "flip\n", ended=True, age=100)  # quit, newer
    _, out = drive("", environ, resume=True)
    assert "resumed 20261201-090000.ori: 1 line, 1 step" in out


def test_a_session_open_in_another_repl_is_not_resumed(environ, state):
    sessions = state / "sessions"
    path = _session(sessions, "20261201-090000", "diag A C\n", ended=False, age=0)
    other = Autosave(sessions, path=path)
    other.claim()  # another REPL is writing it
    try:
        _, out = drive(typed("flip"), environ, resume=True)
        assert "20261201-090000.ori is open in another origami-repl; starting with a fresh sheet" in out
        assert path.read_text() == "diag A C\n"  # not written by this run
        assert len(autosaves(sessions)) == 2  # this run has a file of its own
    finally:
        other.close(ended=False)


def test_leaving_on_purpose_is_remembered_and_a_crash_is_not(environ, state):
    drive(typed("diag A C", "quit"), environ)
    (path,) = autosaves(state / "sessions")
    assert state_of(path).ended and not state_of(path).running
    crashed = Autosave(state / "sessions")
    crashed.write(["flip"])  # a run that dies here never closes its autosave
    assert state_of(crashed.path).running
    crashed._lock.close()  # the process is gone: its lock goes with it
    assert not state_of(crashed.path).ended and not state_of(crashed.path).running


def test_a_piped_run_autosaves_nothing(environ, state, monkeypatch):
    drive(typed("diag A C"), environ)  # the person's session
    mine = autosaves(state / "sessions")
    monkeypatch.setattr(sys, "stdin", io.StringIO("flip\nflip\n"))
    assert run_repl(environ=environ, stdout=io.StringIO()) == 0
    assert autosaves(state / "sessions") == mine
    _, out = drive("", environ, resume=True)
    assert f"resumed {mine[0].name}" in out


def test_pruning_keeps_every_session_a_crash_interrupted(tmp_path):
    names = [f"202612{k + 1:02d}-090000.ori" for k in range(30)]  # oldest first
    for k, name in enumerate(names):
        _session(tmp_path, name[:-4], "flip\n", ended=k % 3 != 0, age=k)
    prune(tmp_path, keep=5)
    newest_five = set(names[-5:])
    interrupted = {name for k, name in enumerate(names) if k % 3 == 0}
    assert {p.name for p in autosaves(tmp_path)} == newest_five | interrupted
    assert not any(lock_path(tmp_path / n).exists() for n in set(names) - newest_five - interrupted)


def test_the_autosaves_are_listed_and_one_is_resumed_by_name(environ, state, monkeypatch):
    sessions = state / "sessions"
    _session(sessions, "20261201-090000", "diag A C\n", ended=True, age=0)
    _session(sessions, "20261201-100000", "flip\n", ended=False, age=100)
    monkeypatch.setenv("ORIGAMI_REPL_STATE", str(state))
    listed = CliRunner().invoke(main, ["--autosaves"]).output.splitlines()
    assert listed[0].startswith("autosaved sessions, newest first")
    assert listed[1].split()[0] == "20261201-100000" and listed[1].endswith("interrupted")
    assert listed[2].split()[0] == "20261201-090000" and listed[2].endswith("ended")
    _, out = drive("", environ, resume="20261201-090000")
    assert "resumed 20261201-090000.ori: 1 line, 1 step" in out


def test_a_state_folder_that_cannot_be_made_still_gives_a_prompt(environ, tmp_path):
    """ORIGAMI_REPL_STATE naming a file (or a read-only home): the REPL runs without history or
    autosave, says so once in words, and folds as ever (issue 18)."""
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    rc, out = drive(typed("diag A C", "steps"), {**environ, "ORIGAMI_REPL_STATE": str(blocker)})
    assert rc == 0
    assert "cannot keep history or autosaves" in out and "this session is not autosaved" in out
    assert "Traceback" not in out
    assert re.search(r"^\s+1\s+9\s+1-9\s+diag A C$", out, re.M)  # the fold was made: step 1, 9 frames
    assert blocker.read_text() == "not a folder"


def test_ctrl_c_before_a_fold_is_shown_cancels_the_fold(tmp_path, monkeypatch):
    """The first fold of a new REPL waits for the drawing kernels; Ctrl-C then cancels the line
    whole (issue 18), as Ctrl-C during the fold itself does, and the autosave says so too."""
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.shell.runner import Shell

    out = io.StringIO()
    it = Interpreter()
    autosave = Autosave(tmp_path)
    shell = Shell(it, out, autosave=autosave, log=tmp_path / "log", size=lambda: (80, 24), mode="plain")
    shell.handle("diag A C")

    def waiting(outcome):
        raise KeyboardInterrupt

    monkeypatch.setattr(shell, "show", waiting)
    shell.handle("diag B D")
    assert it.document.lines == ("diag A C",) and len(it.undo_stack) == 1
    assert out.getvalue().rstrip().endswith("interrupted; nothing changed")
    assert autosave.path.read_text() == "diag A C\n"
    shell.handle("steps")  # a command that changes nothing keeps standing when its output is cut
    assert it.document.lines == ("diag A C",)
