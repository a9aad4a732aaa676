"""Incumbent improvement: local search over a valid plan, one unit replaced at a time.

The move: take unit ``u`` out of the plan, make every other unit of the plan free, forbid
``u``, and let Knuth's cheapest tree (:func:`~.knuth.cheapest_tree`) complete the rest to the
goal; the plan's units and the new tree, simulated and trimmed (:func:`~.plans.trim_plan`),
replace the plan when they cost less. Units are tried dearest first (then by id); after an
improvement the sweep goes on from the next unit, and it stops when a whole sweep improves
nothing or the time is up. Only valid plans are ever kept, so the result is an upper bound
like the plan it started from; it proves nothing on its own.

Measured on the uniform synthetic FOONs (fewest units): at 1e4 units Knuth's tree of item 1983
(117 units) goes down to 100 in 9 s (30 ms a move); at 1e5 units item 20853 goes from 102 to
96 in 60 s (0.25 s a move).
"""
from __future__ import annotations

import numpy as np

from .knuth import cheapest_tree
from .limits import Deadline
from .plans import execution_order, is_valid_plan, plan_cost, trim_plan
from .problem import PlanningProblem

__all__ = ["improve_plan"]


def improve_plan(problem: PlanningProblem, costs, plan: list[int], allowed=None,
                 deadline: Deadline | None = None, admissible=None) -> list[int]:
    """A plan at most as dear as ``plan``, by replacing one unit at a time (see the module).

    Parameters
    ----------
    problem : PlanningProblem
    costs : array_like
        Nonnegative cost per (global) unit.
    plan : list of int
        A valid plan (global ids, an execution order).
    allowed : numpy.ndarray, optional
        ``bool[n_units]`` or unit ids the new trees may use (default: all).
    deadline : Deadline, optional
        Checked before every move.
    admissible : callable, optional
        ``admissible(plan) -> bool``: a candidate must pass it too (e.g. a cost cap).

    Returns
    -------
    list of int
        A valid plan in execution order (``plan`` itself when nothing improved).

    Examples
    --------
    >>> from foon_opt.planning.knuth import cheapest_tree
    >>> # goal 3 needs 1 and 2; 2 from 1 (unit 1, cost 1) or from the kitchen (unit 2, cost 1.8):
    >>> # Knuth counts unit 0 (making 1) twice and takes unit 2
    >>> p = PlanningProblem.from_lists(4, [[0], [1], [0], [1, 2]], [[1], [2], [2], [3]], [0], 3)
    >>> c = [1, 1, 1.8, 1]
    >>> cheapest_tree(p, c)
    (3.8, [0, 2, 3])
    >>> improve_plan(p, c, [0, 2, 3])
    [0, 1, 3]
    """
    c = np.asarray(costs, dtype=float)
    n = problem.n_units
    if allowed is None:
        mask = np.ones(n, dtype=bool)
    else:
        allowed = np.asarray(allowed)
        mask = allowed.astype(bool) if allowed.dtype == bool else np.zeros(n, dtype=bool)
        if allowed.dtype != bool:
            mask[allowed.astype(np.int64)] = True
    best, value = list(plan), plan_cost(c, plan)
    i = since = 0
    while best and since < len(best):
        if deadline is not None and deadline.expired():
            break
        order = sorted(best, key=lambda u: (-c[u], u))
        u = order[i % len(order)]
        i += 1
        since += 1
        rest = [v for v in best if v != u]
        free = c.copy()
        free[rest] = 0.0
        mask[u] = False
        found = cheapest_tree(problem, free, allowed=mask)
        mask[u] = True
        if found is None:
            continue
        seq = execution_order(problem, rest + [v for v in found[1] if v not in set(rest)])
        if seq is None:
            continue
        cand = trim_plan(problem, seq)
        cv = plan_cost(c, cand)
        if cv < value - 1e-12 and is_valid_plan(problem, cand) and (admissible is None or admissible(cand)):
            best, value, since = cand, cv, 0
            i = order.index(u)          # go on from the unit after u in the new order
    return best
