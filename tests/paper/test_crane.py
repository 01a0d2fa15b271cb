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

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
R = 200.0  # the square's side
NARROWED, NECK, TAIL, HEAD, WINGS_DOWN = 12, 13, 14, 15, 17  # steps of the session


@pytest.fixture(scope="module")
def crane():
    return Origami.from_session(SESSIONS / "crane.ori")


def _mirror(x, a, b):
    u = (b - a) / np.linalg.norm(b - a)
    r = x - a
    return a + 2 * (r @ u) * u - r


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
    assert np.allclose(p("A", NECK), _mirror(leg_tip, p("K", NARROWED), p("L", NARROWED)), atol=1e-9)
    assert np.allclose(p("C", TAIL), _mirror(leg_tip, p("M", NARROWED), p("N", NARROWED)), atol=1e-9)
    # Neck and tail mirror each other in the body's middle line (through K and O).
    k, o = p("K", TAIL), p("O", TAIL)
    assert np.allclose(_mirror(p("A", TAIL), k, o), p("C", TAIL), atol=1e-9)


def test_the_final_state_is_a_crane(crane):
    end = crane.document.sheet
    x = end.positions
    k, o = crane.point("K"), crane.point("O")
    up = (o - k) / np.linalg.norm(o - k)  # the body's middle line, from its bottom point K up to O
    side = np.cross([0.0, 0.0, 1.0], up)
    a, c, t = crane.point("A"), crane.point("C"), crane.point("T")
    # Neck and tail: in the body's plane, on opposite sides of the middle line, both rising.
    for tip in (a, c):
        assert abs(tip[2]) < 1e-9
    assert (t - k) @ side * ((c - k) @ side) < 0
    assert (t - k) @ up > 0.7 * np.linalg.norm(t - k) and (c - k) @ up > 0.7 * np.linalg.norm(c - k)
    # Both are the legs' full length from K: |K - leg tip| = 90 (K at 0.8315 of A P, worked out
    # from the bird base: the leg runs R/sqrt2 from its tip to the middle point).
    assert np.isclose(np.linalg.norm(c - k), np.linalg.norm(crane.point("A", step=NARROWED) - k), atol=1e-9)
    # The head: the neck's tip turned down over TW - it points across the body, no longer up.
    head = (a - t) / np.linalg.norm(a - t)
    neck = (t - k) / np.linalg.norm(t - k)
    assert head @ up < 0.1 < 0.7 < neck @ up
    # The wings: spread square to the body, one each side, over the top of the body O, each as
    # long as a petal of the bird base reaches beyond O's line: (2 - sqrt2) R / 2.
    b, d = crane.point("B"), crane.point("D")
    wing = (2 - np.sqrt(2)) * R / 2
    assert np.allclose(b, o + [0, 0, -wing], atol=1e-9) and np.allclose(d, o + [0, 0, wing], atol=1e-9)
    # Folded down flat first (the book's picture before spreading): the tips at the petal tip's
    # mirror image in the wings' crease, the line through O square to the middle line.
    petal_tip = crane.point("B", step=NARROWED)
    down = _mirror(petal_tip, o, o + side)
    assert np.allclose(crane.point("B", step=WINGS_DOWN), down, atol=1e-9)
    assert np.allclose(crane.point("D", step=WINGS_DOWN), down, atol=1e-9)
    # Everything but the wings lies in the body's plane.
    off = np.flatnonzero(np.abs(x[2]) > 1e-9)
    wing_faces = [f for f, cyc in enumerate(end.faces) if any(v in off for v in cyc)]
    assert off.size and all(np.abs(x[2, list(end.faces[f])]).max() <= wing + 1e-9 for f in wing_faces)
    # ... and the wings stand on their crease: seen from above, on the line through O square to
    # the middle line.
    assert all(np.allclose(x[:2, v], o[:2] + ((x[:2, v] - o[:2]) @ side[:2]) * side[:2], atol=1e-9) for v in off)
