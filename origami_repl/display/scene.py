"""What the renderer is told about a model: its mesh topology plus one frame's vertex positions.

The fold engine builds a `Scene` once per step (the topology does not change within a step) and
hands the renderer a (3, n) position matrix per frame. Nothing here knows about folds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Scene:
    """Mesh topology for rendering.

    triangles:       (t, 3) int   vertex indices; each convex face is fanned into triangles in the
                                  face's own vertex order, which is counter-clockwise on the flat
                                  sheet seen from its front side (so front faces the viewer when
                                  the projected signed area is positive, paper section 5.3).
    triangle_face:   (t,) int     the face each triangle belongs to.
    face_area:       (f,) float   each face's true area S1 (from the flat sheet), paper section 5.4.
    face_layer:      (f,) float   stacking offset along the face's own front normal: where faces
                                  lie coplanar, the one with the larger (layer * normal . view)
                                  is nearer the viewer. Only ever decides ties of depth.
    edge_faces:      (k, 2) int   the two faces on each interior edge.
    edge_vertices:   (k, 2) int   the edge's two vertices.
    edge_creased:    (k,) bool    True if the edge is a crease the paper remembers (folded before);
                                  drawn as a thin line where the two faces lie flat on each other's
                                  plane, invisible if False and flat.
    """

    triangles: np.ndarray
    triangle_face: np.ndarray
    face_area: np.ndarray
    face_layer: np.ndarray
    edge_faces: np.ndarray
    edge_vertices: np.ndarray
    edge_creased: np.ndarray

    @property
    def face_count(self) -> int:
        return int(self.face_area.shape[0])
