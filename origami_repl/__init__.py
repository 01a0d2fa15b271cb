"""origami-repl: type origami folds, get conditional keyframe animations (Agui, Takeda, Nakajima)."""

__version__ = "0.1.0"
