"""Golden images: the key frames of every shipped session, pixel for pixel (paper section 5).

Each session's key frames (the flat sheet and the end of every step) are stored side by side in
one PNG under tests/data/golden/. These tests only compare: regenerate on purpose with
`python -m tests.regen_goldens [--only NAME]` (tests/goldens.py, which also makes the strips
compared here), then look at the new images before committing them. On a mismatch the expected,
the actual and a difference image are written under the test's tmp_path; the failure says where.
"""

import numpy as np
import pytest

from goldens import GOLDEN_IMAGES, GOLDENS, ROOT, SESSIONS, check_image, crease_pattern, key_strip


@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_key_frames_match_the_golden_images(session, tmp_path):
    check_image(session.stem, key_strip(session), tmp_path / "golden-diff")


def test_every_shipped_session_and_every_golden_image_is_compared():
    """A session without a golden image, or a golden image no test compares, is a mistake."""
    assert len(SESSIONS) >= 10
    stored = {p.stem for p in GOLDEN_IMAGES.glob("*.png")}
    assert stored == {name for name, g in GOLDENS.items() if g.path.parent == GOLDEN_IMAGES}


def test_crease_pattern_of_the_preliminary_base_matches_its_golden_image(tmp_path):
    """Valley creases blue and dashed, mountain red dash-dot-dot, seen from the front (issue 8)."""
    made = crease_pattern(ROOT / "sessions" / "preliminary_base.ori", tmp_path)
    check_image("preliminary_base_creases", made, tmp_path / "golden-diff")
    # The pattern itself: blue (valley) on the diagonal AC, red (mountain) on the midlines.
    blue, red = np.array([0, 0, 146]), np.array([219, 0, 0])  # levels (0, 0, 4) and (6, 0, 0)
    assert (made == blue).all(axis=2).sum() > 100 and (made == red).all(axis=2).sum() > 100
    assert (made[127, :] == red).all(axis=1).sum() > 50  # the horizontal midline FH (Y = 129)
