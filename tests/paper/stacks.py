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
