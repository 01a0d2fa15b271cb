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
from origami_repl.display.projection import SUBPIXEL, project, snap
from origami_repl.display.scene import Scene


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
    # on the snapped coordinates (projection.snap), as the raster sees them; the clipped ends
    # are snapped again, so from here on it is integers: a sheet standing on edge halfway
    # between two columns (a flip about the model's centre, X = k + 0.5 give or take rounding)
    # is on the grid exactly, whatever the rounding was
    S = float(SUBPIXEL)
    xs, ys = snap(X) / S, snap(Y) / S
    xa, ya, xb, yb = _clipped(xs[ends[:, 0]], ys[ends[:, 0]], xs[ends[:, 1]], ys[ends[:, 1]])
    if xa.size == 0:
        return mask
    xa, ya, xb, yb = snap(xa), snap(ya), snap(xb), snap(yb)  # units of 1/SUBPIXEL pixel
    dx, dy = xb - xa, yb - ya
    steps = 2 * np.maximum(np.abs(dx), np.abs(dy)) // SUBPIXEL + 2  # at least two a pixel
    owner = np.repeat(np.arange(steps.size), steps)
    i = np.arange(owner.size) - np.repeat(np.cumsum(steps) - steps, steps)
    n = steps[owner] - 1
    # the points a + i (b - a) / n, rounded down to the grid, then the nearest pixel centre,
    # halves rounded up: exact integers (|i (b - a)| < 2^40 on the clipped screen)
    px = xa[owner] + (i * dx[owner]) // n
    py = ya[owner] + (i * dy[owner]) // n
    col = (px + SUBPIXEL // 2) // SUBPIXEL
    row = (py + SUBPIXEL // 2) // SUBPIXEL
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
