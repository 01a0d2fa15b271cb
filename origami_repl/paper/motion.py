"""Keyframe steps and how any frame of one is computed (the paper's eqs. 1 and 9).

A step holds its start and end states and the motion between them: groups of vertices turning
rigidly about an axis, by an angle that grows uniformly with the frame (eq. 9), plus, for
compound folds, points solved from their distances to their neighbours. Every frame is computed
from the start state directly, never from the frame before, so nothing drifts and any frame can
be asked for on its own. `linear` mode is the plain keyframe method (eq. 1), kept so a user can
see how it shrinks the paper between the keys.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import vec
from .geometry import rotation_matrices
from .sheet import Sheet

CONDITIONAL, LINEAR = "conditional", "linear"
INTERP_MODES = (CONDITIONAL, LINEAR)


@dataclass(frozen=True, eq=False)
class Turn:
    """Vertices `vertices` turn about the line through `origin` along unit `axis`.

    angle: the signed total turn in radians at the step's end (right-handed about `axis`).
    there_and_back: the turn rises to `angle` at mid-step and returns (fold and unfold).
    """

    vertices: np.ndarray
    origin: np.ndarray
    axis: np.ndarray
    angle: float
    there_and_back: bool = False

    def angles(self, t: np.ndarray) -> np.ndarray:
        """(F,) turn angles at step fractions t in [0, 1] (eq. 9: uniform in the frame)."""
        if self.there_and_back:
            return self.angle * (1.0 - np.abs(2.0 * t - 1.0))
        return self.angle * t


# A solver moves some vertices after the turns: (start positions, posed frames (F,3,n), t (F,))
# -> posed frames. Compound folds supply one; basic folds have none.
Solver = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True, eq=False)
class Step:
    """One keyframe step: start state, end state and the motion between.

    kind:   "fold", "flip", "compound", ... (for reports)
    text:   the command that made it, as typed
    frames: images in the step, both keys included (eq. 9's n)
    """

    kind: str
    text: str
    start: Sheet
    end: Sheet
    turns: tuple[Turn, ...]
    frames: int
    solver: Solver | None = None
    info: dict = field(default_factory=dict)
    # For a fold-and-unfold: the layer offsets of the folded state it passes through mid-step.
    mid_layer: np.ndarray | None = None

    def fractions(self, frames: int | None = None) -> np.ndarray:
        n = self.frames if frames is None else frames
        return np.linspace(0.0, 1.0, n)

    def poses(self, t: np.ndarray, mode: str = CONDITIONAL) -> np.ndarray:
        """(F, 3, n) vertex positions at step fractions t (F,), t=0 the start key, t=1 the end."""
        t = np.asarray(t, dtype=float).reshape(-1)
        a = self.start.positions
        if mode == LINEAR:
            b = self.end.positions
            return a[None] + (b - a)[None] * t[:, None, None]
        out = np.repeat(a[None], t.shape[0], axis=0)
        for turn in self.turns:
            r = rotation_matrices(turn.axis, turn.angles(t))  # (F, 3, 3)
            idx = turn.vertices
            rel = out[:, :, idx] - turn.origin[None, :, None]
            out[:, :, idx] = vec.mm(r, rel) + turn.origin[None, :, None]
        if self.solver is not None:
            out = self.solver(a, out, t)
        # The end key is the end state exactly, so consecutive steps share their key frame.
        out[t >= 1.0] = self.end.positions
        out[t <= 0.0] = a
        return out

    def frame(self, j: int, mode: str = CONDITIONAL, frames: int | None = None) -> np.ndarray:
        """(3, n) positions of image j (1-based, 1..frames) of this step."""
        n = self.frames if frames is None else frames
        if not 1 <= j <= n:
            raise IndexError(f"frame {j} is outside 1..{n}")
        return self.poses(np.array([(j - 1) / (n - 1)]), mode)[0]

    def all_frames(self, mode: str = CONDITIONAL, frames: int | None = None) -> np.ndarray:
        """(frames, 3, n): the whole step at once."""
        return self.poses(self.fractions(frames), mode)

    def layer_at(self, t: float) -> np.ndarray:
        """Face layer offsets for drawing at fraction t: the end state's only at the end key.

        Between the keys the moving faces keep their start offsets, which turn with them, so
        their order among themselves stays right; they can only lie on the other faces at a key,
        or, in a fold-and-unfold, where it lies folded mid-step: past a quarter turn the folded
        state's order holds.
        """
        if t >= 1.0:
            return self.end.layer
        if self.mid_layer is not None and any(
            abs(turn.angles(np.array([t]))[0]) > np.pi / 2 for turn in self.turns if turn.there_and_back
        ):
            return self.mid_layer
        return self.start.layer
