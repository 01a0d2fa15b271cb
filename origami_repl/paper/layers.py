"""Layer order: which face lies above which where faces lie flat on each other.

Each face carries one number, its stacking offset along its own front normal. Faces that turn
together carry their offsets with them, so turning a stack over reverses it without any work.
When a fold brings turning faces to rest in the plane of others, they are put beyond every other
face of that plane on the side they came from (a valley fold lands on top, a mountain fold
underneath), keeping their own order. One number per face means the order in a plane is a
total order: it can never say that a face is both above and below another.
"""

from __future__ import annotations

import numpy as np

from . import clip_jit, heights_jit, vec
from .geometry import cross3, overlapping_polygons
from .sheet import Sheet, face_normals
from .tolerances import HEIGHT_MARGIN, ON_LINE, PARALLEL


def facing(normals: np.ndarray, gn: np.ndarray) -> np.ndarray:
    """+1.0 or -1.0 (per row of normals (..., 3)): whether each face's front looks along the
    plane normal gn or against it. The faces of a plane group are parallel to within 1e-9
    (plane_groups), so the dot product is within 1e-9 of +1 or -1 and its sign cannot flip on
    rounding; taking the sign, not the dot itself, keeps a face's layer offset an exact
    integer level (a dot of 0.9999999999999998 would make two equal levels compare unequal by
    one ulp, and order them by rounding)."""
    return np.where(vec.mm(normals, gn) >= 0.0, 1.0, -1.0)


def plane_groups(sheet: Sheet, positions: np.ndarray, normals: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Faces grouped by the plane they lie in: [(face ids, shared unit normal (3,))].

    The shared normal is the first face's normal; faces facing the other way are in the group too.
    """
    eps = sheet.eps * ON_LINE
    n = len(sheet.faces)
    taken = np.zeros(n, dtype=bool)
    anchor_pts = np.array([positions[:, c[0]] for c in sheet.faces]).reshape(-1, 3)
    groups = []
    for f in range(n):
        if taken[f]:
            continue
        nf = normals[f]
        parallel = np.abs(vec.mm(normals, nf)) > 1.0 - PARALLEL
        same_plane = np.abs(vec.mm(anchor_pts - anchor_pts[f], nf)) <= eps
        members = np.flatnonzero(parallel & same_plane & ~taken)
        taken[members] = True
        groups.append((members, nf))
    return groups


def settle(sheet: Sheet, end_positions: np.ndarray, moving: np.ndarray, approach_positions: np.ndarray) -> np.ndarray:
    """New layer offsets (f,) after the faces in `moving` (bool (f,)) came to rest at `end_positions`.

    `approach_positions` is a frame just before the end, telling which side each turning face
    arrived from.
    """
    layer = sheet.layer.copy()
    normals = face_normals(sheet.faces, end_positions, sheet.cycles)
    for members, gn in plane_groups(sheet, end_positions, normals):
        mov = members[moving[members]]
        still = members[~moving[members]]
        if len(mov) == 0 or len(still) == 0:
            continue
        orient = facing(normals[members], gn)  # +1 / -1: each face's front along the plane normal
        world = layer[members] * orient
        w_still = world[~moving[members]]
        w_mov = world[moving[members]]
        plane_pt = end_positions[:, sheet.faces[members[0]][0]]
        centres = np.array([approach_positions[:, list(sheet.faces[f])].mean(axis=1) for f in mov])
        side = np.sign(np.sum(vec.mm(centres - plane_pt, gn)))
        if side >= 0:
            new = w_mov - w_mov.min() + w_still.max() + 1.0
        else:
            new = w_mov - w_mov.max() + w_still.min() - 1.0
        layer[mov] = new * orient[moving[members]]
    return layer


def in_plane(sheet: Sheet, positions: np.ndarray, members, gn: np.ndarray, only=None) -> dict[int, np.ndarray]:
    """Each face of a plane group as a (k, 2) polygon in that plane's own coordinates (with
    `only`, just those faces of it, in the same coordinates)."""
    first = sheet.faces[members[0]]
    origin = positions[:, first[0]]
    e1 = positions[:, first[1]] - origin
    e1 = e1 / vec.lnorm(e1)
    e2 = cross3(gn, e1)
    out = {}
    col = origin[:, None]
    which = members if only is None else only
    for f in which.tolist() if isinstance(which, np.ndarray) else which:
        xyz = positions[:, list(sheet.faces[f])] - col
        # (k, 2) C-ordered, as np.stack([...], axis=1) made it; each column one product as before.
        poly = np.empty((xyz.shape[1], 2))
        poly[:, 0] = vec.mm(e1, xyz)
        poly[:, 1] = vec.mm(e2, xyz)
        out[int(f)] = poly
    return out


def overlapping_pairs(sheet: Sheet) -> list[tuple[int, int, int]]:
    """Faces lying on each other in this state: (f, g, +1 if f is above g along f's normal else -1).

    The order is read along face f's front normal (FOLD's faceOrders read it along g's: the
    FOLD export converts).
    """
    out = []
    pos = sheet.positions
    normals = sheet.face_normals
    for members, gn in plane_groups(sheet, pos, normals):
        if len(members) < 2:
            continue
        flat = in_plane(sheet, pos, members, gn)
        world = {int(f): sheet.layer[f] * facing(normals[f], gn) for f in members}
        ms = [int(f) for f in members]
        for i, j in overlapping_polygons([flat[f] for f in ms], sheet.eps):
            f, g = ms[i], ms[j]
            above = 1 if world[f] > world[g] else -1
            along_f = above * int(facing(normals[f], gn))
            out.append((f, g, along_f))
    return out


def ties(sheet: Sheet) -> list[tuple[int, int]]:
    """Pairs of faces lying on each other with no order between them (should always be empty)."""
    out = []
    normals = sheet.face_normals
    for f, g, _ in overlapping_pairs(sheet):
        gn = normals[f]
        if abs(sheet.layer[f] * facing(normals[f], gn) - sheet.layer[g] * facing(normals[g], gn)) < 0.5:
            out.append((f, g))
    return out


def _clip(subject: np.ndarray, clip: np.ndarray, clip_ccw: bool | None = None) -> np.ndarray:
    """Intersection of two convex polygons (k, 2) (Sutherland-Hodgman); may be empty.

    clip_ccw is _ccw(clip) if the caller knows it."""
    return np.array(_clip_points(subject.tolist(), clip, clip_ccw), dtype=float).reshape(-1, 2)


def _clip_points(out: list, clip: np.ndarray, clip_ccw: bool | None = None) -> list:
    """_clip with the subject and the answer as lists of [x, y]. The arithmetic is on Python
    floats, the same IEEE operations numpy's scalars would do, without their overhead."""
    c = (clip if (_ccw(clip) if clip_ccw is None else clip_ccw) else clip[::-1]).tolist()
    for i in range(len(c)):
        (ax, ay), (bx, by) = c[i], c[(i + 1) % len(c)]
        if len(out) == 0:
            break
        inp, out = out, []
        dx, dy = bx - ax, by - ay
        # Each point's side of the edge once (it is p's side, then q's side of the edge before).
        side = [dx * (p[1] - ay) - dy * (p[0] - ax) for p in inp]
        k = len(inp)
        for j in range(k):
            sp, sq = side[j], side[j + 1 if j + 1 < k else 0]
            p = inp[j]
            if sp >= 0:
                out.append(p)
            if sp * sq < 0:
                q = inp[j + 1 if j + 1 < k else 0]
                t = sp / (sp - sq)
                out.append([p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t])
    return out


def _centre(points: list) -> tuple[float, float]:
    """The mean of [x, y] points as numpy's mean over axis 0 computes it (a running sum from the
    first point, then one division)."""
    sx, sy = points[0]
    for x, y in points[1:]:
        sx += x
        sy += y
    return sx / len(points), sy / len(points)


def _shared_centres(polys: list[np.ndarray], pairs: list[tuple[int, int]], ccw: list[bool]) -> list:
    """For each pair (i, j), the centre (2,) of the region polys[i] and polys[j] share (the
    subject clipped by the clip, ccw[j] its orientation), or None where it has under 3 corners.
    All pairs in one compiled call when numba is there (bit for bit the Python clip)."""
    kernel = clip_jit.compiled()
    if kernel is None or not pairs:
        out, as_lists = [], {}
        for i, j in pairs:
            if i not in as_lists:
                as_lists[i] = polys[i].tolist()
            region = _clip_points(as_lists[i], polys[j], ccw[j])
            out.append(np.array(_centre(region)) if len(region) >= 3 else None)
        return out
    k = max(len(p) for p in polys)
    verts = np.zeros((len(polys), k, 2))
    for i, p in enumerate(polys):
        verts[i, : len(p)] = p
    counts = np.array([len(p) for p in polys], dtype=np.int64)
    ii = np.array([i for i, _ in pairs], dtype=np.int64)
    jj = np.array([j for _, j in pairs], dtype=np.int64)
    sizes = np.empty(len(pairs), dtype=np.int64)
    centres = np.empty((len(pairs), 2))
    kernel(verts, counts, np.array(ccw, dtype=np.bool_), ii, jj, sizes, centres)
    out = []
    for m, (i, j) in enumerate(pairs):
        if sizes[m] < 0:  # did not fit the kernel's buffers: the Python clip
            region = _clip_points(polys[i].tolist(), polys[j], ccw[j])
            out.append(np.array(_centre(region)) if len(region) >= 3 else None)
        else:
            out.append(centres[m] if sizes[m] >= 3 else None)  # a row of this call's own array
    return out


_NEXT: dict[int, np.ndarray] = {}  # k -> [1, ..., k-1, 0]: np.roll(v, -1) as an index


def _ccw(poly: np.ndarray) -> bool:
    x, y = poly[:, 0], poly[:, 1]
    k = len(poly)
    nxt = _NEXT.get(k)
    if nxt is None:
        nxt = _NEXT[k] = np.roll(np.arange(k), -1)
    return float(vec.mm(x, y[nxt]) - vec.mm(y, x[nxt])) >= 0


def order_from_approach(sheet: Sheet, end_positions: np.ndarray, approach_positions: np.ndarray) -> np.ndarray:
    """Layer offsets (f,) for an end state, read off a frame just before it.

    Where faces come to lie on each other, the frame just before the end shows which is above:
    the paper cannot pass through itself, so the order it approaches in is the order it lands in.
    Faces that were already on each other keep their order (they are coplanar in both frames).
    Within each plane the pairwise orders are sorted into levels (a topological sort).
    """
    layer = sheet.layer.copy()
    normals = face_normals(sheet.faces, end_positions, sheet.cycles)
    eps = sheet.eps * ON_LINE
    for members, gn in plane_groups(sheet, end_positions, normals):
        if len(members) < 2:
            continue
        flat = in_plane(sheet, end_positions, members, gn)
        # Offsets turn with their faces: this is the order carried into the end state.
        old = {int(f): sheet.layer[f] * facing(normals[f], gn) for f in members}
        above: dict[int, set[int]] = {int(f): set() for f in members}
        ms = [int(f) for f in members]
        ccw: dict[int, bool] = {}
        frames: dict[int, tuple] = {}  # each face's affine frame, built once per call
        shared = []  # (f, g, centre of their shared region)
        polys = [flat[f] for f in ms]
        pairs = overlapping_polygons(polys, eps)
        for i, j in pairs:
            if ms[j] not in ccw:
                ccw[ms[j]] = _ccw(flat[ms[j]])
        kernel = heights_jit.compiled()
        margin = HEIGHT_MARGIN * max(sheet.size, 1.0)
        if kernel is not None and clip_jit.compiled() is not None:
            # The regions, heights and decisions on arrays, compiled: the same pairs added to
            # `above` in the same order as the loop below (tests/paper/test_order_heights.py).
            if pairs:
                _order_compiled(kernel, sheet, ms, polys, flat, pairs, [ccw.get(f, False) for f in ms], old, above,
                                approach_positions, gn, eps, margin)
            levels = _levels(above)
            orient = facing(normals[members], gn)
            for f, o in zip(members, orient):
                layer[f] = levels[int(f)] * o
            continue
        for (i, j), centre in zip(pairs, _shared_centres(polys, pairs, [ccw.get(f, False) for f in ms])):
            if centre is None:
                continue
            f, g = ms[i], ms[j]
            shared.append((f, g, centre))
            for h in (f, g):
                if h not in frames:
                    frames[h] = _affine_frame(sheet, h, flat[h])
        # As Python floats: the same values, compared pair by pair below without numpy's overhead.
        heights = _heights([(h, c2) for f, g, c2 in shared for h in (f, g)], frames, approach_positions, gn).tolist()
        for n, (f, g, c2) in enumerate(shared):
            hf, hg = heights[2 * n], heights[2 * n + 1]
            if abs(abs(hf - hg) - eps) <= margin:  # too close to call on batched rounding
                hf = _height(sheet, f, c2, flat[f], approach_positions, gn, frames[f])
                hg = _height(sheet, g, c2, flat[g], approach_positions, gn, frames[g])
            if abs(hf - hg) > eps:
                a, b = (f, g) if hf > hg else (g, f)
            elif old[f] != old[g]:
                a, b = (f, g) if old[f] > old[g] else (g, f)
            else:
                continue
            above[a].add(b)  # a lies above b along gn
        levels = _levels(above)
        orient = facing(normals[members], gn)
        for f, o in zip(members, orient):
            layer[f] = levels[int(f)] * o
    return layer


def _affine_frame(sheet: Sheet, f: int, poly2: np.ndarray) -> tuple[np.ndarray, list[int]]:
    """Face f's first, best-spread triangle: (its (3, 3) matrix of in-plane corners over ones,
    its vertices). Affine weights in it place a point of the plane on the face (faces are rigid)."""
    cyc = list(sheet.faces[f])
    best, tri = -1.0, (0, 1, 2)
    pts = poly2.tolist()  # Python floats: the same differences and products as numpy's scalars
    x0, y0 = pts[0]
    for j in range(1, len(cyc) - 1):
        for k in range(j + 1, len(cyc)):
            x1, y1, x2, y2 = pts[j][0] - x0, pts[j][1] - y0, pts[k][0] - x0, pts[k][1] - y0
            a = abs(x1 * y2 - y1 * x2)
            if a > best:
                best, tri = a, (0, j, k)
    m = np.ones((3, 3))
    m[:2] = poly2[list(tri)].T
    return m, [cyc[i] for i in tri]


def _height(sheet: Sheet, f: int, point2: np.ndarray, poly2: np.ndarray, approach: np.ndarray, gn: np.ndarray, frame=None) -> float:
    """Height along gn, in the approach frame, of the paper point of face f lying at point2.
    frame is _affine_frame(sheet, f, poly2) if the caller has it."""
    m, corners = _affine_frame(sheet, f, poly2) if frame is None else frame
    w = vec.solve(m, np.array([point2[0], point2[1], 1.0]))
    xyz = vec.mm(approach[:, corners], w)
    return float(vec.mm(xyz, gn))


def _heights(asks: list[tuple[int, np.ndarray]], frames: dict, approach: np.ndarray, gn: np.ndarray) -> np.ndarray:
    """_height of each (face, point (2,)) in `asks`, all at once: (n,). The same weights and
    heights bit for bit (vec's solve and products, stacked); order_from_approach still asks
    _height itself where a height is within rounding of its threshold."""
    if not asks:
        return np.zeros(0)
    # Each face's frame once, then picked per ask: the same stacked arrays as building them ask
    # by ask, so the same solves and products.
    row: dict[int, int] = {}
    for h, _ in asks:
        row.setdefault(h, len(row))
    at = np.fromiter((row[h] for h, _ in asks), dtype=np.intp, count=len(asks))
    m = np.stack([frames[h][0] for h in row])[at]
    rhs = np.ones((len(asks), 3, 1))
    rhs[:, :2, 0] = [c2 for _, c2 in asks]
    w = vec.solve(m, rhs[:, :, 0])
    corner_ids = np.array([frames[h][1] for h in row], dtype=np.intp)[at]  # (n, 3)
    corners = approach[:, corner_ids].transpose(1, 0, 2)  # (n, 3, 3): columns
    return vec.dot(vec.matvec(corners, w), gn)


def _order_compiled(kernel, sheet, ms, polys, flat, pairs, ccw, old, above, approach, gn, eps, margin) -> None:
    """order_from_approach's work on one plane's overlapping pairs, on arrays: the shared
    regions' centres (clip_jit, a pair that does not fit its buffers clipped in Python), the
    heights (heights_jit) and the decisions; the pairs whose region has under 3 corners dropped."""
    k = max(len(p) for p in polys)
    verts = np.zeros((len(polys), k, 2))
    for i, p in enumerate(polys):
        verts[i, : len(p)] = p
    counts = np.array([len(p) for p in polys], dtype=np.int64)
    ij = np.array(pairs, dtype=np.int64).reshape(-1, 2)
    ii, jj = np.ascontiguousarray(ij[:, 0]), np.ascontiguousarray(ij[:, 1])
    sizes = np.empty(len(ij), dtype=np.int64)
    centres = np.empty((len(ij), 2))
    clip_jit.compiled()(verts, counts, np.array(ccw, dtype=np.bool_), ii, jj, sizes, centres)
    for m in np.flatnonzero(sizes < 0).tolist():  # did not fit the kernel's buffers
        region = _clip_points(polys[ii[m]].tolist(), polys[jj[m]], ccw[jj[m]])
        sizes[m] = len(region)
        if len(region) >= 3:
            centres[m] = _centre(region)
    keep = sizes >= 3
    ii, jj, centres = ii[keep], jj[keep], np.ascontiguousarray(centres[keep])
    if not len(ii):
        return
    hf, hg = _pair_heights(kernel, sheet, ms, verts, counts, ii, jj, centres, approach, gn)
    msa = np.array(ms)
    shared = [(f, g, c) for f, g, c in zip(msa[ii].tolist(), msa[jj].tolist(), centres)]
    _decide(hf, hg, sheet, flat, shared, {}, old, above, approach, gn, eps, margin)


def _decide(hf, hg, sheet, flat, shared, frames, old, above, approach, gn, eps, margin) -> None:
    """order_from_approach's pair by pair decisions on arrays, from the pairs' heights (hf, hg):
    the same comparisons, the same pairs added to `above` in the same order."""
    for n in np.flatnonzero(np.abs(np.abs(hf - hg) - eps) <= margin).tolist():
        f, g, c2 = shared[n]  # too close to call on batched rounding: each height alone
        for h in (f, g):
            if h not in frames:
                frames[h] = _affine_frame(sheet, h, flat[h])
        hf[n] = _height(sheet, f, c2, flat[f], approach, gn, frames[f])
        hg[n] = _height(sheet, g, c2, flat[g], approach, gn, frames[g])
    fs = np.array([f for f, _, _ in shared])
    gs = np.array([g for _, g, _ in shared])
    of, og = np.array([old[f] for f in fs.tolist()]), np.array([old[g] for g in gs.tolist()])
    told = np.abs(hf - hg) > eps  # the approach tells; else the order carried in, if any
    a = np.where(told, np.where(hf > hg, fs, gs), np.where(of > og, fs, gs))
    b = np.where(a == fs, gs, fs)
    keep = told | (of != og)
    for x, y in zip(a[keep].tolist(), b[keep].tolist()):
        above[x].add(y)  # x lies above y along gn


def _pair_heights(kernel, sheet: Sheet, ms: list[int], verts: np.ndarray, counts: np.ndarray, ii: np.ndarray,
                  jj: np.ndarray, centres: np.ndarray, approach: np.ndarray, gn: np.ndarray):
    """(hf, hg): _height of faces ms[ii[m]] and ms[jj[m]] at centres[m], for every m, by the
    compiled kernel (heights_jit: the same heights to rounding); verts (n, k, 2) and counts (n,)
    are the plane's polygons ms, padded."""
    ids = np.zeros(verts.shape[:2], dtype=np.int64)
    for i, f in enumerate(ms):
        cyc = sheet.faces[f]
        ids[i, : len(cyc)] = cyc
    hf, hg = np.empty(len(ii)), np.empty(len(ii))
    kernel(verts, counts, ids, np.ascontiguousarray(ii, dtype=np.int64), np.ascontiguousarray(jj, dtype=np.int64),
           np.ascontiguousarray(centres, dtype=float), np.ascontiguousarray(approach, dtype=float),
           np.ascontiguousarray(gn, dtype=float), hf, hg)
    return hf, hg


def _levels(above: dict[int, set[int]]) -> dict[int, float]:
    """Integer levels with a > b for every a above b (longest path from the bottom)."""
    below_of = {f: set(bs) for f, bs in above.items()}
    level: dict[int, float] = {}
    visiting: set[int] = set()

    def depth(f: int) -> float:
        if f in level:
            return level[f]
        if f in visiting:  # a cycle: the motion passed the paper through itself; keep going
            return 0.0
        visiting.add(f)
        d = 0.0 if not below_of[f] else 1.0 + max(depth(b) for b in below_of[f])
        visiting.discard(f)
        level[f] = d
        return d

    for f in above:
        depth(f)
    return level
