"""The sheet: vertices with fixed flat-paper coordinates and current 3-D positions, convex faces,
edges and their kinds, remembered creases and the layer order of faces that lie on each other.

A `Sheet` is an immutable value. Folding never edits one; it builds the next. Vertex ids are
indices into `paper` and the columns of `positions` and are never renumbered, so an id given to a
vertex by a crease stays its id for the rest of the session.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Mapping

import numpy as np

from . import angles_jit, vec
from .bounded import remember
from .geometry import TOL, newell_normal
from .tolerances import SEAM_DEG

# Edge kinds as the FOLD format spells them: Boundary, Mountain, Valley, Flat (a remembered
# crease lying unfolded) and Unassigned (a split through a face that was never folded).
BOUNDARY, MOUNTAIN, VALLEY, FLAT, UNCREASED = "B", "M", "V", "F", "U"

CORNER_NAMES = ("A", "B", "C", "D")


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def edge_key(i: int, j: int) -> tuple[int, int]:
    return (i, j) if i < j else (j, i)


@dataclass(frozen=True, eq=False)
class Sheet:
    """One state of the paper.

    size:       side of the square frame [0, size]^2 the flat sheet sits centred in: its longer
                extent (a square's side), model units. Tolerances scale with it (eps), the
                crease pattern draws that frame, the default view turns about its centre.
    paper:      (n, 2) float, each vertex's place on the flat sheet (never changes).
    positions:  (3, n) float, the paper's position matrix A = [a_1 ... a_n] in this state.
    faces:      convex vertex cycles, counter-clockwise on the flat sheet seen from the front.
    layer:      (f,) float, each face's stacking offset along its own front normal; where faces
                lie on each other the larger world offset is nearer the viewer (see layers.py).
    creases:    remembered crease edges -> "V" or "M" (sense relative to the paper's front).
    """

    size: float
    paper: np.ndarray
    positions: np.ndarray
    faces: tuple[tuple[int, ...], ...]
    layer: np.ndarray
    creases: Mapping[tuple[int, int], str] = field(default_factory=dict)

    def __post_init__(self):
        object.__setattr__(self, "paper", _frozen(np.asarray(self.paper, dtype=float)))
        object.__setattr__(self, "positions", _frozen(np.asarray(self.positions, dtype=float)))
        object.__setattr__(self, "layer", _frozen(np.asarray(self.layer, dtype=float)))
        object.__setattr__(self, "creases", MappingProxyType(dict(self.creases)))

    # ---- derived, cached: the sheet never changes after construction ---------------------
    @property
    def vertex_count(self) -> int:
        return int(self.paper.shape[0])

    @property
    def face_count(self) -> int:
        return len(self.faces)

    @property
    def eps(self) -> float:
        return TOL.length(self.size)

    @cached_property
    def edge_faces(self) -> dict[tuple[int, int], tuple[int, ...]]:
        """Each edge (sorted vertex pair) -> the faces that have it (one on the boundary).
        Shared by the sheets with this faces tuple (read it, never change it)."""
        return _of_faces(self.faces).edge_faces

    @cached_property
    def interior_edges(self) -> tuple[np.ndarray, np.ndarray]:
        """(edge_vertices (k, 2), edge_faces (k, 2)) for edges shared by two faces."""
        ev, ef = [], []
        for e, fs in self.edge_faces.items():
            if len(fs) == 2:
                ev.append(e)
                ef.append(fs)
        return (np.array(ev, dtype=int).reshape(-1, 2), np.array(ef, dtype=int).reshape(-1, 2))

    @cached_property
    def face_normals(self) -> np.ndarray:
        """(f, 3) unit front normals in this state (the front is +z on the unfolded sheet)."""
        return face_normals(self.faces, self.positions, self.cycles)

    @cached_property
    def cycles(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every face edge as flat arrays (vertex, next vertex, face), so per-face sums are one
        bincount instead of a Python loop over faces."""
        return _of_faces(self.faces).cycles

    @cached_property
    def face_areas(self) -> np.ndarray:
        """(f,) true areas from the flat sheet (paper section 5.4's S1)."""
        cur, nxt, owner = self.cycles
        a, b = self.paper[cur], self.paper[nxt]
        return 0.5 * np.bincount(owner, a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], minlength=self.face_count)

    def faces_holding(self, uv: np.ndarray) -> np.ndarray:
        """Face indices whose flat polygon contains the flat point uv (border included)."""
        cur, nxt, owner = self.cycles
        a = self.paper[cur]
        edge = self.paper[nxt] - a
        rel = uv[None, :] - a
        cross = edge[:, 0] * rel[:, 1] - edge[:, 1] * rel[:, 0]
        outside = cross < -self.eps * vec.norm(edge)
        return np.flatnonzero(np.bincount(owner, outside, minlength=self.face_count) == 0)

    def fold_angles(self, positions: np.ndarray | None = None) -> dict[tuple[int, int], float]:
        """Signed fold angle in degrees of every interior edge, valley positive (FOLD's sign).

        The angle is how far the two faces have turned from lying flat; valley means they have
        turned toward their front sides. (signed_fold_angle for every edge at once.)
        """
        if positions is None:
            return dict(self._own_fold_angles)
        return self._angle_plan.angles(positions)

    @cached_property
    def _angle_plan(self) -> "_FoldAngles":
        return _of_faces(self.faces).angle_plan

    @cached_property
    def _own_fold_angles(self) -> Mapping[tuple[int, int], float]:
        # A sheet never changes, and a named fold reads its angles several times.
        return MappingProxyType(self._angle_plan.angles(self.positions))

    @cached_property
    def _settled_fold_angles(self) -> Mapping[tuple[int, int], float]:
        out = self.fold_angles()
        for e, a in out.items():
            if abs(abs(a) - 180.0) < SEAM_DEG:
                f, g = self.edge_faces[e]
                s = float(self.layer[f] + self.layer[g])
                if s != 0.0:
                    out[e] = 180.0 if s < 0 else -180.0
        return MappingProxyType(out)

    def settled_fold_angles(self) -> dict[tuple[int, int], float]:
        """fold_angles() of this state, each fold lying flat given the sense its layers show.

        Folded flat, the two faces' normals are opposite and the angle reads +180 or -180 by
        rounding alone. The layer order tells: the fold is a valley when each face lies on the
        other's front side, that is when the second face's offset along the first's normal
        (minus its own, the normals being opposite) is above the first's. The offsets are exact
        levels (layers.facing), so the sum is an exact integer and no rounding decides. A tie
        (no order between the two faces) keeps the reading, which canonical_angles makes +180
        for a fold lying flat, never the sign of a zero."""
        return dict(self._settled_fold_angles)

    def edge_kind(self, e: tuple[int, int], angle: float | None = None) -> str:
        """The kind of edge `e` in this state: B, V, M (folded now), F (a flat crease) or U.
        Without `angle`, a fold lying flat is read off the layers (settled_fold_angles), not off
        the rounding of +-180 (which called half the bird base's flat folds the wrong way)."""
        fs = self.edge_faces[e]
        if len(fs) == 1:
            return BOUNDARY
        a = self._settled_fold_angles[e] if angle is None else angle
        if abs(a) > SEAM_DEG:
            return VALLEY if a > 0 else MOUNTAIN
        return FLAT if e in self.creases else UNCREASED


class _FacesTopology:
    """What depends on the faces alone, built once for all the sheets that share a faces tuple
    (a fold's frames, a named fold's key states and the sheets rebuilt from them: the faces
    tuple is handed on, and a sheet never changes)."""

    def __init__(self, faces):
        self._faces = faces

    @cached_property
    def edge_faces(self) -> dict[tuple[int, int], tuple[int, ...]]:
        out: dict[tuple[int, int], tuple[int, ...]] = {}
        get = out.get
        for f, cyc in enumerate(self._faces):
            for a, b in zip(cyc, cyc[1:] + cyc[:1]):
                key = (a, b) if a < b else (b, a)  # edge_key, inlined (a call per edge was most of it)
                got = get(key)
                out[key] = (f,) if got is None else got + (f,)  # a key keeps its first place
        return out

    @cached_property
    def cycles(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return face_cycles(self._faces)

    @cached_property
    def angle_plan(self) -> "_FoldAngles":
        return _FoldAngles(self._faces, self.edge_faces)


_topologies: dict[int, tuple[tuple, _FacesTopology]] = {}  # id(faces) -> (faces, its topology)


def _of_faces(faces) -> _FacesTopology:
    """The shared topology of a faces tuple (the last 32 tuples asked about are kept; each entry
    holds its tuple, so an id is never reused while it is there)."""
    got = _topologies.get(id(faces))
    if got is not None and got[0] is faces:
        return got[1]
    topo = _FacesTopology(faces)
    remember(_topologies, id(faces), (faces, topo), 32)
    return topo


def face_cycles(faces) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertex, next vertex around its face, face) for every face edge, as int arrays."""
    counts = np.fromiter((len(c) for c in faces), dtype=int, count=len(faces))
    cur = np.fromiter((v for c in faces for v in c), dtype=int, count=int(counts.sum()))
    owner = np.repeat(np.arange(len(faces)), counts)
    starts = np.cumsum(counts) - counts
    k = np.arange(len(cur))
    last = k == (starts + counts - 1)[owner]
    nxt = cur[np.where(last, starts[owner], k + 1)]
    return cur, nxt, owner


def face_normals(faces, positions: np.ndarray, cycles=None) -> np.ndarray:
    """(f, 3) unit front normals of `faces` at `positions` (3, n): Newell's formula, summed
    over every face at once (exact for planar polygons)."""
    cur, nxt, owner = face_cycles(faces) if cycles is None else cycles
    a, b = positions[:, cur], positions[:, nxt]
    # np.cross(a.T, b.T) written out: its products and differences, without its axis shuffling.
    cross = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    n = np.stack([np.bincount(owner, c, minlength=len(faces)) for c in cross], axis=1)
    return n / vec.norm(n)[:, None]


def _unit_normal(xyz: np.ndarray) -> np.ndarray:
    n = newell_normal(xyz)
    return n / vec.norm(n)


def canonical_angles(deg: np.ndarray) -> np.ndarray:
    """Fold angles (degrees, from arctan2) with the two readings rounding decides made
    canonical: within SEAM_DEG of +-180 (two faces folded flat onto each other, where the sine
    is a rounding residue or a signed zero, and atan2 gives +180 or -180 by its sign) they read
    +180.0, and within SEAM_DEG of 0 (an unfolded edge) +0.0. SEAM_DEG (tolerances.py) is the
    engine's own "folded flat" and "not folded" tolerance (settled_fold_angles, edge_kind,
    Maekawa's count all use it), so these readings change nothing those decide; a change of the
    positions by 1e-12 of the sheet turns the normal of a face w units across by about
    1e-12 * size / w radians, inside the tolerance for any face wider than 1e-4 of the sheet,
    so neither reading can flip on it. A flat fold's sense is then not read off the angle at
    all but off the layers (settled_fold_angles)."""
    deg = np.asarray(deg, dtype=float)
    out = np.where(np.abs(deg) >= 180.0 - SEAM_DEG, 180.0, deg)
    return np.where(np.abs(out) <= SEAM_DEG, 0.0, out)


def signed_fold_angle(pos: np.ndarray, face_f, face_g, e) -> float:
    """Fold angle (degrees, valley positive) across edge e between faces f and g.

    Orient the edge as it runs in face f (counter-clockwise from the front); the front normals
    n_f and n_g turn about that direction; g lifting toward f's front side (a valley) turns
    n_g clockwise about it, hence the minus sign.
    """
    cf = list(face_f)
    i = cf.index(e[0])
    a, b = (e[0], e[1]) if cf[(i + 1) % len(cf)] == e[1] else (e[1], e[0])
    d = pos[:, b] - pos[:, a]
    d = d / vec.norm(d)
    nf = _unit_normal(pos[:, cf])
    ng = _unit_normal(pos[:, list(face_g)])
    sin = -float(vec.dot(vec.cross(nf, ng), d))
    cos = float(vec.dot(nf, ng))
    return float(canonical_angles(np.degrees(np.arctan2(sin, cos))))


class _FoldAngles:
    """signed_fold_angle of every interior edge of a mesh at once, with the same numbers.

    Every step is the one signed_fold_angle takes, done for all faces or edges together:
    np.cross's products row by row, the Newell sum face by face in cycle order (as numpy sums a
    (k, 3) array's rows), each dot product and squared norm as vec.dot of the pair
    (tests/paper/test_fold_angles.py compares the two on every shipped session's states).
    """

    def __init__(self, faces, edge_faces):
        self.face_count = len(faces)
        self.groups = []  # (face ids (Fk,), their cycles (Fk, k)) per cycle length k
        for k in sorted({len(c) for c in faces}):
            fs = [f for f, c in enumerate(faces) if len(c) == k]
            self.groups.append((np.array(fs, dtype=int), np.array([faces[f] for f in fs], dtype=int)))
        self.edges, f, g, a, b = [], [], [], [], []
        for e, fs in edge_faces.items():
            if len(fs) != 2:
                continue
            cf = faces[fs[0]]
            i = cf.index(e[0])
            head, tail = (e[0], e[1]) if cf[(i + 1) % len(cf)] == e[1] else (e[1], e[0])
            self.edges.append(e)
            f.append(fs[0])
            g.append(fs[1])
            a.append(head)
            b.append(tail)
        self.f, self.g = np.array(f, dtype=int), np.array(g, dtype=int)
        self.a, self.b = np.array(a, dtype=int), np.array(b, dtype=int)
        # Every face's cycle end to end, for the compiled kernel.
        self.verts = np.array([v for c in faces for v in c], dtype=int)
        self.starts = np.cumsum([0] + [len(c) for c in faces]).astype(int)

    def normals(self, pos: np.ndarray) -> np.ndarray:
        """(f, 3) each face's _unit_normal."""
        out = np.empty((self.face_count, 3))
        for fs, cycles in self.groups:
            xyz = np.ascontiguousarray(pos[:, cycles].transpose(1, 2, 0))  # (Fk, k, 3) corners
            c = np.cross(xyz, np.roll(xyz, -1, axis=1))
            total = c[:, 0]
            for j in range(1, cycles.shape[1]):
                total = total + c[:, j]
            n = 0.5 * total
            out[fs] = n / np.sqrt(_dots(n, n))[:, None]
        return out

    def angles(self, pos: np.ndarray) -> dict[tuple[int, int], float]:
        if not self.edges:
            return {}
        kernel = angles_jit.compiled()
        if kernel is not None:  # the same numbers, compiled (angles_jit)
            sin, cos = np.empty(len(self.edges)), np.empty(len(self.edges))
            # a writable C-ordered float copy where pos is not one already: numba compiles a
            # read-only array argument as a type of its own (a second kernel on the first run)
            pos = np.asarray(pos)
            if not (pos.flags.writeable and pos.flags.c_contiguous and pos.dtype == np.float64):
                pos = np.array(pos, dtype=np.float64, order="C")
            kernel(pos, self.verts, self.starts, self.f, self.g, self.a, self.b, sin, cos)
            return dict(zip(self.edges, canonical_angles(np.degrees(np.arctan2(sin, cos))).tolist()))
        return self.angles_numpy(pos)

    def angles_numpy(self, pos: np.ndarray) -> dict[tuple[int, int], float]:
        """angles(pos) by numpy alone."""
        if not self.edges:
            return {}
        normals = self.normals(pos)
        d = np.ascontiguousarray((pos[:, self.b] - pos[:, self.a]).T)
        d = d / np.sqrt(_dots(d, d))[:, None]
        nf, ng = normals[self.f], normals[self.g]
        sin = -_dots(np.cross(nf, ng), d)
        cos = _dots(nf, ng)
        return dict(zip(self.edges, canonical_angles(np.degrees(np.arctan2(sin, cos))).tolist()))


def _dots(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(m,) dot products of the rows of two (m, 3) arrays, each as vec.dot of the pair."""
    return vec.dot(x, y)


def new_sheet(corners, size: float) -> Sheet:
    """A fresh flat convex sheet, front up: one face whose vertices 0..n-1 are `corners` (n, 2),
    counter-clockwise, lying in the frame [0, size]^2 (see paper/shapes.py)."""
    paper = np.asarray(corners, dtype=float).reshape(-1, 2)
    n = paper.shape[0]
    positions = np.vstack([paper.T, np.zeros((1, n))])
    return Sheet(size=float(size), paper=paper, positions=positions, faces=(tuple(range(n)),), layer=np.zeros(1))


def new_square(size: float = 200.0) -> Sheet:
    """A fresh flat square ABCD of side `size`, front up: A=(0,0), B=(s,0), C=(s,s), D=(0,s)."""
    return new_sheet([[0.0, 0.0], [size, 0.0], [size, size], [0.0, size]], size)
