"""What to buy when a dish is out of reach: the cheapest shopping list, proved optimal.

An object that no functional unit can make and that the kitchen lacks can still be
*bought*.  The query "which purchases make the goal reachable, at least cost" is the
delete-free planning task of :mod:`foon_opt.planning` with one extra action
per buyable object (:meth:`foon_opt.retrieval.extend.Extension.buy`): a *buy* pseudo-unit with no inputs whose only output is that
object, costing its price.  Real units cost nothing in the primary objective and one
each in a lexicographic second stage, so the answer is

1. the cheapest set of purchases after which some task tree for the goal exists, and
2. among those, the tree with the fewest functional units.

Because the extended task is an ordinary :class:`~foon_opt.planning.problem.PlanningProblem`,
everything :func:`foon_opt.planning.driver.solve` does applies unchanged: forward
reachability proves "unreachable even with purchases" without a solver, backward
relevance prunes the purchases that cannot help, the first-achiever variables and
ordering labels forbid cyclic support, and ``optimal`` is reported only when a proved
bound meets the tree.  The tree is then re-checked by :func:`foon_opt.validate.validate`
from the kitchen plus the purchases.

References
----------
T. Imai and A. Fukunaga, "On a practical, integer-linear programming model for
delete-free tasks and its use as a heuristic for cost-optimal planning", JAIR 54
(2015) 631-677 (the model; a buy unit is an action without preconditions).

D. Paulius, Y. Huang, R. Milton, W. D. Buchanan, J. Sam and Y. Sun, "Functional
object-oriented network for manipulation learning", IROS 2016 (FOON; leaves are the
objects no functional unit produces).
"""
from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..model import FunctionalUnit, ObjectNode
from ..planning.bounds import Unreachability, explain_unreachable, forward_reachable
from ..planning.limits import Limits
from ..retrieval.context import Context
from ..retrieval.extend import Extension
from ..retrieval.ilp import claim
from ..retrieval.result import Result, Status, finish
from ..validate import ValidationReport, validate
from ..wording import counted

__all__ = ["BUYABLE", "ShoppingResult", "buy_costs", "buyable_objects", "shopping_list"]

#: Which objects may be bought (see :func:`buyable_objects`).
BUYABLE = ("leaves", "unproduced")


@dataclass
class ShoppingResult:
    """The answer of :func:`shopping_list`.

    Attributes
    ----------
    status : Status
        ``OPTIMAL``: the purchases are the cheapest (and, among the cheapest, the tree has
        the fewest units), proved.  ``UNREACHABLE``: proved that no tree exists even
        when every buyable object is bought.  ``TIME_LIMIT`` or ``FEASIBLE``: a working list
        and tree without the optimality proof.  ``TIME_LIMIT_NO_TREE``: nothing found in time;
        ``SOLVER_ERROR``: every solver failed.
    goal : ObjectNode
    purchases : list of ObjectNode
        What to buy (empty when the goal is reachable from the kitchen), sorted.
    total_cost : float or None
        Sum of the prices of ``purchases``; None when no tree was found.
    unit_ids : list of int
        FOON unit ids (0-based) of the tree that then works, in an execution order.
    units : list of FunctionalUnit
        The same units.
    tree : Result or None
        The tree as a retrieval :class:`~foon_opt.retrieval.result.Result` judged from
        the kitchen plus the purchases (validity under both semantics, reliability).
    validation : ValidationReport or None
        :func:`~foon_opt.validate.validate` of the tree under the query's semantics from
        the kitchen plus the purchases; always valid when a tree is returned.
    reachable_without_purchases : bool
        The goal can be made from the kitchen alone.
    missing : list of ObjectNode
        From :func:`~foon_opt.planning.bounds.explain_unreachable` on the original
        problem: objects on producer paths to the goal that nothing makes and the
        kitchen lacks.
    cycle_objects : list of ObjectNode
        Same source: unreachable objects that can only be made from each other.
    self_loop_units : list of int
        Same source: unit ids (0-based) on those paths that need an object they output.
    still_blocking : Unreachability or None
        When ``status`` is ``UNREACHABLE``: the same analysis on the problem *with* every
        purchase allowed, in object and unit ids (what no purchase can fix).
    n_buyable : int
        How many objects could be bought.
    message : str
        One paragraph for people, saying what to do.
    stats, timings : dict
        Solver facts (objective, bound, proof, model size) and seconds per phase.
    """

    status: Status
    goal: ObjectNode
    purchases: list[ObjectNode] = field(default_factory=list)
    total_cost: float | None = None
    unit_ids: list[int] = field(default_factory=list)
    units: list[FunctionalUnit] = field(default_factory=list)
    tree: Result | None = None
    validation: ValidationReport | None = None
    reachable_without_purchases: bool = False
    missing: list[ObjectNode] = field(default_factory=list)
    cycle_objects: list[ObjectNode] = field(default_factory=list)
    self_loop_units: list[int] = field(default_factory=list)
    still_blocking: Unreachability | None = None
    n_buyable: int = 0
    seconds: float = 0.0
    message: str = ""
    stats: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)

    @property
    def n_units(self) -> int:
        """Number of functional units in the tree."""
        return len(self.unit_ids)

    @property
    def has_tree(self) -> bool:
        """A tree (possibly after purchases) was found."""
        return self.status.has_tree

    def to_dict(self) -> dict:
        """Plain-JSON-able dict (for the CLI)."""
        sb = self.still_blocking
        return {
            "goal": self.goal.to_dict(), "status": self.status.value,
            "purchases": [o.to_dict() for o in self.purchases], "total_cost": self.total_cost,
            "n_units": self.n_units, "unit_ids": self.unit_ids,
            "units": [{"motion": u.motion, "inputs": [o.to_dict() for o in u.inputs],
                       "outputs": [o.to_dict() for o in u.outputs]} for u in self.units],
            "valid": bool(self.validation and self.validation.valid),
            "tree": self.tree.to_dict() if self.tree is not None else None,
            "reachable_without_purchases": self.reachable_without_purchases,
            "missing": [o.to_dict() for o in self.missing],
            "cycle_objects": [o.to_dict() for o in self.cycle_objects],
            "self_loop_units": self.self_loop_units,
            "still_blocking": None if sb is None else {
                "cycle_objects": sb.cycle_objects, "self_loop_units": sb.self_loop_units,
                "blockers": sb.blockers, "message": sb.message},
            "n_buyable": self.n_buyable, "seconds": self.seconds, "message": self.message,
            "stats": self.stats, "timings": self.timings,
        }


def buyable_objects(ctx: Context, buyable: str = "leaves") -> np.ndarray:
    """Object ids that may be bought: not available, and not makeable.

    Parameters
    ----------
    ctx : Context
    buyable : {"leaves", "unproduced"}
        ``"leaves"``: objects no unit of the FOON outputs (the FOON's leaves).
        ``"unproduced"``: also objects whose only producers need the object themselves
        (self-loop units such as course-2021-10's ``pour and blend``), i.e. objects no
        unit can *supply* under the context's semantics.

    Returns
    -------
    numpy.ndarray
        Sorted object ids; objects in the kitchen, or free under the semantics, are
        never listed.

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, _ = tiny_context()            # kitchen: the raw egg and the empty bowl
    >>> buyable_objects(ctx).tolist()      # every leaf is in the kitchen already
    []
    """
    if buyable not in BUYABLE:
        raise InputError(f"unknown buyable={buyable!r}; choose from {', '.join(BUYABLE)}")
    avail = ctx.available
    if buyable == "leaves":
        unmade = np.array([not p for p in ctx.foon.producers], dtype=bool)
    else:
        base = ctx.problem(0)
        unmade = np.diff(base.add_eff.indptr) == 0
    return np.flatnonzero(unmade & ~avail)


def buy_costs(ctx: Context, objects, costs: Mapping[str, float] | None = None) -> np.ndarray:
    """Price of each object: ``costs[describe()]``, else ``costs[label]``, else ``costs['*']``, else 1.

    Parameters
    ----------
    ctx : Context
    objects : sequence of int
        Object ids.
    costs : mapping of str to float, optional
        Prices by object label (``"milk"``); a key equal to an object's
        :meth:`~foon_opt.model.ObjectNode.describe` text (``"milk (liquid; in [bottle])"``)
        prices that one object only; ``"*"`` sets the default (1 otherwise).

    Returns
    -------
    numpy.ndarray
        One finite nonnegative price per object.

    Raises
    ------
    ValueError
        A price is negative, infinite or not a number.

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, _ = tiny_context()
    >>> buy_costs(ctx, [0, 1], {"egg": 2.5}).tolist()   # object 0 is the raw egg
    [2.5, 1.0]
    """
    costs = dict(costs or {})
    default = costs.get("*", 1.0)
    out = []
    for i in objects:
        obj = ctx.foon.objects[int(i)]
        price = costs.get(obj.describe(), costs.get(obj.label, default))
        try:
            price = float(price)
        except (TypeError, ValueError):
            raise InputError(f"the price of {obj.describe()} is {price!r}, not a number; "
                             "give prices as numbers (e.g. {'milk': 2.0})") from None
        if not math.isfinite(price) or price < 0:
            raise InputError(f"the price of {obj.describe()} is {price}; prices must be finite "
                             "and nonnegative")
        out.append(price)
    return np.array(out, dtype=float)


def _unit_names(ctx: Context, ids, limit: int = 5) -> str:
    ids = list(ids)
    text = ", ".join(f"{u + 1} ({ctx.foon.units[u].motion})" for u in ids[:limit])
    return text + (f" and {len(ids) - limit} more" if len(ids) > limit else "")


def _object_names(ctx: Context, ids, limit: int = 6) -> str:
    ids = list(ids)
    text = "; ".join(ctx.foon.objects[o].describe() for o in ids[:limit])
    return text + (f"; and {len(ids) - limit} more" if len(ids) > limit else "")


def shopping_list(ctx: Context, goal: int, costs: Mapping[str, float] | None = None,
                  time_limit: float | None = None, *, buyable: str = "leaves",
                  mip_gap: float | None = None, limits: Limits | None = None) -> ShoppingResult:
    """The cheapest purchases that make ``goal`` reachable, and the tree that then works.

    Parameters
    ----------
    ctx : Context
        FOON, kitchen, profile and semantics (``course`` or ``strict``).
    goal : int
        Goal object id.
    costs : mapping of str to float, optional
        Price per object label (1 by default); see :func:`buy_costs`.
    time_limit : float, optional
        Seconds for the solver calls.
    buyable : {"leaves", "unproduced"}
        Which objects may be bought; see :func:`buyable_objects`.  The default,
        ``"leaves"``, buys only objects no unit makes.
    mip_gap : float, optional
        Relative MIP gap (default :data:`foon_opt.planning.limits.DEFAULT_MIP_GAP`).

    Returns
    -------
    ShoppingResult
        With ``status`` ``OPTIMAL`` (cheapest list, then fewest units, proved),
        ``UNREACHABLE`` (proved: no list of purchases helps; ``still_blocking`` and the
        message name the cycles and self-loop units in the way), ``TIME_LIMIT`` or
        ``TIME_LIMIT_NO_TREE``.

    Raises
    ------
    ValueError
        Unknown ``buyable`` or a bad price.
    RuntimeError
        The validator rejects the tree the model returned (a bug; never expected).

    Notes
    -----
    Primary costs are the prices on buy units and 0 on FOON units; the secondary
    (lexicographic) costs are 1 on FOON units and 0 on buy units, solved by
    :func:`foon_opt.planning.driver.solve` with ``secondary_costs`` (exact, no epsilon
    weights).  Objects that are free under the ``course`` semantics (bare tools) or in
    the kitchen are never bought.

    References
    ----------
    Imai & Fukunaga, JAIR 54 (2015), the delete-free planning IP.

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> s = shopping_list(ctx, goal)        # reachable: nothing to buy
    >>> s.status.value, s.purchases, s.total_cost, s.n_units
    ('optimal', [], 0.0, 2)
    """
    ctx.prepare()
    t0 = time.perf_counter()
    foon = ctx.foon
    goal_obj = foon.objects[goal]
    original = ctx.problem(goal)
    reachable0 = bool(forward_reachable(original)[0][goal])
    why = explain_unreachable(original)
    buy = buyable_objects(ctx, buyable)
    price = buy_costs(ctx, buy, costs)
    ext = Extension(ctx)
    ext.buy(buy.tolist(), price.tolist())
    extended = ext.build(goal)
    # purchase cost first (buy units cost their price, FOON units nothing), then fewest units
    c1 = extended.vector(np.zeros(foon.n_units))
    c2 = extended.vector(np.ones(foon.n_units), pseudo=0.0)
    t_build = time.perf_counter() - t0
    sol = extended.solve(c1, c2, limits or Limits(time_limit, mip_gap))
    seconds = time.perf_counter() - t0
    status = sol.status
    res = ShoppingResult(status, goal_obj, reachable_without_purchases=reachable0,
                         missing=[foon.objects[o] for o in why.blockers],
                         cycle_objects=[foon.objects[o] for o in why.cycle_objects],
                         self_loop_units=list(why.self_loop_units), n_buyable=int(buy.size),
                         seconds=seconds)
    res.stats = {"buyable": buyable, "n_buyable": int(buy.size), "objective_value": sol.objective,
                 "secondary_value": sol.secondary_objective, "best_bound": sol.best_bound,
                 "proof": sol.proof, "source": sol.source, "n_vars": sol.n_vars,
                 "n_constraints": sol.n_constraints, "units_in_model": sol.n_units_in_model,
                 "solver": sol.solver, "solver_version": sol.solver_version}
    res.timings = {"build_s": t_build + sol.build_seconds, "compile_s": sol.compile_seconds,
                   "solve_s": sol.solve_seconds}

    if status is Status.UNREACHABLE:
        res.still_blocking = still = extended.unreachability()
        parts = [f"proved: no task tree for {goal_obj.describe()} exists even after buying "
                 + (f"any of the {buy.size} buyable objects ({buyable})." if buy.size else
                    f"anything: every object no unit makes ({buyable}) is already in the kitchen "
                    "or free, so there is nothing to buy.")]
        if still.cycle_objects:
            n = len(still.cycle_objects)
            parts.append(f"{counted(n, 'object')} on the way can only be made from "
                         f"{'each other' if n > 1 else 'itself'}: {_object_names(ctx, still.cycle_objects)}.")
        if still.self_loop_units:
            parts.append("Units that need their own output (FOON unit numbers, 1-based): "
                         f"{_unit_names(ctx, still.self_loop_units)}.")
        hint = ("Fix the FOON (a producer for one of these objects) or put one of them in the "
                "kitchen")
        if buyable == "leaves":
            hint += "; buyable='unproduced' also allows buying objects only self-loop units make"
        parts.append(hint + ".")
        res.message = " ".join(parts)
        return res
    if not status.has_tree:
        res.message = "no shopping list: " + claim(sol, "purchase cost, then units")
        return res

    tree_ids, used = extended.split(sol.units)
    bought = sorted((p.ref for p in used), key=lambda o: foon.objects[o].sort_key)
    res.purchases = [foon.objects[o] for o in bought]
    res.total_cost = float(sum(price[np.searchsorted(buy, o)] for o in bought)) if bought else 0.0
    kitchen = ctx.kitchen | frozenset(res.purchases)
    report = validate([foon.units[u] for u in tree_ids], kitchen, goal_obj, ctx.semantics,
                      ctx.utensils)
    if not report.valid:   # a hard check, kept under python -O
        raise RuntimeError(f"internal error: the shopping tree for {goal_obj.describe()} does not "
                           f"run from the kitchen plus the purchases: {report.reason}; please report it")
    tree_ids = [tree_ids[i] for i in report.order]
    res.unit_ids, res.units, res.validation = tree_ids, [foon.units[u] for u in tree_ids], report
    extended = Context(foon, kitchen, ctx.profile, ctx.semantics, ctx.utensils)
    said = ("proved cheapest shopping list, then fewest units" if status is Status.OPTIMAL
            else "a working list, cheapest not proved (" + claim(sol, "purchase cost, then units") + ")")
    res.tree = finish(extended, "shopping", goal, status, tree_ids, seconds, dict(res.stats),
                      message=said)
    if not bought:
        res.message = (f"nothing to buy: {goal_obj.describe()} can be made from the kitchen "
                       f"with {counted(len(tree_ids), 'unit')}" + (" (fewest units, proved)."
                                                      if status is Status.OPTIMAL else "."))
    else:
        res.message = (f"buy {counted(len(bought), 'object')} for {res.total_cost:g}: "
                       f"{_object_names(ctx, bought, limit=20)}; then a {len(tree_ids)}-unit tree "
                       f"makes {goal_obj.describe()}. " + said[0].upper() + said[1:] + ".")
    return res
