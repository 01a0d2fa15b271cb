"""Hypothesis strategies for commands, built by walking the registry's grammar.

Walking the table (rather than listing commands by hand) means a command added later is covered
by the round-trip and completion properties the day it is added; an element type this walker
does not know fails loudly instead of being skipped.
"""

from decimal import Decimal
from fractions import Fraction

from hypothesis import strategies as st

from origami_repl.language import COMMANDS, Construction, CreaseClause, DriveClause, FoldOptions, TypedNumber
from origami_repl.language.compound_syntax import CollapseBody, CompoundBody
from origami_repl.language.construction_syntax import ConstructionBody
from origami_repl.language.grammar import (
    Bare,
    Branch,
    Choice,
    Colour,
    Corners,
    Flag,
    Integer,
    Keyed,
    Keyword,
    Number,
    Optional,
    Options,
    Pair,
    Path,
    Point,
    Seq,
    SheetShape,
    StepFrame,
    Topic,
    Word,
)
from origami_repl.language.numeric import in_range
from origami_repl.paper.shapes import PAPERS, POLYGONS, aspect_error, corner_count

point_names = st.from_regex(r"[A-Za-z][0-9]{0,3}", fullmatch=True)

# Paths: anything a person could type in quotes; no quote character, no line breaks.
path_text = st.text(
    alphabet=st.characters(blacklist_categories=("Cc", "Cs"), blacklist_characters='"'),
    min_size=1,
    max_size=30,
)
colour_text = st.one_of(
    st.sampled_from(["712", "000", "777", "white", "navy", "grey"]),
    st.from_regex(r"[A-Za-z0-9_-]{1,12}", fullmatch=True),
)


def _number_text(value: Fraction) -> st.SearchStrategy:
    """Ways to type `value` exactly: as a plain Fraction (canonical text) or typed spellings."""
    options = [st.just(value), st.just(TypedNumber(f"{value.numerator}/{value.denominator}"))]
    if value.denominator == 1:
        options += [st.just(TypedNumber(str(value.numerator))), st.just(TypedNumber(f"{value.numerator}.0"))]
    d = value.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    if d == 1:  # a finite decimal: also type it as one, and in exponent form
        dec = Decimal(value.numerator) / Decimal(value.denominator)
        options += [st.just(TypedNumber(format(dec, "f"))), st.just(TypedNumber(format(dec, "e")))]
    return st.one_of(options).filter(lambda n: len(str(n)) <= 40)


def _numbers(el: Number) -> st.SearchStrategy:
    lo = Fraction(-10**6) if el.lo is None else Fraction(el.lo)
    hi = Fraction(10**6) if el.hi is None else Fraction(el.hi)
    if isinstance(el, Integer):
        return st.integers(int(lo), int(hi)).filter(lambda v: in_range(v, el.lo, el.hi, el.lo_open, el.hi_open))
    values = st.one_of(
        st.fractions(min_value=lo, max_value=hi, max_denominator=1000),
        st.sampled_from([lo, hi, (lo + hi) / 2]),
    ).filter(lambda v: in_range(v, el.lo, el.hi, el.lo_open, el.hi_open))
    return values.flatmap(_number_text)


def _none_for(fields):
    return {f: None for f in fields}


def values_for(el) -> st.SearchStrategy:
    """A strategy of {field: value} dicts for one element (and '__class__' for a Branch)."""
    if isinstance(el, Seq):
        merged = st.tuples(*(values_for(e) for e in el.elements)).map(lambda ds: {k: v for d in ds for k, v in d.items()})
        return merged.flatmap(_fit_corners) if any(isinstance(e, SheetShape) for e in el.elements) else merged
    if isinstance(el, SheetShape):
        return _sheet_shapes(el)
    if isinstance(el, Pair):  # Segment too
        return st.tuples(point_names, point_names).map(lambda p: {el.field: p})
    if isinstance(el, Point):
        return point_names.map(lambda n: {el.field: n})
    if isinstance(el, Number):  # Integer too
        return _numbers(el).map(lambda v: {el.field: v})
    if isinstance(el, Keyword):
        return st.sampled_from(list(el.values.values())).map(lambda v: {el.field: v})
    if isinstance(el, Word):
        return st.just({})
    if isinstance(el, Colour):
        return colour_text.map(lambda v: {el.field: v})
    if isinstance(el, Path):
        return path_text.map(lambda v: {el.field: v})
    if isinstance(el, StepFrame):
        return st.tuples(st.integers(1, 500), st.none() | st.integers(1, 10000)).map(
            lambda sf: {el.step_field: sf[0], el.frame_field: sf[1]}
        )
    if isinstance(el, Topic):
        return st.sampled_from(list(COMMANDS)).map(lambda v: {el.field: v})
    if isinstance(el, Optional):
        return st.one_of(st.just(_none_for(el.fields())), values_for(el.element))
    if isinstance(el, Options):
        parts = st.tuples(*(_option_values(o) for o in el.options)).map(
            lambda ds: {k: v for d in ds for k, v in d.items()}
        )
        if el.into is not None:
            return parts.map(lambda d: {el.field: el.into(**d)})
        return parts
    if isinstance(el, Corners):
        return st.lists(point_names, min_size=4, max_size=4, unique=True).map(lambda c: {el.field: tuple(c)})
    if isinstance(el, CompoundBody):
        return _compound_values()
    if isinstance(el, ConstructionBody):
        return _construction_values().map(lambda c: {el.field: c})
    if isinstance(el, CollapseBody):
        clause = st.builds(CreaseClause, st.tuples(point_names, point_names), st.sampled_from([None, "valley", "mountain"]))
        return st.tuples(st.lists(clause, max_size=4).map(tuple), st.none() | point_names).map(
            lambda t: {"creases": t[0], "fix": t[1]}
        )
    if isinstance(el, Branch):
        return st.one_of(
            [values_for(form.seq).map(lambda d, c=form.cls: {**d, "__class__": c}) for form in el.forms.values()]
        )
    raise TypeError(f"no strategy for grammar element {type(el).__name__}")


def _construction_values() -> st.SearchStrategy:
    seg = st.tuples(point_names, point_names)
    shapes = {
        "O1": dict(p1=point_names, p2=point_names),
        "O2": dict(p1=point_names, p2=point_names),
        "O3": dict(l1=seg, l2=seg),
        "O4": dict(p1=point_names, l1=seg),
        "O5": dict(p1=point_names, l1=seg, p2=point_names),
        "O6": dict(p1=point_names, l1=seg, p2=point_names, l2=seg),
        "O7": dict(p1=point_names, l1=seg, l2=seg),
    }
    picks = st.one_of(st.just({}), st.integers(1, 9).map(lambda n: {"choose": n}),
                      point_names.map(lambda n: {"near": n}))
    return st.one_of([
        st.tuples(st.fixed_dictionaries(fields), picks).map(lambda t, op=op: Construction(op, **t[0], **t[1]))
        for op, fields in shapes.items()
    ])


def _fit_corners(d: dict) -> st.SearchStrategy:
    """`new`'s corner names, as many as its shape has corners."""
    n = corner_count(d.get("shape"))
    if d.get("corners") is None or len(d["corners"]) == n:
        return st.just(d)
    return st.lists(point_names, min_size=n, max_size=n, unique=True).map(lambda c: {**d, "corners": tuple(c)})


def _sheet_shapes(el) -> st.SearchStrategy:
    """`new`'s shapes: the square, W H, a named paper or ratio, a polygon, with or without a size."""
    size = st.none() | _numbers(el.size)
    named = st.sampled_from([*PAPERS, *POLYGONS, "1:2", "1:3", "2:3", "1.5:1"])
    return st.one_of(
        size.map(lambda v: {"shape": None, "size": v, "height": None}),
        st.tuples(_numbers(el.width), _numbers(el.height))
        .filter(lambda wh: aspect_error(float(wh[0]), float(wh[1])) is None)
        .map(lambda wh: {"shape": "rectangle", "size": wh[0], "height": wh[1]}),
        st.tuples(named, size).map(lambda t: {"shape": t[0], "size": t[1], "height": None}),
    )


def _compound_values() -> st.SearchStrategy:
    angles = st.none() | st.fractions(min_value=Fraction(1, 100), max_value=180, max_denominator=100)
    clause = st.builds(
        lambda pts, kind, pair, sense, angle: DriveClause(
            tuple(pts), kind, pair, FoldOptions(sense=sense, angle=angle)
        ),
        st.lists(point_names, min_size=1, max_size=3),
        st.sampled_from(["diag", "parallel"]),
        st.tuples(point_names, point_names),
        st.sampled_from([None, "valley", "mountain"]),
        angles,
    )

    def solved(names):
        onto = st.just(()) | st.lists(point_names, min_size=len(names), max_size=len(names)).map(tuple)
        return onto.map(lambda o: (tuple(names), o if names else ()))

    return st.tuples(
        st.lists(clause, min_size=1, max_size=3).map(tuple),
        st.lists(point_names, max_size=3).flatmap(solved),
    ).map(lambda t: {"drives": t[0], "solve": t[1][0], "onto": t[1][1]})


def _option_values(opt) -> st.SearchStrategy:
    if isinstance(opt, Choice):
        def with_then(word):
            base = {opt.field: word}
            follow = {f: None for e in opt.then.values() for f in e.fields()}
            if word in opt.then:
                return values_for(opt.then[word]).map(lambda d: {**base, **follow, **d})
            return st.just({**base, **follow})
        return st.sampled_from([None, *opt.choices]).flatmap(with_then)
    if isinstance(opt, Flag):
        return st.booleans().map(lambda b: {opt.field: b})
    if isinstance(opt, (Keyed, Bare)):
        return st.one_of(st.just(_none_for(opt.fields())), values_for(opt.element))
    raise TypeError(f"no strategy for option {type(opt).__name__}")


def _build(spec, values):
    values = dict(values)
    cls = values.pop("__class__", spec.cls)
    return cls(**values)


def commands_of(spec) -> st.SearchStrategy:
    return values_for(spec.grammar).map(lambda v: _build(spec, v))


commands = st.one_of([commands_of(spec) for spec in COMMANDS.values()])
