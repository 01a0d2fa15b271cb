"""`fit follow`: a camera that follows the model step by step, as an animator frames a shot.

Every frame must stay on the screen (section 5.2's 1..256 with fit_view's margin), the camera
must never jump (each key frame is drawn with one view from both sides), and a model that ends
small, the crane, must end filling the screen instead of a corner of it.
"""

from pathlib import Path

import numpy as np
import pytest

from origami_repl.display.projection import project
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.session_files import load_session
from origami_repl.timeline import FrameRef, frame_refs, positions_at, view_at, view_of

SESSIONS = Path(__file__).resolve().parent.parent / "sessions"
MARGIN = 8  # fit_view's default


def crane(fit):
    return load_session(SESSIONS / "crane.ori", fit=fit)


def screen_box(doc, ref, view=None):
    _mesh, pos, _layer = positions_at(doc, ref)
    X, Y, _ = project(pos, view or view_at(doc, ref))
    return X.min(), X.max(), Y.min(), Y.max()


@pytest.fixture(scope="module")
def followed():
    return crane("follow")


def test_every_frame_stays_on_the_screen(followed):
    for ref in frame_refs(followed):
        x0, x1, y0, y1 = screen_box(followed, ref)
        assert x0 >= 1 + MARGIN - 1e-9 and y0 >= 1 + MARGIN - 1e-9, ref
        assert x1 <= 256 - MARGIN + 1e-9 and y1 <= 256 - MARGIN + 1e-9, ref


def test_the_camera_never_jumps_at_a_key(followed):
    # The end of step i and the start of step i + 1 are the same picture: one view for both.
    for i in range(len(followed.steps) - 1):
        end = view_at(followed, FrameRef(i, followed.steps[i].frames))
        start = view_at(followed, FrameRef(i + 1, 1))
        assert (end.scale, end.centre) == (start.scale, start.centre)
    # Eased: in the step whose framing changes most, the first and last moves are the smallest
    # (smoothstep starts and stops at rest; a linear glide would move evenly).
    def change(i):
        return abs(view_at(followed, FrameRef(i, followed.steps[i].frames)).scale
                   - view_at(followed, FrameRef(i, 1)).scale)

    step = max(range(len(followed.steps)), key=change)
    assert change(step) > 0.5  # the zoom the crane's camera makes somewhere
    n = followed.steps[step].frames
    scales = [view_at(followed, FrameRef(step, j)).scale for j in range(1, n + 1)]
    moves = np.abs(np.diff(scales))
    assert moves[0] < 0.25 * moves.max() and moves[-1] < 0.25 * moves.max()


def test_the_finished_crane_fills_the_screen_instead_of_a_corner():
    on = crane(True)
    last = FrameRef(len(on.steps) - 1, on.steps[-1].frames)
    x0, x1, y0, y1 = screen_box(on, last)
    whole = max(x1 - x0, y1 - y0)
    x0, x1, y0, y1 = screen_box(crane("follow"), last)
    followed = max(x1 - x0, y1 - y0)
    assert followed > 1.4 * whole
    assert followed >= 0.8 * (256 - 1 - 2 * MARGIN)


def test_a_typed_fit_follow_and_the_command_line_override_draw_the_same():
    # bird_base.ori has no fit line of its own: the override alone makes it follow.
    session = SESSIONS / "bird_base.ori"
    typed = Interpreter(base_dir=SESSIONS).load_text("fit follow\n" + session.read_text(), "bird_base.ori")
    overridden = load_session(session, fit="follow")
    plain = load_session(session)
    last = FrameRef(len(typed.steps) - 1, typed.steps[-1].frames)
    for ref in (FrameRef(0, 1), FrameRef(5, 5), last):
        a, b = view_at(typed, ref), view_at(overridden, ref)
        assert (a.scale, a.centre) == (b.scale, b.centre)
    assert view_at(overridden, last).scale > 1.2 * view_at(plain, last).scale


def test_without_steps_follow_draws_the_sheet_with_the_documents_view():
    it = Interpreter()
    it.run_line("fit follow")
    doc = it.document
    assert view_at(doc, FrameRef(-1, 1)) is view_of(doc)
