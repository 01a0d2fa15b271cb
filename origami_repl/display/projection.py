"""Projection onto the screen and what it tells about each face (paper sections 5.2 - 5.5).

The screen is the X-Y plane, 1 <= X, Y <= 256, seen orthographically from Z = +infinity. A view
turns the model around a pivot, then scales model units to screen units and moves the pivot to a
screen point. The paper's eq. k, A* = R_x(theta) A (the tilt about the screen's x axis), is
extended by two turns applied before it, in this order:

    R = R_x(theta) R_y(turn) R_z(rotate)
    p' = R (p - pivot);   X = scale p'x + centre X;   Y = scale p'y + centre Y;
    depth = scale p'z   (larger = nearer the viewer)

so, read right to left: first `rotate` turns the model as it lies about the viewer's axis z (in
the plane of the flat sheet: a square shown as a diamond, a cup upright), then `turn` turns it
about the vertical axis y (a model seen from its side: `turn 90` shows the flat sheet edge-on),
then the tilt `view` about the screen's x axis, last as before, so `view` still tilts about the
screen's x axis whatever the turns. The vertical axis of `turn` is the screen's before the tilt:
at view 0 it is the screen's own, and the model's vertical (after `rotate`) stays vertical on
the screen under both `turn` and `view`. With both turns 0, R is R_x(theta) itself (the same
floats), so frames are those of the tilt alone bit for bit.

R is composed once per view, in Python, by `view_rotation` (each entry written out, no BLAS);
the reference (`_rotate`) and the kernels (_jit.project, fed R by fast._packed_view) then apply
the same nine numbers with the same expression, so they agree bit for bit by construction.

Face quantities are vectorised over faces; `project_faces` computes them all in one pass for
the renderer, and the small functions below read single quantities out of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_repl.display.constants import (BRIGHTNESS_NUDGE, DEPTH_BITS, DEPTH_LIMIT, EDGE_ON,  # noqa: F401
                                            FACE_EDGE_ON, GUARD, MAX_BRIGHTNESS, SCREEN_CENTRE, SIZE, SLOPE_LIMIT,
                                            SUBPIXEL)
from origami_repl.display.raster import expand_counts
from origami_repl.display.scene import Scene

# Screen units per model unit at most: shading squares the scale (1e150 squared is still a
# float; a sheet of 0.001, the smallest `new` makes, fits the screen at 2.4e5).
MAX_SCALE = 1e150


@dataclass(frozen=True)
class View:
    """How the model is put on the screen. theta_deg tilts about the screen's x axis (eq. k),
    after turn_deg about the vertical axis y, after rotate_deg about the viewer's axis z (the
    module's docstring: R = R_x(theta) R_y(turn) R_z(rotate))."""

    theta_deg: float = 0.0
    pivot: tuple[float, float, float] = (0.0, 0.0, 0.0)
    scale: float = 1.0  # screen units per model unit
    centre: tuple[float, float] = (SCREEN_CENTRE, SCREEN_CENTRE)  # where the pivot lands
    rotate_deg: float = 0.0  # about z, applied first: the turn in the paper's own plane
    turn_deg: float = 0.0  # about y, applied second: the model seen from its side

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
        if not np.isfinite([self.theta_deg, self.rotate_deg, self.turn_deg, *pivot, *centre]).all():
            raise ValueError("a view's angles, pivot and centre must be finite numbers")
        object.__setattr__(self, "theta_deg", float(self.theta_deg))
        object.__setattr__(self, "rotate_deg", float(self.rotate_deg))
        object.__setattr__(self, "turn_deg", float(self.turn_deg))
        object.__setattr__(self, "scale", float(self.scale))
        object.__setattr__(self, "pivot", pivot)
        object.__setattr__(self, "centre", centre)


def rotation_x(theta_deg: float) -> np.ndarray:
    """(3, 3) R_x(theta): y' = y cos - z sin, z' = y sin + z cos."""
    t = np.radians(theta_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(turn_deg: float) -> np.ndarray:
    """(3, 3) R_y(turn): x' = x cos + z sin, z' = -x sin + z cos (right-handed about +y, up
    the screen: turn > 0 takes the model's right-hand side away from the viewer)."""
    t = np.radians(turn_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_z(rotate_deg: float) -> np.ndarray:
    """(3, 3) R_z(rotate): x' = x cos - y sin, y' = x sin + y cos (counter-clockwise on the
    screen, whose Y grows upward)."""
    t = np.radians(rotate_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(3, 3) a b, each entry a[i, 0] b[0, j] + a[i, 1] b[1, j] + a[i, 2] b[2, j] left to right
    (no BLAS: the same floats on any machine)."""
    return np.array([[a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j] for j in range(3)]
                     for i in range(3)])


def view_rotation(view: View) -> np.ndarray:
    """(3, 3) R = R_x(theta) R_y(turn) R_z(rotate), the view's whole turn (the module's
    docstring). A turn of 0 is left out of the product rather than multiplied in as the
    identity, so with both turns 0 this is R_x(theta) itself, float for float."""
    r = rotation_x(view.theta_deg)
    if view.turn_deg != 0.0:
        r = _product(r, rotation_y(view.turn_deg))
    if view.rotate_deg != 0.0:
        r = _product(r, rotation_z(view.rotate_deg))
    return r


def _check_positions(positions: np.ndarray) -> np.ndarray:
    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[0] != 3:
        raise ValueError(f"positions must be a (3, n) matrix, got shape {positions.shape}")
    if not np.isfinite(positions).all():
        raise ValueError("positions must be finite numbers")
    return positions


def _rotate(rotation: np.ndarray, d: np.ndarray) -> np.ndarray:
    """rotation (3, 3) times d (3, ...), each element written out in one fixed order,
    r[i, 0] d0 + r[i, 1] d1 + r[i, 2] d2 left to right: no BLAS, whose order of summation is
    its own (and the CPU's); the compiled kernels compute the same expression (_jit.project)."""
    r = rotation
    return np.stack([r[i, 0] * d[0] + r[i, 1] * d[1] + r[i, 2] * d[2] for i in range(3)])


def view_space(positions: np.ndarray, view: View) -> np.ndarray:
    """(3, n) p' = R (p - pivot), R = R_x(theta) R_y(turn) R_z(rotate), still in model units
    (section 5.2)."""
    positions = _check_positions(positions)
    pivot = np.asarray(view.pivot)
    return _rotate(view_rotation(view), positions - pivot[:, None])


def project(positions: np.ndarray, view: View) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(3, n) model positions -> screen X (n,), Y (n,), depth (n,) (larger = nearer)."""
    p = view_space(positions, view)
    return (
        view.scale * p[0] + view.centre[0],
        view.scale * p[1] + view.centre[1],
        view.scale * p[2],
    )


def snap(v: np.ndarray) -> np.ndarray:
    """Screen coordinates -> int64 multiples of 1/SUBPIXEL pixel: floor(v SUBPIXEL + 0.5),
    after clamping v to the guard band [-GUARD, GUARD] (NaN to -GUARD). Every coverage,
    depth-order and outline decision is made on these integers, so a change of a coordinate
    by an ulp (or by 1e-12 relative) changes nothing unless the coordinate lies within that
    much of a half step of the grid; structural coordinates (pixel centres, halves) are on
    the grid. The guard band keeps the raster's integer edge functions within int64
    (raster.py); a triangle with a vertex beyond it (a view zoomed in past 2^21 pixels) is
    drawn with that vertex pulled in to the band."""
    v = np.asarray(v, dtype=float)
    v = np.where(v >= -GUARD, v, -GUARD)
    v = np.where(v > GUARD, GUARD, v)
    return np.floor(v * SUBPIXEL + 0.5).astype(np.int64)


def fit_view(position_frames: np.ndarray, theta_deg: float, pivot, margin: float = 8,
             rotate_deg: float = 0.0, turn_deg: float = 0.0) -> View:
    """The view at these angles and pivot that keeps every frame inside 1..256 with `margin`.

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
    turned = View(theta_deg=theta_deg, pivot=tuple(pivot), rotate_deg=rotate_deg, turn_deg=turn_deg)
    d = frames - np.asarray(pivot, dtype=float)[None, :, None]
    rotated = np.moveaxis(_rotate(view_rotation(turned), np.moveaxis(d, 1, 0)), 0, 1)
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
    return View(theta_deg=theta_deg, pivot=tuple(pivot), scale=scale, centre=centre,
                rotate_deg=rotate_deg, turn_deg=turn_deg)


@dataclass(frozen=True, eq=False)
class ProjectedFaces:
    """One frame on the screen: per-vertex screen coordinates and per-face quantities."""

    X: np.ndarray  # (n,) screen X of each vertex, snapped: a multiple of 1/SUBPIXEL
    Y: np.ndarray  # (n,)
    depth: np.ndarray  # (n,) screen units, larger = nearer (not snapped)
    signed_area: np.ndarray  # (f,) projected signed area, screen units squared (section 5.3)
    brightness: np.ndarray  # (f,) int level I 0..7 (section 5.4)
    normals: np.ndarray  # (f, 3) unit front normal in view space; zero for a degenerate face
    side: np.ndarray  # (f,) int: +1 front faces the viewer, -1 back, 0 edge-on (section 5.3)
    plane: np.ndarray  # (f, 3) int64 A, B, C of the face's depth plane (see face_planes)
    Xi: np.ndarray  # (n,) int64: X * SUBPIXEL, what X holds as an integer
    Yi: np.ndarray  # (n,)

    @property
    def front_facing(self) -> np.ndarray:
        """(f,) bool: the front side faces the viewer (section 5.3): n_z > FACE_EDGE_ON."""
        return self.side > 0


def _per_face(scene: Scene, values: np.ndarray) -> np.ndarray:
    """Sum a per-triangle quantity into its faces, in triangle order onto 0.0 (np.bincount
    adds one weight after the other: the kernels add them in the same order)."""
    # (float even for a scene of no triangles, whose bincount numpy gives as int64)
    return np.bincount(scene.triangle_face, weights=values, minlength=scene.face_count).astype(float, copy=False)


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(3, m) u x v, written out (np.cross's order is numpy's)."""
    return np.stack([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                     u[0] * v[1] - u[1] * v[0]])


def _norm(a: np.ndarray) -> np.ndarray:
    """(m,) |a| of (3, m): sqrt((a0 a0 + a1 a1) + a2 a2), no hypot, no BLAS."""
    return np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def reference_vertices(scene: Scene) -> np.ndarray:
    """(f,) int64 each face's smallest vertex index (-1 for a face without triangles): the
    point its depth plane is taken through."""
    tri = np.asarray(scene.triangles, dtype=np.int64).reshape(-1, 3)
    ref = np.full(scene.face_count, np.iinfo(np.int64).max, dtype=np.int64)
    np.minimum.at(ref, np.asarray(scene.triangle_face, dtype=np.int64), tri.min(axis=1))
    return np.where(ref == np.iinfo(np.int64).max, -1, ref)


def _quantise(v: np.ndarray, limit: float) -> np.ndarray:
    """v clamped to +-limit (NaN to 0) in units of 2^-DEPTH_BITS, rounded: int64."""
    v = np.where(v >= -limit, v, np.where(v < -limit, -limit, 0.0))
    v = np.where(v > limit, limit, v)
    return np.floor(v * 2.0 ** DEPTH_BITS + 0.5).astype(np.int64)


def face_planes(face_cross: np.ndarray, side: np.ndarray, ref: np.ndarray, X: np.ndarray,
                Y: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """(f, 3) int64 A, B, C: each face's depth as A X + B Y + C at screen point (X, Y), in
    units of 2^-DEPTH_BITS screen units (section 5.5, hidden surfaces).

    From the face's normal (the sum of its triangles' cross products, f = face_cross) through
    its reference vertex w, unsnapped: A = -f_x / f_z, B = -f_y / f_z, C = (depth_w - A X_w) -
    B Y_w, each clamped and rounded (`_quantise`). An edge-on face (side 0) gets 0, 0, 0: it
    covers nothing. The kernels compute the same expressions (_jit.project)."""
    fx, fy, fz = face_cross[:, 0], face_cross[:, 1], face_cross[:, 2]
    solid = side != 0
    safe_z = np.where(solid, fz, 1.0)
    A = np.where(solid, -fx / safe_z, 0.0)
    B = np.where(solid, -fy / safe_z, 0.0)
    w = np.where(ref >= 0, ref, 0)
    if X.size:
        C = np.where(solid, (depth[w] - A * X[w]) - B * Y[w], 0.0)
    else:
        C = np.zeros_like(A)
    return np.stack([_quantise(A, SLOPE_LIMIT), _quantise(B, SLOPE_LIMIT),
                     _quantise(C, DEPTH_LIMIT)], axis=1).reshape(-1, 3)


def project_faces(scene: Scene, positions: np.ndarray, view: View) -> ProjectedFaces:
    """Project one frame and compute every face quantity the renderer needs, vectorised.

    All arithmetic is elementwise and written out in one fixed order (no BLAS, no einsum, no
    norm or hypot): the compiled kernels compute the same expressions in the same order
    (_jit.project), so the two agree bit for bit by construction, on any CPU and any BLAS."""
    p = view_space(positions, view)
    X = view.scale * p[0] + view.centre[0]
    Y = view.scale * p[1] + view.centre[1]
    depth = view.scale * p[2]
    Xi, Yi = snap(X), snap(Y)
    tri = np.asarray(scene.triangles, dtype=np.int64).reshape(-1, 3)

    # Triangle cross products in view space; their z is twice the projected signed area
    # (shoelace), and their sum over a face points along its front normal scaled by 2 * area.
    a, b, c = p[:, tri[:, 0]], p[:, tri[:, 1]], p[:, tri[:, 2]]
    cross = _cross(b - a, c - a)  # (3, t)
    face_cross = np.stack([_per_face(scene, cross[i]) for i in range(3)], axis=1)
    length = _norm(face_cross.T)
    normals = np.divide(face_cross, length[:, None], out=np.zeros_like(face_cross),
                        where=length[:, None] > 0)
    nz = normals[:, 2]
    side = np.where(nz > FACE_EDGE_ON, 1, np.where(nz < -FACE_EDGE_ON, -1, 0)).astype(np.int64)

    signed_area = 0.5 * view.scale**2 * face_cross[:, 2]
    true_area = np.asarray(scene.face_area, dtype=float)
    # S2 / S1 in model units: half the cross product's z over the true area
    ratio = np.divide(0.5 * np.abs(face_cross[:, 2]), true_area, out=np.zeros_like(true_area),
                      where=true_area > 0)
    level = 8 * ratio + BRIGHTNESS_NUDGE
    # clip(floor(level), 0, 7), NaN to 0, written so no float outside int64 is converted
    level = np.where(level >= 0.0, level, 0.0)
    level = np.where(level > MAX_BRIGHTNESS, float(MAX_BRIGHTNESS), level)
    plane = face_planes(face_cross, side, reference_vertices(scene), X, Y, depth)
    return ProjectedFaces(
        X=Xi / float(SUBPIXEL),
        Y=Yi / float(SUBPIXEL),
        depth=depth,
        signed_area=signed_area,
        brightness=np.floor(level).astype(np.int64),
        normals=normals,
        side=side,
        plane=plane,
        Xi=Xi,
        Yi=Yi,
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
    reach = _norm(_cross(c - b, positions[:, candidates] - b))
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
    true = _norm(_cross(m[:, Q] - m[:, P], m[:, R] - m[:, P]))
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
