"""More than one best tree: the k best distinct trees, and the units/reliability Pareto front.

Both run the first-achiever model of :func:`foon_opt.retrieval.milp.build_model`
(``A z <= b`` over ``z = [x, f, r, t_u, t_o]``) with extra rows, solved by HiGHS
through cvxpy, one model-level MIP per answer.  Every answer is returned only after
HiGHS reports OPTIMAL, its dual bound meets the tree's cost, and the tree has been
re-checked by the validator (:func:`foon_opt.retrieval.result.finish` attaches the
verdict under both semantics).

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

The MIPs are not warm-started (see :mod:`foon_opt.retrieval.milp`: HiGHS 1.16 once
returned a worse MIP start as "optimal").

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

import math
import time
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..retrieval import milp
from ..retrieval.bounds import (backward_relevant, cheapest_tree, execution_order,
                                forward_reachable, is_valid_plan)
from ..retrieval.context import Context
from ..retrieval.ilp import OBJECTIVES, planning_problem, retrieve_ilp, unit_costs
from ..retrieval.problem import PlanningProblem
from ..retrieval.result import Result, Status, finish

__all__ = ["k_best", "pareto", "minimal_subtree"]

#: Relative tolerance for comparing float costs (as :data:`foon_opt.retrieval.milp.PROOF_TOL`).
TOL = milp.PROOF_TOL


# --------------------------------------------------------------------------- helpers
def _cost(c: np.ndarray, plan) -> float:
    return float(c[sorted(set(plan))].sum()) if plan else 0.0


def _integral(c: np.ndarray) -> bool:
    return bool(np.all(np.abs(c - np.round(c)) < 1e-9))


def _closes(value: float, bound: float | None, integral: bool) -> bool:
    """Does the proved lower bound meet the plan's cost?"""
    if bound is None:
        return False
    if integral:
        return math.ceil(bound - TOL * max(1.0, abs(bound))) >= round(value)
    return value - bound <= TOL * max(1.0, abs(value))


def _runnable(problem: PlanningProblem, units) -> list[int]:
    """The units of ``units`` that can run from the kitchen, in a firing order (lowest id first)."""
    pending = sorted({int(u) for u in units})
    have = problem.initial.copy()
    order: list[int] = []
    progress = True
    while pending and progress:
        progress = False
        for u in pending:
            if have[problem.unit_inputs[u]].all():
                order.append(u)
                have[problem.unit_outputs[u]] = True
                pending.remove(u)
                progress = True
                break
    return order


def minimal_subtree(problem: PlanningProblem, plan: list[int], cost=None) -> list[int]:
    """An inclusion-minimal valid sub-plan of a valid plan, in an execution order.

    A unit ``u`` is dropped when the units of ``plan`` other than ``u`` that can still
    run make the goal; the units that then cannot run, or that the goal no longer needs,
    go too (:func:`foon_opt.retrieval.milp.trim_plan`).  Repeated until no unit can be
    dropped.  The result has no valid proper subset: if ``T'`` inside ``T`` were a
    valid plan, any ``u`` of ``T`` outside ``T'`` would have been dropped, because the
    units of ``T'`` still run without it.  With nonnegative costs it is never dearer
    than ``plan``.

    Parameters
    ----------
    problem : PlanningProblem
    plan : list of int
        A valid plan (global unit ids).
    cost : array_like, optional
        Cost per unit: dearer units are tried first (then later ones).

    Returns
    -------
    list of int
        A minimal valid plan (no proper subset makes the goal), in an execution order.

    Raises
    ------
    ValueError
        ``plan`` is not a valid plan.

    Examples
    --------
    >>> # unit 0 makes 1 and 2; unit 1 makes 1 again; goal 3 needs 1 and 2 (unit 2)
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [1, 2]], [[1, 2], [1], [3]], [0], 3)
    >>> minimal_subtree(p, [1, 0, 2])
    [0, 2]
    """
    keep = execution_order(problem, plan)
    if keep is None or not is_valid_plan(problem, keep):
        raise ValueError("minimal_subtree needs a valid plan (every unit runs, the goal is made)")
    c = None if cost is None else np.asarray(cost, dtype=float)
    changed = True
    while changed:
        changed = False
        pos = {u: i for i, u in enumerate(keep)}
        for u in sorted(keep, key=lambda u: (-(c[u] if c is not None else 0.0), -pos[u])):
            run = _runnable(problem, [v for v in keep if v != u])
            if is_valid_plan(problem, run):
                keep = milp.trim_plan(problem, run)
                changed = True
                break
    return keep


@dataclass
class _Outcome:
    status: str                 # optimal | infeasible | time_limit_feasible | time_limit_no_solution
    plan: list[int] | None
    bound: float | None
    seconds: float
    message: str = ""


def _solve_rows(model: milp.MilpModel, unit_cost: np.ndarray, rows: list[tuple[np.ndarray, float]],
                time_limit: float | None, mip_gap: float | None) -> _Outcome:
    """``min cost @ z`` s.t. ``A z <= b`` and the extra ``rows`` (dense over ``z``), by HiGHS.

    The pattern of :func:`foon_opt.retrieval.milp._mip_highs`: one cvxpy variable,
    one sparse constraint block, HiGHS inside :func:`~foon_opt.retrieval.milp.quiet_stdout`,
    no warm start; ``optimal`` only for status OPTIMAL with a decodable plan whose cost
    the dual bound meets.
    """
    import cvxpy as cp

    A, b = model.A, model.b
    if rows:
        A = sp.vstack([A, sp.csr_matrix(np.vstack([r for r, _ in rows]))]).tocsr()
        b = np.concatenate([b, [v for _, v in rows]])
    z = cp.Variable(model.n_vars, bounds=[model.lb, model.ub],
                    boolean=(np.flatnonzero(model.integrality),))
    prob = cp.Problem(cp.Minimize(model.objective_vector(unit_cost) @ z), [A @ z <= b])
    opts = {"mip_rel_gap": milp.DEFAULT_MIP_GAP if mip_gap is None else float(mip_gap)}
    if time_limit is not None:
        opts["time_limit"] = max(float(time_limit), 1e-3)
    t0 = time.perf_counter()
    try:
        with milp.quiet_stdout(), warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "may be inaccurate" on user_limit
            prob.solve(solver=cp.HIGHS, verbose=False, **opts)
    except cp.error.SolverError as exc:
        return _Outcome("infeasible", None, None, time.perf_counter() - t0, f"HiGHS failed: {exc}")
    seconds = time.perf_counter() - t0
    bound, plan = milp.highs_answer(prob, model, z)
    if prob.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        return _Outcome("infeasible", None, None, seconds, "HiGHS: infeasible")
    if prob.status == cp.OPTIMAL and plan is not None:
        value = _cost(unit_cost, plan)
        bound = value if bound is None else min(bound, value)
        if _closes(value, bound, _integral(unit_cost[model.units])):
            return _Outcome("optimal", plan, bound, seconds)
        return _Outcome("time_limit_feasible", plan, bound, seconds,
                        f"HiGHS reported optimal {value} but its bound is {bound}; not claimed optimal")
    return _Outcome("time_limit_feasible" if plan is not None else "time_limit_no_solution",
                    plan, bound, seconds, f"HiGHS status {prob.status}")


def _units_row(model: milp.MilpModel, units, coef: float = 1.0) -> np.ndarray:
    """A dense row over ``z`` with ``coef`` on the ``x`` of the given global units."""
    row = np.zeros(model.n_vars)
    local = np.searchsorted(model.units, np.asarray(sorted(units), dtype=np.int64))
    row[local] = coef
    return row


def _cost_row(model: milp.MilpModel, c: np.ndarray) -> np.ndarray:
    row = np.zeros(model.n_vars)
    row[: model.k] = c[model.units]
    return row


def _cap_rhs(value: float, integral: bool) -> float:
    """Right-hand side of ``cost <= optimum`` (as milp's lexicographic stage)."""
    return value + (0.5 if integral else TOL * max(1.0, abs(value)))


class _Query:
    """The pruned model of one goal, with a shared deadline."""

    def __init__(self, ctx: Context, goal: int, time_limit: float | None):
        self.ctx, self.goal = ctx, goal
        self.t0 = time.perf_counter()
        self.deadline = None if time_limit is None else self.t0 + float(time_limit)
        self.problem = problem = planning_problem(ctx, goal)
        self.trivial = bool(problem.initial[goal])
        self.reachable = self.trivial or bool(forward_reachable(problem)[0][goal])
        self.model = None
        if not self.trivial and self.reachable:
            units = np.flatnonzero(backward_relevant(problem, forward_reachable(problem)[1]))
            self.model = milp.build_model(problem, np.sort(units))
        self.build_s = time.perf_counter() - self.t0
        self.solve_s = 0.0

    def remaining(self) -> float | None:
        return None if self.deadline is None else max(self.deadline - time.perf_counter(), 1e-3)

    def expired(self) -> bool:
        return self.deadline is not None and time.perf_counter() >= self.deadline

    def solve(self, c: np.ndarray, rows, mip_gap) -> _Outcome:
        out = _solve_rows(self.model, c, rows, self.remaining(), mip_gap)
        self.solve_s += out.seconds
        return out

    def stats(self) -> dict:
        m = self.model
        return {"n_vars": m.n_vars if m else 0, "n_constraints": m.n_constraints if m else 0,
                "units_in_model": m.k if m else 0, "solver": "HiGHS",
                "solver_version": milp._version("highspy")}


def _special(q: _Query, method: str, objective: str, costs) -> list[Result] | None:
    """The answer when no model is needed: goal in the kitchen, or proved unreachable."""
    ctx, goal = q.ctx, q.goal
    if q.trivial:
        res = finish(ctx, method, goal, Status.OPTIMAL, [], time.perf_counter() - q.t0,
                     {"objective": objective, "objective_value": 0.0, "rank": 1},
                     message="the goal is in the kitchen: the empty tree is the only minimal tree")
        return [res]
    if not q.reachable:
        res = retrieve_ilp(ctx, goal, objective if objective in OBJECTIVES else "units", costs)
        res.method = method
        return [res]
    return None


def _check_objective(objective: str, costs) -> tuple[str, str]:
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown objective {objective!r}; choose from {', '.join(OBJECTIVES)}")
    primary, _, secondary = objective.partition("-")
    if "cost" in (primary, secondary) and not costs:
        raise ValueError("objective 'cost' needs costs={motion: cost} (or a '*' default)")
    return primary, secondary


# --------------------------------------------------------------------------- k best
def k_best(ctx: Context, goal: int, k: int, objective: str = "units", time_limit: float | None = None,
           *, costs: dict[str, float] | None = None, mip_gap: float | None = None) -> list[Result]:
    """The ``k`` best distinct minimal task trees, best first, each proved optimal among the rest.

    Parameters
    ----------
    ctx : Context
    goal : int
        Goal object id.
    k : int
        How many trees (at least 1).  Fewer come back when fewer minimal trees exist.
    objective : str
        As :func:`foon_opt.retrieval.ilp.retrieve_ilp`: ``units``, ``reliability``,
        ``inputs``, ``cost`` (needs ``costs``) or a lexicographic pair
        ``units-reliability`` / ``reliability-units``.
    time_limit : float, optional
        Seconds for all the solves together.  A solve cut short ends the list with a
        ``TIME_LIMIT`` result (its tree, if any, is valid but not proved the next best).
    costs : dict of str to float, optional
        Cost per motion for ``objective="cost"``.
    mip_gap : float, optional
        Relative MIP gap for HiGHS (default :data:`foon_opt.retrieval.milp.DEFAULT_MIP_GAP`).

    Returns
    -------
    list of Result
        Trees in non-decreasing objective order (method ``"k-best"``, status ``OPTIMAL``,
        ``stats["rank"]`` 1, 2, ...), validated under both semantics.  Special cases: the
        goal in the kitchen gives one empty ``OPTIMAL`` tree; an unreachable goal gives one
        ``UNREACHABLE`` result with the blocking objects (check ``status.has_tree``).

    Notes
    -----
    Distinct means different *minimal* unit sets: the cut after tree ``S`` is
    ``sum_{u in S} x_u <= |S| - 1`` (no superset of ``S``), and each solution is first
    reduced by :func:`minimal_subtree`.  See the module notes for why this is exact.
    For a lexicographic objective each tree takes two solves (primary, then secondary
    with ``primary <= optimum``), both with the cuts.

    References
    ----------
    Balas & Jeroslow (1972), canonical (no-good) cuts; Imai & Fukunaga, JAIR 54 (2015).

    Examples
    --------
    >>> from foon_opt.retrieval.demo import tiny_context
    >>> ctx, goal = tiny_context()
    >>> [(r.status.value, r.n_units) for r in k_best(ctx, goal, 3)]   # only one tree exists
    [('optimal', 2)]
    """
    if int(k) != k or k < 1:
        raise ValueError(f"k must be a positive integer, got {k!r}")
    k = int(k)
    primary, secondary = _check_objective(objective, costs)
    ctx.prepare()
    q = _Query(ctx, goal, time_limit)
    special = _special(q, "k-best", objective, costs)
    if special is not None:
        return special
    c1 = unit_costs(ctx, primary, costs)
    c2 = unit_costs(ctx, secondary, costs) if secondary else None
    int1 = _integral(c1[q.model.units])
    cuts: list[tuple[np.ndarray, float]] = []
    out: list[Result] = []
    while len(out) < k:
        if out and q.expired():
            break
        t_tree = time.perf_counter()
        first = q.solve(c1, cuts, mip_gap)
        if first.plan is None and not cuts and first.status != "infeasible":
            # a time limit before HiGHS had an incumbent: keep Knuth's executable tree
            knuth = cheapest_tree(q.problem, c1, allowed=q.model.units)
            if knuth is not None:
                first = _Outcome("time_limit_feasible", knuth[1], None, first.seconds,
                                 f"{first.message}; Knuth's cheapest tree kept")
        res = first
        if first.status == "optimal" and c2 is not None:
            cap = (_cost_row(q.model, c1), _cap_rhs(_cost(c1, first.plan), int1))
            second = q.solve(c2, cuts + [cap], mip_gap)
            # the primary tree satisfies the cap, so only a time limit leaves no plan here
            res = second if second.plan is not None else _Outcome(
                "time_limit_feasible", first.plan, None, 0.0,
                f"secondary stage unfinished ({second.message}); primary tree kept")
        if res.status == "infeasible":
            break                                   # no minimal tree is left
        rank = len(out) + 1
        stats = {"objective": objective, "rank": rank, "n_cuts": len(cuts), **q.stats()}
        if res.plan is None:                        # time limit without a tree
            out.append(finish(ctx, "k-best", goal, Status.TIME_LIMIT_NO_TREE, [],
                              time.perf_counter() - t_tree, stats,
                              message=f"time limit before tree {rank} was found; raise time_limit"))
            break
        plan = minimal_subtree(q.problem, res.plan, c1 if c2 is None else c1 + c2)
        status = Status.OPTIMAL if res.status == "optimal" else Status.TIME_LIMIT
        stats.update(objective_value=_cost(c1, plan), best_bound=first.bound,
                     secondary_value=_cost(c2, plan) if c2 is not None else None)
        claim = (f"tree {rank}: proved the best '{objective}' tree different from the "
                 f"{rank - 1} before" if status is Status.OPTIMAL else
                 f"tree {rank}: time limit, not proved the next best ({res.message})")
        r = finish(ctx, "k-best", goal, status, plan, time.perf_counter() - t_tree, stats,
                   message=claim)
        r.timings = {"build_s": q.build_s if rank == 1 else 0.0,
                     "solve_s": res.seconds + (first.seconds if res is not first else 0.0)}
        out.append(r)
        if status is not Status.OPTIMAL:
            break
        cuts.append((_units_row(q.model, plan), float(len(plan) - 1)))
    return out


# --------------------------------------------------------------------------- Pareto front
def pareto(ctx: Context, goal: int, time_limit: float | None = None, *,
           mip_gap: float | None = None) -> list[Result]:
    """The Pareto front of fewest units against highest reliability, by the epsilon-constraint method.

    Parameters
    ----------
    ctx : Context
        Its profile gives the success rates (reliability = product of the rates).
    goal : int
        Goal object id.
    time_limit : float, optional
        Seconds for all the solves together.  When it runs out the front found so far is
        returned, its last element a ``TIME_LIMIT`` result if a solve was cut short.
    mip_gap : float, optional
        Relative MIP gap for HiGHS.

    Returns
    -------
    list of Result
        Non-dominated trees (method ``"pareto"``), fewest units first: units strictly
        increase and reliability strictly increases along the list; the first is the most
        reliable of the fewest-units trees, the last the fewest-units of the most reliable
        trees.  ``stats["max_units"]`` is the epsilon bound ``n`` of the subproblem that
        point solves.  Special cases as :func:`k_best`.

    Notes
    -----
    Anchors: the fewest-units optimum ``n_min`` and the reliability optimum ``R*`` (with
    the fewest units among most reliable trees, ``n_max``) come from
    :func:`foon_opt.retrieval.milp.solve`.  Then for ``n = n_min, n_min + 1, ...`` the
    subproblem ``min sum -log rate  s.t.  sum x <= n`` is solved to proven optimality;
    a point is kept when its cost is below the previous point's by more than a relative
    ``1e-6``; the loop ends when ``R*`` is met (at ``n_max`` at the latest).  A kept point
    has exactly ``n`` units: a smaller tree as reliable would have been found at a
    smaller ``n``.  Units with rate 1 cost 0 in reliability; the minimal sub-tree step
    (:func:`minimal_subtree`) removes any that are not needed.

    References
    ----------
    Haimes, Lasdon & Wismer (1971); Mavrotas (2009).

    Examples
    --------
    >>> from foon_opt.retrieval.demo import tiny_context
    >>> ctx, goal = tiny_context()
    >>> [(r.n_units, round(r.reliability, 3)) for r in pareto(ctx, goal)]
    [(2, 1.0)]
    """
    ctx.prepare()
    q = _Query(ctx, goal, time_limit)
    special = _special(q, "pareto", "units-reliability", None)
    if special is not None:
        return special
    c_units = unit_costs(ctx, "units")
    c_rel = unit_costs(ctx, "reliability")
    problem = q.problem
    fewest = milp.solve(problem, c_units, time_limit=q.remaining(), mip_gap=mip_gap)
    safest = milp.solve(problem, c_rel, c_units, time_limit=q.remaining(), mip_gap=mip_gap)
    q.solve_s += fewest.total_seconds + safest.total_seconds
    if fewest.status != "optimal" or safest.status != "optimal":
        best = fewest if fewest.units else safest
        status = Status.TIME_LIMIT if best.units else Status.TIME_LIMIT_NO_TREE
        return [finish(ctx, "pareto", goal, status, list(best.units), time.perf_counter() - q.t0,
                       {"objective": "units-reliability", **q.stats()},
                       message="time limit before the front's end points were proved; raise time_limit")]
    n_min, n_max = len(fewest.units), len(safest.units)
    r_star = _cost(c_rel, safest.units)
    tol = TOL * max(1.0, abs(r_star))
    out: list[Result] = []
    prev = math.inf
    for n in range(n_min, max(n_min, n_max) + 1):
        t_pt = time.perf_counter()
        if n > n_min and q.expired():
            # the reliability optimum is proved (milp.solve) and non-dominated, but the
            # front between the last point and it is unexplored: flag it as a time limit
            out.append(finish(ctx, "pareto", goal, Status.TIME_LIMIT, list(safest.units),
                              time.perf_counter() - t_pt,
                              {"objective": "reliability", "max_units": n_max,
                               "objective_value": r_star, **q.stats()},
                              message=f"time limit at {n} units: this is the proved most reliable "
                                      "tree, but points between it and the previous one may be "
                                      "missing; raise time_limit"))
            break
        cap = (_units_row(q.model, q.model.units), float(n))
        res = q.solve(c_rel, [cap], mip_gap)
        if res.plan is None:
            status = Status.TIME_LIMIT_NO_TREE
            out.append(finish(ctx, "pareto", goal, status, [], time.perf_counter() - t_pt,
                              {"objective": "reliability", "max_units": n, **q.stats()},
                              message=f"no tree with at most {n} units found in time "
                                      f"({res.message}); raise time_limit"))
            break
        plan = minimal_subtree(problem, res.plan, c_rel + 1e-3 * c_units)
        value = _cost(c_rel, plan)
        if value < prev - tol:
            status = Status.OPTIMAL if res.status == "optimal" else Status.TIME_LIMIT
            claim = (f"most reliable tree with at most {n} units (proved); Pareto point "
                     f"{len(out) + 1}" if status is Status.OPTIMAL else
                     f"time limit: best tree with at most {n} units so far, not proved")
            stats = {"objective": "reliability", "max_units": n, "objective_value": value,
                     "best_bound": res.bound, "reliability_optimum": r_star, **q.stats()}
            r = finish(ctx, "pareto", goal, status, plan, time.perf_counter() - t_pt, stats,
                       message=claim)
            r.timings = {"solve_s": res.seconds}
            out.append(r)
            prev = value
            if status is not Status.OPTIMAL:
                break
        if value <= r_star + tol:
            break
    return out
