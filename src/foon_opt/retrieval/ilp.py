"""Exact task trees: the FOON query posed as the delete-free planning MIP of :mod:`foon_opt.planning`.

The objective picks what "best" means; the status comes from the planning core's proof (a
lower bound meeting an executable tree), never from the method's name.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ..errors import InputError
from ..planning.backends import ILP_BACKENDS, solve_with
from ..planning.driver import Query
from ..planning.limits import Limits
from ..planning.plans import execution_order
from ..planning.solution import Solution
from ..planning.solvers import BACKENDS as MIP_ENGINES
from ..planning.status import Status
from .context import Context
from .names import OBJECTIVES
from .result import Result, finish
from .unreachable import unreachable_message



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
            raise InputError("objective 'cost' needs costs: --costs FILE (motion<TAB>cost lines), or "
                             "costs={motion: cost} in Python (a '*' key sets the default)")
        default = costs.get("*")
        out = []
        for u in ctx.foon.units:
            c = costs.get(u.motion_name, default)
            if c is None:
                raise InputError(f"the cost table gives no cost for motion {u.motion_name!r}; "
                                 "add a line for it or a default line '*<TAB>cost'")
            out.append(c)
        return np.array(out, dtype=float)
    raise InputError(f"unknown objective {kind!r}; choose from {', '.join(OBJECTIVES)}")


def objective_costs(ctx: Context, objective: str, costs: dict[str, float] | None = None
                    ) -> tuple[np.ndarray, np.ndarray | None]:
    """The primary and (for ``a-b``) the secondary cost vectors of an objective."""
    if objective not in OBJECTIVES:
        raise InputError(f"unknown objective {objective!r}; choose from {', '.join(OBJECTIVES)}")
    primary, _, secondary = objective.partition("-")
    return unit_costs(ctx, primary, costs), (unit_costs(ctx, secondary, costs) if secondary else None)


def tie_break_costs(n_units: int) -> np.ndarray:
    """The second stage of a single objective: among its optimal trees, the one whose unit ids
    (counted from 1) sum least, so that every backend gives the same tree (without it, 9 of the
    23 course-2021-10 optima and 41 of foon-111's 67 differed between backends at equal cost).

    >>> tie_break_costs(3)
    array([1., 2., 3.])
    """
    return np.arange(1, n_units + 1, dtype=float)


def solution_stats(sol: Solution, objective: str) -> tuple[dict, dict]:
    """The facts a report shows about a solve (deterministic), and its timings (not)."""
    stats = {"objective": objective, "objective_value": sol.objective, "best_bound": sol.best_bound,
             "gap": sol.gap, "lp_bound": sol.lp_bound, "secondary_value": sol.secondary_objective,
             "proof": sol.proof, "source": sol.source, "heuristic_value": sol.heuristic_objective,
             "n_vars": sol.n_vars, "n_constraints": sol.n_constraints, "units_in_model": sol.n_units_in_model,
             "solver": sol.solver if sol.solver != "none" else None, "solver_version": sol.solver_version,
             "ilp_backend": sol.backend, "lmcut_bound": sol.lmcut_bound}
    timings = {"build_s": sol.build_seconds, "compile_s": sol.compile_seconds, "solve_s": sol.solve_seconds}
    return stats, timings


def claim(sol: Solution, objective: str) -> str:
    """One sentence on what a solve established, for the report."""
    bound = "" if sol.best_bound is None else f", best bound {sol.best_bound:.6g}"
    gap = "" if sol.gap is None else f", gap {sol.gap:.3g}"
    if sol.status is Status.OPTIMAL:
        return f"optimal for '{objective}', proved ({sol.proof})"
    if sol.status is Status.FEASIBLE:
        return f"a tree, not proved optimal for '{objective}'{bound}{gap}: {sol.message}"
    if sol.status is Status.TIME_LIMIT:
        return f"time limit: the best tree so far{bound}{gap}; raise --time-limit for a proof"
    if sol.status is Status.TIME_LIMIT_NO_TREE:
        return f"time limit reached before any tree was found{bound}; raise --time-limit"
    if sol.status is Status.SOLVER_ERROR:
        return (f"every solver failed, so nothing is claimed ({sol.message}); try again, or --method h2 "
                "for a heuristic tree")
    return sol.message


def retrieve_ilp(ctx: Context, goal: int, objective: str = "units", costs: dict[str, float] | None = None,
                 time_limit: float | None = None, mip_gap: float | None = None, backend: str = "highs",
                 limits: Limits | None = None, ilp_backend: str = "auto") -> Result:
    """Provably best task tree by integer programming (HiGHS is the MIP engine).

    ``objective``: ``units`` (fewest units), ``reliability`` (highest product of success
    rates, as a sum of -log rate), ``inputs`` (fewest total inputs), ``cost`` (a table per
    motion), or a lexicographic pair ``units-reliability`` / ``reliability-units``.
    ``limits`` (or ``time_limit`` and ``mip_gap``) bound the whole query. ``ilp_backend``:
    ``milp`` (the staged first-achiever MIP), ``ihs`` (implicit hitting sets over LM-cut
    landmarks), ``reach`` (the reachability IP, its cycles cut by landmarks) or ``auto``
    (:func:`~foon_opt.planning.backends.choose_backend`); ``backend``
    names the MIP engine ``milp`` tries first (``scipy``: no bound shortcut, for cross-checks).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> r = retrieve_ilp(ctx, goal)
    >>> r.status.value, r.n_units
    ('optimal', 2)
    """
    if ilp_backend not in ILP_BACKENDS:
        raise InputError(f"unknown ILP backend {ilp_backend!r}; choose from {', '.join(ILP_BACKENDS)}")
    if backend not in MIP_ENGINES:
        raise InputError(f"unknown MIP engine {backend!r} (backend=); choose from {', '.join(MIP_ENGINES)}")
    c1, c2 = objective_costs(ctx, objective, costs)
    ties = c2 is None
    if ties:
        c2 = tie_break_costs(len(c1))
    limits = limits or Limits(time_limit, mip_gap)
    ctx.prepare(heuristics=False)
    t0 = time.perf_counter()
    if backend == "scipy":
        sol = Query(ctx.problem(goal), limits).solve(c1, c2, use_bounds=False, lp="never", backend="scipy",
                                                     ties=ties)
    elif backend != "highs" or ilp_backend == "milp":
        sol = Query(ctx.problem(goal), limits).solve(c1, c2, backend=backend, ties=ties)
    else:
        sol = solve_with(ilp_backend, ctx.problem(goal), c1, c2, limits, ties=ties)
    seconds = time.perf_counter() - t0
    if ties:                      # a sum of unit ids means nothing to a reader
        sol.secondary_objective = None
    stats, timings = solution_stats(sol, objective)
    blockers: list[int] = []
    message = claim(sol, objective)
    if sol.status is Status.UNREACHABLE:
        blockers, message = unreachable_message(ctx, goal)
    # One order for one set of units, whatever the backend found it by (the lowest id first among
    # the units that can run), so that the same tree gives the same file, recipe and report
    units = (execution_order(ctx.problem(goal), sol.units) or list(sol.units)) if sol.units else []
    res = finish(ctx, "ilp", goal, sol.status, units, seconds, stats, blockers, message)
    if res.status.has_tree and not res.valid:   # a hard check, kept under python -O
        raise RuntimeError(f"internal error: the ILP tree for {res.goal.describe()} does not run on the FOON: "
                           f"{res.validity[ctx.semantics.value].reason}; please report it")
    res.timings = timings
    return res
