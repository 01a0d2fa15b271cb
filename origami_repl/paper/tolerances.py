"""The fold engine's tolerances, each defined once, with what it decides and why its value.

The numpy code (sheet.py, folds.py, keyed.py, collapse.py, ...) and the compiled Newton
(solver.py) import them from here. numba freezes a module global into a kernel when it compiles
it, and its on-disk cache does not notice when a value here changes, so the Newton kernel
reports the values it was built with (`solver.tolerances_seen`), and solver's build compares
them with KERNEL_TOLERANCES' before the kernel is used (tests/paper/test_tolerances.py checks
the same). Two numbers that happen to be equal but decide different things have two names.
"""

from __future__ import annotations

# Lengths. A sheet's eps (Sheet.eps, geometry.Tolerance) is EPS_RELATIVE * max(side, 1) *
# EPS_SCALE model units: positions are exact to ~1e-15 of the side, and folds accumulate
# rounding to ~1e-12, so a distance below 1e-8 of the side is rounding, not paper.
EPS_RELATIVE = 1e-9
EPS_SCALE = 10.0
# A vertex within ON_LINE sheet eps of a crease line (or a plane) lies on it: points found by
# constructions (intersections, a fold's reflections) land a few eps off the line they are on.
ON_LINE = 10

# Fold angles, in degrees. An edge whose fold angle is within SEAM_DEG of 0 is not folded, one
# within SEAM_DEG of +-180 is folded flat (canonical_angles, settled_fold_angles, edge_kind,
# Maekawa's count, the reverse and squash folds' spines): a change of the positions by 1e-12
# of the sheet turns a face's normal far less than that, so neither reading flips on rounding.
SEAM_DEG = 1e-6
# A target fold angle within ANGLE_CHANGE_DEG of the edge's angle now leaves that edge out of
# the motion (keyed legs, collapse): asking for the angle it has is no change.
ANGLE_CHANGE_DEG = 1e-6

# Planes. Two unit normals whose dot product is within PARALLEL of +-1 are parallel (layers'
# plane groups, rabbit_ear's flat faces): the faces of one plane agree to ~1e-12.
PARALLEL = 1e-9

# A normal's component of at most FACING (in size) is taken as zero when orienting a plane
# toward the viewer (geometry.viewer_facing): +z, else +y, else +x. Unit normals of faces in
# the table's plane have |n_z| = 1; structurally zero components come out near 1e-16.
FACING = 1e-9
# Overlap tests between faces' polygons (geometry.overlapping_polygons): a projection within
# UNSURE_MARGIN times the coordinates' scale of its threshold is left to the exact test
# (convex_overlap), so the fast pass never decides a comparison rounding could flip.
UNSURE_MARGIN = 1e-12
# The layer order's heights (layers.order_from_approach): a pair whose heights are within
# HEIGHT_MARGIN of the sheet's side of its threshold is decided again by layers._height itself.
HEIGHT_MARGIN = 1e-10

# Solving. The motion stretches the paper (a refusal) when some pair of points changes its
# distance by more than STRETCH relative in some frame (isometry.report).
STRETCH = 1e-9
# A Newton solution whose largest relative distance error is above SOLVED_RESIDUAL is no
# unstretched position (keyed, solver's path): converged solutions reach ~1e-16.
SOLVED_RESIDUAL = 1e-10
# Newton's stopping test: every relative distance error below NEWTON_TOL.
NEWTON_TOL = 1e-13
# Levenberg-Marquardt damping (solver.newton_batch and its compiled kernel alike): it starts at
# DAMPING_START times the mean diagonal of J^T J (plus DAMPING_GUARD, so a zero Jacobian at the
# flat start still damps), shrinks tenfold per accepted step down to DAMPING_FLOOR.
DAMPING_START = 1e-6
DAMPING_FLOOR = 1e-15
DAMPING_GUARD = 1e-30
# A solved point "jumps" (to the mirror root) between grid points when it moves more than
# SEED_JUMP times its seed does plus JUMP_SLACK times the scale of the positions.
SEED_JUMP = 3.0
JUMP_SLACK = 1e-3
# A keyed leg's solved path jumps where its largest stride between grid points is more than
# STRIDE_JUMP times the median stride plus STRIDE_SLACK sheet eps (a path at rest has strides
# of rounding only): a separate test from the one above, on the whole path once solved.
STRIDE_JUMP = 4.0
STRIDE_SLACK = 10

# The layer order at a fold's end is read off a frame just before it (order_from_approach):
# close enough that no face passes another after it, far enough that which way each face
# arrives is not rounding. Two values, kept as they were chosen: APPROACH_TURN for the folds
# whose motion is turns about creases (a basic fold at that fraction of its angle, a compound
# fold at that fraction of its path), APPROACH_LEG for the Newton-solved legs of keyed folds
# and collapses.
APPROACH_TURN = 0.99
APPROACH_LEG = 0.98

# The path's grid. A fraction t lies on grid point floor(t n + GRID_ROUND) (so k / n computed
# in floating point finds point k), and is that grid point when within GRID_HIT of it.
GRID_ROUND = 1e-12
GRID_HIT = 1e-15

# The values the compiled Newton has frozen in, in solver.tolerances_seen()'s order.
KERNEL_TOLERANCES = ("DAMPING_START", "DAMPING_FLOOR", "DAMPING_GUARD")


def kernel_tolerances() -> tuple:
    """The values the compiled Newton must see, as solver.tolerances_seen() returns them."""
    return tuple(globals()[name] for name in KERNEL_TOLERANCES)
