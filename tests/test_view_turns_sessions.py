"""`rotate` and `turn` in sessions (issue 16, part 4): view settings for the whole animation,
saved and replayed, overridable on the command line, fitted by `fit`, shown in the toolbar, and
never a fold: the FOLD export does not change."""

import io
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from origami_repl import Origami
from origami_repl.display.projection import project
from origami_repl.exporting import export_to_stream
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.cli import main
from origami_repl.shell.session_files import load_session
from origami_repl.shell.status import Status
from origami_repl.timeline import frame_refs, iter_frames, positions_at, view_at, view_of

SESSIONS = Path(__file__).resolve().parent.parent / "sessions"
MARGIN = 8  # fit_view's default


def test_the_commands_set_the_view_and_say_so():
    i = Interpreter()
    out = i.run_line("rotate 45")
    assert out.text == "rotate: turned 45 degrees in the paper's plane, for the whole animation"
    assert out.changed and out.show is not None  # previewed, like `view`
    assert i.run_line("turn -30").text == ("turn: turned -30 degrees about the vertical axis, "
                                           "for the whole animation")
    s = i.document.settings
    assert (s.rotate, s.turn, s.view) == (45.0, -30.0, 0.0)
    view = view_of(i.document)
    assert (view.rotate_deg, view.turn_deg) == (45.0, -30.0)
    assert Status().left(i.document).startswith("0 steps · 1 frame · view 0° rotate 45° turn -30° ·")


@pytest.mark.parametrize("line", ["rotate 181", "rotate -200", "turn 1000", "rotate nan", "turn", "rotate x"])
def test_out_of_range_or_missing_angles_are_refused(line):
    from origami_repl.errors import OrigamiError

    i = Interpreter()
    before = i.document
    with pytest.raises(OrigamiError):
        i.run_line(line)
    assert i.document is before


def test_rotate_and_turn_are_saved_and_replayed(tmp_path):
    o = Origami().run("diag A C", "rotate 45", "turn 20", "view -30")
    path = o.save(tmp_path / "turned.ori")
    assert "rotate 45" in path.read_text() and "turn 20" in path.read_text()
    again = Origami.from_session(path)
    assert again.document.settings == o.document.settings
    assert again.render() == o.render()


def test_the_fold_export_is_unchanged_by_rotate_and_turn():
    def fold(extra):
        doc = Interpreter(base_dir=SESSIONS).load_text(
            (SESSIONS / "crane.ori").read_text() + extra, "crane.ori")
        out = io.StringIO()
        export_to_stream(doc, "fold", out)
        return out.getvalue()

    plain = fold("")
    assert fold("\nrotate 45\nturn 60\n") == plain
    # the view did change, the FOLD did not
    turned = Interpreter(base_dir=SESSIONS).load_text(
        (SESSIONS / "crane.ori").read_text() + "\nrotate 45\nturn 60\n", "crane.ori")
    assert view_of(turned).rotate_deg == 45.0


@pytest.mark.parametrize("fit", [True, "follow"])
def test_fit_keeps_every_frame_of_a_turned_crane_on_screen(fit):
    doc = load_session(SESSIONS / "crane.ori", fit=fit, rotate=45.0, turn=30.0, view=-35.0)
    assert (view_of(doc).rotate_deg, view_of(doc).turn_deg) == (45.0, 30.0)
    for ref in frame_refs(doc):
        _mesh, pos, _layer = positions_at(doc, ref)
        view = view_at(doc, ref)
        assert (view.rotate_deg, view.turn_deg, view.theta_deg) == (45.0, 30.0, -35.0)
        X, Y, _ = project(pos, view)
        assert X.min() >= 1 + MARGIN - 1e-9 and Y.min() >= 1 + MARGIN - 1e-9, ref
        assert X.max() <= 256 - MARGIN + 1e-9 and Y.max() <= 256 - MARGIN + 1e-9, ref
    # and the fit is tight: the frames together reach the margin on one axis
    if fit is True:
        low, high = np.full(2, np.inf), np.full(2, -np.inf)
        for ref in frame_refs(doc):
            _mesh, pos, _layer = positions_at(doc, ref)
            X, Y, _ = project(pos, view_at(doc, ref))
            low = np.minimum(low, [X.min(), Y.min()])
            high = np.maximum(high, [X.max(), Y.max()])
        assert max(high - low) == pytest.approx(256 - 1 - 2 * MARGIN)


def test_a_turned_crane_is_drawn_turned():
    plain = load_session(SESSIONS / "crane.ori", fit=True)
    turned = load_session(SESSIONS / "crane.ori", fit=True, rotate=90.0)
    a = list(iter_frames(plain))[-1].levels()
    b = list(iter_frames(turned))[-1].levels()
    assert not np.array_equal(a, b)
    # a quarter turn counter-clockwise about the (centred) pivot: the painted region's box
    # swaps its width and height
    def box(levels):
        painted = (levels != levels[0, 0]).any(axis=2)
        rows, cols = np.nonzero(painted)
        return rows.max() - rows.min(), cols.max() - cols.min()

    (h, w), (h2, w2) = box(a), box(b)
    assert abs(h - w2) <= 2 and abs(w - h2) <= 2


@pytest.fixture
def run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def invoke(*args):
        return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)

    return invoke


def test_replay_rotate_and_turn_draw_as_typed(run, tmp_path):
    session = SESSIONS / "fig5_diagonal.ori"
    typed = tmp_path / "typed.ori"
    typed.write_text(session.read_text() + "\nrotate 45\nturn 30\n")
    assert run("replay", typed, "--out", "typed.gif").exit_code == 0
    assert run("replay", session, "--out", "options.gif", "--rotate", 45, "--turn", 30).exit_code == 0
    assert run("replay", session, "--out", "plain.gif").exit_code == 0
    assert (tmp_path / "typed.gif").read_bytes() == (tmp_path / "options.gif").read_bytes()
    assert (tmp_path / "plain.gif").read_bytes() != (tmp_path / "options.gif").read_bytes()


@pytest.mark.parametrize("option", ["--rotate", "--turn"])
@pytest.mark.parametrize("value", ["nan", "inf", "181", "-1e9", "x"])
def test_replay_refuses_bad_angles(run, tmp_path, option, value):
    r = run("replay", SESSIONS / "fig5_diagonal.ori", "--out", "bad.gif", option, value)
    assert r.exit_code == 2
    assert not (tmp_path / "bad.gif").exists()
