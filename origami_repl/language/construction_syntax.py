"""The syntax of a crease stated by a construction (the Huzita-Justin operations, issue 16).

    through P Q                      O1  the crease through two points
    P onto Q                         O2  fold P onto Q
    line SEG onto SEG                O3  fold one line onto another
    through P square to SEG          O4  through P, at right angles to SEG
    P onto SEG through Q             O5  P onto the line SEG, the crease through Q
    P onto SEG and Q onto SEG        O6  two points onto two lines at once
    P onto SEG square to SEG         O7  P onto the line SEG, the crease square to another

then optionally `choose N` (the N-th solution, 1-based) or `near P` (the crease passing nearest
P). A SEG is two points, typed `BC` or `B C`; after `onto` one point is a point (O2), two are a
line. It is the crease of `fold CONSTRUCTION [FOLDOPTS]` and of `point NAME fold CONSTRUCTION
cross SEG`.
"""

from __future__ import annotations

from .commands import Construction
from .compound_syntax import read_segment
from .cursor import Element, Expectation, error_at
from .messages import or_list, quote
from .numeric import read_integer
from .tokens import split_names

WORDS = ("through", "onto", "line", "square", "to", "and", "choose", "near")
_AFTER_LINE = ("through", "and", "square")


def _name(cur, needs: str) -> str:
    tok = cur.require(Expectation("point", hint="P"), needs)
    got = split_names(tok.text) if tok.text not in cur.reserved else None
    if not got or len(got) != 1:
        raise error_at(tok, f"expected {needs}, got {quote(tok.text)}")
    cur.take("point")
    return got[0]


def _is_name(cur, tok) -> bool:
    got = split_names(tok.text) if tok.text not in cur.reserved else None
    return bool(got) and len(got) == 1


def _segment(cur, needs: str) -> tuple[str, str]:
    """Two point names, typed `EF` or `E F`: a line of a construction."""
    return read_segment(cur, needs, second="a second point of the line", like=", like 'BC' or 'B C'",
                        second_hint="P")


def _word(cur, word: str, needs: str) -> None:
    tok = cur.require(Expectation("keyword", (word,), hint=word), needs)
    if tok.text != word:
        raise error_at(tok, f"expected {quote(word)}, got {quote(tok.text)}")
    cur.take("keyword")


def _seg_text(seg, reserved) -> list[str]:
    a, b = seg
    return [a + b] if len(a) == len(b) == 1 and a + b not in reserved else [a, b]


class ConstructionBody(Element):
    """A crease stated by a construction, with its optional pick (`choose N` or `near P`)."""

    metavar = "CONSTRUCTION"
    doc = ("the crease: through P Q | P onto Q | line SEG onto SEG | through P square to SEG | "
           "P onto SEG through Q | P onto SEG and Q onto SEG | P onto SEG square to SEG, then "
           "optionally choose N or near P")

    def __init__(self, field: str = "construction"):
        self.field = field

    def fields(self):
        return (self.field,)

    def words(self):
        return set(WORDS)

    def expectation(self):
        return Expectation("point", ("through", "line"), hint=self.metavar)

    def accepts(self, tok, cur):
        return tok.text in ("through", "line") or _is_name(cur, tok)

    def parse(self, cur):
        tok = cur.require(self.expectation(), "a construction, e.g. 'A onto BC through D'")
        if tok.text == "through":
            cur.take("keyword")
            first = cur.require(Expectation("point", hint="P"), "a point the crease runs through")
            names = split_names(first.text) if first.text not in cur.reserved else None
            if names and len(names) == 2:
                cur.take("pair")
                con = Construction("O1", p1=names[0], p2=names[1])
            else:
                p = _name(cur, "a point the crease runs through")
                nxt = cur.require(Expectation("point", ("square",), hint="Q"), "a second point, or 'square to SEG'")
                if nxt.text == "square":
                    cur.take("keyword")
                    _word(cur, "to", "'to' and the line the crease stands square to")
                    con = Construction("O4", p1=p, l1=_segment(cur, "the line the crease stands square to"))
                else:
                    con = Construction("O1", p1=p, p2=_name(cur, "a second point the crease runs through"))
        elif tok.text == "line":
            cur.take("keyword")
            l1 = _segment(cur, "the line that folds")
            _word(cur, "onto", "'onto' and the line it lands on")
            con = Construction("O3", l1=l1, l2=_segment(cur, "the line it lands on"))
        else:
            p1 = _name(cur, "the point that folds, 'through' or 'line'")
            _word(cur, "onto", "'onto' and the point or line it lands on")
            target = cur.require(Expectation("point", hint="Q|SEG"), "the point or line it lands on")
            names = split_names(target.text) if target.text not in cur.reserved else None
            if not names or len(names) > 2:
                raise error_at(target, f"expected the point or line it lands on, got {quote(target.text)}")
            after = cur.tokens[cur.pos + 1] if cur.pos + 1 < len(cur.tokens) else None
            if after is None and len(names) == 1:
                cur.offer(Expectation("point", hint="P"))  # a second point would make it a line
            if len(names) == 1 and after is not None and after.text in _AFTER_LINE:
                raise error_at(target, f"'{after.text}' follows a line: after 'onto' name the line by two points, "
                                       f"like '{names[0]}B' or '{names[0]} B'")
            if len(names) == 1 and not (after is not None and _is_name(cur, after)):
                cur.take("point")
                con = Construction("O2", p1=p1, p2=names[0])
            else:
                l1 = _segment(cur, "the line it lands on")
                how = cur.require(Expectation("keyword", _AFTER_LINE),
                                  "'through Q', 'and Q onto SEG' or 'square to SEG' after the line")
                if how.text not in _AFTER_LINE:
                    raise error_at(how, f"expected {or_list(_AFTER_LINE)} after the line, got {quote(how.text)}")
                cur.take("keyword")
                if how.text == "through":
                    con = Construction("O5", p1=p1, l1=l1, p2=_name(cur, "the point the crease runs through"))
                elif how.text == "and":
                    p2 = _name(cur, "the second point that folds")
                    _word(cur, "onto", "'onto' and the line the second point lands on")
                    con = Construction("O6", p1=p1, l1=l1, p2=p2, l2=_segment(cur, "the line the second point lands on"))
                else:
                    _word(cur, "to", "'to' and the line the crease stands square to")
                    con = Construction("O7", p1=p1, l1=l1, l2=_segment(cur, "the line the crease stands square to"))
        choose = near = None
        if cur.at_end():
            cur.offer(Expectation("keyword", ("choose", "near")))
        elif cur.peek().text == "choose":
            cur.take("keyword")
            num = cur.require(Expectation("number", hint="N"), "which crease, a number from 1")
            choose = read_integer(num, "which crease")
            if choose < 1:
                raise error_at(num, f"creases are numbered from 1, got {num.text}")
            cur.take("number")
        elif cur.peek().text == "near":
            cur.take("keyword")
            near = _name(cur, "the point the crease passes near")
        from dataclasses import replace

        cur.values[self.field] = replace(con, choose=choose, near=near)

    def render(self, obj, reserved):
        con: Construction = getattr(obj, self.field)
        seg = lambda s: _seg_text(s, reserved)  # noqa: E731
        out = {
            "O1": lambda: ["through", con.p1, con.p2],
            "O2": lambda: [con.p1, "onto", con.p2],
            "O3": lambda: ["line", *seg(con.l1), "onto", *seg(con.l2)],
            "O4": lambda: ["through", con.p1, "square", "to", *seg(con.l1)],
            "O5": lambda: [con.p1, "onto", *seg(con.l1), "through", con.p2],
            "O6": lambda: [con.p1, "onto", *seg(con.l1), "and", con.p2, "onto", *seg(con.l2)],
            "O7": lambda: [con.p1, "onto", *seg(con.l1), "square", "to", *seg(con.l2)],
        }[con.op]()
        if con.choose is not None:
            out += ["choose", str(con.choose)]
        if con.near is not None:
            out += ["near", con.near]
        return out
