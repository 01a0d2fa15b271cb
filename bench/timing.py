"""Timing shared by the benchmarks: items per second of a piece of work, measured for a while."""

import time


def rate(work, items: int, seconds: float) -> float:
    """items/s of `work()` (which handles `items` items), called until `seconds` have passed."""
    work()  # warm
    calls = 0
    start = time.perf_counter()
    while True:
        work()
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return calls * items / elapsed
