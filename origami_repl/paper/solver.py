"""Newton's method for the adjacency condition (the paper's section 4.3, eq. i).

Solved points are found, frame by frame, from their distances to their neighbours:
|x_s - x_j| = d_sj for every pair that shares a face. All solved points of a step are solved
together (Gauss-Newton on the stacked system, damped so the flat start, where the two mirror
roots meet and the Jacobian is singular, does not throw it), warm started from the frames before
so it follows the root that is continuous with the motion instead of jumping to the mirror one.
The path is solved once on a fixed grid of fractions when the step is made; any frame is then a
few Newton iterations from the nearest grid point, so every frame can be asked for on its own and
always gives the same answer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SolveError

GRID = 64  # continuation points per step; fine enough that no frame is far from one
MAX_ITER = 30  # Newton iterations per point of the path; quadratic convergence needs ~4-6


@dataclass(frozen=True, eq=False)
class Constraints:
    """Distance equations: |x_a - x_b| = d for each row; `solved` lists the unknown vertices."""

    a: np.ndarray  # (c,) int vertex ids
    b: np.ndarray  # (c,) int
    d: np.ndarray  # (c,) float flat-sheet distances
    solved: np.ndarray  # (k,) int vertex ids being solved


@dataclass(frozen=True)
class SolveStats:
    iterations: int
    residual: float  # largest |(|x_a - x_b| - d)| / d after the solve


def _squares(diff: np.ndarray) -> np.ndarray:
    """|v|^2 per column of (..., 3, m) as (v0 v0 + v1 v1) + v2 v2, elementwise (no reduction
    whose order could depend on the array's shape)."""
    return diff[..., 0, :] * diff[..., 0, :] + diff[..., 1, :] * diff[..., 1, :] \
        + diff[..., 2, :] * diff[..., 2, :]


def _residual(x: np.ndarray, c: Constraints) -> np.ndarray:
    """r_j = |x_a - x_b|^2 - d^2 for (3, n) or (F, 3, n) positions: (m,) or (F, m)."""
    return _squares(x[..., c.a] - x[..., c.b]) - c.d**2


def _batch_dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(F,) dot products of the rows of (F, m) arrays, one BLAS dot per row whatever F is."""
    return (u[:, None, :] @ v[:, :, None])[:, 0, 0]


@dataclass(frozen=True, eq=False)
class _Plan:
    """Where each constraint's derivatives go in the (m, 3k) Jacobian, flattened."""

    k: int
    m: int
    a_rows: np.ndarray  # constraints whose first vertex is solved
    a_flat: np.ndarray  # (3, len(a_rows)) flat Jacobian index per axis
    b_rows: np.ndarray
    b_flat: np.ndarray
    eye: np.ndarray  # (3k, 3k)


_plans: dict[int, tuple[Constraints, _Plan]] = {}


def _plan(c: Constraints, n: int) -> _Plan:
    got = _plans.get(id(c))
    if got is not None and got[0] is c:
        return got[1]
    k, m = len(c.solved), len(c.d)
    col = -np.ones(n, dtype=int)
    col[c.solved] = np.arange(k)
    ca, cb = col[c.a], col[c.b]
    rows = np.arange(m)
    a_rows, b_rows = rows[ca >= 0], rows[cb >= 0]
    axes = np.arange(3)[:, None]
    plan = _Plan(
        k, m,
        a_rows, a_rows[None] * (3 * k) + 3 * ca[ca >= 0][None] + axes,
        b_rows, b_rows[None] * (3 * k) + 3 * cb[cb >= 0][None] + axes,
        np.eye(3 * k),
    )
    if len(_plans) > 64:
        _plans.clear()
    _plans[id(c)] = (c, plan)
    return plan


def newton_batch(x: np.ndarray, c: Constraints,
                 tol: float = 1e-13) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`newton` for F independent systems at once: (F, 3, n) starts -> (F, 3, n) solutions,
    iterations (F,), residuals (F,) (largest relative distance error, as SolveStats).

    Each system runs exactly the iteration `newton` describes, with its own damping, and stops
    on its own; every step is elementwise or one LAPACK/BLAS call per system, so a system's
    result does not depend on which others share its batch (a frame asked alone is the same
    frame asked with the whole step).
    """
    x = np.array(x, dtype=float)
    F = x.shape[0]
    plan = _plan(c, x.shape[2])
    k, m = plan.k, plan.m
    scale = c.d**2
    lam = np.full(F, 1e-6)
    r = _residual(x, c) / scale
    iterations = np.zeros(F, dtype=int)
    done = np.zeros(F, dtype=bool)
    for it in range(1, MAX_ITER + 1):
        act = np.flatnonzero(~done)
        if act.size == 0:
            break
        A = act.size
        xa, ra, la = (x, r, lam.copy()) if A == F else (x[act], r[act], lam[act])
        diff = (xa[:, :, c.a] - xa[:, :, c.b]) / scale  # (A, 3, m)
        jac = np.zeros((A, m * 3 * k))
        for axis in range(3):
            # each entry is written once; + 0.0 as adding onto the zeros did (-0.0 -> 0.0)
            jac[:, plan.a_flat[axis]] = 2.0 * diff[:, axis, plan.a_rows] + 0.0
            jac[:, plan.b_flat[axis]] = -2.0 * diff[:, axis, plan.b_rows] + 0.0
        jac = jac.reshape(A, m, 3 * k)
        jt = jac.transpose(0, 2, 1)
        jtj = jt @ jac
        g = (jt @ ra[:, :, None])[:, :, 0]
        trace = jtj[:, 0, 0].copy()
        for i in range(1, 3 * k):  # the diagonal summed in order, elementwise
            trace += jtj[:, i, i]
        damp = la * (trace / (3 * k) + 1e-30)
        step = np.linalg.solve(jtj + damp[:, None, None] * plan.eye, -g[:, :, None])[:, :, 0]
        trial = xa.copy()
        trial[:, :, c.solved] += step.reshape(A, k, 3).transpose(0, 2, 1)
        r_new = _residual(trial, c) / scale
        better = _batch_dot(r_new, r_new) < _batch_dot(ra, ra)
        x[act[better]] = trial[better]
        r[act[better]] = r_new[better]
        lam[act] = np.where(better, np.maximum(la * 0.1, 1e-15), la * 10.0)
        iterations[act] = it
        done[act] = np.abs(r[act]).max(axis=1) < tol
    return x, iterations, _relative_batch(x, c)


def newton(x: np.ndarray, c: Constraints, tol: float = 1e-13) -> tuple[np.ndarray, SolveStats]:
    """Solve the solved columns of (3, n) positions `x` in place of a copy; others are known.

    Levenberg-Marquardt damped Gauss-Newton on r_j = |x_a - x_b|^2 - d^2, with the damping
    shrinking as it converges, so the iteration is Newton's (quadratic) near a regular root.
    A step is taken when it lowers |r|, then the damping shrinks tenfold; else it grows tenfold.
    """
    out, iterations, residual = newton_batch(np.asarray(x, dtype=float)[None], c, tol)
    return out[0], SolveStats(int(iterations[0]), float(residual[0]))


def _relative_batch(x: np.ndarray, c: Constraints) -> np.ndarray:
    """(F,) largest relative error of the distance equations at (F, 3, n) positions."""
    if not len(c.d):
        return np.zeros(x.shape[0])
    got = np.sqrt(_squares(x[:, :, c.a] - x[:, :, c.b]))
    return np.max(np.abs(got - c.d) / c.d, axis=1)


def _relative(x: np.ndarray, c: Constraints) -> float:
    """Largest relative error of the distance equations at positions x."""
    return float(_relative_batch(np.asarray(x, dtype=float)[None], c)[0])


class CompoundPath:
    """The solved points of one compound step along its whole motion.

    `known(t)` gives (F, 3, n) positions of every vertex for fractions t (F,), the solved ones
    at their naive guess (the caller's seed). The path is continued over a fixed grid from the
    exact start positions; the first step off the start uses the seed to leave the singular flat
    state in the motion's direction.
    """

    def __init__(
        self,
        start: np.ndarray,
        known,
        constraints: Constraints,
        names: dict[int, str],
        end: np.ndarray | None = None,
        grid: int = GRID,
    ):
        self.constraints = constraints
        self.known = known
        self.names = names
        self.grid_t = np.linspace(0.0, 1.0, grid + 1)
        guesses = known(self.grid_t)
        path = np.empty((grid + 1, 3, len(constraints.solved)))
        path[0] = start[:, constraints.solved]
        self.worst = 0.0
        if end is None:
            self._follow(path, guesses, range(1, grid + 1))
        else:
            # The end key is given: it must satisfy the equations, and it is taken as it is
            # (where the end is flat the equations alone may not fix it).
            x = guesses[grid].copy()
            x[:, constraints.solved] = end
            self._check(SolveStats(0, _relative(x, constraints)), 1.0, x)
            path[grid] = end
            self._follow(path, guesses, range(1, grid))
            self._continuous(path, guesses, grid)
        worst = self.worst
        self.path = path
        self.worst_residual = worst

    def _follow(self, path: np.ndarray, guesses: np.ndarray, indices) -> None:
        """Solve the grid points `indices` in order. Each starts from the seed at that point,
        which moves smoothly from one key to the other: where the start (or the end) is flat
        and mirror roots meet, the seed, not the frames before, says which way the paper goes.
        If that lands far from the point before, the extrapolated path is tried instead."""
        c = self.constraints
        indices = list(indices)
        # Every first attempt starts from its own seed: solve them all in one batch.
        first, first_it, first_res = newton_batch(guesses[indices], c)
        prev = before = None
        for n, i in enumerate(indices):
            prev = path[i - 1]
            x, stats = first[n], SolveStats(int(first_it[n]), float(first_res[n]))
            if before is not None and self._jumps(prev, x[:, c.solved], guesses, i):
                y = guesses[i].copy()
                y[:, c.solved] = 2 * prev - before
                y, stats_y = newton(y, c)
                if stats_y.residual <= stats.residual or stats.residual > 1e-10:
                    x, stats = y, stats_y
            self._check(stats, self.grid_t[i], x)
            self.worst = max(self.worst, stats.residual)
            before = prev
            path[i] = x[:, c.solved]

    def _jumps(self, a: np.ndarray, b: np.ndarray, guesses: np.ndarray, i: int) -> bool:
        """A solved point moving between grid points much more than its seed does."""
        c = self.constraints
        seed_move = np.linalg.norm(guesses[i][:, c.solved] - guesses[i - 1][:, c.solved], axis=0)
        move = np.linalg.norm(b - a, axis=0)
        return bool(np.any(move > 3.0 * seed_move + 1e-3 * (1.0 + np.abs(a).max())))

    def _continuous(self, path: np.ndarray, guesses: np.ndarray, grid: int) -> None:
        """Refuse a path that jumps (to a mirror root) anywhere between the keys."""
        c = self.constraints
        for i in range(1, grid + 1):
            if self._jumps(path[i - 1], path[i], guesses, i):
                k = int(np.argmax(np.linalg.norm(path[i] - path[i - 1], axis=0)))
                name = self.names.get(int(c.solved[k]), f"vertex {c.solved[k]}")
                raise SolveError(
                    f"no continuous motion takes {name} from the start to the end of this fold "
                    f"(it would jump at {self.grid_t[i]:.0%} of the step)",
                    subject=name,
                )

    def _check(self, stats: SolveStats, t: float, x: np.ndarray) -> None:
        if stats.residual <= 1e-10:
            return
        c = self.constraints
        diff = x[:, c.a] - x[:, c.b]
        got = np.linalg.norm(diff, axis=0)
        bad = int(np.argmax(np.abs(got - c.d) / c.d))
        s = c.a[bad] if c.a[bad] in set(c.solved.tolist()) else c.b[bad]
        name = self.names.get(int(s), f"vertex {s}")
        eqs = []
        for a, b, d in zip(c.a, c.b, c.d):
            if s in (a, b):
                other = b if a == s else a
                eqs.append(f"|{name.lower()}-{self.names.get(int(other), str(other)).lower()}| = {d:.6g}")
        raise SolveError(
            f"no position of {name} keeps its distances to its neighbours at {t:.0%} of the step "
            f"({', '.join(eqs)}): the keys ask the paper to stretch",
            subject=name,
        )

    def at(self, t: np.ndarray, known_frames: np.ndarray) -> np.ndarray:
        """(F, 3, n) frames with the solved points solved, for fractions t (F,)."""
        out = known_frames.copy()
        c = self.constraints
        t = np.asarray(t, dtype=float)
        polish = []
        for i, ti in enumerate(t):
            g = min(int(np.floor(ti * (len(self.grid_t) - 1) + 1e-12)), len(self.grid_t) - 1)
            if abs(self.grid_t[g] - ti) < 1e-15:
                out[i][:, c.solved] = self.path[g]
                continue
            # Predict by the secant through the grid points around t, then polish.
            g1 = min(g + 1, len(self.grid_t) - 1)
            w = (ti - self.grid_t[g]) / (self.grid_t[g1] - self.grid_t[g])
            out[i][:, c.solved] = (1 - w) * self.path[g] + w * self.path[g1]
            polish.append(i)
        if polish:
            # The frames are independent systems: polish them all in one batch.
            solved, iterations, residual = newton_batch(out[polish], c)
            for n, i in enumerate(polish):
                self._check(SolveStats(int(iterations[n]), float(residual[n])), t[i], solved[n])
                out[i] = solved[n]
        return out
