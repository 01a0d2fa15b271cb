"""What lies where in a flat folded state: the layers at a point, top first (for hand checks)."""

import numpy as np


def stack_at(sheet, x):
    """The paper points lying at the flat model's point x (2,), top (nearest +z) first."""
    out = []
    for f, cyc in enumerate(sheet.faces):
        pos, uv = sheet.positions[:2, list(cyc)].T, sheet.paper[list(cyc)]
        d = np.roll(pos, -1, axis=0) - pos
        cross = d[:, 0] * (x[1] - pos[:, 1]) - d[:, 1] * (x[0] - pos[:, 0])
        if not ((cross > 1e-6).all() or (cross < -1e-6).all()):
            continue
        m = np.linalg.lstsq(np.c_[pos[:3], np.ones(3)], np.c_[uv[:3]], rcond=None)[0]
        out.append((float(sheet.layer[f] * sheet.face_normals[f, 2]), np.array([*x, 1.0]) @ m))
    return [uv for _, uv in sorted(out, key=lambda t: -t[0])]


def pierced(faces, pos, margin=1e-6):
    """(face, face, edge) where an edge of one face crosses the inside of another face: the paper
    passing through itself (faces touching along a shared edge or corner do not count)."""
    edges = sorted({(min(a, b), max(a, b)) for cyc in faces for a, b in zip(cyc, cyc[1:] + cyc[:1])})
    owner = {}
    for f, cyc in enumerate(faces):
        for a, b in zip(cyc, cyc[1:] + cyc[:1]):
            owner.setdefault((min(a, b), max(a, b)), f)
    ea = np.array([e[0] for e in edges])
    eb = np.array([e[1] for e in edges])
    out = []
    for g, cg in enumerate(faces):
        p = pos[:, list(cg)]
        n = np.cross(p, np.roll(p, -1, axis=1), axis=0).sum(axis=1)  # Newell: first corners may be in line
        n /= np.linalg.norm(n)
        da, db = n @ (pos[:, ea] - p[:, [0]]), n @ (pos[:, eb] - p[:, [0]])
        cand = (da * db < 0) & (np.minimum(np.abs(da), np.abs(db)) >= margin)
        cand &= ~(np.isin(ea, cg) & np.isin(eb, cg))
        for k in np.flatnonzero(cand):
            x = pos[:, ea[k]] + (pos[:, eb[k]] - pos[:, ea[k]]) * da[k] / (da[k] - db[k])
            sides = np.roll(p, -1, axis=1) - p
            inside = np.cross(sides.T, (x[:, None] - p).T) @ n > margin * np.linalg.norm(sides, axis=0)
            if inside.all():
                out.append((owner[edges[k]], g, edges[k]))
    return out


def departures(step, frames=51):
    """Pairs (above, below) of faces lying on each other when the step starts that pass through
    each other as it starts (by its second frame): wherever two layers overlap, the upper one
    must stay on the upper side of the lower one. Coplanar layers pass through each other without
    any edge crossing a face (a flap turned the wrong way off a stack), so `pierced` misses this."""
    from origami_repl.paper.geometry import convex_overlap
    from origami_repl.paper.layers import _clip, in_plane, plane_groups
    from origami_repl.paper.traditional import _kabsch

    s = step.start
    pos0, pos1 = s.positions, step.all_frames(frames=frames)[1]
    normals = s.face_normals
    out = []
    for members, gn in plane_groups(s, pos0, normals):
        if len(members) < 2:
            continue
        flat = in_plane(s, pos0, members, gn)
        first = s.faces[members[0]]
        origin = pos0[:, first[0]]
        e1 = pos0[:, first[1]] - origin
        e1 = e1 / np.linalg.norm(e1)
        e2 = np.cross(gn, e1)
        height = {int(f): s.layer[f] * (normals[f] @ gn) for f in members}
        ms = [int(f) for f in members]
        for i, f in enumerate(ms):
            for g in ms[i + 1 :]:
                if height[f] == height[g] or not convex_overlap(flat[f], flat[g], s.eps):
                    continue
                region = _clip(flat[f], flat[g])
                if len(region) < 3:
                    continue
                top, low = (f, g) if height[f] > height[g] else (g, f)
                c = region.mean(axis=0)
                x = origin + c[0] * e1 + c[1] * e2
                moved = []
                for h in (top, low):
                    idx = list(s.faces[h])
                    r, t = _kabsch(pos0[:, idx], pos1[:, idx])
                    moved.append((r @ x[:, None] + t)[:, 0])
                r_low, _ = _kabsch(pos0[:, list(s.faces[low])], pos1[:, list(s.faces[low])])
                if (moved[0] - moved[1]) @ (r_low @ gn) < -s.eps * 10:
                    out.append((top, low))
    return out


def world_z(sheet):
    """(f,) each face's stacking height seen from the viewer (+z)."""
    return sheet.layer * sheet.face_normals[:, 2]


def face_named(sheet, pts, *names):
    """The one face whose corners are exactly the named points."""
    from origami_repl.paper.compound import vertex_of

    want = {vertex_of(sheet, pts, n) for n in names}
    (f,) = [k for k, c in enumerate(sheet.faces) if set(c) == want]
    return f


def mirror(x, a, b):
    """The point x mirrored in the line through a and b (all in one plane; a fold's end, by hand)."""
    x, a, b = (np.asarray(v, dtype=float) for v in (x, a, b))
    u = (b - a) / np.linalg.norm(b - a)
    r = x - a
    return a + 2 * (r @ u) * u - r


def assert_unstretched_and_continuous(step):
    """Every frame keeps the paper's distances to 1e-9, and the motion never jumps: the largest
    move between frames shrinks when the frames double, and is near the typical one."""
    from origami_repl.paper.isometry import report

    frames = np.asarray(step.all_frames(frames=97))
    assert report(step.start, frames).max_rel_err <= 1e-9, step.text
    stride = lambda f: np.linalg.norm(np.diff(f, axis=0), axis=1).max()
    finer = np.asarray(step.all_frames(frames=193))
    assert stride(finer) <= 0.6 * stride(frames), step.text
    assert stride(frames) <= 2.0 * np.median(np.linalg.norm(np.diff(frames, axis=0), axis=1).max(axis=1)), step.text
