"""Projection onto the screen and what it tells about each face (paper sections 5.2 - 5.5).

The screen is the X-Y plane, 1 <= X, Y <= 256, seen orthographically from Z = +infinity. A view
first rotates the model about the x axis (eq. k, A* = R_x(theta) A) around a pivot, then scales
model units to screen units and moves the pivot to a screen point:

    p' = R_x(theta) (p - pivot);   X = scale p'x + centre X;   Y = scale p'y + centre Y;
    depth = scale p'z   (larger = nearer the viewer)

Face quantities are vectorised over faces; `project_faces` computes them all in one pass for
the renderer, and the small functions below read single quantities out of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_repl.display.framestore import SIZE
from origami_repl.display.raster import expand_counts
from origami_repl.display.scene import Scene

SCREEN_CENTRE = (1 + SIZE) / 2  # 128.5: halfway between the first and last pixel centres
MAX_BRIGHTNESS = 7
# Where S2 / S1 is exactly a level boundary k / 8 (cos 60 = 1/2), rounding in the area sums may
# land a hair under it and floor() would drop a level; the nudge is far below any real change.
BRIGHTNESS_NUDGE = 1e-9
# Screen units per model unit at most: shading squares the scale (1e150 squared is still a
# float; a sheet of 0.001, the smallest `new` makes, fits the screen at 2.4e5).
MAX_SCALE = 1e150
# An adjacent-overlap area ratio this small counts as edge-on (0), not as a sign.
EDGE_ON = 1e-9


@dataclass(frozen=True)
class View:
    """How the model is put on the screen. theta_deg rotates about the x axis (eq. k)."""

    theta_deg: float = 0.0
    pivot: tuple[float, float, float] = (0.0, 0.0, 0.0)
    scale: float = 1.0  # screen units per model unit
    centre: tuple[float, float] = (SCREEN_CENTRE, SCREEN_CENTRE)  # where the pivot lands

    def __post_init__(self) -> None:
        pivot = tuple(float(v) for v in self.pivot)
        centre = tuple(float(v) for v in self.centre)
        if len(pivot) != 3 or len(centre) != 2:
            raise ValueError("a view's pivot is (x, y, z) and its centre is (X, Y)")
        if not (np.isfinite(self.scale) and self.scale > 0):
            raise ValueError(f"a view's scale must be a positive number, got {self.scale!r}")
        if self.scale > MAX_SCALE:  # the area shading squares it: past ~1e154 that overflows
            raise ValueError(f"a view's scale must be at most {MAX_SCALE:g} screen units a model unit, "
                             f"got {self.scale!r}")
        if not np.isfinite([self.theta_deg, *pivot, *centre]).all():
            raise ValueError("a view's angle, pivot and centre must be finite numbers")
        object.__setattr__(self, "theta_deg", float(self.theta_deg))
        object.__setattr__(self, "scale", float(self.scale))
        object.__setattr__(self, "pivot", pivot)
        object.__setattr__(self, "centre", centre)


def rotation_x(theta_deg: float) -> np.ndarray:
    """(3, 3) R_x(theta): y' = y cos - z sin, z' = y sin + z cos."""
    t = np.radians(theta_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _check_positions(positions: np.ndarray) -> np.ndarray:
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[0] != 3:
        raise ValueError(f"positions must be a (3, n) matrix, got shape {positions.shape}")
    if not np.isfinite(positions).all():
        raise ValueError("positions must be finite numbers")
    return positions


def view_space(positions: np.ndarray, view: View) -> np.ndarray:
    """(3, n) p' = R_x(theta)(p - pivot), still in model units."""
    positions = _check_positions(positions)
    return rotation_x(view.theta_deg) @ (positions - np.asarray(view.pivot)[:, None])


def project(positions: np.ndarray, view: View) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(3, n) model positions -> screen X (n,), Y (n,), depth (n,) (larger = nearer)."""
    p = view_space(positions, view)
    return (
        view.scale * p[0] + view.centre[0],
        view.scale * p[1] + view.centre[1],
        view.scale * p[2],
    )


def fit_view(position_frames: np.ndarray, theta_deg: float, pivot, margin: float = 8) -> View:
    """The view at this angle and pivot that keeps every frame inside 1..256 with `margin`.

    position_frames is (F, 3, n) (a single (3, n) frame is accepted). The model's bounding box
    over all frames is centred on the screen, so the pivot lands wherever that puts it.
    """
    frames = np.asarray(position_frames, dtype=float)
    if frames.ndim == 2:
        frames = frames[None]
    if frames.ndim != 3 or frames.shape[1] != 3 or frames.shape[0] == 0:
        raise ValueError(f"position_frames must be (F, 3, n), got shape {frames.shape}")
    span = SIZE - 1 - 2 * margin
    if span <= 0:
        raise ValueError(f"margin {margin!r} leaves no room on a {SIZE}-pixel screen")
    rotated = rotation_x(theta_deg) @ (frames - np.asarray(pivot, dtype=float)[None, :, None])
    if not np.isfinite(rotated).all():
        raise ValueError("positions must be finite numbers")
    low = rotated[:, :2].min(axis=(0, 2))
    high = rotated[:, :2].max(axis=(0, 2))
    extent = high - low
    wide = extent > 0
    # A model with no extent (a point, or a line seen end-on) keeps scale 1 on that axis.
    scale = float(np.min(span / extent[wide])) if wide.any() else 1.0
    middle = (low + high) / 2
    centre = (SCREEN_CENTRE - scale * middle[0], SCREEN_CENTRE - scale * middle[1])
    return View(theta_deg=theta_deg, pivot=tuple(pivot), scale=scale, centre=centre)


@dataclass(frozen=True, eq=False)
class ProjectedFaces:
    """One frame on the screen: per-vertex screen coordinates and per-face quantities."""

    X: np.ndarray  # (n,) screen X of each vertex
    Y: np.ndarray  # (n,)
    depth: np.ndarray  # (n,) screen units, larger = nearer
    signed_area: np.ndarray  # (f,) projected signed area, screen units squared (section 5.3)
    brightness: np.ndarray  # (f,) int level I 0..7 (section 5.4)
    normals: np.ndarray  # (f, 3) unit front normal in view space; zero for a degenerate face

    @property
    def front_facing(self) -> np.ndarray:
        """(f,) bool: the front side faces the viewer (positive signed area, section 5.3)."""
        return self.signed_area > 0


def _per_face(scene: Scene, values: np.ndarray) -> np.ndarray:
    """Sum a per-triangle quantity into its faces."""
    # (float even for a scene of no triangles, whose bincount numpy gives as int64)
    return np.bincount(scene.triangle_face, weights=values, minlength=scene.face_count).astype(float, copy=False)


def project_faces(scene: Scene, positions: np.ndarray, view: View) -> ProjectedFaces:
    """Project one frame and compute every face quantity the renderer needs, vectorised."""
    p = view_space(positions, view)
    X = view.scale * p[0] + view.centre[0]
    Y = view.scale * p[1] + view.centre[1]
    tri = np.asarray(scene.triangles)

    # Triangle cross products in view space; their z is twice the projected signed area
    # (shoelace), and their sum over a face points along its front normal scaled by 2 * area.
    a, b, c = p[:, tri[:, 0]], p[:, tri[:, 1]], p[:, tri[:, 2]]
    cross = np.cross((b - a).T, (c - a).T)  # (t, 3)
    face_cross = np.stack([_per_face(scene, cross[:, i]) for i in range(3)], axis=1)
    length = np.linalg.norm(face_cross, axis=1)
    normals = np.divide(face_cross, length[:, None], out=np.zeros_like(face_cross),
                        where=length[:, None] > 0)

    signed_area = 0.5 * view.scale**2 * face_cross[:, 2]
    true_area = np.asarray(scene.face_area, dtype=float)
    ratio = np.divide(np.abs(signed_area) / view.scale**2, true_area,
                      out=np.zeros_like(true_area), where=true_area > 0)
    level = np.floor(8 * ratio + BRIGHTNESS_NUDGE).astype(np.int64)
    return ProjectedFaces(
        X=X,
        Y=Y,
        depth=view.scale * p[2],
        signed_area=signed_area,
        brightness=np.clip(level, 0, MAX_BRIGHTNESS),
        normals=normals,
    )


def face_signed_area(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """(f,) projected signed area of each face in screen units squared (section 5.3)."""
    return project_faces(scene, positions, view).signed_area


def front_facing(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """(f,) bool: True where the face's front side faces the viewer (section 5.3)."""
    return project_faces(scene, positions, view).front_facing


def brightness(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """(f,) int I = floor(8 S2 / S1) clamped to 0..7; 7 when S2 = S1 (section 5.4)."""
    return project_faces(scene, positions, view).brightness


def face_normals(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """(f, 3) unit front normals in view space (+z points at the viewer)."""
    return project_faces(scene, positions, view).normals


def _far_vertex(scene: Scene, positions: np.ndarray, faces: np.ndarray, B: np.ndarray,
                C: np.ndarray) -> np.ndarray:
    """For each i, the vertex of face faces[i] farthest from line B[i] C[i] (3-D, model units).

    The farthest vertex makes the triangle with the edge as far from degenerate as the face
    allows, so a zero projected area means the face is edge-on and nothing else.
    """
    tri_face = np.asarray(scene.triangle_face)
    order = np.argsort(tri_face, kind="stable")
    start = np.searchsorted(tri_face[order], faces, side="left")
    count = np.searchsorted(tri_face[order], faces, side="right") - start
    owner, rank = expand_counts(count)  # owner: the edge each candidate triangle serves
    candidates = np.asarray(scene.triangles)[order[start[owner] + rank]].ravel()
    owner = np.repeat(owner, 3)
    b, c = positions[:, B[owner]], positions[:, C[owner]]
    reach = np.linalg.norm(np.cross((c - b).T, (positions[:, candidates] - b).T), axis=1)
    best = np.lexsort((reach, owner))  # by edge, then by reach: the last of each edge wins
    ranked = owner[best]
    last = np.ones(ranked.size, dtype=bool)
    last[:-1] = ranked[1:] != ranked[:-1]
    # A face without triangles keeps the edge's own end B: a degenerate triangle, so its
    # orientation reads as 0 (edge-on) rather than as some unrelated vertex's.
    far = np.array(B, dtype=np.int64)
    far[ranked[last]] = candidates[best][last]
    return far


def _orientation(P: np.ndarray, Q: np.ndarray, R: np.ndarray, screen: np.ndarray,
                 model: np.ndarray) -> np.ndarray:
    """Sign of the projected signed area of triangles PQR: +1, -1, or 0 when edge-on."""
    def cross_z(u, v, w):
        return (v[0] - u[0]) * (w[1] - u[1]) - (w[0] - u[0]) * (v[1] - u[1])

    projected = cross_z(screen[:, P], screen[:, Q], screen[:, R])
    m = model
    true = np.linalg.norm(np.cross((m[:, Q] - m[:, P]).T, (m[:, R] - m[:, P]).T), axis=1)
    # Compare with the true area so "edge-on" does not depend on the model's size or the scale.
    ratio = np.divide(projected, true, out=np.zeros_like(projected), where=true > 0)
    return np.where(np.abs(ratio) <= EDGE_ON, 0, np.sign(ratio)).astype(np.int64)


def adjacent_overlap(scene: Scene, positions: np.ndarray, view: View) -> np.ndarray:
    """(k,) per interior edge BC: sign of S(ABC) * S(BDC) on the screen (section 5.5).

    A is the vertex of the edge's first face farthest from BC, D that of its second face.
    +1: the two faces lie on opposite sides of BC on the screen (no overlap); -1: one is folded
    over the other; 0: one of them is edge-on.
    """
    positions = _check_positions(positions)
    edges = np.asarray(scene.edge_vertices, dtype=np.int64).reshape(-1, 2)
    faces = np.asarray(scene.edge_faces, dtype=np.int64).reshape(-1, 2)
    if edges.shape[0] == 0:
        return np.zeros(0, dtype=np.int64)
    B, C = edges[:, 0], edges[:, 1]
    A = _far_vertex(scene, positions, faces[:, 0], B, C)
    D = _far_vertex(scene, positions, faces[:, 1], B, C)
    screen = view_space(positions, view)  # scale and shift do not change signs
    return _orientation(A, B, C, screen, positions) * _orientation(B, D, C, screen, positions)
