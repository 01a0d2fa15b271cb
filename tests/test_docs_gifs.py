"""The README's pictures are what the README's commands make (issue 14).

The two animations at the top of the README (docs/*.gif) are written by the commands printed
under them. Each test reads its command out of the README itself (so the caption cannot drift
from the file), runs it through the command line into a temporary folder, and compares the
result with the shipped GIF frame by frame: every pixel and every frame's duration. Frames are
compared decoded, not as bytes, so a different GIF encoder cannot fail the test while a
different picture always does.

To remake a picture, run its command from the README in the project's root.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image, ImageSequence

from origami_repl.shell.cli import main

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")
# `origami-repl replay ... --out docs/NAME.gif ...` in backticks, as the caption prints it.
COMMANDS = re.findall(r"`(origami-repl replay [^`]*--out docs/[\w.-]+\.gif[^`]*)`", README)


def _frames(path: Path) -> tuple[list[np.ndarray], list[int]]:
    with Image.open(path) as image:
        frames, durations = [], []
        for frame in ImageSequence.Iterator(image):
            frames.append(np.asarray(frame.convert("RGB")))
            durations.append(frame.info.get("duration"))
        return frames, durations


def _out_of(words: list[str]) -> Path:
    return Path(words[words.index("--out") + 1])


def test_the_readme_prints_a_command_for_each_picture_it_shows():
    shown = set(re.findall(r"\]\((docs/[\w.-]+\.gif)\)", README))
    made = {str(_out_of(shlex.split(command))) for command in COMMANDS}
    assert shown and shown == made


@pytest.mark.parametrize("command", COMMANDS, ids=[_out_of(shlex.split(c)).stem for c in COMMANDS])
def test_the_readme_command_makes_the_shipped_gif(command, tmp_path, monkeypatch):
    words = shlex.split(command)
    shipped = ROOT / _out_of(words)
    made = tmp_path / shipped.name
    words[words.index("--out") + 1] = str(made)
    monkeypatch.chdir(ROOT)  # the commands name their sessions from the project's root
    result = CliRunner().invoke(main, words[1:], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    want, want_durations = _frames(shipped)
    got, got_durations = _frames(made)
    assert len(got) == len(want), f"{shipped.name}: {len(got)} frames made, {len(want)} shipped"
    assert got_durations == want_durations
    for index, (a, b) in enumerate(zip(got, want)):
        differ = int((a != b).any(axis=2).sum())
        assert differ == 0, f"{shipped.name}: frame {index} differs in {differ} pixels; remake it with: {command}"
