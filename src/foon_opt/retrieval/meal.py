"""A whole meal in one tree: every goal made, each shared unit paid once, the optimum proved.

``ilp``
    one model: the planning problem extended by a virtual goal that needs every dish
    (:meth:`.Extension.all_of`). Its optimum is the cheapest tree that makes all of them
    (a unit two dishes need is in the tree, and paid, once); ``optimal`` is a proof.
``iddfs``, ``iddfs-full``, ``h1``, ``h2``
    run goal by goal; the union of their trees is the meal's tree, validated for every goal
    and scored by the same objective (never claimed optimal).

The saving is the sum of the separate trees' values (the separate optima for the ILP)
minus the meal tree's value; it is stated as proved only when every separate optimum and the
meal's optimum are proved. Which goals each unit serves comes from the tree itself: for each
goal, the first achievers it needs when the tree runs in its execution order
(:func:`~foon_opt.planning.plans.trim_plan`).

Every tree is judged by the validator once per goal on the real FOON; the meal's validity
under a semantics is the first goal that cannot be made, else a report that every goal can.
"""
from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, fields

from ..errors import InputError
from ..model import ObjectNode
from ..planning.limits import Limits
from ..planning.plans import plan_cost, trim_plan
from ..planning.status import Status, judged
from ..semantics import Semantics
from .context import Context
from .extend import Extension
from .ilp import claim, objective_costs, retrieve_ilp, solution_stats
from .result import Result, Validity, blocking_lines, finish
from .unreachable import is_reachable, unreachable_message

__all__ = ["MealResult", "retrieve_meal", "meal_text", "serving", "tree_lines"]


@dataclass(repr=False)
class MealResult(Result):
    """A :class:`Result` for a meal: the tree that makes every goal of ``goals``.

    ``goal`` is the first goal (for code that expects one); ``goal_ids`` are the FOON ids;
    ``serves`` maps each unit id to the 0-based indices of the goals it serves; ``separate``
    holds each goal's own result (the separate optimum for the ILP, the heuristic's tree
    otherwise); ``value`` is the meal tree's objective value, ``separate_total`` the sum of
    the separate values and ``saving`` their difference (None when a goal has no tree that runs:
    that goal's ``separate_values`` entry is None too);
    ``saving_proved`` says whether every value in it is a proved optimum."""

    goals: list[ObjectNode] = field(default_factory=list)
    goal_ids: list[int] = field(default_factory=list)
    serves: dict[int, list[int]] = field(default_factory=dict)
    separate: list[Result] = field(default_factory=list)
    objective: str = "units"
    value: float | None = None
    separate_values: list[float | None] = field(default_factory=list)
    separate_total: float | None = None
    saving: float | None = None
    saving_proved: bool = False

    def __repr__(self) -> str:
        tree = f", {self.n_units} units" if self.status.has_tree else ""
        return f"<MealResult {self.method} {len(self.goals)} goals: {self.status.value}{tree}>"

    def __str__(self) -> str:
        return meal_text(self)

    @property
    def shared(self) -> list[int]:
        """Units that serve more than one goal."""
        return [u for u in self.unit_ids if len(self.serves.get(u, ())) > 1]

    def to_dict(self) -> dict:
        d = super().to_dict()
        d.update(goals=[g.to_dict() for g in self.goals], objective=self.objective, value=self.value,
                 separate_total=self.separate_total, saving=self.saving, saving_proved=self.saving_proved,
                 serves={str(u): [i + 1 for i in gs] for u, gs in self.serves.items()},
                 separate=[{"goal": g.label, "status": r.status.value,
                            "n_units": r.n_units if r.status.has_tree else None,
                            "value": v} for g, r, v in zip(self.goals, self.separate,
                                                    self.separate_values or [None] * len(self.separate))])
        return d


def serving(ctx: Context, unit_ids: Sequence[int], goal_ids: Sequence[int]) -> dict[int, list[int]]:
    """For each unit of a tree in an execution order, the indices of the goals it serves: the
    first achievers a goal needs when the tree runs in that order.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> serving(ctx, [0, 1], [goal, 2])          # the cracked egg (object 2) needs unit 0 only
    {0: [0, 1], 1: [0]}
    """
    out: dict[int, list[int]] = {int(u): [] for u in unit_ids}
    for i, g in enumerate(goal_ids):
        for u in trim_plan(ctx.problem(int(g)), [int(u) for u in unit_ids]):
            out[u].append(i)
    return out


def _combined(per_goal: list[Result]) -> Validity:
    """The meal's verdict per semantics: the first goal whose tree cannot run, else the last."""
    def judge_under(semantics: Semantics):
        reports = [r.validity[semantics.value] for r in per_goal]
        return next((r for r in reports if not r.valid), reports[-1])

    return Validity(judge_under)


def meal_finish(ctx: Context, method: str, goal_ids: Sequence[int], status: Status, unit_ids: Sequence[int],
                seconds: float, stats: dict | None = None, message: str = "", judge_ctx: Context | None = None,
                **extra) -> MealResult:
    """Judge a meal tree once per goal (from ``judge_ctx``'s kitchen, default ``ctx``'s), put it
    in an execution order, and say which goals each unit serves."""
    jc = judge_ctx or ctx
    per_goal = [finish(jc, method, g, status, list(unit_ids), seconds, stats, message=message) for g in goal_ids]
    first = per_goal[0]
    res = MealResult(**{f.name: getattr(first, f.name) for f in fields(Result)},
                     goals=[ctx.foon.objects[g] for g in goal_ids], goal_ids=list(goal_ids), **extra)
    res.validity = _combined(per_goal)
    # one goal's judgement may pass where another's fails: the meal's status is the whole tree's
    res.status = judged(status, res.valid)
    order = next((r.unit_ids for r in per_goal if r.validity[jc.semantics.value].valid), None)
    if order is not None:
        res.unit_ids, res.units = list(order), [ctx.foon.units[u] for u in order]
        res.serves = serving(jc, order, goal_ids)
    return res


def _goal_ids(goal_ids: Sequence[int]) -> list[int]:
    ids = list(dict.fromkeys(int(g) for g in goal_ids))
    if not ids:
        raise InputError("a meal needs at least one goal")
    return ids


def retrieve_meal(ctx: Context, goal_ids: Sequence[int], method: str = "ilp", *, objective: str = "units",
                  costs: dict[str, float] | None = None, limits: Limits | None = None,
                  time_limit: float | None = None, mip_gap: float | None = None, backend: str = "highs",
                  **options) -> MealResult:
    """One task tree that makes every goal of ``goal_ids``.

    Parameters
    ----------
    ctx : Context
    goal_ids : sequence of int
        The dishes (repeats are dropped, order kept).
    method : str
        ``ilp`` (one model, the proved optimum) or a heuristic (goal by goal, the union).
    objective, costs
        What the ILP minimises, and what every method's tree is scored by
        (:data:`~foon_opt.retrieval.ilp.OBJECTIVES`).
    limits, time_limit, mip_gap, backend
        For the ILP: one limit for the whole meal. The separate optima share its first half,
        and the meal's own model gets the rest.
    **options
        A heuristic's own options (``count`` for ``h2``); for the ILP ``ilp_backend``, which
        solves each dish alone.

    Returns
    -------
    MealResult
        ``optimal`` only with a proof; ``unreachable`` (proved) when a goal cannot be made,
        the message naming which and why.

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> m = retrieve_meal(ctx, [goal, 2])        # scrambled egg and the cracked egg: 2 units, not 3
    >>> m.status.value, m.n_units, m.separate_total, m.saving, m.saving_proved
    ('optimal', 2, 3.0, 1.0, True)
    """
    from .registry import RETRIEVERS, check_method

    check_method(method)
    ids = _goal_ids(goal_ids)
    c1, c2 = objective_costs(ctx, objective, costs)
    ctx.prepare()
    blocked = [g for g in ids if not is_reachable(ctx, g)]
    if method != "ilp":
        return _per_goal(ctx, ids, method, objective, c1, RETRIEVERS[method], options)
    limits = limits or Limits(time_limit, mip_gap)
    # one limit for the whole meal: the separate dishes share its first half (what one leaves
    # passes to the next), and the joint model gets all that is left, at least half
    deadline = limits.start()
    keep = 0.0 if limits.time_limit is None else limits.time_limit / 2
    # each dish alone by the chosen ILP backend (``ilp_backend`` in ``options``); the meal's own
    # model is an extended problem, which the first-achiever MIP solves
    separate = [retrieve_ilp(ctx, g, objective, costs, backend=backend,
                             limits=deadline.share(len(ids) - i, keep=keep),
                             ilp_backend=options.get("ilp_backend", "auto"))
                for i, g in enumerate(ids)]
    t0 = time.perf_counter()
    extra = {"objective": objective, "separate": separate}
    if blocked:
        return _blocked(ctx, ids, blocked, "ilp", time.perf_counter() - t0, extra)
    ext = Extension(ctx)
    meal = ext.build(ext.all_of(ids, "the meal"))
    sol = meal.solve(meal.vector(c1), meal.vector(c2) if c2 is not None else None, deadline.share(),
                     backend=backend)
    seconds = time.perf_counter() - t0
    stats, timings = solution_stats(sol, objective)
    stats["goals"] = len(ids)
    units, _ = meal.split(sol.units)
    said = claim(sol, objective)
    if sol.status is Status.OPTIMAL:
        said += f"; one model over all {len(ids)} goals: no other tree making every goal is cheaper"
    res = meal_finish(ctx, "ilp", ids, sol.status, units, seconds, stats, said, **extra)
    res.timings = timings
    if res.status.has_tree and not res.valid:   # a hard check, kept under python -O
        raise RuntimeError(f"internal error: the meal tree does not run on the FOON: "
                           f"{res.validity[ctx.semantics.value].reason}; please report it")
    _score(res, c1, all(r.status is Status.OPTIMAL for r in separate) and sol.status is Status.OPTIMAL)
    return res


def _runs(r: Result) -> bool:
    """Whether a separate result is a usable tree: one that the validator says runs (a heuristic's
    ``cannot_run`` tree is shown, but a saving measured against it would be against no tree)."""
    return r.status.has_tree and r.valid


def _score(res: MealResult, c1, proved: bool) -> None:
    if not res.status.has_tree:
        return
    res.value = plan_cost(c1, res.unit_ids)
    res.separate_values = [plan_cost(c1, r.unit_ids) if _runs(r) else None for r in res.separate]
    if all(v is not None for v in res.separate_values):
        res.separate_total = float(sum(res.separate_values))
        res.saving = res.separate_total - res.value
        res.saving_proved = proved
    res.stats["meal_value"] = res.value


def _blocked(ctx: Context, ids: list[int], blocked: list[int], method: str, seconds: float, extra: dict
             ) -> MealResult:
    parts = []
    for g in blocked:
        _, why = unreachable_message(ctx, g)
        parts.append(f"{ctx.foon.objects[g].describe()}: {why}")
    # the goals that cannot be made come first: a table cuts a long message (compare's why_not)
    message = (f"proved: no tree makes every goal; {len(blocked)} of the {len(ids)} goals cannot be made: "
               + " ".join(parts) + " (foon-opt menu chooses among the dishes that can be made)")
    blockers = sorted({b for g in blocked for b in unreachable_message(ctx, g)[0]})
    res = meal_finish(ctx, method, ids, Status.UNREACHABLE, [], seconds, {"goals": len(ids)}, message, **extra)
    res.blockers = [ctx.foon.objects[b] for b in blockers]
    return res


def _per_goal(ctx: Context, ids: list[int], method: str, objective: str, c1, run, options) -> MealResult:
    separate = [run(ctx, g, **options) for g in ids]
    seconds = sum(r.seconds for r in separate)
    extra = {"objective": objective, "separate": separate}
    missing = [g for g, r in zip(ids, separate) if not _runs(r)]
    proved = [g for g in missing if not is_reachable(ctx, g)]
    if proved:
        return _blocked(ctx, ids, proved, method, seconds, extra)
    no_tree = [g for g, r in zip(ids, separate) if not r.status.has_tree]
    broken = [g for g in missing if g not in no_tree]
    cannot = (f"; {method}'s own tree for {_names(ctx, broken)} cannot run, so no saving is measured"
              if broken else "")
    if no_tree:
        return meal_finish(ctx, method, ids, Status.NOT_FOUND, [], seconds, {"goals": len(ids)},
                           f"{method} found no tree for {_names(ctx, no_tree)}{cannot}, though every goal is "
                           "reachable; try --method ilp", **extra)
    # every goal has a tree, some that cannot run: the union is still the heuristic's meal tree, shown
    # as a single goal's cannot_run tree is, and judged per goal like any meal tree (so cannot_run, unless
    # another goal's tree supplies what was missing); the message says whose trees cannot run
    union = list(dict.fromkeys(u for r in separate for u in r.unit_ids))
    message = (f"the union of {method}'s trees, one goal at a time ({len(union)} distinct units of "
               f"{sum(r.n_units for r in separate)}){cannot}; no optimality claim")
    res = meal_finish(ctx, method, ids, Status.FEASIBLE, union, seconds, {"goals": len(ids)}, message, **extra)
    _score(res, c1, False)
    return res


def _names(ctx: Context, goal_ids: list[int]) -> str:
    return "; ".join(ctx.foon.objects[g].describe() for g in goal_ids)


def meal_text(res: MealResult, recipe=None) -> str:
    """The report of a meal: the goals (and whether the tree makes each), the saving against the
    separate trees, then the steps, each with the goals it serves (``[1 2]``).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> print(meal_text(retrieve_meal(ctx, [goal, 2])).splitlines()[5])
      separate trees 2 + 1 = 3; the meal 2: saves 1 (proved)
    """
    sem = res.semantics.value
    lines = [f"method    {res.method} ({sem} semantics), a meal of {len(res.goals)} goals",
             f"status    {res.status.value}: {res.message}", "goals"]
    values = res.separate_values or [None] * len(res.goals)
    for i, (g, sep, v) in enumerate(zip(res.goals, res.separate or [None] * len(res.goals), values), 1):
        alone = (f"{v:g} alone" if v is not None else sep.status.value if sep is not None else "")
        lines.append(f"  {i:>2}. {g.describe()}  [{alone}]")
    if res.separate_total is not None and res.value is not None:
        vals = " + ".join(f"{v:g}" for v in values)
        lines.append(f"  separate trees {vals} = {res.separate_total:g}; the meal {res.value:g}: saves "
                     f"{res.saving:g}" + (" (proved)" if res.saving_proved else " (not proved optimal)"))
    head = (f"units     {res.n_units}   reliability {res.reliability:.6g}   total inputs {res.total_inputs}   "
            f"shared by several goals {len(res.shared)}") if res.status.has_tree else ""
    return "\n".join(lines + tree_lines(res, recipe, head, lambda u: " ".join(str(i + 1) for i in res.serves.get(u, [])),
                                         "yes, every goal is made"))


def tree_lines(res: Result, recipe, head: str, tag, runs: str = "yes") -> list[str]:
    """The part of a report after the status line: ``head`` (the units line), the verdict under each
    semantics, then the recipe or one line a step (``[tag(unit id)] motion: inputs -> outputs``), or,
    without a tree, the blocking objects."""
    if not res.status.has_tree:
        return blocking_lines(res.blockers)
    lines = [head] + [f"valid     {name:<7} " + (runs if rep.valid else f"NO: {rep.reason}")
                      for name, rep in res.validity.items()] + [""]
    if recipe is not None:
        return lines + recipe.lines()
    return lines + [f"  {step:>3}. [{tag(u)}] {unit.describe()}"
                    for step, (u, unit) in enumerate(zip(res.unit_ids, res.units), 1)]
