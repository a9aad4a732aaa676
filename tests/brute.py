"""Random small FOONs and brute force over unit subsets, for the beyond-the-paper property tests.

Written from the definitions, independently of the planning core: a set of units makes an
object when firing them to a fixpoint from the kitchen (strict semantics: every input at hand
or made) reaches it. With nonnegative costs the cheapest such set is a valid tree's cost.
"""
from __future__ import annotations

from itertools import combinations

from hypothesis import strategies as st

from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode

o = ObjectNode.make
LABELS, MOTIONS = ("d1", "d2", "x", "y", "z"), ("m0", "m1", "m2")
POOL = [o(lab, [s]) for lab in LABELS for s in ("s", "t")]
DISHES = [x for x in POOL if x.label.startswith("d")]


def reached(units, kitchen, subset) -> set:
    have = set(kitchen)
    fired: set[int] = set()
    changed = True
    while changed:
        changed = False
        for i in subset:
            if i not in fired and all(x in have for x in units[i].inputs):
                fired.add(i)
                have.update(units[i].outputs)
                changed = True
    return have


def subsets(n: int, max_size: int | None = None):
    for size in range(0, (n if max_size is None else min(n, max_size)) + 1):
        yield from combinations(range(n), size)


@st.composite
def small_foons(draw, n_max: int = 7):
    """Chains from the kitchen (a unit mostly takes what is at hand or made so far), with dishes
    d1/d2 made late, several routes, shared steps."""
    kitchen = draw(st.lists(st.sampled_from([x for x in POOL if not x.label.startswith("d")]), min_size=1,
                            max_size=3, unique=True))
    have, units = list(kitchen), []
    for _ in range(draw(st.integers(2, n_max))):
        ins = draw(st.lists(st.sampled_from(have if draw(st.integers(0, 4)) else POOL), min_size=1, max_size=2,
                            unique=True))
        outs = draw(st.lists(st.sampled_from(POOL), min_size=1, max_size=2, unique=True))
        units.append(U(tuple(ins), draw(st.sampled_from(MOTIONS)), tuple(outs)))
        have += [x for x in outs if x not in have]
    rates = {m: draw(st.sampled_from([0.2, 0.5, 0.9, 1.0])) for m in MOTIONS}
    return units, frozenset(kitchen), rates
