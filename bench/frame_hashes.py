"""Fingerprints of what every shipped session draws, to compare machines, BLAS kernels and paths.

    python -m bench.frame_hashes > here.txt
    OPENBLAS_CORETYPE=Prescott python -m bench.frame_hashes | diff here.txt -
    ORIGAMI_NO_JIT=1 python -m bench.frame_hashes | diff here.txt -

One line a session: a hash of its key frames' image strip (the golden tests' strip), of every
frame's frame store, and of every frame's vertex positions (their float64 bytes). The project
promises the same pictures on every CPU, BLAS kernel and thread count, and on the compiled and
the numpy path: the first two columns must not differ anywhere. Positions are computed with
arithmetic in a fixed order too; only numpy's sin and cos, which numpy picks by CPU, may move
them in the last bits on another processor, which the third column would show.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
for extra in (ROOT, ROOT / "tests"):
    if str(extra) not in sys.path:
        sys.path.insert(0, str(extra))

import goldens  # noqa: E402  (tests/goldens.py: the key-frame strip the golden tests compare)
from origami_repl.language.interpreter import Interpreter  # noqa: E402
from origami_repl.timeline import frame_refs, iter_frames, positions_at  # noqa: E402


def _short(h) -> str:
    return h.hexdigest()[:16]


def fingerprints(session: Path) -> tuple[str, str, str]:
    """(key strip, every frame's frame store, every frame's positions) hashes of one session."""
    strip = hashlib.sha256(np.ascontiguousarray(goldens.key_strip(session)).tobytes())
    doc = Interpreter(base_dir=session.parent).load_file(session)
    frames, positions = hashlib.sha256(), hashlib.sha256()
    for store in iter_frames(doc):
        frames.update(store.planes.tobytes())
    for ref in frame_refs(doc):
        positions.update(np.ascontiguousarray(positions_at(doc, ref)[1], dtype=np.float64).tobytes())
    return _short(strip), _short(frames), _short(positions)


def main() -> int:
    for session in sorted((ROOT / "sessions").glob("*.ori")):
        print(session.stem, *fingerprints(session))
    return 0


if __name__ == "__main__":
    sys.exit(main())
