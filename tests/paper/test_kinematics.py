"""Forward kinematics over the face tree (collapse.FoldKinematics), the seed of every collapse and
named fold: the batched walk places each vertex where turning the faces one by one does.

The reference below is the plain loop: for one fraction t, walk the tree from the fixed face,
each face its parent's motion composed with its crease's turn by t times its fold-angle change,
then each vertex where the first face holding it puts it, and the largest gap between faces
sharing a vertex.
"""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import collapse as collapse_mod
from origami_repl.paper.collapse import FoldKinematics
from origami_repl.paper import vec
from origami_repl.paper.geometry import rotation_matrices

ROOT = Path(__file__).resolve().parents[2]
FRACTIONS = np.concatenate([np.linspace(0.0, 1.0, 17), [0.98, 1.0 / 3.0]])


def reference(kin: FoldKinematics, t: float, mm=None) -> tuple[np.ndarray, float]:
    """The plain loop; its products by `mm` (numpy's @ by default; vec.mm: the walk's own
    fixed-order products, with which the walk must give these numbers bit for bit)."""
    norm = np.linalg.norm if mm is None else vec.norm
    mm = (lambda a, b: a @ b) if mm is None else mm
    pos = kin.sheet.positions
    motion = {kin.tree[0][0]: (np.eye(3), np.zeros(3))}
    for g, f, e in kin.tree[1:]:
        rf, tf = motion[f]
        if (g, e) in kin.turn:
            axis, angle = kin.turn[(g, e)]
            r = rotation_matrices(axis, np.array([angle * t]))[0]
            p = pos[:, e[0]]
            motion[g] = (mm(rf, r), mm(rf, p - mm(r, p)) + tf)
        else:
            motion[g] = (rf, tf)
    out = np.full(pos.shape, np.nan)
    worst = 0.0
    for f, cyc in enumerate(kin.sheet.faces):
        r, tr = motion[f]
        for v in cyc:
            placed = mm(r, pos[:, v]) + tr
            if np.isnan(out[0, v]):
                out[:, v] = placed
            else:
                worst = max(worst, float(norm(out[:, v] - placed)))
    return out, worst


def kinematics_built_by(monkeypatch, session: str) -> list[FoldKinematics]:
    """Every FoldKinematics that replaying a shipped session builds (collapse, each key leg)."""
    made = []
    init = FoldKinematics.__init__

    def recording(self, *args, **kwargs):
        init(self, *args, **kwargs)
        made.append(self)

    monkeypatch.setattr(collapse_mod.FoldKinematics, "__init__", recording)
    path = ROOT / "sessions" / session
    Interpreter(base_dir=path.parent).load_file(path)
    return made


@pytest.mark.parametrize("session", ["preliminary_base.ori", "waterbomb_base.ori", "bird_base.ori", "inside_reverse.ori"])
def test_batched_positions_agree_with_turning_the_faces_one_by_one(monkeypatch, session):
    made = kinematics_built_by(monkeypatch, session)
    assert made, "the session builds no face tree"
    for kin in made:
        size = kin.sheet.size
        batch, gaps = kin.positions_many(FRACTIONS)
        assert batch.shape == (len(FRACTIONS), 3, kin.sheet.vertex_count)
        for i, t in enumerate(FRACTIONS):
            want, gap = reference(kin, float(t))
            np.testing.assert_allclose(batch[i], want, rtol=0, atol=1e-12 * size)
            assert abs(gaps[i] - gap) <= 1e-12 * size
            exact, exact_gap = reference(kin, float(t), vec.mm)  # the same products: the same bits
            np.testing.assert_array_equal(kin.sample_numpy(FRACTIONS)[0][i], exact)
            assert kin.sample_numpy(FRACTIONS)[1][i] == exact_gap
            one, one_gap = kin.positions_at(float(t))
            np.testing.assert_array_equal(one, batch[i])  # a lone fraction is the same as in a batch
            assert one_gap == gaps[i]



SESSIONS = sorted(p.name for p in (ROOT / "sessions").glob("*.ori"))
NO_TREE = {"dart.ori", "dart_a4.ori", "hexagon_star.ori", "fig4_parallel.ori", "fig5_diagonal.ori", "fig6_squash.ori", "fig7_naive.ori",
           "fish_base.ori", "kite_base.ori", "rabbit_ear.ori"}  # basic, compound and rabbit-ear folds only


@pytest.mark.parametrize("session", SESSIONS)
def test_the_compiled_walk_gives_the_numpy_walks_numbers_bit_for_bit(monkeypatch, session):
    # The legs' Newton starts near branch points, where a seed one rounding off can end a
    # frame 1e-3 away: kinematics_jit must reproduce the numpy walk's (vec's) every bit.
    from origami_repl.paper import kinematics_jit

    if kinematics_jit.compiled() is None:
        pytest.skip(f"kinematics_jit is off: {kinematics_jit.compiled.why_off()}")
    made = kinematics_built_by(monkeypatch, session)
    # (the basic folds' sessions build no face tree: nothing to compare there)
    assert made or session in NO_TREE, "this session's collapses and named folds build no face tree?"
    t = np.concatenate([np.linspace(0.0, 1.0, 65), FRACTIONS])
    for kin in made:
        for got, want in zip(kin.sample(t), kin.sample_numpy(t)):
            np.testing.assert_array_equal(got, want)
            np.testing.assert_array_equal(np.signbit(got), np.signbit(want))  # zeros' signs too


def test_collapse_of_the_diagonal_turns_d_about_ac_as_fig5_does():
    """The diagonal fold B onto D made as a collapse of the pre-creased diagonal AC (the paper's
    Fig. 5): at half the turn corner D stands straight above the middle of AC, s/sqrt(2) high,
    and at the end it lies on B; A and C never move."""
    o = Origami().run("diag B D unfold")
    sheet = o.document.sheet
    s = sheet.size
    (e,) = list(sheet.creases)
    c = sheet.paper[list(e)]
    assert {tuple(c[0]), tuple(c[1])} == {(0.0, 0.0), (s, s)}
    a, b, cc, d = range(4)  # the corners keep their ids A B C D
    root = next(f for f, cyc in enumerate(sheet.faces) if b in cyc)
    kin = FoldKinematics(sheet, root, {e: 180.0})
    pos, gaps = kin.positions_many(np.array([0.0, 0.5, 1.0]))
    assert np.all(gaps <= 1e-12 * s)  # the two faces agree on A and C all along
    np.testing.assert_allclose(pos[0], sheet.positions, atol=1e-12 * s)
    for t in range(3):
        np.testing.assert_allclose(pos[t][:, [a, b, cc]], sheet.positions[:, [a, b, cc]], atol=1e-12 * s)
    np.testing.assert_allclose(abs(pos[1][2, d]), s / np.sqrt(2.0), atol=1e-9)
    np.testing.assert_allclose(pos[1][:2, d], [s / 2, s / 2], atol=1e-9)
    np.testing.assert_allclose(pos[2][:, d], [s, 0.0, 0.0], atol=1e-9)
    # A valley fold (positive change) turns D up, toward the viewer on the front.
    assert pos[1][2, d] > 0
