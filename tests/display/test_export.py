import io
import re
"""Exports of the frame store (paper section 5's 512-colour display) read back with Pillow."""

import os

import numpy as np
import pytest
from PIL import Image, ImageSequence

from origami_repl.display import export
from origami_repl.display.export import (
    ExportInterrupted,
    sequence_names,
    to_image,
    write_apng,
    write_gif,
    write_png,
    write_png_sequence,
)
from origami_repl.display.framestore import SIZE, FrameStore
from origami_repl.display.render import render
from origami_repl.errors import LimitError, OrigamiError, WriteError
from scenes import square_two_faces, view_of


def folding_frames(count: int = 4) -> list[FrameStore]:
    """The creased square turning about the x axis: a few different, realistic frames."""
    scene, positions = square_two_faces(creased=True)
    return [render(scene, positions, view_of(angle)) for angle in np.linspace(0, 150, count)]


def read_frames(path) -> tuple[list[np.ndarray], list[float], dict]:
    with Image.open(path) as image:
        info = dict(image.info)
        pixels, durations = [], []
        for frame in ImageSequence.Iterator(image):
            pixels.append(np.asarray(frame.convert("RGB")))
            durations.append(frame.info.get("duration"))
    return pixels, durations, info


def read_rgb(path) -> np.ndarray:
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def test_to_image_is_the_24_bit_view_scaled_by_blocks():
    """The exported picture is to_rgb24, each pixel an exact scale x scale block."""
    store = folding_frames(2)[1]
    assert np.array_equal(np.asarray(to_image(store)), store.to_rgb24())
    big = np.asarray(to_image(store, scale=3))
    assert big.shape == (768, 768, 3)
    assert np.array_equal(big[::3, ::3], store.to_rgb24())
    assert np.array_equal(big[2::3, 1::3], store.to_rgb24())


@pytest.mark.parametrize("jit", [True, False], ids=["kernels", "numpy"])
def test_to_image_shows_each_of_the_512_colours_as_to_rgb24_does(jit):
    """Every colour the nine planes can hold (section 5), top row first, with the compiled
    read-out (four bytes a pixel) and without it: the same image."""
    from origami_repl.display import fast

    codes = np.arange(SIZE * SIZE) % 512  # every code 128 times, different along each row
    levels = np.stack([(codes >> (3 * c)) & 7 for c in range(3)], axis=1).astype(np.uint8)
    store = FrameStore.from_levels(levels.reshape(SIZE, SIZE, 3))
    had = fast.kernels() is not None
    if jit and not had:
        pytest.skip("the compiled kernels are off (ORIGAMI_NO_JIT) or numba is missing")
    try:
        fast.use_kernels(jit)
        image, big = to_image(store), to_image(store, scale=2)
        rgb = store.to_rgb24()
    finally:
        fast.use_kernels(had)
    assert image.mode == "RGB" and image.size == (SIZE, SIZE)
    assert np.array_equal(np.asarray(image), rgb)
    assert np.array_equal(np.asarray(big)[1::2, ::2], rgb)
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) == 512


def test_groups_of_one_colour_read_out_as_every_other_pixel():
    # The read-out's short cut (a group of eight pixels of one colour, most of a frame) for
    # each of the 512 colours, beside groups of eight different ones, against to_rgb24; and an
    # image made first keeps its pixels when the next is made (the read-out buffer is reused).
    codes = np.repeat(np.arange(SIZE * SIZE // 8) % 512, 8)  # each group one colour
    mixed = np.arange(SIZE * SIZE) % 509  # and rows where every group is mixed
    codes = np.where((np.arange(SIZE * SIZE) // SIZE) % 4 == 3, mixed, codes)
    levels = np.stack([(codes >> (3 * c)) & 7 for c in range(3)], axis=1).astype(np.uint8)
    store = FrameStore.from_levels(levels.reshape(SIZE, SIZE, 3))
    first = to_image(store)
    kept = np.asarray(first).copy()
    other = to_image(FrameStore.blank((7, 0, 0)))
    assert np.array_equal(np.asarray(first), store.to_rgb24()) and np.array_equal(np.asarray(first), kept)
    assert (np.asarray(other) == (255, 0, 0)).all()


@pytest.mark.parametrize("scale", [0, 17, 2.5, True, "2"])
def test_scale_is_a_whole_number_1_to_16(scale):
    """Scales outside 1..16 are refused before anything is written."""
    with pytest.raises(ValueError, match="1..16"):
        to_image(FrameStore.blank((0, 0, 0)), scale)


def test_png_pixels_equal_to_rgb24(tmp_path):
    """A PNG holds the 512-colour frame exactly."""
    store = folding_frames(3)[2]
    path = write_png(store, tmp_path / "frame.png", scale=2)
    with Image.open(path) as image:
        assert image.format == "PNG" and image.mode == "RGB" and image.size == (512, 512)
        assert np.array_equal(np.asarray(image)[::2, ::2], store.to_rgb24())
    assert FrameStore.from_rgb24(read_rgb(path)[::2, ::2]) == store


def test_png_refuses_to_overwrite_unless_told(tmp_path):
    """An existing file is kept; the message names it and how to force it."""
    path = tmp_path / "frame.png"
    path.write_bytes(b"precious")
    with pytest.raises(OrigamiError, match="frame.png already exists; not overwriting it"):
        write_png(FrameStore.blank((0, 0, 0)), path)
    assert path.read_bytes() == b"precious"
    write_png(FrameStore.blank((0, 0, 0)), path, overwrite=True)
    assert read_rgb(path).shape == (256, 256, 3)


def test_png_into_a_missing_folder_is_a_user_error(tmp_path):
    """A folder that does not exist is named in the error."""
    with pytest.raises(OrigamiError, match="does not exist"):
        write_png(FrameStore.blank((0, 0, 0)), tmp_path / "nowhere" / "frame.png")


def fail_midway(exception):
    """A replacement for Image.save that writes half a file and then fails."""
    def save(self, fp, *args, **kwargs):
        with open(fp, "wb") as handle:
            handle.write(b"\x89PNG half a file")
        raise exception
    return save


class _FailingFile(io.FileIO):
    """A file that takes the first writes and fails on the third, as a disk filling up would."""

    def __init__(self, path, mode, exception):
        super().__init__(path, mode.replace("b", ""))
        self.exception, self.writes = exception, 0

    def write(self, data):
        self.writes += 1
        if self.writes == 3:
            raise self.exception
        return super().write(data)


def fail_writes_midway(monkeypatch, exception):
    """Every way the writers write fails partway: Pillow's own saving (single PNGs) and the
    files the animation writers stream their frames into."""
    monkeypatch.setattr(Image.Image, "save", fail_midway(exception))
    monkeypatch.setattr("origami_repl.display.export.open",
                        lambda path, mode="r", *a, **k: _FailingFile(path, mode, exception), raising=False)


@pytest.mark.parametrize("exception", [OSError("disk full"), KeyboardInterrupt()])
@pytest.mark.parametrize("writer", ["png", "gif", "apng"])
def test_a_failed_write_leaves_no_file_and_no_temporary(tmp_path, monkeypatch, writer,
                                                        exception):
    """Atomic writes: nothing under the final name, no temporary left, and the failure said of
    the file asked for (a disk's failure as a WriteError naming it; Ctrl-C as itself)."""
    fail_writes_midway(monkeypatch, exception)
    frames = folding_frames(2)
    target = tmp_path / f"out.{writer}"
    expected = (WriteError, re.escape(f"cannot write {target}: disk full")) if isinstance(exception, OSError) else (KeyboardInterrupt, None)
    with pytest.raises(expected[0], match=expected[1]):
        if writer == "png":
            write_png(frames[0], target)
        elif writer == "gif":
            write_gif(frames, target)
        else:
            write_apng(frames, target)
    assert os.listdir(tmp_path) == []


def test_a_failed_overwrite_keeps_the_old_file(tmp_path, monkeypatch):
    """With overwrite=True the old file stays whole until the new one is complete."""
    path = tmp_path / "anim.gif"
    path.write_bytes(b"the old animation")
    fail_writes_midway(monkeypatch, OSError("disk full"))
    with pytest.raises(WriteError, match="disk full"):
        write_gif(folding_frames(2), path, overwrite=True)
    assert path.read_bytes() == b"the old animation"
    assert os.listdir(tmp_path) == ["anim.gif"]


def test_png_sequence_names_sort_in_frame_order(tmp_path):
    """prefix_0001.png ..., zero-padded to sort; the folder is created; progress reported."""
    frames = folding_frames(3)
    calls = []
    paths = write_png_sequence(frames, tmp_path / "seq", prefix="crane", progress=lambda d, t:
                               calls.append((d, t)))
    assert [p.name for p in paths] == ["crane_0001.png", "crane_0002.png", "crane_0003.png"]
    assert sorted(os.listdir(tmp_path / "seq")) == [p.name for p in paths]
    assert calls == [(1, 3), (2, 3), (3, 3)]
    for frame, path in zip(frames, paths):
        assert np.array_equal(read_rgb(path), frame.to_rgb24())
    names = sequence_names(12345)
    assert names[0] == "frame_00001.png" and names == sorted(names)


def test_png_sequence_checks_every_name_before_writing(tmp_path):
    """A refusal leaves nothing half-done: frame 1 is not written if frame 2 exists."""
    (tmp_path / "frame_0002.png").write_bytes(b"keep")
    with pytest.raises(OrigamiError, match="frame_0002.png"):
        write_png_sequence(folding_frames(3), tmp_path)
    assert os.listdir(tmp_path) == ["frame_0002.png"]


def test_png_sequence_interrupted_reports_the_finished_files(tmp_path, monkeypatch):
    """Ctrl-C mid-sequence: the finished frames are whole, the caller is told which."""
    real_save = Image.Image.save
    count = {"saves": 0}

    def save(self, fp, *args, **kwargs):
        count["saves"] += 1
        if count["saves"] == 3:
            with open(fp, "wb") as handle:
                handle.write(b"half")
            raise KeyboardInterrupt
        return real_save(self, fp, *args, **kwargs)

    monkeypatch.setattr(Image.Image, "save", save)
    monkeypatch.setattr(export, "encoding_threads", lambda: 1)  # one writer: the 3rd save is frame 3
    frames = folding_frames(5)
    with pytest.raises(ExportInterrupted) as caught:
        write_png_sequence(frames, tmp_path)
    assert isinstance(caught.value, OrigamiError)
    assert isinstance(caught.value.__cause__, KeyboardInterrupt)
    assert [p.name for p in caught.value.written] == ["frame_0001.png", "frame_0002.png"]
    assert "2 of 5" in str(caught.value)
    assert sorted(os.listdir(tmp_path)) == ["frame_0001.png", "frame_0002.png"]
    for frame, path in zip(frames, caught.value.written):
        assert np.array_equal(read_rgb(path), frame.to_rgb24())


def test_gif_frames_duration_loop_and_exact_colours(tmp_path):
    """GIF: one frame per store, the delay, forever-looping, colours exactly the store's."""
    frames = folding_frames(4)
    calls = []
    path = write_gif(frames, tmp_path / "fold.gif", delay_ms=120,
                     progress=lambda d, t: calls.append((d, t)))
    pixels, durations, info = read_frames(path)
    assert len(pixels) == 4
    assert durations == [120] * 4
    assert info["loop"] == 0
    assert calls == [(1, 4), (2, 4), (3, 4), (4, 4)]
    for frame, image in zip(frames, pixels):
        assert np.array_equal(image, frame.to_rgb24())


@pytest.mark.parametrize("loop, stored", [(0, 0), (1, None), (3, 2)])
def test_gif_loop_counts_plays(tmp_path, loop, stored):
    """loop = how many times it plays; GIF stores the repeats after the first, none for once."""
    path = write_gif(folding_frames(2), tmp_path / "a.gif", loop=loop)
    assert read_frames(path)[2].get("loop") == stored


def test_gif_delay_is_rounded_to_hundredths(tmp_path):
    """GIF keeps delays in 1/100 s: 85 ms is stored as 90 ms."""
    assert read_frames(write_gif(folding_frames(2), tmp_path / "a.gif", delay_ms=85))[1] == [90] * 2


def test_gif_scale(tmp_path):
    """Scaled GIF frames are exact pixel blocks."""
    frames = folding_frames(2)
    pixels, _, _ = read_frames(write_gif(frames, tmp_path / "a.gif", scale=2))
    assert pixels[0].shape == (512, 512, 3)
    assert np.array_equal(pixels[1][1::2, ::2], frames[1].to_rgb24())


def test_gif_with_more_than_256_colours_fails_clearly(tmp_path):
    """A GIF palette has 256 entries; 512 colours are refused, not approximated."""
    rng = np.random.default_rng(0)
    frames = [FrameStore.from_levels(rng.integers(0, 8, (256, 256, 3), dtype=np.uint8))]
    with pytest.raises(LimitError, match="512 colours"):
        write_gif(frames, tmp_path / "a.gif")
    assert os.listdir(tmp_path) == []


def test_gif_of_exactly_256_colours_is_exact(tmp_path):
    """The palette is built from the colours used: 256 distinct colours all survive."""
    codes = np.arange(256 * 256) % 256
    levels = np.stack([codes // 64, (codes // 8) % 8, codes % 8], axis=1).reshape(256, 256, 3)
    frame = FrameStore.from_levels(levels.astype(np.uint8))
    pixels, _, _ = read_frames(write_gif([frame], tmp_path / "a.gif"))
    assert np.array_equal(pixels[0], frame.to_rgb24())


def test_apng_frames_duration_loop_and_exact_colours(tmp_path):
    """APNG: every frame exact, the delay and the play count as given."""
    frames = folding_frames(4)
    path = write_apng(frames, tmp_path / "fold.png", delay_ms=55, loop=2, scale=2)
    pixels, durations, info = read_frames(path)
    assert len(pixels) == 4
    assert durations == [55] * 4
    assert info["loop"] == 2
    for frame, image in zip(frames, pixels):
        assert image.shape == (512, 512, 3)
        assert np.array_equal(image[::2, ::2], frame.to_rgb24())


@pytest.mark.parametrize("writer, suffix", [(write_gif, "gif"), (write_apng, "png")])
def test_a_delay_per_frame_is_kept_frame_by_frame(tmp_path, writer, suffix):
    """One delay for each frame (how `hold` keeps key frames longer on screen)."""
    frames = folding_frames(4)
    _, durations, _ = read_frames(writer(frames, tmp_path / f"a.{suffix}", delay_ms=[500, 80, 80, 600]))
    assert durations == [500, 80, 80, 600]
    with pytest.raises(ValueError, match="3 delays for 4 frames"):
        writer(frames, tmp_path / f"b.{suffix}", delay_ms=[80, 80, 80])
    with pytest.raises(ValueError, match=">= 1"):
        writer(frames, tmp_path / f"c.{suffix}", delay_ms=[80, 0, 80, 80])
    assert not (tmp_path / f"b.{suffix}").exists() and not (tmp_path / f"c.{suffix}").exists()


@pytest.mark.parametrize("writer, suffix", [(write_gif, "gif"), (write_apng, "png")])
def test_identical_frames_merge_but_play_the_same(tmp_path, writer, suffix):
    """A repeated frame (a held key state) is merged with the delays added: same playback."""
    a, b = folding_frames(2)
    pixels, durations, _ = read_frames(writer([a, a, b], tmp_path / f"a.{suffix}", delay_ms=80))
    assert len(pixels) == 2 and durations == [160, 80]
    assert np.array_equal(pixels[0], a.to_rgb24()) and np.array_equal(pixels[1], b.to_rgb24())


@pytest.mark.parametrize("writer", [write_gif, write_apng])
def test_animations_refuse_to_overwrite(tmp_path, writer):
    """Existing animations are kept unless overwrite=True."""
    path = tmp_path / "anim"
    path.write_bytes(b"old")
    with pytest.raises(OrigamiError, match="already exists"):
        writer(folding_frames(2), path)
    assert path.read_bytes() == b"old"
    writer(folding_frames(2), path, overwrite=True)
    assert len(read_frames(path)[0]) == 2


def test_animation_arguments_are_checked(tmp_path):
    """No frames, a zero delay or a negative loop are refused with a ValueError."""
    with pytest.raises(ValueError):
        write_gif([], tmp_path / "a.gif")
    with pytest.raises(ValueError):
        write_apng(folding_frames(2), tmp_path / "a.png", delay_ms=0)
    with pytest.raises(ValueError):
        write_gif(folding_frames(2), tmp_path / "a.gif", loop=-1)
    assert os.listdir(tmp_path) == []
    assert export.MAX_SCALE == 16


@pytest.mark.parametrize("writer, suffix", [(write_gif, "gif"), (write_apng, "png")])
def test_animations_are_written_one_frame_at_a_time(tmp_path, writer, suffix):
    """Memory does not grow with the frame count (issue 18): drawn frames are let go as soon as
    they are encoded, so at most the frame last written and the one waiting are held."""
    import gc
    import weakref

    class Tracked(FrameStore):  # FrameStore has slots; this one can be watched with a weakref
        pass

    a, b = folding_frames(2)
    alive = [0]
    most = 0

    def gone():
        alive[0] -= 1

    def frames():
        nonlocal most
        for i in range(40):
            store = Tracked(np.array((a if i % 3 else b).planes))  # a fresh copy each time
            alive[0] += 1
            weakref.finalize(store, gone)
            gc.collect()
            most = max(most, alive[0])
            yield store

    pixels, durations, _ = read_frames(writer(frames(), tmp_path / f"a.{suffix}", delay_ms=20, count=40))
    assert most <= 2
    assert sum(durations) == 40 * 20 and len(pixels) == 27  # b, a a, b, a a, ...: 14 b + 13 runs of a



def test_png_sequence_ctrl_c_while_drawing_keeps_the_frames_before_whole(tmp_path):
    """Ctrl-C reaches the thread drawing the frames (the encoding threads never see it): the
    frames handed on before it are all written whole, in order, and nothing after them."""
    frames = folding_frames(6)

    def drawn():
        for i, frame in enumerate(frames):
            if i == 4:
                raise KeyboardInterrupt  # Ctrl-C while frame 5 is being drawn
            yield frame

    with pytest.raises(ExportInterrupted, match="4 of 6 frames written") as caught:
        write_png_sequence(drawn(), tmp_path, count=6)
    names = [f"frame_000{k}.png" for k in range(1, 5)]
    assert [p.name for p in caught.value.written] == names and sorted(os.listdir(tmp_path)) == names
    for frame, path in zip(frames, caught.value.written):
        assert np.array_equal(np.asarray(Image.open(path).convert("RGB")), frame.to_rgb24())


def test_frames_are_written_in_order_by_several_threads(tmp_path):
    """With more encoding threads than one, every file still holds its own frame."""
    frames = folding_frames(9)
    paths = export.write_png_sequence(iter(frames), tmp_path, count=9)
    assert [p.name for p in paths] == [f"frame_000{k}.png" for k in range(1, 10)]
    for frame, path in zip(frames, paths):
        assert np.array_equal(np.asarray(Image.open(path).convert("RGB")), frame.to_rgb24())
    assert list(export.in_order(lambda x: x * x, range(50), threads=3)) == [x * x for x in range(50)]
