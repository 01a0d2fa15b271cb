"""Autosave files: one per run, created at the first change, atomic, the newest 20 kept."""

import os
from datetime import datetime

from origami_repl.shell.autosave import KEEP, Autosave, autosaves, newest, prune

START = datetime(2026, 12, 14, 7, 15, 0)


def test_no_file_until_something_changes(tmp_path):
    a = Autosave(tmp_path, started=START)
    assert a.write(()) is None
    assert list(tmp_path.iterdir()) == []


def test_named_by_start_time_and_rewritten_whole(tmp_path):
    a = Autosave(tmp_path, started=START)
    path = a.write(["diag A C"])
    assert path == tmp_path / "20261214-071500.ori"
    assert path.read_text() == "diag A C\n"
    a.write(["diag A C", "flip"])
    assert path.read_text() == "diag A C\nflip\n"
    assert a.write(["diag A C", "flip"]) is None  # unchanged: not written again
    assert sorted(p.name for p in tmp_path.iterdir()) == ["20261214-071500.ori", "20261214-071500.ori.lock"]  # no temporary left


def test_two_runs_started_in_the_same_second_do_not_share_a_file(tmp_path):
    first = Autosave(tmp_path, started=START).write(["new"])
    second = Autosave(tmp_path, started=START).write(["new 100"])
    assert first != second
    assert first.read_text() == "new\n" and second.read_text() == "new 100\n"


def test_only_the_newest_are_kept(tmp_path):
    for k in range(KEEP + 5):
        p = tmp_path / f"202601{k:02d}-000000.ori"
        p.write_text("new\n")
        os.utime(p, ns=(10**18 + k, 10**18 + k))
    current = Autosave(tmp_path, started=datetime(2027, 1, 1)).write(["diag A C"])
    left = autosaves(tmp_path)
    assert len(left) == KEEP
    assert left[0] == current == newest(tmp_path)
    assert not (tmp_path / "20260100-000000.ori").exists()


def test_prune_never_removes_the_protected_file(tmp_path):
    files = []
    for k in range(3):
        p = tmp_path / f"{k}.ori"
        p.write_text("")
        os.utime(p, ns=(10**18 + k, 10**18 + k))
        files.append(p)
    prune(tmp_path, keep=1, protect=files[0])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["0.ori", "2.ori"]


def test_a_resumed_file_keeps_being_written(tmp_path):
    old = tmp_path / "20250101-000000.ori"
    old.write_text("diag A C\n")
    a = Autosave(tmp_path, path=old, lines=["diag A C"])
    assert a.write(["diag A C"]) is None
    a.write(["diag A C", "flip"])
    assert old.read_text() == "diag A C\nflip\n"
    assert list(tmp_path.iterdir()) == [old]
