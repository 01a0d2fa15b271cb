"""Named folds' steps (keyed.py): a frame is the same however it is asked for, alone, with its
step, or again, as the README promises for sessions (load and replay give the frames typing
gives). The keyed solver batches each leg's frames and remembers the last ones asked."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter

ROOT = Path(__file__).resolve().parents[2]


def _keyed_steps(session: str):
    path = ROOT / "sessions" / session
    doc = Interpreter(base_dir=path.parent).load_file(path)
    steps = [s for s in doc.steps if "keys" in s.info]
    assert steps, f"{session} has no named fold"
    return steps


@pytest.mark.parametrize("session", ["inside_reverse.ori", "bird_base.ori"])
def test_each_frame_alone_is_the_frame_of_the_whole_step(session):
    for step in _keyed_steps(session):
        every = step.all_frames()
        for j in (1, 2, step.frames // 2, step.frames - 1, step.frames):
            np.testing.assert_array_equal(step.frame(j), every[j - 1])
        # Frames of different legs asked together, out of order.
        picks = np.array([step.frames - 2, 1, step.frames // 2])
        t = picks / (step.frames - 1)
        np.testing.assert_array_equal(step.poses(t), every[picks])


def test_frames_asked_again_are_unchanged_by_what_the_caller_did_with_them():
    (step,) = _keyed_steps("inside_reverse.ori")
    first = step.all_frames()
    kept = first.copy()
    first[:] = 0.0  # a caller scribbling on its array must not reach the next caller
    np.testing.assert_array_equal(step.all_frames(), kept)
    # The paper is unstretched in every frame (the step's own report at build time).
    assert step.info["isometry"].max_rel_err <= 1e-9


def test_a_legs_seed_on_its_grid_is_the_one_the_face_tree_gives(monkeypatch):
    # _Leg.seeded hands out the grid's own seeds for fractions on the grid (the kinematics are
    # not walked again); it must give what walking the tree at that fraction gives, with the
    # leg's still faces where they started, on and off the grid, asked alone or together.
    from origami_repl.paper import keyed

    made = []
    init = keyed._Leg.__init__

    def recording(self, *args, **kwargs):
        init(self, *args, **kwargs)
        made.append(self)

    monkeypatch.setattr(keyed._Leg, "__init__", recording)
    _keyed_steps("bird_base.ori")
    _keyed_steps("inside_reverse.ori")
    assert made and any(not leg.rigid for leg in made)
    for leg in made:
        t = np.concatenate([leg.grid_t[[0, 1, 17, 32, 48, 64]], [0.98, 0.3, 1.0 / 3.0]])
        want = leg.kin.positions_many(t)[0]
        if not leg.rigid:
            want[:, :, leg.fixed] = leg.start[:, leg.fixed]
        np.testing.assert_array_equal(leg.seeded(t), want)
        for i in (0, 3, 6):
            np.testing.assert_array_equal(leg.seeded(t[i : i + 1])[0], want[i])
