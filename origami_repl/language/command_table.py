"""The language's commands, each declared once: its names, help, grammar and what it does.

Every entry is one CommandSpec (registry.py): the words for a person (a summary for the command
list, a paragraph with an example for `help NAME`), the argument grammar that parses, prints and
completes it, the dataclass it parses to (commands.py), and its effect on the model (apply.py)
or its action on the session (actions.py). The order here is the order `help` lists them.
"""

from __future__ import annotations

from . import actions, apply
from . import commands as c
from .compound_syntax import CollapseBody, CompoundBody
from .construction_syntax import ConstructionBody
from .grammar import (
    Bare,
    Branch,
    Choice,
    Colour,
    Corners,
    Flag,
    Form,
    Integer,
    Keyed,
    Keyword,
    Number,
    Optional,
    Options,
    Path,
    Point,
    Pair,
    Segment,
    SheetShape,
    StepFrame,
    Topic,
    Word,
)
from .registry import DELAY_MAX, EXPORT_FORMATS, FRAMES_MAX, FRAMES_MIN, MIN_SHEET, SCALE_MAX, CommandSpec, register


def _switch(field: str, doc: str) -> Keyword:
    return Keyword(field, ("on", "off"), values={"on": True, "off": False}, doc=doc)


_FOLD_OPTIONS = Options(
    Choice("sense", ("valley", "mountain"), doc="the sense of the fold seen from the viewer (default valley)"),
    Bare(
        Number(
            "angle", "ANGLE", noun="the fold angle", lo=0, lo_open=True, hi=180, unit="degrees"
        ),
        doc="how far to fold, in degrees, greater than 0 and at most 180 (default 180: flat)",
    ),
    Keyed(
        "move",
        Point("move", needs="a point name on the side that moves"),
        example="move A",
        doc="the side holding point P is the side that moves",
    ),
    Choice(
        "scope",
        ("all", "flap"),
        then={"flap": Optional(Point("flap_point", needs="the point on the flap"))},
        doc="all: every layer the crease crosses moves (default); flap: only the flap holding P "
        "(default: the moving side's point), with the layers lying on it the way it turns",
    ),
    Flag("unfold", "unfold", doc="fold, then unfold in the same step, leaving the crease"),
    noun="fold option",
    into=c.FoldOptions,
    field="options",
    metavar="FOLDOPTS",
)

# The construction phrase of `fold` and `point NAME fold` (issue 16): the Huzita-Justin operations.
CONSTRUCTION_HELP = (
    "A CONSTRUCTION states a crease as a book does (the Huzita-Justin operations): "
    "`through P Q` the crease through two points; `P onto Q` P folded onto Q; "
    "`line SEG onto SEG` one line folded onto another (an edge onto an edge or a diagonal; "
    "crossing lines have two such creases, the bisector inside the angle the segments make is 1, "
    "the other 2); `through P square to SEG` through P at right angles to SEG; "
    "`P onto SEG through Q` P onto the line SEG with the crease through Q (0, 1 or 2 creases, "
    "numbered by where P lands along SEG from its first point); `P onto SEG and Q onto SEG` two "
    "points onto two lines at once (0 to 3 creases, numbered likewise); `P onto SEG square to SEG` "
    "P onto the first line with the crease at right angles to the second. Where there are several "
    "creases, `choose N` takes the N-th and `near P` the one passing nearest P; without either, "
    "the only one that crosses the paper with its point landing on it (for `point`: whose point "
    "lands on the paper, or with `cross SEG` that crosses SEG on the paper) is taken, "
    "else the creases are listed. Constructions are worked on the flat sheet: they are refused "
    "where the paper is folded between the points named."
)

SPECS: tuple[CommandSpec, ...] = (
    CommandSpec(
        "new",
        "Start again with a fresh sheet: a square ABCD, a rectangle, a named paper or a regular polygon.",
        "Starts a new model on a flat sheet, front side up, its corners named A B C D ... "
        "counter-clockwise from the lower left. `new SIZE` is a square of that side (leave it "
        "out for the default, 200); `new W H` or `new rectangle W H` a rectangle W wide and H "
        "high; `new A4`, `new letter` (both upright), `new dollar` (a bill, lying long) or a "
        "ratio `new 1:2` that rectangle with its longer side SIZE; `new triangle`, `square`, "
        "`pentagon`, `hexagon` or `octagon` that regular polygon, bottom side flat, SIZE its "
        "larger width or height. `corners P Q R ...` names the corners instead, one name a corner.\n"
        "Examples: new 200    new 297 210    new A4    new 1:3 150    new hexagon corners A B C D E F    "
        "new 200 corners A I G E",
        "new 200",
        c.New,
        (
            SheetShape(lo=MIN_SHEET),
            Optional(Corners()),
        ),
        effect=apply.new_sheet, shows=True,
    ),
    CommandSpec(
        "point",
        "Name a new point: along a segment, a midpoint, where two lines cross, on an angle's bisector or a square line.",
        "Defines a point to fold with. `on SEG T` is the point at fraction T of the way from the "
        "first to the second point of SEG; `mid PAIR` is the midpoint of two points; "
        "`cross SEG SEG` is where the lines through the two segments meet; `bisect P V Q` is where "
        "the bisector of the angle P-V-Q (its corner at V) crosses PQ, or the line through SEG "
        "with `cross SEG`: the end of the crease that folds side VP onto side VQ (a kite fold); "
        "`square SEG through P` is the foot of the line through P at right angles to SEG, or "
        "with `cross SEG` where that line crosses another; `fold CONSTRUCTION` is where the "
        "construction's first point lands, or with `cross SEG` where its crease crosses the line "
        "through SEG (see `help fold`): `point M fold B onto DA and F onto GH` is where Messer's construction "
        "lands corner B, dividing DA as cbrt 2 : 1 (F a third up BC, GH the upper third line); "
        "`point K fold line AB onto AC cross BC` is the end of a kite base's crease on BC.\n"
        "Examples: point E on AB 1/2    point F mid C D    point G cross AC BD    point P bisect E B O    "
        "point Z square BO through O cross BU    point M fold B onto DA and F onto GH    "
        "point K fold line AB onto AC cross BC",
        "point E on AB 1/2",
        None,
        (
            Point("name", "NAME", needs="a name for the new point", doc="the new point's name, e.g. E or E1"),
            Branch(
                {
                    "on": Form(
                        c.PointOn,
                        (
                            Segment("segment"),
                            Number(
                                "t", "T", noun="the fraction T", lo=0, hi=1,
                                doc="how far along SEG from its first point",
                            ),
                        ),
                        "point E on AB 1/2",
                    ),
                    "mid": Form(c.PointMid, (Pair("pair"),), "point E mid A C"),
                    "cross": Form(c.PointCross, (Segment("first"), Segment("second")), "point E cross AC BD"),
                    "bisect": Form(
                        c.PointBisect,
                        (
                            Point("first", "P", needs="the angle's first point",
                                  doc="a point on the angle's first side"),
                            Point("vertex", "V", needs="the angle's corner",
                                  doc="the corner of the angle, where the crease starts"),
                            Point("last", "Q", needs="the angle's last point",
                                  doc="a point on the angle's other side"),
                            Options(
                                Keyed(
                                    "cross",
                                    Segment("line", needs="two points on the line the bisector crosses"),
                                    example="cross R S",
                                    doc="where the bisector crosses the line through SEG (default: PQ)",
                                ),
                                noun="bisect option",
                            ),
                        ),
                        "point P bisect E B O",
                    ),
                    "square": Form(
                        c.PointSquare,
                        (
                            Segment("to", needs="two points on the line to stand square to"),
                            Word("through"),
                            Point("through", needs="the point the square line runs through",
                                  doc="the point the new line runs through"),
                            Options(
                                Keyed(
                                    "cross",
                                    Segment("line", needs="two points on the line it crosses"),
                                    example="cross B U",
                                    doc="where the square line crosses the line through SEG "
                                        "(default: where it meets the first line, the foot)",
                                ),
                                noun="square option",
                            ),
                        ),
                        "point Z square BO through O cross BU",
                    ),
                    "fold": Form(
                        c.PointFold,
                        (
                            ConstructionBody(),
                            Options(
                                Keyed(
                                    "cross",
                                    Segment("line", needs="two points on the line the crease crosses"),
                                    example="cross A B",
                                    doc="where the crease crosses the line through SEG (default: where "
                                        "the construction's first point lands)",
                                ),
                                noun="fold point option",
                            ),
                        ),
                        "point M fold B onto DA and F onto GH",
                    ),
                }
            ),
        ),
        effect=apply.new_point,
    ),
    CommandSpec(
        "diag",
        "Fold the first point onto the second (the paper's diagonal fold).",
        "Folds the paper so the first point lands on the second; the crease is the perpendicular "
        "bisector between them. Options, in any order: valley|mountain, an ANGLE in degrees, "
        "move P, all|flap [P], unfold.\nExample: diag A C mountain 90",
        "diag A C",
        c.Diag,
        (Pair("pair", doc="the point to move, then the point it lands on"), _FOLD_OPTIONS),
        effect=apply.diag, shows=True,
    ),
    CommandSpec(
        "parallel",
        "Fold along the crease through two points (the paper's parallel fold).",
        "Folds the paper along the line through the two points of SEG. Options, in any order: "
        "valley|mountain, an ANGLE in degrees, move P, all|flap [P], unfold.\n"
        "Example: parallel EF valley move A",
        "parallel EF",
        c.Parallel,
        (Segment("segment", doc="two points on the crease"), _FOLD_OPTIONS),
        effect=apply.parallel, shows=True,
    ),
    CommandSpec(
        "fold",
        "Fold along a crease stated by a construction: a point onto a line through a point, two points onto two lines, ...",
        CONSTRUCTION_HELP + " The side holding the point that lands moves (for `line` the first "
        "line's side); options as for diag: valley|mountain, an ANGLE in degrees, move P, "
        "all|flap [P], unfold.\n"
        "From real models: a kite base's first crease folds edge AB onto the diagonal AC "
        "(`fold line AB onto AC unfold`); a book fold lays edge BC on AD (`fold line BC onto AD`); "
        "the 60-degree fold of hexagons and equilateral triangles puts corner B on the centre line "
        "EF with the crease through A (`fold B onto EF through A`); Peter Messer's cube root of 2 "
        "puts corner B on edge DA and F, a third up BC, on the upper third line GH (`fold B onto DA "
        "and F onto GH`), B landing where it divides DA as cbrt 2 : 1.\n"
        "Examples: fold line AB onto AC unfold    fold line BC onto AD    fold B onto EF through A    "
        "fold through E square to AB    fold B onto DA and F onto GH unfold    "
        "fold D onto BC square to AB choose 1",
        "fold A onto BC through D",
        c.Fold,
        (ConstructionBody(), _FOLD_OPTIONS),
        effect=apply.fold, shows=True,
    ),
    CommandSpec(
        "compound",
        "A compound fold: some points follow basic folds, others are solved (the paper's 4.3).",
        "Moves the listed points as the named basic folds would and solves the points after "
        "`solve` in every frame from their distances to their neighbours (Newton's method), so "
        "the paper never stretches. `onto` says where each solved point ends. Without `solve` "
        "the points just follow their folds: the paper's naive Fig. 7, which stretches.\n"
        "Example: compound B by diag B F solve G onto A",
        "compound B by diag B F solve G onto A",
        c.Compound,
        (CompoundBody(),),
        effect=apply.compound, shows=True,
    ),
    CommandSpec(
        "collapse",
        "Fold several existing creases at once into the flat state they make.",
        "Folds creases made earlier (with fold-and-unfold) all together, as books collapse a "
        "pre-creased square into a base. Name each crease by two points on it, optionally with "
        "its sense; without any, every flat crease folds to the sense it was made with. `fix P` "
        "keeps the face holding P still. Every frame is solved so the paper never stretches.\n"
        "Example: collapse AC EG mountain FH mountain fix E",
        "collapse AC EG FH fix E",
        c.Collapse,
        (CollapseBody(),),
        effect=apply.collapse_creases, shows=True,
    ),
    CommandSpec(
        "reverse",
        "Reverse-fold the tip of a flap, inside or outside, along a crease through two points.",
        "The tip of the flap beyond the crease through the two points of SEG (drawn across both "
        "layers of the flap, from its folded edge to its open edge) is turned inside out: "
        "`inside` pushes it in between the flap's layers, `outside` wraps it around them. The "
        "tip is the side of the crease holding less paper. A crease leaning toward the tip (over "
        "90 degrees to the flap's folded edge on the body's side) takes only `inside`, one leaning "
        "back only `outside`, one square to the edge either. With rigid paper the flap opens flat "
        "at the crease on the way and closes again; the paper never stretches.\n"
        "Examples: reverse inside O H    reverse outside S P",
        "reverse inside O H",
        c.Reverse,
        (
            Keyword("mode", ("inside", "outside"), doc="inside: the tip goes between the layers; outside: around them"),
            Segment("segment", doc="two points on the crease, on the flap's top layer"),
        ),
        effect=apply.reverse, shows=True,
    ),
    CommandSpec(
        "squash",
        "Squash-fold a flap: open it and press its spine's end onto a point.",
        "The two-layer flap whose folded edge (spine) ends at the first point is opened and "
        "pressed flat so that point lands on the second, spread evenly about the spine's new "
        "line. The corner that stays is where the spine meets the perpendicular bisector of "
        "the two points; it must already be a corner of the paper's faces (crease through it "
        "first).\nExample: squash B F",
        "squash B F",
        c.Squash,
        (Pair("pair", doc="the end of the flap's spine, then the point it lands on"),),
        effect=apply.squash, shows=True,
    ),
    CommandSpec(
        "petal",
        "Petal-fold a flap: lift its corner over a crease, its sides coming in to the middle.",
        "The front flap whose bottom corner is the first point (a preliminary base's front "
        "layer) is lifted up over the crease through the two points of SEG, which lie on the "
        "flap's two folded edges; the flap's sides fold in along the creases from those points "
        "to the corner, their side corners meeting on the middle line, and the layer behind "
        "each side comes forward with it: the bird base's front. With rigid paper the flap "
        "goes up in 3-D on the way (at each crease point four creases flex together), so the "
        "motion passes through key states of that motion; every frame is solved so the paper "
        "never stretches.\nExample: petal B PQ",
        "petal B PQ",
        c.Petal,
        (
            Point("corner", needs="the flap's bottom corner", doc="the corner of the front flap that is lifted"),
            Segment("segment", doc="two points on the crease the corner is lifted over, one on each folded edge"),
        ),
        effect=apply.petal, shows=True,
    ),
    CommandSpec(
        "rabbit",
        "Rabbit-ear a triangle: fold the two sides at a corner down together, the corner rising as an ear laid to one side.",
        "The sides at the middle point's corner of the triangle (the ear) fold down to the "
        "line through the other two points at once, along the bisectors of their angles; the "
        "corner rises as a two-layer ear that is flattened toward the first point, or toward "
        "the point given with `toward`. The creases meet at the triangle's incenter: the two "
        "bisectors and the ear's spine are valleys, the one from the incenter to the side the "
        "ear lies on a mountain. Every layer lying wholly inside the triangle folds (a "
        "two-layer triangle folds both together); each region turns rigidly about the incenter "
        "along that corner's one motion, so the paper never stretches.\nExamples: rabbit A B C    rabbit A B C toward C",
        "rabbit A B C",
        c.Rabbit,
        (
            Point("first", "P", needs="the triangle's first corner", doc="a corner of the triangle, at the end of one side the ear folds"),
            Point("ear", "EAR", needs="the corner that becomes the ear", doc="the corner that rises and becomes the ear"),
            Point("last", "Q", needs="the triangle's third corner", doc="the triangle's third corner; the sides at EAR fold down to PQ"),
            Options(
                Keyed(
                    "toward",
                    Point("toward", needs="the corner the ear is laid toward"),
                    example="toward C",
                    doc="lay the ear toward P or Q (default: P)",
                ),
                noun="rabbit option",
            ),
        ),
        effect=apply.rabbit, shows=True,
    ),
    CommandSpec(
        "flip",
        "Turn the model over.",
        "Turns the whole model over as a step of its own (the paper's turn-over).\nExample: flip",
        "flip",
        c.Flip,
        effect=apply.flip, shows=True,
    ),
    CommandSpec(
        "unfold",
        "Unfold the fold made at an earlier step.",
        "Undoes the fold made at step STEP as a new step, leaving its crease.\nExample: unfold 2",
        "unfold 2",
        c.Unfold,
        (Integer("step", "STEP", noun="the step number", lo=1, doc="the step whose fold is unfolded"),),
        effect=apply.unfold, shows=True,
    ),
    CommandSpec(
        "frames",
        "Set how many images each step's animation has.",
        f"Sets the images per step, the two key frames included; at most {FRAMES_MAX} per step."
        "\nExample: frames 24",
        "frames 24",
        c.Frames,
        (
            Integer(
                "count", "N", noun="the number of frames", lo=FRAMES_MIN, hi=FRAMES_MAX,
                doc="images per step, keys included",
            ),
        ),
        effect=apply.frames, says=apply.setting_said("frames"),
    ),
    CommandSpec(
        "view",
        "Tilt the view about the x axis.",
        "Rotates the view about the screen's x axis by THETA degrees, from -180 to 180.\n"
        "Example: view -30",
        "view 30",
        c.View,
        (
            Number(
                "theta", "THETA", noun="the view angle", lo=-180, hi=180, unit="degrees",
                doc="rotation about x",
            ),
        ),
        effect=apply.view, says=apply.setting_said("view"), shows=True,
    ),
    CommandSpec(
        "rotate",
        "Turn the model in the paper's own plane.",
        "Turns the model about the viewer's axis by DEG degrees (counter-clockwise), from -180 "
        "to 180, before the other turns: a square is shown as a diamond, a cup upright. A view, "
        "not a fold: the steps and the FOLD export do not change.\nExample: rotate 45",
        "rotate 45",
        c.Rotate,
        (
            Number(
                "degrees", "DEG", noun="the rotate angle", lo=-180, hi=180, unit="degrees",
                doc="turn in the paper's plane",
            ),
        ),
        effect=apply.rotate, says=apply.setting_said("rotate"), shows=True,
    ),
    CommandSpec(
        "turn",
        "Turn the model about the vertical axis.",
        "Turns the model about the vertical axis by DEG degrees, from -180 to 180, after "
        "`rotate` and before the `view` tilt: turn 90 shows the model from its side. A view, "
        "not a fold: the steps and the FOLD export do not change.\nExample: turn 30",
        "turn 30",
        c.Turn,
        (
            Number(
                "degrees", "DEG", noun="the turn angle", lo=-180, hi=180, unit="degrees",
                doc="turn about the vertical axis",
            ),
        ),
        effect=apply.turn, says=apply.setting_said("turn"), shows=True,
    ),
    CommandSpec(
        "interp",
        "Choose how in-between frames are made.",
        "conditional keeps the paper unstretched between key frames (the paper's conditional "
        "keyframe animation); linear blends vertex positions straight.\nExample: interp linear",
        "interp conditional",
        c.Interp,
        (Keyword("mode", ("conditional", "linear"), doc="conditional or linear in-betweening"),),
        effect=apply.interp, says=apply.setting_said("interp"), shows=True,
    ),
    CommandSpec(
        "colors",
        "Set the front, back and background colours.",
        "Each colour is a 3-digit code of 0-7 levels (red, green, blue), like 712, or a colour "
        "word.\nExample: colors 712 777 000",
        "colors 712 777",
        c.Colors,
        (
            Colour("front", "FRONT", needs="a front colour", doc="colour of the paper's front"),
            Colour("back", "BACK", needs="a back colour", doc="colour of the paper's back"),
            Optional(Colour("background", "BACKGROUND", needs="a background colour", doc="colour behind the model")),
        ),
        aliases=("colours",),
        effect=apply.colors, says=apply.setting_said("colors"), shows=True,
    ),
    CommandSpec(
        "preview",
        "Show a preview after each fold, or not.",
        "With preview on, every fold is drawn as soon as it is typed.\nExample: preview off",
        "preview on",
        c.Preview,
        (_switch("enabled", "preview after each fold"),),
        effect=apply.preview, says=apply.setting_said("preview"),
    ),
    CommandSpec(
        "outlines",
        "Draw face outlines, or not.",
        "With outlines on, the edges of every face are drawn.\nExample: outlines on",
        "outlines on",
        c.Outlines,
        (_switch("enabled", "draw outlines"),),
        effect=apply.outlines, says=apply.setting_said("outlines"), shows=True,
    ),
    CommandSpec(
        "fit",
        "Fit the whole animation into the screen, follow the model step by step, or neither.",
        "With fit on, the view is scaled so every frame of the animation stays on screen. With "
        "fit follow, the camera follows the model: each step's frames fill the screen together "
        "with its neighbours', and the view glides (eased in and out) from one step's framing to "
        "the next, so a model that ends small, like the crane, ends large; every frame stays on "
        "screen. fit off keeps the sheet's own framing.\n"
        "Examples: fit on    fit follow",
        "fit on",
        c.Fit,
        (Keyword("enabled", ("on", "off", "follow"), values={"on": True, "off": False, "follow": "follow"},
                 doc="on: one view for the whole animation; follow: a camera that follows each step"),),
        effect=apply.fit, says=apply.setting_said("fit"), shows=True,
    ),
    CommandSpec(
        "show",
        "Draw the model now, after a step, or at one frame of a step.",
        "Without arguments draws the current model; `show 3` draws it after step 3; "
        "`show 3.5` draws frame 5 of step 3's animation.\nExample: show 3.5",
        "show 3.5",
        c.Show,
        (Optional(StepFrame("step", "frame", doc="a step, or a frame of a step (whole numbers from 1)")),),
        action=actions.show, replayed="skip",
    ),
    CommandSpec(
        "play",
        "Play the animation, from the start or of one step.",
        "Without arguments plays every step; `play 3` plays step 3 only.\nExample: play 3",
        "play 3",
        c.Play,
        (Optional(Integer("step", "STEP", noun="the step number", lo=1, doc="the step to play")),),
        action=actions.play, replayed="skip",
    ),
    CommandSpec("steps", "List the steps so far.", "Lists every step with its number.\nExample: steps", "steps", c.Steps, action=actions.steps, replayed="skip"),
    CommandSpec(
        "check",
        "Check the model for problems.",
        "Checks the model as it is now and reports anything wrong.\nExample: check",
        "check",
        c.Check,
        action=actions.check, replayed="skip",
    ),
    CommandSpec(
        "points", "List the named points.", "Lists every named point.\nExample: points", "points", c.Points,
        action=actions.points, replayed="skip",
    ),
    CommandSpec(
        "export",
        "Write the animation or the model to a file.",
        "Writes to PATH; FORMAT is png gif apng fold or text (guessed from PATH when left out). "
        "scale K enlarges images K times, delay MS sets milliseconds per frame, hold MS keeps "
        "each key frame (the flat sheet and every step's end) that much longer on screen, loop N "
        "repeats (0 = forever), force overwrites an existing file. Quote paths with spaces.\n"
        'Example: export "crane steps.gif" gif scale 2 delay 40 hold 600 loop 0',
        "export out.gif",
        c.Export,
        (
            Path("path", doc="the file to write"),
            Options(
                Choice("format", EXPORT_FORMATS, metavar="FORMAT", doc="the file format: png, gif, apng, fold or text"),
                Keyed(
                    "scale", Integer("scale", "K", noun="the scale", lo=1, hi=SCALE_MAX),
                    example="scale 2", doc=f"enlarge images K times, 1 to {SCALE_MAX}",
                ),
                Keyed(
                    "delay", Integer("delay", "MS", noun="the delay", lo=1, hi=DELAY_MAX, unit="milliseconds"),
                    example="delay 40", doc=f"milliseconds per frame, 1 to {DELAY_MAX}",
                ),
                Keyed(
                    "hold", Integer("hold", "MS", noun="the hold", lo=0, hi=DELAY_MAX, unit="milliseconds"),
                    example="hold 500", doc="extra milliseconds on each key frame (gif, apng)",
                ),
                Keyed(
                    "loop", Integer("loop", "N", noun="the loop count", lo=0),
                    example="loop 0", doc="times to repeat, 0 = forever",
                ),
                Flag("force", "force", doc="overwrite an existing file"),
                noun="export option",
            ),
        ),
        action=actions.export, replayed="skip",
    ),
    CommandSpec(
        "creases",
        "Show the crease pattern: the unfolded sheet with every crease made so far.",
        "Draws the flat sheet with its creases as books do: valley creases blue and dashed, "
        "mountain creases red with a dash and two dots, seen from the front. With PATH, writes "
        "it as a PNG instead (scale K enlarges it, force overwrites).\nExample: creases cp.png scale 2",
        "creases",
        c.Creases,
        (
            Optional(Path("path", doc="a PNG file to write the crease pattern to")),
            Options(
                Keyed(
                    "scale", Integer("scale", "K", noun="the scale", lo=1, hi=SCALE_MAX),
                    example="scale 2", doc=f"enlarge the image K times, 1 to {SCALE_MAX}",
                ),
                Flag("force", "force", doc="overwrite an existing file"),
                noun="creases option",
            ),
        ),
        action=actions.creases, replayed="skip",
    ),
    CommandSpec(
        "save",
        "Save the session as a text file of commands.",
        "Writes every command typed so far, comments included, to PATH; force overwrites an "
        "existing file.\nExample: save crane.ori",
        "save crane.ori",
        c.Save,
        (Path("path", doc="the session file"), Options(Flag("force", "force", doc="overwrite an existing file"), noun="save option")),
        action=actions.save, replayed="skip",
    ),
    CommandSpec(
        "load",
        "Replay a saved session.",
        "Reads a session file saved by `save` and runs its commands.\nExample: load crane.ori",
        "load crane.ori",
        c.Load,
        (Path("path", doc="the session file"),),
        action=actions.load,
    ),
    CommandSpec(
        "undo",
        "Take back the last steps.",
        "Takes back the last N steps (default 1); redo brings them back.\nExample: undo 2",
        "undo 2",
        c.Undo,
        (Optional(Integer("count", "N", noun="the number of commands to undo", lo=1, doc="how many commands (default 1)")),),
        action=actions.undo,
    ),
    CommandSpec(
        "redo",
        "Bring back steps taken back by undo.",
        "Brings back the last N undone steps (default 1).\nExample: redo",
        "redo 1",
        c.Redo,
        (Optional(Integer("count", "N", noun="the number of commands to redo", lo=1, doc="how many commands (default 1)")),),
        action=actions.redo,
    ),
    CommandSpec(
        "help",
        "List the commands, or explain one.",
        "Without arguments lists every command; `help diag` explains diag.\nExample: help diag",
        "help diag",
        c.Help,
        (Optional(Topic("topic", doc="a command name")),),
        action=actions.help_, replayed="skip",
    ),
    CommandSpec("quit", "Leave origami-repl.", "Leaves the program.\nExample: quit", "quit", c.Quit, aliases=("exit",), action=actions.quit_, replayed="stop"),
)

for _spec in SPECS:
    register(_spec)
