"""`export ... hold MS` and `replay --hold MS`: each key frame (the flat sheet and every step's
end, the states a book draws) stays on screen MS longer, so a viewer sees each fold's result
before the next fold starts."""

import pytest
from click.testing import CliRunner
from PIL import Image, ImageSequence

from origami_repl.errors import OrigamiError
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.cli import main

TWO_STEPS = ("frames 5", "point E mid A B", "point F mid D C", "parallel EF", "diag A D")


def durations(path):
    with Image.open(path) as image:
        return [frame.info.get("duration") for frame in ImageSequence.Iterator(image)]


def folded(tmp_path):
    it = Interpreter(base_dir=tmp_path)
    for line in TWO_STEPS:
        it.run_line(line)
    return it


@pytest.mark.parametrize("suffix", ["gif", "apng"])
def test_key_frames_are_held(tmp_path, suffix):
    it = folded(tmp_path)
    it.run_line(f"export fold.{suffix} delay 40 hold 600")
    # 1 + 4 + 4 frames; the keys are the first, the fifth (the end of the first step) and the last.
    assert durations(tmp_path / f"fold.{suffix}") == [640, 40, 40, 40, 640, 40, 40, 40, 640]


def test_without_hold_every_frame_has_the_delay(tmp_path):
    it = folded(tmp_path)
    it.run_line("export fold.apng delay 40")
    assert durations(tmp_path / "fold.apng") == [40] * 9


def test_hold_on_a_png_sequence_is_refused_and_writes_nothing(tmp_path):
    it = folded(tmp_path)
    with pytest.raises(OrigamiError, match="hold is for animations"):
        it.run_line("export frames png hold 500")
    assert list(tmp_path.iterdir()) == []


def test_replay_hold(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    session = tmp_path / "two.ori"
    session.write_text("\n".join(TWO_STEPS) + "\n")
    r = CliRunner().invoke(main, ["replay", str(session), "--delay", "50", "--hold", "450"],
                           catch_exceptions=False)
    assert r.exit_code == 0, r.output
    assert durations(tmp_path / "two.gif") == [500, 50, 50, 50, 500, 50, 50, 50, 500]
    r = CliRunner().invoke(main, ["replay", str(session), "--hold", "-1"], catch_exceptions=False)
    assert r.exit_code == 2
