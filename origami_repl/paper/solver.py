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


def _residual(x: np.ndarray, c: Constraints) -> np.ndarray:
    diff = x[:, c.a] - x[:, c.b]
    return np.einsum("ij,ij->j", diff, diff) - c.d**2


def newton(x: np.ndarray, c: Constraints, tol: float = 1e-13) -> tuple[np.ndarray, SolveStats]:
    """Solve the solved columns of (3, n) positions `x` in place of a copy; others are known.

    Levenberg-Marquardt damped Gauss-Newton on r_j = |x_a - x_b|^2 - d^2, with the damping
    shrinking as it converges, so the iteration is Newton's (quadratic) near a regular root.
    """
    x = x.copy()
    k = len(c.solved)
    col = -np.ones(x.shape[1], dtype=int)
    col[c.solved] = np.arange(k)
    ca, cb = col[c.a], col[c.b]
    scale = c.d**2
    lam = 1e-6
    r = _residual(x, c) / scale
    for it in range(1, MAX_ITER + 1):
        diff = (x[:, c.a] - x[:, c.b]) / scale  # (3, m)
        jac = np.zeros((len(c.d), 3 * k))
        rows = np.arange(len(c.d))
        for sgn, cc in ((2.0, ca), (-2.0, cb)):
            m = cc >= 0
            for axis in range(3):
                np.add.at(jac, (rows[m], 3 * cc[m] + axis), sgn * diff[axis, m])
        jtj = jac.T @ jac
        g = jac.T @ r
        step = np.linalg.solve(jtj + lam * (np.trace(jtj) / (3 * k) + 1e-30) * np.eye(3 * k), -g)
        trial = x.copy()
        trial[:, c.solved] += step.reshape(k, 3).T
        r_new = _residual(trial, c) / scale
        if np.linalg.norm(r_new) < np.linalg.norm(r):
            x, r = trial, r_new
            lam = max(lam * 0.1, 1e-15)
        else:
            lam *= 10.0
        if np.max(np.abs(r)) < tol:
            break
    return x, SolveStats(it, _relative(x, c))


def _relative(x: np.ndarray, c: Constraints) -> float:
    """Largest relative error of the distance equations at positions x."""
    if not len(c.d):
        return 0.0
    got = np.linalg.norm(x[:, c.a] - x[:, c.b], axis=0)
    return float(np.max(np.abs(got - c.d) / c.d))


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
        prev = before = None
        for i in indices:
            prev = path[i - 1]
            x, stats = newton(guesses[i].copy(), c)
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
        for i, ti in enumerate(np.asarray(t, dtype=float)):
            g = min(int(np.floor(ti * (len(self.grid_t) - 1) + 1e-12)), len(self.grid_t) - 1)
            if abs(self.grid_t[g] - ti) < 1e-15:
                out[i][:, c.solved] = self.path[g]
                continue
            # Predict by the secant through the grid points around t, then polish.
            g1 = min(g + 1, len(self.grid_t) - 1)
            w = (ti - self.grid_t[g]) / (self.grid_t[g1] - self.grid_t[g])
            x = out[i].copy()
            x[:, c.solved] = (1 - w) * self.path[g] + w * self.path[g1]
            x, stats = newton(x, c)
            self._check(stats, ti, x)
            out[i] = x
        return out
