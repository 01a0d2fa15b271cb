"""Argument grammar: the small combinators a command's arguments are declared with.

One declaration in the registry drives everything: parsing (with the error a person should
see), canonical printing, usage lines, and what completion offers. A new command is a new
table entry built from these pieces; a new kind of argument is one new Element subclass.

    Point, Pair, Segment           point names (`E`, `AC` or `A C`, `EF`)
    Number, Integer                exact numbers in a range
    Keyword, Word, Colour, Path    fixed words (with or without a value), colours as typed, file paths
    StepFrame, Topic               `3.5`, a command name
    Optional, Seq, Branch(Form)    arrangement
    Options(Choice, Flag, Keyed, Bare)   options in any order
"""

from .arguments import Colour, Corners, Integer, Keyword, Number, Pair, Path, Point, Segment, SheetShape, StepFrame, Topic, Word
from .combinators import Branch, Form, Optional, Seq
from .cursor import KINDS, Complete, Cursor, Element, Expectation, error_at, merge
from .options import Bare, Choice, Flag, Keyed, Opt, Options

__all__ = [
    "KINDS", "Bare", "Branch", "Choice", "Colour", "Complete", "Corners", "Cursor", "Element", "Expectation",
    "Flag", "Form", "Integer", "Keyed", "Keyword", "Number", "Opt", "Optional", "Options", "Pair",
    "Path", "Point", "Segment", "Seq", "SheetShape", "StepFrame", "Topic", "Word", "error_at", "merge",
]
