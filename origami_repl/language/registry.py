"""The command table's machinery: a command is one CommandSpec, holding everything about it.

Help, completion, highlighting, parsing, printing and dispatch all read the table, so a command
cannot be parseable yet missing from help, printed differently from how it is parsed, or parsed
yet unhandled. The language's own commands are declared in command_table.py; `register` adds
one more (a test, a plug-in) and `unregister` takes it away again. To add a command, write its
dataclass (commands.py) and one CommandSpec with its grammar, help and effect or action.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Callable

from ..errors import UnknownCommandError
from .grammar import Element, Seq
from .messages import closest, quote
from .tokens import Span

FRAMES_MIN, FRAMES_MAX = 2, 10000
SCALE_MAX = 16
# The smallest sheet `new` makes: the engine's lengths below 1e-8 count as zero, so a sheet must
# be far larger than that for its points a 64th apart to stay apart (smaller ones could not fold).
MIN_SHEET = Fraction(1, 1000)
DELAY_MAX = 10000
EXPORT_FORMATS = ("png", "gif", "apng", "fold", "text")


@dataclass(frozen=True)
class CommandSpec:
    """One command: its names, words for a person, argument grammar, dataclass(es) and what it
    does.

    `cls` is the dataclass the line parses to; None when a keyword in the arguments picks it
    (`point NAME on|mid|cross ...`), in which case `classes` lists them all.
    """

    name: str
    summary: str  # one sentence, for a list of commands
    help: str  # a paragraph with an example, for `help NAME`
    example: str  # a short complete line, quoted in 'needs' messages
    cls: type | None
    arguments: tuple[Element, ...] = ()
    aliases: tuple[str, ...] = ()
    # What the command does, exactly one of the two. effect(document, command, line) -> the new
    # document: the command changes the model (undoable, autosaved, all or nothing); `shows`:
    # the new state is drawn after it (folds, `new`). action(interpreter, command, line) ->
    # Outcome: the command acts on the session (undo, export, show, load).
    effect: Callable | None = field(default=None, compare=False)
    action: Callable | None = field(default=None, compare=False)
    shows: bool = False
    # says(new document, command) -> the words for what the command did (settings: what they
    # are now), printed after it; None: nothing to say.
    says: Callable | None = field(default=None, compare=False)
    # What a session file replaying it does: "run" it, "skip" it (views of the model and writes,
    # which a replayed file must not do; the line stays in the session) or "stop" there (quit).
    replayed: str = "run"

    def __post_init__(self):
        if (self.effect is None) == (self.action is None):
            raise TypeError(f"command '{self.name}' needs exactly one of effect= or action=")
        if self.replayed not in ("run", "skip", "stop"):
            raise ValueError(f"command '{self.name}': replayed must be run, skip or stop")

    @property
    def grammar(self) -> Seq:
        return Seq(*self.arguments)

    @property
    def classes(self) -> tuple[type, ...]:
        return (self.cls,) if self.cls is not None else tuple(self.grammar.classes())

    @property
    def usages(self) -> tuple[str, ...]:
        """One usage line per form, generated from the grammar: 'diag PAIR [FOLDOPTS]'."""
        return tuple(f"{self.name} {text}".strip() for _, text in self.grammar.usages())

    @property
    def usage(self) -> str:
        return "\n".join(self.usages)

    def usage_for(self, cls: type | None) -> str:
        """The usage line of the form that produces `cls` (all of them if unknown)."""
        lines = [f"{self.name} {t}".strip() for k, t in self.grammar.usages() if k in (None, cls)]
        return "\n".join(lines) or self.usage

    @property
    def details(self) -> tuple[tuple[str, str], ...]:
        """(usage name, meaning) for each argument and option, including documented limits."""
        return tuple(self.grammar.details())

    @property
    def takes_arguments(self) -> bool:
        return bool(self.arguments)



# name -> spec, in the order help lists them; filled by register() (command_table.py).
COMMANDS: dict[str, CommandSpec] = {}
_BY_WORD: dict[str, CommandSpec] = {}
_BY_CLASS: dict[type, CommandSpec] = {}

# Every word the language uses. A token spelled like one is never read as points: `on` is the
# keyword, not the points o and n, so such a segment prints as `o n`. Kept up to date in place
# by register() and unregister(), so modules holding it see every command.
RESERVED_WORDS: set[str] = set()


def _reserve() -> None:
    RESERVED_WORDS.clear()
    RESERVED_WORDS.update(_BY_WORD)
    for spec in COMMANDS.values():
        RESERVED_WORDS.update(spec.grammar.words())


def register(spec: CommandSpec) -> CommandSpec:
    """Add a command to the language: it parses, prints, completes, has help and runs at the
    prompt, in session files and through the API. Refused if a name or class is taken."""
    taken = [w for w in (spec.name, *spec.aliases) if w in _BY_WORD]
    if taken:
        raise ValueError(f"the command name '{taken[0]}' is taken")
    if any(k in _BY_CLASS for k in spec.classes):
        raise ValueError(f"a class of '{spec.name}' already belongs to another command")
    COMMANDS[spec.name] = spec
    _BY_WORD.update({w: spec for w in (spec.name, *spec.aliases)})
    _BY_CLASS.update({k: spec for k in spec.classes})
    _reserve()
    return spec


def unregister(name: str) -> None:
    """Take a command registered earlier out of the language again."""
    spec = COMMANDS.pop(name)
    for word in (spec.name, *spec.aliases):
        del _BY_WORD[word]
    for k in spec.classes:
        del _BY_CLASS[k]
    _reserve()


def command_names(*, aliases: bool = False) -> list[str]:
    """Canonical command names in table order (with aliases after them if asked)."""
    names = list(COMMANDS)
    if aliases:
        names += [a for s in COMMANDS.values() for a in s.aliases]
    return names


def lookup(word: str) -> CommandSpec | None:
    """The spec for a command name or alias (case-sensitive: commands are lower-case)."""
    return _BY_WORD.get(word)


def spec_of(command) -> CommandSpec:
    """The spec a command (dataclass instance or class) belongs to."""
    cls = command if isinstance(command, type) else type(command)
    try:
        return _BY_CLASS[cls]
    except KeyError:
        raise TypeError(f"{cls.__name__} is not a command of the language") from None


def unknown_command(tok: Span) -> UnknownCommandError:
    """"unknown command 'daig'; did you mean 'diag'?" at the token."""
    close = closest(tok.text, _BY_WORD)
    hint = f"; did you mean '{close}'?" if close else "; type 'help' for the list of commands"
    return UnknownCommandError(
        f"unknown command {quote(tok.text)}{hint}", column=tok.column, width=tok.width, subject=tok.text, close=close
    )
