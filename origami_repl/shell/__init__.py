"""The two places origami-repl talks to a person: the prompt_toolkit REPL and the click CLI.

Everything below the shell returns values and raises typed errors; the shell turns them into
text, colours, pictures and exit statuses. Modules that need prompt_toolkit (repl, widgets) are
imported only when the REPL starts, so `origami-repl replay` never pays for them.
"""
