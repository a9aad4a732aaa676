"""More than one best tree: the k best distinct trees, and the units/reliability Pareto front.

Both solve the first-achiever model of :mod:`foon_opt.planning.model` with extra rows
over the unit variables, through one :class:`~foon_opt.planning.driver.Query` per goal
(one deadline for the whole list). Every answer carries the planning core's status: it
is ``optimal`` only when a proved bound meets the tree, and every tree is re-checked by
the validator (:func:`foon_opt.retrieval.result.finish`).

k best trees (:func:`k_best`)
    After tree ``S`` is found, the *superset* no-good cut ``sum_{u in S} x_u <= |S| - 1``
    is added and the model is solved again.  It forbids ``S`` and every superset of
    ``S``.  The classic exact no-good (Balas & Jeroslow 1972),
    ``sum_{u in S} x_u - sum_{u not in S} x_u <= |S| - 1``, forbids ``S`` alone, so the
    next "best" answer could be ``S`` plus a unit that is not needed (a unit that
    first-achieves some object nobody uses); with unit costs 0 (rate 1) it even ties.
    Such a tree is not a different way to cook.  The superset cut lists *minimal* trees
    (no unit can be left out): each tree is reduced to an inclusion-minimal one before
    it is cut, and a minimal tree not yet listed is never a superset of a listed
    (valid) tree, so none is cut off.  With nonnegative costs, the ``i``-th answer is
    therefore the cheapest minimal tree different from the first ``i - 1``.

Pareto front (:func:`pareto`)
    The epsilon-constraint method (Haimes et al. 1971): for ``n`` from the fewest-units
    optimum upward, the most reliable tree (minimum of ``sum -log rate``) with at most
    ``n`` units, i.e. the extra row ``sum_u x_u <= n``.  A point is kept only when it is
    strictly more reliable than the previous one (then it has exactly ``n`` units, so
    it is not dominated); the loop stops when the reliability optimum is reached.

References
----------
T. Imai and A. Fukunaga, "On a practical, integer-linear programming model for
delete-free tasks and its use as a heuristic for cost-optimal planning", JAIR 54
(2015) 631-677.

E. Balas and R. Jeroslow, "Canonical cuts on the unit hypercube", SIAM Journal on
Applied Mathematics 23(1) (1972) 61-69.

Y. Y. Haimes, L. S. Lasdon and D. A. Wismer, "On a bicriterion formulation of the
problems of integrated system identification and system optimization", IEEE
Transactions on Systems, Man, and Cybernetics 1(3) (1971) 296-297.

G. Mavrotas, "Effective implementation of the epsilon-constraint method in
multi-objective mathematical programming problems", Applied Mathematics and
Computation 213(2) (2009) 455-465.
"""
from __future__ import annotations

import time

import numpy as np

from ..errors import InputError
from ..planning.driver import Query
from ..planning.limits import Limits
from ..planning.plans import minimal_subtree, plan_cost
from ..planning.proof import PROOF_TOL
from ..planning.solution import Solution
from ..planning.status import Status
from ..retrieval.context import Context
from ..retrieval.ilp import claim, objective_costs, retrieve_ilp, solution_stats
from ..retrieval.result import Result, finish
from ..wording import counted

__all__ = ["k_best", "pareto", "minimal_subtree"]


def _special(ctx: Context, goal: int, q: Query, method: str, objective: str, costs) -> list[Result] | None:
    """The answer when no model is needed: goal in the kitchen, or proved unreachable."""
    if q.trivial:
        return [finish(ctx, method, goal, Status.OPTIMAL, [], q.deadline.elapsed(),
                       {"objective": objective, "objective_value": 0.0, "rank": 1},
                       message="the goal is in the kitchen: the empty tree is the only minimal tree")]
    if not q.reachable:
        res = retrieve_ilp(ctx, goal, objective, costs)
        res.method = method
        return [res]
    return None


def _failed(ctx: Context, goal: int, method: str, sol: Solution, what: str, extra: dict) -> Result:
    """A result for a solve that ended without a proved answer (its own status and message)."""
    stats, timings = solution_stats(sol, extra.get("objective", ""))
    res = finish(ctx, method, goal, sol.status, list(sol.units) if sol.status.has_tree else [],
                 sol.total_seconds, {**stats, **extra}, message=f"{what}: {claim(sol, extra.get('objective', ''))}")
    res.timings = timings
    return res


# --------------------------------------------------------------------------- k best
def k_best(ctx: Context, goal: int, k: int, objective: str = "units", time_limit: float | None = None,
           *, costs: dict[str, float] | None = None, mip_gap: float | None = None,
           limits: Limits | None = None) -> list[Result]:
    """The ``k`` best distinct minimal task trees, best first, each proved optimal among the rest.

    Parameters
    ----------
    ctx : Context
    goal : int
        Goal object id.
    k : int
        How many trees (at least 1). Fewer come back when fewer minimal trees exist.
    objective : str
        As :func:`foon_opt.retrieval.ilp.retrieve_ilp`: ``units``, ``reliability``,
        ``inputs``, ``cost`` (needs ``costs``) or a lexicographic pair.
    time_limit, mip_gap, limits
        One limit for all the solves together. A solve that ends without a proof ends the
        list with its own status (``time_limit``: valid, not proved the next best;
        ``solver_error``: nothing claimed).
    costs : dict of str to float, optional
        Cost per motion for ``objective="cost"``.

    Returns
    -------
    list of Result
        Trees in non-decreasing objective order (method ``"k-best"``, ``stats["rank"]``
        1, 2, ...). The goal in the kitchen gives one empty ``OPTIMAL`` tree; an unreachable
        goal one ``UNREACHABLE`` result with the blocking objects.

    Notes
    -----
    Distinct means different *minimal* unit sets: the cut after tree ``S`` is
    ``sum_{u in S} x_u <= |S| - 1`` (no superset of ``S``), and each solution is first
    reduced by :func:`~foon_opt.planning.plans.minimal_subtree`. A lexicographic objective
    solves each tree in two stages, both with the cuts.

    References
    ----------
    Balas & Jeroslow (1972), canonical (no-good) cuts; Imai & Fukunaga, JAIR 54 (2015).

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> [(r.status.value, r.n_units) for r in k_best(ctx, goal, 3)]   # only one tree exists
    [('optimal', 2)]
    """
    if int(k) != k or k < 1:
        raise InputError(f"k must be a positive integer, got {k!r}")
    c1, c2 = objective_costs(ctx, objective, costs)
    ctx.prepare()
    q = Query(ctx.problem(goal), limits or Limits(time_limit, mip_gap))
    special = _special(ctx, goal, q, "k-best", objective, costs)
    if special is not None:
        return special
    cuts: list[tuple[np.ndarray, float]] = []
    out: list[Result] = []
    while len(out) < int(k):
        # no check of the deadline here: a solve after it ends the list with its own status
        # (time_limit), so that a shorter list always says why it is short
        t_tree = time.perf_counter()
        sol = q.solve(c1, c2, rows=cuts)
        rank = len(out) + 1
        extra = {"objective": objective, "rank": rank, "n_cuts": len(cuts)}
        if sol.status is Status.UNREACHABLE:
            break                                   # proved: no minimal tree is left
        if not sol.status.has_tree:
            out.append(_failed(ctx, goal, "k-best", sol, f"tree {rank}", extra))
            break
        plan = minimal_subtree(q.problem, sol.units, c1 if c2 is None else c1 + c2)
        stats, timings = solution_stats(sol, objective)
        stats.update(extra, objective_value=plan_cost(c1, plan),
                     secondary_value=plan_cost(c2, plan) if c2 is not None else None)
        text = (f"tree {rank}: proved the best '{objective}' tree different from the {rank - 1} before"
                if sol.status is Status.OPTIMAL else f"tree {rank}: {claim(sol, objective)}")
        r = finish(ctx, "k-best", goal, sol.status, plan, time.perf_counter() - t_tree, stats, message=text)
        r.timings = {**timings, "build_s": q.build_seconds if rank == 1 else 0.0}
        out.append(r)
        if sol.status is not Status.OPTIMAL:
            break
        cuts.append((q.model.units_row(plan), float(len(plan) - 1)))
    return out


# --------------------------------------------------------------------------- Pareto front
def pareto(ctx: Context, goal: int, time_limit: float | None = None, *, mip_gap: float | None = None,
           limits: Limits | None = None) -> list[Result]:
    """The Pareto front of fewest units against highest reliability, by the epsilon-constraint method.

    Parameters
    ----------
    ctx : Context
        Its profile gives the success rates (reliability = product of the rates).
    goal : int
        Goal object id.
    time_limit, mip_gap, limits
        One limit for all the solves together. When it runs out the front found so far is
        returned, its last element a ``TIME_LIMIT`` result.

    Returns
    -------
    list of Result
        Non-dominated trees (method ``"pareto"``), fewest units first: units strictly
        increase and reliability strictly increases along the list; the first is the most
        reliable of the fewest-units trees, the last the fewest-units of the most reliable
        trees. ``stats["max_units"]`` is the epsilon bound ``n`` of the subproblem that
        point solves. A solve that ends without a proof ends the list with its own status.

    Notes
    -----
    Anchors: the fewest-units optimum ``n_min`` and the reliability optimum ``R*`` (with
    the fewest units among most reliable trees, ``n_max``). Then for ``n = n_min, n_min +
    1, ...`` the subproblem ``min sum -log rate  s.t.  sum x <= n`` is solved to proven
    optimality; a point is kept when its cost is below the previous point's by more than a
    relative ``1e-6``; the loop ends when ``R*`` is met. A kept point has exactly ``n``
    units: a smaller tree as reliable would have been found at a smaller ``n``.

    References
    ----------
    Haimes, Lasdon & Wismer (1971); Mavrotas (2009).

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> [(r.n_units, round(r.reliability, 3)) for r in pareto(ctx, goal)]
    [(2, 1.0)]
    """
    c_units, _ = objective_costs(ctx, "units")
    c_rel, _ = objective_costs(ctx, "reliability")
    ctx.prepare()
    q = Query(ctx.problem(goal), limits or Limits(time_limit, mip_gap))
    special = _special(ctx, goal, q, "pareto", "units-reliability", None)
    if special is not None:
        return special
    fewest = q.solve(c_units)
    if fewest.status is not Status.OPTIMAL:
        return [_failed(ctx, goal, "pareto", fewest, "the fewest-units end of the front", {"objective": "units"})]
    safest = q.solve(c_rel, c_units)
    if safest.status is not Status.OPTIMAL:
        return [_failed(ctx, goal, "pareto", safest, "the most reliable end of the front",
                        {"objective": "reliability-units"})]
    n_min, n_max = len(fewest.units), len(safest.units)
    r_star = plan_cost(c_rel, safest.units)
    tol = PROOF_TOL * max(1.0, abs(r_star))
    out: list[Result] = []
    prev = float("inf")
    for n in range(n_min, max(n_min, n_max) + 1):
        t_pt = time.perf_counter()
        extra = {"objective": "reliability", "max_units": n}
        if n > n_min and q.deadline.expired():
            # the reliability optimum is proved and non-dominated, but the front between the
            # last point and it is unexplored: a time limit, said as such
            out.append(finish(ctx, "pareto", goal, Status.TIME_LIMIT, list(safest.units),
                              time.perf_counter() - t_pt, {**extra, "max_units": n_max, "objective_value": r_star},
                              message=f"time limit at {counted(n, 'unit')}: this is the proved most reliable tree, but "
                                      "points between it and the previous one may be missing; raise the time limit"))
            break
        sol = q.solve(c_rel, rows=[(q.model.units_row(q.model.units), float(n))])
        if not sol.status.has_tree:
            out.append(_failed(ctx, goal, "pareto", sol, f"at most {counted(n, 'unit')}", extra))
            break
        plan = minimal_subtree(q.problem, sol.units, c_rel + 1e-3 * c_units)
        value = plan_cost(c_rel, plan)
        if value < prev - tol:
            text = (f"most reliable tree with at most {counted(n, 'unit')} (proved); Pareto point {len(out) + 1}"
                    if sol.status is Status.OPTIMAL else f"at most {counted(n, 'unit')}: {claim(sol, 'reliability')}")
            stats, timings = solution_stats(sol, "reliability")
            stats.update(extra, objective_value=value, reliability_optimum=r_star)
            r = finish(ctx, "pareto", goal, sol.status, plan, time.perf_counter() - t_pt, stats, message=text)
            r.timings = timings
            out.append(r)
            prev = value
            if sol.status is not Status.OPTIMAL:
                break
        if value <= r_star + tol:
            break
    return out
