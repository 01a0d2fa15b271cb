"""The syntax of the multi-part folds: the paper's compound fold and the collapse.

The compound fold: points that follow basic folds, points solved.

    compound B by diag B F solve G onto A
    compound B by diag B F and G by diag G A          (the paper's naive Fig. 7)

Each clause `POINTS by diag PAIR|parallel SEG [valley|mountain] [ANGLE]` makes the listed
points turn as that basic fold turns its moving side; clauses are joined by `and`. `solve
POINTS` lists the points found from their distances to their neighbours, and `onto POINTS`
(one per solved point) says where each ends.
"""

from __future__ import annotations

from .commands import CreaseClause, DriveClause, FoldOptions
from .cursor import Element, Expectation, error_at
from .messages import or_list, quote
from .numeric import looks_numeric, read_number, in_range
from .tokens import split_names

_KINDS = ("diag", "parallel")
_SENSES = ("valley", "mountain")
WORDS = ("by", "and", "solve", "onto", *_KINDS, *_SENSES)
COLLAPSE_WORDS = ("fix", *_SENSES)


def _points(cur, needs: str, stop: tuple[str, ...]) -> tuple[str, ...]:
    """One or more point names (a token like `AB` counts as two) up to a word in `stop`."""
    names: list[str] = []
    while True:
        if cur.at_end() and names:
            cur.offer(Expectation("keyword", stop, also=("point",)))
            return tuple(names)
        tok = cur.require(Expectation("point", stop if names else (), hint="P"), needs)
        if tok.text in stop and names:
            return tuple(names)
        if tok.text in cur.reserved:
            raise error_at(tok, f"expected {needs}, got the keyword {quote(tok.text)}")
        got = split_names(tok.text)
        if not got:
            raise error_at(tok, f"expected {needs}, got {quote(tok.text)}")
        cur.take("pair" if len(got) > 1 else "point")
        names.extend(got)


def _exactly(cur, count: int, needs: str) -> tuple[str, ...]:
    """Exactly `count` point names (a token like `AB` counts as two)."""
    names: list[str] = []
    while len(names) < count:
        tok = cur.require(Expectation("point", hint="P"), needs)
        got = split_names(tok.text) if tok.text not in cur.reserved else None
        if not got or len(names) + len(got) > count:
            raise error_at(tok, f"expected {needs} ({count}), got {quote(tok.text)}")
        cur.take("pair" if len(got) > 1 else "point")
        names.extend(got)
    return tuple(names)


def _word(cur, choices: tuple[str, ...], needs: str) -> str:
    tok = cur.require(Expectation("keyword", choices), needs)
    if tok.text not in choices:
        raise error_at(tok, f"expected {or_list(choices)}, got {quote(tok.text)}")
    cur.take("keyword")
    return tok.text


class CompoundBody(Element):
    """Everything after `compound`."""

    metavar = "POINTS by diag|parallel PQ [valley|mountain] [ANGLE] [and ...] [solve POINTS [onto POINTS]]"
    doc = "which points follow which basic fold, and which are solved"

    def fields(self):
        return ("drives", "solve", "onto")

    def words(self):
        return set(WORDS)

    def expectation(self):
        return Expectation("point", hint="POINTS")

    def parse(self, cur):
        drives = []
        while True:
            pts = _points(cur, "the points that follow a fold", ("by",))
            _word(cur, ("by",), "'by' and a fold, e.g. 'B by diag B F'")
            kind = _word(cur, _KINDS, "'diag' or 'parallel'")
            pair = read_segment(cur, f"two points after '{kind}'")
            sense, angle = None, None
            while not cur.at_end():
                nxt = cur.peek()
                if nxt.text in _SENSES and sense is None:
                    sense = nxt.text
                    cur.take("keyword")
                elif looks_numeric(nxt.text) and angle is None:
                    angle = read_number(nxt, "the fold angle")
                    if not in_range(angle, 0, 180, lo_open=True):
                        raise error_at(nxt, f"the fold angle must be greater than 0 and at most 180 degrees, got {nxt.text}")
                    cur.take("number")
                else:
                    break
            if cur.at_end():
                cur.offer(Expectation("keyword", ("and", "solve", *_SENSES), also=("number",)))
            drives.append(DriveClause(pts, kind, pair, FoldOptions(sense=sense, angle=angle)))
            if cur.at_end() or cur.peek().text != "and":
                break
            cur.take("keyword")
        cur.values["drives"] = tuple(drives)
        solve, onto = (), ()
        if not cur.at_end() and cur.peek().text == "solve":
            cur.take("keyword")
            solve = _points(cur, "the points to solve", ("onto",))
            if not cur.at_end() and cur.peek().text == "onto":
                cur.take("keyword")
                onto = _exactly(cur, len(solve), "where each solved point ends, one per solved point")
        cur.values["solve"] = solve
        cur.values["onto"] = onto

    def render(self, obj, reserved):
        out: list[str] = []
        for i, d in enumerate(obj.drives):
            if i:
                out.append("and")
            a, b = d.pair
            joined = d.kind == "parallel" and len(a) == len(b) == 1 and a + b not in reserved
            out += [*d.points, "by", d.kind, *([a + b] if joined else [a, b])]
            if d.options.sense:
                out.append(d.options.sense)
            if d.options.angle is not None:
                out.append(str(d.options.angle))
        if obj.solve:
            out += ["solve", *obj.solve]
        if obj.onto:
            out += ["onto", *obj.onto]
        return out


def read_segment(cur, needs: str, *, second: str = "a second point", like: str = "",
                 second_hint: str | None = None) -> tuple[str, str]:
    """Two point names, typed `EF` or `E F` (compound, collapse and the constructions read them
    alike). `second` names the second point in a message; `like` shows an example after `needs`."""
    tok = cur.require(Expectation("point", hint="SEG"), needs)
    names = split_names(tok.text) if tok.text not in cur.reserved else None
    if names and len(names) == 2:
        cur.take("pair")
        return (names[0], names[1])
    if names and len(names) == 1:
        cur.take("point")
        tok2 = cur.require(Expectation("point", hint=second_hint), second)
        more = split_names(tok2.text) if tok2.text not in cur.reserved else None
        if not more or len(more) != 1:
            raise error_at(tok2, f"expected {second}, got {quote(tok2.text)}")
        cur.take("point")
        return (names[0], more[0])
    raise error_at(tok, f"expected {needs}{like}, got {quote(tok.text)}")


class CollapseBody(Element):
    """Everything after `collapse`: `[SEG [valley|mountain]]... [fix P]`."""

    metavar = "[SEG [valley|mountain]]... [fix P]"
    doc = "the creases to fold (default: every flat crease made so far) and the point that stays put"

    def fields(self):
        return ("creases", "fix")

    def words(self):
        return set(COLLAPSE_WORDS)

    def expectation(self):
        return Expectation("point", ("fix",), hint="SEG")

    def parse(self, cur):
        creases = []
        fix = None
        while not cur.at_end():
            tok = cur.peek()
            if tok.text == "fix":
                cur.take("keyword")
                p = cur.require(Expectation("point", hint="P"), "the point that stays put, e.g. 'fix A'")
                got = split_names(p.text) if p.text not in cur.reserved else None
                if not got or len(got) != 1:
                    raise error_at(p, f"expected the point that stays put, got {quote(p.text)}")
                cur.take("point")
                fix = got[0]
                break
            seg = read_segment(cur, "a crease as two points on it, or 'fix P'")
            sense = None
            if not cur.at_end() and cur.peek().text in _SENSES:
                sense = cur.take("keyword").text
            creases.append(CreaseClause(seg, sense))
        if cur.at_end() and fix is None:
            cur.offer(Expectation("keyword", ("fix", *_SENSES), also=("point",)))
        cur.values["creases"] = tuple(creases)
        cur.values["fix"] = fix

    def render(self, obj, reserved):
        out = []
        for cl in obj.creases:
            a, b = cl.segment
            out += [a + b] if len(a) == len(b) == 1 and a + b not in reserved else [a, b]
            if cl.sense:
                out.append(cl.sense)
        if obj.fix:
            out += ["fix", obj.fix]
        return out
