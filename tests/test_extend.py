"""The problem extension: pseudo-units for any-of and all-of goals, purchases and substitutes, with
the map back to FOON unit ids and the tree validated on the real FOON."""
from __future__ import annotations

import numpy as np
import pytest
from cases import c, g, k, o, p, q

from foon_opt import Context, Foon, Status
from foon_opt.model import FunctionalUnit as U
from foon_opt.retrieval.extend import Extension

# k -> c (cut); c -> p (cook); c -> q (fry); k -> q (boil, dear); p, q -> g (mix)
x = o("x", ["raw"])
UNITS = [U((k,), "cut", (c,)), U((c,), "cook", (p,)), U((c,), "fry", (q,)), U((k,), "boil", (q,)),
         U((p, q), "mix", (g,)), U((x,), "stir", (p,))]


def ctx() -> Context:
    return Context(Foon.from_units(UNITS), frozenset({k}), None, "strict")


def ids(cx, *objs):
    return [cx.foon.object_id[ob] for ob in objs]


def test_any_of_is_the_best_over_the_alternatives():
    cx = ctx()
    ext = Extension(cx)
    v = ext.any_of(ids(cx, g, q))
    assert v == cx.foon.n_objects and ext.virtual == ["any of"]
    ep = ext.build(v)
    sol = ep.solve(*ep.objective_costs("units"))
    units, used = ep.split(sol.units)
    assert sol.status is Status.OPTIMAL and sol.objective == 1.0          # q by boiling: one unit
    assert units == [3] and [(u.kind, u.ref) for u in used] == [("any-of", cx.foon.object_id[q])]
    res = ep.finish("ilp", used[0].ref, sol, 0.0)
    assert res.valid and res.unit_ids == [3] and res.goal == q


def test_all_of_pays_a_shared_sub_tree_once():
    cx = ctx()
    ext = Extension(cx)
    v = ext.all_of(ids(cx, p, q))
    ep = ext.build(v)
    sol = ep.solve(*ep.objective_costs("units"))
    units, used = ep.split(sol.units)
    # p needs cut + cook; q then costs one more unit either way (fry reuses c, or boil)
    assert sol.status is Status.OPTIMAL and sorted(units)[:2] == [0, 1] and len(units) == 3
    assert [u.kind for u in used] == ["all-of"]


def test_allowed_units_map_back_to_foon_ids():
    cx = ctx()
    allowed = np.ones(cx.foon.n_units, dtype=bool)
    allowed[3] = False                                     # no boiling
    ext = Extension(cx, allowed)
    ep = ext.build(ext.any_of(ids(cx, q)))
    assert ep.real.tolist() == [0, 1, 2, 4, 5] and ep.problem.n_units == 6
    c1, c2 = ep.objective_costs("inputs")
    assert c2 is None and c1.tolist() == [1, 1, 1, 2, 1, 0]
    sol = ep.solve(c1)
    assert ep.split(sol.units)[0] == [0, 2]                # cut, fry: FOON ids, not positions


def test_buy_and_substitute_cost_their_price_and_penalty():
    cx = ctx()
    gid, xid, kid = ids(cx, g, x, k)
    ext = Extension(cx)
    ext.buy([xid], [5.0])
    ext.substitute(kid, xid, 0.5)                          # k may stand in for the missing x
    ep = ext.build(gid)
    c1 = ep.vector(np.ones(cx.foon.n_units))
    assert c1[-2:].tolist() == [5.0, 0.5]
    assert ep.vector(np.ones(cx.foon.n_units), pseudo=0.0)[-2:].tolist() == [0.0, 0.0]
    sol = ep.solve(c1)
    units, used = ep.split(sol.units)
    # p by stir from the substitute (0.5 + 1) beats cut + cook (2); q by boil; then mix
    assert sol.objective == pytest.approx(3.5) and [u.kind for u in used] == ["substitute"]
    assert used[0].ref == (kid, xid) and sorted(units) == [3, 4, 5]


def test_unreachability_is_given_in_foon_ids():
    cx = Context(Foon.from_units(UNITS), frozenset({x}), None, "strict")   # no k: q cannot be made
    ext = Extension(cx)
    ep = ext.build(ext.any_of(ids(cx, g)))
    sol = ep.solve(*ep.objective_costs("units"))
    why = ep.unreachability()
    assert sol.status is Status.UNREACHABLE and not why.reachable
    assert why.blockers == ids(cx, k) and all(b < cx.foon.n_objects for b in why.blockers)


def test_bad_pseudo_costs_and_masks_are_refused():
    cx = ctx()
    with pytest.raises(ValueError):
        Extension(cx).add("buy", (), (0,), cost=-1)
    with pytest.raises(ValueError):
        Extension(cx, np.ones(2, dtype=bool))
    with pytest.raises(ValueError):
        Extension(cx).build(0).vector([1.0])


def test_the_extended_problem_is_built_once_per_extension():
    cx = ctx()
    a, b = Extension(cx), Extension(cx)
    ga, gb = a.any_of(ids(cx, g, q)), b.any_of(ids(cx, g, q))
    assert a.build(ga).problem.pre is b.build(gb).problem.pre


def test_an_alternative_maps_back_to_its_foon_unit():
    cx = ctx()
    ext = Extension(cx)
    ext.alternative(3, 0.25)                               # boiling done by a human, cheaper
    ep = ext.build(cx.foon.object_id[q])
    sol = ep.solve(ep.vector(np.ones(cx.foon.n_units)))
    units, used = ep.split(sol.units)
    assert sol.objective == pytest.approx(0.25) and units == [3]
    assert [(u.kind, u.performs) for u in used] == [("human", 3)]
    assert ep.finish("ilp", cx.foon.object_id[q], sol, 0.0).valid
