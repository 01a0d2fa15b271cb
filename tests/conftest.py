"""The test suite's shared helper modules (tests/goldens.py) import as `goldens` however pytest
is started: pyproject's `pythonpath` says so for a run from the checkout's top, and this puts the
folder on sys.path for the rest (another rootdir or config file, --import-mode=importlib), so a
golden check run on its own, under another BLAS kernel say, collects as the whole suite does."""

import sys
from pathlib import Path

_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)
