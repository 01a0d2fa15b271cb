"""The compiled kernels against the numpy code they repeat, directly, bit for bit.

vec's numpy forms and its scalar twins are the same expressions, so a kernel built on the
twins (kinematics_jit, angles_jit, track_jit, heights_jit) equals the numpy code on every CPU
by construction: these tests hold each kernel to its numpy code on its own (not through a
caller that might quietly fall back to numpy), compiled where numba imports, and as plain
Python (the kernel's own source, run uncompiled) everywhere, so they can fail without numba
too. The Newton kernel (solver._solve_blocks) and numpy's Newton take the same steps as well.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from origami_repl.language.interpreter import Interpreter
from origami_repl.paper import angles_jit, lazy_jit, solver, track_jit, traditional, vec
from origami_repl.paper.sheet import _of_faces, canonical_angles

ROOT = Path(__file__).resolve().parents[2]
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))


def _same(got, want):
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(np.signbit(got), np.signbit(want))  # zeros' signs too


def _operands(rng, shape):
    """Random floats, a quarter of them signed zeros (exact zero products) and some huge/tiny."""
    v = rng.standard_normal(shape) * 10.0 ** rng.integers(-8, 8, shape)
    return np.where(rng.random(shape) < 0.25, np.copysign(0.0, v), v)


def _compiled_twins():
    reason = lazy_jit.disabled_reason()
    if reason is not None:
        return None, reason
    from numba import njit

    return vec.twins(njit), None


@pytest.mark.parametrize("compiled", [False, True], ids=["python", "numba"])
def test_the_scalar_twins_are_the_numpy_forms(compiled):
    twins = {name: getattr(vec, name) for name in ("dot2", "dot3", "norm3", "cross3_s", "row3")}
    if compiled:
        got, reason = _compiled_twins()
        if got is None:
            pytest.skip(f"no compiled twins: {reason}")
        twins = got
    rng = np.random.default_rng(3)
    x, y = _operands(rng, (300, 3)), _operands(rng, (300, 3))
    m = _operands(rng, (300, 3, 3))
    _same([twins["dot3"](*a, *b) for a, b in zip(x.tolist(), y.tolist())], vec.dot(x, y))
    _same([twins["dot2"](*a[:2], *b[:2]) for a, b in zip(x.tolist(), y.tolist())], vec.dot(x[:, :2], y[:, :2]))
    _same([twins["norm3"](*a) for a in x.tolist()], vec.norm(x))
    _same([twins["cross3_s"](*a, *b) for a, b in zip(x.tolist(), y.tolist())], vec.cross(x, y))
    _same(np.cross(x, y), vec.cross(x, y))  # numpy's cross is the same elementwise steps
    _same([[twins["row3"](m[n], i, *x[n]) for i in range(3)] for n in range(len(m))], vec.matvec(m, x))
    _same(vec.matmul(m, y[:, :, None])[:, :, 0], vec.matvec(m, y))
    _same(vec.mm(m, y[:, :, None])[:, :, 0], vec.matvec(m, y))
    _same(vec.mm(x[0], y[0]), vec.dot(x[0], y[0]))
    _same(vec.lnorm(m, axis=1), vec.norm(np.swapaxes(m, 1, 2)))
    # numpy's products agree to rounding (their order is the BLAS kernel's)
    np.testing.assert_allclose(vec.matmul(m, m), m @ m, rtol=1e-12, atol=1e-300)


def test_vec_solve_is_the_newton_kernels_elimination():
    """vec.solve takes _gauss's steps (partial pivoting, the first row of largest |pivot|), so
    the numpy Newton and the compiled one solve alike; LAPACK agrees to rounding."""
    rng = np.random.default_rng(4)
    for n in (2, 3, 6, 9):
        a = rng.standard_normal((20, n, n))
        a[::4, 1] = a[::4, 0]  # ties in the pivot search
        a[::4, 1, 0] *= -1.0
        b = rng.standard_normal((20, n))
        got = vec.solve(a, b)
        for k in range(20):
            flat, rhs = a[k].ravel().copy(), b[k].copy()
            assert solver._gauss(flat, n, rhs)
            _same(got[k], rhs)
        np.testing.assert_allclose(got, np.linalg.solve(a, b[..., None])[..., 0], rtol=1e-9, atol=1e-9)
    with pytest.raises(np.linalg.LinAlgError):
        vec.solve(np.zeros((3, 3)), np.ones(3))


def _angle_kernel(compiled: bool):
    if not compiled:
        return angles_jit.sines_cosines  # the kernel's source, run as Python
    kernel = angles_jit.compiled()
    if kernel is None:
        pytest.skip(f"angles_jit is off: {angles_jit.compiled.why_off()}")
    return kernel


def _states(session, every=1):
    doc = Interpreter(base_dir=session.parent).load_file(session)
    for step in doc.steps[::every]:
        frames = step.all_frames()
        yield step.start, step.start.positions
        yield step.end, step.end.positions
        yield step.start, frames[len(frames) // 2]


@pytest.mark.parametrize("compiled", [False, True], ids=["python", "numba"])
@pytest.mark.parametrize("session", SESSIONS, ids=[p.stem for p in SESSIONS])
def test_angles_jit_gives_the_numpy_sines_and_cosines(session, compiled):
    kernel = _angle_kernel(compiled)
    every = 1 if compiled else 4  # the uncompiled kernel is slow: every fourth step
    for sheet, pos in _states(session, every):
        plan = _of_faces(sheet.faces).angle_plan
        if not plan.edges:
            continue
        pos = np.array(pos, dtype=float, order="C")
        sin, cos = np.empty(len(plan.edges)), np.empty(len(plan.edges))
        kernel(pos, plan.verts, plan.starts, plan.f, plan.g, plan.a, plan.b, sin, cos)
        # the numpy code's sines and cosines, as angles_numpy computes them
        normals = plan.normals(pos)
        d = np.ascontiguousarray((pos[:, plan.b] - pos[:, plan.a]).T)
        d = d / np.sqrt(vec.dot(d, d))[:, None]
        nf, ng = normals[plan.f], normals[plan.g]
        _same(sin, -vec.dot(np.cross(nf, ng), d))
        _same(cos, vec.dot(nf, ng))
        want = plan.angles_numpy(pos)
        got = dict(zip(plan.edges, canonical_angles(np.degrees(np.arctan2(sin, cos))).tolist()))
        assert got == want


def _track_kernel(compiled: bool):
    if not compiled:
        return track_jit.choices
    kernel = track_jit.compiled()
    if kernel is None:
        pytest.skip(f"track_jit is off: {track_jit.compiled.why_off()}")
    return kernel


@pytest.mark.parametrize("compiled", [False, True], ids=["python", "numba"])
def test_track_jit_picks_the_numpy_loops_roots(compiled, monkeypatch):
    kernel = _track_kernel(compiled)
    calls = []
    real = traditional._track

    def recording(start, roots):
        calls.append((start.copy(), roots.copy()))
        return real(start, roots)

    monkeypatch.setattr(traditional, "_track", recording)
    Interpreter(base_dir=ROOT / "sessions").load_file(ROOT / "sessions" / "bird_base.ori")
    assert calls
    rng = np.random.default_rng(5)
    for _ in range(5):
        both = rng.standard_normal((60, 2, 3))
        both[::3, 1] = both[::3, 0]  # ties: the first root
        both[1::7, 1] = both[1::7, 0] * (1 + 2.0 ** -52)  # a hair apart
        calls.append((rng.standard_normal(3), both))
    for start, roots in calls:
        out = np.empty(len(roots), dtype=np.int64)
        kernel(np.ascontiguousarray(start, dtype=float), np.ascontiguousarray(roots, dtype=float), out)
        want = traditional._track_numpy(start, roots)
        for s, k in enumerate(out.tolist()):
            _same(roots[s, k], want[s + 1])


@pytest.mark.parametrize("session", ["preliminary_base.ori", "bird_base.ori", "waterbomb_base_squash.ori"])
def test_the_compiled_newton_takes_the_numpy_newtons_steps(session, monkeypatch):
    """The Newton kernel (block by block, _gauss) and newton_batch's numpy iteration (J^T J
    summed in order by vec, eliminated by vec.solve in _gauss's order) give the same frames,
    iteration counts and residuals: the numpy path is a true reference for the kernel."""
    if solver._compiled() is None:
        pytest.skip(f"the compiled Newton is off: {solver._compiled.why_off()}")
    calls = []
    real = solver.newton_batch

    def recording(x, c, tol=1e-13):
        calls.append((np.array(x, dtype=float), c, tol))
        return real(x, c, tol)

    monkeypatch.setattr(solver, "newton_batch", recording)
    for module in ("keyed", "compound", "collapse"):
        mod = __import__(f"origami_repl.paper.{module}", fromlist=["x"])
        if hasattr(mod, "newton_batch"):
            monkeypatch.setattr(mod, "newton_batch", recording)
    Interpreter(base_dir=ROOT / "sessions").load_file(ROOT / "sessions" / session)
    assert calls
    with_kernel = [real(x, c, tol) for x, c, tol in calls[:12]]
    monkeypatch.setattr(solver, "_compiled", lambda: None)
    for (x, c, tol), want in zip(calls[:12], with_kernel):
        got = real(x, c, tol)
        for g, w in zip(got, want):
            _same(g, w)


def test_a_kernel_whose_build_fails_leaves_the_numpy_code_with_one_warning(monkeypatch):
    monkeypatch.delenv("ORIGAMI_NO_JIT", raising=False)
    if lazy_jit.disabled_reason() is not None:
        pytest.skip(lazy_jit.disabled_reason())

    def broken(njit):
        raise RuntimeError("no compiler today")

    compiled = lazy_jit.lazy_kernel(broken, "a kernel that cannot be built")
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert compiled() is None
        assert compiled() is None  # decided once: no second build, no second warning
    assert len(seen) == 1 and "no compiler today" in str(seen[0].message)
    assert "build failed" in compiled.why_off()


def test_every_kernel_is_on_wherever_numba_imports(monkeypatch):
    """No kernel is turned off by the machine's BLAS (or anything but ORIGAMI_NO_JIT and a
    numba that does not import); the reasons the tests skip with are these."""
    from origami_repl.paper import clip_jit, heights_jit, kinematics_jit, overlap_jit

    kernels = (angles_jit, clip_jit, heights_jit, kinematics_jit, overlap_jit, track_jit)
    reason = lazy_jit.disabled_reason()
    if reason is not None:
        for m in kernels:
            assert m.compiled() is None and m.compiled.why_off() == reason
        assert reason in ("ORIGAMI_NO_JIT is set",) or reason.startswith("numba does not import")
        return
    for m in kernels:
        assert m.compiled() is not None, (m.__name__, m.compiled.why_off())
    assert solver._compiled() is not None
    monkeypatch.setenv("ORIGAMI_NO_JIT", "1")
    assert lazy_jit.disabled_reason() == "ORIGAMI_NO_JIT is set"
