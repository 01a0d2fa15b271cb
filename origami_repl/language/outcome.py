"""What a line did, for the shell to show: the one value every command's action returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..timeline import FrameRef
from . import commands as c


@dataclass
class Outcome:
    """What a line did, for the shell to show.

    text: a report to print; show: a frame to preview; play: a step (1-based) or 0 for all;
    changed: the document changed; quit: the person asked to leave; written: files written;
    note: what a fold did beyond what it was told, said after its picture (a flap taking the
    layers lying over it).
    """

    text: str = ""
    show: FrameRef | None = None
    play: int | None = None
    changed: bool = False
    quit: bool = False
    written: list[Path] = field(default_factory=list)
    command: c.Command | None = None
    # A picture that is not a frame (the crease pattern): called with the preview's sample
    # spacing in pixels, so thin lines can be drawn wide enough to survive it.
    picture: Callable[[float], object] | None = None
    note: str = ""
