"""expected_at: what a completer may offer at the cursor, for whole, partial and broken lines."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from command_strategies import commands
from origami_repl.language import COMMANDS, Expectation, command_names, expected_at, parse_line, to_text
from origami_repl.language.completion import _expected_at
from origami_repl.language.grammar import KINDS

FOLD_WORDS = ("valley", "mountain", "move", "all", "flap", "unfold")
EXPORT_WORDS = ("png", "gif", "apng", "fold", "text", "scale", "delay", "hold", "loop", "force")

# (line before the cursor, kind, choices (None: don't check), can_end)
TABLE = [
    ("", "command", tuple(command_names()), False),
    ("di", "command", tuple(command_names()), False),
    ("   ", "command", tuple(command_names()), False),
    ("diag ", "point", (), False),
    ("diag A", "point", (), False),
    ("diag A ", "point", (), False),
    ("diag A C ", "keyword", FOLD_WORDS, True),
    ("diag AC ", "keyword", FOLD_WORDS, True),
    ("diag A C va", "keyword", FOLD_WORDS, True),
    ("diag A C valley ", "keyword", ("move", "all", "flap", "unfold"), True),
    ("diag A C mountain 90 move A all unfold ", "any", (), True),
    ("diag A C move ", "point", (), False),
    ("diag A C flap ", "keyword", ("valley", "mountain", "move", "unfold"), True),
    ("parallel ", "point", (), False),
    ("parallel EF ", "keyword", FOLD_WORDS, True),
    ("point ", "point", (), False),
    ("point E ", "keyword", ("on", "mid", "cross", "bisect", "square", "fold"), False),
    ("point E o", "keyword", ("on", "mid", "cross", "bisect", "square", "fold"), False),
    ("point E on ", "point", (), False),
    ("point E on AB ", "number", (), False),
    ("point E on AB 1/2 ", "any", (), True),
    ("point E cross AC ", "point", (), False),
    ("new ", "keyword", ("rectangle", "A4", "letter", "dollar", "triangle", "square", "pentagon", "hexagon",
                         "octagon", "corners"), True),
    ("new hexagon corners A B ", "point", (), False),
    ("new 200 corners A I ", "point", (), False),
    ("compound B by ", "keyword", ("diag", "parallel"), False),
    ("compound B by diag B F ", "keyword", ("and", "solve", "valley", "mountain"), True),
    ("flip ", "any", (), True),
    ("flip", "command", tuple(command_names()), False),
    ("unfold ", "number", (), False),
    ("frames ", "number", (), False),
    ("view ", "number", (), False),
    ("interp ", "keyword", ("conditional", "linear"), False),
    ("interp li", "keyword", ("conditional", "linear"), False),
    ("colors ", "colour", (), False),
    ("colours 712 ", "colour", (), False),
    ("colors 712 000 ", "colour", (), True),
    ("preview ", "keyword", ("on", "off"), False),
    ("outlines ", "keyword", ("on", "off"), False),
    ("fit ", "keyword", ("on", "off", "follow"), False),
    ("show ", "number", (), True),
    ("play ", "number", (), True),
    ("steps ", "any", (), True),
    ("export ", "path", (), False),
    ('export "my fi', "path", (), False),
    ("export out.gif ", "keyword", EXPORT_WORDS, True),
    ("export out.gif gif ", "keyword", ("scale", "delay", "hold", "loop", "force"), True),
    ("export out.gif scale ", "number", (), False),
    ("save ", "path", (), False),
    ("save crane.ori ", "keyword", ("force",), True),
    ("load ", "path", (), False),
    ("undo ", "number", (), True),
    ("help ", "command", tuple(command_names()), True),
    ("help di", "command", tuple(command_names()), True),
    ("quit ", "any", (), True),
    # broken or unknowable
    ("daig ", "any", (), False),
    ("diag 5 ", "any", (), False),
    ("flip x ", "any", (), False),
    ("diag A C # a comment", "any", (), False),
    ("diag A C vally ", "any", (), False),
    ('export "a"b ', "path", None, None),  # lenient: an odd quote is just a character
]


@pytest.mark.parametrize("line, kind, choices, can_end", TABLE, ids=[repr(t[0]) for t in TABLE])
def test_expected_at_end_of(line, kind, choices, can_end):
    e = expected_at(line)
    if line.startswith('export "a"b'):
        assert e.kind in KINDS
        return
    assert e.kind == kind
    assert e.choices == choices
    assert e.can_end is can_end


def test_prefix_and_matching():
    e = expected_at("di")
    assert e.prefix == "di" and e.matching() == ("diag",)
    e = expected_at("diag A C va")
    assert e.prefix == "va" and e.matching() == ("valley",)
    e = expected_at("export x.gif s")
    assert e.matching() == ("scale",)
    assert expected_at("diag A C ").prefix == ""


def test_also_lists_other_kinds():
    e = expected_at("diag A C ")
    assert e.also == ("number",) and e.accepts("number") and e.accepts("keyword") and not e.accepts("path")
    assert expected_at("diag A C flap ").also == ("point", "number")


def test_hint_and_command():
    assert expected_at("point E on AB ").hint == "T"
    assert expected_at("frames ").hint == "N"
    assert expected_at("export ").hint == "PATH"
    assert expected_at("diag ").command == "diag"
    assert expected_at("colours ").command == "colors"
    assert expected_at("").command is None


@pytest.mark.parametrize(
    "line, cursor, kind, prefix",
    [
        ("diag A C mountain", 5, "point", ""),
        ("diag A C mountain", 6, "point", "A"),
        ("diag A C mountain", 0, "command", ""),
        ("diag A C mountain", 2, "command", "di"),
        ("diag A C mountain", 99, "keyword", "mountain"),
        ("diag A C mountain", -5, "command", ""),
    ],
)
def test_only_text_before_the_cursor_counts(line, cursor, kind, prefix):
    e = expected_at(line, cursor)
    assert (e.kind, e.prefix) == (kind, prefix)


@pytest.mark.parametrize("junk", [None, 5, b"diag ", "x" * 5000, "diag " * 400, "diag A # note",
                                  "frobnicate A ", "diag A C 90 90 90 "])
def test_junk_offers_anything_and_no_choices(junk):
    e = expected_at(junk)
    assert (e.kind, e.choices, e.prefix, e.can_end) == ("any", (), "", False)
    assert e.command == ("diag" if junk == "diag A C 90 90 90 " else None)


@pytest.mark.parametrize("line, kind, choices, prefix", [
    ('diag A "unterminated', "point", (), '"unterminated'),
    ('export "my file', "path", (), '"my file'),
])
def test_odd_but_readable_lines_still_get_their_expectation(line, kind, choices, prefix):
    e = expected_at(line)
    assert (e.kind, e.prefix) == (kind, prefix)
    assert e.choices[: len(choices)] == choices


@pytest.mark.parametrize("cursor, kind, prefix", [
    (2.0, "command", "di"), ("3", "command", "dia"), ("x", "any", ""), (float("nan"), "any", ""),
    (float("inf"), "any", ""), (object(), "any", ""),
])
def test_a_cursor_that_is_not_an_int(cursor, kind, prefix):
    e = expected_at("diag A C mountain", cursor)
    assert (e.kind, e.prefix) == (kind, prefix)


def test_only_a_parse_error_falls_back_other_errors_surface(monkeypatch):
    """A grammar that cannot read the line gives 'any'; a bug in it is raised, not hidden."""
    from origami_repl.errors import ParseError
    from origami_repl.language import completion

    def unreadable(*args, **kwargs):
        raise ParseError("no", column=1)

    monkeypatch.setattr(completion, "lex", unreadable)
    e = expected_at("diag A ")
    assert (e.kind, e.choices) == ("any", ())

    def broken(*args, **kwargs):
        raise KeyError("a bug in the grammar")

    monkeypatch.setattr(completion, "lex", broken)
    with pytest.raises(KeyError, match="a bug in the grammar"):
        expected_at("diag A ")


# What a completer offers before each token of a valid line must include that token.
def _offered(e: Expectation, span) -> bool:
    if span.role in ("point", "pair"):
        return e.accepts("point")
    if span.role == "keyword":
        return span.text in e.choices
    return e.accepts(span.role)


@settings(max_examples=300, deadline=None)
@given(commands)
def test_expectation_before_each_token_offers_it(cmd):
    line = to_text(cmd)
    spans = parse_line(line).spans
    for span in spans[1:]:
        before = line[: span.column - 1]
        e = _expected_at(before, None)
        assert _offered(e, span), (before, span, e)
        if span.role == "keyword":  # typing part of a keyword still offers it
            assert span.text in _expected_at(before + span.text[:1], None).matching()
    assert _expected_at(line + " ", None).can_end


@pytest.mark.parametrize("spec", COMMANDS.values(), ids=list(COMMANDS))
def test_every_command_is_offered_first(spec):
    assert spec.name in expected_at(spec.name[:1]).matching()


line_text = st.text(
    alphabet=st.one_of(st.characters(), st.sampled_from(list(' "#\tABCEF0123456789./-'))), max_size=80
)


@settings(max_examples=500, deadline=None)
@given(line_text, st.integers(-3, 90))
def test_expected_at_never_raises(line, cursor):
    e = _expected_at(line, cursor)  # the unguarded version: a bug here would be hidden otherwise
    assert e.kind in KINDS
    assert all(isinstance(c, str) for c in e.choices)
