"""k best distinct minimal trees (no-good cuts) and the units/reliability Pareto front (epsilon-constraint)."""
from __future__ import annotations

import math
from itertools import combinations

import pytest
from cases import CASES, Case, c, g, k, o
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, ObjectNode, Status, retrieve, validate
from foon_opt.analysis import k_best, pareto
from foon_opt.analysis.alternatives import minimal_subtree
from foon_opt.model import FunctionalUnit as U
from foon_opt.profile import Profile

d, e, f, h = o("d", ["x"]), o("e", ["x"]), o("f", ["x"]), o("h", ["x"])


def case(name: str) -> Case:
    return next(x for x in CASES if x.name == name)


def run(cs: Case, fn, *args, **kw):
    ctx = cs.context()
    return ctx, fn(ctx, cs.goal_id(ctx), *args, **kw)


def assert_trees(results, method):
    for r in results:
        assert r.method == method and r.status is Status.OPTIMAL and r.valid
        assert r.validity["strict"].valid and r.validity["strict"].file_order_ok
    assert len({frozenset(r.unit_ids) for r in results}) == len(results)


# -- k best: hand-made ----------------------------------------------------------------------------
def test_two_producers_has_exactly_two_trees_in_both_orders():
    cs = case("two_producers")                  # whisk (1 unit, 0.2) or cut+blend (2 units, 0.81)
    _, res = run(cs, k_best, 3)
    assert [r.n_units for r in res] == [1, 2] and [r.stats["rank"] for r in res] == [1, 2]
    assert_trees(res, "k-best")
    _, res = run(cs, k_best, 3, "reliability")
    assert [r.n_units for r in res] == [2, 1]
    assert [r.reliability for r in res] == pytest.approx([0.81, 0.2])


def test_supersets_with_useless_units_are_not_new_trees():
    # g directly (1 unit), or k -> c -> d -> g (3 units).  {direct, k -> c} is a valid 2-unit
    # "tree" too (cut first-achieves c), but it is the 1-unit tree plus a useless unit.
    cs = Case("superset", [U((k,), "boil", (g,)), U((k,), "cut", (c,)), U((c,), "peel", (d,)),
                           U((d,), "fry", (g,))], [k], g, 1)
    _, res = run(cs, k_best, 5)
    assert [r.n_units for r in res] == [1, 3]
    assert_trees(res, "k-best")


def test_one_tree_only_and_special_cases():
    _, res = run(case("shared"), k_best, 3)
    assert [r.n_units for r in res] == [4]
    _, res = run(case("in_kitchen"), k_best, 2)
    assert [(r.status, r.n_units) for r in res] == [(Status.OPTIMAL, 0)]
    for name in ("cycle", "self_loop", "unreachable"):
        _, res = run(case(name), k_best, 2)
        assert [(r.status, r.n_units, r.method) for r in res] == [(Status.UNREACHABLE, None, "k-best")], name
        assert "no task tree exists" in res[0].message
    _, res = run(case("unreachable"), k_best, 1)
    assert res[0].blockers == [o("a", ["raw"])]


def test_lexicographic_objective_breaks_ties_by_reliability():
    # three 1-unit trees with rates 0.5, 0.9, 0.7, and a 2-unit tree
    cs = Case("ties", [U((k,), "m1", (g,)), U((k,), "m2", (g,)), U((k,), "m3", (g,)),
                       U((k,), "cut", (c,)), U((c,), "m4", (g,))], [k], g, 1,
              {"m1": 0.5, "m2": 0.9, "m3": 0.7, "cut": 1.0, "m4": 1.0})
    _, res = run(cs, k_best, 4, "units-reliability")
    assert [(r.n_units, round(r.reliability, 3)) for r in res] == [(1, 0.9), (1, 0.7), (1, 0.5), (2, 1.0)]
    _, res = run(cs, k_best, 2, "reliability-units")
    assert [(r.n_units, round(r.reliability, 3)) for r in res] == [(2, 1.0), (1, 0.9)]


def test_bad_arguments_say_what_to_do():
    ctx = case("shared").context()
    for bad in (0, -1, 1.5):
        with pytest.raises(ValueError, match="positive integer"):
            k_best(ctx, 0, bad)
    with pytest.raises(ValueError, match="choose from"):
        k_best(ctx, 0, 2, "fastest")
    with pytest.raises(ValueError, match="needs costs"):
        k_best(ctx, 0, 2, "cost")


def test_minimal_subtree_drops_chains_of_units_the_goal_does_not_need():
    # unit 0 makes g alone; units 1, 2 only feed unit 3, which also makes g
    cs = Case("chain", [U((k,), "boil", (g,)), U((k,), "cut", (c,)), U((c,), "peel", (d,)),
                        U((d, k), "fry", (g, e))], [k], g, 1)
    ctx = cs.context()
    prob = ctx.problem(cs.goal_id(ctx))
    assert minimal_subtree(prob, [1, 2, 3, 0]) == [0]
    with pytest.raises(ValueError, match="valid plan"):
        minimal_subtree(prob, [2])


# -- Pareto: hand-made ------------------------------------------------------------------------------
def test_pareto_two_producers_is_exactly_the_two_trees():
    _, front = run(case("two_producers"), pareto)
    assert [(r.n_units, round(r.reliability, 6)) for r in front] == [(1, 0.2), (2, 0.81)]
    assert_trees(front, "pareto")
    assert [r.stats["max_units"] for r in front] == [1, 2]


def test_pareto_three_points_and_dominated_routes_left_out():
    # 1 unit 0.2; 2 units 0.49; 3 units 0.729; dominated: 3 units 0.125, 4 units 0.6561
    cs = Case("front3", [
        U((k,), "whisk", (g,)),
        U((k,), "cut", (c,)), U((c,), "blend", (g,)),
        U((k,), "peel", (d,)), U((d,), "slice", (e,)), U((e,), "stir", (g,)),
        U((k,), "mash", (f,)), U((f,), "roll", (h,)), U((h,), "press", (g,)),
        U((k,), "a1", (o("w1", ["x"]),)), U((o("w1", ["x"]),), "a2", (o("w2", ["x"]),)),
        U((o("w2", ["x"]),), "a3", (o("w3", ["x"]),)), U((o("w3", ["x"]),), "a4", (g,)),
    ], [k], g, 1, {"whisk": 0.2, "cut": 0.7, "blend": 0.7, "peel": 0.9, "slice": 0.9, "stir": 0.9,
                   "mash": 0.5, "roll": 0.5, "press": 0.5, "a1": 0.9, "a2": 0.9, "a3": 0.9, "a4": 0.9})
    _, front = run(cs, pareto)
    assert [(r.n_units, round(r.reliability, 6)) for r in front] == [(1, 0.2), (2, 0.49), (3, 0.729)]
    assert_trees(front, "pareto")


def test_pareto_single_point_when_fewest_is_also_safest():
    _, front = run(case("shared"), pareto)
    assert [r.n_units for r in front] == [4]
    _, front = run(case("cycle"), pareto)
    assert [r.status for r in front] == [Status.UNREACHABLE]


# -- random small FOONs: against brute force over all unit subsets ----------------------------------
OBJ = [ObjectNode.make(f"o{i}", ["s"]) for i in range(6)]


@st.composite
def small_foons(draw):
    """Mostly forward units (inputs below the output), sometimes any inputs (cycles, self-loops)."""
    units = []
    for u in range(draw(st.integers(2, 7))):
        j = draw(st.integers(1, 5))
        pool = OBJ if draw(st.integers(0, 5)) == 0 else OBJ[:j]
        ins = draw(st.lists(st.sampled_from(pool), min_size=1, max_size=2, unique=True))
        outs = [OBJ[j]] + draw(st.lists(st.sampled_from(OBJ[1:]), max_size=1))
        units.append(U(tuple(ins), f"m{u}", tuple(dict.fromkeys(outs))))
    kitchen = [OBJ[0]] + draw(st.lists(st.sampled_from(OBJ[1:3]), max_size=1))
    rates = {f"m{u}": draw(st.sampled_from([0.2, 0.5, 0.9, 1.0])) for u in range(len(units))}
    return units, kitchen, draw(st.sampled_from(OBJ[3:])), rates


def _minimal_trees(foon, kitchen, goal) -> set[frozenset[int]]:
    """Every valid unit set with no valid proper subset (the validator decides)."""
    valid = [frozenset(s) for n in range(1, foon.n_units + 1) for s in combinations(range(foon.n_units), n)
             if validate([foon.units[u] for u in s], kitchen, goal, "strict").valid]
    return {s for s in valid if not any(t < s for t in valid)}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons())
def test_k_best_lists_exactly_the_minimal_trees_and_pareto_their_front(data):
    units, kitchen, goal, rates = data
    foon = Foon.from_units(units)
    if goal not in foon.object_id or goal in kitchen:
        return
    ctx = Context(foon, frozenset(kitchen), Profile(rates, {}, 1.0), "strict")
    gid = foon.object_id[goal]
    trees = _minimal_trees(foon, frozenset(kitchen), goal)
    res = k_best(ctx, gid, 2 ** foon.n_units)
    if not trees:
        assert [r.status for r in res] == [Status.UNREACHABLE]
        return
    assert {frozenset(r.unit_ids) for r in res} == trees and len(res) == len(trees)
    assert [r.n_units for r in res] == sorted(r.n_units for r in res)
    assert_trees(res, "k-best")
    # the front of (units, reliability) over all minimal trees (supersets are never better)
    points = {(len(s), math.prod(ctx.rates[u] for u in s)) for s in trees}
    front = sorted((n, rel) for n, rel in points
                   if not any((m <= n and r2 >= rel) and (m, r2) != (n, rel) for m, r2 in points))
    best = []
    for n, rel in front:                       # one point per units count, strictly better
        if not best or rel > best[-1][1] + 1e-12:
            best.append((n, rel))
    got = pareto(ctx, gid)
    assert [(r.n_units, round(r.reliability, 9)) for r in got] == [(n, round(r, 9)) for n, r in best]
    assert_trees(got, "pareto")


# -- course-2021-10 --------------------------------------------------------------------------------
def _goal(course10, label):
    foon, _, goals, _, _ = course10
    return foon.object_id[next(x for x in goals if x.label == label)]


def test_macaroni_three_best_trees(course10, course10_ctx):
    gid = _goal(course10, "macaroni")
    res = k_best(course10_ctx, gid, 3)
    assert len(res) == 3 and all(r.status is Status.OPTIMAL and r.valid for r in res)
    assert len({frozenset(r.unit_ids) for r in res}) == 3
    sizes = [r.n_units for r in res]
    assert sizes == sorted(sizes) and sizes == [5, 6, 7]
    assert sizes[0] == retrieve(course10_ctx, gid, "ilp").n_units
    # no tree is a superset of an earlier one
    sets = [set(r.unit_ids) for r in res]
    assert not any(sets[i] <= sets[j] for i in range(3) for j in range(i + 1, 3))


@pytest.mark.parametrize("label", ["macaroni", "greek salad"])
def test_course_pareto_fronts(course10, course10_ctx, label):
    gid = _goal(course10, label)
    front = pareto(course10_ctx, gid)
    assert front and all(r.status is Status.OPTIMAL and r.valid for r in front)
    units = [r.n_units for r in front]
    rel = [r.reliability for r in front]
    assert all(x < y for x, y in zip(units, units[1:])) and all(x < y for x, y in zip(rel, rel[1:]))
    assert units[0] == retrieve(course10_ctx, gid, "ilp").n_units
    assert rel[-1] == pytest.approx(retrieve(course10_ctx, gid, "ilp", objective="reliability").reliability)
    if label == "macaroni":
        assert units == [5, 6]
