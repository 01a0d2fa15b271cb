"""Every command and every option parses to the value the interpreter will be given."""

from fractions import Fraction

import pytest

from origami_repl.language import (
    Check,
    Colors,
    Diag,
    Export,
    Fit,
    Flip,
    FoldOptions,
    Frames,
    Help,
    Interp,
    Load,
    New,
    Outlines,
    Parallel,
    Play,
    PointBisect,
    PointCross,
    PointSquare,
    PointMid,
    PointOn,
    Points,
    Preview,
    Quit,
    Redo,
    Save,
    Show,
    Steps,
    TypedNumber,
    Undo,
    Unfold,
    View,
    parse_line,
    parse_with_comment,
    span_of,
)

F = Fraction

CASES = [
    ("new", New()),
    ("new 200", New(F(200))),
    ("new 0.5", New(F(1, 2))),
    ("new 1e3", New(F(1000))),
    ("new 2.5E-1", New(F(1, 4))),
    ("new 1/3", New(F(1, 3))),
    ("new .5", New(F(1, 2))),
    ("new +7", New(F(7))),
    ("point E on AB 1/2", PointOn("E", ("A", "B"), F(1, 2))),
    ("point E on A B 0", PointOn("E", ("A", "B"), F(0))),
    ("point E1 on E1F2 1", PointOn("E1", ("E1", "F2"), F(1))),
    ("point e on ab 0.25", PointOn("e", ("a", "b"), F(1, 4))),
    ("point F mid D C", PointMid("F", ("D", "C"))),
    ("point F mid DC", PointMid("F", ("D", "C"))),
    ("point G cross AC BD", PointCross("G", ("A", "C"), ("B", "D"))),
    ("point G cross A C B D", PointCross("G", ("A", "C"), ("B", "D"))),
    ("point G cross AC B D", PointCross("G", ("A", "C"), ("B", "D"))),
    ("point G cross A10 C B D3", PointCross("G", ("A10", "C"), ("B", "D3"))),
    ("point P bisect E B O", PointBisect("P", "E", "B", "O")),
    ("point X bisect R A O cross RS", PointBisect("X", "R", "A", "O", ("R", "S"))),
    ("point X bisect R A O cross R S", PointBisect("X", "R", "A", "O", ("R", "S"))),
    ("point Z square BO through O cross BU", PointSquare("Z", ("B", "O"), "O", ("B", "U"))),
    ("point F square AB through P", PointSquare("F", ("A", "B"), "P")),
    ("point Z square B O through O cross B U", PointSquare("Z", ("B", "O"), "O", ("B", "U"))),
    ("diag A C", Diag(("A", "C"))),
    ("diag AC", Diag(("A", "C"))),
    ("diag E1F2", Diag(("E1", "F2"))),
    ("diag A C valley", Diag(("A", "C"), FoldOptions(sense="valley"))),
    ("diag A C mountain", Diag(("A", "C"), FoldOptions(sense="mountain"))),
    ("diag A C 90", Diag(("A", "C"), FoldOptions(angle=F(90)))),
    ("diag A C 180", Diag(("A", "C"), FoldOptions(angle=F(180)))),
    ("diag A C 22.5", Diag(("A", "C"), FoldOptions(angle=F(45, 2)))),
    ("diag A C move A", Diag(("A", "C"), FoldOptions(move="A"))),
    ("diag A C all", Diag(("A", "C"), FoldOptions(scope="all"))),
    ("diag A C flap", Diag(("A", "C"), FoldOptions(scope="flap"))),
    ("diag A C flap B", Diag(("A", "C"), FoldOptions(scope="flap", flap_point="B"))),
    ("diag A C unfold", Diag(("A", "C"), FoldOptions(unfold=True))),
    (
        "diag A C unfold flap B 90 move A mountain",
        Diag(("A", "C"), FoldOptions("mountain", F(90), "A", "flap", "B", True)),
    ),
    ("diag A C flap 90", Diag(("A", "C"), FoldOptions(angle=F(90), scope="flap"))),
    ("parallel EF", Parallel(("E", "F"))),
    ("parallel E F", Parallel(("E", "F"))),
    ("parallel EF mountain 45 move E all unfold", Parallel(("E", "F"), FoldOptions("mountain", F(45), "E", "all", None, True))),
    ("flip", Flip()),
    ("unfold 2", Unfold(2)),
    ("frames 2", Frames(2)),
    ("frames 10000", Frames(10000)),
    ("view -180", View(F(-180))),
    ("view 180", View(F(180))),
    ("view -22.5", View(F(-45, 2))),
    ("interp conditional", Interp("conditional")),
    ("interp linear", Interp("linear")),
    ("colors 712 000", Colors("712", "000")),
    ("colors 712 000 777", Colors("712", "000", "777")),
    ("colours white navy black", Colors("white", "navy", "black")),
    ("preview on", Preview(True)),
    ("preview off", Preview(False)),
    ("outlines on", Outlines(True)),
    ("outlines off", Outlines(False)),
    ("fit on", Fit(True)),
    ("fit off", Fit(False)),
    ("fit follow", Fit("follow")),
    ("show", Show()),
    ("show 3", Show(3)),
    ("show 3.5", Show(3, 5)),
    ("show 12.40", Show(12, 40)),
    ("play", Play()),
    ("play 4", Play(4)),
    ("steps", Steps()),
    ("check", Check()),
    ("points", Points()),
    ("export out.gif", Export("out.gif")),
    ("export ~/anim/crane-1_a.gif gif", Export("~/anim/crane-1_a.gif", "gif")),
    ('export "my crane.apng" apng', Export("my crane.apng", "apng")),
    ("export out.png png scale 1", Export("out.png", "png", scale=1)),
    ("export out.gif delay 40 loop 0 scale 16 force", Export("out.gif", scale=16, delay=40, loop=0, force=True)),
    ("export out.fold fold", Export("out.fold", "fold")),
    ("export out.txt text force", Export("out.txt", "text", force=True)),
    ("export out.gif loop 3 delay 10000", Export("out.gif", delay=10000, loop=3)),
    ("export gif gif", Export("gif", "gif")),
    ("save crane.ori", Save("crane.ori")),
    ("save crane.ori force", Save("crane.ori", True)),
    ('save "a b#c.ori"', Save("a b#c.ori")),
    ("load crane.ori", Load("crane.ori")),
    ("load \u6298\u308a\u7d19.ori", Load("\u6298\u308a\u7d19.ori")),
    ("undo", Undo()),
    ("undo 3", Undo(3)),
    ("redo", Redo()),
    ("redo 2", Redo(2)),
    ("help", Help()),
    ("help diag", Help("diag")),
    ("help colours", Help("colors")),
    ("help exit", Help("quit")),
    ("quit", Quit()),
    ("exit", Quit()),
]


@pytest.mark.parametrize("line, expected", CASES, ids=[c[0] for c in CASES])
def test_parses_to(line, expected):
    assert parse_line(line) == expected


@pytest.mark.parametrize("line", ["", "   ", "\t", "# a comment", "   # indented comment", "#"])
def test_blank_and_comment_lines_are_none(line):
    assert parse_line(line) is None


def test_trailing_comment_is_stripped():
    assert parse_line("diag A C   # A onto C") == Diag(("A", "C"))
    assert parse_line("diag A C#no space") == Diag(("A", "C"))
    assert parse_with_comment("diag A C  # A onto C ") == (Diag(("A", "C")), "A onto C")
    assert parse_with_comment("# just this") == (None, "just this")
    assert parse_with_comment("flip") == (Flip(), None)


def test_whitespace_of_any_kind_separates():
    assert parse_line("  diag\tA\u3000C  ") == Diag(("A", "C"))


def test_numbers_are_exact_and_keep_their_text():
    cmd = parse_line("point E on AB 0.10")
    assert cmd.t == Fraction(1, 10)
    assert isinstance(cmd.t, Fraction) and isinstance(cmd.t, TypedNumber)
    assert cmd.t.text == "0.10" and str(cmd.t) == "0.10"
    assert parse_line("point E on AB 1/3").t == Fraction(1, 3)
    # 0.1 in binary floating point is not 1/10; here it is.
    assert parse_line("view 0.1").theta * 10 == 1


def test_typed_number_copies_and_pickles_with_its_text():
    import copy
    import pickle

    n = TypedNumber("2.50")
    assert copy.deepcopy(n).text == "2.50"
    assert pickle.loads(pickle.dumps(n)).text == "2.50"
    assert hash(n) == hash(Fraction(5, 2))


def test_equality_ignores_positions():
    assert parse_line("diag A C") == parse_line("   diag   AC   # x")
    assert hash(parse_line("diag A C")) == hash(parse_line("diag AC"))


def test_explicit_default_is_kept_apart_from_omitted():
    # The interpreter applies defaults; the command keeps what was typed so it prints back.
    assert parse_line("diag A C valley") != parse_line("diag A C")
    assert parse_line("diag A C").options.resolved_sense == "valley"
    assert parse_line("diag A C").options.resolved_angle == 180
    assert parse_line("diag A C").options.resolved_scope == "all"
    assert parse_line("undo").times == 1 and parse_line("undo 4").times == 4


def test_spans_record_every_token():
    cmd = parse_line("diag  AC mountain  # x")
    assert [(s.text, s.column, s.width, s.role) for s in cmd.spans] == [
        ("diag", 1, 4, "command"),
        ("AC", 7, 2, "pair"),
        ("mountain", 10, 8, "keyword"),
    ]


@pytest.mark.parametrize(
    "line, name, where",
    [
        ("diag A C", "A", (6, 1)),
        ("diag A C", "C", (8, 1)),
        ("diag AC", "C", (7, 1)),
        ("parallel E1F22", "F22", (12, 3)),
        ("parallel E1F22", "E1", (10, 2)),
        ("point G cross AC BD", "G", (7, 1)),
        ("point G cross AC BD", "D", (19, 1)),
        ("diag A C move B flap D", "B", (15, 1)),
        ("diag A C move B flap D", "D", (22, 1)),
        ("diag A C", "Q", None),
    ],
)
def test_span_of(line, name, where):
    assert span_of(parse_line(line), name) == where


def test_span_of_a_built_command_is_none():
    assert span_of(Diag(("A", "C")), "A") is None


def test_keyword_spelled_points_on_must_be_apart():
    # `on` is a keyword, so the points o and n are typed `o n`.
    assert parse_line("parallel o n") == Parallel(("o", "n"))
    assert parse_line("parallel o n").to_text() == "parallel o n"


def test_fold_options_invariant():
    with pytest.raises(ValueError):
        FoldOptions(flap_point="B")
