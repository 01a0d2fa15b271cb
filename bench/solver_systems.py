"""The compound-fold solver's systems for the benchmark, and scipy.optimize.fsolve on them.

The systems are those of the Figs. 6-8 squash (sessions/fig6_squash.ori): at each frame of the
step, G's three distance equations with the driven points where the motion puts them, started
from the prediction the solver itself starts from (the secant between the continuation grid's
solutions). For more solved points the same system is copied side by side, far apart, into one
system of 3k unknowns, so both solvers face k points at once. newton_batch solves every frame
of a step in one call; fsolve (MINPACK's hybrd, given the analytic Jacobian) one frame a call.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.timing import rate
from origami_repl.paper import solver as S

ROOT = Path(__file__).resolve().parent.parent


def squash_systems():
    """(constraints, known(t), path) of the squash step, caught as the session builds it."""
    from origami_repl.language.interpreter import Interpreter

    caught = {}
    original = S.CompoundPath.__init__

    def spy(self, start, known, constraints, names, end=None, grid=S.GRID):
        original(self, start, known, constraints, names, end, grid)
        caught.update(constraints=constraints, known=known, path=self, start=start, names=names,
                      end=end)

    S.CompoundPath.__init__ = spy
    try:
        path = ROOT / "sessions" / "fig6_squash.ori"
        Interpreter(base_dir=path.parent).load_file(path)
    finally:
        S.CompoundPath.__init__ = original
    return caught


def _starts(base, t: np.ndarray) -> np.ndarray:
    """(F, 3, n) frames at fractions t with the solved points at the solver's prediction."""
    c, path = base["constraints"], base["path"]
    x = base["known"](t).copy()
    grid = path.grid_t
    for i, ti in enumerate(t):
        g = min(int(np.floor(ti * (len(grid) - 1) + 1e-12)), len(grid) - 1)
        g1 = min(g + 1, len(grid) - 1)
        w = 0.0 if g1 == g else (ti - grid[g]) / (grid[g1] - grid[g])
        x[i][:, c.solved] = (1 - w) * path.path[g] + w * path.path[g1]
    return x


def batched(base, frames: int, copies: int) -> dict:
    """`frames` frames of the step (fractions off the grid), the system copied `copies` times."""
    c = base["constraints"]
    t = (np.arange(frames) + 0.5) / frames
    x = _starts(base, t)
    n = x.shape[2]
    shift = np.array([1000.0, 0.0, 0.0])[None, :, None]
    big = np.concatenate([x + j * shift for j in range(copies)], axis=2)
    cc = S.Constraints(
        np.concatenate([c.a + j * n for j in range(copies)]),
        np.concatenate([c.b + j * n for j in range(copies)]),
        np.tile(c.d, copies),
        np.concatenate([c.solved + j * n for j in range(copies)]),
    )
    return {"starts": big, "constraints": cc, "frames": frames, "copies": copies}


def time_ours(system: dict, seconds: float) -> float:
    """Microseconds per solved point per frame: every frame in one newton_batch call."""
    items = system["frames"] * system["copies"]
    return 1e6 / rate(lambda: S.newton_batch(system["starts"], system["constraints"]), items,
                       seconds)


def _fsolve_frame(x0: np.ndarray, c: S.Constraints) -> np.ndarray:
    from scipy.optimize import fsolve

    x = x0.copy()
    solved = c.solved
    k = len(solved)
    scale = c.d**2
    col = -np.ones(x.shape[1], dtype=int)
    col[solved] = np.arange(k)
    ca, cb = col[c.a], col[c.b]
    rows = np.arange(len(c.d))

    def residual(z):
        x[:, solved] = z.reshape(k, 3).T
        diff = x[:, c.a] - x[:, c.b]
        return (np.einsum("ij,ij->j", diff, diff) - c.d**2) / scale

    def jacobian(z):
        x[:, solved] = z.reshape(k, 3).T
        diff = (x[:, c.a] - x[:, c.b]) / scale
        jac = np.zeros((len(c.d), 3 * k))
        ma, mb = ca >= 0, cb >= 0
        for axis in range(3):
            jac[rows[ma], 3 * ca[ma] + axis] += 2.0 * diff[axis, ma]
            jac[rows[mb], 3 * cb[mb] + axis] -= 2.0 * diff[axis, mb]
        return jac

    z = fsolve(residual, x0[:, solved].T.ravel(), fprime=jacobian, xtol=1e-13)
    x[:, solved] = z.reshape(k, 3).T
    return x


def time_fsolve(system: dict, seconds: float) -> float:
    """Microseconds per solved point per frame: fsolve called once per frame."""
    starts, c = system["starts"], system["constraints"]
    items = system["frames"] * system["copies"]
    return 1e6 / rate(lambda: [_fsolve_frame(x0, c) for x0 in starts], items, seconds)


def agreement(system: dict) -> float:
    """Largest difference (model units) between the two solvers' solved points."""
    starts, c = system["starts"], system["constraints"]
    ours = S.newton_batch(starts, c)[0][:, :, c.solved]
    theirs = np.stack([_fsolve_frame(x0, c)[:, c.solved] for x0 in starts])
    return float(np.abs(ours - theirs).max())


def path_build(cfg) -> dict:
    """The continuation grid (64 points) from the seeds: CompoundPath's own construction
    against fsolve on the same grid points from the same seeds, one call each."""
    base = squash_systems()
    c, known = base["constraints"], base["known"]
    grid = S.GRID
    guesses = known(np.linspace(0.0, 1.0, grid + 1))

    def ours():
        S.CompoundPath(base["start"], known, c, base["names"], end=base["end"])

    def theirs():
        for i in range(1, grid):
            _fsolve_frame(guesses[i], c)

    points = (grid - 1) * len(c.solved)
    o = [1e6 / rate(ours, points, cfg.seconds) for _ in range(cfg.runs)]
    f = [1e6 / rate(theirs, points, cfg.seconds) for _ in range(cfg.runs)]
    import statistics

    def spread(v):
        return {"median": statistics.median(v), "min": min(v), "max": max(v), "runs": len(v)}

    ours_m, theirs_m = spread(o), spread(f)
    return {"frames": f"path {grid}", "solved_points": len(c.solved),
            "ours_us_per_point_frame": ours_m, "fsolve_us_per_point_frame": theirs_m,
            "x_fsolve": theirs_m["median"] / ours_m["median"],
            "max_difference": float(np.abs(
                base["path"].path[1:grid]
                - np.stack([_fsolve_frame(guesses[i], c)[:, c.solved]
                            for i in range(1, grid)])).max())}
