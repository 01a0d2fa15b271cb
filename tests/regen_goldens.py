"""Write the test suite's golden files, on purpose (the tests only compare with them).

    python -m tests.regen_goldens [--only NAME ...] [--list]

from the top of the checkout; see tests/goldens.py for what each golden file is. Look at every
file it reports as changed before committing it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import goldens  # noqa: E402  (tests/goldens.py, the module the tests use)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.regen_goldens", description=__doc__.splitlines()[0])
    parser.add_argument("--only", action="append", metavar="NAME",
                        help="regenerate just this golden (repeatable); --list shows the names")
    parser.add_argument("--list", action="store_true", help="list the golden names and files, write nothing")
    args = parser.parse_args(argv)
    if args.list:
        for name, golden in goldens.GOLDENS.items():
            print(f"{name:28} {golden.shown}")
        return 0
    return goldens.regenerate(args.only)


if __name__ == "__main__":
    sys.exit(main())
