"""Small caches that keep their newest entries: a dict filled in insertion order, the oldest
dropped first once it holds `limit`.

Two threads may fill one at the same time (the REPL's background warm-up folds while the first
typed fold does), so dropping tolerates an entry another thread dropped or added meanwhile:
reading a dict's first key while it changes raises RuntimeError, and popping a key twice a
KeyError, either of which once ended a typed command with an internal error.
"""

from __future__ import annotations


def remember(cache: dict, key, value, limit: int) -> None:
    """cache[key] = value, dropping the oldest entries first while it holds `limit` or more."""
    while len(cache) >= limit:
        try:
            cache.pop(next(iter(cache)), None)
        except (RuntimeError, StopIteration):  # changed by another thread meanwhile
            break
    cache[key] = value
