"""The preliminary and waterbomb bases folded the other way books show them, with no pre-creases
(fold in half, in half again, squash, turn over, squash), end in the very flat state of the
pre-creased collapse sessions: every point of the paper in the same place and the layers in the
same order, once the whole model is turned over and rotated (a rigid motion)."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.paper.isometry import report
from origami_repl.paper.layers import ties
from origami_repl.paper.points import anchor

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
NAMES = "ABCDEFGHO"
# Sample points of the paper off every crease: a few generic points and their images under the
# square's eight symmetries about its centre, so that points lie on each other in a flat base.
_SEED = np.array([(13.7, 41.9), (62.3, 88.1), (31.1, 4.7), (77.7, 23.3), (95.3, 58.9)]) - 100.0
_D4 = [np.array(m) for m in ([[1, 0], [0, 1]], [[0, -1], [1, 0]], [[-1, 0], [0, -1]], [[0, 1], [-1, 0]],
                               [[1, 0], [0, -1]], [[-1, 0], [0, 1]], [[0, 1], [1, 0]], [[0, -1], [-1, 0]])]
SAMPLES = np.concatenate([_SEED @ m.T for m in _D4]) + 100.0


def _flat_map(sheet):
    """(k, 3) where each sample point of the paper is, and (k,) its face's outward height
    along +z (larger: nearer a viewer above the model)."""
    pos, face = [], []
    for uv in SAMPLES:
        fs = [f for f in range(sheet.face_count) if _inside(sheet, f, uv)]
        assert len(fs) == 1, uv
        ids, w = anchor(sheet, uv, fs[0])
        pos.append(sheet.positions[:, ids] @ w)
        face.append(fs[0])
    return np.array(pos), np.array(face)


def _inside(sheet, f, uv):
    poly = sheet.paper[list(sheet.faces[f])]
    d = np.roll(poly, -1, axis=0) - poly
    cross = d[:, 0] * (uv[1] - poly[:, 1]) - d[:, 1] * (uv[0] - poly[:, 0])
    return bool((cross > 1e-9).all())


def _rigid(p, q):
    """The proper rigid motion (R, t) taking points p (k, 3) onto q (k, 3) (Kabsch)."""
    pc, qc = p.mean(axis=0), q.mean(axis=0)
    u, _, vt = np.linalg.svd((p - pc).T @ (q - qc))
    s = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    r = vt.T @ s @ u.T
    return r, qc - r @ pc


def _session(name):
    return [l for l in open(SESSIONS / name).read().splitlines() if l.strip() and not l.startswith("#")]


def _same_flat_state(mine: Origami, ref: Origami):
    a, b = mine.document.sheet, ref.document.sheet
    # The named points fix the rigid motion; every sample point of the paper must then agree.
    p = np.array([ref.point(n) for n in NAMES])
    q = np.array([mine.point(n) for n in NAMES])
    r, t = _rigid(p, q)
    assert np.linalg.det(r) > 0
    assert np.abs(p @ r.T + t - q).max() <= 1e-9
    pa, fa = _flat_map(a)
    pb, fb = _flat_map(b)
    assert np.abs(pb @ r.T + t - pa).max() <= 1e-9
    # Layer order: wherever two sample points lie on each other, the same one is on top, seen
    # from above the reference and from where the motion takes that viewpoint in mine.
    up_b, up_a = np.array([0.0, 0.0, 1.0]), r @ np.array([0.0, 0.0, 1.0])
    hb = b.layer[fb] * (b.face_normals[fb] @ up_b)
    ha = a.layer[fa] * (a.face_normals[fa] @ up_a)
    stacked = 0
    for i in range(len(SAMPLES)):
        for j in range(i + 1, len(SAMPLES)):
            if np.linalg.norm(pb[i] - pb[j]) < 1e-6 and fb[i] != fb[j]:
                stacked += 1
                assert np.sign(hb[i] - hb[j]) == np.sign(ha[i] - ha[j]) != 0, (SAMPLES[i], SAMPLES[j])
    assert stacked > 0
    assert ties(a) == []
    return r


def _unstretched_everywhere(o):
    worst = 0.0
    for step in o.document.steps:
        rep = report(step.start, step.all_frames(frames=65))
        worst = max(worst, rep.max_rel_err)
    assert worst <= 1e-9
    assert o.check()["max_edge_rel_err"] <= 1e-9
    return worst


@pytest.mark.parametrize("base", ["preliminary_base", "waterbomb_base"])
def test_base_by_squash_folds_ends_as_the_pre_creased_collapse(base):
    mine = Origami.from_session(SESSIONS / f"{base}_squash.ori")
    ref = Origami.from_session(SESSIONS / f"{base}.ori")
    assert [s.kind for s in mine.document.steps if s.kind == "squash"] == ["squash", "squash"]
    assert "collapse" not in [s.kind for s in mine.document.steps]
    r = _same_flat_state(mine, ref)
    # Turned over (the last squash is made from the back), then turned a quarter in the plane.
    assert np.allclose(r @ [0, 0, 1], [0, 0, -1], atol=1e-9)
    _unstretched_everywhere(mine)
