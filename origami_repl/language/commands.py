"""The parsed commands: frozen dataclasses holding plain values.

A command is what the person asked for, nothing more: point names are not checked against the
model and defaults are not filled in (an omitted option is None or False), so a command prints
back exactly as typed and the interpreter alone decides what the defaults mean. Every command
keeps the tokens it was parsed from in `spans`, which equality ignores.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from .tokens import Span

# Defaults the language promises; the interpreter applies them to None/False options.
DEFAULT_SENSE = "valley"
DEFAULT_ANGLE = Fraction(180)
DEFAULT_SCOPE = "all"
DEFAULT_COUNT = 1  # undo / redo

Names = tuple[str, str]  # a PAIR or a SEGMENT: (first point, second point)


@dataclass(frozen=True)
class Command:
    """Base of every parsed command. `spans` is every token as typed (the command word first)."""

    spans: tuple[Span, ...] = field(default=(), compare=False, repr=False, kw_only=True)

    def to_text(self) -> str:
        """The canonical line for this command; parse_line(c.to_text()) == c."""
        from .parser import to_text  # the table that knows the syntax imports this module

        return to_text(self)


@dataclass(frozen=True)
class FoldOptions:
    """The options shared by diag and parallel; None/False means 'not given, use the default'.

    sense: 'valley' | 'mountain'; angle: degrees; move: the point whose side moves;
    scope: 'all' | 'flap'; flap_point: the point on the flap (only with scope 'flap');
    unfold: fold then unfold in the same step.
    """

    sense: str | None = None
    angle: Fraction | None = None
    move: str | None = None
    scope: str | None = None
    flap_point: str | None = None
    unfold: bool = False

    def __post_init__(self):
        # `flap P` is the only spelling of a flap point; anything else could not print back.
        if self.flap_point is not None and self.scope != "flap":
            raise ValueError("flap_point needs scope='flap'")

    @property
    def resolved_sense(self) -> str:
        return self.sense or DEFAULT_SENSE

    @property
    def resolved_angle(self) -> Fraction:
        return DEFAULT_ANGLE if self.angle is None else self.angle

    @property
    def resolved_scope(self) -> str:
        return self.scope or DEFAULT_SCOPE


@dataclass(frozen=True)
class New(Command):
    size: Fraction | None = None  # the side, the longer side, or the width (paper/shapes.py)
    corners: tuple[str, ...] | None = None  # names counter-clockwise from the lower left
    shape: str | None = None  # None: the square; 'rectangle', 'A4', '1:2', 'hexagon', ...
    height: Fraction | None = None  # a rectangle's height


@dataclass(frozen=True)
class PointOn(Command):
    name: str
    segment: Names
    t: Fraction


@dataclass(frozen=True)
class PointMid(Command):
    name: str
    pair: Names


@dataclass(frozen=True)
class PointCross(Command):
    name: str
    first: Names
    second: Names


@dataclass(frozen=True)
class PointBisect(Command):
    """Where the bisector of the angle first-vertex-last (at `vertex`) crosses the segment from
    first to last, or the line `line` when given (a kite fold's crease end)."""

    name: str
    first: str
    vertex: str
    last: str
    line: Names | None = None


@dataclass(frozen=True)
class Construction:
    """A crease stated by a single-fold construction (a Huzita-Justin operation), as typed.

    op: 'O1' `through P Q`; 'O2' `P onto Q`; 'O3' `line SEG onto SEG`; 'O4' `through P square
    to SEG`; 'O5' `P onto SEG through Q`; 'O6' `P onto SEG and Q onto SEG`; 'O7' `P onto SEG
    square to SEG`. p1, p2: the points in the order typed; l1, l2: the lines likewise.
    choose: which solution (1-based) or None; near: pick the crease passing nearest this point.
    """

    op: str
    p1: str | None = None
    p2: str | None = None
    l1: Names | None = None
    l2: Names | None = None
    choose: int | None = None
    near: str | None = None


@dataclass(frozen=True)
class PointFold(Command):
    """Where the crease of a construction crosses the line `line`, or without one where the
    construction's first point lands (issue 16)."""

    name: str
    construction: Construction
    line: Names | None = None


@dataclass(frozen=True)
class Fold(Command):
    """A basic fold whose crease is stated by a construction (issue 16)."""

    construction: Construction
    options: FoldOptions = FoldOptions()


@dataclass(frozen=True)
class PointSquare(Command):
    """On the line through `through` square to `to`: where it crosses `line`, or (no `line`)
    where it meets `to` itself, the foot of the perpendicular."""

    name: str
    to: Names
    through: str
    line: Names | None = None


@dataclass(frozen=True)
class Diag(Command):
    pair: Names
    options: FoldOptions = field(default_factory=FoldOptions)


@dataclass(frozen=True)
class Parallel(Command):
    segment: Names
    options: FoldOptions = field(default_factory=FoldOptions)


@dataclass(frozen=True)
class DriveClause:
    """`POINTS by diag|parallel PQ [sense] [ANGLE]`: points that follow one basic fold."""

    points: tuple[str, ...]
    kind: str  # 'diag' | 'parallel'
    pair: Names
    options: FoldOptions = field(default_factory=FoldOptions)


@dataclass(frozen=True)
class Compound(Command):
    """The paper's compound fold: driven points, solved points, and where the solved ones end."""

    drives: tuple[DriveClause, ...]
    solve: tuple[str, ...] = ()
    onto: tuple[str, ...] = ()


@dataclass(frozen=True)
class CreaseClause:
    """`SEG [valley|mountain]` in a collapse: the creases along SEG, in a sense (None: remembered)."""

    segment: Names
    sense: str | None = None


@dataclass(frozen=True)
class Collapse(Command):
    """Fold several existing creases at once; with none named, every flat remembered crease."""

    creases: tuple[CreaseClause, ...] = ()
    fix: str | None = None


@dataclass(frozen=True)
class Reverse(Command):
    """The inside or outside reverse fold of the tip beyond the crease through two points."""

    mode: str  # 'inside' | 'outside'
    segment: Names


@dataclass(frozen=True)
class Squash(Command):
    """The squash fold: the flap whose spine ends at the first point opens and lands it on the second."""

    pair: Names


@dataclass(frozen=True)
class Petal(Command):
    """The petal fold: the front flap's corner lifted over the crease through two points."""

    corner: str
    segment: Names


@dataclass(frozen=True)
class Rabbit(Command):
    """The rabbit ear of the triangle first-ear-last at its middle point, laid toward `toward`
    (None: toward the first point)."""

    first: str
    ear: str
    last: str
    toward: str | None = None


@dataclass(frozen=True)
class Flip(Command):
    pass


@dataclass(frozen=True)
class Unfold(Command):
    step: int


@dataclass(frozen=True)
class Frames(Command):
    count: int


@dataclass(frozen=True)
class View(Command):
    theta: Fraction


@dataclass(frozen=True)
class Rotate(Command):
    degrees: Fraction  # the turn in the paper's own plane, about the viewer's axis


@dataclass(frozen=True)
class Turn(Command):
    degrees: Fraction  # the turn about the vertical axis


@dataclass(frozen=True)
class Interp(Command):
    mode: str  # 'conditional' | 'linear'


@dataclass(frozen=True)
class Colors(Command):
    # Kept as typed ('712', 'white'); the display decides which colours exist.
    front: str
    back: str
    background: str | None = None


@dataclass(frozen=True)
class Preview(Command):
    enabled: bool


@dataclass(frozen=True)
class Outlines(Command):
    enabled: bool


@dataclass(frozen=True)
class Fit(Command):
    enabled: bool | str  # True (on), False (off) or "follow"


@dataclass(frozen=True)
class Show(Command):
    step: int | None = None
    frame: int | None = None  # only with a step


@dataclass(frozen=True)
class Play(Command):
    step: int | None = None


@dataclass(frozen=True)
class Steps(Command):
    pass


@dataclass(frozen=True)
class Check(Command):
    pass


@dataclass(frozen=True)
class Points(Command):
    pass


@dataclass(frozen=True)
class Export(Command):
    path: str
    format: str | None = None  # png gif apng fold text; None: the interpreter guesses from PATH
    scale: int | None = None
    delay: int | None = None  # milliseconds per frame
    loop: int | None = None  # 0 = forever
    force: bool = False
    hold: int | None = None  # extra milliseconds on each key frame (gif, apng)


@dataclass(frozen=True)
class Creases(Command):
    """Show the crease pattern, or write it as a PNG to `path`."""

    path: str | None = None
    scale: int | None = None
    force: bool = False


@dataclass(frozen=True)
class Save(Command):
    path: str
    force: bool = False


@dataclass(frozen=True)
class Load(Command):
    path: str


@dataclass(frozen=True)
class Undo(Command):
    count: int | None = None

    @property
    def times(self) -> int:
        return DEFAULT_COUNT if self.count is None else self.count


@dataclass(frozen=True)
class Redo(Command):
    count: int | None = None

    @property
    def times(self) -> int:
        return DEFAULT_COUNT if self.count is None else self.count


@dataclass(frozen=True)
class Help(Command):
    topic: str | None = None  # a canonical command name


@dataclass(frozen=True)
class Quit(Command):
    pass
