"""The command table is complete and consistent: help, usage and examples agree with parsing."""

import inspect
import re
from dataclasses import dataclass

import pytest

from origami_repl.language import (
    COMMANDS,
    RESERVED_WORDS,
    Command,
    Diag,
    command_names,
    commands,
    lookup,
    parse_line,
    spec_of,
)
from origami_repl.language.grammar import Cursor, Keyword, Options, Flag, Pair
from origami_repl.language.tokens import is_point_name, lex

USAGES = {
    "new": "new [SIZE | W H | rectangle W H | PAPER [SIZE] | POLYGON [SIZE]] [corners P Q R ...]",
    "point": "point NAME on SEG T\npoint NAME mid PAIR\npoint NAME cross SEG SEG\npoint NAME bisect P V Q [cross SEG]\npoint NAME square SEG through P [cross SEG]\npoint NAME fold CONSTRUCTION [cross SEG]",
    "diag": "diag PAIR [FOLDOPTS]",
    "parallel": "parallel SEG [FOLDOPTS]",
    "fold": "fold CONSTRUCTION [FOLDOPTS]",
    "compound": "compound POINTS by diag|parallel PQ [valley|mountain] [ANGLE] [and ...] [solve POINTS [onto POINTS]]",
    "collapse": "collapse [SEG [valley|mountain]]... [fix P]",
    "reverse": "reverse inside|outside SEG",
    "squash": "squash PAIR",
    "petal": "petal P SEG",
    "rabbit": "rabbit P EAR Q [toward P]",
    "flip": "flip",
    "unfold": "unfold STEP",
    "frames": "frames N",
    "view": "view THETA",
    "rotate": "rotate DEG",
    "turn": "turn DEG",
    "interp": "interp conditional|linear",
    "colors": "colors FRONT BACK [BACKGROUND]",
    "preview": "preview on|off",
    "outlines": "outlines on|off",
    "fit": "fit on|off|follow",
    "show": "show [STEP[.FRAME]]",
    "play": "play [STEP]",
    "steps": "steps",
    "check": "check",
    "points": "points",
    "export": "export PATH [FORMAT] [scale K] [delay MS] [hold MS] [loop N] [force]",
    "creases": "creases [PATH] [scale K] [force]",
    "save": "save PATH [force]",
    "load": "load PATH",
    "undo": "undo [N]",
    "redo": "redo [N]",
    "help": "help [COMMAND]",
    "quit": "quit",
}


def test_every_command_is_in_the_table_in_order():
    assert command_names() == list(USAGES)
    assert command_names(aliases=True)[-2:] == ["colours", "exit"]


@pytest.mark.parametrize("name", list(USAGES))
def test_usage_is_generated_from_the_grammar(name):
    assert COMMANDS[name].usage == USAGES[name]


@pytest.mark.parametrize("spec", COMMANDS.values(), ids=list(COMMANDS))
def test_words_for_a_person(spec):
    assert spec.summary.endswith(".") and "\n" not in spec.summary and spec.summary[0].isupper()
    assert "Example" in spec.help
    parsed = parse_line(spec.example)
    assert type(parsed) in spec.classes


def _help_examples(spec):
    tail = re.split(r"Examples?: ", spec.help)[1]
    return [e.strip() for e in re.split(r"\s{2,}", tail) if e.strip()]


@pytest.mark.parametrize("spec", COMMANDS.values(), ids=list(COMMANDS))
def test_examples_in_help_parse(spec):
    for example in _help_examples(spec):
        assert type(parse_line(example)) in spec.classes, example


def test_every_command_class_belongs_to_one_spec():
    classes = [
        cls
        for _, cls in inspect.getmembers(commands, inspect.isclass)
        if issubclass(cls, Command) and cls is not Command and cls.__module__ == commands.__name__
    ]
    assert len(classes) == 40  # 35 commands; point has six forms
    for cls in classes:
        assert cls in spec_of(cls).classes
    assert sum(len(s.classes) for s in COMMANDS.values()) == len(classes)


def test_lookup_and_spec_of():
    assert lookup("colours") is COMMANDS["colors"] and lookup("exit") is COMMANDS["quit"]
    assert lookup("Diag") is None and lookup("") is None
    assert spec_of(parse_line("diag A C")) is COMMANDS["diag"]
    assert spec_of(Diag) is COMMANDS["diag"]
    with pytest.raises(TypeError):
        spec_of(object())


def test_reserved_words_are_never_point_names():
    for word in ("on", "mid", "cross", "valley", "mountain", "move", "all", "flap", "unfold", "off", "force", "gif"):
        assert word in RESERVED_WORDS
    assert not any(is_point_name(w) for w in RESERVED_WORDS)
    assert all(w == w.lower() and w.isalpha() for w in RESERVED_WORDS)


def test_details_document_the_limits():
    details = dict(COMMANDS["frames"].details)
    assert details["N"] == "images per step, keys included; a whole number from 2 to 10000"
    assert "1 to 16" in dict(COMMANDS["export"].details)["scale K"]
    assert "at most 180" in dict(COMMANDS["diag"].details)["ANGLE"]
    assert dict(COMMANDS["point"].details)["T"].endswith("from 0 to 1")


# A compound fold added later is one table entry made of the same pieces; here the pieces are
# run directly to show they compose without touching the parser.
@dataclass(frozen=True)
class Reverse(Command):
    pair: tuple[str, str]
    how: str
    unfold: bool = False


def test_a_new_command_is_one_declaration():
    grammar = (
        Keyword("how", ("inside", "outside")),
        Pair("pair"),
        Options(Flag("unfold", "unfold"), noun="reverse option"),
    )
    tokens = lex("reverse inside A C unfold").tokens
    cur = Cursor(tokens[1:], command="reverse", example="reverse inside A C", reserved=frozenset(), end_column=tokens[-1].end)
    for element in grammar:
        element.parse(cur)
    assert cur.at_end()
    assert Reverse(**cur.values) == Reverse(("A", "C"), "inside", True)
    words = [w for e in grammar for w in e.render(Reverse(("A", "C"), "outside"), frozenset())]
    assert words == ["outside", "A", "C"]
