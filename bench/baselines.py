"""The two renderers the benchmark compares with, drawing the very frames origami-repl draws.

Both get each frame's screen coordinates, depths and face colours worked out beforehand (by
origami-repl's own projection and shading), so what is timed is their drawing alone:

- matplotlib mplot3d: one reused Agg figure of 256 x 256 pixels, orthographic, looking down the
  screen's z axis; a Poly3DCollection whose vertices and colours are replaced every frame, drawn
  with canvas.draw() (draw-only rate), and saved as PNG (draw + encode). Its hidden surfaces are
  the painter's algorithm by mean depth.
- Pillow: ImageDraw polygons on a 256 x 256 RGB image in painter's order (triangles sorted by
  mean depth, farthest first), each with a 1-pixel outline.
"""

from __future__ import annotations

import io

import numpy as np

from origami_repl.display.framestore import LEVEL_TO_BYTE, SIZE
from origami_repl.display.palette import shade_array
from origami_repl.display.projection import project_faces


def frame_data(bench_scene):
    """Per frame: (verts (t, 3, 3) screen X, Y, depth; colours (t, 3) uint8 24-bit)."""
    s = bench_scene
    out = []
    for j, positions in enumerate(s.frames):
        scene = s.scene_at(j)
        faces = project_faces(scene, positions, s.view)
        tri = np.asarray(scene.triangles)
        verts = np.stack([faces.X[tri], faces.Y[tri], faces.depth[tri]], axis=-1)
        side = np.where(faces.front_facing[:, None], s.palette.front, s.palette.back)
        levels = shade_array(side, faces.brightness)[np.asarray(scene.triangle_face)]
        out.append((verts, LEVEL_TO_BYTE[levels]))
    return out


class MatplotlibRenderer:
    def __init__(self, bench_scene):
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        self.data = frame_data(bench_scene)
        self.fig = Figure(figsize=(SIZE / 100, SIZE / 100), dpi=100)
        self.canvas = FigureCanvasAgg(self.fig)
        ax = self.fig.add_axes((0, 0, 1, 1), projection="3d", proj_type="ortho")
        ax.set_axis_off()
        ax.view_init(elev=90, azim=-90)  # look down -z: screen X right, Y up
        depth = np.concatenate([v[..., 2].ravel() for v, _ in self.data])
        ax.set_xlim(1, SIZE)
        ax.set_ylim(1, SIZE)
        ax.set_zlim(depth.min() - 1, depth.max() + 1)
        self.collection = Poly3DCollection([], edgecolor="black", linewidth=0.5)
        ax.add_collection3d(self.collection)
        self.ax = ax
        bg = np.asarray(bench_scene.palette.background)
        self.fig.set_facecolor(LEVEL_TO_BYTE[bg] / 255)

    def _frame(self, j: int) -> None:
        verts, colours = self.data[j]
        self.collection.set_verts(verts)
        self.collection.set_facecolor(colours / 255.0)

    def draw_all(self) -> None:
        for j in range(len(self.data)):
            self._frame(j)
            self.canvas.draw()

    def png_all(self) -> None:
        for j in range(len(self.data)):
            self._frame(j)
            self.fig.savefig(io.BytesIO(), format="png", dpi=100)

    def close(self) -> None:
        self.fig.clear()


class PillowPainter:
    def __init__(self, bench_scene):
        self.background = tuple(int(v) for v in LEVEL_TO_BYTE[np.asarray(
            bench_scene.palette.background)])
        self.frames = []
        for verts, colours in frame_data(bench_scene):
            order = np.argsort(verts[..., 2].mean(axis=1), kind="stable")  # farthest first
            polys = [[(float(x) - 1, SIZE - float(y)) for x, y in verts[t, :, :2]] for t in order]
            fills = [tuple(int(c) for c in colours[t]) for t in order]
            self.frames.append(list(zip(polys, fills)))

    def draw_all(self) -> None:
        from PIL import Image, ImageDraw

        for polys in self.frames:
            image = Image.new("RGB", (SIZE, SIZE), self.background)
            draw = ImageDraw.Draw(image)
            for poly, fill in polys:
                draw.polygon(poly, fill=fill, outline=(0, 0, 0))
