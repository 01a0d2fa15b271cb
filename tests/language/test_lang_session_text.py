"""Session files: comments and blank lines survive load and save; a bad file is refused at
FILE:LINE:COL of its first bad line."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from command_strategies import commands
from origami_repl.errors import SessionFileError
from origami_repl.language import (
    MAX_LINE_LENGTH,
    MAX_SESSION_LINES,
    Diag,
    New,
    PointMid,
    SessionLine,
    parse_session,
    render_session,
    to_text,
)

SESSION = """\
# The paper's Fig. 4: the parallel fold.

new 200
point E mid A B          # mark the middle of the bottom edge
   point F mid D C#tight
parallel EF
#
"""


def test_lines_commands_and_comments():
    lines = parse_session(SESSION, "fig4.ori")
    assert [l.number for l in lines] == list(range(1, 8))
    assert [l.command for l in lines] == [
        None,
        None,
        New(200),
        PointMid("E", ("A", "B")),
        PointMid("F", ("D", "C")),
        lines[5].command,
        None,
    ]
    assert to_text(lines[5].command) == "parallel EF"
    assert [l.comment for l in lines] == [
        "The paper's Fig. 4: the parallel fold.",
        None,
        None,
        "mark the middle of the bottom edge",
        "tight",
        None,
        "",
    ]
    assert lines[1].text == "" and lines[4].text == "   point F mid D C#tight"


def test_render_after_parse_is_lossless():
    assert render_session(parse_session(SESSION, "s.ori")) == SESSION
    assert render_session(parse_session(SESSION.encode(), "s.ori")) == SESSION


def test_bytes_bom_and_crlf():
    data = b"\xef\xbb\xbfnew\r\n# c\r\ndiag A C\r\n"
    lines = parse_session(data, "s.ori")
    assert [l.text for l in lines] == ["new", "# c", "diag A C"]
    assert lines[2].command == Diag(("A", "C"))
    assert parse_session("\ufeffflip\n", "s.ori")[0].text == "flip"


def test_no_final_line_break_and_empty_file():
    assert [l.text for l in parse_session("new\nflip", "s.ori")] == ["new", "flip"]
    assert parse_session("", "s.ori") == [] and parse_session(b"", "s.ori") == []
    assert render_session([]) == ""
    assert [l.text for l in parse_session("\n\n", "s.ori")] == ["", ""]


def test_non_ascii_comments_and_paths():
    text = "# \u6298\u308a\u9db4 (crane)\nsave \"\u6298\u308a\u9db4 1.ori\"\n"
    lines = parse_session(text.encode("utf-8"), "s.ori")
    assert lines[0].comment == "\u6298\u308a\u9db4 (crane)"
    assert lines[1].command.path == "\u6298\u308a\u9db4 1.ori"
    assert render_session(lines) == text


def _refused(data, path="crane.ori") -> SessionFileError:
    with pytest.raises(SessionFileError) as info:
        parse_session(data, path)
    return info.value


@pytest.mark.parametrize(
    "data, line, column, fragment",
    [
        ("new\ndiag A\n", 2, 7, "diag needs two points"),
        ("new\n\n# ok\ndaig A C\n", 4, 1, "unknown command 'daig'; did you mean 'diag'?"),
        ("new\nflip\nparallel", 3, 9, "parallel needs two points"),  # truncated file
        ("new\ndiag A C vally\nflip x\n", 2, 10, "unknown fold option 'vally'"),  # the first bad line
        ("new\nflip\rflip\n", 2, 5, "control character U+000D"),
        (b"new\n\xff\xfe\n", 2, 1, "not UTF-8"),
        (b"new\n# caf\xc3\xa9 \xe9t\xe9\n", 2, 8, "not UTF-8 text (byte 0xE9"),
        (b"new\npoint E on AB 1/2 # \xe2\x82", 2, 21, "not UTF-8"),  # truncated mid-character
        (b"new\nfl\x00ip\n", 2, 3, "NUL byte"),
        (b"new\n\xc3\xa9\x00\xff\n", 2, 2, "NUL byte"),  # the NUL comes before the bad byte
        ("new\nfl\x00ip\n", 2, 3, "NUL byte"),
        (b"\x89PNG\r\n\x1a\n\x00\x00", 1, 1, "not UTF-8"),
        ("new\n" + "#" * (MAX_LINE_LENGTH + 1) + "\n", 2, MAX_LINE_LENGTH + 1, "longer than 1000 characters"),
        ("flip\n" * (MAX_SESSION_LINES + 1), MAX_SESSION_LINES + 1, 1, "at most 20000 lines"),
    ],
)
def test_refused_at_file_line_column(data, line, column, fragment):
    e = _refused(data)
    assert (e.path, e.line, e.column) == ("crane.ori", line, column)
    assert fragment in e.message
    assert str(e).startswith(f"crane.ori:{line}:{column}: ")


def test_a_line_of_exactly_the_limit_is_fine():
    assert len(parse_session("#" + "x" * (MAX_LINE_LENGTH - 1) + "\n", "s.ori")) == 1
    assert len(parse_session("flip\n" * MAX_SESSION_LINES, "s.ori")) == MAX_SESSION_LINES


def test_path_like_objects():
    from pathlib import PurePosixPath

    assert _refused("daig", PurePosixPath("dir/a.ori")).path == "dir/a.ori"


def test_from_command_and_render():
    lines = [
        SessionLine.from_command(1, New(200)),
        SessionLine.from_command(2, Diag(("A", "C")), "A onto C"),
    ]
    text = render_session(lines)
    assert text == "new 200\ndiag A C  # A onto C\n"
    again = parse_session(text, "s.ori")
    assert [l.command for l in again] == [New(200), Diag(("A", "C"))]
    assert again[1].comment == "A onto C"


def test_render_refuses_line_breaks():
    with pytest.raises(ValueError):
        render_session([SessionLine(1, "new\nflip")])


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.one_of(
            commands.map(to_text),
            st.just(""),
            st.text(alphabet=st.characters(blacklist_categories=("Cc", "Cs")), max_size=20).map(lambda t: "#" + t),
            commands.map(lambda c: "  " + to_text(c) + "   # note"),
        ),
        max_size=12,
    )
)
def test_any_session_saves_back_exactly(texts):
    text = "".join(t + "\n" for t in texts)
    lines = parse_session(text.encode("utf-8"), "s.ori")
    assert render_session(lines) == text
    assert render_session(parse_session(render_session(lines), "s.ori")) == text
