"""The interactive REPL: a prompt_toolkit prompt around the shared line runner.

run_repl wires the pieces: completion, highlighting and the toolbar (widgets), persistent
history and autosaves in the state folder (state, autosave), and one Shell that runs each line
inside the error boundary. Input and output are injectable so tests drive it through a pipe.
Ctrl-C cancels the line being typed; Ctrl-D (or `quit`) leaves.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import sys
import threading
from collections.abc import Mapping
from datetime import datetime
from pathlib import Path
from typing import TextIO

from .. import __version__
from ..display.preview import detect_colour_mode
from ..document import Document
from ..errors import OrigamiError
from ..language.interpreter import Interpreter
from ..language.messages import counted
from . import pictures
from .autosave import SUFFIX, Autosave, NoAutosave, SessionHeld, states, to_resume
from .boundary import os_error_text
from .runner import Shell
from .state import history_path, log_path, sessions_dir, state_dir
from .suggest import name_order

PROMPT = "origami> "
WARMING = "compiling the kernels in the background, once (about 20 s); a first fold may wait for them"


def describe(doc: Document) -> str:
    """One line about the current sheet, for the welcome and for resume."""
    names = sorted(doc.points, key=name_order)
    shown = " ".join(names[:16]) + (" …" if len(names) > 16 else "")
    steps = len(doc.steps)
    progress = f"{counted(steps, 'step')}, {counted(doc.frame_count, 'frame')}" if steps else "no steps yet"
    return f"sheet: {doc.paper_words}, points {shown}; {progress}"


def welcome(doc: Document) -> str:
    return f"origami-repl {__version__}: type a fold such as `diag A C`; `help` lists the commands.\n{describe(doc)}"


def _resume(interp: Interpreter, folder, notes: list, name: str | None = None) -> Autosave:
    """Load an autosave into `interp` (the one named, else the one a crash interrupted, else the
    newest); it stays the file this run autosaves to, held by this run alone. What happened is
    appended to `notes` as (text, is_warning)."""
    if name:
        path = Path(folder) / (name if name.endswith(SUFFIX) else name + SUFFIX)
        if not path.is_file():
            known = ", ".join(s.path.name for s in states(folder)) or "none yet"
            notes.append((f"no autosaved session {path.name}; the autosaves are: {known}\nstarting with a fresh sheet", True))
            return Autosave(folder)
    else:
        path, found = to_resume(folder)
        if path is None:
            held = [s.path.name for s in found if s.running]
            text = ("nothing to resume yet" if not held else
                    f"{', '.join(held)} {'is' if len(held) == 1 else 'are'} open in another origami-repl")
            notes.append((f"{text}; starting with a fresh sheet", False))
            return Autosave(folder)
    autosave = Autosave(folder, path=path)
    try:
        autosave.claim()
    except SessionHeld:
        notes.append((f"{path.name} is open in another origami-repl; starting with a fresh sheet", True))
        return Autosave(folder)
    try:
        # Paths typed at the prompt were relative to where the REPL runs, not to the autosave.
        # Resumed as if typed again: `undo` steps back through what was typed before the break.
        doc = interp.resume_file(path, base_dir=interp.base_dir)
    except OrigamiError as e:
        autosave.close(ended=False)
        notes.append((f"cannot resume {path.name}: {e}\nstarting with a fresh sheet; {path.name} is left as it was", True))
        return Autosave(folder)
    notes.append((f"resumed {path.name}: {counted(len(doc.lines), 'line')}, {counted(len(doc.steps), 'step')}, "
                  f"{counted(doc.frame_count, 'frame')}", False))
    autosave.holds(doc.lines)
    return autosave


def autosaves_text(folder) -> str:
    """The autosaved sessions, newest first, with what is known of each (`--autosaves`)."""
    found = states(folder)
    if not found:
        return "no autosaved sessions yet"
    rows = [f"{s.path.stem:<20} {datetime.fromtimestamp(s.path.stat().st_mtime):%Y-%m-%d %H:%M}  {s.word}"
            for s in found if s.path.exists()]
    return "\n".join(["autosaved sessions, newest first (origami-repl --resume NAME continues one):", *rows])


def _resume_hint(folder) -> str | None:
    path, _ = to_resume(folder)
    if path is not None:
        return f"your last session is autosaved as {path.name}; `origami-repl --resume` continues it"
    return None


@contextlib.contextmanager
def _no_echo(stream):
    """Keys typed during `play` are not echoed into the animation (they still reach the next
    prompt). Ctrl-C keeps working: only ECHO is turned off, not signals."""
    try:
        import termios

        fd = stream.fileno()
        old = termios.tcgetattr(fd)
    except (ImportError, OSError, ValueError, AttributeError):
        yield
        return
    new = list(old)
    new[3] &= ~termios.ECHO
    try:
        termios.tcsetattr(fd, termios.TCSANOW, new)
        yield
    finally:
        termios.tcsetattr(fd, termios.TCSANOW, old)


def run_repl(resume: bool | str = False, *, input=None, output=None, stdout: TextIO | None = None,
             environ: Mapping[str, str] | None = None, fps: float = pictures.FPS,
             interpreter: Interpreter | None = None, warm_up: bool | None = None) -> int:
    """Run the REPL until Ctrl-D or `quit`; returns the exit status. `resume`: continue an
    autosave (True: the one a crash interrupted, else the newest; a name: that one).

    input/output: prompt_toolkit Input and Output (default: the terminal); stdout: where results
    and pictures are written (default sys.stdout); environ: for the state folder and colours.
    With no terminal on stdin (and no input given) lines are read from stdin without a prompt,
    and the status is 1 if any line was refused. interpreter: run lines in this one (tests and
    embedding programs look at its document afterwards). warm_up: make the kernels ready in
    the background as the prompt appears (default: at a real terminal, input and output not
    given; see warm_up.py).
    """
    env = os.environ if environ is None else environ
    if stdout is None and hasattr(sys.stdout, "reconfigure"):
        # An ASCII terminal or PYTHONIOENCODING=ascii: a point named in another script, echoed
        # in a message, is shown escaped instead of ending the REPL with an encoding error.
        sys.stdout.reconfigure(errors="backslashreplace")
    out = sys.stdout if stdout is None else stdout
    notes: list[tuple[str, bool]] = []
    try:
        state = state_dir(env)
        folder = sessions_dir(state)
    except OSError as e:
        # A read-only home, or ORIGAMI_REPL_STATE naming a file: the REPL still runs, without
        # history, autosave or an error log, and says so once.
        state = folder = None
        notes.append((f"cannot keep history or autosaves ({os_error_text(e)}); this session is not autosaved: "
                      "`save FILE` keeps your work", True))
    # Pictures redirected into a file or a pipe are read as text: no colour escapes there.
    mode = detect_colour_mode(env) if stdout is not None or sys.stdout.isatty() else "plain"
    interp = Interpreter() if interpreter is None else interpreter
    interactive = input is not None or output is not None or sys.stdin.isatty()

    # A piped or scripted run autosaves nothing (its input is a file already) unless it resumes.
    autosave = Autosave(folder) if interactive and folder is not None else NoAutosave()
    shell = Shell(interp, out, autosave=autosave, log=log_path(state) if state is not None else None,
                  size=lambda: tuple(shutil.get_terminal_size((80, 24))), mode=mode, fps=fps)
    if interp.progress is None:
        interp.progress = shell.progress
    if resume and folder is not None:
        shell.autosave = _resume(interp, folder, notes, resume if isinstance(resume, str) else None)
    elif interactive and folder is not None and (hint := _resume_hint(folder)):
        notes.append((hint, False))
    status = None
    try:
        status = _run(shell, interp, notes, interactive, state, input, output, warm_up)
        return status
    finally:
        # A run left on purpose says so in its lock file; a crash leaves it without (resume).
        shell.autosave.close(ended=status is not None)


def _run(shell: Shell, interp: Interpreter, notes: list, interactive: bool, state, input, output, warm_up):
    """The prompt loop (or the script's lines); the exit status once the person has left."""

    def tell_notes():
        for text, is_warning in notes:
            (shell.warn if is_warning else shell.say)(text)

    if not interactive:
        tell_notes()
        return _run_script(shell)

    from prompt_toolkit import PromptSession
    from prompt_toolkit.auto_suggest import AutoSuggestFromHistory
    from prompt_toolkit.history import FileHistory, InMemoryHistory

    from .status import Status
    from .widgets import STYLE, OrigamiCompleter, OrigamiLexer, toolbar

    session = PromptSession(
        [("class:prompt", PROMPT)],
        history=FileHistory(str(history_path(state))) if state is not None else InMemoryHistory(),
        completer=OrigamiCompleter(lambda: interp.document, lambda: interp.base_dir),
        lexer=OrigamiLexer(lambda: interp.document.points),
        style=STYLE,
        bottom_toolbar=toolbar(Status(), lambda: interp.document),
        auto_suggest=AutoSuggestFromHistory(),
        complete_while_typing=True,
        reserve_space_for_menu=pictures.MENU_ROWS,
        input=input,
        output=output,
    )

    def size():
        s = session.output.get_size()
        return s.columns, s.rows

    shell.size = size
    if input is None:
        shell.quiet = lambda: _no_echo(sys.stdin)
    if input is None and threading.current_thread() is threading.main_thread() \
            and signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        # Started by something that ignores SIGINT (a background job of a script, which the
        # shell starts so): at a terminal Ctrl-C must still stop `play` and a slow fold.
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if warm_up is None:
        warm_up = input is None and output is None  # a real terminal, not a test's pipes
    if warm_up:
        # The kernels compile (or load) while the user types the first line, not after it.
        from . import first_run, warm_up as warming

        if first_run.kernels_uncompiled():
            notes.append((WARMING, False))
        warming.start()
    # No picture on resume: in a small terminal it would scroll the resume message away; the
    # welcome's sheet line says where the model is, and `show` draws it.
    shell.say(welcome(interp.document))
    tell_notes()
    while True:
        try:
            line = session.prompt()
        except KeyboardInterrupt:
            continue  # Ctrl-C throws away the line being typed, as in a shell
        except EOFError:
            break
        if not shell.handle(line):
            break
    shell.say("bye")
    return 0


def _run_script(shell: Shell) -> int:
    """Lines from a pipe or file on stdin, run like typed ones (`origami-repl < moves.txt`).
    They are read as UTF-8 whatever the locale says (session files are UTF-8 too); a line that
    is not is refused in words, as a bad command is."""
    source = getattr(sys.stdin, "buffer", None)
    for number, raw in enumerate(source if source is not None else sys.stdin, start=1):
        try:
            line = raw.decode("utf-8") if isinstance(raw, bytes) else raw
        except UnicodeDecodeError as e:
            shell.warn(f"line {number} is not UTF-8 text (byte 0x{raw[e.start]:02X}); it was not run")
            shell.failures += 1
            continue
        if not shell.handle(line.rstrip("\r\n")):
            break
    return 1 if shell.failures else 0
