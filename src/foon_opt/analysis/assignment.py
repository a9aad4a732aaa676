"""Robot and human sharing the work: the tree and who does each step, chosen together, proved.

The robot does a step with the success rate of its profile; a human does it at a cost per
motion (:class:`HumanCosts`, read from ``motion<TAB>cost[<TAB>rate]`` lines) and succeeds
with rate 1 unless the file gives the human a rate. Every FOON unit gets a human twin
(:meth:`~foon_opt.retrieval.extend.Extension.alternative`: the same needs and outputs), so one
model chooses the tree and the assignment at once:

``max_human=H``
    the most reliable tree (product of the rates of whoever does each step) with at most
    ``H`` human steps (a row over the twins), then the lowest human cost among those;
``min_reliability=R``
    the lowest human cost with reliability at least ``R`` (the row ``sum -log rate <=
    -log R``), then the most reliable among those;
:func:`human_pareto`
    the front of human cost against reliability: from the cheapest tree, each next point
    the cheapest tree strictly more reliable than the last, until none is (proved).

:func:`assign_after` is the two-step baseline: take a tree first (the fewest units, say) and
assign within it; the same model restricted to the tree's units. Every tree is validated on
the real FOON; the reliability reported is the product of the assigned rates.

References
----------
D. Paulius, A. B. Jelodar and Y. Sun, "Functional object-oriented network: construction &
expansion", ICRA 2018; D. Paulius et al., weighted FOON with a human in the loop (ICRA 2021).
"""
from __future__ import annotations

import difflib
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field, fields

import numpy as np

from ..errors import InputError
from ..model import FunctionalUnit
from ..planning.limits import Limits
from ..planning.plans import plan_cost
from ..planning.proof import PROOF_TOL
from ..planning.status import Status
from ..retrieval.context import Context
from ..retrieval.extend import Extension
from ..retrieval.ilp import claim, solution_stats
from ..retrieval.meal import tree_lines
from ..retrieval.result import Result, finish
from ..retrieval.unreachable import is_reachable, unreachable_message
from ..wording import counted

__all__ = ["HumanCosts", "AssignedResult", "assign", "assign_after", "human_pareto", "assignment_text"]


@dataclass(frozen=True)
class HumanCosts:
    """A human's cost per motion and success rate per motion (``*``: the defaults; a rate not
    given is 1).

    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> h = HumanCosts({"*": 2.0, "slice": 1.0}, {"slice": 0.9})
    >>> u = U((O.make("bread"),), "slice", (O.make("bread", ["sliced"]),))
    >>> h.cost(u), h.rate(u)
    (1.0, 0.9)
    """

    costs: Mapping[str, float]
    rates: Mapping[str, float] = field(default_factory=dict)
    source: str = "<memory>"

    @classmethod
    def read(cls, path) -> "HumanCosts":
        """From a file of ``motion<TAB>cost`` or ``motion<TAB>cost<TAB>rate`` lines."""
        from ..io.profile import read_human_costs

        costs, rates = read_human_costs(path)
        return cls(costs, rates, str(path))

    def cost(self, unit: FunctionalUnit) -> float:
        c = self.costs.get(unit.motion_name, self.costs.get("*"))
        if c is None:
            raise InputError(f"the human-cost table ({self.source}) gives no cost for motion {unit.motion_name!r}; "
                             "add a line for it or a default line '*<TAB>cost'")
        return float(c)

    def rate(self, unit: FunctionalUnit) -> float:
        return float(self.rates.get(unit.motion_name, self.rates.get("*", 1.0)))

    def unknown_motions(self, motions) -> list[tuple[str, list[str]]]:
        """The table's motions (not ``*``) that are not in ``motions``, each with the closest of
        those: a typo's cost applies to nothing, and the default takes its place.

        >>> HumanCosts({"*": 2.0, "slcie": 1.0}).unknown_motions(["slice", "pour"])
        [('slcie', ['slice'])]
        """
        known = sorted(set(motions))
        return [(m, difflib.get_close_matches(m, known, n=3)) for m in sorted(set(self.costs) | set(self.rates))
                if m != "*" and m not in known]


@dataclass(repr=False)
class AssignedResult(Result):
    """A :class:`Result` whose steps are shared between a robot and a human.

    ``assignment`` maps each unit id of the tree to ``"robot"`` or ``"human"``; ``rates`` is
    the success rate of whoever does it; ``reliability`` is their product; ``human_cost`` the
    sum of the human steps' costs."""

    assignment: dict[int, str] = field(default_factory=dict)
    rates: dict[int, float] = field(default_factory=dict)
    human_cost: float = 0.0
    question: str = ""

    @property
    def human_steps(self) -> int:
        return sum(w == "human" for w in self.assignment.values())

    def who(self, unit_id: int) -> str:
        return self.assignment.get(unit_id, "robot")

    def __repr__(self) -> str:
        tree = (f", {counted(self.n_units, 'unit')} ({self.human_steps} human), reliability {self.reliability:.3g}, "
                f"human cost {self.human_cost:g}") if self.status.has_tree else ""
        return f"<AssignedResult {self.goal.label[:40]!r}: {self.status.value}{tree}>"

    def __str__(self) -> str:
        return assignment_text(self)

    def to_dict(self) -> dict:
        d = super().to_dict()
        for i, u in enumerate(self.unit_ids):
            d["units"][i]["who"] = self.who(u)
            d["units"][i]["success"] = self.rates.get(u)
        d.update(human_steps=self.human_steps, human_cost=self.human_cost, question=self.question)
        return d


class _Twins:
    """The extended problem with a human twin of every FOON unit (the allowed ones), and its
    cost vectors: reliability (-log rate of whoever), human cost, and the human-step count."""

    def __init__(self, ctx: Context, goal: int, human: HumanCosts, allowed=None):
        ext = Extension(ctx, allowed)
        for u in ext.real:
            ext.alternative(int(u), 0.0, "human", "done by a human")
        self.ext = ext.build(goal)
        units = ctx.foon.units
        twin = [p.performs for p in self.ext.pseudo]
        robot_rel = np.array([-math.log(r) for r in ctx.rates])
        self.human_rate = {u: human.rate(units[u]) for u in twin}
        self.rel = self.ext.vector(robot_rel, [-math.log(self.human_rate[u]) for u in twin])
        self.cost = self.ext.vector(np.zeros(ctx.foon.n_units), [human.cost(units[u]) for u in twin])
        self.count = self.ext.kind_vector(["human"])
        self.ctx = ctx

    def result(self, goal: int, sol, seconds: float, message: str, question: str, stats: dict) -> AssignedResult:
        ctx = self.ctx
        units, used = self.ext.split(sol.units)
        humans = {p.performs for p in used if p.kind == "human"}
        res = finish(ctx, "ilp", goal, sol.status, units, seconds, stats, message=message)
        out = AssignedResult(**{f.name: getattr(res, f.name) for f in fields(Result)}, question=question)
        out.assignment = {u: "human" if u in humans else "robot" for u in out.unit_ids}
        out.rates = {u: self.human_rate[u] if u in humans else ctx.rates[u] for u in out.unit_ids}
        out.reliability = math.prod(out.rates.values()) if out.unit_ids else 1.0
        out.human_cost = float(sum(self.cost[self.ext.n_real + self._twin_index(u)] for u in humans))
        if sol.status is Status.UNREACHABLE:
            out.blockers = [ctx.foon.objects[b] for b in unreachable_message(ctx, goal)[0]]
        if out.status.has_tree and not out.valid:   # a hard check, kept under python -O
            raise RuntimeError(f"internal error: the assigned tree for {out.goal.describe()} does not run; "
                               "please report it")
        return out

    def _twin_index(self, unit: int) -> int:
        return int(np.searchsorted(self.ext.real, unit))


def _rows(tw: _Twins, max_human: int | None, min_reliability: float | None) -> list:
    rows = []
    if max_human is not None:
        rows.append((tw.count, float(max_human)))
    if min_reliability is not None:
        cap = -math.log(min_reliability)
        rows.append((tw.rel, cap + PROOF_TOL * max(1.0, cap)))
    return rows


def _check(max_human, min_reliability) -> None:
    if max_human is not None and (int(max_human) != max_human or max_human < 0):
        raise InputError(f"max_human must be a whole number >= 0, got {max_human!r}")
    if min_reliability is not None and not (0 < min_reliability <= 1):
        raise InputError(f"min_reliability must be in (0, 1], got {min_reliability!r}")


def assign(ctx: Context, goal: int, human: HumanCosts, *, max_human: int | None = None,
           min_reliability: float | None = None, allowed=None, limits: Limits | None = None,
           time_limit: float | None = None, mip_gap: float | None = None, backend: str = "highs",
           method: str = "ilp") -> AssignedResult:
    """The tree and who does each step, chosen together, proved optimal.

    Parameters
    ----------
    ctx : Context
        Its profile gives the robot's success rates.
    goal : int
    human : HumanCosts
    max_human : int, optional
        At most this many human steps; the objective is then the highest reliability (then
        the lowest human cost), unless ``min_reliability`` is given too.
    min_reliability : float, optional
        Reliability at least this; the objective is the lowest human cost (then the highest
        reliability). With neither option: the most reliable tree with no human step.
    allowed : numpy.ndarray, optional
        ``bool[n_units]``: the FOON units the tree may use (:func:`assign_after` uses it).
    limits, time_limit, mip_gap, backend
        As for the ILP retriever.

    Returns
    -------
    AssignedResult

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> from foon_opt.profile import Profile
    >>> ctx, goal = tiny_context()
    >>> ctx = Context(ctx.foon, ctx.kitchen, Profile({"crack": 0.5, "whisk": 0.9}))
    >>> r = assign(ctx, goal, HumanCosts({"*": 3.0}), max_human=1)
    >>> [r.who(u) for u in r.unit_ids], round(r.reliability, 3), r.human_cost
    (['human', 'robot'], 0.9, 3.0)
    >>> r = assign(ctx, goal, HumanCosts({"*": 3.0}), min_reliability=0.4)     # the robot alone: 0.45
    >>> r.human_steps, r.human_cost
    (0, 0.0)
    """
    if method != "ilp":
        raise InputError("choosing the tree and the assignment together is an exact model: use --method ilp")
    _check(max_human, min_reliability)
    ctx.prepare()
    t0 = time.perf_counter()
    tw = _Twins(ctx, goal, human, allowed)
    if min_reliability is None and max_human is None:
        max_human = 0
    if min_reliability is not None:
        c1, c2, objective = tw.cost, tw.rel, "human cost, then reliability"
    else:
        c1, c2, objective = tw.rel, tw.cost, "reliability, then human cost"
    question = ", ".join(x for x in (f"at most {max_human} human steps" if max_human is not None else "",
                                     f"reliability at least {min_reliability:g}" if min_reliability is not None
                                     else "") if x)
    sol = tw.ext.solve(c1, c2, limits or Limits(time_limit, mip_gap), backend=backend,
                       rows=_rows(tw, max_human, min_reliability))
    stats, timings = solution_stats(sol, objective)
    message = claim(sol, objective)
    if sol.status is Status.UNREACHABLE and is_reachable(ctx, goal):
        message = (f"proved: no tree with {question} (the solver proved these limits infeasible; the goal "
                   "itself is reachable: loosen --max-human or --min-reliability)")
    elif sol.status is Status.UNREACHABLE:
        message = f"proved: no tree with {question}: {unreachable_message(ctx, goal)[1]}"
    res = tw.result(goal, sol, time.perf_counter() - t0, f"{question}: {message}", question, stats)
    res.timings = timings
    return res


def assign_after(ctx: Context, goal: int, tree: Result, human: HumanCosts, **options) -> AssignedResult:
    """The two-step baseline: the tree is fixed first (``tree``, e.g. the fewest-units optimum),
    then the best assignment within its units (the same question as :func:`assign`)."""
    allowed = np.zeros(ctx.foon.n_units, dtype=bool)
    allowed[list(tree.unit_ids)] = True
    res = assign(ctx, goal, human, allowed=allowed, **options)
    res.method = f"assigned after {tree.method}"
    return res


def human_pareto(ctx: Context, goal: int, human: HumanCosts, *, limits: Limits | None = None,
                 time_limit: float | None = None, mip_gap: float | None = None, max_points: int = 50
                 ) -> list[AssignedResult]:
    """The Pareto front of human cost against reliability, each point proved.

    The first point is the cheapest tree (then the most reliable of those); each next one the
    cheapest tree strictly more reliable than the last (``sum -log rate`` lower by a relative
    ``1e-5``), then the most reliable of those; the list ends when no tree is more reliable
    (proved: the model is infeasible) or at ``max_points``. Human cost rises and reliability
    rises along the list; no tree has both a lower cost and a higher reliability than a point.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> from foon_opt.profile import Profile
    >>> ctx, goal = tiny_context()
    >>> ctx = Context(ctx.foon, ctx.kitchen, Profile({"crack": 0.5, "whisk": 0.9}))
    >>> [(p.human_cost, round(p.reliability, 2)) for p in human_pareto(ctx, goal, HumanCosts({"*": 1.0}))]
    [(0.0, 0.45), (1.0, 0.9), (2.0, 1.0)]
    """
    ctx.prepare()
    tw = _Twins(ctx, goal, human)
    limits = limits or Limits(time_limit, mip_gap)
    out: list[AssignedResult] = []
    rows: list = []
    while len(out) < max_points:
        t0 = time.perf_counter()
        sol = tw.ext.solve(tw.cost, tw.rel, Limits(limits.time_limit, limits.mip_gap), rows=rows)
        if sol.status is Status.UNREACHABLE and out:
            break                                     # proved: nothing more reliable
        stats, _ = solution_stats(sol, "human cost, then reliability")
        n = len(out) + 1
        text = (f"Pareto point {n}: the cheapest tree" + (" more reliable than point " + str(n - 1) if out else "")
                + ", then the most reliable of those" + ("" if sol.status is Status.OPTIMAL else
                                                         f": {claim(sol, 'human cost')}"))
        res = tw.result(goal, sol, time.perf_counter() - t0, text, "Pareto front", stats)
        res.method = "pareto-human"
        out.append(res)
        if sol.status is not Status.OPTIMAL or not res.unit_ids:
            break
        value = plan_cost(tw.rel, sol.units)
        if value <= PROOF_TOL:
            break                                     # reliability 1: nothing can be more reliable
        # strictly more reliable: by more than the tolerance the planning core accepts rows with
        rows = [(tw.rel, value - 10 * PROOF_TOL * max(1.0, value))]
    return out


def assignment_text(res: AssignedResult, recipe=None) -> str:
    """The report: the question, the status, the tree with who does each step and its rate.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> from foon_opt.profile import Profile
    >>> ctx, goal = tiny_context()
    >>> ctx = Context(ctx.foon, ctx.kitchen, Profile({"crack": 0.5, "whisk": 0.9}))
    >>> print(assignment_text(assign(ctx, goal, HumanCosts({"*": 3.0}), max_human=1)).splitlines()[-2])
        1. [human 1.00] crack: egg (raw), bowl (empty) -> bowl (contains egg)
    """
    lines = [f"method    {res.method} ({res.semantics.value} semantics): tree and assignment chosen together",
             f"goal      {res.goal.describe()}", f"status    {res.status.value}: {res.message}"]
    head = (f"units     {res.n_units} ({res.human_steps} by the human, {res.n_units - res.human_steps} by the robot)"
            f"   reliability {res.reliability:.6g}   human cost {res.human_cost:g}") if res.status.has_tree else ""
    return "\n".join(lines + tree_lines(res, recipe, head, lambda u: f"{res.who(u)} {res.rates[u]:.2f}"))
