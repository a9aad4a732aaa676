"""A menu: which dishes a kitchen can make, and the best M of them within a unit budget, proved.

"Best" means: among all sets of ``M`` dishes, the set whose joint tree (one tree making every
dish of the set, shared units paid once) is cheapest for the objective (fewest FOON units by
default), subject to the joint tree having at most ``max_units`` FOON units. Without ``M``,
the largest number of dishes whose joint tree fits the budget (and the cheapest such set).

The selection is exact in two phases. Phase 1 is one model over every dish
(:meth:`~foon_opt.retrieval.extend.Extension.any_of` puts each dish's reached variable
``r_d`` in the first-achiever model of :mod:`foon_opt.planning.model`) with the rows
``sum_d r_d >= M`` (dishes at hand count as made) and ``sum_u x_u <= max_units`` over the FOON
units; ``r_d = 1`` forces an achiever of ``d`` with its inputs reached and acyclic support, so
the dishes with ``r_d = 1`` are made, and the solver's bound is a lower bound for every set of
``M`` dishes. Phase 2 solves the meal of the dishes phase 1 makes
(:func:`~foon_opt.retrieval.meal.retrieve_meal`'s model, under the same budget) through the
planning core, which returns the tree. The answer is ``optimal`` only when phase 1 is solved
to optimality and its bound meets the meal's proved optimum; the tree is validated on the real
FOON once per chosen dish (:func:`~foon_opt.retrieval.meal.meal_finish`). (A counting chain of
virtual objects, "at least k of the first i dishes", poses the same question as a plain
planning task, but its LP bound is weak: 477 s for 10 of the 23 course dishes, against 0.3 s
for phase 1.)

The joint optimum for ``M`` dishes never decreases as ``M`` grows (a tree for ``M + 1``
dishes makes ``M`` of them), so the largest ``M`` within the budget is the last ``M`` whose
optimum fits, found by solving ``M = 1, 2, ...`` in turn, each proved.

When a limit leaves the selection without a tree, the menu still holds each dish's own tree: it
returns the union of the own trees of the ``M`` dishes cheapest alone (their proved or best
values, ties by their order in the goals file), when it fits the budget and the validator runs it
for each of those dishes. Its status is ``time_limit``, never ``optimal``; its bound is the
selection's, or the ``M``-th least of the dishes' own lower bounds (a joint tree makes each of
its dishes), whichever is higher.
"""
from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..errors import InputError
from ..model import ObjectNode
from ..planning.driver import Query
from ..planning.limits import Deadline, Limits
from ..planning.plans import plan_cost
from ..planning.proof import closes, gap, is_integral
from ..planning.solution import Solution
from ..planning.solvers import Outcome, solve_mip
from ..planning.status import Status
from ..retrieval.context import Context
from ..retrieval.extend import Extension
from ..retrieval.ilp import claim, objective_costs, retrieve_ilp, solution_stats
from ..retrieval.meal import MealResult, meal_finish
from ..retrieval.result import Result
from ..retrieval.unreachable import is_reachable
from ..validate import validate
from ..wording import counted, cut, ordinal

__all__ = ["Dish", "MenuResult", "menu", "menu_text"]


@dataclass
class Dish:
    """One dish of the goals file: can it be made at all (proved either way), its own best tree."""

    number: int
    goal: ObjectNode
    goal_id: int
    makeable: bool
    alone: Result | None = None            # its own optimum (the objective's), when makeable
    chosen: bool = False

    def to_dict(self) -> dict:
        a = self.alone
        return {"number": self.number, "goal": self.goal.to_dict(), "makeable": self.makeable,
                "alone_status": a.status.value if a else None,
                "alone_units": a.n_units if a is not None and a.status.has_tree else None, "chosen": self.chosen}


@dataclass
class MenuResult:
    """The answer of :func:`menu`.

    ``status`` is ``optimal`` when the chosen set is proved the best for ``wanted`` dishes
    within the budget, ``unreachable`` when it is proved that no ``wanted`` dishes fit
    (``message`` says whether too few dishes can be made at all, or the budget is too small),
    or the solver's status. ``curve`` lists, for each ``M`` solved, the proved optimum of
    the joint tree (with ``max_units``: the search for the largest ``M``)."""

    status: Status
    dishes: list[Dish]
    wanted: int | None
    max_units: int | None
    objective: str
    tree: MealResult | None = None
    curve: list[tuple[int, float | None, str]] = field(default_factory=list)
    message: str = ""
    seconds: float = 0.0
    stats: dict = field(default_factory=dict)

    @property
    def chosen(self) -> list[Dish]:
        return [d for d in self.dishes if d.chosen]

    @property
    def makeable(self) -> list[Dish]:
        return [d for d in self.dishes if d.makeable]

    def __repr__(self) -> str:
        return (f"<MenuResult {self.status.value}: {len(self.chosen)} of {len(self.makeable)} makeable dishes"
                + (f", {counted(self.tree.n_units, 'unit')}" if self.tree is not None and self.tree.status.has_tree
                   else "")
                + ">")

    def __str__(self) -> str:
        return menu_text(self)

    def to_dict(self) -> dict:
        return {"status": self.status.value, "wanted": self.wanted, "max_units": self.max_units,
                "objective": self.objective, "dishes": [d.to_dict() for d in self.dishes],
                "curve": [{"dishes": m, "optimum": v, "status": s} for m, v, s in self.curve],
                "tree": self.tree.to_dict() if self.tree is not None else None, "message": self.message,
                "seconds": self.seconds, "stats": self.stats}


def _choose(ctx: Context, dishes: list[int], m: int, budget: int | None, c1, limits: Limits, backend: str):
    """Phase 1: which dishes. The any-of model over ``dishes`` with the row ``sum r_d >= m`` (minus
    the dishes at hand) and the budget row; returns (outcome, proved bound, the dishes it makes)."""
    ext = Extension(ctx)
    extended = ext.build(ext.any_of(dishes, "any dish"))
    q = Query(extended.problem, limits)
    at_hand = [d for d in dishes if ctx.available[d]]
    if q.model is None:                                 # every dish is in the kitchen, or none is reachable
        return (Outcome.OPTIMAL if len(at_hand) >= m else Outcome.INFEASIBLE), 0.0, at_hand
    model = q.model
    r = model.slices()["r"]
    rows, rhs = [], []
    row = np.zeros(model.n_vars)
    modelled = [d for d in dishes if not ctx.available[d]]
    pos = np.searchsorted(model.objects, modelled)
    inside = [p for p, d in zip(pos, modelled) if p < model.m and model.objects[p] == d]
    row[r.start + np.asarray(inside, dtype=np.int64)] = -1.0
    rows.append(row)
    rhs.append(-float(m - len(at_hand)))
    if budget is not None:
        rows.append(model.cost_row(extended.vector(np.ones(ctx.foon.n_units), pseudo=0.0)))
        rhs.append(float(budget))
    A = sp.vstack([model.A, sp.csr_matrix(np.vstack(rows))]).tocsr()
    b = np.concatenate([model.b, rhs])
    cz = model.objective_vector(extended.vector(c1))
    ans = solve_mip(A, b, cz, model.lb, model.ub, model.integrality, q.deadline, backend)
    made = list(at_hand)
    if ans.x is not None and np.all(np.isfinite(ans.x)):
        made += [int(model.objects[p]) for p in inside if ans.x[r.start + p] > 0.5]
    return ans, ans.bound, sorted(made, key=dishes.index)


def _select(ctx: Context, dishes: list[int], m: int, budget: int | None, c1, c2, deadline: Deadline, backend: str):
    """The best set of at least ``m`` dishes and its tree: phase 1 (:func:`_choose`) picks the set
    and proves a lower bound for every set; phase 2 solves the meal of that set by the planning
    core (its tree, validated later). Optimal when phase 1 is optimal and its bound meets the meal's
    proved optimum. Phase 1 may take half of the time left, phase 2 the rest."""
    ans, bound, made = _choose(ctx, dishes, m, budget, c1, deadline.share(2), backend)
    outcome = ans if isinstance(ans, Outcome) else ans.outcome
    if outcome is Outcome.INFEASIBLE:
        return Solution(Status.UNREACHABLE, message="the selection model is infeasible"), [], []
    if outcome is Outcome.ERROR or not made:
        status = Status.SOLVER_ERROR if outcome is Outcome.ERROR else Status.TIME_LIMIT_NO_TREE
        return Solution(status, best_bound=bound, message=getattr(ans, "message", "")), [], []
    ext = Extension(ctx)
    meal = ext.build(ext.all_of(made, "the chosen dishes"))
    rows = [(meal.vector(np.ones(ctx.foon.n_units), pseudo=0.0), float(budget))] if budget is not None else []
    sol = meal.solve(meal.vector(c1), meal.vector(c2) if c2 is not None else None, deadline.share(), backend=backend,
                     rows=rows)
    units, _ = meal.split(sol.units)
    # the meal's bound holds for the chosen set only, and phase 1's "optimal" may be within a MIP
    # gap (--mip-gap): only phase 1's own bound holds for every set
    sol.best_bound = bound
    if not sol.status.has_tree:
        return sol, [], []
    value = plan_cost(c1, units)
    proved = (outcome is Outcome.OPTIMAL and sol.status is Status.OPTIMAL and bound is not None
              and closes(value, bound, is_integral(c1)))
    sol.gap = 0.0 if proved else gap(value, sol.best_bound)
    sol.status = Status.OPTIMAL if proved else (Status.TIME_LIMIT if outcome is Outcome.LIMIT else Status.FEASIBLE)
    sol.proof = "selection model's bound meets the chosen dishes' proved meal" if proved else ""
    return sol, units, made


def _own_trees(ctx: Context, table: list[Dish], m: int, budget: int | None, c1, bound: float | None,
               exactly: bool):
    """When the selection gives no tree in time: the union of the own trees of the ``m`` makeable
    dishes cheapest alone (their own proved or best values, ties by number), if it fits the budget
    and the validator runs it for each of them; else None. Its bound is the selection's, or the
    ``m``-th least of the dishes' own lower bounds (a joint tree makes each of its dishes, so it costs
    at least what the costliest of them costs alone), whichever is higher. When that bound meets the
    union and ``m`` dishes were asked for (``exactly``), the union is proved the best ``m`` dishes
    (``--dishes 1``: the cheapest dish's own optimum); else its status is ``time_limit``."""
    own = sorted((d for d in table if d.alone is not None and d.alone.status.has_tree),
                 key=lambda d: (plan_cost(c1, d.alone.unit_ids), d.number))[:m]
    units = list(dict.fromkeys(u for d in own for u in d.alone.unit_ids))
    if len(own) < m or (budget is not None and len(units) > budget):
        return None
    steps = [ctx.foon.units[u] for u in units]
    if not all(validate(steps, ctx.kitchen, d.goal, ctx.semantics, ctx.utensils).valid for d in own):
        return None
    lows = sorted(_lower(ctx, d, c1) for d in table if d.makeable)
    best = max(lows[m - 1], bound if bound is not None else 0.0)
    value = plan_cost(c1, units)
    if exactly and closes(value, best, is_integral(c1)):
        sol = Solution(Status.OPTIMAL, units, objective=value, best_bound=best, gap=0.0,
                       source="the dishes' own trees")
        sol.proof = (f"the {ordinal(m)} least of the dishes' own lower bounds" if m > 1 else
                     "the least of the dishes' own lower bounds") + " meets the union of their trees"
        return sol, units, [d.goal_id for d in sorted(own, key=lambda d: d.number)]
    sol = Solution(Status.TIME_LIMIT, units, objective=value, best_bound=best, gap=gap(value, best),
                   source="the dishes' own trees")
    return sol, units, [d.goal_id for d in sorted(own, key=lambda d: d.number)]


def _whole(n) -> bool:
    """A whole number (an int, or a float without a fraction), not a bool or a string."""
    return (isinstance(n, (int, float, np.integer, np.floating)) and not isinstance(n, bool)
            and math.isfinite(n) and int(n) == n)


def _lower(ctx: Context, d: Dish, c1) -> float:
    """A proved lower bound on one dish's own cost: its optimum, else its search's bound, and at
    least the cheapest unit that makes it when the kitchen lacks it (a tree runs one of them)."""
    a = d.alone
    if a is not None and a.status is Status.OPTIMAL:
        return plan_cost(c1, a.unit_ids)
    found = a.stats.get("best_bound") if a is not None else None
    # a dish on hand, or free under the semantics (a bare tool in course), may cost nothing
    makers = [] if ctx.available[d.goal_id] else ctx.foon.producers[d.goal_id]
    least = min((float(c1[u]) for u in makers), default=0.0)
    return max(float(found) if found is not None else 0.0, least, 0.0)


def menu(ctx: Context, goal_ids: Sequence[int], dishes: int | None = None, max_units: int | None = None, *,
         objective: str = "units", costs: dict[str, float] | None = None, limits: Limits | None = None,
         time_limit: float | None = None, mip_gap: float | None = None, backend: str = "highs") -> MenuResult:
    """Which dishes can be made, and the best ``dishes`` of them within ``max_units`` FOON units.

    Parameters
    ----------
    ctx : Context
    goal_ids : sequence of int
        The candidate dishes (a goals file's goals), in order; repeats are dropped.
    dishes : int, optional
        How many dishes to choose (``M``). Without it, the most dishes within ``max_units``.
    max_units : int, optional
        The unit budget of the joint tree (FOON units; pseudo-units do not count).
    objective, costs
        What the joint tree minimises (:data:`~foon_opt.retrieval.ilp.OBJECTIVES`).
    limits, time_limit, mip_gap, backend
        One limit for the whole menu: the dishes alone share its first half, the
        selection models (one per number of dishes tried) the rest.

    Returns
    -------
    MenuResult

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> r = menu(ctx, [goal, 2], dishes=1)          # the cracked egg alone is one unit
    >>> r.status.value, [d.goal.label for d in r.chosen], r.tree.n_units
    ('optimal', ['bowl'], 1)
    >>> menu(ctx, [goal, 2], max_units=2).wanted      # both fit in 2 units
    2
    """
    if dishes is None and max_units is None:
        raise InputError("a menu needs how many dishes (dishes=M, --dishes M) or a unit budget "
                         "(max_units=B, --max-units B), or both")
    if dishes is not None and (not _whole(dishes) or dishes < 1):
        raise InputError(f"dishes must be a whole number of at least 1, got {dishes!r}"
                         + (" (the dishes to choose from go to goals=[...])" if isinstance(dishes, str) else ""))
    if max_units is not None and (not _whole(max_units) or max_units < 0):
        raise InputError(f"max_units must be a whole number >= 0, got {max_units!r}")
    ids = list(dict.fromkeys(int(g) for g in goal_ids))
    if not ids:
        raise InputError("a menu needs at least one dish (a goals file with goals of this FOON)")
    c1, c2 = objective_costs(ctx, objective, costs)
    ctx.prepare()
    t0 = time.perf_counter()
    limits = limits or Limits(time_limit, mip_gap)
    # one limit for the whole menu: the dishes alone share its first half, the selections the rest
    deadline = limits.start()
    keep = 0.0 if limits.time_limit is None else limits.time_limit / 2
    table = []
    for n, g in enumerate(ids, 1):
        ok = is_reachable(ctx, g)
        alone = retrieve_ilp(ctx, g, objective, costs, limits=deadline.share(len(ids) - n + 1, keep=keep),
                             backend=backend) if ok else None
        table.append(Dish(n, ctx.foon.objects[g], g, ok, alone))
    makeable = [d.goal_id for d in table if d.makeable]
    res = MenuResult(Status.UNREACHABLE, table, dishes, max_units, objective)
    wanted = [dishes] if dishes is not None else list(range(1, len(makeable) + 1))
    if dishes is not None and dishes > len(makeable):
        res.message = (f"proved: only {len(makeable)} of the {len(ids)} dishes can be made at all (forward "
                       f"reachability from the kitchen), fewer than {dishes}")
        res.seconds = time.perf_counter() - t0
        return res
    best = None
    for m in wanted:
        sol, units, taken = _select(ctx, makeable, m, max_units, c1, c2, deadline, backend)
        res.curve.append((m, plan_cost(c1, units) if sol.status.has_tree else None, sol.status.value))
        if sol.status is Status.UNREACHABLE or not sol.status.has_tree:
            if best is None:
                best = (m, sol, units, taken)
            break
        best = (m, sol, units, taken)
        if sol.status is not Status.OPTIMAL:
            break                                     # the next M would rest on an unproved step
    m, sol, units, taken = best
    fallback = None
    if sol.status is Status.TIME_LIMIT_NO_TREE:
        fallback = _own_trees(ctx, table, m, max_units, c1, sol.best_bound, dishes is not None)
        if fallback is not None:
            sol, units, taken = fallback
            res.curve[-1] = (m, plan_cost(c1, units), sol.status.value)
    unsettled = ""
    if dishes is None and sol.status is Status.OPTIMAL and m < len(makeable):
        # "the most dishes" is proved only when m + 1 dishes are proved not to fit
        nxt = res.curve[-1]
        if not (nxt[0] == m + 1 and nxt[2] == Status.UNREACHABLE.value):
            limit = nxt[2] in (Status.TIME_LIMIT.value, Status.TIME_LIMIT_NO_TREE.value)
            sol.status, sol.proof = (Status.TIME_LIMIT if limit else Status.FEASIBLE), ""
            unsettled = f" ({m + 1} dishes: {nxt[2]}, so {m} is not proved the most)"
    res.seconds = time.perf_counter() - t0
    res.wanted = m if sol.status.has_tree else dishes
    res.status = sol.status
    stats, _ = solution_stats(sol, objective)
    res.stats = {k: v for k, v in stats.items() if v is not None}
    if not sol.status.has_tree:
        if sol.status is Status.UNREACHABLE:
            res.message = (f"proved: no {counted(m, 'dish', 'dishes')} can be made with at most "
                           f"{counted(max_units, 'unit')} (the model is infeasible)" if max_units is not None else
                           f"proved: no {counted(m, 'dish', 'dishes')} can be made together")
        else:
            res.message = claim(sol, objective)
        return res
    for d in table:
        d.chosen = d.goal_id in taken
    budget = f" within {counted(max_units, 'unit')}" if max_units is not None else ""
    own = f"the union of the own trees of the {m} dishes" if m != 1 else "the own tree of the dish"
    what = (f"the best {counted(m, 'dish', 'dishes')}{budget}: the selection gave no tree in time, and {own} "
            f"cheapest alone meets the bound" if fallback is not None and sol.status is Status.OPTIMAL else
            f"{counted(m, 'dish', 'dishes')}{budget}, not proved the best{'' if dishes else ' nor the most'}: the "
            f"selection gave no tree in time, so this is {own} cheapest alone" if fallback is not None else
            f"the best {counted(m, 'dish', 'dishes')}{budget}" if dishes is not None else
            f"the most dishes{budget}: {m}" + (f" ({m + 1} do not fit, proved)"
                                                 if m < len(makeable) and res.curve[-1][2] == "unreachable" else
                                                 " (every makeable dish)" if m == len(makeable) else unsettled))
    res.message = f"{what}; " + claim(sol, objective)
    res.tree = meal_finish(ctx, "menu", taken, sol.status, units, res.seconds, res.stats, res.message,
                           objective=objective, separate=[next(d.alone for d in table if d.goal_id == g)
                                                          for g in taken])
    res.tree.value = plan_cost(c1, res.tree.unit_ids)
    if not res.tree.valid:   # a hard check, kept under python -O
        raise RuntimeError("internal error: the menu's tree does not run on the FOON; please report it")
    return res


def menu_text(res: MenuResult) -> str:
    """The menu's report: every dish (makeable or not, its own optimum, chosen ``*``), the curve
    of joint optima, the choice and its tree.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> print(menu_text(menu(ctx, [goal, 2], dishes=1)).splitlines()[2])
        1. egg (scrambled; in [bowl])  makeable, 2 units alone
    """
    lines = [f"menu      {len(res.makeable)} of {len(res.dishes)} dishes can be made; objective '{res.objective}'"
             + (f"; budget {counted(res.max_units, 'unit')}" if res.max_units is not None else ""), "dishes"]
    for d in res.dishes:
        if d.alone is not None and d.alone.status.has_tree:
            # a value is "alone" only when proved; under a limit it is the best tree found, an upper bound
            proved = d.alone.status is Status.OPTIMAL
            n = d.alone.n_units
            alone = (f"makeable, {counted(n, 'unit')} alone"
                     + ("" if proved else f" (the best found: {d.alone.status.value}, not proved)"))
        else:
            alone = "makeable" if d.makeable else "cannot be made (proved)"
        lines.append(f"  {'*' if d.chosen else ' '}{d.number:>2}. {cut(d.goal.describe(), 100)}  {alone}")
    if len(res.curve) > 1:
        lines.append("joint optimum by number of dishes: " + ", ".join(
            f"{m}: {v:g}" if v is not None else f"{m}: none fits (proved)" if s == "unreachable" else f"{m}: {s}"
            for m, v, s in res.curve))
    lines.append(f"status    {res.status.value}: {res.message}")
    if res.tree is not None:
        lines.append(f"chosen    {', '.join(d.goal.label for d in res.chosen)}: "
                     f"{counted(res.tree.n_units, 'unit')} together "
                     f"(alone {_alone_total(res.chosen)}), reliability {res.tree.reliability:.4g}")
    return "\n".join(lines)


def _alone_total(chosen: list[Dish]) -> str:
    """The chosen dishes' own tree sizes added up; "?" when one of them has no tree of its own."""
    sizes = [d.alone.n_units if d.alone is not None else None for d in chosen]
    return "?" if None in sizes else str(sum(sizes))
