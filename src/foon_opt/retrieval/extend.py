"""One mechanism to pose richer questions as ordinary planning problems: pseudo-units.

A question such as "the best tree for *any* of these dishes", "one tree for *all* of them",
"what to buy" or "which stand-ins to use" becomes the delete-free planning task of
:mod:`foon_opt.planning` with extra actions that no FOON holds:

``any_of(objects)``
    a virtual goal object and one zero-cost pseudo-unit per object (input: the object,
    output: the virtual goal). A tree for the virtual goal is a tree for one of the objects,
    so the optimum of the extended problem is the best tree over all of them, proved by one
    model.
``all_of(objects)``
    a virtual goal made by one pseudo-unit that needs every object (a meal).
``buy(objects, prices)``
    an input-free pseudo-unit per object, costing its price.
``substitute(have, missing, penalty)``
    a pseudo-unit turning an object on hand into a missing one, at a penalty.
``alternative(unit, cost)``
    a FOON unit done another way (by a human instead of the robot, say): the same needs and
    outputs at its own cost; a plan that uses it maps back to that FOON unit.
``add(kind, inputs, outputs, cost)``
    any other pseudo-unit.

:class:`Extension` collects them on top of a :class:`~foon_opt.retrieval.context.Context`,
optionally restricted to the allowed FOON units (:mod:`.avoid`); :meth:`Extension.build`
returns an :class:`Extended` problem: the :class:`~foon_opt.planning.problem.PlanningProblem`
(FOON objects keep their ids, virtual objects come after them; the allowed FOON units come
first, in FOON order, then the pseudo-units in the order added), the cost vectors (FOON units
cost what the objective says, each pseudo-unit its own cost under every objective) and the
map back to FOON unit ids. A plan of the extended problem is split into the FOON units of the
tree and the pseudo-units used, and the tree is validated on the real FOON afterwards
(:func:`~foon_opt.retrieval.result.finish`): the extension is a way to ask, never a way to
vouch for a tree.

References
----------
T. Imai and A. Fukunaga, JAIR 54 (2015) 631-677 (the delete-free planning IP; a virtual goal
with one achiever per alternative is the standard reduction of a disjunctive goal).
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..planning.bounds import Unreachability, explain_unreachable, forward_reachable
from ..planning.driver import Query
from ..planning.limits import Deadline, Limits
from ..planning.problem import PlanningProblem
from ..planning.solution import Solution
from .context import Context
from .ilp import objective_costs
from .result import Result, finish

__all__ = ["Extension", "Extended", "Pseudo"]


@dataclass(frozen=True)
class Pseudo:
    """One pseudo-unit of an extension.

    Attributes
    ----------
    kind : str
        ``any-of``, ``all-of``, ``buy``, ``substitute``, or a caller's own name.
    inputs, outputs : tuple of int
        Object ids of the extended problem (FOON ids, or virtual ids after them).
    cost : float
        Its cost under every objective (0 for goal units, a price, a penalty).
    ref : object
        What it stands for, for the caller: the matched object id of an ``any-of`` unit, the
        bought object id, ``(have, missing)`` of a substitution, a FOON unit id.
    label : str
        A few words for reports.
    performs : int or None
        The FOON unit this pseudo-unit carries out another way (:meth:`Extension.alternative`);
        a plan that uses it contains that FOON unit.
    """

    kind: str
    inputs: tuple[int, ...]
    outputs: tuple[int, ...]
    cost: float = 0.0
    ref: object = None
    label: str = ""
    performs: int | None = None


class Extension:
    """Pseudo-units and virtual objects to add to a context's planning problem.

    Parameters
    ----------
    ctx : Context
    allowed : numpy.ndarray, optional
        ``bool[n_units]``: the FOON units the problem may use (default: all), e.g.
        :meth:`~foon_opt.retrieval.avoid.Avoidance.allowed`.

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> ext = Extension(ctx)
    >>> v = ext.any_of([goal, 2])          # the scrambled egg, or the cracked egg (object 2)
    >>> ep = ext.build(v)
    >>> sol = ep.solve(*ep.objective_costs("units"))
    >>> units, used = ep.split(sol.units)
    >>> sol.status.value, units, [p.ref for p in used]
    ('optimal', [0], [2])
    """

    def __init__(self, ctx: Context, allowed: np.ndarray | None = None):
        self.ctx = ctx
        n = ctx.foon.n_units
        mask = np.ones(n, dtype=bool) if allowed is None else np.asarray(allowed, dtype=bool)
        if mask.shape != (n,):
            raise ValueError(f"allowed must be a bool array with one entry per FOON unit ({n})")
        self.real = np.flatnonzero(mask)
        self.virtual: list[str] = []
        self.pseudo: list[Pseudo] = []

    def __repr__(self) -> str:
        return (f"<Extension: {self.real.size} of {self.ctx.foon.n_units} FOON units, {len(self.pseudo)} "
                f"pseudo-units, {len(self.virtual)} virtual objects>")

    def object(self, name: str) -> int:
        """A new virtual object (no FOON holds it, the kitchen never has it); its id."""
        self.virtual.append(name)
        return self.ctx.foon.n_objects + len(self.virtual) - 1

    def add(self, kind: str, inputs: Iterable[int], outputs: Iterable[int], cost: float = 0.0,
            ref: object = None, label: str = "", performs: int | None = None) -> int:
        """Add a pseudo-unit; its index among the pseudo-units."""
        cost = float(cost)
        if not np.isfinite(cost) or cost < 0:
            raise ValueError(f"a pseudo-unit's cost must be finite and nonnegative, got {cost}")
        self.pseudo.append(Pseudo(kind, tuple(int(i) for i in inputs), tuple(int(o) for o in outputs),
                                  cost, ref, label, performs))
        return len(self.pseudo) - 1

    def any_of(self, objects: Sequence[int], name: str = "any of") -> int:
        """A virtual goal made from any one of ``objects`` (zero-cost pseudo-units, in the
        order given); its id. ``ref`` of each pseudo-unit is its object."""
        v = self.object(name)
        for o in objects:
            self.add("any-of", (o,), (v,), 0.0, int(o))
        return v

    def all_of(self, objects: Sequence[int], name: str = "all of") -> int:
        """A virtual goal that needs every one of ``objects`` (one zero-cost pseudo-unit); its id."""
        v = self.object(name)
        self.add("all-of", tuple(objects), (v,), 0.0, tuple(int(o) for o in objects))
        return v

    def buy(self, objects: Sequence[int], prices: Sequence[float] | None = None) -> list[int]:
        """One input-free pseudo-unit per object, costing its price (1 by default)."""
        prices = [1.0] * len(objects) if prices is None else list(prices)
        return [self.add("buy", (), (o,), p, int(o)) for o, p in zip(objects, prices)]

    def substitute(self, have: int, missing: int, penalty: float) -> int:
        """A pseudo-unit making ``missing`` from ``have`` at ``penalty``."""
        return self.add("substitute", (have,), (missing,), penalty, (int(have), int(missing)))

    def alternative(self, unit: int, cost: float, kind: str = "human", label: str = "") -> int:
        """FOON unit ``unit`` done another way, at ``cost``: the same needs (under the context's
        semantics) and outputs; :meth:`Extended.split` maps it back to ``unit``."""
        unit = int(unit)
        return self.add(kind, self.ctx.needs[unit], self.ctx.foon.unit_outputs[unit], cost, unit, label, unit)

    def build(self, goal: int) -> "Extended":
        """The extended problem for ``goal`` (a FOON or virtual object id). The problem is
        built once per context and extension and shared by every goal."""
        ctx, foon = self.ctx, self.ctx.foon
        n_objects = foon.n_objects + len(self.virtual)
        pseudo = tuple(self.pseudo)
        key = ("extended", self.real.tobytes(), len(self.virtual), tuple((p.inputs, p.outputs) for p in pseudo))
        # only the structure is cached: costs and references live on the Extended, not the problem

        def make() -> PlanningProblem:
            needs, outs = ctx.needs, foon.unit_outputs
            return PlanningProblem.from_lists(
                n_objects, [needs[u] for u in self.real] + [p.inputs for p in pseudo],
                [outs[u] for u in self.real] + [p.outputs for p in pseudo],
                np.flatnonzero(ctx.available).tolist(), goal)

        base = ctx.cached(key, make)
        problem = base if base.goal == goal else base.with_goal(goal)
        return Extended(ctx, problem, self.real, pseudo, tuple(self.virtual))


@dataclass(frozen=True, eq=False)
class Extended:
    """An extended planning problem and the way back to the FOON.

    Attributes
    ----------
    ctx : Context
    problem : PlanningProblem
        Units ``0 .. n_real-1`` are the FOON units ``real``; unit ``n_real + j`` is
        ``pseudo[j]``. Objects ``0 .. n_objects-1`` are the FOON's; object
        ``foon.n_objects + k`` is the virtual object ``virtual[k]``.
    real : numpy.ndarray
        FOON unit id of each of the first ``n_real`` units.
    pseudo : tuple of Pseudo
    virtual : tuple of str
    """

    ctx: Context
    problem: PlanningProblem
    real: np.ndarray
    pseudo: tuple[Pseudo, ...]
    virtual: tuple[str, ...]

    @property
    def n_real(self) -> int:
        return int(self.real.size)

    def with_goal(self, goal: int) -> "Extended":
        """The same extension with another goal (the problem's caches are shared)."""
        return Extended(self.ctx, self.problem.with_goal(goal), self.real, self.pseudo, self.virtual)

    # -- costs -----------------------------------------------------------------------------------
    def vector(self, foon_costs, pseudo=None) -> np.ndarray:
        """A cost per unit of the extended problem: ``foon_costs`` (one per FOON unit) on the
        FOON units, and on the pseudo-units their own cost (``pseudo=None``), one number for
        all, or one number each."""
        c = np.asarray(foon_costs, dtype=float).ravel()
        if c.shape != (self.ctx.foon.n_units,):
            raise ValueError(f"need one cost per FOON unit ({self.ctx.foon.n_units}), got shape {c.shape}")
        if pseudo is None:
            extra = np.array([p.cost for p in self.pseudo], dtype=float)
        else:
            extra = np.broadcast_to(np.asarray(pseudo, dtype=float), (len(self.pseudo),))
        return np.concatenate([c[self.real], extra])

    def objective_costs(self, objective: str, costs: dict[str, float] | None = None
                        ) -> tuple[np.ndarray, np.ndarray | None]:
        """The primary and (for ``a-b``) secondary cost vectors of an objective of
        :data:`~foon_opt.retrieval.ilp.OBJECTIVES`; each pseudo-unit costs its own cost in both."""
        c1, c2 = objective_costs(self.ctx, objective, costs)
        return self.vector(c1), (self.vector(c2) if c2 is not None else None)

    # -- solving and mapping back ----------------------------------------------------------------
    def solve(self, costs, secondary=None, limits: Limits | Deadline | None = None, *, backend: str = "highs",
              rows: Sequence[tuple[Sequence[float], float]] = ()) -> Solution:
        """The planning core's staged solve (bounds, LP, MIP) of the extended problem; ``scipy``
        as backend solves the same matrices by :func:`scipy.optimize.milp` without shortcuts.

        ``rows`` are budgets ``sum_u w_u x_u <= rhs``, each ``w`` one weight per unit of the
        extended problem (:meth:`vector` makes them: "at most B FOON units" is
        ``(vector(ones, pseudo=0), B)``); they become rows over the model's unit variables."""
        q = Query(self.problem, limits)
        dense = []
        for w, rhs in rows:
            w = np.asarray(w, dtype=float)
            if w.shape != (self.problem.n_units,):
                raise ValueError(f"a row needs one weight per unit of the extended problem ({self.problem.n_units})")
            if q.model is not None:
                dense.append((q.model.cost_row(w), float(rhs)))
        if backend == "scipy":
            return q.solve(costs, secondary, rows=dense, use_bounds=False, lp="never", backend="scipy")
        return q.solve(costs, secondary, rows=dense, backend=backend)

    def kind_vector(self, kinds: Iterable[str], weight: float = 1.0) -> np.ndarray:
        """A weight per unit of the extended problem: ``weight`` on the pseudo-units of the given
        kinds, 0 elsewhere (a row counting, say, the human steps)."""
        kinds = set(kinds)
        return np.concatenate([np.zeros(self.n_real), [weight if p.kind in kinds else 0.0 for p in self.pseudo]])

    def split(self, plan: Iterable[int]) -> tuple[list[int], list[Pseudo]]:
        """A plan of the extended problem as (FOON unit ids, pseudo-units used), order kept; a
        pseudo-unit that performs a FOON unit is in both lists."""
        units, used = [], []
        for u in plan:
            u = int(u)
            if u < self.n_real:
                units.append(int(self.real[u]))
                continue
            p = self.pseudo[u - self.n_real]
            used.append(p)
            if p.performs is not None:
                units.append(p.performs)
        return units, used

    def reached(self) -> np.ndarray:
        """``bool[objects]`` of the extended problem: what the allowed units and pseudo-units can make."""
        return forward_reachable(self.problem)[0]

    def unreachability(self) -> Unreachability:
        """:func:`~foon_opt.planning.bounds.explain_unreachable` of the goal in FOON ids: virtual
        objects left out, unit ids mapped back (pseudo-units left out)."""
        why = explain_unreachable(self.problem)
        n_obj = self.ctx.foon.n_objects
        real = [o for o in why.blockers if o < n_obj]
        cyc = [o for o in why.cycle_objects if o < n_obj]
        loops = [int(self.real[u]) for u in why.self_loop_units if u < self.n_real]
        return Unreachability(why.reachable, real, cyc, loops, why.message)

    def finish(self, method: str, goal: int, sol: Solution, seconds: float, stats: dict | None = None,
               message: str = "", ctx: Context | None = None) -> Result:
        """The FOON part of ``sol``'s plan as a validated :class:`Result` for the FOON object
        ``goal`` (judged from ``ctx``'s kitchen: a context with the purchases added, say)."""
        units, _ = self.split(sol.units)
        return finish(ctx or self.ctx, method, goal, sol.status, units, seconds, stats, message=message)
