"""Optimisation core: PlanningProblem, solver-free bounds, the Imai-Fukunaga MILP.

The property tests compare against brute force over every subset of units: a subset
is a valid tree if simulating it from the kitchen (a unit's own outputs never
count for its inputs) fires every unit and makes the goal.
"""
from __future__ import annotations

import itertools
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from scipy.optimize import Bounds, LinearConstraint, milp

from foon_opt.lab.synthetic import foon_like_arrays as foon_like
from foon_opt.planning import driver as M
from foon_opt.planning.bounds import (
    backward_relevant,
    blocking_objects,
    explain_unreachable,
    forward_reachable,
    relevant_units,
)
from foon_opt.planning.knuth import cheapest_tree
from foon_opt.planning.limits import Deadline, Limits
from foon_opt.planning.model import build_model
from foon_opt.planning.plans import execution_order, is_valid_plan, plan_cost, trim_plan
from foon_opt.planning.problem import PlanningProblem
from foon_opt.planning.solvers import Outcome, solve_mip

SRC = Path(__file__).resolve().parents[1] / "src"


def P(n, ins, outs, init, goal):
    return PlanningProblem.from_lists(n, ins, outs, init, goal)


# ----------------------------------------------------------------- brute force
def _fires_all(problem, subset):
    have = problem.initial.copy()
    left = set(subset)
    progress = True
    while left and progress:
        progress = False
        for u in sorted(left):
            if have[problem.unit_inputs[u]].all():
                have[problem.unit_outputs[u]] = True
                left.discard(u)
                progress = True
    return not left and bool(have[problem.goal])


def brute_force(problem, c1, c2=None):
    """Lexicographic optimum (c1, then c2) over all unit subsets, or None."""
    best = None
    for r in range(problem.n_units + 1):
        for subset in itertools.combinations(range(problem.n_units), r):
            if _fires_all(problem, subset):
                # the primary rounded: float sums of tied costs in another order differ in the
                # last bit, and the secondary must decide between them (as the solvers' caps do)
                key = (round(sum(c1[u] for u in subset), 9),
                       sum(c2[u] for u in subset) if c2 is not None else 0.0)
                if best is None or key < best[0]:
                    best = (key, subset)
    return best


@st.composite
def small_problems(draw, max_units=8, max_objects=8):
    """Random tasks; half are "layered" (inputs mostly below the output, goal last) so
    that most of them are reachable, with self-loops and back edges for cycles."""
    n = draw(st.integers(2, max_objects))
    k = draw(st.integers(0, max_units))
    obj = st.integers(0, n - 1)
    if draw(st.booleans()):
        ins, outs = [], []
        for j in range(k):
            o = n - 1 if j == k - 1 else draw(st.integers(1, n - 1))  # someone makes the goal
            rare = draw(st.integers(0, 4)) == 0  # a self-loop or back edge, now and then
            ins.append(draw(st.lists(st.integers(0, o - 1), max_size=3))
                       + draw(st.lists(obj, max_size=1 if rare else 0)))
            outs.append([o] + draw(st.lists(st.integers(1, n - 1), max_size=1)))
        init = [0] + draw(st.lists(st.integers(0, n - 2), max_size=3))
        goal = n - 1
    else:
        ins = [draw(st.lists(obj, max_size=3)) for _ in range(k)]
        outs = [draw(st.lists(obj, max_size=2)) for _ in range(k)]
        init = draw(st.lists(obj, max_size=3))
        goal = draw(obj)
    return P(n, ins, outs, init, goal)


# ----------------------------------------------------------------- problem.py
def test_problem_normalises_and_builds_sparse_incidences():
    p = P(4, [[2, 0, 0], []], [[3, 1], [1]], [0, 2], 3)
    assert [a.tolist() for a in p.unit_inputs] == [[0, 2], []]
    assert [a.tolist() for a in p.unit_outputs] == [[1, 3], [1]]
    assert sp.issparse(p.pre) and p.pre.shape == (4, 2)
    assert p.pre.toarray().tolist() == [[1, 0], [0, 0], [1, 0], [0, 0]]
    assert p.add.toarray().tolist() == [[0, 0], [1, 1], [0, 0], [1, 0]]
    assert p.pre is p.pre  # cached
    q = p.with_goal(1)
    assert q.goal == 1 and q.pre is p.pre and forward_reachable(q) is forward_reachable(p)
    with pytest.raises(ValueError):
        P(3, [[5]], [[1]], [0], 1)
    with pytest.raises(ValueError):
        P(3, [[0]], [[1]], [0], 7)


def test_add_eff_drops_outputs_that_are_own_inputs():
    p = P(3, [[0, 1]], [[1, 2]], [0], 2)
    assert p.add.toarray()[:, 0].tolist() == [0, 1, 1]
    assert p.add_eff.toarray()[:, 0].tolist() == [0, 0, 1]


# ----------------------------------------------------------------- the hand cases
CYCLE = dict(n=4, ins=[[1], [2], [2]], outs=[[2], [1], [3]], init=[0], goal=3)  # k p q g


def test_three_unit_cycle_is_unreachable_and_the_naive_model_would_accept_it():
    p = P(**CYCLE)
    reached, usable = forward_reachable(p)
    assert not reached[3] and not usable.any()
    s = M.solve(p, np.ones(3))
    assert s.status == "unreachable" and s.units == [] and s.solver == "none"
    assert s.solve_seconds == 0.0
    assert M.solve_scipy(p, np.ones(3)).status == "unreachable"
    assert blocking_objects(p) == []
    why = explain_unreachable(p)
    assert not why.reachable and why.blockers == [] and why.cycle_objects == [1, 2]

    # The model itself (built over all units, bypassing pruning) is infeasible ...
    m = build_model(p, np.arange(3), landmarks=False)

    def feasible(rows):
        A = m.A[rows]
        res = milp(np.zeros(m.n_vars), integrality=m.integrality.astype(int),
                   bounds=Bounds(m.lb, m.ub), constraints=LinearConstraint(A, -np.inf, m.b[rows]))
        return res.status == 0

    assert not feasible(np.arange(m.n_constraints))
    # ... while "each input covered" without the ordering labels accepts A, B, C.
    blocks = m.row_blocks()
    ordering = np.r_[blocks["t_inputs"], blocks["t_achiever"]]
    naive = np.setdiff1d(np.arange(m.n_constraints), ordering)
    assert feasible(naive)


def test_shared_subtree_is_counted_once():
    # k -cut-> c; c -cook-> p; c -fry-> q; p,q -mix-> g
    p = P(5, [[0], [1], [1], [2, 3]], [[1], [2], [3], [4]], [0], 4)
    cost, order = cheapest_tree(p, np.ones(4))
    assert cost == 4.0 and sorted(order) == [0, 1, 2, 3] and is_valid_plan(p, order)
    s = M.solve(p, np.ones(4))
    assert s.status == "optimal" and s.objective == 4.0 and sorted(s.units) == [0, 1, 2, 3]
    assert is_valid_plan(p, s.units)


TWO_ROUTES = dict(n=5, ins=[[0, 1, 2], [0], [3]], outs=[[4], [3], [4]], init=[0, 1, 2], goal=4)
RATES = np.array([0.2, 0.9, 0.9])


def test_fewest_units_and_highest_reliability_disagree():
    p = P(**TWO_ROUTES)
    fewest = M.solve(p, np.ones(3))
    safest = M.solve(p, -np.log(RATES))
    assert fewest.status == safest.status == "optimal"
    assert fewest.units == [0] and safest.units == [1, 2]
    assert math.exp(-safest.objective) == pytest.approx(0.81)
    # scipy agrees, and the pure-MIP path too
    assert M.solve_scipy(p, -np.log(RATES)).units == [1, 2]
    assert M.solve(p, -np.log(RATES), use_bounds=False).units == [1, 2]


def test_lexicographic_pairs():
    # g: unit 0 (rate .2) or 1 (rate .9), both one unit; or units 2, 3 (rate .99 each)
    p = P(4, [[0], [0], [0], [1]], [[3], [3], [1], [3]], [0], 3)
    rates = np.array([0.2, 0.9, 0.99, 0.99])
    s = M.solve(p, np.ones(4), -np.log(rates))
    assert s.status == "optimal" and s.units == [1] and s.objective == 1.0
    assert s.secondary_objective == pytest.approx(-math.log(0.9))
    s2 = M.solve(p, -np.log(rates), np.ones(4))
    assert s2.status == "optimal" and s2.units == [2, 3]
    b = M.solve_scipy(p, np.ones(4), -np.log(rates))
    assert b.units == [1]


def test_goal_initially_available_gives_an_empty_tree():
    p = P(2, [[0]], [[1]], [0, 1], 1)
    for s in (M.solve(p, [1.0]), M.solve_scipy(p, [1.0])):
        assert s.status == "optimal" and s.units == [] and s.objective == 0.0
    assert cheapest_tree(p, [1.0]) == (0.0, [])
    assert relevant_units(p).size == 0


def test_unit_whose_input_equals_its_output_is_never_useful():
    # unit 0: q,k -> q (self-loop); unit 1: q -> g.  No tree.
    p = P(3, [[0, 1], [1]], [[1], [2]], [0], 2)
    assert M.solve(p, [1, 1]).status == "unreachable"
    why = explain_unreachable(p)
    assert why.self_loop_units == [0] and 1 in why.cycle_objects
    # With a real producer of q (unit 2) the self-loop is pruned and never used.
    p2 = P(3, [[0, 1], [1], [0]], [[1], [2], [1]], [0], 2)
    assert relevant_units(p2).tolist() == [1, 2]
    s = M.solve(p2, [0, 1, 1])
    assert s.status == "optimal" and s.units == [2, 1]


def test_blocking_objects_lists_missing_inputs_with_no_producer():
    # goal 4 from (0, 1) by unit 0, or from 3 by unit 1; 3 comes from 2; 1 and 2 missing
    p = P(5, [[0, 1], [3], [2]], [[4], [4], [3]], [0], 4)
    assert blocking_objects(p) == [1, 2]
    assert explain_unreachable(p).blockers == [1, 2]
    assert M.solve(p, np.ones(3)).status == "unreachable"
    assert blocking_objects(p.with_goal(0)) == []


def test_cheapest_tree_breaks_ties_on_lowest_unit_id():
    p = P(3, [[0], [0], [0]], [[2], [2], [1]], [0], 2)
    assert cheapest_tree(p, [1, 1, 0]) == (1.0, [0])
    assert cheapest_tree(p, [2, 1, 0]) == (1.0, [1])


def test_forward_backward_pruning_on_a_small_foon():
    # 0 initial; u0: 0->1, u1: 1->2 (goal), u2: 0->3 (irrelevant), u3: 5->2 (5 unreachable)
    p = P(6, [[0], [1], [0], [5]], [[1], [2], [3], [2]], [0], 2)
    reached, usable = forward_reachable(p)
    assert reached.tolist() == [True, True, True, True, False, False]
    assert usable.tolist() == [True, True, True, False]
    assert backward_relevant(p, usable).tolist() == [True, True, False, False]


def test_model_reports_sizes_timings_and_versions():
    p = P(**TWO_ROUTES)
    s = M.solve(p, np.ones(3), use_bounds=False)
    assert s.status == "optimal" and s.proof == "proved by the MIP solver" and s.solver == "HiGHS"
    assert s.solver_version and s.solver_version != "unknown"
    assert s.n_units_in_model == 3 and s.n_vars > 0 and s.n_constraints > 0
    assert s.best_bound == pytest.approx(1.0) and s.gap == 0.0
    assert s.build_seconds >= 0 and s.compile_seconds > 0 and s.solve_seconds > 0
    s = M.solve(p, np.ones(3), lp="always")
    assert s.lp_bound == pytest.approx(1.0, abs=1e-6)
    json.dumps(s.to_dict())


def test_proofs_without_a_mip():
    # Unique structure: the landmark bound proves the Knuth tree.
    p = P(3, [[0], [1]], [[1], [2]], [0], 2)
    s = M.solve(p, [1.0, 2.0])
    assert s.status == "optimal" and s.proof == "proved by landmark bound" and s.solver == "none"
    # A choice the landmarks cannot settle: the LP bound does.
    p = P(**TWO_ROUTES)
    s = M.solve(p, -np.log(RATES))
    assert s.status == "optimal" and s.proof == "proved by LP bound" and s.solver == "Clarabel"
    assert s.lp_bound == pytest.approx(s.objective, abs=1e-6)


def test_decode_rejects_zero_vectors_from_a_time_limit():
    p = P(**TWO_ROUTES)
    m = build_model(p)
    assert m.decode(np.zeros(m.n_vars)) is None
    assert m.decode(m.encode([1, 2])) == [1, 2]


# ----------------------------------------------------------------- property tests
def _costs(draw_ints, k):
    return np.array(draw_ints[:k] + [1] * (k - len(draw_ints[:k])), dtype=float)


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_milp_matches_brute_force(problem, ints):
    c = _costs(ints, problem.n_units)
    bf = brute_force(problem, c)
    s = M.solve(problem, c)
    event("unreachable" if bf is None else f"reachable, proof: {s.proof}")
    if bf is None:
        assert s.status == "unreachable" and s.units == []
        assert M.solve_scipy(problem, c).status == "unreachable"
        assert cheapest_tree(problem, c) is None
        return
    opt = bf[0][0]
    assert s.status == "optimal", s
    assert s.objective == pytest.approx(opt) and is_valid_plan(problem, s.units)
    assert plan_cost(c, s.units) == pytest.approx(s.objective)
    sp_ = M.solve_scipy(problem, c)
    assert sp_.status == "optimal" and sp_.objective == pytest.approx(opt)
    assert is_valid_plan(problem, sp_.units)
    mip = M.solve(problem, c, use_bounds=False, lp="always")
    assert mip.status == "optimal" and mip.objective == pytest.approx(opt)
    assert is_valid_plan(problem, mip.units)
    if mip.lp_bound is not None:
        assert mip.lp_bound <= opt + 1e-6
    ub = cheapest_tree(problem, c)
    assert ub is not None and is_valid_plan(problem, ub[1]) and ub[0] >= opt - 1e-9
    assert ub[0] == pytest.approx(plan_cost(c, ub[1]))
    if problem.initial[problem.goal]:
        assert s.units == [] and s.proof == "goal initially available"
        return
    # every valid tree (trimmed to the units the goal needs) is feasible in the model:
    # pruning, landmarks and the WLOG row cut no plan off.
    model = build_model(problem)
    for r in range(problem.n_units + 1):
        for subset in itertools.combinations(range(problem.n_units), r):
            if _fires_all(problem, subset):
                order = trim_plan(problem, execution_order(problem, subset))
                z = model.encode(order)
                assert np.all(model.A @ z <= model.b + 1e-9)
                assert np.all(z >= model.lb - 1e-9) and np.all(z <= model.ub + 1e-9)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(max_units=7), st.lists(st.integers(0, 3), min_size=7, max_size=7),
       st.lists(st.sampled_from([0.5, 0.8, 0.9, 0.99]), min_size=7, max_size=7))
def test_lexicographic_and_reliability_match_brute_force(problem, ints, rates):
    k = problem.n_units
    c1 = _costs(ints, k)
    c2 = -np.log(np.array(rates[:k]))
    bf = brute_force(problem, c1, c2)
    s = M.solve(problem, c1, c2)
    event("unreachable" if bf is None else f"reachable, proof: {s.proof}")
    if bf is None:
        assert s.status == "unreachable"
        return
    (v1, v2), _ = bf
    assert s.status == "optimal" and is_valid_plan(problem, s.units)
    assert s.objective == pytest.approx(v1)
    assert s.secondary_objective == pytest.approx(v2, abs=1e-6)
    b = M.solve_scipy(problem, c1, c2)
    assert b.status == "optimal" and b.secondary_objective == pytest.approx(v2, abs=1e-6)
    rel = M.solve(problem, c2)
    assert rel.objective == pytest.approx(brute_force(problem, c2)[0][0], abs=1e-6)


@settings(max_examples=80, deadline=None)
@given(small_problems(max_units=10, max_objects=10))
def test_forward_reachable_matches_a_naive_fixpoint(problem):
    have = problem.initial.copy()
    changed = True
    while changed:
        changed = False
        for u in range(problem.n_units):
            if have[problem.unit_inputs[u]].all() and not have[problem.unit_outputs[u]].all():
                have[problem.unit_outputs[u]] = True
                changed = True
    reached, usable = forward_reachable(problem)
    assert reached.tolist() == have.tolist()
    assert usable.tolist() == [bool(have[a].all()) for a in problem.unit_inputs]


# ----------------------------------------------------------------- stdout hygiene
def test_json_printed_after_a_solve_is_not_corrupted():
    code = (
        "import json\n"
        "from foon_opt.planning.problem import PlanningProblem\n"
        "from foon_opt.planning.driver import solve\n"
        "p = PlanningProblem.from_lists(5, [[0,1,2],[0],[3]], [[4],[3],[4]], [0,1,2], 4)\n"
        "s = solve(p, [5.0, 1.0, 1.0], use_bounds=False, lp='always')\n"
        "print(json.dumps({'status': s.status, 'units': s.units}))\n"
    )
    env = dict(os.environ, PYTHONPATH=str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == {"status": "optimal", "units": [1, 2]}
    assert "HiGHS" not in out.stdout


# ----------------------------------------------------------------- FOON-shaped scale
def test_hundred_thousand_unit_foon_prunes_in_linear_time():
    ins, outs, n, kit, goals = foon_like(100_000, seed=3)
    t0 = time.perf_counter()
    p = PlanningProblem.from_lists(n, ins, outs, kit, int(goals[-1]))
    t1 = time.perf_counter()
    reached, usable = forward_reachable(p)
    t2 = time.perf_counter()
    sizes = [relevant_units(p.with_goal(int(g))).size for g in goals[-25:]]
    t3 = time.perf_counter()
    assert reached.sum() > 90_000 and usable.sum() > 90_000
    assert min(sizes) > 0
    # generous bounds (measured ~0.2 s, ~0.05 s, ~10 ms on the dev machine)
    assert t1 - t0 < 5 and t2 - t1 < 2 and t3 - t2 < 2, (t1 - t0, t2 - t1, t3 - t2)
    t4 = time.perf_counter()
    for g in goals[-5:]:
        q = p.with_goal(int(g))
        s = M.solve(q, np.ones(p.n_units))
        assert s.status == "optimal" and is_valid_plan(q, s.units)
    assert time.perf_counter() - t4 < 10


def test_twenty_five_goals_quickly():
    ins, outs, n, kit, goals = foon_like(3000, seed=1, share=0.05)
    p = PlanningProblem.from_lists(n, ins, outs, kit, int(goals[0]))
    M.solve(p, np.ones(p.n_units))  # imports and HiGHS start-up out of the timing
    t0 = time.perf_counter()
    for g in goals[:25]:
        q = p.with_goal(int(g))
        s = M.solve(q, np.ones(p.n_units))
        assert s.status == "optimal" and is_valid_plan(q, s.units)
        ref = M.solve_scipy(q, np.ones(p.n_units))
        assert ref.objective == pytest.approx(s.objective)
    assert time.perf_counter() - t0 < 10


def test_time_limit_never_claims_optimal_and_keeps_an_executable_tree():
    ins, outs, n, kit, goals = foon_like(6000, seed=5, recipe=2000, share=0.3, alt=0.3)
    p = PlanningProblem.from_lists(n, ins, outs, kit, int(goals[1]))
    units = relevant_units(p)
    assert units.size > 1000
    c = np.ones(p.n_units)
    s = M.solve(p, c, limits=Limits(0.05), use_bounds=False)
    assert s.status in ("time_limit", "optimal")
    assert is_valid_plan(p, s.units)
    if s.status == "optimal":
        assert s.proof == "proved by the MIP solver"
    else:
        assert s.proof == "" and s.source in ("milp", "cheapest_tree")
    model = build_model(p, units)
    ans = solve_mip(model.A, model.b, model.objective_vector(c), model.lb, model.ub, model.integrality,
                    Deadline(1e-3))
    assert ans.outcome in (Outcome.LIMIT, Outcome.OPTIMAL)
    plan = model.decode(ans.x) if ans.x is not None else None
    if plan is not None:
        assert is_valid_plan(p, plan)
