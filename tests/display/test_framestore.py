"""The emulated 9-bit-plane frame store (paper section 5: 256 x 256, R G B 3 bits each)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_repl.display.framestore import LEVEL_TO_BYTE, SIZE, FrameStore


def random_levels(seed: int) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 8, size=(SIZE, SIZE, 3), dtype=np.uint8)


@settings(max_examples=25, deadline=None)
@given(st.integers(min_value=0, max_value=2**32 - 1))
def test_planes_to_rgb24_and_back_round_trip(seed):
    """Section 5: planes -> 24-bit image -> planes loses nothing, for any contents."""
    store = FrameStore.from_levels(random_levels(seed))
    again = FrameStore.from_rgb24(store.to_rgb24())
    assert again == store
    assert np.array_equal(again.planes, store.planes)
    assert np.array_equal(store.levels(), random_levels(seed))


def test_every_exported_pixel_is_one_of_512_colours():
    """Section 5: 3 bits per channel, so every 24-bit value is one of 8 per channel (512)."""
    rgb = FrameStore.from_levels(random_levels(7)).to_rgb24()
    assert set(np.unique(rgb)) <= set(LEVEL_TO_BYTE.tolist())
    assert LEVEL_TO_BYTE.tolist() == [0, 36, 73, 109, 146, 182, 219, 255]
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) <= 512


def test_planes_are_the_storage_with_bit_layout_and_y_up():
    """Section 5.2: plane k = channel*3 + bit, indexed [Y-1, X-1] with row 0 the bottom (Y=1)."""
    levels = np.zeros((SIZE, SIZE, 3), dtype=np.uint8)
    levels[0, 0] = (5, 2, 7)  # pixel X = 1, Y = 1: bottom left of the screen
    store = FrameStore.from_levels(levels)
    assert store.planes.shape == (9, SIZE, SIZE)
    expected = [1, 0, 1, 0, 1, 0, 1, 1, 1]  # R=5 -> 101, G=2 -> 010, B=7 -> 111, LSB first
    assert store.planes[:, 0, 0].astype(int).tolist() == expected
    assert store.planes[:, 1:, :].sum() == 0 and store.planes[:, :, 1:].sum() == 0
    rgb = store.to_rgb24()
    assert rgb[SIZE - 1, 0].tolist() == [182, 73, 255]  # bottom row of the image
    assert rgb[0, 0].tolist() == [0, 0, 0]


def test_blank_fills_every_pixel():
    """Section 5: a blank store is the background colour everywhere."""
    store = FrameStore.blank((1, 1, 2))
    assert (store.levels() == (1, 1, 2)).all()
    assert store == FrameStore.from_levels(np.broadcast_to(np.uint8([1, 1, 2]), (SIZE, SIZE, 3)))
    assert store != FrameStore.blank((1, 1, 3))


def test_planes_are_read_only():
    """A stored frame cannot change under a caller who kept a reference to it."""
    store = FrameStore.blank((0, 0, 0))
    with pytest.raises(ValueError):
        store.planes[0, 0, 0] = True


def test_from_rgb24_rejects_values_the_hardware_cannot_show():
    """Section 5: only the 8 levels of a 3-bit channel exist."""
    rgb = FrameStore.blank((3, 3, 3)).to_rgb24().copy()
    rgb[10, 20, 1] = 37
    with pytest.raises(ValueError, match="37"):
        FrameStore.from_rgb24(rgb)
    with pytest.raises(ValueError):
        FrameStore.from_rgb24(np.zeros((10, 10, 3), dtype=np.uint8))


def test_from_levels_rejects_out_of_range_and_wrong_shape():
    """Levels are 0..7 per channel on a 256 x 256 screen."""
    with pytest.raises(ValueError):
        FrameStore.from_levels(np.full((SIZE, SIZE, 3), 8, dtype=np.uint8))
    with pytest.raises(ValueError):
        FrameStore.from_levels(np.zeros((SIZE, SIZE), dtype=np.uint8))
    with pytest.raises(ValueError):
        FrameStore(np.full((9, SIZE, SIZE), 2, dtype=np.uint8))


def test_from_indexed_matches_from_levels():
    """The renderer's indexed path packs the same planes as per-pixel levels."""
    rng = np.random.default_rng(3)
    table = rng.integers(0, 8, size=(20, 3))
    index = rng.integers(0, 20, size=(SIZE, SIZE))
    assert FrameStore.from_indexed(table, index) == FrameStore.from_levels(table[index])
    with pytest.raises(ValueError):
        FrameStore.from_indexed(table, np.full((SIZE, SIZE), 20))
