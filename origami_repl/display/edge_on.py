"""A model seen exactly edge-on, drawn as the line of its edges instead of nothing.

Faces are drawn by their area (section 5): a flat model whose plane holds the line of sight
covers no pixel at all. The middle frame of every `flip` is such a frame (the model stands on
its edge halfway through turning over), so every animation that turns its model over blinked
to an empty screen there. Paper has an edge: when a frame would show nothing although the model
is on the screen, its triangles' edges are drawn instead, a line across the model's extent as a
sheet seen from the side looks: in the paper's colour that stands out more against the
background (kami's white side on the default dark blue; the outline black would barely show).
Frames that show anything at all are left exactly as the renderer made them.
"""

from __future__ import annotations

import numpy as np

from origami_repl.display.framestore import SIZE, FrameStore
from origami_repl.display.projection import project
from origami_repl.display.scene import Scene

HALF = 0.5 + 1e-6  # screen units: far below a pixel, far above the rounding of a turned model


def edge_pixels(scene: Scene, positions: np.ndarray, view) -> np.ndarray:
    """bool (256, 256) [Y-1, X-1]: the pixels whose centres lie nearest the screen segments of
    the scene's triangle edges, sampled at least twice a pixel along each."""
    with np.errstate(over="ignore", invalid="ignore"):  # such ends are left out below
        X, Y, _ = project(positions, view)
    tri = np.asarray(scene.triangles, dtype=np.int64).reshape(-1, 3)
    ends = np.unique(np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1), axis=0)
    mask = np.zeros((SIZE, SIZE), dtype=bool)
    if ends.size == 0:
        return mask
    # (an end scaled past the largest float has no place on the screen: its edges are left out)
    finite = np.isfinite(X[ends[:, 0]] + Y[ends[:, 0]] + X[ends[:, 1]] + Y[ends[:, 1]])
    ends = ends[finite]
    xa, ya, xb, yb = _clipped(X[ends[:, 0]], Y[ends[:, 0]], X[ends[:, 1]], Y[ends[:, 1]])
    if xa.size == 0:
        return mask
    steps = np.ceil(2 * np.maximum(np.abs(xb - xa), np.abs(yb - ya))).astype(np.int64) + 1
    owner = np.repeat(np.arange(steps.size), steps)
    t = (np.arange(owner.size) - np.repeat(np.cumsum(steps) - steps, steps)) / np.maximum(steps[owner] - 1, 1)
    # The nearest pixel centre, halves rounded up, and a hair more: a sheet standing on edge
    # halfway between two columns (a flip about the model's centre) is at X = k + 0.5 give or
    # take rounding, which would pick the column left or right of it point by point
    col = np.floor(xa[owner] + t * (xb - xa)[owner] + HALF).astype(np.int64)
    row = np.floor(ya[owner] + t * (yb - ya)[owner] + HALF).astype(np.int64)
    on = (col >= 1) & (col <= SIZE) & (row >= 1) & (row <= SIZE)
    mask[row[on] - 1, col[on] - 1] = True
    return mask


def _clipped(xa, ya, xb, yb, low: float = 0.0, high: float = SIZE + 1.0):
    """The parts of the segments a -> b inside the square low..high (Liang-Barsky), the
    segments missing it dropped: an edge far off the screen would need millions of samples."""
    t0, t1 = np.zeros(xa.shape), np.ones(xa.shape)
    for a, b in ((xa, xb), (ya, yb)):
        d = b - a
        with np.errstate(divide="ignore", invalid="ignore"):
            ta, tb = (low - a) / d, (high - a) / d
        flat = d == 0
        inside = (a >= low) & (a <= high)
        t0 = np.maximum(t0, np.where(flat, np.where(inside, 0.0, np.inf), np.minimum(ta, tb)))
        t1 = np.minimum(t1, np.where(flat, np.where(inside, 1.0, -np.inf), np.maximum(ta, tb)))
    keep = t0 <= t1
    xa, ya, dx, dy, t0, t1 = xa[keep], ya[keep], (xb - xa)[keep], (yb - ya)[keep], t0[keep], t1[keep]
    return xa + t0 * dx, ya + t0 * dy, xa + t1 * dx, ya + t1 * dy


def edge_colour(palette) -> tuple[int, int, int]:
    """The paper side's colour farther from the background (levels summed; the back on a tie)."""
    background = np.array(palette.background)
    far = lambda c: int(np.abs(np.array(c) - background).sum())
    return palette.back if far(palette.back) >= far(palette.front) else palette.front


def edge_on_frame(scene: Scene, positions: np.ndarray, view, palette) -> FrameStore | None:
    """The frame of a model that covers no pixel drawn as the line of its edges (edge_colour on
    the background), or None when not even its edges reach the screen."""
    mask = edge_pixels(scene, positions, view)
    if not mask.any():
        return None
    table = np.array([palette.background, edge_colour(palette)])
    return FrameStore.from_indexed(table, mask.astype(np.int64))
