"""The algorithms behind ``--method ilp``, and the rule that picks one (``auto``).

``milp``
    the staged first-achiever MIP of :mod:`.driver` (bounds, Clarabel LP, HiGHS);
``ihs``
    implicit hitting sets over LM-cut landmarks (:mod:`.ihs`);
``reach``
    the reachability IP, its cycles cut by landmarks (:mod:`.reach_ip`): the fastest proofs
    measured on the hard uniform 1e4 goals, but none under a minute, so ``auto`` leaves it;
``auto``
    ``ihs``, except for pruned tasks of more than :data:`AUTO_IHS_MAX_UNITS` and at most
    :data:`AUTO_MILP_MAX_UNITS` units, which go to ``milp`` with the LM-cut bound computed first
    (at most :data:`AUTO_LMCUT_SHARE` of the time left, on what the linear landmark
    substitutions of :func:`~.dominators.substitute_forced` leave, plus the cost of the units
    they took; when it meets Knuth's tree no MIP is solved): on the hard uniform synthetic FOONs at
    1e4 units (9,424 relevant) HiGHS's branch and bound raises the bound faster than new
    landmarks do, while the landmark loop wins on every smaller task measured (FOON-shaped data,
    uniform 1e3: experiments/bench_hard.py, results/hard.md); from 1e5 units HiGHS gives no bound
    in a minute while LM-cut does.

Every answer is a :class:`~.driver.Solution` under the same status rules.
"""
from __future__ import annotations

import math
import time

import numpy as np

from .bounds import backward_relevant, forward_reachable
from .knuth import cheapest_tree
from .dominators import substitute_forced
from .driver import Query, Solution
from .forced import solve_forced
from .ihs import solve_ihs
from .reach_ip import solve_reach_ip
from .limits import Deadline, Limits
from .lmcut import lmcut
from .plans import is_valid_plan, plan_cost
from .problem import PlanningProblem
from .proof import closes, gap, is_integral
from .status import Status
from .task import local_task

__all__ = ["ILP_BACKENDS", "AUTO_IHS_MAX_UNITS", "AUTO_MILP_MAX_UNITS", "AUTO_LMCUT_SHARE", "choose_backend",
           "solve_with"]

ILP_BACKENDS = ("auto", "milp", "ihs", "reach")
#: Pruned tasks up to this many units go to the hitting-set loop under ``auto`` (measured:
#: uniform 1e3, 959 units, IHS 5-60x faster than the MIP; uniform 1e4, 9,424 units, the MIP
#: ahead on the three hard goals).
AUTO_IHS_MAX_UNITS = 3000
#: Above this many units HiGHS does not finish its root LP in a minute (uniform 1e5: 94,275 units,
#: no bound but the landmark bound of 1 after 60 s), so ``auto`` goes back to LM-cut and the
#: hitting sets, which always carry a bound.
AUTO_MILP_MAX_UNITS = 30000
#: The share of the time left that LM-cut may take before the MIP under ``auto``.
AUTO_LMCUT_SHARE = 0.3


def choose_backend(problem: PlanningProblem) -> str:
    """``"ihs"`` or ``"milp"``: what ``auto`` runs for this goal.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> choose_backend(p)
    'ihs'
    """
    reached, usable = forward_reachable(problem)
    if problem.initial[problem.goal] or not reached[problem.goal]:
        return "ihs"
    n = int(backward_relevant(problem, usable).sum())
    return "milp" if AUTO_IHS_MAX_UNITS < n <= AUTO_MILP_MAX_UNITS else "ihs"


def _milp_with_lmcut(problem: PlanningProblem, c, c2, deadline: Deadline) -> Solution:
    """The MIP, with LM-cut's bound as a floor under the solver's (and a proof of its own)."""
    reached, usable = forward_reachable(problem)
    value, integral = None, False
    t0 = time.perf_counter()
    if reached[problem.goal] and not problem.initial[problem.goal]:
        left = deadline.remaining()
        sub = deadline if left is None else Deadline(AUTO_LMCUT_SHARE * left, deadline.mip_gap)
        units = np.flatnonzero(backward_relevant(problem, usable))
        # LM-cut on what the linear substitutions leave (the units every plan uses, at their
        # cost): on a forked chain of 10,000 units the MIP took 82 s that this bound saves
        task = substitute_forced(local_task(problem, units))
        value = plan_cost(c, task.fixed) + (lmcut(task, task.local_costs(c), sub).value if not task.done else 0.0)
        integral = is_integral(np.asarray(c, dtype=float)[units])
        knuth = cheapest_tree(problem, c, allowed=units)
        if c2 is None and knuth is not None and closes(knuth[0], value, integral) \
                and is_valid_plan(problem, knuth[1]):
            return Solution(Status.OPTIMAL, knuth[1], knuth[0], value, 0.0, None, None, "proved by LM-cut bound",
                            "cheapest_tree", knuth[0], n_units_in_model=int(units.size),
                            compile_seconds=time.perf_counter() - t0, backend="milp", lmcut_bound=value,
                            message="LM-cut meets Knuth's cheapest tree; no MIP needed")
    lm_seconds = time.perf_counter() - t0
    sol = Query(problem, deadline).solve(c, c2)
    sol.backend, sol.lmcut_bound = "milp", value
    sol.compile_seconds += lm_seconds
    if value is None or not math.isfinite(value) or sol.objective is None:
        return sol
    if sol.best_bound is None or value > sol.best_bound:
        sol.best_bound = value
        if sol.status in (Status.TIME_LIMIT, Status.FEASIBLE) and c2 is None and \
                closes(sol.objective, value, integral):
            sol.status, sol.proof = Status.OPTIMAL, "proved by LM-cut bound"
        sol.gap = 0.0 if sol.status is Status.OPTIMAL else gap(sol.objective, sol.best_bound)
    return sol


def solve_with(backend: str, problem: PlanningProblem, costs, secondary=None,
               limits: Limits | Deadline | None = None) -> Solution:
    """Solve one query with the named algorithm (``auto``, ``milp``, ``ihs`` or ``reach``).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> [solve_with(b, p, [5, 1, 1]).units for b in ILP_BACKENDS]
    [[1, 2], [1, 2], [1, 2], [1, 2]]
    """
    if backend not in ILP_BACKENDS:
        raise ValueError(f"unknown ILP backend {backend!r}; choose from {', '.join(ILP_BACKENDS)}")
    deadline = limits if isinstance(limits, Deadline) else (limits or Limits()).start()
    if backend != "milp":                # the units every plan uses may make the goal alone
        sol = solve_forced(problem, costs, secondary)
        if sol is not None:
            if backend == "reach":      # the same shortcut opens the reach backend (no solver ran)
                sol.backend = "reach"
            return sol
    if backend == "auto":
        backend = choose_backend(problem)
        if backend == "milp":
            return _milp_with_lmcut(problem, costs, secondary, deadline)
    if backend == "ihs":
        return solve_ihs(problem, costs, secondary, deadline)
    if backend == "reach":
        return solve_reach_ip(problem, costs, secondary, deadline)
    return Query(problem, deadline).solve(costs, secondary)
