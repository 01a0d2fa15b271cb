"""The shipped sessions (*.ori), installed as the package data origami_repl.sessions."""
