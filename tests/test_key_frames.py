"""A key frame is one picture: the end of a step and the start of the next (`show 1.9` and
`show 2.1`) must draw the same, though the next step's mesh is cut along its crease and its
faces numbered anew. A crease line that chose its side by face numbers or rounding moved by a
pixel there (and flickered through the next step's frames)."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl.display.export import to_image
from origami_repl.shell.session_files import load_session
from origami_repl.timeline import FrameRef, render_ref

SESSIONS = Path(__file__).resolve().parent.parent / "sessions"


# Sessions whose stacks have no layer ties at a key (elsewhere two overlapping layers at the same
# height can still let a different one show from the next step's side, a layer-order matter).
@pytest.mark.parametrize("name", ["dart", "kite_base", "fig4_parallel", "fig5_diagonal", "inside_reverse",
                                  "outside_reverse", "waterbomb_base_squash"])
def test_each_key_draws_the_same_from_both_of_its_steps(name):
    doc = load_session(SESSIONS / f"{name}.ori", frames=3)
    for i in range(len(doc.steps) - 1):
        end = np.asarray(to_image(render_ref(doc, FrameRef(i, doc.steps[i].frames))))
        start = np.asarray(to_image(render_ref(doc, FrameRef(i + 1, 1))))
        assert np.array_equal(end, start), f"step {i + 1}'s end and step {i + 2}'s start differ"
