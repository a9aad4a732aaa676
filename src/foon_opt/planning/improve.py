"""Incumbent improvement: local search over a valid plan, one unit replaced at a time.

The move: take unit ``u`` out of the plan, make every other unit of the plan free, forbid
``u``, and let Knuth's cheapest tree complete the rest to the goal (:func:`repair_tree`, a
Knuth search that stops at the goal and touches only what it settles); the plan's units and
the new tree, simulated and trimmed (:func:`~.plans.trim_plan`), replace the plan when they
cost less. Units are tried dearest first (then by id); after an improvement the sweep goes on
from the next unit. When a whole sweep improves nothing, pairs of units are replaced the same
way (the first pair that improves goes back to single units); the search stops when no pair
improves either, or the time is up. Only valid plans are ever kept: the result is an upper
bound like the plan it started from and proves nothing on its own.

Measured on the uniform synthetic FOONs (fewest units, a loaded 2-core machine): at 1e4 units
Knuth's tree of item 1983 (117 units) goes down to 100 in 5 s; at 1e5 units (0.4 s a move)
item 21687 goes from 96 to 79 in 30 s, item 23355 from 55 to 34 in 22 s.
"""
from __future__ import annotations

import heapq
import itertools

import numpy as np

from .limits import Deadline
from .plans import execution_order, is_valid_plan, plan_cost, trim_plan
from .problem import PlanningProblem
from .task import LocalTask, local_task

__all__ = ["improve_plan", "repair_tree"]


def repair_tree(task: LocalTask, cost: list[float], free, banned=(), lens: list[int] | None = None
                ) -> list[int] | None:
    """Knuth's cheapest tree on a local task with the units of ``free`` at no cost and the
    units of ``banned`` left out: the local units of the tree (``free`` ones included), or None.
    ``lens`` (the number of preconditions per unit) saves recounting them on every call.

    Unlike :func:`~.knuth.cheapest_tree` it touches only the facts it settles (it stops at the
    goal), so a repair near a plan is cheap on a large task. Ties break on the unit id.

    Examples
    --------
    >>> # goal 3 needs 1 and 2; unit 0 makes 1, unit 1 makes 2 from 1, unit 2 makes 2, unit 3 the goal
    >>> t = local_task(PlanningProblem.from_lists(4, [[0], [1], [0], [1, 2]], [[1], [2], [2], [3]], [0], 3))
    >>> repair_tree(t, [1, 1, 1.8, 1], bytearray(4)), repair_tree(t, [1, 1, 1.8, 1], bytearray([1, 0, 0, 1]), {2})
    ([0, 2, 3], [0, 1, 3])
    """
    pre, eff, cons, goal = task.pre, task.eff, task.consumers, task.goal
    inf = float("inf")
    # flat lists, not dicts: a repair on uniform 1e5 visits about 150,000 consumers
    settled = bytearray(task.m + 1)
    pred = [-1] * (task.m + 1)
    need = list(lens) if lens is not None else [len(p) for p in pre]
    acc = [0.0] * task.k
    best_v, best_u = [inf] * (task.m + 1), [-1] * (task.m + 1)
    heap: list[tuple[float, int, int]] = [(0.0, -1, task.init)]
    pop, push = heapq.heappop, heapq.heappush
    while heap:
        val, u, f = pop(heap)
        if settled[f]:
            continue
        settled[f] = 1
        pred[f] = u
        if f == goal:
            break
        for a in cons[f]:
            if a in banned:
                continue
            need[a] -= 1
            acc[a] += val
            if need[a] == 0:
                v = acc[a] + (0.0 if free[a] else cost[a])
                for e in eff[a]:
                    if not settled[e] and (v < best_v[e] or (v == best_v[e] and a < best_u[e])):
                        best_v[e], best_u[e] = v, a
                        push(heap, (v, a, e))
    if not settled[goal]:
        return None
    units: set[int] = set()
    stack = [goal]
    seen = {goal}
    while stack:
        u = pred[stack.pop()]
        if u < 0 or u in units:
            continue
        units.add(u)
        for f in pre[u]:
            if f not in seen:
                seen.add(f)
                stack.append(f)
    return sorted(units)


def improve_plan(problem: PlanningProblem, costs, plan: list[int], allowed=None,
                 deadline: Deadline | None = None, admissible=None) -> list[int]:
    """A plan at most as dear as ``plan``, by replacing one unit at a time (see the module).

    Parameters
    ----------
    problem : PlanningProblem
        Its goal must not be initial.
    costs : array_like
        Nonnegative cost per (global) unit.
    plan : list of int
        A valid plan (global ids, an execution order).
    allowed : numpy.ndarray, optional
        Unit ids (or a ``bool[n_units]`` mask) the new trees may use; default: the relevant
        units. The plan's own units are always allowed.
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
    if not plan or (deadline is not None and deadline.expired()):
        return list(plan)
    if allowed is not None:
        allowed = np.asarray(allowed)
        ids = np.flatnonzero(allowed) if allowed.dtype == bool else allowed.astype(np.int64)
        ids = np.union1d(ids, np.asarray(plan, dtype=np.int64))
    else:
        ids = None
    task = local_task(problem, ids)
    where = {int(g): j for j, g in enumerate(task.units.tolist())}
    local_cost = task.local_costs(c)
    lens = [len(p) for p in task.pre]
    best, value = list(plan), plan_cost(c, plan)

    def attempt(out: tuple[int, ...]) -> bool:
        """Replace the units ``out``: True (and ``best`` changed) when that is cheaper."""
        nonlocal best, value
        rest = [v for v in best if v not in out]
        free = bytearray(task.k)
        for v in rest:
            free[where[v]] = 1
        tree = repair_tree(task, local_cost, free, {where[v] for v in out}, lens)
        if tree is None:
            return False
        mine = set(rest)
        seq = execution_order(problem, rest + [g for g in task.global_units(tree) if g not in mine])
        if seq is None:
            return False
        cand = trim_plan(problem, seq)
        cv = plan_cost(c, cand)
        if cv < value - 1e-12 and is_valid_plan(problem, cand) and (admissible is None or admissible(cand)):
            best, value = cand, cv
            return True
        return False

    def expired() -> bool:
        return deadline is not None and deadline.expired()

    while not expired():
        # one unit at a time, dearest first, until a whole sweep improves nothing
        i = since = 0
        while since < len(best) and not expired():
            order = sorted(best, key=lambda u: (-c[u], u))
            u = order[i % len(order)]
            i, since = i + 1, since + 1
            if attempt((u,)):
                since, i = 0, order.index(u)     # go on from the unit after u in the new order
        # then pairs, first improvement back to single units
        order = sorted(best, key=lambda u: (-c[u], u))
        if not any(attempt(pair) for pair in itertools.combinations(order, 2) if not expired()):
            break
    return best
