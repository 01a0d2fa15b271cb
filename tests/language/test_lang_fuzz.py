"""parse_line on anything: a Command, None, or a ParseError pointing inside the line, never
any other exception; and whatever parses prints back to itself."""

from hypothesis import example, given, settings
from hypothesis import strategies as st

from origami_repl.errors import ParseError
from origami_repl.language import RESERVED_WORDS, Command, parse_line, to_text


def check(line: str) -> None:
    try:
        cmd = parse_line(line)
    except ParseError as e:
        assert 1 <= e.column <= len(line) + 1, (line, e.column, e.message)
        assert e.width >= 1 and e.column + e.width - 1 <= len(line) + 1, (line, e.column, e.width)
        assert e.message and "\n" not in e.message
        return
    if cmd is None:
        return
    assert isinstance(cmd, Command)
    assert parse_line(to_text(cmd)) == cmd


# Token soup: the words of the language, point names, numbers good and bad, quotes, comments.
token = st.one_of(
    st.sampled_from(sorted(RESERVED_WORDS)),
    st.from_regex(r"[A-Za-z][0-9]{0,2}([A-Za-z][0-9]{0,2}){0,2}", fullmatch=True),
    st.from_regex(r"[+-]?[0-9]{0,4}(\.[0-9]{0,3})?([eE][+-]?[0-9]{1,4})?", fullmatch=True),
    st.from_regex(r"[0-9]{1,3}/[0-9]{1,3}", fullmatch=True),
    st.sampled_from(["nan", "-inf", "Infinity", "1e999", "1" * 41, "3.5.1", '"', '""', '"a b"', "#", "\u00c4", "\x00", "\x7f"]),
    st.text(max_size=6),
)
soup = st.lists(token, max_size=9).flatmap(
    lambda ts: st.lists(st.sampled_from([" ", "  ", "\t", "\u3000"]), min_size=len(ts), max_size=len(ts)).map(
        lambda seps: "".join(s + t for s, t in zip(seps, ts))
    )
)


@settings(max_examples=3000, deadline=None)
@given(soup)
@example("diag A C nan")
@example("new 1e999999999")
@example("show 99999999999999999999999999999999999999.1")
def test_token_soup(line):
    check(line)


@settings(max_examples=2000, deadline=None)
@given(st.text(alphabet=st.characters(), max_size=60))
def test_arbitrary_text(line):
    check(line)


@settings(max_examples=50, deadline=None)
@given(st.text(min_size=990, max_size=1100))
def test_very_long_lines(line):
    check(line)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(["diag", "parallel", "export", "colors", "point E on", "help"]), st.text(max_size=30))
def test_commands_followed_by_anything(head, tail):
    check(f"{head} {tail}")
