"""Recipe variants: the best tree over every object a pattern matches, avoiding what must be avoided.

A :class:`~foon_opt.goal_patterns.GoalPattern` ("a salad bowl with avocado and salt, without black
pepper") matches several objects of the FOON; an :class:`~foon_opt.retrieval.avoid.Avoidance`
forbids units for the whole tree. :func:`retrieve_variants` answers with one
:class:`VariantResult`:

``ilp``
    one model over all matches: the planning problem of the allowed units, extended by a
    virtual goal with one zero-cost pseudo-unit per match (:meth:`.Extension.any_of`). Its
    optimum is the best tree over all matches, and ``optimal`` is a proof that no other match
    is better.
``iddfs``, ``iddfs-full``, ``h1``, ``h2``
    run per match on the FOON of the allowed units (:func:`.avoid.restricted_view`); the best
    valid tree by the objective (ties by match order) is reported, never claimed optimal.

Every tree is validated on the real FOON; when no tree exists the report says why per match.
"""
from __future__ import annotations

import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, fields, replace

from ..errors import InputError
from ..goal_patterns import GoalPattern
from ..model import ObjectNode
from ..planning.bounds import relevant_units
from ..planning.limits import Limits
from ..planning.plans import plan_cost
from ..planning.status import Status
from .avoid import Avoidance, restricted_view
from .context import Context
from .extend import Extension
from .ilp import claim, objective_costs, solution_stats
from .result import Result, finish, result_text
from .unreachable import is_reachable, unreachable_message

__all__ = ["Variant", "VariantResult", "retrieve_variants", "variant_text", "why_blocked"]


@dataclass
class Variant:
    """One matching object and what the method found for it."""

    number: int                      # 1-based, in match order
    goal: ObjectNode
    goal_id: int
    reachable: bool                  # under the avoidance (forward reachability: a proof either way)
    status: str | None = None        # per-match result (heuristics; None for the one-model ILP)
    n_units: int | None = None
    reliability: float | None = None
    valid: bool | None = None
    why: str = ""                    # when not reachable: what blocks it

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in ("number", "reachable", "status", "n_units", "reliability", "valid", "why")}
        return {"goal": self.goal.to_dict(), **d}


@dataclass(repr=False)
class VariantResult(Result):
    """A :class:`Result` for the chosen match, with the pattern, the avoidance and every match.

    ``chosen`` indexes ``variants`` (0-based here; :meth:`to_dict` gives the 1-based ``number``
    of the chosen variant, as the report does); ``per_match`` holds a heuristic's result for
    each match (empty for the one-model ILP); ``n_forbidden`` counts the FOON units the
    avoidance removes."""

    pattern: GoalPattern | None = None
    avoid: Avoidance = field(default_factory=Avoidance)
    variants: list[Variant] = field(default_factory=list)
    chosen: int | None = None        # index into variants
    n_forbidden: int = 0
    per_match: list[Result] = field(default_factory=list)   # a heuristic's result for each match

    def __str__(self) -> str:
        return variant_text(self)

    @property
    def query(self) -> str:
        """What was asked, in one line: the pattern (or the goals) and every avoided item."""
        if self.pattern is not None:
            text = self.pattern.describe()
            more = sorted(self.avoid.motions - set(self.pattern.avoid_motions))
        else:
            text = "; ".join(dict.fromkeys(v.goal.describe() for v in self.variants)) or self.goal.describe()
            more = sorted(self.avoid.motions)
            if self.avoid.ingredients:
                text += "; without " + ", ".join(sorted(self.avoid.ingredients))
        return text + (f"; avoiding {', '.join(more)}" if more else "")

    def to_dict(self) -> dict:
        d = super().to_dict()
        d.update(pattern=self.pattern.to_dict() if self.pattern else None,
                 avoid={"ingredients": sorted(self.avoid.ingredients), "motions": sorted(self.avoid.motions)},
                 forbidden_units=self.n_forbidden, variants=[v.to_dict() for v in self.variants],
                 chosen=None if self.chosen is None else self.chosen + 1)
        return d


def _wrap(res: Result, **extra) -> VariantResult:
    return VariantResult(**{f.name: getattr(res, f.name) for f in fields(Result)}, **extra)


# -- why a match cannot be made ----------------------------------------------------------------------

def _reachable_under(ctx: Context, goal: int, avoid: Avoidance) -> bool:
    return bool(Extension(ctx, avoid.allowed(ctx.foon)).build(goal).reached()[goal])


def why_blocked(ctx: Context, goal: int, avoid: Avoidance) -> str:
    """Why ``goal`` cannot be made under ``avoid``, in one paragraph: unreachable even without
    the avoidance (its blocking objects), or which avoided items are in the way and which one,
    lifted alone, would make it reachable.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> print(why_blocked(ctx, goal, Avoidance(motions={"crack"})))
    reachable without the avoidance; it removes 1 unit on the way (1 with motion crack); lifting the motion crack alone makes it reachable. Blocking objects (only avoided units make them): bowl (contains egg)
    """
    if not is_reachable(ctx, goal):
        return ("unreachable even without the avoidance: " if avoid else "") + unreachable_message(ctx, goal)[1]
    forbidden = avoid.forbidden(ctx.foon)
    on_way = [u for u in relevant_units(ctx.problem(goal)).tolist() if forbidden[u]]
    reasons = Counter(avoid.why(ctx.foon.units[u]) for u in on_way)
    said = ", ".join(f"{n} with {r}" for r, n in sorted(reasons.items()))
    parts = [f"reachable without the avoidance; it removes {len(on_way)} unit{'s' if len(on_way) != 1 else ''} "
             f"on the way ({said})"]
    lifts = [(k, n) for k, n in avoid.items() if _reachable_under(ctx, goal, avoid.without_item(k, n))]
    if lifts:
        parts.append("lifting " + " or ".join(f"the {k} {n}" for k, n in lifts) + " alone makes it reachable")
    else:
        parts.append("no single avoided item, lifted alone, makes it reachable")
    text = "; ".join(parts) + "."
    blockers = Extension(ctx, avoid.allowed(ctx.foon)).build(goal).unreachability().blockers
    if blockers:
        names = "; ".join(ctx.foon.objects[b].describe() for b in blockers[:8])
        text += (f" Blocking objects (only avoided units make them): {names}"
                 + (f" and {len(blockers) - 8} more" if len(blockers) > 8 else ""))
    return text


# -- the retrieval ---------------------------------------------------------------------------------

def _matches(ctx: Context, what) -> tuple[GoalPattern | None, list[int]]:
    if isinstance(what, GoalPattern):
        return what, what.matches(ctx.foon)
    ids = [int(what)] if isinstance(what, (int,)) or hasattr(what, "__index__") else [int(g) for g in what]
    if not ids:
        raise InputError("retrieve_variants needs a pattern or at least one goal object id")
    return None, ids


def retrieve_variants(ctx: Context, what: GoalPattern | int | Sequence[int], method: str = "ilp", *,
                      avoid: Avoidance | None = None, objective: str = "units",
                      costs: dict[str, float] | None = None, **options) -> VariantResult:
    """The best tree over every match of a pattern (or over the given goal ids), avoiding
    ``avoid`` plus the pattern's own ``without`` and ``avoid_motions``.

    Parameters
    ----------
    ctx : Context
    what : GoalPattern, int or sequence of int
        The pattern, or the goal object ids to choose among.
    method : str
        ``ilp`` (one model, a proof over all matches) or a heuristic (per match).
    avoid : Avoidance, optional
        Further ingredients and motions to avoid.
    objective, costs
        What "best" means (:data:`~foon_opt.retrieval.ilp.OBJECTIVES`): the ILP minimises it,
        the heuristics' trees are ranked by it.
    **options
        For the ILP ``limits``, ``time_limit``, ``mip_gap``, ``backend`` (``ilp_backend`` is
        accepted; the model over every match is always solved by ``milp``); for a heuristic its
        own options (``count`` for ``h2``).

    Returns
    -------
    VariantResult
        ``unreachable`` with the reason per match when no match can be made (or, with
        ``variants`` empty, when nothing matches: the message names the closest objects).

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> r = retrieve_variants(ctx, GoalPattern("bowl", with_=["egg"]))
    >>> r.status.value, r.n_units, r.goal.describe()
    ('optimal', 1, 'bowl (contains egg)')
    """
    from .registry import RETRIEVERS, check_method

    check_method(method)
    pattern, matches = _matches(ctx, what)
    avoid = Avoidance.of(pattern, avoid.motions if avoid else (), avoid.ingredients if avoid else ())
    objective_costs(ctx, objective, costs)          # a bad objective is bad input, whatever the method
    n_forbidden = int(avoid.forbidden(ctx.foon).sum())
    extra = {"pattern": pattern, "avoid": avoid, "n_forbidden": n_forbidden}
    if not matches:
        goal = ObjectNode.make(pattern.label, pattern.states, pattern.with_, pattern.container)
        return VariantResult(method, goal, Status.UNREACHABLE, semantics=ctx.semantics, stats={"matches": 0},
                             message="nothing to make: " + pattern.closest(ctx.foon), **extra)
    ctx.prepare()
    if method == "ilp":
        return _one_model(ctx, matches, avoid, objective, costs, extra, **options)
    return _per_match(ctx, matches, avoid, method, objective, costs, extra, RETRIEVERS[method], options)


def _variants(ctx: Context, matches: list[int], reached) -> list[Variant]:
    return [Variant(k + 1, ctx.foon.objects[m], m, bool(reached[m])) for k, m in enumerate(matches)]


def _explain(ctx: Context, variants: list[Variant], avoid: Avoidance) -> str:
    for v in variants:
        if not v.reachable:
            v.why = why_blocked(ctx, v.goal_id, avoid)
    what = "the matching object" if len(variants) == 1 else f"any of the {len(variants)} matching objects"
    under = " under the avoidance (forward reachability over the allowed units)" if avoid else \
        " (forward reachability from the kitchen)"
    return f"proved: no tree for {what}{under}; why: see the variants below"


def _one_model(ctx, matches, avoid, objective, costs, extra, limits: Limits | None = None,
               time_limit: float | None = None, mip_gap: float | None = None, backend: str = "highs",
               ilp_backend: str = "auto") -> VariantResult:
    # ``ilp_backend`` is accepted and not used: the model over several matches and an avoidance
    # is an extended problem, which only the first-achiever MIP (``milp``) solves.
    t0 = time.perf_counter()
    ext = Extension(ctx, avoid.allowed(ctx.foon) if avoid else None)
    goal = ext.any_of(matches, "any matching object")
    extended = ext.build(goal)
    c1, c2 = extended.objective_costs(objective, costs)
    sol = extended.solve(c1, c2, limits or Limits(time_limit, mip_gap), backend=backend)
    seconds = time.perf_counter() - t0
    variants = _variants(ctx, matches, extended.reached())
    stats, timings = solution_stats(sol, objective)
    stats["matches"] = len(matches)
    units, used = extended.split(sol.units)
    if not sol.status.has_tree:
        message = _explain(ctx, variants, avoid) if sol.status is Status.UNREACHABLE else claim(sol, objective)
        first = matches[0]
        res = _wrap(finish(ctx, "ilp", first, sol.status, [], seconds, stats, message=message), **extra,
                    variants=variants)
        if len(matches) > 1:
            p = extra["pattern"]
            res.goal = ObjectNode.make(p.label, p.states, p.with_, p.container) if p else res.goal
        res.timings = timings
        return res
    chosen = matches.index(next(p.ref for p in used if p.kind == "any-of"))
    said = claim(sol, objective)
    if sol.status is Status.OPTIMAL:
        said += ("; one model over the one matching object" if len(matches) == 1 else
                 f"; one model over all {len(matches)} matching objects: no other match is better")
    res = _wrap(extended.finish("ilp", matches[chosen], sol, seconds, stats, said), **extra,
                variants=variants, chosen=chosen)
    if not res.valid:   # a hard check, kept under python -O
        raise RuntimeError(f"internal error: the variant tree for {res.goal.describe()} does not run on the FOON: "
                           f"{res.validity[ctx.semantics.value].reason}; please report it")
    res.timings = timings
    return res


def _per_match(ctx, matches, avoid, method, objective, costs, extra, run, options) -> VariantResult:
    c1, c2 = objective_costs(ctx, objective, costs)
    view = restricted_view(ctx, avoid)
    reached = Extension(ctx, avoid.allowed(ctx.foon) if avoid else None).build(matches[0]).reached()
    variants = _variants(ctx, matches, reached)
    results: list[Result] = []
    for m in matches:
        vid = view.object_id(m)
        if ctx.available_list[m] or vid is None:
            status = Status.FEASIBLE if ctx.available_list[m] else Status.UNREACHABLE
            note = ("the goal is in the kitchen" if ctx.available_list[m] else
                    "proved: no allowed unit makes or uses it and the kitchen lacks it")
            results.append(finish(ctx, method, m, status, [], 0.0, message=note))
            continue
        r = run(view.ctx, vid, **options)
        blockers = [ctx.foon.object_id[b] for b in r.blockers if b in ctx.foon.object_id]
        results.append(finish(ctx, method, m, r.status, view.full_units(r.unit_ids), r.seconds, r.stats,
                              blockers, r.message))
    for v, r in zip(variants, results):
        v.status, v.valid = r.status.value, r.valid if r.status.has_tree else None
        if r.status.has_tree:
            v.n_units, v.reliability = r.n_units, r.reliability

    def rank(k: int) -> tuple:
        r = results[k]
        ids = r.unit_ids
        return (not r.status.has_tree, not r.valid, plan_cost(c1, ids),
                plan_cost(c2, ids) if c2 is not None else 0.0, k)

    chosen = min(range(len(matches)), key=rank)
    best = results[chosen]
    seconds = sum(r.seconds for r in results)
    if not best.status.has_tree:
        proved = all(r.status is Status.UNREACHABLE for r in results)
        status = Status.UNREACHABLE if proved else Status.NOT_FOUND
        message = (_explain(ctx, variants, avoid) if proved else
                   f"{method} found no tree for any of the {len(matches)} matching objects, though "
                   "one of them is reachable; try --method ilp")
        for v in variants:
            if not v.reachable and not v.why:
                v.why = why_blocked(ctx, v.goal_id, avoid)
        res = finish(ctx, method, matches[0], status, [], seconds, {"matches": len(matches)}, message=message)
        out = _wrap(res, **extra, variants=variants, per_match=results)
        if len(matches) > 1 and extra["pattern"] is not None:
            p = extra["pattern"]
            out.goal = ObjectNode.make(p.label, p.states, p.with_, p.container)
        return out
    trees = sum(r.status.has_tree for r in results)
    message = (f"the best {'valid ' if best.valid else ''}tree of the {trees} found for the {len(matches)} "
               f"matching object{'s' if len(matches) != 1 else ''}, by '{objective}' (ties by match order); "
               f"{best.message}")
    picked = replace(best, message=message, stats={**best.stats, "matches": len(matches)}, seconds=seconds)
    return _wrap(picked, **extra, variants=variants, chosen=chosen, per_match=results)


# -- reading and reporting -------------------------------------------------------------------------

def variant_text(res: VariantResult, recipe=None) -> str:
    """The report of a variant retrieval: :func:`~.result.result_text`, with the pattern, the
    avoidance and every match considered (the chosen one starred) after the status line.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, _ = tiny_context()
    >>> variant_text(retrieve_variants(ctx, GoalPattern("bowl", with_=["egg"]))).splitlines()[3:6]
    ['pattern   bowl with egg', 'variants  1 matching object considered; chosen #1', '  * 1. bowl (contains egg)  reachable']
    """
    lines = result_text(res, recipe).split("\n")
    extra = []
    extra.append(f"{'pattern' if res.pattern is not None else 'asked':<9} {res.query}")
    if res.avoid:
        extra.append(f"avoiding  {res.avoid.describe()}: {res.n_forbidden} units forbidden")
    n = len(res.variants)
    if n:
        chosen = f"; chosen #{res.chosen + 1}" if res.chosen is not None else ""
        extra.append(f"variants  {n} matching object{'s' if n != 1 else ''} considered{chosen}")
        width = max(len(v.goal.describe()) for v in res.variants)
        for v in res.variants:
            mark = "*" if res.chosen is not None and v.number == res.chosen + 1 else " "
            if v.status is not None and v.n_units is not None:
                found = f"{v.n_units} units{'' if v.valid else ', CANNOT RUN'}"
            elif v.status is not None:
                found = v.status
            else:
                found = "reachable" if v.reachable else "unreachable"
            extra.append(f"  {mark}{v.number:>2}. {v.goal.describe():<{min(width, 90)}}  {found}")
            if v.why:
                extra.append(f"       why: {v.why}")
    at = 3 + res.message.count("\n")           # after the status line, however long the message
    return "\n".join(lines[:at] + extra + lines[at:])

