"""The REPL driven through a pipe, no terminal: what a person types and what they see."""

from pathlib import Path

from prompt_toolkit.completion import CompleteEvent
from prompt_toolkit.document import Document as TextDocument

from origami_repl.display.preview import RAMP
from origami_repl.language.interpreter import Interpreter
from origami_repl.shell.autosave import autosaves
from origami_repl.shell.widgets import OrigamiCompleter

from conftest import CTRL_C, ENTER, SESSIONS, drive, typed


def picture_rows(text):
    """Lines of a plain preview that show paper."""
    return [line for line in text.splitlines() if line.strip() and set(line) <= set(RAMP + " ")]


def test_welcome_names_the_program_help_and_the_sheet(environ):
    rc, out = drive("", environ)
    first, second = out.splitlines()[:2]
    assert rc == 0
    assert first.startswith("origami-repl ") and "help" in first
    assert second == "sheet: 200 x 200 square, points A B C D; no steps yet"
    assert out.rstrip().endswith("bye")


def test_a_fold_changes_the_model_and_shows_its_last_frame(environ):
    i = Interpreter()
    rc, out = drive(typed("diag A C"), environ, interpreter=i)
    assert [s.text for s in i.document.steps] == ["diag A C"]
    assert "step 1 frame 9/9: diag A C" in out
    rows = picture_rows(out)
    # Fig. 5: folded onto the diagonal the sheet is a triangle, so the rows get shorter.
    widths = [len(r.strip()) for r in rows]
    assert len(rows) > 10 and widths[0] > widths[len(widths) // 2] > widths[-1]


def test_preview_off_draws_nothing_but_show_still_does(environ):
    i = Interpreter()
    _, out = drive(typed("preview off", "diag A C"), environ, interpreter=i)
    assert len(i.document.steps) == 1 and "frame 9/9" not in out
    _, out = drive(typed("preview off", "diag A C", "show 1.5"), environ)
    assert "step 1 frame 5/9: diag A C" in out and picture_rows(out)


def test_a_bad_line_shows_the_caret_and_changes_nothing(environ):
    i = Interpreter()
    _, out = drive(typed("diag A C", "diag A Q mountain"), environ, interpreter=i)
    assert "diag A Q mountain\n       ^\nunknown point 'Q'; known: A B C D" in out
    assert len(i.document.steps) == 1 and i.document.lines == ("diag A C",)
    _, out = drive(typed("daig A C"), environ)
    assert "daig A C\n^^^^\nunknown command 'daig'; did you mean 'diag'?" in out


def test_errors_are_red_unless_no_color(environ):
    colour = {k: v for k, v in environ.items() if k != "NO_COLOR"}
    _, out = drive(typed("daig"), colour)
    assert "\x1b[31mdaig\x1b[0m\n\x1b[31m^^^^\x1b[0m" in out
    _, out = drive(typed("daig"), environ)
    assert "\x1b[31m" not in out


def test_an_internal_error_is_one_red_line_and_a_log_entry(environ, state):
    class Buggy(Interpreter):
        def run_line(self, line):
            if line == "boom":
                self.document = self.document.with_line("half done")
                raise ZeroDivisionError("the engine divided by zero")
            return super().run_line(line)

    i = Buggy()
    _, out = drive(typed("diag A C", "boom", "steps"), environ, interpreter=i)
    assert "internal error: ZeroDivisionError: the engine divided by zero (traceback in" in out
    assert i.document.lines == ("diag A C",)  # as before the line
    assert "1 step, 9 frames" in out  # and the REPL went on
    log = (state / "errors.log").read_text()
    assert "line: 'boom'" in log and "Traceback" in log and "ZeroDivisionError" in log


def test_load_of_a_bad_file_names_its_line(environ, tmp_path):
    bad = tmp_path / "bad.ori"
    bad.write_text("new\ndiag A Z\n")
    _, out = drive(typed(f'load "{bad}"'), environ)
    assert f"{bad}:2:8: unknown point 'Z'" in out


def test_undo_and_redo(environ):
    i = Interpreter()
    _, out = drive(typed("diag A C", "flip", "undo", "undo", "redo"), environ, interpreter=i)
    assert [s.text for s in i.document.steps] == ["diag A C"]
    assert "undid 1 command" in out and "redid 1 command" in out
    _, out = drive(typed("undo"), environ)
    assert "nothing to undo" in out
    # more than there is: the count in plain words, the caret under it, nothing undone
    i = Interpreter()
    _, out = drive(typed("diag A C", "undo 3", "redo 2"), environ, interpreter=i)
    assert "undo 3\n     ^\nonly 1 command can be undone" in out
    assert "nothing to redo" in out and len(i.document.steps) == 1
    _, out = drive(typed("diag A C", "flip", "undo 2", "redo 3"), environ)
    assert "only 2 commands can be redone" in out


def test_ctrl_c_cancels_the_line_being_typed(environ):
    i = Interpreter()
    _, out = drive("diag A C" + CTRL_C + "flip" + ENTER, environ, interpreter=i)
    assert [s.text for s in i.document.steps] == ["flip"]


def test_quit_leaves(environ):
    i = Interpreter()
    rc, out = drive(typed("quit", "diag A C"), environ, interpreter=i)
    assert rc == 0 and out.rstrip().endswith("bye") and not i.document.steps


def test_play_prints_every_frame(environ):
    _, out = drive(typed("diag A C", "play"), environ)
    assert all(f"step 1 frame {j}/9" in out for j in range(1, 10))
    assert "played 9 frames" in out
    _, out = drive(typed("play 2"), environ)
    assert "step 2 does not exist" in out


def test_completion_offers_the_points_that_exist(environ):
    i = Interpreter()
    drive(typed("point E mid A B", "point F mid D C"), environ, interpreter=i)
    completer = OrigamiCompleter(lambda: i.document, lambda: i.base_dir)
    words = [c.text for c in completer.get_completions(TextDocument("parallel "), CompleteEvent())]
    assert words == ["A", "B", "C", "D", "E", "F"]
    partial = list(completer.get_completions(TextDocument("parallel E"), CompleteEvent()))
    assert [(c.text, c.start_position) for c in partial] == [("E", -1)]


def autosave_text(state):
    files = autosaves(state / "sessions")
    assert len(files) == 1
    return files[0].read_text()


def test_every_change_is_autosaved(environ, state):
    drive(typed("point E mid A B  # middle", "diag Q C", "diag A C", "steps", "# a note"), environ)
    assert autosave_text(state) == "point E mid A B  # middle\ndiag A C\n# a note\n"


def test_nothing_is_autosaved_when_nothing_changed(environ, state):
    drive(typed("steps", "help"), environ)
    assert autosaves(state / "sessions") == []


def test_resume_restores_the_newest_autosave(environ, state):
    drive(typed("diag A C", "flip"), environ)
    _, out = drive("", environ)
    assert "`origami-repl --resume` continues it" in out.splitlines()[2]
    i = Interpreter()
    _, out = drive(typed("steps"), environ, resume=True, interpreter=i)
    name = autosaves(state / "sessions")[0].name
    assert f"resumed {name}: 2 lines, 2 steps, 17 frames" in out
    assert [s.text for s in i.document.steps] == ["diag A C", "flip"]
    # ... and goes on saving into the same file
    drive(typed("flip"), environ, resume=True)
    assert [p.name for p in autosaves(state / "sessions")] == [name]
    assert autosave_text(state) == "diag A C\nflip\nflip\n"


def test_undo_after_resume_steps_back_through_what_was_typed_before(environ, state):
    drive(typed("point E mid A B", "diag A C", "flip"), environ)
    i = Interpreter()
    _, out = drive(typed("undo", "undo"), environ, resume=True, interpreter=i)
    assert [s.text for s in i.document.steps] == []  # flip, then diag A C undone, one at a time
    assert "E" in i.document.points
    assert autosave_text(state) == "point E mid A B\n"  # and the file says so at once
    i = Interpreter()
    drive(typed("redo"), environ, resume=True, interpreter=i)  # a resumed run has nothing to redo
    assert [s.text for s in i.document.steps] == []


def test_resume_with_nothing_to_resume(environ):
    _, out = drive("", environ, resume=True)
    assert "nothing to resume yet" in out


def test_history_persists_between_runs(environ, state):
    drive(typed("diag A C"), environ)
    assert "+diag A C" in (state / "history").read_text()
    i = Interpreter()
    drive("\x1b[A" + ENTER, environ, interpreter=i)  # up arrow: the last line again
    assert [s.text for s in i.document.steps] == ["diag A C"]


def test_creases_shows_the_crease_pattern(environ):
    i = Interpreter()
    _, out = drive(typed("diag A C unfold", "creases"), environ, interpreter=i)
    assert "crease pattern: 1 crease edge" in out
    assert out.count("@") > 200  # the white sheet, drawn in the plain preview after the message
    assert out.count("+") > 20  # the valley crease BD, a line of '+' in plain text


def test_a_fold_that_takes_more_than_its_flap_says_so_under_its_picture(environ):
    # sessions/dart.ori typed line by line: each wing takes the corner flaps lying over it
    # (tests/paper/test_basic_folds.py); the REPL says so after the picture and its caption,
    # where the eye is when the prompt comes back.
    lines = [line for line in (SESSIONS / "dart.ori").read_text().splitlines()
             if line.strip() and not line.startswith("#")]
    rc, out = drive(typed(*lines), environ)
    assert rc == 0
    for wing, fold in (("K", "parallel FW move K flap K"), ("J", "parallel FV move J flap J")):
        caption = out.index(f"frame 9/9: {fold}")
        note = out.index(f"the flap holding {wing} takes the layers lying over it")
        assert caption < note < caption + 300
