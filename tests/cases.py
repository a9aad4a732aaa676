"""Hand-made FOONs whose right answers are known by hand, shared by the tests of every retriever.

Each case: units, kitchen, goal, the fewest-units optimum (None = no tree exists), and notes.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from foon_opt import Context, Foon
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.profile import Profile

o = ObjectNode.make


@dataclass
class Case:
    name: str
    units: list[U]
    kitchen: list[ObjectNode]
    goal: ObjectNode
    fewest_units: int | None
    rates: dict[str, float] = field(default_factory=dict)
    most_reliable_units: int | None = None

    def context(self, semantics: str = "strict") -> Context:
        profile = Profile(self.rates or {}, {}, 1.0)
        return Context(Foon.from_units(self.units), frozenset(self.kitchen), profile, semantics)

    def goal_id(self, ctx: Context) -> int:
        return ctx.foon.object_id[self.goal]


k, p, q, g = o("k", ["raw"]), o("p", ["x"]), o("q", ["y"]), o("g", ["done"])
a, b, c = o("a", ["raw"]), o("b", ["raw"]), o("c", ["cut"])

CASES = [
    # A: p -> q, B: q -> p, C: q -> g from kitchen {k}: cyclic support only, no tree.
    Case("cycle", [U((p,), "a", (q,)), U((q,), "b", (p,)), U((q,), "c", (g,))], [k], g, None),
    # The only producer of q needs q itself.
    Case("self_loop", [U((q, k), "stir", (q,)), U((q,), "cook", (g,))], [k], g, None),
    Case("in_kitchen", [U((k,), "cook", (g,))], [k, g], g, 0),
    # Two producers of g: 1 unit with 3 inputs and a low rate, or 2 units with 1 input each.
    Case("two_producers",
         [U((k, a, b), "whisk", (g,)), U((k,), "cut", (c,)), U((c,), "blend", (g,))],
         [k, a, b], g, 1, {"whisk": 0.2, "cut": 0.9, "blend": 0.9}, most_reliable_units=2),
    Case("unreachable", [U((k, a), "mix", (g,))], [k], g, None),
    # A shared sub-tree: c is made once and used twice.
    Case("shared", [U((k,), "cut", (c,)), U((c,), "cook", (p,)), U((c,), "fry", (q,)), U((p, q), "mix", (g,))],
         [k], g, 4),
]
