"""The shopping list: cheapest purchases of missing leaves, then fewest units; proofs of 'no list helps'."""
from __future__ import annotations

import json
from itertools import combinations

import pytest
from cases import CASES, Case, a, b, c, g, k, o, p, q
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, ObjectNode, Status, retrieve, validate
from foon_opt.analysis import buy_costs, buyable_objects, shopping_list
from foon_opt.model import FunctionalUnit as U
from foon_opt.profile import Profile

d = o("d", ["raw"])


def case(name: str) -> Case:
    return next(x for x in CASES if x.name == name)


def shop(cs: Case, semantics: str = "strict", **kw):
    ctx = cs.context(semantics)
    return ctx, shopping_list(ctx, cs.goal_id(ctx), **kw)


def assert_works(ctx, res):
    """The tree runs from the kitchen plus the purchases (the validator's verdict, re-checked here)."""
    assert res.validation is not None and res.validation.valid
    rep = validate(res.units, ctx.kitchen | set(res.purchases), res.goal, ctx.semantics, ctx.utensils)
    assert rep.valid and rep.file_order_ok          # unit_ids are in an execution order
    assert res.tree is not None and res.tree.valid and res.tree.unit_ids == res.unit_ids


# -- hand-made FOONs, answers known by hand ---------------------------------------------------------
def test_buy_the_one_missing_leaf():
    ctx, res = shop(case("unreachable"))          # mix needs k (kitchen) and a (nowhere)
    assert res.status is Status.OPTIMAL
    assert res.purchases == [a] and res.total_cost == 1.0 and res.n_units == 1
    assert not res.reachable_without_purchases and res.missing == [a]
    assert_works(ctx, res)
    assert "buy 1 object" in res.message and "a (raw)" in res.message


def test_choose_the_cheaper_of_two_missing_leaves():
    cs = Case("two_leaves", [U((k, a), "mix", (g,)), U((k, b), "whisk", (g,))], [k], g, None)
    ctx, res = shop(cs, costs={"a": 3, "b": 2})
    assert (res.purchases, res.total_cost, res.status) == ([b], 2.0, Status.OPTIMAL)
    assert_works(ctx, res)
    _, res = shop(cs, costs={"a": 2, "b": 3})
    assert (res.purchases, res.total_cost) == ([a], 2.0)


def test_equal_prices_then_fewest_units():
    # a: one unit to g; b: two units (cut, blend). Same price: the 1-unit tree; a dearer: b.
    cs = Case("long_short", [U((k, a), "mix", (g,)), U((k, b), "cut", (c,)), U((c,), "blend", (g,))],
              [k], g, None)
    _, res = shop(cs)
    assert (res.purchases, res.n_units) == ([a], 1)
    ctx, res = shop(cs, costs={"a": 1.5})
    assert (res.purchases, res.total_cost, res.n_units) == ([b], 1.0, 2)
    assert_works(ctx, res)


def test_two_cheap_leaves_beat_one_dear_leaf_and_a_shared_leaf_is_bought_once():
    cs = Case("and_or", [U((k, a, b), "mix", (g,)), U((k, d), "stir", (g,))], [k], g, None)
    _, res = shop(cs, costs={"d": 5})
    assert (res.purchases, res.total_cost) == ([a, b], 2.0)
    _, res = shop(cs, costs={"d": 1.5})
    assert (res.purchases, res.total_cost) == ([d], 1.5)
    # a used by two units: bought once
    cs = Case("shared_leaf", [U((a,), "cut", (c,)), U((a,), "peel", (p,)), U((c, p), "mix", (g,))],
              [k], g, None)
    ctx, res = shop(cs, costs={"a": 4})
    assert (res.purchases, res.total_cost, res.n_units) == ([a], 4.0, 3)
    assert_works(ctx, res)


def test_nothing_to_buy_when_reachable():
    cs = case("shared")
    ctx, res = shop(cs)
    assert res.status is Status.OPTIMAL and res.reachable_without_purchases
    assert (res.purchases, res.total_cost, res.n_units) == ([], 0.0, cs.fewest_units)
    assert res.missing == [] and res.self_loop_units == [] and "nothing to buy" in res.message
    assert_works(ctx, res)
    _, res = shop(case("in_kitchen"))
    assert (res.status, res.purchases, res.n_units) == (Status.OPTIMAL, [], 0)


def test_unreachable_even_when_buying_because_of_a_cycle():
    ctx, res = shop(case("cycle"))
    assert res.status is Status.UNREACHABLE and res.purchases == [] and res.n_units == 0
    assert set(res.cycle_objects) == {p, q} and res.total_cost is None and res.tree is None
    assert "even after buying" in res.message and "made from each other" in res.message
    # a missing leaf on the way does not help: buying it leaves the cycle
    cs = Case("cycle_and_leaf", [U((p, a), "x", (q,)), U((q,), "y", (p,)), U((q,), "z", (g,))], [k], g, None)
    ctx, res = shop(cs)
    assert res.status is Status.UNREACHABLE and res.n_buyable == 1 and res.missing == [a]
    ids = ctx.foon.object_id
    assert set(res.still_blocking.cycle_objects) == {ids[p], ids[q]}


def test_self_loop_blocks_leaves_but_buying_the_unproduced_object_helps():
    ctx, res = shop(case("self_loop"))            # q is made only by a unit that needs q
    assert res.status is Status.UNREACHABLE and res.n_buyable == 0
    assert res.self_loop_units == [0] and "need their own output" in res.message
    assert "buyable='unproduced'" in res.message
    ctx, res = shop(case("self_loop"), buyable="unproduced")
    assert res.status is Status.OPTIMAL and res.purchases == [q] and res.n_units == 1
    assert_works(ctx, res)


def test_explain_lists_what_blocks_the_question_it_answered():
    from foon_opt.present.report import blocker_lines

    # q is made only by a unit that needs q (buyable as 'unproduced'); p and r only from each other
    r = o("r", ["z"])
    cs = Case("loop_and_cycle", [U((q, k), "stir", (q,)), U((p,), "x", (r,)), U((r,), "y", (p,)),
                                 U((q, p), "cook", (g,))], [k], g, None)
    for buyable in ("leaves", "unproduced"):
        ctx, res = shop(cs, buyable=buyable)
        assert res.status is Status.UNREACHABLE
        assert res.self_loop_units == [0] and set(res.cycle_objects) == {p, q, r}   # from the kitchen alone
        lines = blocker_lines(res, ctx.foon)
        still = {ctx.foon.objects[i] for i in res.still_blocking.cycle_objects}
        listed = {line.strip()[2:] for line in lines if line.startswith("    - ")}
        assert listed == {x.describe() for x in still}
        if buyable == "leaves":     # nothing to buy: the plain blockers are the answer
            assert still == {p, q, r} and lines[0].startswith("blocking (nothing to buy")
            assert "  units that need their own output: 1 (stir)" in lines and not lines[-1].startswith("buying")
        else:                       # q may be bought: the loop no longer blocks, the cycle does
            assert still == {p, r} and res.still_blocking.self_loop_units == []
            assert lines[0] == "still blocking when any of the 1 buyable objects (unproduced) may be bought:"
            assert not any("need their own output" in line for line in lines[:-1])
            assert lines[-1] == ("buying gets round the rest of what blocks from the kitchen alone: unit 1 (stir) "
                                 "needing its own output; 1 object that can only be made from each other")
    # a purchase that helps: the plain blockers are the reason to buy, not what still blocks
    ctx, res = shop(case("self_loop"), buyable="unproduced")
    lines = blocker_lines(res, ctx.foon)
    assert res.status is Status.OPTIMAL and lines[0] == "from the kitchen alone (the purchases get round these):"
    assert blocker_lines(shop(case("in_kitchen"))[1], ctx.foon) == []


def test_course_semantics_never_buys_a_free_tool():
    knife = o("knife")
    cs = Case("tool", [U((knife, a), "cut", (g,))], [k], g, None)
    ctx, res = shop(cs, semantics="course")
    assert res.purchases == [a] and res.validation.semantics.value == "course"
    _, res = shop(cs, semantics="strict")
    assert set(res.purchases) == {a, knife} and res.total_cost == 2.0


def test_the_goal_itself_can_be_a_leaf():
    cs = Case("goal_leaf", [U((a,), "eat", (c,))], [k], a, None)
    _, res = shop(cs, costs={"a": 7})
    assert (res.purchases, res.total_cost, res.n_units, res.status) == ([a], 7.0, 0, Status.OPTIMAL)


def test_prices_by_label_by_description_and_default():
    ctx = case("two_producers").context()
    ids = [ctx.foon.object_id[x] for x in (a, b)]
    assert buy_costs(ctx, ids, {"a": 2, "*": 5}).tolist() == [2.0, 5.0]
    assert buy_costs(ctx, ids, {"a": 2, "a (raw)": 3}).tolist() == [3.0, 1.0]
    for bad in ({"a": -1}, {"a": float("inf")}, {"a": "cheap"}):
        with pytest.raises(ValueError, match="price of a"):
            buy_costs(ctx, ids, bad)
    with pytest.raises(ValueError, match="choose from leaves, unproduced"):
        buyable_objects(ctx, "everything")


def test_to_dict_is_json():
    _, res = shop(case("unreachable"))
    d_ = json.loads(json.dumps(res.to_dict()))
    assert d_["status"] == "optimal" and d_["purchases"][0]["label"] == "a" and d_["valid"]
    _, res = shop(case("cycle"))
    assert json.loads(json.dumps(res.to_dict()))["still_blocking"]["cycle_objects"]


# -- random small FOONs: the cheapest list against brute force -----------------------------------------
OBJ = [ObjectNode.make(f"o{i}", ["s"]) for i in range(7)]
PRICE = {f"o{i}": [1.0, 2.0, 3.0, 0.5, 1.0, 2.0, 1.0][i] for i in range(7)}


def _reachable(units, have, goal) -> bool:
    """Delete-free forward fixpoint: a unit's own outputs never satisfy its inputs."""
    have, fired = set(have), True
    while fired:
        fired = False
        for u in units:
            if set(u.inputs) <= have and not set(u.outputs) <= have:
                have |= set(u.outputs)
                fired = True
    return goal in have


@st.composite
def small_foons(draw):
    units = []
    for u in range(draw(st.integers(1, 6))):
        ins = draw(st.lists(st.sampled_from(OBJ), min_size=1, max_size=3, unique=True))
        outs = draw(st.lists(st.sampled_from(OBJ), min_size=1, max_size=2, unique=True))
        units.append(U(tuple(ins), f"m{u}", tuple(outs)))
    kitchen = draw(st.lists(st.sampled_from(OBJ), min_size=0, max_size=2, unique=True))
    return units, kitchen, draw(st.sampled_from(OBJ))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons())
def test_cheapest_list_equals_brute_force(data):
    units, kitchen, goal = data
    foon = Foon.from_units(units)
    if goal not in foon.object_id:
        return
    ctx = Context(foon, frozenset(kitchen), Profile({}, {}, 1.0), "strict")
    leaves = [foon.objects[i] for i in foon.leaves if foon.objects[i] not in kitchen]
    best = None
    for n in range(len(leaves) + 1):
        for buy in combinations(leaves, n):
            if _reachable(foon.units, set(kitchen) | set(buy), goal):
                cost = sum(PRICE[x.label] for x in buy)
                best = cost if best is None else min(best, cost)
    res = shopping_list(ctx, foon.object_id[goal], PRICE)
    if best is None:
        assert res.status is Status.UNREACHABLE and res.tree is None
        return
    assert res.status is Status.OPTIMAL and res.total_cost == pytest.approx(best)
    assert_works(ctx, res)
    # fewest units among the cheapest lists: the ILP from the kitchen plus these purchases
    ext = Context(foon, frozenset(kitchen) | set(res.purchases), ctx.profile, "strict")
    assert res.n_units == retrieve(ext, foon.object_id[goal], "ilp").n_units


# -- course-2021-10 --------------------------------------------------------------------------------
def _goal(course10, label):
    foon, _, goals, _, _ = course10
    return foon.object_id[next(x for x in goals if x.label == label)]


def test_whipped_cream_no_leaf_helps_the_self_loop_blocks(course10, course10_ctx):
    ctx = course10_ctx
    res = shopping_list(ctx, _goal(course10, "whipped cream"))
    # every leaf is already in kitchen.json: nothing to buy, and no list helps
    assert res.status is Status.UNREACHABLE and res.n_buyable == 0 and res.purchases == []
    motions = {ctx.foon.units[u].motion for u in res.self_loop_units}
    assert "pour and blend" in motions and res.missing == []
    bowl = ObjectNode.make("mixing bowl", ingredients=["condensed milk", "cream cheese", "pudding mix"],
                           container="mixer")
    assert bowl in res.cycle_objects
    assert "nothing to buy" in res.message and "need their own output" in res.message
    # buying the object only the self-loop unit makes does help: one purchase, 15 units
    res = shopping_list(ctx, _goal(course10, "whipped cream"), buyable="unproduced")
    assert res.status is Status.OPTIMAL and res.purchases == [bowl] and res.n_units == 15
    assert_works(ctx, res)


def test_fried_rice_no_purchase_helps(course10, course10_ctx):
    ctx = course10_ctx
    for buyable in ("leaves", "unproduced"):
        res = shopping_list(ctx, _goal(course10, "fried rice"), buyable=buyable)
        assert res.status is Status.UNREACHABLE and res.purchases == [], buyable
    water = ObjectNode.make("bottle", ingredients=["water"])
    still = {ctx.foon.objects[i] for i in res.still_blocking.cycle_objects}
    assert water in still and water in res.cycle_objects
    # buying what only self-loop units make leaves the water bottle's two-object cycle and no loop unit
    opened = ObjectNode.make("bottle", ["opened"], ["water"])
    assert still == {water, opened} and res.still_blocking.self_loop_units == [] and res.self_loop_units


def test_explain_fried_rice_lists_the_blockers_buying_leaves(capsys):
    from conftest import need_shared, run_cli
    data = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "explain", "--goal", "fried rice", "--buyable", "unproduced", "--data", data)
    lines = out.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("still blocking when any of the"))
    section = lines[at + 1:]
    assert rc == 1 and "(unproduced) may be bought:" in lines[at]
    assert section[:3] == ["  2 objects can only be made from each other (cyclic support), e.g.:",
                           "    - bottle (contains water)", "    - bottle (opened; contains water)"]
    assert not any("need their own output:" in line for line in section)
    assert section[3].startswith("buying gets round the rest of what blocks from the kitchen alone: unit ")
    # whipped cream: one purchase gives a tree, and its blockers are the kitchen's alone
    rc, out, _ = run_cli(capsys, "explain", "--goal", "whipped cream", "--buyable", "unproduced", "--data", data)
    assert rc == 0 and "from the kitchen alone (the purchases get round these):" in out
    assert "still blocking" not in out and "units     15 " in out


def test_course_greek_salad_needs_nothing(course10, course10_ctx):
    res = shopping_list(course10_ctx, _goal(course10, "greek salad"))
    assert res.status is Status.OPTIMAL and res.purchases == [] and res.n_units == 25
    assert_works(course10_ctx, res)


def test_one_object_is_counted_in_the_singular():
    # one purchase, one object in a cycle (its only producer needs it): "1 object", never "1 objects"/"object(s)"
    ctx, res = shop(Case("buy_one", [U((a, k), "cook", (g,))], [k], g, None))
    assert res.message.startswith("buy 1 object for ") and "(s)" not in res.message
    cs = case("self_loop")
    ctx = cs.context("strict")
    said = [retrieve(ctx, cs.goal_id(ctx), "ilp").message, shopping_list(ctx, cs.goal_id(ctx)).message]
    assert all("1 object on the way can only be made from itself" in m for m in said)
    ctx, res = shop(case("cycle"))
    assert "2 objects on the way can only be made from each other" in res.message
