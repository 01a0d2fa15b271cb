"""The benchmark's scenes: a square sheet triangulated as an n x n grid, folded by the engine.

Each grid cell is split along its anti-diagonal, so the square's diagonal BD runs along triangle
edges and `diag A C` (fold A onto C, the crease BD) folds the sheet without splitting a face:
the scene has exactly 2 n^2 triangles (n = 1, 4, 8, 16, 32 give 2, 32, 128, 512, 2048). Every
face is one triangle. The step's frames turn the A half from flat (0 degrees) to lying on the C
half (180 degrees), so frames have depth, faces turned away, and overlap that the hidden-surface
removal must get right. The view is tilted about x so depth shows as a foreshortened sheet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_repl.display.palette import Palette
from origami_repl.display.projection import View, fit_view
from origami_repl.display.scene import Scene
from origami_repl.paper.folds import FoldSpec, basic_fold
from origami_repl.paper.points import corner_points
from origami_repl.paper.sheet import Sheet
from origami_repl.timeline import scene_for

SIZES = {2: 1, 32: 4, 128: 8, 512: 16, 2048: 32}  # triangles -> grid side n
SHEET = 200.0
VIEW_DEG = -35.0


@dataclass(frozen=True, eq=False)
class BenchScene:
    """One scene size: the mesh, every frame's (3, n) positions, and how to see them."""

    triangles: int
    scene: Scene  # the mesh with the start layers (every frame but the end key)
    end_scene: Scene  # the mesh with the end layers (the end key)
    frames: np.ndarray  # (F, 3, n)
    view: View
    palette: Palette

    def scene_at(self, j: int) -> Scene:
        return self.end_scene if j == len(self.frames) - 1 else self.scene


def grid_sheet(n: int, size: float = SHEET) -> Sheet:
    """A flat square of side `size` as an n x n grid, each cell two triangles (2 n^2 faces)."""
    k = np.arange(n + 1)
    u, v = np.meshgrid(k * size / n, k * size / n, indexing="xy")  # vertex (i, j) at [j, i]
    paper = np.stack([u.ravel(), v.ravel()], axis=1)

    def vid(i: int, j: int) -> int:
        return j * (n + 1) + i

    faces = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
            faces.append((a, b, d))  # counter-clockwise seen from the front (+z)
            faces.append((b, c, d))
    positions = np.vstack([paper.T, np.zeros((1, paper.shape[0]))])
    return Sheet(size=size, paper=paper, positions=positions, faces=tuple(faces),
                 layer=np.zeros(len(faces)))


def build(triangles: int, frames: int = 33) -> BenchScene:
    """The folded grid scene with exactly `triangles` triangles, `frames` frames of the fold."""
    n = SIZES[triangles]
    sheet = grid_sheet(n)
    step = basic_fold(sheet, corner_points(SHEET), FoldSpec("diag", "A", "C"), frames, "diag A C")
    poses = step.all_frames()
    scene = scene_for(step.start, step.start.layer)
    end_scene = scene_for(step.end, step.end.layer)
    if scene.triangles.shape[0] != triangles:
        raise AssertionError(f"grid {n} gave {scene.triangles.shape[0]} triangles, not {triangles}")
    view = fit_view(poses, VIEW_DEG, (SHEET / 2, SHEET / 2, 0.0))
    return BenchScene(triangles, scene, end_scene, poses, view, Palette())
