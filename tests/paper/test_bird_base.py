"""The bird base (sessions/bird_base.ori): the pre-creased preliminary base, a petal fold on the
front flap, turn over, a petal fold on the new front flap. The end against values worked out by
hand, the layer order at two points, and the paper unstretched and moving continuously in every
frame of every step."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.paper.layers import ties
from stacks import assert_unstretched_and_continuous, stack_at

SESSION = Path(__file__).resolve().parents[2] / "sessions" / "bird_base.ori"
R2 = np.sqrt(2.0)
R = 100.0  # half the square's side: the preliminary base's side


@pytest.fixture(scope="module")
def bird():
    return Origami.from_session(SESSION)




def _inside(uv, *tri):
    """uv strictly inside the triangle tri (either turn)."""
    s = [np.sign((b[0] - a[0]) * (uv[1] - a[1]) - (b[1] - a[1]) * (uv[0] - a[0])) for a, b in zip(tri, tri[1:] + tri[:1])]
    return s[0] != 0 and s.count(s[0]) == 3


def test_the_bird_base_ends_where_a_book_puts_it(bird):
    # By hand. After the first petal (tests/paper/test_traditional.py) the model spans x from
    # 200 - R sqrt2 to 200, so the turn over mirrors x -> 400 - R sqrt2 - x. The back flap is
    # then the mirror image of the front one before its petal fold, so the second petal puts D
    # where the mirrored first put B, and G, H where E, F went.
    m = (200 - R / R2, R / R2)  # the side corners' meeting point on the middle line
    where = {
        "BD": (200, R * R2),  # the petal tips, together
        "AC": (200 - R * R2, 0),  # the legs' tips (the loose corners), where the collapse put them
        "O": (300 - R * R2, R),  # the closed point, between the petals' crease and their tips
        "EFGH": m,
        "PR": (300 - R * R2, R * (R2 - 1)),  # one end of each petal's crease, one under the other
        "QS": (R, R),  # the other end
    }
    for names, xy in where.items():
        for n in names:
            assert np.allclose(bird.point(n), [*xy, 0], atol=1e-9), n
    o, b, a = (bird.point(n)[:2] for n in "OBA")
    # The petals point one way from the closed point, the legs the other, along one line; the
    # whole base is as long as the square's side, the legs R sqrt2 from O, the petals R (2 - sqrt2).
    assert np.allclose((b - o) / np.linalg.norm(b - o), -(a - o) / np.linalg.norm(a - o), atol=1e-12)
    assert np.isclose(np.linalg.norm(a - o), R * R2) and np.isclose(np.linalg.norm(b - o), R * (2 - R2))
    assert np.isclose(np.linalg.norm(b - a), 2 * R)
    # The side corners meet on that middle line; the crease ends lie either side of it, mirrored.
    axis = (b - a) / np.linalg.norm(b - a)
    side = lambda n: float(axis[0] * (bird.point(n)[1] - a[1]) - axis[1] * (bird.point(n)[0] - a[0]))
    assert abs(side("E")) < 1e-9 and abs(side("H")) < 1e-9
    assert np.isclose(side("P"), -side("Q")) and np.isclose(abs(side("P")), R * (R2 - 1))
    assert ties(bird.document.sheet) == []


def test_the_bird_bases_layers(bird):
    end = bird.document.sheet
    o, b, a = (bird.point(n)[:2] for n in "OBA")
    axis = (b - o) / np.linalg.norm(b - o)
    across = np.array([axis[1], -axis[0]])  # toward P and R
    A, B, C, D = (0, 0), (200, 0), (200, 200), (0, 200)
    E, H, O = (100, 0), (0, 100), (100, 100)
    k = R * (R2 - 1)
    P, Q, Rr, S = (100, k), (200 - k, 100), (k, 100), (100, 200 - k)
    # Halfway from O to the petal tips, P's side: on top the second flap's side triangle RHD
    # (turned in, its raw edge HD on the middle line), its petal RDS turned up, then, from the
    # back, the first petal PBQ and the first side triangle EBP, the model's back.
    top = stack_at(end, o + 0.5 * (b - o) + 5 * across)
    assert len(top) == 4
    assert _inside(top[0], Rr, H, D) and _inside(top[1], Rr, D, S)
    assert _inside(top[2], P, B, Q) and _inside(top[3], E, B, P)
    # Toward the legs, P's side: the second side layer's part ARH that came forward, the rest of
    # that layer AOR, then the first side layer's rest APO and its part AEP that came forward.
    low = stack_at(end, o + 0.4 * (a - o) + 8 * across)
    assert len(low) == 4
    assert _inside(low[0], A, Rr, H) and _inside(low[1], A, O, Rr)
    assert _inside(low[2], A, P, O) and _inside(low[3], A, E, P)


def test_every_frame_is_unstretched_and_continuous(bird):
    assert bird.check()["max_edge_rel_err"] <= 1e-9
    steps = bird.document.steps
    assert [s.kind for s in steps[-3:]] == ["petal", "flip", "petal"]
    for s in steps:
        assert_unstretched_and_continuous(s)  # no jumps: the largest move halves as frames double
    for s in (steps[-3], steps[-1]):
        assert s.info["residual"] <= 1e-10 and s.info["keys"] == 6


def test_the_second_petal_mirrors_the_first(bird):
    # Seen after the turn over, the back flap's petal fold is the front one's mirror image in
    # the turn's axis, frame for frame, both lifting toward the viewer: each point of the
    # second petal moves as its mirror point did in the first.
    first, second = bird.document.steps[-3], bird.document.steps[-1]
    lines = [l for l in SESSION.read_text().splitlines() if l.strip() and not l.startswith("#")]
    i = next(k for k, l in enumerate(lines) if l.startswith("petal B"))
    front = Origami().run(*lines[1:i + 1])
    assert np.allclose(front.positions(), first.end.positions, atol=1e-9)
    c = 400 - R * R2
    mirror = np.diag([-1.0, 1.0, 1.0])  # both petals lift toward the viewer
    f1, f2 = np.asarray(first.all_frames(frames=25)), np.asarray(second.all_frames(frames=25))
    for name_1, name_2 in (("B", "D"), ("E", "H"), ("F", "G"), ("P", "R"), ("Q", "S")):
        v1 = _vertex(first.end, bird, name_1)
        v2 = _vertex(second.end, bird, name_2)
        m1 = mirror @ f1[:, :, v1].T + np.array([[c], [0], [0]])
        assert np.allclose(m1.T, f2[:, :, v2], atol=1e-7), (name_1, name_2)


def _vertex(sheet, o, name):
    uv = o.document.points[name].uv
    return int(np.argmin(np.linalg.norm(sheet.paper - uv[None], axis=1)))
