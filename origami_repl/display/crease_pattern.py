"""The crease pattern: the unfolded sheet with every crease made so far, as books draw it.

Drawn into the frame store like any frame: the paper white (its front side up), the boundary
black, valley creases blue and dashed, mountain creases red with a dash and two dots (the usual
origami diagram convention), senses as seen from the paper's front. Splits that were never
folded are not creases and are not drawn. The two crease colours have different brightness
(levels 4 and 6) so the plain-text preview, which shows brightness, still tells them apart
('+' valley, '#' mountain); lines can be drawn wider for a small terminal preview.
"""

from __future__ import annotations

import numpy as np

from .framestore import SIZE, FrameStore

VALLEY_COLOUR = (0, 0, 4)
MOUNTAIN_COLOUR = (6, 0, 0)
BOUNDARY_COLOUR = (0, 0, 0)
PAPER_COLOUR = (7, 7, 7)
MARGIN = 8

# Dash patterns in screen pixels along the line: (on, off, on, off, ...), repeating.
_DASH = {"V": (6, 3), "M": (7, 2, 1, 2, 1, 2), "B": (1,)}


def _mask(length: np.ndarray, pattern: tuple[int, ...]) -> np.ndarray:
    """bool: which arc lengths fall in an 'on' part of a dash pattern."""
    if len(pattern) == 1:
        return np.ones(length.shape, dtype=bool)
    period = float(sum(pattern))
    s = np.mod(length, period)
    on = np.zeros(length.shape, dtype=bool)
    start = 0.0
    for k, seg in enumerate(pattern):
        if k % 2 == 0:
            on |= (s >= start) & (s < start + seg)
        start += seg
    return on


def render_crease_pattern(paper: np.ndarray, size: float, edges, background=(1, 1, 2), width: int = 1) -> FrameStore:
    """The crease pattern of a sheet of side `size`.

    paper: (n, 2) flat-sheet vertex coordinates; edges: iterable of (i, j, kind) with kind
    'B' (boundary), 'V' or 'M'. The sheet's square frame [0, size]^2 is scaled to fill the
    screen less a margin and the paper (the convex outline of its vertices: the sheet is
    convex) filled white; lines are `width` pixels wide.
    """
    scale = (SIZE - 2 * MARGIN) / size
    levels = np.zeros((SIZE, SIZE, 3), dtype=np.uint8)
    levels[:] = background
    levels[_inside(np.asarray(paper, dtype=float) * scale + MARGIN)] = PAPER_COLOUR
    colour = {"V": VALLEY_COLOUR, "M": MOUNTAIN_COLOUR, "B": BOUNDARY_COLOUR}
    # Creases first, the boundary last so it stays unbroken.
    for kind in ("V", "M", "B"):
        segs = [(i, j) for i, j, k in edges if k == kind]
        if not segs:
            continue
        a = paper[[s[0] for s in segs]] * scale + MARGIN
        b = paper[[s[1] for s in segs]] * scale + MARGIN
        lengths = np.linalg.norm(b - a, axis=1)
        counts = np.maximum(2, np.ceil(lengths * 2).astype(int) + 1)
        seg_id = np.repeat(np.arange(len(segs)), counts)
        t = np.concatenate([np.linspace(0.0, 1.0, c) for c in counts])
        pts = a[seg_id] + (b - a)[seg_id] * t[:, None]
        keep = _mask(t * lengths[seg_id], _DASH[kind])
        x0 = np.floor(pts[keep, 0]).astype(int) - (width - 1) // 2
        y0 = np.floor(pts[keep, 1]).astype(int) - (width - 1) // 2
        for dx in range(width):
            for dy in range(width):
                levels[np.clip(y0 + dy, 0, SIZE - 1), np.clip(x0 + dx, 0, SIZE - 1)] = colour[kind]
    return FrameStore.from_levels(levels)


def _hull(pts: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D points, counter-clockwise (monotone chain)."""
    order = sorted(set(map(tuple, pts.tolist())))
    if len(order) < 3:
        return np.array(order, dtype=float).reshape(-1, 2)

    def half(points):
        out: list[tuple[float, float]] = []
        for p in points:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(order), half(order[::-1])
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def _inside(screen: np.ndarray) -> np.ndarray:
    """(SIZE, SIZE) bool: the pixels whose centres lie in the convex hull of the screen points
    (x = column, y = row), its border included."""
    hull = _hull(screen)
    centres = np.arange(SIZE) + 0.5
    x, y = np.meshgrid(centres, centres)
    keep = np.ones((SIZE, SIZE), dtype=bool)
    if hull.shape[0] < 3:
        return keep & False
    for a, b in zip(hull, np.roll(hull, -1, axis=0)):
        keep &= (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= -1e-9
    return keep


def sheet_crease_edges(sheet) -> list[tuple[int, int, str]]:
    """(i, j, kind) for the boundary and every remembered crease of a sheet."""
    out = []
    for e, fs in sheet.edge_faces.items():
        if len(fs) == 1:
            out.append((e[0], e[1], "B"))
        elif e in sheet.creases:
            out.append((e[0], e[1], sheet.creases[e]))
    return out
