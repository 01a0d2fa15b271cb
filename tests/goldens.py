"""The golden files of the test suite: what each one is made from, how a test compares with it,
and the one command that writes them (tests only ever read them).

    python -m tests.regen_goldens                  # write every golden file
    python -m tests.regen_goldens --only crane     # just one (repeat --only for more)
    python -m tests.regen_goldens --list           # the names

Run it from the top of the checkout, on purpose, after a change that is meant to change the
pictures; then look at the new files (and `git diff --stat`) before committing them. No
environment variable makes a test write a golden file, so CI can never regenerate one by
accident: a missing golden file fails and names the command, and a mismatch fails and writes the
expected picture, the actual one and their difference beside the failure (the failure message
gives the folder).

The golden files:
    tests/data/golden/<session>.png          the key frames of every shipped session side by
                                             side: the flat sheet, then the end of every step
    tests/data/golden/preliminary_base_creases.png   its crease pattern (`creases`)
    tests/display/data/creased_square_plain.txt      a plain-text terminal preview
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
from PIL import Image

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
SESSIONS = sorted((ROOT / "sessions").glob("*.ori"))
GOLDEN_IMAGES = TESTS / "data" / "golden"
DISPLAY_DATA = TESTS / "display" / "data"
COMMAND = "python -m tests.regen_goldens"

DIFF_COLOUR = np.array([255, 0, 255], dtype=np.uint8)  # a differing pixel in the diff image


def key_strip(session: Path) -> np.ndarray:
    """The session's key frames (the flat sheet, then the end of every step) side by side, RGB."""
    from origami_repl.display.export import to_image
    from origami_repl.language.interpreter import Interpreter
    from origami_repl.timeline import FrameRef, render_ref

    doc = Interpreter(base_dir=session.parent).load_file(session)
    refs = [FrameRef(-1, 1)] + [FrameRef(i, s.frames) for i, s in enumerate(doc.steps)]
    return np.concatenate([np.asarray(to_image(render_ref(doc, r))) for r in refs], axis=1)


def crease_pattern(session: Path, workdir: Path) -> np.ndarray:
    """The picture `creases` writes for the loaded session, RGB (made in `workdir`)."""
    from origami_repl.language.interpreter import Interpreter

    it = Interpreter(base_dir=workdir)
    it.run_line(f"load {session}")
    it.run_line("creases cp.png")
    return np.asarray(Image.open(workdir / "cp.png").convert("RGB"))


def creased_square():
    """The display tests' creased unit square drawn at view 30 (a frame store)."""
    if str(TESTS / "display") not in sys.path:
        sys.path.insert(0, str(TESTS / "display"))
    from scenes import square_two_faces, view_of

    from origami_repl.display.render import render

    scene, positions = square_two_faces(creased=True)
    return render(scene, positions, view_of(30))


def creased_square_plain() -> str:
    """The creased square's plain preview at 64 x 32 characters."""
    from origami_repl.display.preview import preview_text

    return preview_text(creased_square(), 64, 32, "plain")


@dataclass(frozen=True)
class Golden:
    name: str
    path: Path
    make: Callable[[Path], "np.ndarray | str"]  # given a scratch folder

    @property
    def shown(self) -> str:
        try:
            return str(self.path.relative_to(ROOT))
        except ValueError:
            return str(self.path)


def _all() -> dict[str, Golden]:
    out = {}
    for session in SESSIONS:
        out[session.stem] = Golden(session.stem, GOLDEN_IMAGES / f"{session.stem}.png",
                                   lambda _tmp, s=session: key_strip(s))
    out["preliminary_base_creases"] = Golden(
        "preliminary_base_creases", GOLDEN_IMAGES / "preliminary_base_creases.png",
        lambda tmp: crease_pattern(ROOT / "sessions" / "preliminary_base.ori", tmp))
    out["creased_square_plain"] = Golden(
        "creased_square_plain", DISPLAY_DATA / "creased_square_plain.txt", lambda _tmp: creased_square_plain())
    return out


GOLDENS = _all()


def _missing(golden: Golden) -> str:
    return (f"no golden file {golden.shown}: make it with `{COMMAND} --only {golden.name}` "
            f"and look at it before committing it")


def read_image(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


def diff_image(expected: np.ndarray, actual: np.ndarray) -> np.ndarray:
    """Both pictures on one canvas (the larger of each side): the expected one dimmed to grey,
    every pixel that differs (or lies outside one of them) in magenta."""
    h, w = max(expected.shape[0], actual.shape[0]), max(expected.shape[1], actual.shape[1])
    canvas = np.zeros((h, w, 3), dtype=np.uint8)
    grey = expected.astype(np.float64).mean(axis=2) * 0.5 + 64
    canvas[: expected.shape[0], : expected.shape[1]] = grey.astype(np.uint8)[..., None]
    differ = np.ones((h, w), dtype=bool)
    eh, ew = min(expected.shape[0], actual.shape[0]), min(expected.shape[1], actual.shape[1])
    differ[:eh, :ew] = (expected[:eh, :ew] != actual[:eh, :ew]).any(axis=2)
    canvas[differ] = DIFF_COLOUR
    return canvas


def check_image(name: str, actual: np.ndarray, outdir: Path) -> None:
    """Fail unless `actual` is golden `name` pixel for pixel. On a mismatch the expected, the
    actual and the difference are written to `outdir` and the message names them."""
    import pytest

    __tracebackhide__ = True
    golden = GOLDENS[name]
    if not golden.path.exists():
        pytest.fail(_missing(golden))
    expected = read_image(golden.path)
    if expected.shape == actual.shape and np.array_equal(expected, actual):
        return
    outdir.mkdir(parents=True, exist_ok=True)
    paths = {kind: outdir / f"{name}-{kind}.png" for kind in ("expected", "actual", "diff")}
    Image.fromarray(expected).save(paths["expected"])
    Image.fromarray(np.ascontiguousarray(actual, dtype=np.uint8)).save(paths["actual"])
    Image.fromarray(diff_image(expected, actual)).save(paths["diff"])
    if expected.shape != actual.shape:
        what = f"the picture is {actual.shape[1]} x {actual.shape[0]}, the golden one {expected.shape[1]} x {expected.shape[0]}"
    else:
        where = np.argwhere((expected != actual).any(axis=2))
        what = f"{len(where)} pixels differ, the first at row, column {tuple(int(v) for v in where[0])}"
    pytest.fail(f"{name}: {what} ({golden.shown}).\nExpected, actual and difference (magenta) in {outdir}:\n"
                + "\n".join(f"  {p}" for p in paths.values())
                + f"\nIf the change is meant, regenerate with `{COMMAND} --only {name}` and look at it.")


def check_text(name: str, actual: str, outdir: Path) -> None:
    """Fail unless `actual` is golden text `name`; on a mismatch both are written to `outdir`."""
    import difflib

    import pytest

    __tracebackhide__ = True
    golden = GOLDENS[name]
    if not golden.path.exists():
        pytest.fail(_missing(golden))
    expected = golden.path.read_text(encoding="utf-8")
    if actual == expected:
        return
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / f"{name}-expected.txt").write_text(expected, encoding="utf-8")
    (outdir / f"{name}-actual.txt").write_text(actual, encoding="utf-8")
    diff = "".join(difflib.unified_diff(expected.splitlines(True), actual.splitlines(True), "expected", "actual"))
    (outdir / f"{name}.diff").write_text(diff, encoding="utf-8")
    pytest.fail(f"{name} differs from {golden.shown}; expected, actual and diff in {outdir}\n{diff[:2000]}"
                f"\nIf the change is meant, regenerate with `{COMMAND} --only {name}` and look at it.")


def regenerate(names: list[str] | None = None, out=print) -> int:
    """Write the golden files `names` (all by default); say for each whether it changed."""
    chosen = list(GOLDENS) if not names else names
    unknown = [n for n in chosen if n not in GOLDENS]
    if unknown:
        out(f"no golden named {', '.join(unknown)}; the names are: {', '.join(GOLDENS)}")
        return 2
    for name in chosen:
        golden = GOLDENS[name]
        with tempfile.TemporaryDirectory() as tmp:
            made = golden.make(Path(tmp))
        golden.path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(made, str):
            before = golden.path.read_text(encoding="utf-8") if golden.path.exists() else None
            if before != made:
                golden.path.write_text(made, encoding="utf-8")
            said = "new" if before is None else ("unchanged" if before == made else "changed")
        else:
            before = read_image(golden.path) if golden.path.exists() else None
            if before is None or before.shape != made.shape or not np.array_equal(before, made):
                Image.fromarray(made).save(golden.path)  # an unchanged file is left as it is
            if before is None:
                said = "new"
            elif before.shape != made.shape:
                said = f"changed size {before.shape[1]} x {before.shape[0]} -> {made.shape[1]} x {made.shape[0]}"
            else:
                n = int((before != made).any(axis=2).sum())
                said = "unchanged" if n == 0 else f"changed, {n} pixel{'s' if n > 1 else ''}"
        out(f"{golden.shown}: {said}")
    out("Look at every changed file before committing it.")
    return 0
