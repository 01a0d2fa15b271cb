"""`python -m origami_repl`: the same as the origami-repl command."""

from origami_repl.shell.cli import main

if __name__ == "__main__":
    main(prog_name="origami-repl")
