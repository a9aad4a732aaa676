"""The reachability LP bound and local search on incumbents, against brute force.

The LP bound must never pass the optimum (a proof rests on it), and its duals must give the
same bound the solver reports; local search must keep a valid plan that is never dearer. The
large-task start of the hitting-set backend (LP, LP-guided Knuth, local search) is switched on
for small tasks and checked against brute force like every backend.
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_milp_core import brute_force, small_problems

from foon_opt import Status
from foon_opt.planning import ihs
from foon_opt.planning.improve import improve_plan
from foon_opt.planning.knuth import cheapest_tree
from foon_opt.planning.plans import is_valid_plan, plan_cost
from foon_opt.planning.problem import PlanningProblem
from foon_opt.planning.relaxation import dual_bound, reachability_lp
from foon_opt.planning.task import local_task


def _solvable(problem, ints):
    """The costs and the brute-force optimum, or None for a trivial or unreachable goal."""
    c = np.array(ints[: problem.n_units], dtype=float)
    return c, None if problem.initial[problem.goal] else brute_force(problem, c)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_lp_bound_below_and_local_search_above_the_optimum(problem, ints):
    """The LP never passes the optimum; local search keeps a valid plan, never dearer."""
    c, bf = _solvable(problem, ints)
    if bf is None:
        return
    task = local_task(problem)
    bound, x = reachability_lp(task, task.local_costs(c))
    assert bound is not None and x is not None and x.shape == (task.k,)
    assert 0.0 <= bound <= bf[0][0] + 1e-7
    start = cheapest_tree(problem, c)[1]
    better = improve_plan(problem, c, start)
    assert is_valid_plan(problem, better)
    assert bf[0][0] - 1e-9 <= plan_cost(c, better) <= plan_cost(c, start) + 1e-9


def test_the_lp_bound_meets_a_chain_with_a_shared_input():
    # goal 3 needs 1 and 2, both made from 1's maker: unit 0 (0 -> 1), unit 1 (1 -> 2), unit 2 (1, 2 -> 3)
    p = PlanningProblem.from_lists(4, [[0], [1], [1, 2]], [[1], [2], [3]], [0], 3)
    t = local_task(p)
    bound, x = reachability_lp(t, t.local_costs([1, 1, 1]))
    assert bound == pytest.approx(3.0) and (x > 0.5).tolist() == [True, True, True]


def test_dual_bound_is_weak_duality_for_any_duals():
    A = sp.csr_matrix([[-1.0, -1.0], [1.0, -1.0]])    # z0 + z1 >= 1, z0 <= z1
    b, c, lb, ub = np.array([-1.0, 0.0]), np.array([1.0, 3.0]), np.zeros(2), np.ones(2)
    # the LP optimum is z = (0.5, 0.5), cost 2: no duals may give more
    for y in ([-2.0, -1.0], [0.0, 0.0], [-1.0, 0.0], [5.0, -3.0]):
        assert dual_bound(A, b, c, lb, ub, np.array(y)) <= 2.0 + 1e-12
    assert dual_bound(A, b, c, lb, ub, np.array([-2.0, -1.0])) == pytest.approx(2.0)


def test_local_search_undoes_a_double_count_of_knuth():
    p = PlanningProblem.from_lists(4, [[0], [1], [0], [1, 2]], [[1], [2], [2], [3]], [0], 3)
    c = [1, 1, 1.8, 1]
    assert improve_plan(p, c, [0, 2, 3]) == [0, 1, 3]
    assert improve_plan(p, c, [0, 2, 3], allowed=np.array([0, 2, 3])) == [0, 2, 3]   # unit 1 not allowed


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.lists(st.integers(0, 4), min_size=8, max_size=8))
def test_the_large_task_start_of_ihs_matches_brute_force(monkeypatch_module, problem, ints):
    c = np.array(ints[: problem.n_units], dtype=float)
    bf = brute_force(problem, c)
    s = ihs.solve_ihs(problem, c)
    if bf is None:
        assert s.status is Status.UNREACHABLE
        return
    assert s.status is Status.OPTIMAL and s.objective == pytest.approx(bf[0][0])
    assert is_valid_plan(problem, s.units) and s.best_bound <= s.objective + 1e-9


@pytest.fixture(scope="module")
def monkeypatch_module():
    """Every task counts as large: the LP, the guided tree and local search always run."""
    mp = pytest.MonkeyPatch()
    mp.setattr(ihs, "EARLY_EXACT_UNITS", 0)
    yield mp
    mp.undo()
