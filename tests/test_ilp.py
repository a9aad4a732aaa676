"""The ILP retriever on the registry: proofs, cross-checks against the heuristics and scipy."""
from __future__ import annotations

import pytest
from cases import CASES

from foon_opt import RETRIEVERS, Status, retrieve


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_hand_made_optima(case):
    ctx = case.context()
    res = retrieve(ctx, case.goal_id(ctx), "ilp")
    if case.fewest_units is None:
        assert res.status is Status.UNREACHABLE and res.n_units is None
    else:
        assert res.status is Status.OPTIMAL and res.valid and res.n_units == case.fewest_units


def test_fewest_units_and_most_reliable_disagree():
    case = next(c for c in CASES if c.name == "two_producers")
    ctx = case.context()
    gid = case.goal_id(ctx)
    fewest = retrieve(ctx, gid, "ilp", objective="units")
    safest = retrieve(ctx, gid, "ilp", objective="reliability")
    assert (fewest.n_units, safest.n_units) == (1, case.most_reliable_units)
    assert safest.reliability == pytest.approx(0.81) and safest.reliability > fewest.reliability
    lex = retrieve(ctx, gid, "ilp", objective="units-reliability")
    assert lex.n_units == 1 and lex.status is Status.OPTIMAL


def test_course_goals_optimal_and_never_above_a_valid_heuristic_tree(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    unreachable = []
    for g in goals:
        gid = foon.object_id[g]
        opt = retrieve(course10_ctx, gid, "ilp")
        if opt.status is Status.UNREACHABLE:
            unreachable.append(g.label)
            continue
        assert opt.status is Status.OPTIMAL and opt.valid, g.label
        for m in ("iddfs", "iddfs-full", "h1", "h2"):
            h = retrieve(course10_ctx, gid, m)
            if h.valid:
                assert opt.n_units <= h.n_units, (g.label, m)
        rel = retrieve(course10_ctx, gid, "ilp", objective="reliability")
        assert rel.status is Status.OPTIMAL and rel.valid and rel.reliability >= opt.reliability - 1e-12
    assert unreachable == ["whipped cream", "fried rice"]


def test_greek_salad_optimum_is_smaller_than_every_paper_tree(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    gid = foon.object_id[next(g for g in goals if g.label == "greek salad")]
    assert retrieve(course10_ctx, gid, "ilp").n_units == 25
    assert [retrieve(course10_ctx, gid, m).n_units for m in ("iddfs", "h1", "h2")] == [28, 35, 31]


def test_scipy_backend_agrees_on_every_course_goal(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    for g in goals:
        gid = foon.object_id[g]
        a = retrieve(course10_ctx, gid, "ilp")
        b = retrieve(course10_ctx, gid, "ilp", backend="scipy")
        assert a.status == b.status and a.n_units == b.n_units, g.label


def test_ilp_is_registered():
    assert "ilp" in RETRIEVERS


# -- random small FOONs: the ILP against brute force and against every heuristic ----------------------
from itertools import combinations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, ObjectNode, validate
from foon_opt.model import FunctionalUnit
from foon_opt.profile import Profile

OBJ = [ObjectNode.make(f"o{i}", ["s"]) for i in range(7)]


@st.composite
def small_foons(draw):
    n_units = draw(st.integers(1, 7))
    units = []
    for u in range(n_units):
        ins = draw(st.lists(st.sampled_from(OBJ), min_size=1, max_size=3, unique=True))
        outs = draw(st.lists(st.sampled_from(OBJ), min_size=1, max_size=2, unique=True))
        units.append(FunctionalUnit(tuple(ins), f"m{u}", tuple(outs)))
    kitchen = draw(st.lists(st.sampled_from(OBJ), min_size=1, max_size=3, unique=True))
    goal = draw(st.sampled_from(OBJ))
    rates = {f"m{u}": draw(st.sampled_from([0.2, 0.5, 0.9, 1.0])) for u in range(n_units)}
    return units, kitchen, goal, rates


def _brute_force(foon, kitchen, goal):
    """Fewest units of any subset of units that the validator accepts (None: no tree)."""
    if goal in kitchen:
        return 0
    for size in range(1, foon.n_units + 1):
        for subset in combinations(foon.units, size):
            if validate(list(subset), kitchen, goal, "strict").valid:
                return size
    return None


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons())
def test_ilp_equals_brute_force_and_never_loses_to_a_heuristic(data):
    units, kitchen, goal, rates = data
    foon = Foon.from_units(units)
    if goal not in foon.object_id:
        return
    ctx = Context(foon, frozenset(kitchen), Profile(rates, {}, 1.0), "strict")
    gid = foon.object_id[goal]
    best = _brute_force(foon, frozenset(kitchen), goal)
    opt = retrieve(ctx, gid, "ilp")
    if best is None:
        assert opt.status is Status.UNREACHABLE
    else:
        assert opt.status is Status.OPTIMAL and opt.valid and opt.n_units == best
    for m in ("iddfs", "iddfs-full", "h1", "h2"):
        h = retrieve(ctx, gid, m)
        if h.valid:
            assert best is not None and opt.n_units <= h.n_units
            rel = retrieve(ctx, gid, "ilp", objective="reliability")
            assert rel.reliability >= h.reliability - 1e-12


def test_time_limit_never_claims_optimal(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    gid = foon.object_id[next(g for g in goals if g.label == "beef stroganoff")]
    res = retrieve(course10_ctx, gid, "ilp", objective="reliability", time_limit=1e-3)
    assert res.status in (Status.OPTIMAL, Status.TIME_LIMIT, Status.TIME_LIMIT_NO_TREE)
    if res.status is Status.OPTIMAL:
        assert res.stats["proof"]                 # then a bound proved it before any MIP ran
    if res.status is Status.TIME_LIMIT:
        assert res.valid and "time limit" in res.message


def test_foon_111_every_goal_optimal_or_proved_unreachable():
    from conftest import need_shared

    from foon_opt import read_foon
    from foon_opt.profile import uniform_profile

    foon = read_foon(need_shared("foon", "foon-111"), warn=lambda m: None)
    kitchen = foon.official_kitchen()
    assert len(kitchen) == 815              # FORMATS.md, section 5 (faithful reading)
    ctx = Context(foon, kitchen, uniform_profile(), "strict")
    statuses = [retrieve(ctx, foon.object_id[g], "ilp") for g in foon.goals]
    assert all(r.status in (Status.OPTIMAL, Status.UNREACHABLE) for r in statuses)
    assert all(r.valid for r in statuses if r.status is Status.OPTIMAL)
    assert sum(r.status is Status.OPTIMAL for r in statuses) == 67
