"""The benchmark suite: run `python -m bench.run` (see bench/README.md). Not part of the tests."""
