"""The engine's small caches (paper/bounded.py) keep their newest entries, and two threads
filling one at once (the REPL's warm-up folding while a typed fold does) never raise."""

import threading

from origami_repl.paper.bounded import remember


def test_the_oldest_entries_go_first():
    cache = {}
    for k in range(10):
        remember(cache, k, k * k, 4)
    assert list(cache) == [6, 7, 8, 9] and cache[9] == 81


def test_two_threads_filling_one_cache_never_raise():
    cache, errors = {}, []

    def fill(offset):
        try:
            for k in range(300_000):
                remember(cache, (offset, k), k, 8)
        except Exception as e:  # noqa: BLE001 - what the test is about
            errors.append(e)

    threads = [threading.Thread(target=fill, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == [] and len(cache) <= 10
