"""Every error: the column and width it points at and the words a person reads."""

import pytest

from origami_repl.errors import ParseError
from origami_repl.language import format_error, parse_line, suggest_name

L1001 = "x" * 1001
LONG_NUMBER = "1" * 41

# (line, column, width, message fragment)
ERRORS = [
    # unknown commands, with suggestions
    ("daig A C", 1, 4, "unknown command 'daig'; did you mean 'diag'?"),
    ("Diag A C", 1, 4, "did you mean 'diag'?"),
    ("paralel EF", 1, 7, "did you mean 'parallel'?"),
    ("expor out.gif", 1, 5, "did you mean 'export'?"),
    ("colour 712 000", 1, 6, "did you mean 'colours'?"),
    ("zzzz", 1, 4, "unknown command 'zzzz'; type 'help'"),
    ("A C", 1, 1, "unknown command 'A'"),
    ('"diag" A C', 1, 6, "unknown command"),
    ("  flipp", 3, 5, "did you mean 'flip'?"),
    # missing arguments: just after the line end
    ("diag", 5, 1, "diag needs two points, e.g. 'diag A C'"),
    ("diag A", 7, 1, "diag needs two points, e.g. 'diag A C'"),
    ("diag   # nothing", 5, 1, "diag needs two points"),
    ("parallel", 9, 1, "parallel needs two points, e.g. 'parallel EF'"),
    ("point", 6, 1, "point needs a name for the new point"),
    ("point E", 8, 1, "point needs 'on', 'mid', 'cross', 'bisect', 'square' or 'fold'"),
    ("point E on AB", 14, 1, "point needs the fraction T (from 0 to 1), e.g. 'point E on AB 1/2'"),
    ("point E mid A", 14, 1, "e.g. 'point E mid A C'"),
    ("point E cross AB", 17, 1, "e.g. 'point E cross AC BD'"),
    ("unfold", 7, 1, "unfold needs the step number"),
    ("frames", 7, 1, "frames needs the number of frames (from 2 to 10000)"),
    ("view", 5, 1, "view needs the view angle"),
    ("interp", 7, 1, "interp needs 'conditional' or 'linear'"),
    ("colors", 7, 1, "colors needs a front colour"),
    ("colors 712", 11, 1, "colors needs a back colour"),
    ("preview", 8, 1, "preview needs 'on' or 'off'"),
    ("export", 7, 1, "export needs a file path"),
    ("save", 5, 1, "save needs a file path"),
    ("load", 5, 1, "load needs a file path"),
    ("diag A C move", 14, 1, "'move' needs a point name"),
    ("export out.gif scale", 21, 1, "'scale' needs the scale (from 1 to 16), e.g. 'scale 2'"),
    ("export out.gif delay", 21, 1, "'delay' needs the delay"),
    ("export out.gif loop", 20, 1, "'loop' needs the loop count"),
    ("export out.gif hold", 20, 1, "'hold' needs the hold"),
    ("rabbit A B", 11, 1, "rabbit needs the triangle's third corner, e.g. 'rabbit A B C'"),
    ("rabbit A B C toward", 20, 1, "'toward' needs the corner the ear is laid toward, e.g. 'toward C'"),
    ("rabbit ABC", 8, 3, "'ABC' is 3 points (A B C); expected the triangle's first corner"),
    ("rabbit A B C towards C", 14, 7, "unknown rabbit option 'towards'; did you mean 'toward'?"),
    # extra tokens
    ("flip x", 6, 1, "unexpected 'x' after 'flip' (flip takes no arguments)"),
    ("steps 3", 7, 1, "unexpected '3' after 'steps'"),
    ("quit now", 6, 3, "unexpected 'now' after 'quit'"),
    ("interp linear x", 15, 1, "unexpected 'x' after 'interp linear'"),
    ("new abc", 5, 3, "expected a size, W H, a paper ('A4', 'letter', 'dollar' or 'W:H') or a polygon"),
    ("new hex", 5, 3, "or 'octagon'), got 'hex'; did you mean 'hexagon'?"),
    ("new hexagon corners A B C D", 28, 1, "new needs 6 corner names (a hexagon has 6 corners)"),
    ("new triangle corners A B C D", 28, 1, "a triangle has 3 corners, so 'corners' takes 3 names"),
    ("new rectangle 297", 18, 1, "new needs the sheet's width and height, e.g. 'new rectangle 297 210'"),
    ("new 297 0.1", 9, 3, "is too thin: the long side may be at most 1000 times the short one"),
    ("new 1:2000", 5, 6, "is too thin"),
    ("new 200 corners A B C", 22, 1, "new needs 4 corner names (a square has 4 corners)"),
    ("new corners A B C C", 19, 1, "the 4 corners need 4 different names"),
    ("compound B by fold B F", 15, 4, "expected 'diag' or 'parallel', got 'fold'"),
    ("compound B by diag B F solve G onto A C", 39, 1, "unexpected 'C'"),
    ("compound B by diag B F solve G H onto A", 40, 1, "compound needs where each solved point ends"),
    ("compound B by diag B F 200", 24, 3, "the fold angle must be greater than 0 and at most 180"),
    ("show x", 6, 1, "usage: show [STEP[.FRAME]]"),
    ("undo x", 6, 1, "unexpected 'x' after 'undo'"),
    ("colors 712 000 777 7", 20, 1, "unexpected '7' after 'colors 712 000 777'"),
    ("point E mid A C D", 17, 1, "usage: point NAME mid PAIR"),
    ("point Z square BO", 18, 1, "e.g. 'point Z square BO through O cross BU'"),
    ("point Z square BO thru O", 19, 4, "expected 'through', got 'thru'"),
    ("point E on AB 1/2 x", 19, 1, "usage: point NAME on SEG T"),
    ("load a.ori force", 12, 5, "unexpected 'force' after 'load a.ori'"),
    # fold options
    ("diag A C vally", 10, 5, "unknown fold option 'vally'; did you mean 'valley'?"),
    ("diag A C vally", 10, 5, "(valid: valley|mountain, ANGLE, move P, all|flap [P], unfold)"),
    ("diag A C Valley", 10, 6, "did you mean 'valley'?"),
    ("diag A C B", 10, 1, "unknown fold option 'B'"),
    ("diag A C valley valley", 17, 6, "'valley' is given twice"),
    ("diag A C valley mountain", 17, 8, "'mountain' conflicts with 'valley'"),
    ("diag A C all flap", 14, 4, "'flap' conflicts with 'all'"),
    ("diag A C flap B all", 17, 3, "'all' conflicts with 'flap'"),
    ("diag A C unfold unfold", 17, 6, "'unfold' is given twice"),
    ("diag A C move A move B", 17, 4, "'move' is given twice"),
    ("diag A C 90 45", 13, 2, "a second ANGLE '45'"),
    ("diag A C 0", 10, 1, "the fold angle must be greater than 0 and at most 180 degrees, got '0'"),
    ("diag A C 180.5", 10, 5, "at most 180"),
    ("diag A C -90", 10, 3, "the fold angle must be"),
    ("diag A C nan", 10, 3, "the fold angle must be a finite number, got 'nan'"),
    ("diag A C inf", 10, 3, "finite number"),
    ("diag A C -Infinity", 10, 9, "finite number"),
    ("diag A C move all", 15, 3, "expected a point name on the side that moves, got the keyword 'all'"),
    ("diag A C move 5", 15, 1, "got the number '5'"),
    ("parallel EF flap 9x", 18, 2, "expected the fold angle (a number like 90, 0.5 or 1/3), got '9x'"),
    # points and pairs
    ("diag on", 6, 2, "expected two points, got the keyword 'on'"),
    ("diag all", 6, 3, "got the keyword 'all'"),
    ("diag ABC", 6, 3, "'ABC' is 3 points (A B C); expected two points, like 'AB' or 'A B'"),
    ("diag A BC", 8, 2, "'BC' is 2 points (B C); expected a second point"),
    ("diag 5 C", 6, 1, "expected two points, got the number '5'"),
    ("diag A 5", 8, 1, "expected a second point, got the number '5'"),
    ("diag \u00c4 C", 6, 1, "a letter, then optional digits"),
    ("diag A_1 C", 6, 3, "a letter, then optional digits"),
    ('diag "A" C', 6, 3, "expected two points"),
    ("point AB on CD 1/2", 7, 2, "'AB' is 2 points (A B); expected a name for the new point"),
    ("point on on AB 1/2", 7, 2, "expected a name for the new point, got the keyword 'on'"),
    ("point E onn AB 1/2", 9, 3, "expected 'on', 'mid', 'cross', 'bisect', 'square' or 'fold', got 'onn'; did you mean 'on'?"),
    ("point E at AB 1/2", 9, 2, "expected 'on', 'mid', 'cross', 'bisect', 'square' or 'fold', got 'at'"),
    ("point G cross AC BCD", 18, 3, "'BCD' is 3 points"),
    # numbers
    ("point E on AB 1.5", 15, 3, "the fraction T must be from 0 to 1, got '1.5'"),
    ("point E on AB -0.1", 15, 4, "from 0 to 1"),
    ("point E on AB half", 15, 4, "expected the fraction T (a number like 90, 0.5 or 1/3), got 'half'"),
    ("new -1", 5, 2, "the sheet size must be at least 0.001, got '-1'"),
    ("new 0", 5, 1, "at least 0.001"),
    ("new 1e-9", 5, 4, "the sheet size must be at least 0.001, got '1e-9'"),
    ("new nan", 5, 3, "the sheet size must be a finite number, got 'nan'"),
    ("new NaN", 5, 3, "finite number"),
    ("new inf", 5, 3, "finite number"),
    ("new +inf", 5, 4, "finite number"),
    ("new 1e999", 5, 5, "'1e999' is out of range"),
    ("new 1e-999", 5, 6, "out of range"),
    ("new 1/0", 5, 3, "'1/0' divides by zero"),
    ("new 1.5/2", 5, 5, "expected the sheet size"),
    ("new 1_000", 5, 5, "expected the sheet size"),
    ("new \u0663", 5, 1, "expected a size"),  # an Arabic-Indic digit is not a digit here
    (f"new {LONG_NUMBER}", 5, 41, "is too long for a number (more than 40 characters)"),
    ("view 200", 6, 3, "the view angle must be from -180 to 180 degrees, got '200'"),
    ("view -180.01", 6, 7, "from -180 to 180"),
    ("frames 1", 8, 1, "the number of frames must be from 2 to 10000, got '1'"),
    ("frames 10001", 8, 5, "from 2 to 10000"),
    ("frames 2.5", 8, 3, "expected the number of frames (a whole number), got '2.5'"),
    ("frames 1e3", 8, 3, "a whole number"),
    ("frames nan", 8, 3, "finite number"),
    ("frames all", 8, 3, "a whole number"),
    (f"frames {LONG_NUMBER}", 8, 41, "too long"),
    ("unfold 0", 8, 1, "the step number must be at least 1, got '0'"),
    ("undo 0", 6, 1, "the number of commands to undo must be at least 1, got '0'"),
    ("undo -1", 6, 2, "at least 1"),
    ("redo 0", 6, 1, "the number of commands to redo must be at least 1"),
    ("play 0", 6, 1, "the step number must be at least 1"),
    ("show 0", 6, 1, "the step number must be at least 1, got '0'"),
    ("show 3.0", 6, 3, "the frame number must be at least 1, got '3.0'"),
    ("show 3.5.1", 6, 5, "expected STEP or STEP.FRAME in whole numbers, like 3 or 3.5"),
    ("show 3/4", 6, 3, "STEP or STEP.FRAME"),
    ("show nan", 6, 3, "finite number"),
    (f"show {LONG_NUMBER}", 6, 41, "too long"),
    # keywords
    ("interp Linear", 8, 6, "expected 'conditional' or 'linear', got 'Linear'; did you mean 'linear'?"),
    ("interp cond", 8, 4, "did you mean 'conditional'?"),
    ("interp A", 8, 1, "expected 'conditional' or 'linear', got 'A'"),
    ("preview maybe", 9, 5, "expected 'on' or 'off', got 'maybe'"),
    ("fit yes", 5, 3, "expected 'on', 'off' or 'follow'"),
    ("outlines of", 10, 2, "did you mean 'off'?"),
    ("help daig", 6, 4, "unknown command 'daig'; did you mean 'diag'?"),
    ("help me", 6, 2, "unknown command 'me'"),
    # colours
    ("colors @ 000", 8, 1, "expected a front colour (a code like 712 or a colour word), got '@'"),
    ("colors 712 7.1", 12, 3, "expected a back colour"),
    # export options
    ("export out.gif jpg", 16, 3, "unknown export option 'jpg'"),
    ("export out.gif jpg", 16, 3, "(valid: FORMAT, scale K, delay MS, hold MS, loop N, force)"),
    ("export out.gif gifs", 16, 4, "did you mean 'gif'?"),
    ("export out.gif gif png", 20, 3, "'png' conflicts with 'gif'"),
    ("export out.gif scale 0", 22, 1, "the scale must be from 1 to 16, got '0'"),
    ("export out.gif scale 17", 22, 2, "from 1 to 16"),
    ("export out.gif scale 1.5", 22, 3, "a whole number"),
    ("export out.gif delay 0", 22, 1, "the delay must be from 1 to 10000 milliseconds"),
    ("export out.gif delay 10001", 22, 5, "from 1 to 10000"),
    ("export out.gif loop -1", 21, 2, "the loop count must be at least 0"),
    ("export out.gif scale 2 scale 3", 24, 5, "'scale' is given twice"),
    ("export out.gif force force", 22, 5, "'force' is given twice"),
    ("save a.ori forse", 12, 5, "unknown save option 'forse'; did you mean 'force'?"),
    # quotes and paths
    ('export "out.gif', 8, 8, 'unterminated quote'),
    ('export a"b', 9, 1, "unexpected '\"' inside 'a'"),
    ('export "a"b', 11, 1, "expected a space after the closing quote, got 'b'"),
    ('load ""', 6, 2, 'the path "" is empty'),
    # characters
    ("diag A C\x07", 9, 1, "control character U+0007 is not allowed"),
    ("diag\x00A C", 5, 1, "control character U+0000"),
    ("flip\n", 5, 1, "control character U+000A"),
    ("flip # bell \x07", 13, 1, "control character U+0007"),
    ("\x1b[31mflip", 1, 1, "control character U+001B"),
    ("diag \ud800 C", 6, 1, "control character U+D800"),
    (L1001, 1001, 1, "the line is longer than 1000 characters"),
    ("flip " + " " * 1000, 1001, 5, "longer than 1000 characters"),
]


@pytest.mark.parametrize("line, column, width, fragment", ERRORS, ids=[repr(e[0][:40]) for e in ERRORS])
def test_error(line, column, width, fragment):
    with pytest.raises(ParseError) as info:
        parse_line(line)
    e = info.value
    assert fragment in e.message
    assert (e.column, e.width) == (column, width), e.message
    assert 1 <= e.column <= len(line) + 1


def test_error_subject_is_the_token():
    with pytest.raises(ParseError) as info:
        parse_line("diag A C vally")
    assert info.value.subject == "vally"


def test_long_tokens_are_shortened_in_messages():
    with pytest.raises(ParseError) as info:
        parse_line("diag A C " + "v" * 500)
    assert len(info.value.message) < 200


# ---- suggest_name --------------------------------------------------------------------------


def test_suggest_name_lists_known_points():
    assert suggest_name("Q", "ABCDEF") == "unknown point 'Q'; known: A B C D E F"


@pytest.mark.parametrize(
    "name, known, suggestion",
    [
        ("E3", ["A", "B", "E", "F"], "E"),
        ("e", ["A", "B", "E"], "E"),
        ("E12", ["A", "E1", "F"], "E1"),
        ("F2", ["A", "B", "F1"], "F1"),
    ],
)
def test_suggest_name_did_you_mean(name, known, suggestion):
    message = suggest_name(name, known)
    assert message.startswith(f"unknown point '{name}'; known: ")
    assert message.endswith(f"; did you mean '{suggestion}'?")


def test_suggest_name_orders_names_naturally():
    assert "known: A A2 A10 B a" in suggest_name("Q", ["a", "A10", "B", "A2", "A"])


def test_suggest_name_with_no_points():
    assert suggest_name("A", []) == "unknown point 'A'; no points are defined yet"


def test_suggest_name_with_many_points_is_shortened():
    message = suggest_name("Q", [f"P{i}" for i in range(100)])
    assert "(70 more)" in message and len(message) < 300


# ---- format_error ----------------------------------------------------------------------------


def _picture(line):
    with pytest.raises(ParseError) as info:
        parse_line(line)
    return format_error(line, info.value)


def test_format_error_puts_carets_under_the_token():
    assert _picture("diag A C vally") == (
        "diag A C vally\n"
        "         ^^^^^\n"
        "unknown fold option 'vally'; did you mean 'valley'? "
        "(valid: valley|mountain, ANGLE, move P, all|flap [P], unfold)"
    )


def test_format_error_missing_argument_points_past_the_end():
    assert _picture("diag A") == "diag A\n      ^\ndiag needs two points, e.g. 'diag A C'"


def test_format_error_keeps_tabs_aligned():
    picture = _picture("diag\tA C\tvally").splitlines()
    # a tab in the line is a tab in the caret line, so the terminal moves both alike
    assert picture[1] == "    \t   \t^^^^^"


def test_format_error_counts_wide_characters():
    picture = _picture("load \u6298\u308a\u7d19.ori x").splitlines()
    # three wide characters take two cells each
    assert picture[1] == " " * (5 + 6 + 4 + 1) + "^"


def test_format_error_hides_control_characters():
    picture = _picture("diag A C\x1b")
    assert "\x1b" not in picture
    assert picture.splitlines()[0] == "diag A C?"
    assert picture.splitlines()[1] == "        ^"


def test_format_error_shows_a_window_of_a_long_line():
    line = "export " + "a" * 300 + " jpg"
    picture = _picture(line).splitlines()
    assert len(picture[0]) <= 102 and picture[0].startswith("\u2026")
    caret = picture[1].index("^")
    assert picture[0][caret : caret + 3] == "jpg" and picture[1].endswith("^^^")


def test_format_error_for_session_errors_uses_file_line_column():
    from origami_repl.errors import SessionFileError

    e = SessionFileError("diag needs two points", path="a.ori", line=3, column=7)
    assert format_error("diag A", e) == "diag A\n      ^\na.ori:3:7: diag needs two points"
