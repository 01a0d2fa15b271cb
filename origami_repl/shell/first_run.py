"""Whether this run must first compile the numba kernels (their cache is empty), to say so.

The kernels are compiled once per installation and cached beside the package (numba's
cache=True); until then a replay spends about 15 s compiling before its first frame,
which a new user would otherwise take for a hang.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

# The kernel every drawn frame calls (display/_jit.py): its cache index is there once compiled.
FRAME_KERNEL = "frame_packed"

NOTE = ("origami-repl: compiling the folding and drawing kernels, once (about 15 s); "
        "they are cached for every later run")


def kernels_uncompiled(package: Path | None = None) -> bool:
    """True if the drawing kernels will be compiled by this run: numba is there and used, the
    package folder is writable (where numba caches them) and holds no cached frame kernel.
    False when it cannot tell (numba caching elsewhere), so the note is never a false alarm."""
    if os.environ.get("ORIGAMI_NO_JIT", "") not in ("", "0"):
        return False
    if importlib.util.find_spec("numba") is None:
        return False
    if package is None:
        from .. import display

        package = Path(display.__file__).parent
    if not os.access(package, os.W_OK):
        return False
    return not any((package / "__pycache__").glob(f"_jit.{FRAME_KERNEL}-*.nbi"))
