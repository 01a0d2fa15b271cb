"""The bird base the books' way (issue 8, sessions/bird_base_precreased.ori): on each side, kite-fold
the flap's lower edges to the centre line and unfold, fold the top down and unfold, petal-fold.
It must end, and move, exactly as sessions/bird_base.ori, which petal-folds without the
pre-creases: the same places of the named points, the same layers everywhere, no ties, and the
paper unstretched and moving continuously in every frame.

The back petal used to be refused once the front flap had been pre-creased: folded flat, several
vertices lie at one place (P under R, the corners A, C, D together), and the petal's keys took
the crease end and the corner as the nearest vertex to that place, which after the pre-creases
was the other flap's one."""

from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.paper.layers import ties
from stacks import assert_unstretched_and_continuous, stack_at

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"
NAMES = "ABCDEFGHOPQRS"
FRONT_CREASES = ("parallel B P flap E unfold", "parallel B Q flap F unfold", "parallel P Q flap O unfold")
BACK_CREASES = ("parallel D R flap H unfold", "parallel D S flap G unfold", "parallel R S flap O unfold")


def _commands(name: str) -> list[str]:
    lines = (SESSIONS / name).read_text().splitlines()
    return [l.split("#")[0].strip() for l in lines if l.split("#")[0].strip()]


def _plain_with(front: bool, back: bool) -> list[str]:
    """bird_base.ori's commands with the kite and top creases made before either petal fold."""
    out = []
    for line in _commands("bird_base.ori"):
        if line.startswith("petal B") and front:
            out.extend(FRONT_CREASES)
        if line.startswith("petal D") and back:
            out.extend(BACK_CREASES)
        out.append(line)
    return out


@pytest.fixture(scope="module")
def plain():
    return Origami.from_session(SESSIONS / "bird_base.ori")


@pytest.fixture(scope="module")
def book():
    return Origami.from_session(SESSIONS / "bird_base_precreased.ori")


def _assert_same_flat_state(folded: Origami, plain: Origami) -> None:
    for n in NAMES:
        assert np.allclose(folded.point(n), plain.point(n), atol=1e-9), n
    assert ties(folded.document.sheet) == []
    # The layers: at 400 points spread over the base (none on a crease, almost surely), the same
    # paper points lie there, in the same order from the top.
    pos = plain.positions()
    lo, hi = pos[:2].min(axis=1), pos[:2].max(axis=1)
    layers = 0
    for x in lo + np.random.default_rng(8).random((400, 2)) * (hi - lo):
        mine, theirs = stack_at(folded.document.sheet, x), stack_at(plain.document.sheet, x)
        assert len(mine) == len(theirs), x
        assert all(np.allclose(a, b, atol=1e-6) for a, b in zip(mine, theirs)), x
        layers += len(theirs)
    assert layers > 400  # most points lie under several layers: the order was compared


def test_the_session_is_the_plain_bird_base_with_the_books_creases():
    assert _commands("bird_base_precreased.ori") == _plain_with(front=True, back=True)


def test_the_books_way_ends_as_the_plain_way(book, plain):
    # The pre-creases are in the paper (the top fold creased the closed top through all four
    # layers, so the paper has more creases than the plain way's) ...
    assert len(book.document.sheet.creases) > len(plain.document.sheet.creases)
    # ... and the base is the same.
    _assert_same_flat_state(book, plain)


@pytest.mark.parametrize("front, back", [(True, False), (False, True)], ids=["front-creased", "back-creased"])
def test_either_flap_pre_creased_alone_ends_as_the_plain_way(plain, front, back):
    # The front flap's creases alone made the back petal fold fail ("the paper cannot take the
    # fold angles asked for"): its keys turned the wrong flap's crease end.
    folded = Origami().run(*_plain_with(front, back)[1:])
    _assert_same_flat_state(folded, plain)
    assert folded.check()["max_edge_rel_err"] <= 1e-9


def test_every_frame_is_unstretched_and_continuous(book):
    assert book.check()["max_edge_rel_err"] <= 1e-9
    steps = book.document.steps
    assert [s.kind for s in steps].count("petal") == 2
    for s in steps:
        assert_unstretched_and_continuous(s)  # no jumps: the largest move halves as frames double


def _vertex(sheet, o, name):
    """The vertex at the named point, or None where the mesh has none there yet."""
    d = np.linalg.norm(sheet.paper - o.document.points[name].uv[None], axis=1)
    return int(np.argmin(d)) if d.min() <= 1e-9 else None


def test_each_petal_moves_as_without_the_pre_creases(book, plain):
    # Frame for frame, every named point of each petal fold moves as in the plain session: the
    # pre-creases lie flat and change nothing of the rigid motion.
    mine = [s for s in book.document.steps if s.kind == "petal"]
    theirs = [s for s in plain.document.steps if s.kind == "petal"]
    for a, b, moving in zip(mine, theirs, ("BEF", "DGH")):
        fa, fb = np.asarray(a.all_frames(frames=25)), np.asarray(b.all_frames(frames=25))
        compared = ""
        for n in NAMES:
            va, vb = _vertex(a.end, book, n), _vertex(b.end, plain, n)
            if va is None or vb is None:
                continue  # R and S are no corners yet at the first petal fold of the plain way
            assert np.allclose(fa[:, :, va], fb[:, :, vb], atol=1e-7), (a.text, n)
            compared += n
        assert set(moving) <= set(compared) and len(compared) >= 11, compared
        assert all(np.ptp(fa[:, :, _vertex(a.end, book, n)], axis=0).max() > 50 for n in moving)


# The bird base's crease pattern as books draw it (seen from the paper's front, the preliminary
# base's diagonal AC a valley): the diagonal AC valley; the midlines from O to the kite points
# P Q R S mountain; the kite creases from every corner to them mountain (the petal corners' ones
# reversed from the kite folds' valleys by the petal fold); the petal folds PQ and RS valley;
# the midlines' outer parts EP FQ GS HR and the diagonal BD lie flat. Maekawa: at O four
# mountains and two valleys, at P three and one.
K = 100.0 * (np.sqrt(2.0) - 1.0)
PAPER = {"A": (0, 0), "B": (200, 0), "C": (200, 200), "D": (0, 200), "E": (100, 0), "F": (200, 100),
         "G": (100, 200), "H": (0, 100), "O": (100, 100), "P": (100, K), "Q": (200 - K, 100),
         "R": (K, 100), "S": (100, 200 - K),
         # where the top crease, through the closed top's four layers, crosses the diagonal AC
         "X": (100 / np.sqrt(2.0),) * 2, "Y": (200 - 100 / np.sqrt(2.0),) * 2}
FOLDED = {"V": ("AO", "OC", "PQ", "RS"),
          "M": ("OP", "OQ", "OR", "OS", "BP", "BQ", "DR", "DS", "AP", "AR", "CQ", "CS")}
FLAT = ("EP", "FQ", "GS", "HR")
BOOK_FLAT = ("PX", "XR", "QY", "YS")  # the top creases' parts the petal folds leave flat


def _segment_of(sheet, e, segments):
    """The named segment (of `segments`) the edge e lies on, in paper coordinates, or None."""
    for seg in segments:
        a, b = (np.array(PAPER[n], dtype=float) for n in seg)
        d = (b - a) / np.linalg.norm(b - a)
        ok = True
        for v in e:
            r = sheet.paper[v] - a
            t = r @ d
            ok &= abs(r[0] * d[1] - r[1] * d[0]) <= 1e-6 and -1e-6 <= t <= np.linalg.norm(b - a) + 1e-6
        if ok:
            return seg
    return None


@pytest.mark.parametrize("session", ["plain", "book"])
def test_the_crease_kinds_of_the_bird_base_are_the_books(session, request):
    from origami_repl.display.crease_pattern import sheet_crease_edges
    from origami_repl.fold_export import fold_document

    o = request.getfixturevalue(session)
    sheet = o.document.sheet
    flat = FLAT + (BOOK_FLAT if session == "book" else ())
    drawn = {(i, j): k for i, j, k in sheet_crease_edges(sheet)}  # what `creases` draws
    fold = fold_document(o.document)  # the FOLD export's crease pattern (its key frame)
    exported = {tuple(sorted(e)): (k, a) for e, k, a in zip(fold["edges_vertices"], fold["edges_assignment"], fold["edges_foldAngle"])}
    seen = set()
    for e, fs in sheet.edge_faces.items():
        if len(fs) != 2:
            continue
        kind = next((k for k, segs in FOLDED.items() if _segment_of(sheet, e, segs)), None)
        if kind is not None:
            seen.add(_segment_of(sheet, e, FOLDED[kind]))
            assert sheet.edge_kind(e) == kind, e
            assert drawn[e] == kind, e
            assert exported[e] == (kind, 180.0 if kind == "V" else -180.0), e
        elif _segment_of(sheet, e, flat):
            seen.add(_segment_of(sheet, e, flat))
            # Unfolded, but remembered: drawn as the crease the paper holds, exported at 0 degrees.
            assert sheet.edge_kind(e) == "F" and e in drawn and exported[e][1] == 0.0, e
        else:
            raise AssertionError(f"an edge off the bird base's crease pattern: {sheet.paper[list(e)].tolist()}")
    assert seen == set(FOLDED["V"] + FOLDED["M"] + flat)  # every crease of the pattern is there
