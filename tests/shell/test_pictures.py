"""Pictures in the terminal: captions, sizes, and `play` redrawing in place until Ctrl-C."""

import io

from origami_repl.display.preview import RAMP
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell import pictures
from origami_repl.timeline import FrameRef


def folded():
    i = Interpreter()
    i.run_line("diag A C")
    i.run_line("flip")
    return i.document


def test_caption():
    doc = folded()
    assert pictures.caption(doc, FrameRef(1, 5)) == "step 2 frame 5/9: flip"
    assert pictures.caption(Interpreter().document, FrameRef(-1, 1)) == "the flat sheet (no steps yet)"


def test_picture_leaves_room_for_caption_prompt_and_toolbar():
    doc = folded()
    text = pictures.draw(doc, FrameRef(0, 9), (80, 30), "plain")
    lines = text.splitlines()
    assert len(lines) == 30 - pictures.RESERVED_ROWS + 1  # picture rows, then the caption
    assert lines[-1] == "step 1 frame 9/9: diag A C"
    assert any(c in RAMP for c in text)
    assert pictures.fits((80, pictures.RESERVED_ROWS + 1)) and not pictures.fits((80, pictures.RESERVED_ROWS))


class FakeClock:
    def __init__(self):
        self.now = 0.0
        self.slept = []

    def __call__(self):
        return self.now

    def sleep(self, s):
        self.slept.append(s)
        self.now += s


def test_play_draws_every_frame_over_the_last_at_12_fps():
    doc = folded()
    out, clock = io.StringIO(), FakeClock()
    ended = pictures.play(doc, 0, out, (60, 20), "plain", clock=clock, sleep=clock.sleep)
    assert ended == f"played {doc.frame_count} frames"
    text = out.getvalue()
    height = 20 - pictures.RESERVED_ROWS + 1
    assert text.count(f"\x1b[{height}A\r") == doc.frame_count - 1  # each frame after the first goes up
    assert "step 1 frame 1/9" in text and "step 2 frame 9/9: flip" in text
    assert abs(clock.now - doc.frame_count / pictures.FPS) < 1e-9
    assert text.startswith(pictures.HIDE_CURSOR) and text.endswith(pictures.SHOW_CURSOR)


def test_play_one_step():
    out, clock = io.StringIO(), FakeClock()
    assert pictures.play(folded(), 2, out, (60, 20), "plain", clock=clock, sleep=clock.sleep) == "played 9 frames"
    assert "step 1" not in out.getvalue()


class InterruptAfter(io.StringIO):
    """A terminal where Ctrl-C arrives while the n-th frame is being waited for."""

    def __init__(self, frames):
        super().__init__()
        self.frames = frames
        self.pressed = False

    def flush(self):
        if not self.pressed and self.getvalue().count("frame ") >= self.frames:
            self.pressed = True
            raise KeyboardInterrupt


def test_ctrl_c_stops_play_cleanly():
    out, clock = InterruptAfter(3), FakeClock()
    ended = pictures.play(folded(), 1, out, (60, 20), "truecolor", clock=clock, sleep=clock.sleep)
    assert ended == "stopped at step 1 frame 3/9: diag A C"
    assert out.getvalue().endswith(pictures.RESET + pictures.SHOW_CURSOR)  # colours and cursor back
