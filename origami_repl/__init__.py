"""origami-repl: type origami folds, get conditional keyframe animations (Agui, Takeda, Nakajima).

The Python API is `Origami` (see origami_repl.api); the command line is `origami-repl`.
"""

__version__ = "0.1.0"

from .api import Origami  # noqa: E402

__all__ = ["Origami", "__version__"]
