"""Session input is bounded (issue 18): read from regular files only, up to the most a session
can hold, and a replay runs a bounded number of commands, those of the sessions it loads
included. Each refusal comes at once, in words, and changes nothing."""

from __future__ import annotations

import os
import threading

import pytest

from origami_repl.errors import ReadError, SessionFileError
from origami_repl.language import session_text
from origami_repl.language.interpreter import MAX_REPLAY_COMMANDS, Interpreter
from origami_repl.shell.session_files import refusal_text


def test_a_device_is_refused_without_reading_it():
    with pytest.raises(ReadError, match="/dev/zero is a device, not a file"):
        Interpreter().load_file("/dev/zero")


def test_a_pipe_is_refused_at_once_rather_than_waited_on(tmp_path):
    fifo = tmp_path / "pipe.ori"
    os.mkfifo(fifo)
    done = threading.Event()
    caught = []

    def load():
        try:
            Interpreter().load_file(fifo)
        except ReadError as e:
            caught.append(str(e))
        done.set()

    threading.Thread(target=load, daemon=True).start()
    # A reader that opened the pipe would wait for a writer forever; this one says what it is.
    assert done.wait(30), "loading a FIFO blocked"
    assert caught == [f"{fifo} is a pipe, not a file; name a session file"]


def test_a_folder_and_a_missing_file_say_which(tmp_path):
    with pytest.raises(ReadError, match="is a folder; name a session file"):
        Interpreter().load_file(tmp_path)
    with pytest.raises(ReadError, match="no such file"):
        Interpreter().load_file(tmp_path / "missing.ori")


def test_a_file_too_big_to_be_a_session_is_refused_after_reading_no_more_than_that(tmp_path, monkeypatch):
    monkeypatch.setattr(session_text, "MAX_SESSION_BYTES", 64)
    big = tmp_path / "big.ori"
    big.write_text("flip\n" * 13)  # 65 bytes
    with pytest.raises(ReadError, match="larger than a session can be"):
        Interpreter().load_file(big)
    big.write_text("flip\n" * 12)
    assert len(Interpreter().load_file(big).steps) == 12


def test_the_byte_cap_admits_the_largest_session():
    longest_line = 4 * session_text.MAX_LINE_LENGTH + 2  # four UTF-8 bytes a character, CR LF
    assert session_text.MAX_SESSION_BYTES >= session_text.MAX_SESSION_LINES * longest_line


def test_a_file_that_is_no_session_is_not_quoted(tmp_path):
    passwd = tmp_path / "passwd"
    passwd.write_text("root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/usr/sbin:/usr/sbin/nologin\n")
    with pytest.raises(SessionFileError) as refused:
        Interpreter().load_file(passwd)
    text = refusal_text(refused.value)
    assert text == f"{passwd}:1:1: this is not a session file: its first line is no command of the language"
    assert "root" not in text.replace(str(passwd), "")


def test_a_session_with_a_typo_is_still_shown_with_its_line(tmp_path):
    typo = tmp_path / "typo.ori"
    typo.write_text("daig A C\n")
    with pytest.raises(SessionFileError) as refused:
        Interpreter().load_file(typo)
    assert refusal_text(refused.value).splitlines() == [
        f"{typo}:1:1: unknown command 'daig'; did you mean 'diag'?", "daig A C", "^^^^"]


def test_loads_fanning_out_stop_at_the_command_budget(tmp_path):
    # Eight files each loading the next ten times: 10^7 replays of the last, without a budget.
    (tmp_path / "s8.ori").write_text("flip\n")
    for k in range(7, 0, -1):
        (tmp_path / f"s{k}.ori").write_text(f"load s{k + 1}.ori\n" * 10)
    with pytest.raises(SessionFileError, match=f"a replay runs at most {MAX_REPLAY_COMMANDS:,} commands"):
        Interpreter(base_dir=tmp_path).load_file(tmp_path / "s1.ori")


def test_a_session_within_the_budget_replays(tmp_path):
    (tmp_path / "two.ori").write_text("flip\nflip\n")
    (tmp_path / "outer.ori").write_text("load two.ori\nflip\n")
    doc = Interpreter(base_dir=tmp_path).load_file(tmp_path / "outer.ori")
    assert len(doc.steps) == 3
