"""The origami-repl command: the REPL, and replay / check / show for scripts.

A thin click layer over the core: each subcommand loads a session through the interpreter,
then exports, reports or draws. Exit status 2 means the session file (or an argument) was
refused, 1 that writing failed. prompt_toolkit is imported only when the REPL starts, so the
batch commands start fast.
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
import shutil
import signal
import sys
import threading
from pathlib import Path

import click

from .. import __version__
from ..errors import FileExistsRefusal, OrigamiError, ParseError, SessionFileError, StepNotFound
from ..exporting import FORMATS
from ..language.registry import DELAY_MAX, FRAMES_MAX, FRAMES_MIN, SCALE_MAX

# Where `replay` writes when no --out is given: the session's stem plus this, in the current
# folder (a PNG sequence is a folder of numbered frames).
_SUFFIX = {"gif": ".gif", "apng": ".png", "png": "", "fold": ".fold", "text": ".txt"}
_CONTEXT = {"help_option_names": ["-h", "--help"]}


def _version(f):
    return click.version_option(__version__, "--version", prog_name="origami-repl")(f)


def _refuse(error: SessionFileError, path: Path | None) -> None:
    from .session_files import refusal_text

    click.echo(refusal_text(error, path), err=True)
    sys.exit(2)


_FIT = {"on": True, "off": False, "follow": "follow"}  # --fit as the `fit` command sets it


def _note_first_compile(draws: bool = True):
    """Say so when this run compiles the kernels, and start the drawing kernels' compile in a
    second process meanwhile (warm_up.draw_elsewhere) if it `draws`; returns it for `_loaded`."""
    from .first_run import NOTE, kernels_uncompiled

    if kernels_uncompiled():
        from .warm_up import draw_elsewhere

        click.echo(NOTE, err=True)
        return draw_elsewhere() if draws else None
    return None


def _loaded(drawing, session: str | None, **overrides):
    """`_load`, then wait for the drawing kernels' process before anything is drawn; ended at
    once when the session is refused (nothing will be drawn)."""
    from .warm_up import finish, stop

    try:
        loaded = _load(session, **overrides)
    except BaseException:
        stop(drawing)
        raise
    finish(drawing)
    return loaded


def _export_failed(error: OrigamiError):
    from ..display.export import ExportInterrupted
    from .boundary import EXIT_INTERRUPTED, EXIT_WRITE_FAILED

    hint = " (--force overwrites)" if isinstance(error, FileExistsRefusal) else ""
    click.echo(f"origami-repl: {error}{hint}", err=True)
    sys.exit(EXIT_INTERRUPTED if isinstance(error, ExportInterrupted) else EXIT_WRITE_FAILED)


class _Degrees(click.FloatRange):
    """An angle in degrees within a range, and a number: nan and inf are refused here, when the
    command line is read, not later (a NaN compares with no bound, so FloatRange lets it in)."""

    def convert(self, value, param, ctx):
        number = super().convert(value, param, ctx)
        if number != number or number in (float("inf"), float("-inf")):
            self.fail(f"{value!r} is not a number of degrees", param, ctx)
        return number


def _load(session: str | None, **overrides):
    """(document, the session file's path) or exit 2 with the refusal on stderr."""
    from .session_files import default_session, load_session

    try:
        if session is None:
            with default_session() as path:
                return load_session(path, path.name, **overrides), path
        path = Path(session)
        return load_session(path, session, **overrides), path
    except SessionFileError as e:
        _refuse(e, path if session is not None else None)
    except OrigamiError as e:
        click.echo(f"origami-repl: {e}", err=True)
        sys.exit(2)


class _Bounded(click.Group):
    """The command group inside the one error boundary (boundary.py): whatever a subcommand
    raises past its own handling prints as one line, never a traceback."""

    def invoke(self, ctx: click.Context):
        from .boundary import (EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_REFUSED, EXIT_WRITE_FAILED, internal_text,
                               log_traceback, os_error_text)

        try:
            return super().invoke(ctx)
        except (click.exceptions.ClickException, click.exceptions.Exit, click.exceptions.Abort):
            raise  # click's own: usage errors and exits already say what they mean
        except KeyboardInterrupt:
            _say_error("interrupted")
            ctx.exit(EXIT_INTERRUPTED)
        except OrigamiError as e:
            _say_error(str(e))
            ctx.exit(EXIT_REFUSED)
        except OSError as e:
            _say_error(f"cannot go on: {os_error_text(e)}")
            ctx.exit(EXIT_WRITE_FAILED)
        except Exception as e:
            _say_error(internal_text(e, log_traceback(e, f"command line: {' '.join(sys.argv[1:])!r}")))
            ctx.exit(EXIT_INTERNAL)


def _ended_by_signals(command):
    """The command ends on SIGTERM and SIGHUP as on Ctrl-C (_signals_interrupt). Only for the
    commands that write files: the REPL keeps the signals' own meaning (a `kill` ends it, its
    autosave already on disk), where a Ctrl-C would only cancel the line being typed."""
    @functools.wraps(command)
    def run(*args, **kwargs):
        with _signals_interrupt():
            return command(*args, **kwargs)
    return run


@contextlib.contextmanager
def _signals_interrupt():
    """SIGTERM and SIGHUP (a closed terminal, `kill`) end a command as Ctrl-C does: the export
    in progress removes its temporary file and says what was written, instead of dying with a
    .part file left and nothing said."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    kept = {}
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            kept[name] = signal.signal(getattr(signal, name), interrupt)
    try:
        yield
    finally:
        for name, handler in kept.items():
            signal.signal(getattr(signal, name), handler)


def _say_error(text: str) -> None:
    try:
        click.echo(f"origami-repl: {text}", err=True)
    except OSError:  # stderr gone too: the exit status is all that is left
        pass


@click.group(cls=_Bounded, invoke_without_command=True, context_settings=_CONTEXT)
@_version
@click.option("--resume", is_flag=False, flag_value="", default=None, metavar="[NAME]",
              help="Continue an autosaved session: the one a crash interrupted, else the newest, or the one NAMEd.")
@click.option("--autosaves", "list_autosaves", is_flag=True, help="List the autosaved sessions and leave.")
@click.pass_context
def main(ctx: click.Context, resume: str | None, list_autosaves: bool) -> None:
    """Type origami folds at a prompt and watch them animate.

    Without a command, starts the REPL (type `help` there). The commands below replay saved
    sessions for scripts."""
    if ctx.invoked_subcommand is None:
        from .repl import autosaves_text, run_repl
        from .state import sessions_dir, state_dir

        if list_autosaves:
            click.echo(autosaves_text(sessions_dir(state_dir())))
            return
        ctx.exit(run_repl(resume=False if resume is None else (resume or True)))


@main.command(context_settings=_CONTEXT)
@_version
@click.argument("session", required=False, type=click.Path(exists=True, dir_okay=False))
@click.option("--out", "-o", type=click.Path(), help="File (or folder, for png) to write; default SESSION's name + .gif here.")
@click.option("--format", "fmt", type=click.Choice(FORMATS), help="Export format (default: from --out, else gif).")
@click.option("--view", type=_Degrees(-180, 180), metavar="THETA", help="View angle in degrees, overriding the session's.")
@click.option("--rotate", type=_Degrees(-180, 180), metavar="DEG",
              help="Turn in the paper's plane in degrees (as `rotate`), overriding the session's.")
@click.option("--turn", type=_Degrees(-180, 180), metavar="DEG",
              help="Turn about the vertical axis in degrees (as `turn`), overriding the session's.")
@click.option("--frames", type=click.IntRange(FRAMES_MIN, FRAMES_MAX), metavar="N", help="Frames per step, overriding the session's.")
@click.option("--fit", type=click.Choice(("on", "off", "follow")),
              help="Framing, overriding the session's: on fits the whole animation, follow lets the camera follow each step.")
@click.option("--scale", type=click.IntRange(1, SCALE_MAX), metavar="K", help="Enlarge images K times.")
@click.option("--delay", type=click.IntRange(1, DELAY_MAX), metavar="MS", help="Milliseconds per frame (gif, apng).")
@click.option("--hold", type=click.IntRange(0, DELAY_MAX), metavar="MS",
              help="Extra milliseconds on each key frame: the flat sheet and every step's end (gif, apng).")
@click.option("--force", is_flag=True, help="Overwrite an existing output.")
@_ended_by_signals
def replay(session, out, fmt, view, rotate, turn, frames, fit, scale, delay, hold, force):
    """Replay SESSION (default: a bundled example) and export its animation."""
    from ..atomic import refuse_existing
    from ..exporting import STREAM_FORMATS, export, export_to_stream, format_for
    from .boundary import EXIT_INTERRUPTED
    from .session_files import DEFAULT_SESSION

    if out == "":
        raise click.BadParameter("needs a file name (or - for standard output)", param_hint="--out")
    if out == "-":
        if fmt not in STREAM_FORMATS:
            raise click.BadParameter("- writes to standard output with --format text or --format fold only",
                                     param_hint="--out")
        doc, _ = _loaded(_note_first_compile(draws=fmt != "fold"), session, frames=frames, view=view,
                         rotate=rotate, turn=turn, fit=_FIT.get(fit))
        export_to_stream(doc, fmt, sys.stdout)
        return
    if out is None:
        stem = Path(session).stem if session is not None else Path(DEFAULT_SESSION).stem
        out, fmt = stem + _SUFFIX[fmt or "gif"], fmt or "gif"
    out = Path(out)
    try:
        # Before any work: an output that cannot be written is refused before the session folds.
        fmt = format_for(out, fmt)
        if fmt != "png":
            refuse_existing(out, force)
    except OrigamiError as e:
        _export_failed(e)
    drawing = _note_first_compile(draws=fmt != "fold")
    doc, path = _loaded(drawing, session, frames=frames, view=view, rotate=rotate, turn=turn,
                        fit=_FIT.get(fit))
    try:
        if fmt == "fold":
            written = export(doc, out, fmt, overwrite=force)
        else:
            with click.progressbar(length=doc.frame_count, label=f"writing {out}", file=sys.stderr) as bar:
                def progress(done, total):
                    bar.update(done - bar.pos)

                written = export(doc, out, fmt, scale=scale, delay=delay, hold=hold, overwrite=force,
                                 progress=progress)
    except KeyboardInterrupt:  # Ctrl-C, SIGTERM, SIGHUP: the temporary file is gone already
        _say_error(f"interrupted: nothing was written to {out}")
        sys.exit(EXIT_INTERRUPTED)
    except OrigamiError as e:
        _export_failed(e)
    frames_text = f"{doc.frame_count} frame{'' if doc.frame_count == 1 else 's'}"
    if len(written) == 1:
        click.echo(f"wrote {written[0]} ({frames_text})")
    else:
        click.echo(f"wrote {len(written)} files, {written[0].name} .. {written[-1].name}, in {written[0].parent}")


@main.command(context_settings=_CONTEXT)
@_version
@click.argument("session", type=click.Path(exists=True, dir_okay=False))
@click.option("--json", "as_json", is_flag=True, help="Print the report as JSON.")
def check(session, as_json):
    """Replay SESSION and report how far each step stretches the paper."""
    from ..language.reports import check_report, check_text

    doc, _ = _load(session)
    report = check_report(doc)
    click.echo(json.dumps(report, indent=2) if as_json else check_text(report))


@main.command(context_settings=_CONTEXT)
@_version
@click.argument("session", type=click.Path(exists=True, dir_okay=False))
@click.argument("where", required=False, metavar="[STEP[.FRAME]]")
@click.option("--plain", is_flag=True, help="Plain characters, no colour (the default when not on a terminal).")
def show(session, where, plain):
    """Print a picture of one frame of SESSION: the end, after STEP, or STEP.FRAME."""
    from ..display.preview import detect_colour_mode
    from ..language import Show, parse_line
    from ..timeline import resolve
    from .pictures import draw

    step = frame = None
    if where is not None:
        # The same grammar as `show 3.5` at the prompt, so both accept the same addresses.
        try:
            cmd = parse_line(f"show {where}")
        except ParseError as e:
            raise click.BadParameter(e.message, param_hint="STEP[.FRAME]") from None
        if not isinstance(cmd, Show):
            raise click.BadParameter(f"'{where}' is not a step", param_hint="STEP[.FRAME]")
        step, frame = cmd.step, cmd.frame
    drawing = _note_first_compile()
    doc, _ = _loaded(drawing, session)
    try:
        ref = resolve(doc, step, frame)
    except StepNotFound as e:
        raise click.BadParameter(str(e), param_hint="STEP[.FRAME]") from None
    mode = "plain" if plain or not sys.stdout.isatty() else detect_colour_mode(os.environ)
    columns, rows = shutil.get_terminal_size((80, 24))
    # The caption and the shell's next prompt are all that must stay on screen here.
    click.echo(draw(doc, ref, (columns, rows), mode, reserved=2), nl=False)
