"""The closed forced units of planning/forced.py: the ILP's answer without a search.

Against brute force on random small tasks (the shortcut, when it answers, is an optimal plan
and every plan contains its units); against the hitting-set loop it stands in for (the same
plan, order, proof and bound, the shortcut switched off); hand-made cases (a chain, a cycle of
sole makers, a second maker, a unit needing its own output, zero costs).
"""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from test_milp_core import _fires_all, brute_force, small_problems

from foon_opt.planning import backends
from foon_opt.planning.backends import solve_with
from foon_opt.planning.forced import FORCED_PROOF, closed_forced_units, forced_order, solve_forced
from foon_opt.planning.ihs import solve_ihs
from foon_opt.planning.plans import is_valid_plan
from foon_opt.planning.problem import PlanningProblem
from foon_opt.planning.status import Status


def P(n, ins, outs, init, goal):
    return PlanningProblem.from_lists(n, ins, outs, init, goal)


def chain(n):
    """0 in the kitchen; unit i: i -> i + 1; the goal n."""
    return P(n + 1, [[i] for i in range(n)], [[i + 1] for i in range(n)], [0], n)


@settings(max_examples=300, deadline=None)
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_an_answer_is_optimal_and_its_units_are_in_every_plan(problem, ints):
    c = np.array(ints[: problem.n_units], dtype=float)
    sol = solve_forced(problem, c)
    best = brute_force(problem, c)
    event("answered" if sol is not None else "left to the search")
    if sol is None:                 # only when some needed object has no maker or several, or a cycle
        closed = closed_forced_units(problem)
        assert closed is None or forced_order(problem, *closed) is None
        return
    assert sol.status is Status.OPTIMAL and sol.proof == FORCED_PROOF
    assert best is not None and is_valid_plan(problem, sol.units)
    assert sol.objective == pytest.approx(best[0][0]) and sol.best_bound == pytest.approx(sol.objective)
    plans = [set(s) for r in range(problem.n_units + 1)
             for s in itertools.combinations(range(problem.n_units), r) if _fires_all(problem, s)]
    assert all(set(sol.units) <= p for p in plans)


@settings(max_examples=300, deadline=None)
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8),
       st.lists(st.integers(0, 3), min_size=8, max_size=8))
def test_the_shortcut_gives_what_the_hitting_set_loop_gave(problem, ints, more):
    c = np.array(ints[: problem.n_units], dtype=float)
    c2 = np.array(more[: problem.n_units], dtype=float)
    for secondary in (None, c2):
        fast = solve_forced(problem, c, secondary)
        if fast is None:
            continue
        slow = solve_ihs(problem, c, secondary)
        assert (fast.status, fast.units, fast.objective, fast.best_bound, fast.proof, fast.source,
                fast.secondary_objective, fast.heuristic_objective, fast.n_units_in_model) == \
               (slow.status, slow.units, slow.objective, slow.best_bound, slow.proof, slow.source,
                slow.secondary_objective, slow.heuristic_objective, slow.n_units_in_model)


def test_a_chain_is_every_unit_in_order_without_a_search(monkeypatch):
    p = chain(50)
    monkeypatch.setattr(backends, "choose_backend", lambda *_: pytest.fail("no search for a closed chain"))
    sol = solve_with("auto", p, np.ones(50))
    assert sol.units == list(range(50)) and sol.status is Status.OPTIMAL and sol.objective == 50
    assert sol.backend == "ihs" and sol.solver == "none"


def test_a_second_maker_leaves_the_decision_to_the_search():
    # 0 -> 1 -> 2 (goal), and unit 2: 0 -> 1 as well
    p = P(3, [[0], [1], [0]], [[1], [2], [1]], [0], 2)
    assert closed_forced_units(p) is None and solve_forced(p, [1, 1, 1]) is None
    assert solve_with("auto", p, [5, 1, 1]).units == [2, 1]


def test_sole_makers_in_a_cycle_do_not_run_and_the_search_proves_unreachable():
    # 1 <- unit 0 (needs 2), 2 <- unit 1 (needs 1), goal 3 <- unit 2 (needs 1); 0 in the kitchen
    p = P(4, [[2], [1], [1]], [[1], [2], [3]], [0], 3)
    units, objects = closed_forced_units(p)
    assert units.tolist() == [0, 1, 2] and forced_order(p, units, objects) is None
    assert solve_forced(p, [1, 1, 1]) is None
    assert solve_with("auto", p, [1, 1, 1]).status is Status.UNREACHABLE


def test_a_unit_that_needs_its_own_output_is_no_maker_of_it():
    # unit 0: 1 -> 1 (needs what it makes) ; unit 1: 0 -> 1 ; unit 2: 1 -> 2 (goal)
    p = P(3, [[1], [0], [1]], [[1], [1], [2]], [0], 2)
    sol = solve_forced(p, [1, 1, 1])
    assert sol.units == [1, 2] and sol.objective == 2


def test_nothing_to_do_for_a_goal_in_the_kitchen_or_without_a_maker():
    assert solve_forced(P(2, [[0]], [[1]], [0, 1], 1), [1]) is None
    assert solve_forced(P(3, [[0]], [[1]], [0], 2), [1]) is None


def test_zero_costs_and_shared_inputs():
    # goal 3 needs 1 and 2; unit 0 makes 1 and 2 from 0; unit 1 makes 3 (zero cost)
    p = P(4, [[0], [1, 2]], [[1, 2], [3]], [0], 3)
    sol = solve_forced(p, [2.5, 0.0])
    assert sol.units == [0, 1] and sol.objective == 2.5 and sol.best_bound == 2.5
