"""One frame of the model drawn into a FrameStore: project, shade, hide, outline (section 5).

Hidden surfaces use a z-buffer over the faces (section 5.5). Faces that lie in one plane (paper
folded flat) tie in depth; the tie is broken by each face's layer along its own front normal:
the nearer is the one with the larger

    face_layer[f] * n_z(f)

with n_z the z component of the face's current unit front normal (+z points at the viewer), so
turning the whole stack over reverses the order, as it does with real paper. Depths are
compared as integers (each face's plane quantised, projection.face_planes), so coplanar faces tie
exactly, and the layer term is an integer rank below the depth (raster.layer_ranks: for
coplanar faces, whose |n_z| is the same, the order of layer * sign(n_z)); it was LAYER_EPS *
layer * n_z added to a float depth, which rounding could swamp. Each pixel shows its face's
visible side (front if front-facing, section 5.3) at the face's brightness (5.4).

A frame no face covers although the model is on the screen is the model seen exactly edge-on
(the middle of a turn-over): it is drawn as the line of its edges (edge_on.py), not as nothing.

`render` and `render_ids` run the compiled kernels when they are there (display/fast.py);
`render_reference` and `render_ids_reference` are the numpy code the kernels repeat, and give
the same frame store bit for bit.
"""

from __future__ import annotations

import numpy as np

from origami_repl.display import fast
from origami_repl.display.edge_on import edge_on_frame
from origami_repl.display.framestore import FrameStore
from origami_repl.display.outline import outline_masks
from origami_repl.display.palette import Palette, shade_array
from origami_repl.display.projection import ProjectedFaces, View, project_faces
from origami_repl.display.raster import layer_ranks, rasterise
from origami_repl.display.scene import Scene

# A crease drawn in the face's own colour is this many brightness levels darker.
CREASE_DARKER = 2


def _visible_faces(scene: Scene, positions: np.ndarray,
                   view: View) -> tuple[ProjectedFaces, np.ndarray, np.ndarray]:
    faces = project_faces(scene, positions, view)
    pos, neg = layer_ranks(scene.face_layer)
    rank = np.where(faces.side > 0, pos, neg)  # (f,) see raster.layer_ranks
    tri_face = np.asarray(scene.triangle_face, dtype=np.int64)
    drawn = np.where(faces.side[tri_face] != 0, tri_face, -1)  # edge-on faces cover nothing
    ids, keys = rasterise(faces.Xi, faces.Yi, scene.triangles, drawn, faces.plane[tri_face],
                          rank[tri_face])
    return faces, ids, keys


def render_ids(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """(256, 256) int face id visible at each pixel, -1 for background, indexed [Y-1, X-1]."""
    if fast.kernels() is not None:
        fast.draw_frame(scene, positions, view, Palette(), False)
        return fast.frame_buffers()[0]
    return render_ids_reference(scene, positions, view)


def render_ids_reference(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """`render_ids` in numpy alone."""
    return _visible_faces(scene, positions, view)[1]


def render(scene: Scene, positions: np.ndarray, view: View, palette: Palette = Palette(),
           outlines: bool = True) -> FrameStore:
    """Draw one frame: positions (3, n) of the scene's vertices, seen through `view`."""
    if fast.kernels() is not None:
        store = FrameStore._from_packed(*fast.draw_frame(scene, positions, view, palette, outlines))
        return _seen_edge_on(scene, positions, view, palette, store) if fast.drew_nothing() else store
    return render_reference(scene, positions, view, palette, outlines)


def _seen_edge_on(scene: Scene, positions: np.ndarray, view: View, palette: Palette,
                  empty: FrameStore) -> FrameStore:
    """A frame no face covers: the model seen exactly edge-on (mid-flip) as the line of its
    edges, or the empty frame when even they miss the screen (edge_on.py)."""
    line = edge_on_frame(scene, positions, view, palette)
    return empty if line is None else line


def render_reference(scene: Scene, positions: np.ndarray, view: View,
                     palette: Palette = Palette(), outlines: bool = True) -> FrameStore:
    """`render` in numpy alone: the specification the compiled kernels follow."""
    faces, ids, zbuf = _visible_faces(scene, positions, view)
    if not (ids >= 0).any():
        return _seen_edge_on(scene, positions, view, palette, FrameStore.blank(palette.background))
    side = np.where(faces.front_facing[:, None], palette.front, palette.back)  # (f, 3)
    # One colour table, indexed per pixel: each face's shade, then its crease shade, then the
    # background and the outline colour. Pixels only ever hold an index into it.
    count = scene.face_count
    if palette.crease is not None:
        crease_shades = np.broadcast_to(palette.crease, (count, 3))
    else:
        crease_shades = shade_array(side, np.maximum(faces.brightness - CREASE_DARKER, 0))
    table = np.vstack([shade_array(side, faces.brightness), crease_shades,
                       palette.background, palette.outline])
    background, outline_colour = 2 * count, 2 * count + 1
    code = np.where(ids >= 0, ids, background)
    if outlines:
        outline, crease = outline_masks(scene, faces, ids, zbuf)
        code[crease] += count
        code[outline] = outline_colour
    return FrameStore.from_indexed(table, code)
