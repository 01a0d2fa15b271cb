"""The petal fold's key poses (traditional._petal_poses: the petal turned 30, 60, 90, 120, 150
degrees about PQ, each side corner placed at its paper distances from P, B and the corner
behind, the sides fitted rigidly) are the poses of the plain one-degree walk that places and
fits everything at each of its 180 steps, to 1e-9 of the sheet: the keys steer the petal fold's
Newton legs, so the bird base's and the crane's frames hang on them."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import traditional
from origami_repl.paper.geometry import rotation_matrices, unit

ROOT = Path(__file__).resolve().parents[2]
PETAL_SESSIONS = ["bird_base.ori", "bird_base_precreased.ori", "crane.ori"]


def walk(sheet, g, xp, xq, xb, petal, vb, *sides):
    """The straightforward walk: every step turns the petal, places both side corners and fits
    both sides; the poses at the keys are kept."""
    pos0 = sheet.positions
    verts = lambda faces: sorted({v for f in np.flatnonzero(faces) for v in sheet.faces[f]})
    petal_v = verts(petal)
    axis = unit(xq - xp)
    sign = 1.0 if np.cross(axis, xb - xp) @ g > 0 else -1.0
    info = []
    for wing, leg, x, vp in sides:
        shared = set(verts(wing)) & set(verts(leg))
        ve = max(shared - {vp}, key=lambda v: np.linalg.norm(pos0[:, v] - x))
        corner = [v for v in verts(leg) if v != vp and np.linalg.norm(np.cross(pos0[:, v] - x, xb - x)) <= sheet.eps * 10 and v != ve]
        va = max(corner, key=lambda v: np.linalg.norm(pos0[:, v] - x))
        info.append((wing, leg, vp, ve, va, pos0[:, ve].copy()))
    out = []
    for theta in np.linspace(0.0, max(traditional.PETAL_KEYS), 181)[1:]:
        r = rotation_matrices(axis, np.array([np.radians(sign * theta)]))[0]
        pos = pos0.copy()
        pos[:, petal_v] = r @ (pos0[:, petal_v] - xp[:, None]) + xp[:, None]
        for k, (wing, leg, vp, ve, va, e_prev) in enumerate(info):
            dist = [np.linalg.norm(sheet.paper[ve] - sheet.paper[w]) for w in (vp, vb, va)]
            e = traditional._trilaterate(pos[:, [vp, vb, va]], np.array(dist), e_prev)
            info[k] = (wing, leg, vp, ve, va, e)
            for group, ref in ((wing, (vp, vb, ve)), (leg, (vp, va, ve))):
                target = pos[:, list(ref)].copy()
                target[:, 2 if ref[2] == ve else 0] = e
                rr, tt = traditional._kabsch(pos0[:, list(ref)], target)
                gv = verts(group)
                pos[:, gv] = rr @ pos0[:, gv] + tt
        if any(abs(theta - t) < 1e-9 for t in traditional.PETAL_KEYS):
            out.append(pos)
    return out


@pytest.mark.parametrize("name", PETAL_SESSIONS)
def test_key_poses_are_the_one_degree_walks(name, monkeypatch):
    calls = []
    fast = traditional._petal_poses

    def recording(*args):
        poses = fast(*args)
        calls.append((args, poses))
        return poses

    monkeypatch.setattr(traditional, "_petal_poses", recording)
    Interpreter(base_dir=ROOT / "sessions").load_file(ROOT / "sessions" / name)
    assert calls, "the session has petal folds"
    for args, poses in calls:
        sheet = args[0]
        want = walk(*args)
        assert len(poses) == len(want) == len(traditional.PETAL_KEYS)
        for got, ref in zip(poses, want):
            assert np.abs(got - ref).max() <= 1e-9 * sheet.size
        for got, key in zip(poses, traditional.PETAL_KEYS):  # B turned by the key about PQ
            xp, xq, xb = args[2], args[3], args[4]
            axis = unit(xq - xp)
            b = got[:, args[6]]
            u, w = xb - xp - ((xb - xp) @ axis) * axis, b - xp - ((b - xp) @ axis) * axis
            angle = np.degrees(np.arccos(np.clip(u @ w / (np.linalg.norm(u) * np.linalg.norm(w)), -1, 1)))
            assert angle == pytest.approx(key, abs=1e-7)
