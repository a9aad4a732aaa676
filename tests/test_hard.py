"""Hard instances: LM-cut, implicit hitting sets and the backend rule, against brute force.

The ILP backends (``milp``, ``ihs``, ``reach``) and ``auto`` are checked on random small tasks against a
brute force over every subset of units (unreachable goals, cyclic support, goals in the
kitchen, zero costs, whole and fractional costs, lexicographic pairs); LM-cut against the
optimum (admissible) and its cuts against every plan (landmarks); the units every plan uses
(Zhu-Givan, the goal's dominators, the goal's end) against every plan; the status rules under a
time limit and a failing solver.
"""
from __future__ import annotations

import itertools
import math
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from test_milp_core import _fires_all, brute_force, small_problems

from cases import CASES
from conftest import need_shared, run_cli
from foon_opt import Status, retrieve
from foon_opt.planning import backends, solvers
from foon_opt.planning.backends import ILP_BACKENDS, choose_backend, solve_with
from foon_opt.planning.hitting_set import Landmarks, greedy_hitting_set, minimal_landmark, reach
from foon_opt.planning.ihs import solve_ihs
from foon_opt.planning.limits import Deadline, Limits
from foon_opt.planning.lmcut import lmcut
from foon_opt.planning.plans import is_valid_plan, plan_cost, run
from foon_opt.planning.problem import PlanningProblem
from foon_opt.planning.solution import lexicographic, second_stage_runs
from foon_opt.planning.solvers import Answer, Outcome
from foon_opt.retrieval.ilp import tie_break_costs
from foon_opt.planning.dominators import goal_dominators
from foon_opt.planning.task import landmark_facts, local_task, reduce, shorten_goal, sole_achievers


def P(n, ins, outs, init, goal):
    return PlanningProblem.from_lists(n, ins, outs, init, goal)


def _plans(problem):
    """Every unit subset that is a plan (all units fire, the goal is made)."""
    return [set(s) for r in range(problem.n_units + 1)
            for s in itertools.combinations(range(problem.n_units), r) if _fires_all(problem, s)]


def _reachable_task(problem):
    """The local task, or None when the goal is trivial or unreachable."""
    if problem.initial[problem.goal] or brute_force(problem, np.ones(problem.n_units)) is None:
        return None
    return local_task(problem)


# ---------------------------------------------------------------- every backend vs brute force
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_every_backend_matches_brute_force_on_whole_costs(problem, ints):
    c = np.array(ints[: problem.n_units], dtype=float)
    bf = brute_force(problem, c)
    for backend in ILP_BACKENDS:
        s = solve_with(backend, problem, c)
        if bf is None:
            assert s.status is Status.UNREACHABLE and s.units == [], (backend, s)
            continue
        event(f"{backend}: {s.proof}")
        assert s.status is Status.OPTIMAL and s.proof, (backend, s)
        assert s.objective == pytest.approx(bf[0][0]) and is_valid_plan(problem, s.units)
        assert plan_cost(c, s.units) == pytest.approx(s.objective)
        assert s.best_bound <= s.objective + 1e-9 and s.gap == 0.0
        if problem.initial[problem.goal]:
            assert s.units == [] and s.proof == "goal initially available"


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(max_units=7), st.lists(st.integers(0, 3), min_size=7, max_size=7),
       st.lists(st.sampled_from([0.5, 0.8, 0.9, 0.99, 1.0]), min_size=7, max_size=7))
def test_every_backend_matches_brute_force_on_reliability_and_lexicographic_pairs(problem, ints, rates):
    k = problem.n_units
    units = np.array(ints[:k], dtype=float)
    reliability = -np.log(np.array(rates[:k]))          # rate 1: a unit that costs nothing
    for c1, c2 in ((reliability, None), (units, reliability), (reliability, units)):
        bf = brute_force(problem, c1, c2)
        for backend in ("milp", "ihs", "reach"):
            s = solve_with(backend, problem, c1, c2)
            if bf is None:
                assert s.status is Status.UNREACHABLE, (backend, s)
                continue
            assert s.status is Status.OPTIMAL, (backend, s)
            assert is_valid_plan(problem, s.units)
            assert s.objective == pytest.approx(bf[0][0], abs=1e-9)
            if c2 is not None:
                assert s.secondary_objective == pytest.approx(bf[0][1], abs=1e-9)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 2), min_size=8, max_size=8))
def test_every_backend_breaks_ties_by_the_smallest_sum_of_unit_ids(problem, ints):
    # small whole costs, so that many plans tie; the tie-break's optimum is checked against brute
    # force, and when one plan alone has it, every backend returns that plan
    c = np.array(ints[: problem.n_units], dtype=float)
    ids = tie_break_costs(problem.n_units)
    bf = brute_force(problem, c, ids)
    if bf is None:
        return
    best = [p for p in _plans(problem) if round(plan_cost(c, p), 9) == bf[0][0] and plan_cost(ids, p) == bf[0][1]]
    for backend in ILP_BACKENDS:
        s = solve_with(backend, problem, c, ids, ties=True)
        assert s.status is Status.OPTIMAL and is_valid_plan(problem, s.units), (backend, s)
        assert s.objective == pytest.approx(bf[0][0]) and plan_cost(ids, s.units) == bf[0][1], (backend, s)
        if len(best) == 1:
            assert set(s.units) == best[0], backend


def test_a_tie_break_cut_by_the_time_limit_leaves_the_optimum_proved():
    # the ids' stage only chooses among optimal trees: its time limit is no reason to doubt them
    status, proof = lexicographic(Status.OPTIMAL, "solver", Status.TIME_LIMIT, "", ties=True)
    assert status is Status.OPTIMAL and proof.endswith("ties among the optimal trees not settled (time_limit)")
    assert lexicographic(Status.OPTIMAL, "solver", Status.TIME_LIMIT, "")[0] is Status.TIME_LIMIT
    assert not second_stage_runs(Status.TIME_LIMIT, ties=True) and second_stage_runs(Status.TIME_LIMIT, ties=False)


def test_every_backend_returns_the_same_course_trees():
    need_shared("foon", "course-2021-10")
    import foon_opt
    from foon_opt.defaults import shared_dir

    ws = foon_opt.load(shared_dir() / "foon" / "course-2021-10", warn=lambda m: None)
    ctx = ws.context().prepare()
    for goal in ws.all_goals():
        gid = ctx.foon.object_id[goal]
        trees = {b: retrieve(ctx, gid, "ilp", ilp_backend=b) for b in ILP_BACKENDS}
        # the same units in the same order, to the last bit of the reliability: the same output
        assert len({(r.status, tuple(r.unit_ids), r.reliability) for r in trees.values()}) == 1, goal.label


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8),
       st.sampled_from([None, "units"]))
def test_the_reach_loop_matches_brute_force_without_lmcut(problem, ints, second):
    # LM-cut switched off (bound 0, no landmarks): every proof comes from the reachability IP,
    # and its cyclic answers from the landmark cuts and the completed plans
    import foon_opt.planning.reach_ip as reach_ip
    from foon_opt.planning.lmcut import LmCut

    c = np.array(ints[: problem.n_units], dtype=float)
    c2 = None if second is None else np.ones(problem.n_units)
    bf = brute_force(problem, c, c2)
    real = reach_ip.lmcut
    reach_ip.lmcut = lambda *a, **k: LmCut(0.0)
    try:
        s = reach_ip.solve_reach_ip(problem, c, c2)
    finally:
        reach_ip.lmcut = real
    if bf is None:
        assert s.status is Status.UNREACHABLE and s.units == []
        return
    event(s.proof)
    assert s.status is Status.OPTIMAL and s.proof and s.backend == "reach", s
    assert s.objective == pytest.approx(bf[0][0]) and is_valid_plan(problem, s.units)
    if c2 is not None:
        assert s.secondary_objective == pytest.approx(bf[0][1])
    assert s.best_bound <= s.objective + 1e-9 and s.gap == 0.0


def test_a_cyclic_answer_of_the_reach_ip_is_cut_and_the_plan_proved():
    # kitchen {0}; unit 0: 1 -> 2 and unit 1: 2 -> 1 (a cycle, cost 1 each), unit 2: 2 -> 3 (the
    # goal), units 3: 0 -> 1 and 4: 0 -> 2 (cost 10 each). The IP without ordering rows first buys
    # the cycle (3 in all); the landmark {3, 4} (the ways into it) then leads to the plan 4, 2 (11)
    import foon_opt.planning.reach_ip as reach_ip
    from foon_opt.planning.lmcut import LmCut

    p = P(4, [[1], [2], [2], [0], [0]], [[2], [1], [3], [1], [2]], [0], 3)
    real = reach_ip.lmcut
    reach_ip.lmcut = lambda *a, **k: LmCut(0.0)
    try:
        s = reach_ip.solve_reach_ip(p, [1.0, 1.0, 1.0, 10.0, 10.0])
    finally:
        reach_ip.lmcut = real
    assert s.status is Status.OPTIMAL and s.units == [4, 2] and s.objective == 11.0, s
    assert s.proof == "proved by the reachability IP" and s.n_constraints == 1, s   # one cut


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_auto_on_the_reach_side_matches_brute_force(problem, ints):
    # auto sends mid-sized tasks to the reachability IP (LM-cut's bound on the substituted task
    # first); here every task is mid-sized
    c = np.array(ints[: problem.n_units], dtype=float)
    bf = brute_force(problem, c)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(backends, "AUTO_IHS_MAX_UNITS", -1)
        s = solve_with("auto", problem, c)
    if bf is None:
        assert s.status is Status.UNREACHABLE, s
        return
    event(s.proof)
    assert s.status is Status.OPTIMAL and s.objective == pytest.approx(bf[0][0]), s
    assert s.lmcut_bound is None or s.lmcut_bound <= bf[0][0] + 1e-9
    assert is_valid_plan(problem, s.units)


# ---------------------------------------------------------------- LM-cut and landmarks
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_lmcut_is_admissible_and_its_cuts_are_landmarks(problem, ints):
    task = _reachable_task(problem)
    if task is None:
        return
    c = np.array(ints[: problem.n_units], dtype=float)
    cut = lmcut(task, task.local_costs(c))
    assert cut.complete and cut.value == pytest.approx(sum(cut.charges))
    assert cut.value <= brute_force(problem, c)[0][0] + 1e-9
    plans = _plans(problem)
    for lm in cut.landmarks:
        units = set(task.global_units(lm))
        assert all(p & units for p in plans), (lm, plans)
    facts = set(task.facts[landmark_facts(task)].tolist())
    for f in facts:                                   # Zhu-Givan facts: every plan makes them
        assert all(any(f in problem.unit_outputs[u] for u in p) for p in plans)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.data())
def test_minimal_landmark_is_missed_by_the_non_plan_and_hit_by_every_plan(problem, data):
    task = _reachable_task(problem)
    if task is None:
        return
    chosen = bytearray(data.draw(st.lists(st.integers(0, 1), min_size=task.k, max_size=task.k)))
    if reach(task, chosen)[0]:
        with pytest.raises(ValueError):
            minimal_landmark(task, chosen, [1.0] * task.k)
        return
    lm = minimal_landmark(task, chosen, [1.0] * task.k)
    assert lm and not any(chosen[u] for u in lm)
    units = set(task.global_units(lm))
    assert all(p & units for p in _plans(problem))
    L = Landmarks(task.k)
    L.add(lm)
    assert not L.unhit(greedy_hitting_set(L, [1.0] * task.k))


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems())
def test_reduction_by_units_every_plan_uses_keeps_the_optimum(problem):
    task = _reachable_task(problem)
    if task is None:
        return
    facts = landmark_facts(task)
    forced = sorted({task.achievers[f][0] for f in facts if len(task.achievers[f]) == 1})
    plans = _plans(problem)
    assert all(set(task.global_units(forced)) <= p for p in plans)
    r = reduce(task, forced)
    assert set(r.base) <= set(task.global_units(forced))
    fired, _ = run(problem.initial, problem.unit_input_lists, problem.unit_output_lists, r.base, in_order=True)
    assert fired == r.base                            # the base runs in its order from the kitchen
    if r.done:
        assert is_valid_plan(problem, r.base) and r.k == 0
        assert len(r.base) == len(brute_force(problem, np.ones(problem.n_units))[1])
    else:
        assert r.goal == r.facts.tolist().index(problem.goal) and r.k > 0


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems())
def test_the_goals_dominators_are_in_every_plan(problem):
    task = _reachable_task(problem)
    if task is None:
        return
    units, facts = goal_dominators(task)
    event(f"{len(units)} dominating units")
    plans = _plans(problem)
    assert all(set(task.global_units(units)) <= p for p in plans)
    for f in task.facts[facts].tolist():              # and every plan makes the facts
        assert all(any(f in problem.unit_outputs[u] for u in p) for p in plans)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_shortening_the_goal_keeps_every_plan_and_the_optimum(problem, ints):
    task = _reachable_task(problem)
    if task is None:
        return
    c = np.array(ints[: problem.n_units], dtype=float)
    r = shorten_goal(reduce(task, sole_achievers(task)))
    event("shortened" if r.tail else "unchanged")
    plans = _plans(problem)
    assert all(set(r.fixed) <= p for p in plans)      # every plan uses the base and the tail
    # the plans of the task left, with its base and tail, are plans; the cheapest is the optimum
    best = math.inf
    for n in range(r.k + 1):
        for s in itertools.combinations(range(r.k), n):
            mask = bytearray(r.k)
            for j in s:
                mask[j] = 1
            ok, _, fired = reach(r, mask)
            if ok or r.done:
                plan = r.plan(fired)
                assert is_valid_plan(problem, plan), (plan, r)
                best = min(best, plan_cost(c, r.fixed + r.global_units(s)))
    assert best == pytest.approx(brute_force(problem, c)[0][0])


def forked_chain(n):
    """0 in the kitchen; unit i: i -> i + 1 for i < n (the goal n), and a second way from n // 2
    to n // 2 + 2 through object n + 1 (units n and n + 1)."""
    k = n // 2
    ins = [[i] for i in range(n)] + [[k], [n + 1]]
    outs = [[i + 1] for i in range(n)] + [[n + 1], [k + 2]]
    return P(n + 2, ins, outs, [0], n)


@pytest.mark.parametrize("n", [20, 2000])
def test_a_forked_chain_leaves_only_the_fork(n):
    # the hitting-set backend was quadratic here: the half after the fork has sole makers that
    # never fire forward, and LM-cut took them one round each
    problem = forked_chain(n)
    task = local_task(problem)
    units, facts = goal_dominators(task)
    assert task.global_units(units) == list(range(n // 2)) + list(range(n // 2 + 2, n))
    r = shorten_goal(reduce(task, sorted(set(units) | set(sole_achievers(task)))))
    assert sorted(r.global_units(range(r.k))) == [n // 2, n // 2 + 1, n, n + 1]
    assert r.tail == list(range(n // 2 + 2, n)) and r.base == list(range(n // 2))
    s = solve_ihs(problem, np.ones(n + 2))
    assert s.status is Status.OPTIMAL and s.objective == n and is_valid_plan(problem, s.units)


# ---------------------------------------------------------------- hand-made cases
def test_cyclic_support_is_unreachable_for_every_backend():
    # kitchen {k}; A: p -> q, B: q -> p, C: q -> g: no plan, although each input has a producer
    p = P(4, [[1], [2], [2]], [[2], [1], [3]], [0], 3)
    for b in ILP_BACKENDS:
        s = solve_with(b, p, np.ones(3))
        assert s.status is Status.UNREACHABLE and s.units == [] and s.solver == "none"


def test_a_unit_never_supplies_its_own_input():
    # unit 0 needs 1 and makes 1 and the goal (cost 1): alone it cannot run; unit 1 makes 1 from
    # the kitchen (cost 5), unit 2 the goal (cost 3). Counting a unit's own output would give [0].
    p = P(3, [[1], [0], [0]], [[1, 2], [1], [2]], [0], 2)
    for b in ILP_BACKENDS:
        s = solve_with(b, p, [1.0, 5.0, 3.0])
        assert s.status is Status.OPTIMAL and s.units == [2] and s.objective == 3.0, b
        assert solve_with(b, p, [1.0, 1.0, 3.0]).units == [1, 0], b


def test_goal_in_the_kitchen_gives_an_empty_tree():
    p = P(2, [[0]], [[1]], [0, 1], 1)
    for b in ILP_BACKENDS:
        s = solve_with(b, p, [3.0])
        assert s.status is Status.OPTIMAL and s.units == [] and s.objective == 0.0


def test_a_shared_subtree_is_paid_once_and_needs_the_hitting_set():
    # goal 4 needs 2 and 3; each is made from 1 (unit 0, cost 3) or straight from 0 (cost 3);
    # Knuth pays the shared 1 twice (so it takes 3 + 3), the optimum shares it: 3 + 1 + 1
    p = P(5, [[0], [1], [1], [0], [0], [2, 3]], [[1], [2], [3], [2], [3], [4]], [0], 4)
    c = [3.0, 1.0, 1.0, 3.0, 3.0, 1.0]
    for b in ILP_BACKENDS:
        s = solve_with(b, p, c)
        assert s.status is Status.OPTIMAL and s.objective == 6.0 and sorted(s.units) == [0, 1, 2, 5], b
    s = solve_ihs(p, c)           # the bound is there at once; the plan comes from a hitting set
    assert s.heuristic_objective == 7.0 and s.lmcut_bound == 6.0 and s.proof == "proved by hitting set"


def test_landmark_substitution_proves_a_chain_without_any_solver():
    p = P(4, [[0], [1], [2]], [[1], [2], [3]], [0], 3)
    s = solve_ihs(p, [1.0, 2.0, 3.0])
    assert s.status is Status.OPTIMAL and s.units == [0, 1, 2] and s.solver == "none"
    assert s.proof == "proved by landmarks (units every tree uses)"


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_hand_made_optima_by_every_backend(case):
    ctx = case.context()
    for b in ILP_BACKENDS:
        res = retrieve(ctx, case.goal_id(ctx), "ilp", ilp_backend=b)
        if case.fewest_units is None:
            assert res.status is Status.UNREACHABLE and res.n_units is None
        else:
            assert res.status is Status.OPTIMAL and res.valid and res.n_units == case.fewest_units
            assert res.stats["ilp_backend"] in {"auto": ("ihs", "reach"), "milp": ("milp", "ihs")}.get(b, (b,))


# ---------------------------------------------------------------- status discipline
def _hard_uniform():
    from foon_opt.lab.synthetic import uniform_arrays

    a = uniform_arrays(1000, seed=0)
    return P(a.n_objects, a.inputs, a.outputs, a.kitchen, 98)   # needs ~200 landmarks and MIPs


def test_time_limit_carries_a_tree_a_bound_and_a_gap():
    p = _hard_uniform()
    s = solve_ihs(p, np.ones(p.n_units), limits=Limits(0.05))
    assert s.status in (Status.TIME_LIMIT, Status.OPTIMAL)
    if s.status is Status.TIME_LIMIT:
        assert s.units and is_valid_plan(p, s.units) and s.best_bound is not None and s.gap is not None
        assert 0.0 <= s.gap <= 1.0 and 0.0 <= s.best_bound <= s.objective and s.proof == ""
        assert s.gap == pytest.approx((s.objective - s.best_bound) / s.objective)


def test_a_failing_mip_is_a_solver_error_not_a_proof(monkeypatch):
    def fail(*args, **kwargs):
        return Answer(Outcome.ERROR, solver="test", message="made to fail by the test")
    for name in list(solvers.BACKENDS):
        monkeypatch.setitem(solvers.BACKENDS, name, fail)
    p = _hard_uniform()                                 # LM-cut alone does not prove it
    s = solve_ihs(p, np.ones(p.n_units))
    assert s.status is Status.SOLVER_ERROR and s.units == [] and s.proof == "" and "failed" in s.message


def test_deadline_already_spent_never_claims_optimal():
    p = _hard_uniform()
    for b in ("ihs", "reach"):
        s = solve_with(b, p, np.ones(p.n_units), limits=Deadline(1e-9))
        assert s.status in (Status.TIME_LIMIT, Status.TIME_LIMIT_NO_TREE), b
        assert math.isfinite(s.best_bound) and s.proof == "", b


def test_the_reach_ip_keeps_its_limit_with_a_tree_a_bound_and_a_gap():
    from foon_opt.lab.synthetic import uniform_arrays

    a = uniform_arrays(10000, seed=0)
    p = P(a.n_objects, a.inputs, a.outputs, a.kitchen, int(a.goals[0]))     # item 1983: 96, minutes to prove
    t0 = time.perf_counter()
    s = solve_with("reach", p, np.ones(p.n_units), limits=Limits(2.0))
    assert time.perf_counter() - t0 < 20          # ended by the deadline: without one it takes minutes
    assert s.status is Status.TIME_LIMIT and s.backend == "reach" and s.proof == ""
    assert s.units and is_valid_plan(p, s.units) and 0.0 < s.best_bound <= s.objective
    assert s.gap == pytest.approx((s.objective - s.best_bound) / s.objective)


@pytest.mark.parametrize("outcome", [Outcome.ERROR, Outcome.INFEASIBLE])
def test_a_failing_mip_in_the_reach_ip_is_a_solver_error(monkeypatch, outcome):
    # a failure, or an infeasibility claim that a known plan refutes: never a proof, never unreachable
    import foon_opt.planning.reach_ip as reach_ip
    from foon_opt.planning.lmcut import LmCut

    def fail(*args, **kwargs):
        return Answer(outcome, solver="test", message="made to fail by the test")
    for name in list(solvers.BACKENDS):
        monkeypatch.setitem(solvers.BACKENDS, name, fail)
    monkeypatch.setattr(reach_ip, "lmcut", lambda *a, **k: LmCut(0.0))       # so that the IP must run
    p = _hard_uniform()
    s = solve_with("reach", p, np.ones(p.n_units))
    assert s.status is Status.SOLVER_ERROR and s.units == [] and s.proof == "", s
    assert ("failed" if outcome is Outcome.ERROR else "reported infeasible") in s.message


def test_auto_picks_the_hitting_sets_for_small_tasks_and_the_reach_ip_for_large_ones():
    from foon_opt.lab.synthetic import uniform_arrays

    assert choose_backend(_hard_uniform()) == "ihs"
    a = uniform_arrays(10000, seed=0)
    big = P(a.n_objects, a.inputs, a.outputs, a.kitchen, int(a.goals[0]))
    assert choose_backend(big) == "reach"
    # an easy goal of the same FOON: LM-cut meets Knuth's tree, so auto needs no MIP at all
    easy = big.with_goal(int(a.goals[4]))
    s = solve_with("auto", easy, np.ones(easy.n_units))
    assert s.status is Status.OPTIMAL and s.proof == "proved by LM-cut bound" and s.solver == "none"
    assert s.backend == "reach" and s.n_units_in_model > 3000 and is_valid_plan(easy, s.units)
    assert s.lmcut_bound == s.objective


# ---------------------------------------------------------------- real data and the CLI
def test_course_goals_same_optimum_by_both_backends(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    for g in goals:
        gid = foon.object_id[g]
        a = retrieve(course10_ctx, gid, "ilp", ilp_backend="milp")
        b = retrieve(course10_ctx, gid, "ilp", ilp_backend="ihs")
        assert a.status is b.status and a.n_units == b.n_units, g.label
        if b.status is Status.OPTIMAL:
            assert b.valid and b.stats["ilp_backend"] == "ihs"
        c = retrieve(course10_ctx, gid, "ilp", ilp_backend="reach")
        assert c.status is b.status and c.n_units == b.n_units and (c.valid or not c.n_units), g.label
        r = retrieve(course10_ctx, gid, "ilp", objective="reliability-units", ilp_backend="ihs")
        m = retrieve(course10_ctx, gid, "ilp", objective="reliability-units", ilp_backend="milp")
        assert r.status is m.status and r.reliability == pytest.approx(m.reliability), g.label


def test_beef_stroganoff_needs_the_hitting_set_mip(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    gid = foon.object_id[next(g for g in goals if g.label == "beef stroganoff")]
    res = retrieve(course10_ctx, gid, "ilp")
    assert res.status is Status.OPTIMAL and res.n_units == 46 and res.valid
    assert res.stats["ilp_backend"] == "ihs" and res.stats["proof"] == "proved by hitting set"
    assert res.stats["solver"] == "HiGHS" and res.stats["lmcut_bound"] < 46


def test_cli_takes_the_backend(capsys):
    for b in ("milp", "ihs", "reach"):
        rc, out, err = run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "--ilp-backend", b)
        assert rc == 0 and "optimal" in out, err
    rc, out, err = run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "--ilp-backend", "x")
    assert rc == 2 and "--ilp-backend" in err


def test_foon_111_both_backends_agree():
    from foon_opt import load

    ws = load(need_shared("foon", "foon-111"), semantics="strict", warn=lambda m: None)
    ctx = ws.context()
    for g in ws.all_goals():
        gid = ws.foon.object_id[g]
        a = retrieve(ctx, gid, "ilp", ilp_backend="milp")
        b = retrieve(ctx, gid, "ilp", ilp_backend="ihs")
        assert a.status is b.status and a.n_units == b.n_units and (b.valid or not b.status.has_tree), g.label


def test_a_tie_in_float_reliability_is_broken_by_the_secondary():
    # three makers of object 1 tie on reliability (rate 0.5 each); float sums of the tied plans
    # differ in their last bit, and the fewest-units secondary must still pick the free maker
    p = P(6, [[3], [], [1], [], [], [], [2]], [[5], [1], [3], [1], [4], [1], [5]], [0], 5)
    c1 = -np.log(np.array([0.5, 0.5, 0.9, 0.5, 0.5, 0.5, 0.5]))
    c2 = np.array([0, 0, 0, 1, 0, 1, 0], dtype=float)
    assert brute_force(p, c1, c2)[0][1] == 0.0
    for backend in ("milp", "ihs"):
        s = solve_with(backend, p, c1, c2)
        assert s.status is Status.OPTIMAL and s.secondary_objective == 0.0 and sorted(s.units) == [0, 1, 2]


def test_a_tie_stage_whose_solver_fails_leaves_the_optimum_and_its_tree(monkeypatch):
    # cilantro-lime rice: LM-cut proves the primary with no MIP, the ids' stage needs one, which fails
    need_shared("foon", "course-2021-10")
    import foon_opt
    from foon_opt.defaults import shared_dir

    ws = foon_opt.load(shared_dir() / "foon" / "course-2021-10", warn=lambda m: None)
    ctx = ws.context().prepare()
    goal = ctx.foon.object_id[ws.goal("cilantro-lime rice")]
    best = {b: retrieve(ctx, goal, "ilp", ilp_backend=b) for b in ("ihs", "reach", "milp")}

    def fail(*args, **kwargs):
        return Answer(Outcome.ERROR, solver="test", message="made to fail by the test")
    for name in list(solvers.BACKENDS):
        monkeypatch.setitem(solvers.BACKENDS, name, fail)
    for b, ok in best.items():
        r = retrieve(ctx, goal, "ilp", ilp_backend=b)
        assert r.status is Status.OPTIMAL and r.n_units == ok.n_units == 19, b
        assert r.stats["proof"].endswith("ties among the optimal trees not settled (solver_error)"), b
        assert r.validity["course"].valid and r.stats["best_bound"] == ok.stats["best_bound"], b
