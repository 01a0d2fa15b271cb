"""Small hand-built scenes for the display tests: squares, a folded square, a strip, a grid.

All are unit-sized in model units; `view_of` puts the unit square's centre at the screen
centre at 100 screen units per model unit, so the square covers X, Y = 79..178.
"""

from __future__ import annotations

import numpy as np

from origami_repl.display.projection import View, project
from origami_repl.display.scene import Scene

SQUARE = np.array([[0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 0.0, 0.0]])
SCALE = 100.0


def view_of(theta_deg: float = 0.0, scale: float = SCALE, pivot=(0.5, 0.5, 0.0)) -> View:
    return View(theta_deg=theta_deg, pivot=pivot, scale=scale)


def make_scene(triangles, triangle_face, face_area, face_layer=None, edge_faces=(),
               edge_vertices=(), edge_creased=()) -> Scene:
    face_area = np.asarray(face_area, dtype=float)
    return Scene(
        triangles=np.asarray(triangles, dtype=np.int64).reshape(-1, 3),
        triangle_face=np.asarray(triangle_face, dtype=np.int64),
        face_area=face_area,
        face_layer=(np.zeros(face_area.size) if face_layer is None
                    else np.asarray(face_layer, dtype=float)),
        edge_faces=np.asarray(edge_faces, dtype=np.int64).reshape(-1, 2),
        edge_vertices=np.asarray(edge_vertices, dtype=np.int64).reshape(-1, 2),
        edge_creased=np.asarray(edge_creased, dtype=bool).reshape(-1),
    )


def square_one_face() -> tuple[Scene, np.ndarray]:
    """The unit square as one face fanned into two triangles."""
    return make_scene([[0, 1, 2], [0, 2, 3]], [0, 0], [1.0]), SQUARE.copy()


def square_two_faces(creased: bool = False) -> tuple[Scene, np.ndarray]:
    """The unit square as two triangular faces sharing the diagonal 0-2 (A B C D = 0 1 2 3)."""
    scene = make_scene([[0, 1, 2], [0, 2, 3]], [0, 1], [0.5, 0.5], edge_faces=[[0, 1]],
                       edge_vertices=[[0, 2]], edge_creased=[creased])
    return scene, SQUARE.copy()


def square_folded_on_diagonal() -> tuple[Scene, np.ndarray]:
    """Face 1 (triangle 0 2 3) folded over the diagonal onto face 0, lying on top of it.

    D (vertex 3) lands on B's place (1, 0, 0). Face 1 now faces down, so its layer is negative:
    it sits one step along its own (downward) normal's opposite, i.e. above face 0.
    """
    scene, positions = square_two_faces(creased=True)
    scene = make_scene(scene.triangles, scene.triangle_face, scene.face_area, [0.0, -1.0],
                       scene.edge_faces, scene.edge_vertices, scene.edge_creased)
    positions[:, 3] = (1.0, 0.0, 0.0)
    return scene, positions


def diagonal_fold_positions(angle_deg: float) -> np.ndarray:
    """The unit square with D (vertex 3) turned about the diagonal A C by phi (eq. 10):
    phi = 0 flat, 90 standing up, 180 lying on B."""
    positions = SQUARE.copy()
    middle = np.array([0.5, 0.5, 0.0])
    d0 = positions[:, 3] - middle
    phi = np.radians(angle_deg)
    lift = np.sin(phi) * np.linalg.norm(d0) * np.array([0.0, 0.0, 1.0])
    positions[:, 3] = middle + np.cos(phi) * d0 + lift
    return positions


def two_coplanar_squares(layers, offset=0.25) -> tuple[Scene, np.ndarray]:
    """Two separate unit squares in the plane z = 0, the second shifted by (offset, offset)."""
    positions = np.hstack([SQUARE, SQUARE + np.array([[offset], [offset], [0.0]])])
    scene = make_scene([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]], [0, 0, 1, 1], [1.0, 1.0],
                       face_layer=layers)
    return scene, positions


def strip_folded_over() -> tuple[Scene, np.ndarray]:
    """A 3 x 1 strip as faces 0 = [0, 2] x [0, 1] and 1 = [2, 3] x [0, 1], face 1 folded back
    along x = 2 onto [1, 2] x [0, 1], on top. Its free edge x = 1 is an edge of the paper."""
    positions = np.array([[0.0, 2.0, 2.0, 0.0, 1.0, 1.0],
                          [0.0, 0.0, 1.0, 1.0, 0.0, 1.0],
                          [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]])
    scene = make_scene([[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]], [0, 0, 1, 1], [2.0, 1.0],
                       face_layer=[0.0, -1.0], edge_faces=[[0, 1]], edge_vertices=[[1, 2]],
                       edge_creased=[True])
    return scene, positions


def grid_scene(n: int = 4) -> tuple[Scene, np.ndarray]:
    """The unit square cut into n x n square faces (2 n^2 triangles), flat, with every interior
    edge between neighbouring squares listed (uncreased)."""
    ticks = np.linspace(0.0, 1.0, n + 1)
    gx, gy = np.meshgrid(ticks, ticks)  # vertex (i, j) = column i, row j -> index j*(n+1)+i
    positions = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    vertex = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b = vertex[:-1, :-1].ravel(), vertex[:-1, 1:].ravel()
    c, d = vertex[1:, 1:].ravel(), vertex[1:, :-1].ravel()
    face = np.arange(n * n)
    triangles = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    triangle_face = np.concatenate([face, face])
    face_index = face.reshape(n, n)
    edge_faces = np.concatenate([np.stack([face_index[:, :-1].ravel(), face_index[:, 1:].ravel()], 1),
                                 np.stack([face_index[:-1, :].ravel(), face_index[1:, :].ravel()], 1)])
    edge_vertices = np.concatenate([np.stack([vertex[:-1, 1:-1].ravel(), vertex[1:, 1:-1].ravel()], 1),
                                    np.stack([vertex[1:-1, :-1].ravel(), vertex[1:-1, 1:].ravel()], 1)])
    scene = make_scene(triangles, triangle_face, np.full(n * n, 1.0 / n**2), None, edge_faces,
                       edge_vertices, np.zeros(edge_faces.shape[0], dtype=bool))
    return scene, positions


def index_of(x: float, y: float, view: View | None = None) -> tuple[int, int]:
    """[row, column] of the pixel showing model point (x, y, 0) in a buffer indexed [Y-1, X-1]."""
    view = view_of() if view is None else view
    X, Y, _ = project(np.array([[x], [y], [0.0]]), view)
    return int(round(Y[0])) - 1, int(round(X[0])) - 1
