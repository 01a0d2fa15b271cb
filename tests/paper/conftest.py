"""Shared fixtures for the fold engine tests: a fresh 200-unit square and its corner names."""

import pytest

from origami_repl.paper.points import corner_points
from origami_repl.paper.sheet import new_square

SIZE = 200.0


@pytest.fixture
def square():
    return new_square(SIZE), corner_points(SIZE)
