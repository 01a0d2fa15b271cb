"""The document a session builds: the current sheet, its named points, the steps so far, the
settings, and the command lines that made them (what `save` writes).

A `Document` is an immutable value: every command that changes anything returns a new one, so a
failing command cannot leave a half-changed model, and undo is just going back to the previous
value.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from types import MappingProxyType
from typing import Mapping

from .paper.motion import CONDITIONAL
from .paper.points import PaperPoint
from .paper.shapes import Paper, corner_names, paper_of
from .paper.sheet import Sheet, new_sheet
from .paper.motion import Step

DEFAULT_SIZE = 200.0
DEFAULT_FRAMES = 9

# Limits: each is documented in the README and has a clear message when passed.
MAX_FRAMES_PER_STEP = 10000
MAX_STEPS = 2000
MAX_FACES = 4096
MAX_TOTAL_FRAMES = 200000


@dataclass(frozen=True)
class Settings:
    """How the animation is timed and drawn. Colours are 3-bit RGB triples (0..7 each)."""

    frames: int = DEFAULT_FRAMES
    view: float = 0.0  # tilt about the screen's x axis, degrees (applied last)
    rotate: float = 0.0  # turn in the paper's plane, about the viewer's axis z (applied first)
    turn: float = 0.0  # turn about the vertical axis y (between the two)
    interp: str = CONDITIONAL
    front: tuple[int, int, int] = (7, 1, 2)
    back: tuple[int, int, int] = (7, 7, 7)
    background: tuple[int, int, int] = (1, 1, 2)
    preview: bool = True
    outlines: bool = True
    fit: bool | str = False  # False, True (the whole animation) or "follow"


class LineLog:
    """The session's lines as a persistent list: appending is O(1) and shares every line before,
    so a session of N lines replays in O(N), not O(N^2)."""

    __slots__ = ("prev", "text", "size")

    def __init__(self, prev: "LineLog | None" = None, text: str | None = None):
        self.prev = prev
        self.text = text
        self.size = (prev.size if prev is not None else 0) + (text is not None)

    @classmethod
    def of(cls, lines) -> "LineLog":
        if isinstance(lines, LineLog):
            return lines
        log = cls()
        for line in lines:
            log = log.append(line)
        return log

    def append(self, text: str) -> "LineLog":
        return LineLog(self, text)

    def __len__(self) -> int:
        return self.size

    def to_tuple(self) -> tuple[str, ...]:
        out = []
        node = self
        while node is not None and node.text is not None:
            out.append(node.text)
            node = node.prev
        return tuple(reversed(out))


@dataclass(frozen=True, eq=False)
class Document:
    sheet: Sheet
    points: Mapping[str, PaperPoint]
    steps: tuple[Step, ...] = ()
    settings: Settings = field(default_factory=Settings)
    log: LineLog = field(default_factory=LineLog)
    # What the fresh sheet was, in words ('200 x 200 square', 'regular hexagon 200 across ...').
    paper_words: str = "200 x 200 square"

    def __post_init__(self):
        if not isinstance(self.points, MappingProxyType):
            object.__setattr__(self, "points", MappingProxyType(dict(self.points)))
        object.__setattr__(self, "log", LineLog.of(self.log))

    @cached_property
    def lines(self) -> tuple[str, ...]:
        """Every line of the session so far (comments too): what `save` writes."""
        return self.log.to_tuple()

    def with_line(self, line: str, **changes) -> "Document":
        """This document with `line` appended to its session text (and any other changes)."""
        return replace(self, log=self.log.append(line), **changes)

    @classmethod
    def new(
        cls,
        size: float = DEFAULT_SIZE,
        settings: Settings | None = None,
        lines: tuple[str, ...] = (),
        corners: tuple[str, ...] | None = None,
        paper: Paper | None = None,
    ) -> "Document":
        """A fresh sheet: `paper` (paper/shapes.py; default a square of side `size`) with its
        corners named `corners` counter-clockwise from the lower left (default A B C D ...)."""
        paper = paper or paper_of(None, size)
        n = paper.corners.shape[0]
        names = tuple(corners) if corners else corner_names(n)
        if len(names) != n:
            raise ValueError(f"a sheet with {n} corners needs {n} corner names, got {len(names)}")
        points = {name: PaperPoint(float(u), float(v)) for name, (u, v) in zip(names, paper.corners)}
        return cls(new_sheet(paper.corners, paper.size), points, (), settings or Settings(), LineLog.of(lines),
                   paper.words)

    def with_(self, **changes) -> "Document":
        return replace(self, **changes)

    @property
    def frame_count(self) -> int:
        """Images in the whole animation: consecutive steps share their key frame."""
        if not self.steps:
            return 1
        return 1 + sum(s.frames - 1 for s in self.steps)

    def same_state(self, other: "Document") -> bool:
        """True if the two documents hold the same model, steps, points and settings."""
        return (
            self.sheet is other.sheet
            and dict(self.points) == dict(other.points)
            and self.steps == other.steps
            and self.settings == other.settings
        )
