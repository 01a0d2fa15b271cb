"""The petal fold's key poses (traditional._petal_poses: the petal turned 30, 60, 90, 120, 150
degrees about PQ, each side corner placed at its paper distances from P, B and the corner
behind, the sides fitted rigidly) are the poses of the plain one-degree walk that places and
fits everything at each of its 180 steps, to 1e-9 of the sheet: the keys steer the petal fold's
Newton legs, so the bird base's and the crane's frames hang on them."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from kernels import compiled_or_skip
from origami_repl.paper import traditional, track_jit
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


@pytest.mark.parametrize("name", ["bird_base.ori", "crane.ori"])
def test_the_walks_branch_choices_are_the_numpy_loops(name, monkeypatch):
    # traditional._track runs the compiled track_jit kernel where it is on; it must pick each
    # step's root as the plain np.linalg.norm loop (_track_numpy) does, on the sessions' walks
    # and where both roots are as near. With the kernel off _track is _track_numpy: skip, saying why.
    compiled_or_skip(track_jit)
    calls = []
    track = traditional._track
    kernel_calls = []
    kernel = track_jit.compiled

    def recording(start, roots):
        out = track(start, roots)
        calls.append((start, roots, out))
        return out

    def counted():
        kernel_calls.append(1)
        return kernel()

    monkeypatch.setattr(traditional, "_track", recording)
    monkeypatch.setattr(track_jit, "compiled", counted)
    Interpreter(base_dir=ROOT / "sessions").load_file(ROOT / "sessions" / name)
    assert calls and len(kernel_calls) >= len(calls)  # every walk went through the kernel
    rng = np.random.default_rng(5)
    start = rng.standard_normal(3)
    both = rng.standard_normal((40, 2, 3))
    both[::3, 1] = both[::3, 0]  # one place: the next step starts from it whichever is taken
    # ... and the step after it two places exactly as near (dyadic offsets from an integer
    # point): the first root, as the loop takes it.
    both[::3] = np.round(both[::3] * 4)
    d = rng.integers(-8, 9, (len(both[1::3]), 3)) / 8.0
    both[1::3, 0], both[1::3, 1] = both[0::3][: len(d)][:, 0] + d, both[0::3][: len(d)][:, 0] - d
    calls.append((start, both, track(start, both)))
    picked_second = 0
    for start, roots, got in calls:
        want = traditional._track_numpy(start, roots)
        assert len(got) == len(want) == len(roots) + 1
        for g, w in zip(got, want):
            np.testing.assert_array_equal(g, w)
        picked_second += sum(np.array_equal(g, r[1]) and not np.array_equal(r[0], r[1]) for g, r in zip(got[1:], roots))
    assert picked_second > 0  # the walks do take the second root somewhere: a choice was tested


def test_the_keys_stacked_fits_are_the_lone_fits_bit_for_bit():
    # _petal_poses builds its five key poses together (_trilaterate_keys, _kabsch_keys); each
    # must be what _trilaterate and _kabsch give for that key alone, to the last bit (the keys
    # steer Newton near branch points).
    rng = np.random.default_rng(11)
    for _ in range(20):
        c = rng.uniform(-100, 100, (5, 3, 3))
        r = rng.uniform(20, 80, 3)
        near = rng.uniform(-100, 100, (5, 3))
        got = traditional._trilaterate_keys(c, r, near)
        for k in range(5):
            np.testing.assert_array_equal(got[k], traditional._trilaterate(c[k], r, near[k]))
        src = rng.uniform(-100, 100, (3, 3))
        dst = rng.uniform(-100, 100, (5, 3, 3))
        rr, tt = traditional._kabsch_keys(src, dst)
        for k in range(5):
            r1, t1 = traditional._kabsch(src, dst[k])
            np.testing.assert_array_equal(rr[k], r1)
            np.testing.assert_array_equal(tt[k], t1)
