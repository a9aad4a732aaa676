"""Exact task trees: the FOON query posed as the delete-free planning MIP of :mod:`.milp`.

The objective picks what "best" means; the status comes from the solver's proof (or a
lower bound meeting an executable tree), never from the method's name.
"""
from __future__ import annotations

import math
import time

import numpy as np

from .context import Context
from .result import Result, Status, finish

OBJECTIVES = ("units", "reliability", "inputs", "cost", "units-reliability", "reliability-units")
STATUS_FROM_MILP = {"optimal": Status.OPTIMAL, "unreachable": Status.UNREACHABLE, "infeasible": Status.UNREACHABLE,
           "time_limit_feasible": Status.TIME_LIMIT, "time_limit_no_solution": Status.TIME_LIMIT_NO_TREE}


def planning_problem(ctx: Context, goal: int):
    """The query as integer arrays; goal-independent parts are built once per context."""
    from .problem import PlanningProblem

    base = ctx.__dict__.get("_problem")
    if base is None:
        base = PlanningProblem.from_lists(ctx.foon.n_objects, ctx.needs, ctx.foon.unit_outputs,
                                          np.flatnonzero(ctx.available).tolist(), goal)
        ctx.__dict__["_problem"] = base
    return base if base.goal == goal else base.with_goal(goal)


def unit_costs(ctx: Context, kind: str, costs: dict[str, float] | None = None) -> np.ndarray:
    """Cost per unit for one objective: 1, -log(rate), input count, or a table per motion."""
    if kind == "units":
        return np.ones(ctx.foon.n_units)
    if kind == "reliability":
        return np.array([-math.log(r) for r in ctx.rates])
    if kind == "inputs":
        return np.array(ctx.input_counts, dtype=float)
    if kind == "cost":
        if not costs:
            raise ValueError("--objective cost needs --costs FILE (motion<TAB>cost lines)")
        default = costs.get("*")
        out = []
        for u in ctx.foon.units:
            c = costs.get(u.motion_name, default)
            if c is None:
                raise ValueError(f"the cost table gives no cost for motion {u.motion_name!r}; "
                                 "add a line for it or a default line '*<TAB>cost'")
            out.append(c)
        return np.array(out, dtype=float)
    raise ValueError(f"unknown objective {kind!r}; choose from {', '.join(OBJECTIVES)}")


def bound_closes(sol, costs: np.ndarray) -> bool:
    if sol.proof == "goal initially available" or sol.objective == 0:
        return True
    if sol.best_bound is None or sol.objective is None:
        return False
    integral = bool(np.all(np.abs(costs - np.round(costs)) < 1e-9))
    if integral:
        return math.ceil(sol.best_bound - 1e-6) >= round(sol.objective)
    return sol.objective - sol.best_bound <= 1e-6 * max(1.0, abs(sol.objective))


def retrieve_ilp(ctx: Context, goal: int, objective: str = "units", costs: dict[str, float] | None = None,
                 time_limit: float | None = None, mip_gap: float | None = None, backend: str = "highs") -> Result:
    """Provably best task tree by mixed-integer programming (HiGHS through cvxpy).

    ``objective``: ``units`` (fewest units), ``reliability`` (highest product of success
    rates, as a sum of -log rate), ``inputs`` (fewest total inputs), ``cost`` (a table per
    motion), or a lexicographic pair ``units-reliability`` / ``reliability-units``.

    >>> from foon_opt.retrieval.demo import tiny_context
    >>> ctx, goal = tiny_context()
    >>> r = retrieve_ilp(ctx, goal)
    >>> r.status.value, r.n_units
    ('optimal', 2)
    """
    from . import milp
    from .explain import unreachable_message

    if objective not in OBJECTIVES:
        raise ValueError(f"unknown objective {objective!r}; choose from {', '.join(OBJECTIVES)}")
    ctx.prepare()
    t0 = time.perf_counter()
    problem = planning_problem(ctx, goal)
    primary, _, secondary = objective.partition("-")
    c1 = unit_costs(ctx, primary, costs)
    c2 = unit_costs(ctx, secondary, costs) if secondary else None
    solve = milp.solve_scipy if backend == "scipy" else milp.solve
    sol = solve(problem, c1, c2, time_limit=time_limit, mip_gap=mip_gap)
    seconds = time.perf_counter() - t0
    status = STATUS_FROM_MILP[sol.status]
    if status is Status.OPTIMAL and not bound_closes(sol, c1):
        status = Status.FEASIBLE       # never "optimal" unless the proved bound meets the tree
    stats = {"objective": objective, "objective_value": sol.objective, "best_bound": sol.best_bound,
             "gap": sol.gap, "lp_bound": sol.lp_bound, "secondary_value": sol.secondary_objective,
             "proof": sol.proof, "source": sol.source, "heuristic_value": sol.heuristic_objective,
             "n_vars": sol.n_vars, "n_constraints": sol.n_constraints, "units_in_model": sol.n_units_in_model,
             "solver": sol.solver, "solver_version": sol.solver_version}
    timings = {"build_s": sol.build_seconds, "compile_s": sol.compile_seconds, "solve_s": sol.solve_seconds}
    if status is Status.UNREACHABLE:
        blockers, msg = unreachable_message(ctx, goal)
        res = finish(ctx, "ilp", goal, status, [], seconds, stats, blockers, msg)
        res.timings = timings
        return res
    if status is Status.TIME_LIMIT_NO_TREE:
        res = finish(ctx, "ilp", goal, status, [], seconds, stats,
                     message="time limit reached before any tree was found; raise --time-limit")
        res.timings = timings
        return res
    claim = (f"optimal for '{objective}', proved ({sol.proof})" if status is Status.OPTIMAL else
             f"time limit: best tree so far, gap {sol.gap:.3g}" if sol.gap is not None else "time limit")
    res = finish(ctx, "ilp", goal, status, list(sol.units), seconds, stats, message=claim)
    res.timings = timings
    return res
