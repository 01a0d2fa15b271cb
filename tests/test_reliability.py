"""Reliability: no input crashes the interpreter or half-changes the model, every limit has a
message, interrupted and bad files leave nothing behind (run this module's property tests longer with
HYPOTHESIS_PROFILE=long)."""

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from origami_repl import document as docmod
from origami_repl import exporting
from origami_repl.display import export as images
from origami_repl.errors import CommandError, OrigamiError, ParseError
from origami_repl.language.interpreter import Interpreter

# This module's property tests only (no global profile: other modules' tests keep their own
# settings whichever tests run). 60 derandomized examples each; HYPOTHESIS_PROFILE=long: 3000 random.
LONG = os.environ.get("HYPOTHESIS_PROFILE") == "long"
RELIABILITY = settings(max_examples=3000 if LONG else 60, deadline=None, derandomize=not LONG,
                       suppress_health_check=[HealthCheck.too_slow])

ROOT = Path(__file__).resolve().parent.parent
SETUP = ("point E mid A B", "point F mid D C", "parallel EF")
VALID = [
    line.split("#")[0].strip()
    for path in sorted((ROOT / "sessions").glob("*.ori"))
    for line in path.read_text().splitlines()
    if line.split("#")[0].strip()
] + ["diag A C", "diag B D mountain 90 flap", "parallel EF move A unfold", "flip", "undo", "redo", "show 1.3",
     "frames 5", "view 30", "interp linear", "colors 712 777", "unfold 1", "check", "steps", "points", "help diag"]


def _fresh():
    it = Interpreter()
    for line in SETUP:
        it.run_line(line)
    return it


def _state(it):
    return (it.document, tuple(it.undo_stack), tuple(it.redo_stack))


def _run_and_judge(it, line):
    before = _state(it)
    try:
        it.run_line(line)
    except (ParseError, CommandError) as e:
        assert 1 <= e.column <= len(line) + 1 and str(e)
        after = _state(it)
        assert after[0] is before[0] and after[1:] == before[1:]
    except OrigamiError as e:  # e.g. a session file error from `load`
        assert str(e)
        assert _state(it)[0] is before[0]


text_lines = st.text(max_size=120)
weird_numbers = st.sampled_from(["nan", "NaN", "inf", "-inf", "1e308", "1e-320", "99999999999999999999", "-0", "1/0", "0/0", "1e999"])


@RELIABILITY
@given(st.lists(st.one_of(text_lines, st.sampled_from(VALID)), max_size=6))
def test_arbitrary_text_works_or_fails_cleanly(lines):
    it = _fresh()
    for line in lines:
        if line.split(" ")[0] in ("export", "save", "load", "quit", "play"):
            continue  # writes and terminal actions are tested on their own
        _run_and_judge(it, line)


@RELIABILITY
@given(st.sampled_from(VALID), st.data())
def test_near_miss_commands(line, data):
    tokens = line.split()
    i = data.draw(st.integers(0, len(tokens) - 1))
    how = data.draw(st.sampled_from(["change", "remove", "duplicate", "number"]))
    if how == "change":
        tokens[i] = data.draw(st.sampled_from(["Q", "A", "AA", "valley", "180", "-1", "1/3", "é", "x" * 300]))
    elif how == "remove":
        del tokens[i]
    elif how == "duplicate":
        tokens.insert(i, tokens[i])
    else:
        tokens[i] = data.draw(weird_numbers)
    mutated = " ".join(tokens)
    if mutated.split(" ")[0] in ("export", "save", "load", "quit", "play"):
        return
    _run_and_judge(_fresh(), mutated)


@RELIABILITY
@given(st.lists(st.sampled_from(["diag A C", "diag B D flap", "parallel EF mountain", "flip", "diag A B 90", "unfold 1"]), min_size=1, max_size=5))
def test_undo_and_redo_return_exactly_the_previous_and_next_states(lines):
    it = _fresh()
    history = [it.document]
    for line in lines:
        try:
            it.run_line(line)
        except OrigamiError:
            continue
        history.append(it.document)
        frames = np.concatenate([s.all_frames().reshape(-1) for s in it.document.steps])
        assert np.isfinite(frames).all()
    for expected in reversed(history[:-1]):
        it.run_line("undo")
        assert it.document is expected
    for expected in history[1:]:
        it.run_line("redo")
        assert it.document is expected


# ---- limits: each has a documented bound and a message ------------------------------------------


def test_limit_frames_per_step():
    with pytest.raises(ParseError, match="10000"):
        _fresh().run_line("frames 10001")


def test_limit_steps_per_session(monkeypatch):
    monkeypatch.setattr(docmod, "MAX_STEPS", 2)
    it = _fresh()
    it.run_line("flip")
    with pytest.raises(CommandError, match="a session holds at most 2 steps"):
        it.run_line("flip")
    assert len(it.document.steps) == 2


def test_limit_faces_per_model(monkeypatch):
    monkeypatch.setattr(docmod, "MAX_FACES", 3)
    it = _fresh()
    with pytest.raises(CommandError, match="a model holds at most 3"):
        it.run_line("diag B C")
    assert it.document.sheet.face_count == 2


def test_limit_export_size(tmp_path, monkeypatch):
    it = _fresh()
    with pytest.raises(ParseError, match="16"):
        it.run_line(f"export {tmp_path}/a.gif scale 17")
    monkeypatch.setattr(exporting, "MAX_EXPORT_FRAMES", 5)
    with pytest.raises(CommandError, match="an export holds at most 5"):
        it.run_line(f"export {tmp_path}/a.gif")
    assert list(tmp_path.iterdir()) == []


def test_limit_line_length_and_session_lines(tmp_path):
    with pytest.raises(ParseError) as info:
        _fresh().run_line("diag A C " + "#" * 1200)
    assert info.value.column == 1001
    big = tmp_path / "big.ori"
    big.write_text("flip\n" * 20001)
    it = _fresh()
    before = it.document
    with pytest.raises(CommandError, match=r"big.ori:20001:1: a session has at most 20000 lines"):
        it.run_line(f"load {big}")
    assert it.document is before


# ---- files ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "content, where",
    [
        (b"new 200\ndiag A C\npoint E mid A B\n\n# fine so far\nflip\ndiag A Q\n", ":7:8: unknown point 'Q'"),
        (b"new 200\ndiag A \xff C\n", ":2:8:"),
        (b"new 200\ndiag A C\nparall", ":3:1: unknown command 'parall'"),
    ],
)
def test_bad_session_file_is_refused_with_file_line_column_and_changes_nothing(tmp_path, content, where):
    bad = tmp_path / "bad.ori"
    bad.write_bytes(content)
    it = _fresh()
    before = _state(it)
    with pytest.raises(CommandError) as info:
        it.run_line(f"load {bad}")
    assert where in str(info.value)
    assert _state(it)[0] is before[0]


def test_session_file_is_data_and_paths_are_relative_to_it(tmp_path):
    (tmp_path / "inner.ori").write_text("diag A C\n")
    (tmp_path / "outer.ori").write_text("load inner.ori\nexport out.gif\nflip\n")
    it = Interpreter(base_dir=ROOT)
    it.run_line(f"load {tmp_path / 'outer.ori'}")
    assert len(it.document.steps) == 2
    assert not (tmp_path / "out.gif").exists()  # replaying a session writes nothing


def test_export_refuses_to_overwrite_unless_forced(tmp_path):
    it = _fresh()
    target = tmp_path / "a.gif"
    target.write_bytes(b"precious")
    with pytest.raises(CommandError, match="already exists; not overwriting it"):
        it.run_line(f"export {target}")
    assert target.read_bytes() == b"precious"
    it.run_line(f"export {target} force")
    assert target.read_bytes()[:6] == b"GIF89a"


def test_interrupted_export_leaves_no_half_file_and_says_what_was_written(tmp_path, monkeypatch):
    it = _fresh()
    real = images.write_png
    calls = {"n": 0}

    def flaky(store, path, *a, **k):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real(store, path, *a, **k)

    monkeypatch.setattr(images, "write_png", flaky)
    monkeypatch.setattr(images, "encoding_threads", lambda: 1)  # one writer: the 4th call is frame 4
    with pytest.raises(CommandError, match=r"export interrupted: 3 of 9 frames written"):
        it.run_line(f"export {tmp_path / 'frames'} png")
    files = sorted(p.name for p in (tmp_path / "frames").iterdir())
    assert files == ["frame_0001.png", "frame_0002.png", "frame_0003.png"]

    def broken(*a, **k):
        raise KeyboardInterrupt

    # Ctrl-C while the GIF's frames are being encoded (they stream into the temporary file).
    from origami_repl.display import animation_files

    monkeypatch.setattr(animation_files.GifStream, "add", broken)
    with pytest.raises(CommandError, match="export interrupted: nothing was written"):
        it.run_line(f"export {tmp_path / 'anim.gif'}")
    assert [p.name for p in tmp_path.iterdir() if p.is_file()] == []


def test_written_files_get_ordinary_permissions(tmp_path):
    it = _fresh()
    it.run_line(f"export {tmp_path / 'a.gif'}")
    it.run_line(f"save {tmp_path / 'a.ori'}")
    mask = os.umask(0)
    os.umask(mask)
    for name in ("a.gif", "a.ori"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~mask


def test_replay_keeps_every_line_and_is_linear_in_session_length():
    """The session text is a persistent list: N lines cost N appends, not N^2 copies."""
    from origami_repl.document import LineLog

    log = LineLog()
    shared = log.append("new")
    a, b = shared.append("diag A C"), shared.append("flip")
    assert a.prev is b.prev is shared  # appending shares the past instead of copying it
    doc = Interpreter().load_text("point E mid A B\n" + "view 10\n" * 5000, "long.ori")
    assert len(doc.lines) == 5001 and doc.lines[0] == "point E mid A B" and doc.settings.view == 10


def test_writes_onto_folders_and_files_of_the_wrong_kind_are_refused_with_a_message(tmp_path):
    it = _fresh()
    (tmp_path / "folder").mkdir()
    (tmp_path / "plain").write_text("keep")
    for line, words in (
        (f"save {tmp_path / 'folder'} force", "is a folder; name a file to write"),
        (f"export {tmp_path / 'folder'} gif force", "is a folder; name a file to write"),
        (f"export {tmp_path / 'plain'} png", "is a file; a PNG sequence needs a folder"),
        (f"export {tmp_path / 'plain'} png force", "is a file; a PNG sequence needs a folder"),
    ):
        with pytest.raises(CommandError, match=words):
            it.run_line(line)
    assert (tmp_path / "plain").read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder", "plain"]
    assert list((tmp_path / "folder").iterdir()) == []


def test_show_of_a_missing_frame_points_at_it():
    it = _fresh()
    with pytest.raises(CommandError) as info:
        it.run_line("show 9.1")
    assert info.value.column == 6 and "there is 1 step" in str(info.value)


def test_a_fitted_view_is_computed_once_per_document():
    from origami_repl.timeline import view_of

    it = _fresh()
    it.run_line("fit on")
    assert view_of(it.document) is view_of(it.document)
