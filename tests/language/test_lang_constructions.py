"""Creases stated by a construction (issue 16): `fold CONSTRUCTION [FOLDOPTS]` and `point NAME
fold CONSTRUCTION [cross SEG]`. For each operation the point that lands lies, in the fold's last
frame, on its line as that line lay before the fold (on the paper that stays) to 1e-9 of the
sheet's size; refusals say why in words."""

import numpy as np
import pytest

from origami_repl import Origami
from origami_repl.errors import CommandError
from origami_repl.language import parse_line, to_text
from origami_repl.language.interpreter import Interpreter

SIZE = 200.0
TOL = 1e-9 * SIZE


def _model(*lines) -> Origami:
    o = Origami()
    for line in lines:
        o.run(line)
    return o


def _off_line(o: Origami, p: str, line: str, step: int | None = None) -> float:
    """Distance of p (end of the last step) from the line through `line`'s two points as they
    lay at the start of that step."""
    x = o.point(p)
    before = o.steps - 1
    a, b = ((o.point(n, before, None) if before >= 1 else _flat(o, n)) for n in line)
    d = (b - a) / np.linalg.norm(b - a)
    rel = x - a
    return float(np.linalg.norm(rel - np.dot(rel, d) * d))


def _flat(o: Origami, n: str) -> np.ndarray:
    p = o.document.points[n]
    return np.array([p.u, p.v, 0.0])


CENTRE = ("point E mid A B", "point F mid D C")
THIRDS = ("point F on BC 1/3", "point G on DA 1/3", "point H on BC 2/3")


def test_o1_through_two_points_folds_like_parallel():
    o = _model("point E on AB 1/4", "point F on DC 3/4", "fold through E F")
    p = _model("point E on AB 1/4", "point F on DC 3/4", "parallel EF")
    for n in "ABCDEF":
        assert np.allclose(o.point(n), p.point(n), atol=TOL)


def test_o2_point_onto_point_lands_it():
    o = _model("fold A onto C")
    assert np.allclose(o.point("A"), o.point("C"), atol=TOL)


def test_o3_edge_onto_diagonal_kite_fold():
    o = _model("fold line AB onto AC")
    assert _off_line(o, "B", "AC") <= TOL
    assert np.allclose(o.point("A"), [0, 0, 0], atol=TOL)


def test_o3_parallel_edges_book_fold():
    o = _model("fold line BC onto AD")
    assert _off_line(o, "B", "AD") <= TOL and _off_line(o, "C", "AD") <= TOL


def test_o4_through_a_point_square_to_a_line():
    o = _model("point E on AB 1/4", "fold through E square to AB")
    assert _off_line(o, "A", "EB") <= TOL  # AB folds onto itself
    assert np.allclose(o.point("E"), [50, 0, 0], atol=TOL)


def test_o5_the_sixty_degree_fold():
    o = _model(*CENTRE, "fold B onto EF through A")
    assert _off_line(o, "B", "EF") <= TOL
    assert np.allclose(o.point("A"), [0, 0, 0], atol=TOL)  # the crease runs through A
    assert np.allclose(o.point("B"), [100, 100 * np.sqrt(3), 0], atol=TOL)


def test_o6_messer_fold_lands_both_points():
    o = _model(*THIRDS, "fold B onto DA and F onto GH")
    assert _off_line(o, "B", "DA") <= TOL
    assert _off_line(o, "F", "GH") <= TOL
    y = o.point("B")[1]
    assert abs((SIZE - y) / y - 2 ** (1 / 3)) <= 1e-9


def test_o6_point_names_where_the_corner_lands_cube_root_of_two():
    o = _model(*THIRDS, "point M fold B onto DA and F onto GH")
    m = o.document.points["M"]
    assert abs(m.u) <= TOL
    assert abs((SIZE - m.v) / m.v - 2 ** (1 / 3)) <= 1e-12


def test_o7_point_onto_a_line_square_to_another():
    o = _model("fold B onto AC square to BD")
    assert _off_line(o, "B", "AC") <= TOL
    assert np.allclose(o.point("B"), [100, 100, 0], atol=TOL)


def test_fold_options_apply_angle_and_unfold():
    o = _model("fold A onto C mountain 90")
    assert o.point("A")[2] < -1  # mountain: away from the viewer
    u = _model("fold line AB onto AC unfold")
    assert np.allclose(u.point("B"), [SIZE, 0, 0], atol=TOL)
    assert u.steps == 1


def test_move_overrides_the_landing_side():
    o = _model(*CENTRE, "fold B onto EF through A move D")
    assert np.allclose(o.point("B"), [SIZE, 0, 0], atol=TOL)  # B stays; D's side moves


def test_point_where_the_crease_crosses_a_line():
    o = _model("point K fold line AB onto AD cross BC")
    k = o.document.points["K"]
    assert np.allclose([k.u, k.v], [SIZE, SIZE], atol=TOL)  # the diagonal AC reaches C
    o.run("point X fold A onto C cross AB")
    x = o.document.points["X"]
    assert np.allclose([x.u, x.v], [SIZE, 0], atol=TOL)  # the diagonal BD meets AB at B


def test_several_creases_are_listed_and_chosen():
    o = _model(*CENTRE)
    with pytest.raises(CommandError, match=r"has 2 creases \(1: .*; 2: .*\), 2 crossing the paper.*'choose N'.*'near P'"):
        o.run("fold line AC onto BD")  # the diagonals: both bisectors (the midlines) cross the paper
    o.run("fold line AC onto BD choose 1")  # the bisector inside the angle from A's way to B's: x = 100
    assert np.allclose(o.point("A"), [SIZE, 0, 0], atol=TOL)
    near = _model(*CENTRE, "fold line AC onto BD near E")
    assert np.allclose(near.point("A"), o.point("A"), atol=TOL)
    two = _model(*CENTRE, "fold line AC onto BD choose 2")  # the horizontal midline: A onto D
    assert np.allclose(two.point("A"), [0, SIZE, 0], atol=TOL)


def test_default_point_is_the_one_crossing_its_line_on_the_paper():
    o = _model(*CENTRE, "point X fold line AB onto AD cross EF")
    x = o.document.points["X"]
    assert np.allclose([x.u, x.v], [100, 100], atol=TOL)


def test_choose_out_of_range_says_how_many():
    o = _model(*CENTRE)
    with pytest.raises(CommandError, match=r"has 2 creases; choose 3 is out of range \(choose 1 to 2\)"):
        o.run("fold line AB onto AD choose 3")
    with pytest.raises(CommandError, match=r"has 1 crease; choose 2 is out of range"):
        o.run("fold A onto C choose 2")


def test_default_is_the_one_crease_that_crosses_the_paper():
    o = _model("fold line AB onto AD")  # the outside bisector misses the paper
    assert np.allclose(o.point("B"), [0, SIZE, 0], atol=TOL)


def test_no_solution_is_refused_in_words():
    o = _model(*CENTRE)
    with pytest.raises(CommandError, match="has no crease: E cannot reach line CD"):
        o.run("fold E onto CD through A")
    with pytest.raises(CommandError, match="has no crease"):
        o.run("fold B onto AB square to AB")


def test_a_crease_missing_the_line_or_the_paper_is_refused():
    o = _model()
    with pytest.raises(CommandError, match="runs parallel to DA"):
        o.run("point X fold line BC onto AD cross DA")
    with pytest.raises(CommandError, match="crosses line DC off the paper"):
        o.run("point X fold line AB onto AD choose 2 cross DC")
    with pytest.raises(CommandError, match="lands no point"):
        o.run("point Y fold through A C")


def test_a_construction_across_folded_paper_is_refused():
    o = _model(*CENTRE, "diag A B")  # fold the left half over: A now lies on B
    with pytest.raises(CommandError, match="worked on the flat sheet, and the paper is folded between"):
        o.run("fold D onto BC through F")


def test_it_prints_back_and_undoes():
    line = "fold B onto DA and F onto GH choose 1 valley 90 unfold"
    assert to_text(parse_line(line)) == line
    o = _model(*THIRDS, line)
    assert o.steps == 1
    o.run("undo")
    assert o.steps == 0


def test_a_construction_beside_a_fold_still_works():
    """Paper folded elsewhere (a corner turned over) leaves the points named lying as on the
    flat sheet: the construction holds; one naming the moved corner is refused."""
    o = _model("point P on BC 3/4", "point Q on DC 3/4", "parallel PQ")  # corner C turned over
    o.run("point M fold line AB onto AD cross BD")
    m = o.document.points["M"]
    assert np.allclose([m.u, m.v], [100, 100], atol=TOL)
    o.run("fold B onto AD square to AB")  # the book fold, across the turned corner's layers too
    assert _off_line(o, "B", "AD") <= TOL
    with pytest.raises(CommandError, match="folded between"):
        _model("point P on BC 3/4", "point Q on DC 3/4", "parallel PQ").run("fold A onto C")


def test_o6_three_creases_in_order_along_the_line():
    # p1 = (0, 60) onto AB and p2 = (70, 0) onto DA: three creases, numbered by where the
    # first point lands along AB from A.
    o = _model("point P on AD 3/10", "point Q on AB 7/20")
    with pytest.raises(CommandError, match=r"has 3 creases") as info:
        o.run("point X fold P onto AB and Q onto AD")
    import re

    ts = [float(t) for t in re.findall(r"P lands (\S+) of the way from A to B", str(info.value))]
    assert len(ts) == 3 and ts == sorted(ts) and len(set(np.round(ts, 6))) == 3
    o.run("point X fold P onto AB and Q onto AD choose 3")
    x = o.document.points["X"]
    assert abs(x.v) <= TOL and abs(x.u / SIZE - ts[2]) <= 1e-3



def test_a_refusal_never_names_an_internal_point():
    """The crease's ends carry no name of the person's; a refusal speaks of them in words."""
    from origami_repl.errors import OrigamiError

    it = Interpreter()
    it.run_line("new hexagon")
    it.run_line("fold A onto D")
    with pytest.raises(OrigamiError) as refused:
        it.run_line("fold line AB onto AF")
    assert "<" not in str(refused.value) and "the crease's" in str(refused.value)
