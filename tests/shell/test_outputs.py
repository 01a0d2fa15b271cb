"""Outputs are checked before any work and never replace what is not a file (issue 18)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from origami_repl.shell import cli

SESSION = str(Path(__file__).resolve().parents[2] / "sessions" / "fig4_parallel.ori")


def _replay(*args):
    return CliRunner().invoke(cli.main, ["replay", SESSION, *args])


def test_an_existing_output_is_refused_before_the_session_is_folded(tmp_path, monkeypatch):
    out = tmp_path / "anim.gif"
    out.write_bytes(b"mine")

    def folded(*_args, **_kwargs):
        raise AssertionError("the session was folded before the output was checked")

    monkeypatch.setattr("origami_repl.shell.session_files.load_session", folded)
    result = _replay("--out", str(out))
    assert result.exit_code == 1
    assert result.output.strip() == f"origami-repl: {out} already exists; not overwriting it (--force overwrites)"
    assert out.read_bytes() == b"mine"


def test_force_replaces_files_only(tmp_path):
    pipe = tmp_path / "fake.gif"
    os.mkfifo(pipe)
    result = _replay("--out", str(pipe), "--force")
    assert result.exit_code == 1
    assert "is not a regular file (a device, a pipe or a socket); force replaces files only" in result.output
    assert pipe.exists() and not pipe.is_file()


def test_an_empty_output_name_is_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = _replay("--out", "")
    assert result.exit_code == 2 and "needs a file name" in result.output
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("fmt", ["text", "fold"])
def test_a_dash_writes_text_and_fold_to_standard_output(tmp_path, monkeypatch, fmt):
    monkeypatch.chdir(tmp_path)
    result = _replay("--out", "-", "--format", fmt)
    assert result.exit_code == 0, result.output
    assert os.listdir(tmp_path) == []  # no file named '-'
    if fmt == "fold":
        document = json.loads(result.stdout)
        assert document["file_spec"] and document["vertices_coords"]
    else:
        assert result.stdout.startswith("# frame 1\n") and "# frame 2\n" in result.stdout


def test_a_dash_is_refused_for_images(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = _replay("--out", "-")
    assert result.exit_code == 2 and "--format text or --format fold only" in result.output
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("angle", ["nan", "inf", "-inf"])
def test_a_view_that_is_no_number_is_refused_when_read(angle):
    result = _replay("--view", angle, "--format", "text", "--out", "-")
    assert result.exit_code == 2 and "Invalid value for '--view'" in result.output
    assert ("is not a number of degrees" if angle == "nan" else "is not in the range") in result.output


def test_a_long_legal_name_can_be_written(tmp_path):
    out = tmp_path / ("x" * 250 + ".txt")  # 254 bytes: legal, and its temporary name must fit too
    result = _replay("--out", str(out))
    assert result.exit_code == 0, result.output
    assert out.read_text().startswith("# frame 1\n")
    assert os.listdir(tmp_path) == [out.name]
