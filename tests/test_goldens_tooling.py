"""The golden-file machinery (tests/goldens.py) itself: a mismatch fails and leaves the expected,
the actual and a difference image where the message says; a missing golden fails and names the
regeneration command."""

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import goldens
from goldens import COMMAND, GOLDENS, Golden, check_image, check_text, regenerate

@pytest.fixture
def fake(tmp_path, monkeypatch):
    """A golden image 'fake' (6 x 4, one colour) stored in tmp_path, made by a function that can
    be told what to make."""
    picture = {"now": np.full((4, 6, 3), 90, dtype=np.uint8)}
    path = tmp_path / "golden" / "fake.png"
    monkeypatch.setitem(GOLDENS, "fake", Golden("fake", path, lambda _tmp: picture["now"].copy()))
    return path, picture


def test_a_mismatch_fails_and_writes_expected_actual_and_diff(fake, tmp_path):
    path, picture = fake
    assert regenerate(["fake"], out=lambda *_: None) == 0 and path.exists()
    actual = picture["now"].copy()
    actual[2, 3] = (255, 255, 255)
    actual[0, 5] = (90, 90, 91)
    with pytest.raises(pytest.fail.Exception) as failed:
        check_image("fake", actual, tmp_path / "out")
    message = str(failed.value)
    assert "2 pixels differ, the first at row, column (0, 5)" in message
    assert f"{COMMAND} --only fake" in message
    for kind in ("expected", "actual", "diff"):
        written = tmp_path / "out" / f"fake-{kind}.png"
        assert str(written) in message and written.exists()
    diff = np.asarray(Image.open(tmp_path / "out" / "fake-diff.png").convert("RGB"))
    magenta = (diff == goldens.DIFF_COLOUR).all(axis=2)
    assert sorted(map(tuple, np.argwhere(magenta))) == [(0, 5), (2, 3)]
    assert np.array_equal(np.asarray(Image.open(tmp_path / "out" / "fake-actual.png").convert("RGB")), actual)
    check_image("fake", picture["now"], tmp_path / "same")  # equal: passes, writes nothing
    assert not (tmp_path / "same").exists()


def test_a_picture_of_another_size_fails_with_both_sizes(fake, tmp_path):
    path, picture = fake
    regenerate(["fake"], out=lambda *_: None)
    with pytest.raises(pytest.fail.Exception, match="6 x 5, the golden one 6 x 4"):
        check_image("fake", np.full((5, 6, 3), 90, dtype=np.uint8), tmp_path / "out")


def test_a_missing_golden_fails_and_names_the_command(fake, tmp_path):
    with pytest.raises(pytest.fail.Exception, match=r"python -m tests\.regen_goldens --only fake"):
        check_image("fake", np.zeros((4, 6, 3), dtype=np.uint8), tmp_path / "out")
    assert not fake[0].exists()  # comparing never writes the golden file


def test_text_goldens_fail_with_a_diff(tmp_path, monkeypatch):
    path = tmp_path / "fake.txt"
    path.write_text("a\nb\n", encoding="utf-8")
    monkeypatch.setitem(GOLDENS, "faketext", Golden("faketext", path, lambda _tmp: "a\nb\n"))
    check_text("faketext", "a\nb\n", tmp_path / "out")
    with pytest.raises(pytest.fail.Exception, match=r"(?s)-b\n\+c"):
        check_text("faketext", "a\nc\n", tmp_path / "out")
    assert (tmp_path / "out" / "faketext-actual.txt").read_text(encoding="utf-8") == "a\nc\n"
    assert path.read_text(encoding="utf-8") == "a\nb\n"


def test_regenerating_reports_what_changed(fake):
    path, picture = fake
    said = []
    regenerate(["fake"], out=said.append)
    regenerate(["fake"], out=said.append)
    picture["now"][1, 1] = 0
    regenerate(["fake"], out=said.append)
    assert [s.split(": ")[-1] for s in said if "fake" in s] == ["new", "unchanged", "changed, 1 pixel"]
    assert regenerate(["no such golden"], out=said.append) == 2
