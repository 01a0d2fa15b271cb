"""The Python API gives the same answers as the REPL and the session files."""

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import ArgumentError, OrigamiError


def test_script_with_a_loop_folds_like_typing():
    o = Origami().run("point E mid A B", "point F mid D C")
    for line in ("parallel EF", "diag B C"):
        o.run(line)
    assert o.steps == 2 and o.frame_count == 17
    # Fig. 4: A lands on B; mid-way it is straight above E at height |AE| (eq. 7, 8).
    assert np.allclose(o.point("A", step=1), [200, 0, 0], atol=1e-9)
    assert np.allclose(o.point("A", step=1, frame=5), [100, 0, 100], atol=1e-9)
    assert o.positions().shape[0] == 3
    assert o.check()["max_edge_rel_err"] <= 1e-9


def test_bad_line_raises_with_the_caret_and_changes_nothing():
    o = Origami().run("diag A C")
    before = o.positions().copy()
    with pytest.raises(OrigamiError) as info:
        o.run("diag A Q")
    assert str(info.value) == "diag A Q\n       ^\nunknown point 'Q'; known: A B C D"
    assert np.array_equal(before, o.positions()) and o.steps == 1


def test_image_and_export(tmp_path):
    o = Origami().run("diag A C")
    img = o.image(scale=2)
    assert img.size == (512, 512)
    (gif,) = o.export(tmp_path / "fold.gif")
    assert gif.exists()
    o.save(tmp_path / "fold.ori")
    again = Origami.from_session(tmp_path / "fold.ori")
    assert np.array_equal(again.positions(), o.positions())


def test_bad_scale_is_an_origami_error():
    with pytest.raises(OrigamiError, match="scale must be a whole number 1..16"):
        Origami().image(scale=17)


# ---- arguments of the wrong kind, and all or nothing (issue 18) -------------------------------
@pytest.mark.parametrize("call", [
    lambda o: o.run(None),
    lambda o: o.run(b"diag A C"),
    lambda o: o.point(None),
    lambda o: o.export(None),
    lambda o: o.save(None),
    lambda o: o.positions(step="1"),
    lambda o: Origami.from_session(None),
    lambda o: Origami(base_dir=123),
], ids=["run-None", "run-bytes", "point-None", "export-None", "save-None", "step-text", "from_session-None",
        "base_dir-int"])
def test_an_argument_of_the_wrong_kind_is_an_origami_error_in_words(call):
    with pytest.raises(ArgumentError, match=" must be | takes | is text "):
        call(Origami())


def test_overwrite_must_be_true_or_false(tmp_path):
    target = tmp_path / "s.ori"
    target.write_text("# mine\n")
    with pytest.raises(ArgumentError, match="overwrite must be True or False, not 'no'"):
        Origami().run("flip").save(target, overwrite="no")
    assert target.read_text() == "# mine\n"


def test_run_of_several_lines_applies_all_or_none():
    o = Origami().run("diag A C")
    before = o.positions()
    with pytest.raises(OrigamiError, match="unknown point 'Q'"):
        o.run("diag B D\nflip\ndiag A Q")
    assert o.steps == 1 and o.document.lines == ("diag A C",)
    assert (o.positions() == before).all()
    o.run("undo")  # the history is as it was too: one undo leaves the flat sheet
    assert o.steps == 0
