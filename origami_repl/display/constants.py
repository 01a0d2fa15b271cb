"""The renderer's numbers, each defined once: the screen, the sub-pixel grid, the depth keys and
the tolerances that decide edge-on faces, levels and outlines.

projection.py, raster.py, outline.py, framestore.py, fast.py and the compiled kernels (_jit.py)
all import them from here. numba freezes a module global into a kernel when it compiles it, and
its on-disk cache does not notice when a value here changes, so the kernels report the values
they were built with (`_jit.constants_seen`) and fast.kernels() compares them with these before
the kernels are used (tests/display/test_constants.py checks the same).
"""

from __future__ import annotations

import numpy as np

# The frame store: 256 x 256 pixels, pixel X covering [X - 0.5, X + 0.5], sampled at X.
SIZE = 256
SCREEN_CENTRE = (1 + SIZE) / 2  # 128.5: halfway between the first and last pixel centres
MAX_BRIGHTNESS = 7  # brightness levels 0..7 (section 5.4)

# Brightness is floor(8 S2 / S1 + BRIGHTNESS_NUDGE) (section 5.4): the decision point of each
# level k sits 1e-9 below k, so a ratio that is structurally a level boundary k / 8 (cos 60 =
# 1/2), computed a few ulps either side of it, is level k whatever its last bits; only a ratio
# within ~1e-11 of k / 8 - 1e-9/8, which no fold makes on purpose, could go either way.
BRIGHTNESS_NUDGE = 1e-9
# An adjacent-overlap area ratio this small counts as edge-on (0), not as a sign.
EDGE_ON = 1e-9
# A face whose unit front normal has |n_z| at most this is edge-on (section 5.3): neither front
# nor back, it covers no pixel. Structurally edge-on faces have |n_z| of a few 1e-17; a
# change of the positions by 1e-12 relative moves n_z by ~1e-11.
FACE_EDGE_ON = 1e-9

# The sub-pixel grid of snapped screen coordinates (projection.snap), and the guard band
# (pixels) coordinates are clamped to, so integer edge functions cannot overflow.
SUBPIXEL = 256
GUARD = 2.0 ** 21

# Depth order (section 5.5) compares each face's plane, depth = A X + B Y + C in screen units,
# with A, B, C rounded to multiples of 2^-DEPTH_BITS (projection.face_planes): coplanar faces get
# the same three integers (their floats agree to ~1e-13, a quantum is 1.5e-5), so they tie
# exactly and their layers decide; A, B are clamped to +-SLOPE_LIMIT (a face that steep is within
# 2e-6 of edge-on) and C to +-DEPTH_LIMIT screen units, which keeps every depth an int64 with
# room for the layer rank below it (RANK_BITS, raster.py).
DEPTH_BITS = 16
DEPTH_SCALE = 2.0 ** DEPTH_BITS
SLOPE_LIMIT = 2.0 ** 19
DEPTH_LIMIT = 2.0 ** 29
RANK_BITS = 16  # the layer rank's bits below the depth in a key
EMPTY = np.iinfo(np.int64).min  # the depth key of a pixel no face covers

# Outlines: |n_f . n_g| above COPLANAR means two faces lie in one plane; a pixel boundary whose
# midpoint is within ON_EDGE screen units of a projected edge is on it.
COPLANAR = 1 - 1e-9
ON_EDGE = 1.0

# The raster kernel's work buffers run this many entries past the 65536 pixels (it writes four
# rows' spans at a time); the numpy side allocates them, so both must agree, or unchecked
# compiled code writes out of bounds.
PAD = 8

# What the kernels must have been compiled with, in this order (_jit.constants_seen).
# (COPLANAR, FACE_EDGE_ON and BRIGHTNESS_NUDGE reach them as arguments: fast._packed_view.)
KERNEL_CONSTANTS = ("SIZE", "SUBPIXEL", "GUARD", "DEPTH_BITS", "DEPTH_SCALE", "SLOPE_LIMIT", "DEPTH_LIMIT",
                    "RANK_BITS", "MAX_BRIGHTNESS", "EMPTY", "ON_EDGE", "PAD")


def kernel_constants() -> tuple:
    """The values the compiled kernels must see, as _jit.constants_seen() returns them."""
    return tuple(globals()[name] for name in KERNEL_CONSTANTS)
