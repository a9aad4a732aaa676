"""The units every plan uses, read backwards from the goal in one pass; when they are closed,
they are the optimal plan and no search is needed.

An object every plan needs (the goal, and every input not at hand of a unit every plan uses)
that exactly one unit can make (as a first achiever: ``add_eff``) makes that unit one every
plan uses. When every object reached this way has exactly one maker, the units found are
*closed*: each needs only objects at hand or made by one of them. If they can run from the
kitchen, they are a plan; every plan contains them, so with nonnegative costs no plan is
cheaper: the plan is optimal, proved by these action landmarks alone (Imai and Fukunaga's
landmark substitution, taken to its end). On a chain this is every unit, found without the
forward fixpoint, the relevance pass, Knuth's tree or any model.

The closure is a breadth-first search in C (:func:`scipy.sparse.csgraph.breadth_first_order`)
over the goal-independent graph "object -> the inputs of its only maker" (built once per
problem, in numpy). Only the firing order is a loop in Python: the order in which
:func:`~.task.reach` fires these units on the pruned task (the order
:func:`~.ihs.solve_ihs` gave before this shortcut), so that the answer is the same.

References
----------
T. Imai and A. Fukunaga, JAIR 54 (2015) 631-677 (landmark substitution).
"""
from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order

from .solution import Solution
from .knuth import check_costs
from .plans import is_valid_plan
from .problem import PlanningProblem, gather_rows
from .status import Status

__all__ = ["closed_forced_units", "forced_order", "solve_forced", "FORCED_PROOF"]

#: The proof of a plan made of units every plan uses (the same words as :mod:`.ihs`).
FORCED_PROOF = "proved by landmarks (units every tree uses)"


def _sole_graph(problem: PlanningProblem) -> tuple[np.ndarray, np.ndarray, sp.csr_matrix]:
    """Makers per object, the only maker of each object that has one (else -1), and the graph
    ``o -> i`` for the inputs ``i`` not at hand of the only maker of ``o``."""
    add, initial, n = problem.add_eff, problem.initial, problem.n_objects
    makers = np.diff(add.indptr)
    single = (makers == 1) & ~initial
    sole = np.full(n, -1, dtype=np.int64)
    objs = np.flatnonzero(single)
    sole[objs] = add.indices[add.indptr[objs]]
    pre_u = problem.pre_by_unit
    units = sole[objs]
    tails = np.repeat(objs, np.diff(pre_u.indptr)[units])
    heads = gather_rows(pre_u.indptr, pre_u.indices, units).astype(np.int64)
    keep = ~initial[heads]
    graph = sp.csr_matrix((np.ones(int(keep.sum()), dtype=np.int8), (tails[keep], heads[keep])), shape=(n, n))
    return makers, sole, graph


def closed_forced_units(problem: PlanningProblem) -> tuple[np.ndarray, np.ndarray] | None:
    """The units every plan uses and the objects they must make, when these are closed.

    Returns ``(units, objects)`` (sorted ids) when every object that every plan needs has
    exactly one maker; ``None`` when some needed object has none or several (then the
    search must decide), or when the goal is at hand.

    Examples
    --------
    >>> # 0 in the kitchen; unit 0: 0 -> 1, unit 1: 1 -> 2 (goal)
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> [a.tolist() for a in closed_forced_units(p)]
    [[0, 1], [1, 2]]
    >>> closed_forced_units(PlanningProblem.from_lists(3, [[0], [1], [0]], [[1], [2], [1]], [0], 2)) is None
    True
    """
    goal = problem.goal
    if problem.initial[goal]:
        return None
    makers, sole, graph = problem.cached("sole_graph", lambda: _sole_graph(problem))
    if makers[goal] != 1:
        return None
    objects = breadth_first_order(graph, goal, directed=True, return_predecessors=False)
    if np.any(makers[objects] != 1):
        return None
    objects = np.sort(objects)
    return np.unique(sole[objects]), objects


def forced_order(problem: PlanningProblem, units: np.ndarray, objects: np.ndarray) -> list[int] | None:
    """Fire closed forced ``units`` (sorted) from the kitchen as :func:`~.task.reach` does on the
    pruned task (a stack of objects made, consumers in id order); the global ids in firing
    order, or ``None`` when they do not all run or do not make the goal (a cycle).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> forced_order(p, *closed_forced_units(p))
    [0, 1]
    """
    k, m, initial = int(units.size), int(objects.size), problem.initial
    pre_u, eff_u = problem.pre_by_unit, problem.add_eff_by_unit
    owner = np.repeat(np.arange(k), np.diff(pre_u.indptr)[units])
    ins = gather_rows(pre_u.indptr, pre_u.indices, units).astype(np.int64)
    wanted = ~initial[ins]
    owner, fact = owner[wanted], np.searchsorted(objects, ins[wanted])
    need = np.bincount(owner, minlength=k)
    starters = np.flatnonzero(need == 0)           # consumers of the artificial initial fact
    need[starters] = 1
    by_fact = np.lexsort((owner, fact))
    cons = np.concatenate([owner[by_fact], starters]).tolist()
    cons_ptr = np.concatenate([np.searchsorted(fact[by_fact], np.arange(m + 1)), [len(cons)]]).tolist()
    e_owner = np.repeat(np.arange(k), np.diff(eff_u.indptr)[units])
    outs = gather_rows(eff_u.indptr, eff_u.indices, units).astype(np.int64)
    where = np.searchsorted(objects, outs).clip(max=m - 1)
    hit = objects[where] == outs
    eff = where[hit].tolist()
    eff_ptr = np.searchsorted(e_owner[hit], np.arange(k + 1)).tolist()
    need = need.tolist()
    have = bytearray(m + 1)
    have[m] = 1
    stack, fired = [m], []
    while stack:
        f = stack.pop()
        for a in cons[cons_ptr[f]:cons_ptr[f + 1]]:
            need[a] -= 1
            if need[a] == 0:
                fired.append(a)
                for e in eff[eff_ptr[a]:eff_ptr[a + 1]]:
                    if not have[e]:
                        have[e] = 1
                        stack.append(e)
    goal = int(np.searchsorted(objects, problem.goal))
    if len(fired) != k or not have[goal]:
        return None
    return units[np.array(fired, dtype=np.int64)].tolist()


def solve_forced(problem: PlanningProblem, costs, secondary=None) -> Solution | None:
    """The optimal plan when the units every plan uses are closed and run; else ``None``.

    The answer is the one :func:`~.ihs.solve_ihs` gives when its landmark substitution
    alone makes the goal (same plan, order, proof and bound), found without it.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> s = solve_forced(p, [1.0, 2.0])
    >>> s.status.value, s.units, s.objective, s.best_bound, s.proof
    ('optimal', [0, 1], 3.0, 3.0, 'proved by landmarks (units every tree uses)')
    """
    t0 = time.perf_counter()
    c = check_costs(problem, costs)
    c2 = None if secondary is None else check_costs(problem, secondary)
    closed = closed_forced_units(problem)
    if closed is None:
        return None
    units, objects = closed
    plan = forced_order(problem, units, objects)
    if plan is None:
        return None
    if not is_valid_plan(problem, plan):   # a hard check, kept under -O
        raise RuntimeError(f"internal error: the plan for goal {problem.goal} does not run; please report it")
    value = float(c[units].sum())
    return Solution(Status.OPTIMAL, plan, value, value, 0.0, None,
                    float(c2[units].sum()) if c2 is not None else None, FORCED_PROOF, "landmarks", value,
                    n_units_in_model=int(units.size), build_seconds=time.perf_counter() - t0, backend="ihs")
