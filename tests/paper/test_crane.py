"""The traditional crane (sessions/crane.ori), replayed end to end: never stretched in any frame,
and its final state is a crane - a flat body, a neck with a head and a tail rising from it on
either side of its middle line, two wings spread square to it - checked on the final vertex
positions against values worked out by hand."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from stacks import departures, mirror, pierced

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
R = 200.0  # the square's side
NARROWED, NECK, TAIL, HEAD, WINGS_DOWN = 12, 13, 14, 15, 17  # steps of the session


def _angle(u, v):
    return np.degrees(np.arccos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1, 1)))


@pytest.fixture(scope="module")
def crane():
    return Origami.from_session(SESSIONS / "crane.ori")


def test_every_frame_of_the_crane_is_unstretched(crane):
    assert crane.steps == 19
    assert crane.check()["max_edge_rel_err"] <= 1e-9
    for step in crane.document.steps:
        assert report(step.start, step.all_frames(frames=49)).max_rel_err <= 1e-9, step.text
    assert ties(crane.document.sheet) == []


def test_neck_and_tail_turn_up_out_of_the_legs(crane):
    p = lambda n, s: crane.point(n, step=s)
    leg_tip = p("A", NARROWED)
    assert np.allclose(p("C", NARROWED), leg_tip)  # the two narrowed legs lie on each other
    # By hand: each leg's tip lands on its mirror image in its crease (KL, MN).
    assert np.allclose(p("A", NECK), mirror(leg_tip, p("K", NARROWED), p("L", NARROWED)), atol=1e-9)
    assert np.allclose(p("C", TAIL), mirror(leg_tip, p("M", NARROWED), p("N", NARROWED)), atol=1e-9)
    # Neck and tail mirror each other in the body's middle line (through K and O).
    k, o = p("K", TAIL), p("O", TAIL)
    assert np.allclose(mirror(p("A", TAIL), k, o), p("C", TAIL), atol=1e-9)


def test_the_paper_never_passes_through_itself_from_the_bird_base_on(crane):
    # No layer leaves its stack through another as any step starts (a wing spread the wrong way
    # would), and no edge crosses a face in any frame of the narrowing, the neck, tail and head,
    # the wings down and spread.
    for step in crane.document.steps:
        assert departures(step) == [], step.text
    for step in crane.document.steps[NARROWED - 4 :]:
        for k, pos in enumerate(step.all_frames(frames=25)):
            assert pierced(step.start.faces, pos) == [], (step.text, k)


def test_the_final_state_is_a_crane(crane):
    end = crane.document.sheet
    x = end.positions
    p = lambda n, s=None: crane.point(n, step=s)
    k, o = p("K"), p("O")
    up = (o - k) / np.linalg.norm(o - k)  # the body's middle line, from its bottom point K up to O
    side = np.cross([0.0, 0.0, 1.0], up)
    a, c, t = p("A"), p("C"), p("T")
    # Neck and tail: in the body's plane, on opposite sides of the middle line.
    for tip in (a, c):
        assert abs(tip[2]) < 1e-9
    assert (t - k) @ side * ((c - k) @ side) < 0
    # Each rises at 180 - 2 x 70 = 40 degrees from the middle line: its leg hung straight down
    # from K, and the crease KL (MN) meets the leg's spine at 70 degrees, worked out from where K
    # and L lie on the narrowed leg.
    leg = p("A", NARROWED) - p("K", NARROWED)
    beta = _angle(p("L", NARROWED) - p("K", NARROWED), leg)
    assert np.isclose(beta, 70.0, atol=1e-6)
    assert np.isclose(_angle(t - k, up), 180 - 2 * beta, atol=1e-6)
    assert np.isclose(_angle(c - k, up), 180 - 2 * beta, atol=1e-6)
    # The head: the neck's tip turned over TW, so it leaves the neck at twice the angle between
    # TW and the neck's spine (both read off the narrowed leg, where TA ran along the spine).
    gamma = _angle(p("W", NARROWED) - p("T", NARROWED), p("A", NARROWED) - p("T", NARROWED))
    assert np.isclose(_angle(a - t, t - k), 2 * gamma, atol=1e-6)
    assert np.isclose(np.linalg.norm(a - t), np.linalg.norm(p("A", NARROWED) - p("T", NARROWED)), atol=1e-9)
    # The wings: spread square to the body, the front one toward the viewer, the back one away
    # from it, over the top of the body O, each as long as a petal of the bird base reaches
    # beyond O's line: (2 - sqrt2) R / 2.
    b, d = p("B"), p("D")
    wing = (2 - np.sqrt(2)) * R / 2
    assert np.allclose(b, o + [0, 0, wing], atol=1e-9) and np.allclose(d, o + [0, 0, -wing], atol=1e-9)
    # Folded down flat first (the book's picture before spreading): the tips at the petal tip's
    # mirror image in the wings' crease, the line through O square to the middle line.
    petal_tip = p("B", NARROWED)
    down = mirror(petal_tip, o, o + side)
    assert np.allclose(p("B", WINGS_DOWN), down, atol=1e-9)
    assert np.allclose(p("D", WINGS_DOWN), down, atol=1e-9)
    # Everything but the wings lies in the body's plane, where it lay with the wings down; the
    # wings stand on their crease: seen from above, on the line through O square to the middle line.
    flat = crane.positions(step=WINGS_DOWN)
    off = np.flatnonzero(np.abs(x[2]) > 1e-9)
    assert 0 < off.size < x.shape[1] // 4
    rest = np.setdiff1d(np.arange(x.shape[1]), off)
    assert np.allclose(x[:, rest], flat[:, rest], atol=1e-9)
    assert np.abs(x[2]).max() <= wing + 1e-9
    assert all(np.allclose(x[:2, v], o[:2] + ((x[:2, v] - o[:2]) @ side[:2]) * side[:2], atol=1e-9) for v in off)
