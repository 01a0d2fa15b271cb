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

from . import tolerances, vec
from ..errors import SolveError
from .lazy_jit import lazy_kernel
# The damping values are frozen into the compiled Newton as it compiles (tolerances_seen reports
# them; _build_kernel checks them against tolerances.py).
from .tolerances import (DAMPING_FLOOR, DAMPING_GUARD, DAMPING_START, GRID_HIT, GRID_ROUND, JUMP_SLACK, NEWTON_TOL,
                         SEED_JUMP, SOLVED_RESIDUAL)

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
    """(F,) dot products of the rows of (F, m) arrays, each summed left to right (vec.dot)."""
    return vec.dot(u, v)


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
    # the compiled Newton's blocks: groups of solved points that share equations
    comp_start: np.ndarray  # (groups + 1,) into comp_members
    comp_members: np.ndarray  # solved indices, group by group
    comp_of: np.ndarray  # (k,) group of each solved index
    local: np.ndarray  # (n,) a solved vertex's place in its group, -1 for known vertices
    row_start: np.ndarray  # (groups + 1,) into rows
    rows: np.ndarray  # the equations touching each group, group by group
    block_off: np.ndarray  # (groups + 1,) offsets of the (3 size)^2 blocks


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
    # groups: solved points joined by an equation between two of them (union-find)
    parent = list(range(k))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in zip(ca.tolist(), cb.tolist()):
        if i >= 0 and j >= 0:
            parent[root(i)] = root(j)
    roots = [root(i) for i in range(k)]
    order = sorted(set(roots), key=roots.index)
    comp_of = np.array([order.index(r) for r in roots], dtype=np.int64)
    members = [[i for i in range(k) if comp_of[i] == q] for q in range(len(order))]
    local = -np.ones(n, dtype=np.int64)
    for group in members:
        for place, i in enumerate(group):
            local[c.solved[i]] = place
    group_rows = [[] for _ in order]
    for j in range(m):
        i = ca[j] if ca[j] >= 0 else cb[j]
        if i >= 0:
            group_rows[comp_of[i]].append(j)
    sizes = [9 * len(group) ** 2 for group in members]
    plan = _Plan(
        k, m,
        a_rows, a_rows[None] * (3 * k) + 3 * ca[ca >= 0][None] + axes,
        b_rows, b_rows[None] * (3 * k) + 3 * cb[cb >= 0][None] + axes,
        np.eye(3 * k),
        np.cumsum([0] + [len(g) for g in members]).astype(np.int64),
        np.array([i for g in members for i in g], dtype=np.int64),
        comp_of,
        local,
        np.cumsum([0] + [len(r) for r in group_rows]).astype(np.int64),
        np.array([j for r in group_rows for j in r], dtype=np.int64),
        np.cumsum([0] + sizes).astype(np.int64),
    )
    if len(_plans) > 64:
        _plans.clear()
    _plans[id(c)] = (c, plan)
    return plan


def _build_kernel(njit):
    """The Newton kernels compiled (or loaded from numba's cache beside this file): plain
    module functions, the helpers first (bound to the module globals _solve_blocks calls them
    through: numba freezes a global when it compiles the function that names it)."""
    global tolerances_seen
    compile_ = njit(cache=True, nogil=True, error_model="numpy")
    globals().update({name + "_jit": compile_(globals()[name]) for name in _KERNEL_HELPERS})
    tolerances_seen = compile_(_tolerances_seen)
    if tolerances_seen() != tolerances.kernel_tolerances():
        # numba's cache keys on this file, not on tolerances.py: the numpy Newton stays.
        raise RuntimeError("the compiled Newton was built with other tolerances than tolerances.py (a stale "
                           "cache in origami_repl/paper/__pycache__: delete its solver.*.nbi and *.nbc files)")
    return compile_(_solve_blocks)


def _tolerances_seen():
    """The tolerances as the compiled Newton has them (tolerances.KERNEL_TOLERANCES' order)."""
    return (DAMPING_START, DAMPING_FLOOR, DAMPING_GUARD)


tolerances_seen = None  # _tolerances_seen compiled along with the kernel


_compiled = lazy_kernel(_build_kernel, "The compiled Newton (numba), or None.")
# The helpers of _solve_blocks, each compiled into the global NAME_jit that it calls.
_KERNEL_HELPERS = ("_gauss", "_residuals", "_add_row", "_assemble", "_trace", "_block_steps", "_try_step")
_gauss_jit = _residuals_jit = _add_row_jit = _assemble_jit = _trace_jit = _block_steps_jit = _try_step_jit = None


def _gauss(A, n, rhs):
    """Solve the (n, n) row-major A z = rhs in place (rhs becomes z): Gaussian elimination
    with partial pivoting, as LAPACK's dgesv chooses its pivots."""
    for col in range(n):
        piv = col
        best = abs(A[col * n + col])
        for i in range(col + 1, n):
            v = abs(A[i * n + col])
            if v > best:
                best = v
                piv = i
        if piv != col:
            for j in range(n):
                t = A[col * n + j]
                A[col * n + j] = A[piv * n + j]
                A[piv * n + j] = t
            t = rhs[col]
            rhs[col] = rhs[piv]
            rhs[piv] = t
        p = A[col * n + col]
        if p == 0.0:
            return False  # singular: vec.solve would raise; the caller falls back
        for i in range(col + 1, n):
            l = A[i * n + col] / p
            if l != 0.0:
                for j in range(col + 1, n):
                    A[i * n + j] -= l * A[col * n + j]
                rhs[i] -= l * rhs[col]
    for i in range(n - 1, -1, -1):
        t = rhs[i]
        for j in range(i + 1, n):
            t -= A[i * n + j] * rhs[j]
        rhs[i] = t / A[i * n + i]
    return True


def _residuals(pos, a, b, scale, r):
    """r[j] = the relative error of equation j at positions pos (3, n): (|x_a - x_b|^2 - d^2) / d^2."""
    for j in range(a.shape[0]):
        u0 = pos[0, a[j]] - pos[0, b[j]]
        u1 = pos[1, a[j]] - pos[1, b[j]]
        u2 = pos[2, a[j]] - pos[2, b[j]]
        r[j] = ((u0 * u0 + u1 * u1) + u2 * u2 - scale[j]) / scale[j]


def _assemble(pos, a, b, scale, r, comp_start, comp_members, local, row_start, rows, block_off, diff, work, g):
    """Each group's block of J^T J into work (at block_off[q], row-major) and g = J^T r, from
    its rows' nonzeros only, summed in the order of the equations."""
    groups = comp_start.shape[0] - 1
    for j in range(a.shape[0]):
        for ax in range(3):
            diff[ax, j] = (pos[ax, a[j]] - pos[ax, b[j]]) / scale[j]
    for i in range(block_off[groups]):
        work[i] = 0.0
    for i in range(g.shape[0]):
        g[i] = 0.0
    for q in range(groups):
        size = 3 * (comp_start[q + 1] - comp_start[q])
        base = block_off[q]
        for t in range(row_start[q], row_start[q + 1]):
            j = rows[t]
            _add_row_jit(j, local[a[j]], local[b[j]], comp_members[comp_start[q]:], base, size, diff, r, work, g)


def _add_row(j, la, lb, members, base, size, diff, r, work, g):
    """Equation j's part of its group's block (at work[base], size x size) and of g: la, lb
    the local numbers of its two points in the group (-1: a known point), members the
    group's solved points."""
    for p1 in range(2):
        l1 = la if p1 == 0 else lb
        if l1 < 0:
            continue
        s1 = 2.0 if p1 == 0 else -2.0
        for ax1 in range(3):
            v1 = s1 * diff[ax1, j] + 0.0
            row = 3 * l1 + ax1
            for p2 in range(2):
                l2 = la if p2 == 0 else lb
                if l2 < 0:
                    continue
                s2 = 2.0 if p2 == 0 else -2.0
                for ax2 in range(3):
                    v2 = s2 * diff[ax2, j] + 0.0
                    work[base + row * size + 3 * l2 + ax2] += v1 * v2
            gi = 3 * members[l1] + ax1
            g[gi] += v1 * r[j]


def _trace(work, solved, comp_of, comp_start, local, block_off):
    """The trace of J^T J: the blocks' diagonals summed in order of the unknowns, as newton_batch."""
    trace = 0.0
    for i in range(3 * solved.shape[0]):
        q = comp_of[i // 3]
        size = 3 * (comp_start[q + 1] - comp_start[q])
        li = 3 * local[solved[i // 3]] + i % 3
        trace += work[block_off[q] + li * size + li]
    return trace


def _block_steps(work, g, damp, comp_start, comp_members, block_off, rhs_buf, step):
    """The Newton step: each block, damped on its diagonal, solved for -g's part by _gauss;
    False on a singular block."""
    for q in range(comp_start.shape[0] - 1):
        size = 3 * (comp_start[q + 1] - comp_start[q])
        base = block_off[q]
        rhs = rhs_buf[:size]
        for l in range(size // 3):
            for ax in range(3):
                rhs[3 * l + ax] = -g[3 * comp_members[comp_start[q] + l] + ax]
        for i in range(size):
            work[base + i * size + i] += damp
        if not _gauss_jit(work[base:base + size * size], size, rhs):
            return False
        for l in range(size // 3):
            for ax in range(3):
                step[3 * comp_members[comp_start[q] + l] + ax] = rhs[3 * l + ax]
    return True


def _try_step(pos, step, solved, a, b, scale, trial, r, r_new):
    """Take the step into pos (3, n) and r if it lowers the sum of squared residuals; whether it did."""
    for ax in range(3):
        for v in range(pos.shape[1]):
            trial[ax, v] = pos[ax, v]
    for i in range(solved.shape[0]):
        for ax in range(3):
            trial[ax, solved[i]] += step[3 * i + ax]
    _residuals_jit(trial, a, b, scale, r_new)
    s_new = 0.0
    s_old = 0.0
    for j in range(a.shape[0]):
        s_new += r_new[j] * r_new[j]
        s_old += r[j] * r[j]
    if not s_new < s_old:
        return False
    for i in range(solved.shape[0]):
        for ax in range(3):
            pos[ax, solved[i]] = trial[ax, solved[i]]
    for j in range(a.shape[0]):
        r[j] = r_new[j]
    return True


def _solve_blocks(x, a, b, d, solved, comp_start, comp_members, comp_of, local, row_start,
                 rows, block_off, tol, max_iter, iterations):
    """newton_batch's iteration for every system of x (F, 3, n), in place.

    The normal equations J^T J + damp I are block diagonal over the groups of solved
    points that share equations (comp_members[comp_start[g]:comp_start[g+1]], rows the
    equations touching each group): every block is assembled from its rows' nonzeros only
    (_assemble) and solved by Gaussian elimination with partial pivoting (_block_steps).
    Damping, acceptance (_try_step) and stopping are as in newton_batch, for the whole system.
    """
    F = x.shape[0]
    m = d.shape[0]
    k = solved.shape[0]
    groups = comp_start.shape[0] - 1
    scale = np.empty(m)
    for j in range(m):
        scale[j] = d[j] * d[j]
    r = np.empty(m)
    r_new = np.empty(m)
    diff = np.empty((3, m))
    work = np.empty(block_off[groups])
    g = np.empty(3 * k)
    step = np.empty(3 * k)
    trial = np.empty((3, x.shape[2]))
    rhs_buf = np.empty(3 * k)
    for f in range(F):
        pos = x[f]
        _residuals_jit(pos, a, b, scale, r)
        lam = DAMPING_START
        iterations[f] = 0
        for it in range(1, max_iter + 1):
            _assemble_jit(pos, a, b, scale, r, comp_start, comp_members, local, row_start, rows, block_off, diff, work, g)
            trace = _trace_jit(work, solved, comp_of, comp_start, local, block_off)
            damp = lam * (trace / (3 * k) + DAMPING_GUARD)
            if not _block_steps_jit(work, g, damp, comp_start, comp_members, block_off, rhs_buf, step):
                return False
            if _try_step_jit(pos, step, solved, a, b, scale, trial, r, r_new):
                lam = max(lam * 0.1, DAMPING_FLOOR)
            else:
                lam = lam * 10.0
            iterations[f] = it
            worst = 0.0
            for j in range(m):
                worst = max(worst, abs(r[j]))
            if worst < tol:
                break
    return True


def newton_batch(x: np.ndarray, c: Constraints,
                 tol: float = NEWTON_TOL) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`newton` for F independent systems at once: (F, 3, n) starts -> (F, 3, n) solutions,
    iterations (F,), residuals (F,) (largest relative distance error, as SolveStats).

    Each system runs exactly the iteration `newton` describes, with its own damping, and stops
    on its own; every step is elementwise (vec's fixed-order sums and elimination), so a system's
    result does not depend on which others share its batch (a frame asked alone is the same
    frame asked with the whole step).
    """
    x = np.array(x, dtype=float)
    F = x.shape[0]
    plan = _plan(c, x.shape[2])
    kernel = _compiled() if plan.k and plan.m else None
    if kernel is not None:
        start = x.copy()
        iterations = np.zeros(F, dtype=np.int64)
        a, b, d, solved = _int_arrays(c)
        if kernel(x, a, b, d, solved, plan.comp_start, plan.comp_members, plan.comp_of,
                  plan.local, plan.row_start, plan.rows, plan.block_off, float(tol), MAX_ITER,
                  iterations):
            return x, iterations.astype(int), _relative_batch(x, c)
        x = start  # a singular block: numpy's solve says what happens
    k, m = plan.k, plan.m
    scale = c.d**2
    lam = np.full(F, DAMPING_START)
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
        # J^T J and J^T r summed over the equations in order (vec: no BLAS), as the compiled
        # Newton accumulates its blocks; the zeros between add nothing.
        jtj = vec.matmul(jt, jac)
        g = vec.matvec(jt, ra)
        trace = jtj[:, 0, 0].copy()
        for i in range(1, 3 * k):  # the diagonal summed in order, elementwise
            trace += jtj[:, i, i]
        damp = la * (trace / (3 * k) + DAMPING_GUARD)
        # _gauss's elimination (vec.solve takes its steps in its order): on the block diagonal
        # J^T J it does what _gauss does block by block, so both paths give the same step.
        step = vec.solve(jtj + damp[:, None, None] * plan.eye, -g)
        trial = xa.copy()
        trial[:, :, c.solved] += step.reshape(A, k, 3).transpose(0, 2, 1)
        r_new = _residual(trial, c) / scale
        better = _batch_dot(r_new, r_new) < _batch_dot(ra, ra)
        x[act[better]] = trial[better]
        r[act[better]] = r_new[better]
        lam[act] = np.where(better, np.maximum(la * 0.1, DAMPING_FLOOR), la * 10.0)
        iterations[act] = it
        done[act] = np.abs(r[act]).max(axis=1) < tol
    return x, iterations, _relative_batch(x, c)


_typed: dict[int, tuple] = {}


def _int_arrays(c: Constraints) -> tuple:
    """c's arrays as the compiled Newton takes them (int64, float64, contiguous), per c."""
    got = _typed.get(id(c))
    if got is not None and got[0] is c:
        return got[1]
    arrays = (np.ascontiguousarray(c.a, dtype=np.int64), np.ascontiguousarray(c.b, dtype=np.int64),
              np.ascontiguousarray(c.d, dtype=float),
              np.ascontiguousarray(c.solved, dtype=np.int64))
    if len(_typed) > 64:
        _typed.clear()
    _typed[id(c)] = (c, arrays)
    return arrays


def newton(x: np.ndarray, c: Constraints, tol: float = NEWTON_TOL) -> tuple[np.ndarray, SolveStats]:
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
        # The loop below replaces a first attempt only after a jump; find the first jump among
        # the first attempts all at once, take every attempt before it as the loop would, and
        # run the loop from there (usually there is none).
        solved = first[:, :, c.solved]
        start = 0
        if len(indices) > 1:
            idx = np.asarray(indices)
            jumps = self._jumps_batch(solved[:-1], solved[1:], guesses, idx[1:])
            start = int(np.argmax(jumps)) + 1 if jumps.any() else len(indices)
            for n in range(start - 1):
                i = indices[n]
                self._check(SolveStats(int(first_it[n]), float(first_res[n])), self.grid_t[i],
                            first[n])
                self.worst = max(self.worst, float(first_res[n]))
                path[i] = solved[n]
            start = max(start - 1, 0)
        prev = before = None
        if start > 0:  # the loop's `before` when it reaches n = start
            before = path[indices[start] - 2]
        for n in range(start, len(indices)):
            i = indices[n]
            prev = path[i - 1]
            x, stats = first[n], SolveStats(int(first_it[n]), float(first_res[n]))
            if before is not None and self._jumps(prev, x[:, c.solved], guesses, i):
                y = guesses[i].copy()
                y[:, c.solved] = 2 * prev - before
                y, stats_y = newton(y, c)
                if stats_y.residual <= stats.residual or stats.residual > SOLVED_RESIDUAL:
                    x, stats = y, stats_y
            self._check(stats, self.grid_t[i], x)
            self.worst = max(self.worst, stats.residual)
            before = prev
            path[i] = x[:, c.solved]

    def _jumps(self, a: np.ndarray, b: np.ndarray, guesses: np.ndarray, i: int) -> bool:
        """A solved point moving between grid points much more than its seed does."""
        c = self.constraints
        seed_move = vec.lnorm(guesses[i][:, c.solved] - guesses[i - 1][:, c.solved], axis=0)
        move = vec.lnorm(b - a, axis=0)
        return bool(np.any(move > SEED_JUMP * seed_move + JUMP_SLACK * (1.0 + np.abs(a).max())))

    def _jumps_batch(self, a: np.ndarray, b: np.ndarray, guesses: np.ndarray,
                     idx: np.ndarray) -> np.ndarray:
        """`_jumps(a[n], b[n], guesses, idx[n])` for every n at once: (N,) bool."""
        c = self.constraints
        seeds = guesses[:, :, c.solved]
        seed_move = vec.lnorm(seeds[idx] - seeds[idx - 1], axis=1)
        move = vec.lnorm(b - a, axis=1)
        slack = JUMP_SLACK * (1.0 + np.abs(a).max(axis=(1, 2)))
        return np.any(move > SEED_JUMP * seed_move + slack[:, None], axis=1)

    def _continuous(self, path: np.ndarray, guesses: np.ndarray, grid: int) -> None:
        """Refuse a path that jumps (to a mirror root) anywhere between the keys."""
        c = self.constraints
        idx = np.arange(1, grid + 1)
        jumps = self._jumps_batch(path[:-1], path[1:], guesses, idx)
        for i in idx[jumps][:1].tolist():
            if self._jumps(path[i - 1], path[i], guesses, i):
                k = int(np.argmax(vec.lnorm(path[i] - path[i - 1], axis=0)))
                name = self.names.get(int(c.solved[k]), f"vertex {c.solved[k]}")
                raise SolveError(
                    f"no continuous motion takes {name} from the start to the end of this fold "
                    f"(it would jump at {self.grid_t[i]:.0%} of the step)",
                    subject=name,
                )

    def _check(self, stats: SolveStats, t: float, x: np.ndarray) -> None:
        if stats.residual <= SOLVED_RESIDUAL:
            return
        c = self.constraints
        diff = x[:, c.a] - x[:, c.b]
        got = vec.lnorm(diff, axis=0)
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
            g = min(int(np.floor(ti * (len(self.grid_t) - 1) + GRID_ROUND)), len(self.grid_t) - 1)
            if abs(self.grid_t[g] - ti) < GRID_HIT:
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
