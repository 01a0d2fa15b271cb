"""Text -> command -> text: canonical lines print back unchanged, and every command prints to
a line that parses back to it."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from command_strategies import commands, commands_of
from origami_repl.language import COMMANDS, Colors, Diag, Export, FoldOptions, Parallel, Save, parse_line, to_text
from origami_repl.language.numeric import TypedNumber

CANONICAL = [
    "new",
    "new 200",
    "new 0.5",
    "point E on AB 1/2",
    "point E1 on E1 F2 0.25",
    "point F mid D C",
    "point G cross AC BD",
    "point G cross A10 C B D3",
    "point P bisect E B O",
    "point X bisect R A O cross RS",
    "point Z square BO through O cross BU",
    "point F square AB through P",
    "diag A C",
    "diag E1 F2",
    "diag A C valley",
    "diag A C mountain 90 move A flap B unfold",
    "diag A C 22.5 all",
    "diag A C flap",
    "parallel EF",
    "parallel E1 F",
    "parallel o n",
    "parallel EF mountain 45 move E all unfold",
    "fold through E F",
    "fold A onto C mountain",
    "fold line AB onto AC unfold",
    "fold through E square to AB",
    "fold A onto BC through D choose 2",
    "fold B onto DA and F onto GH near E valley 90",
    "fold A1 onto B C2 square to AB move A1",
    "point M fold B onto DA and F onto GH",
    "point X fold A onto BC through D choose 1 cross AB",
    "point Y fold through E square to AB cross CD",
    "new 200 corners A I G E",
    "compound B by diag B F solve G onto A",
    "compound B by diag B F and G by diag G A",
    "compound B G by parallel CH mountain 90 and A by diag A C 45 solve X Y onto E F",
    "collapse",
    "collapse fix E",
    "collapse AC EG mountain FH valley fix E",
    "reverse inside OH",
    "reverse outside P1 Q",
    "squash B F",
    "squash B1 F2",
    "petal B PQ",
    "petal B1 P2 Q",
    "rabbit A B C",
    "rabbit A1 B C2 toward C2",
    "creases",
    "creases cp.png scale 2 force",
    "flip",
    "unfold 2",
    "frames 24",
    "view -30",
    "view 1e1",
    "rotate 45",
    "rotate -22.5",
    "turn 90",
    "interp conditional",
    "interp linear",
    "colors 712 000",
    "colors 712 000 white",
    "preview on",
    "preview off",
    "outlines on",
    "outlines off",
    "fit on",
    "fit off",
    "fit follow",
    "show",
    "show 3",
    "show 3.5",
    "play",
    "play 3",
    "steps",
    "check",
    "points",
    "export out.gif",
    "export ~/anim/crane-1_a.gif gif scale 2 delay 40 loop 0 force",
    'export "my crane.apng" apng',
    'save "a#b.ori" force',
    "save crane.ori",
    "load crane.ori",
    "undo",
    "undo 2",
    "redo",
    "redo 3",
    "help",
    "help diag",
    "quit",
]


def test_canonical_table_covers_every_command():
    assert {line.split()[0] for line in CANONICAL} == set(COMMANDS)


@pytest.mark.parametrize("line", CANONICAL)
def test_canonical_line_prints_back_unchanged(line):
    cmd = parse_line(line)
    assert to_text(cmd) == line
    assert cmd.to_text() == line
    assert parse_line(to_text(cmd)) == cmd


@pytest.mark.parametrize(
    "typed, canonical",
    [
        ("  diag   AC  ", "diag A C"),
        ("parallel E F", "parallel EF"),
        ("diag A C unfold flap B 90 move A mountain", "diag A C mountain 90 move A flap B unfold"),
        ("export out.gif force loop 0 gif", "export out.gif gif loop 0 force"),
        ('export "out.gif"', "export out.gif"),
        ("colours 712 000", "colors 712 000"),
        ("exit", "quit"),
        ("help colours", "help colors"),
        ("point G cross A C B D", "point G cross AC BD"),
        ("new 0.50  # half", "new 0.50"),
        ("rabbit  A B   C toward   A", "rabbit A B C toward A"),
    ],
)
def test_any_spelling_prints_canonically(typed, canonical):
    assert to_text(parse_line(typed)) == canonical


def test_built_commands_print_canonically():
    from fractions import Fraction

    assert to_text(Diag(("A", "C"), FoldOptions(angle=Fraction(1, 3)))) == "diag A C 1/3"
    assert to_text(Parallel(("o", "n"))) == "parallel o n"  # not the keyword `on`
    assert to_text(Save("my file.ori")) == 'save "my file.ori"'
    assert to_text(Colors("712", "000")) == "colors 712 000"
    assert to_text(Export("x.gif", loop=0)) == "export x.gif loop 0"


@pytest.mark.parametrize(
    "cmd",
    [Save('a"b'), Save(""), Save("a\nb"), Diag(("A", "BC")), Colors("7 1", "000"), Export("x", format="jpg")],
)
def test_commands_that_cannot_be_typed_refuse_to_print(cmd):
    with pytest.raises(ValueError):
        to_text(cmd)


@settings(max_examples=600, deadline=None)
@given(commands)
def test_every_command_prints_to_a_line_that_parses_back(cmd):
    line = to_text(cmd)
    again = parse_line(line)
    assert again == cmd
    assert to_text(again) == line  # canonical text is a fixed point


@pytest.mark.parametrize("name", list(COMMANDS))
def test_each_command_round_trips(name):
    @settings(max_examples=40, deadline=None)
    @given(commands_of(COMMANDS[name]))
    def check(cmd):
        assert parse_line(to_text(cmd)) == cmd

    check()


@pytest.mark.parametrize("text", ["0.5", "1/2", "5e-1", "0.50", "+.5"])
def test_numbers_print_as_typed(text):
    cmd = parse_line(f"new {text}")
    assert isinstance(cmd.size, TypedNumber)
    assert to_text(cmd) == f"new {text}"
