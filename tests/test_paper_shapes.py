"""Paper of any convex shape (issue 16): `new`'s rectangles, named papers and ratios and regular
polygons, their corners, and every basic fold, the check, the crease view and the FOLD export
on them."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.display.crease_pattern import render_crease_pattern, sheet_crease_edges
from origami_repl.errors import OrigamiError
from origami_repl.paper.shapes import paper_of
from origami_repl.shell.repl import describe

ROOT = Path(__file__).resolve().parents[1]
R3 = math.sqrt(3.0)
TIGHT = 1e-9


def corners(o: Origami) -> dict[str, tuple[float, float]]:
    return {n: (p.u, p.v) for n, p in o.document.points.items()}


def near(a, b, tol=1e-9):
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), atol=tol)


# ---- the sheets `new` makes --------------------------------------------------------------
@pytest.mark.parametrize("line, size, expected", [
    ("new", 200, {"A": (0, 0), "B": (200, 0), "C": (200, 200), "D": (0, 200)}),
    ("new 200", 200, {"A": (0, 0), "B": (200, 0), "C": (200, 200), "D": (0, 200)}),
    ("new square 100", 100, {"A": (0, 0), "B": (100, 0), "C": (100, 100), "D": (0, 100)}),
    ("new 297 210", 297, {"A": (0, 43.5), "B": (297, 43.5), "C": (297, 253.5), "D": (0, 253.5)}),
    ("new rectangle 100 300", 300, {"A": (100, 0), "B": (200, 0), "C": (200, 300), "D": (100, 300)}),
    ("new 1:2", 200, {"A": (50, 0), "B": (150, 0), "C": (150, 200), "D": (50, 200)}),
    ("new 1:3 300", 300, {"A": (100, 0), "B": (200, 0), "C": (200, 300), "D": (100, 300)}),
    ("new A4 297", 297, {"A": (148.5 - 148.5 / 2**0.5, 0), "B": (148.5 + 148.5 / 2**0.5, 0),
                         "C": (148.5 + 148.5 / 2**0.5, 297), "D": (148.5 - 148.5 / 2**0.5, 297)}),
    ("new hexagon", 200, {"A": (50, 100 - 50 * R3), "B": (150, 100 - 50 * R3), "C": (200, 100),
                          "D": (150, 100 + 50 * R3), "E": (50, 100 + 50 * R3), "F": (0, 100)}),
    ("new triangle 100 corners P Q R", 100, {"P": (0, 50 - 25 * R3), "Q": (100, 50 - 25 * R3), "R": (50, 50 + 25 * R3)}),
])
def test_new_makes_the_sheet(line, size, expected):
    o = Origami().run(line)
    assert o.document.sheet.size == pytest.approx(size)
    got = corners(o)
    assert list(got) == list(expected)  # counter-clockwise from the lower left
    for name, uv in expected.items():
        assert near(got[name], uv, 1e-6), (name, got[name], uv)
    assert o.document.sheet.faces == (tuple(range(len(expected))),)


def test_a4_letter_and_dollar_have_their_ratios():
    for shape, ratio in (("A4", math.sqrt(2)), ("letter", 11 / 8.5), ("dollar", 66.3 / 156)):
        p = paper_of(shape)
        w, h = np.ptp(p.corners, axis=0)
        assert h / w == pytest.approx(ratio)
        assert max(w, h) == pytest.approx(200)  # the longer side is SIZE, default 200


@pytest.mark.parametrize("shape, n", [("triangle", 3), ("square", 4), ("pentagon", 5), ("hexagon", 6), ("octagon", 8)])
def test_regular_polygons_are_regular_convex_and_fit_their_frame(shape, n):
    p = paper_of(shape, 120)
    c = p.corners
    sides = np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1)
    assert len(c) == n and np.allclose(sides, sides[0])
    assert c[0, 1] == pytest.approx(c[1, 1]) and c[1, 0] > c[0, 0]  # the bottom side flat, A lower left
    e1, e2 = np.roll(c, -1, axis=0) - c, np.roll(c, -2, axis=0) - np.roll(c, -1, axis=0)
    assert np.all(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] > 0)  # convex, counter-clockwise
    lo, hi = c.min(axis=0), c.max(axis=0)
    assert max(hi - lo) == pytest.approx(120) and np.allclose((lo + hi) / 2, 60)  # centred in the frame


def test_describe_says_what_the_sheet_is():
    assert describe(Origami().document).startswith("sheet: 200 x 200 square, points A B C D;")
    assert describe(Origami().run("new A4").document).startswith("sheet: 141.4 x 200 rectangle (A4), points A B C D;")
    assert "regular hexagon 200 across, side 100, points A B C D E F" in describe(Origami().run("new hexagon").document)


def test_corner_names_must_match_the_corner_count():
    with pytest.raises(OrigamiError, match="new needs 6 corner names"):
        Origami().run("new hexagon corners A B C D")
    with pytest.raises(OrigamiError, match="a triangle has 3 corners"):
        Origami().run("new triangle corners A B C D")
    o = Origami().run("new octagon corners P Q R S T U V W")
    assert sorted(o.document.points) == list("PQRSTUVW")


# ---- every basic fold keeps distances and lands points where they should -----------------
def isometric(o: Origami) -> None:
    report = o.check()
    assert report["max_edge_rel_err"] < TIGHT, report


def test_rectangle_folds():
    o = Origami().run("new 297 210", "point E mid A B", "point F mid D C", "diag A C")
    assert near(o.point("A"), o.point("C"))  # the diagonal fold lays A on C
    o.run("unfold 1")
    assert near(o.point("A"), [0, 43.5, 0]) and near(o.point("C"), [297, 253.5, 0])
    o.run("parallel EF")  # in half: B onto A, flat
    assert near(o.point("B"), o.point("A")[:2].tolist() + [o.point("B")[2]]) and abs(o.point("B")[2]) < 1
    o.run("flip", "unfold 3", "parallel E F mountain unfold")
    o.run("point P on A D 1/3", "point Q on B C 1/3", "parallel P Q 90 move D unfold", "flip")
    # Open and flat again, front up after the two turn-overs: C right of D by the sheet's width.
    assert np.allclose(o.positions()[2], 0, atol=1e-9)
    assert near(o.point("C") - o.point("D"), [297, 0, 0])
    isometric(o)
    o = Origami().run("new 297 210", "point E mid A B", "point F mid D C", "parallel E F 90 move B")
    assert near(o.point("B"), [148.5, 43.5, 148.5]) or near(o.point("B"), [148.5, 43.5, -148.5])
    o.run("unfold 1")
    assert near(o.point("B"), [297, 43.5, 0])
    isometric(o)


def test_hexagon_folds():
    o = Origami().run("new hexagon", "diag A D")
    assert near(o.point("A"), o.point("D"))  # across the middle: A onto the opposite corner
    o.run("unfold 1", "parallel A D")  # along the long diagonal: B and F meet, C and E
    assert near(o.point("B")[:2], o.point("F")[:2]) and near(o.point("C")[:2], o.point("E")[:2])
    o.run("flip", "unfold 3", "diag B F unfold", "point G mid A B", "point J mid D E",
          "parallel G J mountain 120 move A")
    isometric(o)
    # Folded on its mid-line, the hexagon's lower half lies over the upper one.
    o = Origami().run("new hexagon", "point G mid A B", "point J mid D E", "point K mid C F",
                      "parallel C F move A")
    assert near(o.point("A")[:2], o.point("E")[:2]) and near(o.point("B")[:2], o.point("D")[:2])
    isometric(o)


def test_triangle_folds():
    o = Origami().run("new triangle", "point M mid A B", "parallel C M move A", "diag B C unfold")
    assert near(o.point("A")[:2], o.point("B")[:2])
    isometric(o)


@pytest.mark.parametrize("session", ["dart_a4", "hexagon_star"])
def test_shipped_sessions_keep_distances(session):
    isometric(Origami.from_session(ROOT / "sessions" / f"{session}.ori"))


# ---- the crease view and the FOLD export of a hexagon model ------------------------------
def test_hexagon_crease_pattern_draws_the_hexagon():
    o = Origami.from_session(ROOT / "sessions" / "hexagon_star.ori")
    sheet = o.document.sheet
    edges = sheet_crease_edges(sheet)
    kinds = [k for _, _, k in edges]
    assert kinds.count("M") > 0 and kinds.count("V") > 0
    levels = render_crease_pattern(sheet.paper, sheet.size, edges).levels()
    scale = (256 - 16) / sheet.size

    def pixel(u, v):
        return tuple(levels[int(v * scale + 8), int(u * scale + 8)])

    assert pixel(3, 16) == (1, 1, 2)  # outside the hexagon, past its lower left side: background
    assert pixel(197, 184) == (1, 1, 2)
    assert pixel(90, 40) == (7, 7, 7)  # inside: paper
    assert pixel(100, 4) == (1, 1, 2)  # below the bottom side


def test_hexagon_fold_export_boundary_is_the_hexagon(tmp_path):
    o = Origami.from_session(ROOT / "sessions" / "hexagon_star.ori")
    o.export(tmp_path / "star.fold")
    fold = json.loads((tmp_path / "star.fold").read_text())
    xy = np.array(fold["vertices_coords"], dtype=float)[:, :2]
    hexagon = np.array([(p.u, p.v) for p in list(o.document.points.values())[:6]])
    sides = list(zip(hexagon, np.roll(hexagon, -1, axis=0)))

    def side_of(p, q):
        for k, (a, b) in enumerate(sides):
            d = b - a
            cross = lambda r: d[0] * (r - a)[1] - d[1] * (r - a)[0]
            if abs(cross(p)) < 1e-6 * 200 and abs(cross(q)) < 1e-6 * 200:
                return k
        return None

    boundary = [e for e, k in zip(fold["edges_vertices"], fold["edges_assignment"]) if k == "B"]
    covered = np.zeros(6)
    for i, j in boundary:
        k = side_of(xy[i], xy[j])
        assert k is not None, (xy[i], xy[j])
        covered[k] += np.linalg.norm(xy[i] - xy[j])
    assert np.allclose(covered, 100)  # the six sides, each whole, side 100
    inner = [k for k in fold["edges_assignment"] if k != "B"]
    assert inner.count("M") > 0 and inner.count("V") > 0
    # Every interior edge lies inside the hexagon, away from its sides.
    for (i, j), k in zip(fold["edges_vertices"], fold["edges_assignment"]):
        if k != "B":
            assert side_of(xy[i], xy[j]) is None
