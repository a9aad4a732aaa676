"""Provably optimal task trees: the delete-free planning IP of Imai & Fukunaga.

The model is the first-achiever form of IP(T+) (Imai & Fukunaga 2015, section 3),
over the units that survive pruning (forward reachable and backward relevant):

* ``x_u`` binary: unit ``u`` is used;
* ``f_{u,o}`` binary, one per (unit, output object) pair: ``u`` first achieves ``o``;
* ``r_o`` binary: object ``o`` is reached (only non-initial objects are modelled:
  initial objects need no achiever, so their ``r`` and ``f`` are fixed away);
* ``t_u``, ``t_o`` continuous labels in ``[0, T]`` that forbid cyclic support.

Constraints (one sparse block each, never one Python-level constraint per row)::

    r_goal = 1
    r_o <= sum_u f_{u,o}                       (an object needs a first achiever)
    f_{u,o} <= x_u
    x_u <= r_o               for inputs o of u (inputs must be reached)
    t_o <= t_u               for inputs o of u
    t_u + 1 <= t_o + M (1 - f_{u,o})           (achiever runs before the object exists)
    x_u <= sum_o f_{u,o}                       (used units achieve something; WLOG)

``T = min(#units, #objects)`` in the model and ``M = T + 1``: labelling each object
by one plus the rank of its first achiever among the plan's achievers fits in
``[0, T]``.  A pair ``(u, o)`` with ``o`` also an input of ``u`` gets no ``f``
(a unit's own output never satisfies its own input).  Zhu-Givan landmarks (objects
every plan reaches) are fixed to ``r_o = 1``; this is what makes the LP bound
tight on FOON-shaped data (the big-M ordering alone lets the LP buy cyclic support
fractionally).

The variables are one vector ``z = [x, f, r, t_u, t_o]`` and the rows one sparse matrix
``A z <= b`` (:class:`MilpModel`); :mod:`.solvers` hands them to a solver, :mod:`.driver`
decides when a solver is needed at all.

References
----------
T. Imai and A. Fukunaga, "On a practical, integer-linear programming model for
delete-free tasks and its use as a heuristic for cost-optimal planning", JAIR 54
(2015) 631-677.

L. Zhu and R. Givan, "Landmark extraction via planning graph propagation",
ICAPS Doctoral Consortium (2003).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .bounds import backward_relevant, forward_reachable
from .landmarks import LANDMARK_MAX_UNITS, zhu_givan
from .plans import execution_order, is_valid_plan, trim_plan
from .problem import PlanningProblem, gather_rows

__all__ = ["MilpModel", "build_model"]


@dataclass
class MilpModel:
    """The pruned first-achiever model of one goal, in matrix form ``A z <= b``.

    Built by :func:`build_model`; shared by every backend of :mod:`.solvers` (HiGHS's own
    API, scipy, cvxpy) and by Clarabel for the LP relaxation.  Local unit ``j`` is global unit ``units[j]``,
    local object ``i`` is global object ``objects[i]`` (non-initial objects only).

    Attributes
    ----------
    A : scipy.sparse.csr_matrix
        Constraint rows over ``z = [x (k), f (p), r (m), t_u (k), t_o (m)]``.
    b, lb, ub : numpy.ndarray
        Right-hand side and variable bounds (landmarks and the goal have ``lb = 1``).
    integrality : numpy.ndarray
        ``bool[n]``, True for ``x``, ``f`` and ``r``.
    landmarks : numpy.ndarray
        Local ids of landmark objects (every plan reaches them).
    action_landmarks : numpy.ndarray
        Local ids of units every plan uses (sole achiever of a landmark).
    """

    problem: PlanningProblem
    units: np.ndarray
    objects: np.ndarray
    goal_index: int
    pair_unit: np.ndarray
    pair_obj: np.ndarray
    in_unit: np.ndarray
    in_obj: np.ndarray
    t_max: int
    A: sp.csr_matrix
    b: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    integrality: np.ndarray
    landmarks: np.ndarray
    action_landmarks: np.ndarray

    @property
    def k(self) -> int:
        return int(self.units.size)

    @property
    def m(self) -> int:
        return int(self.objects.size)

    @property
    def p(self) -> int:
        return int(self.pair_unit.size)

    @property
    def n_vars(self) -> int:
        return int(self.A.shape[1])

    @property
    def n_constraints(self) -> int:
        return int(self.A.shape[0])

    def slices(self) -> dict[str, slice]:
        """Where ``x, f, r, t_u, t_o`` sit in ``z``."""
        k, p, m = self.k, self.p, self.m
        e = np.cumsum([0, k, p, m, k, m])
        return {nm: slice(int(a), int(b)) for nm, a, b in zip(("x", "f", "r", "t_u", "t_o"), e, e[1:])}

    def row_blocks(self) -> dict[str, slice]:
        """Where each constraint family sits in ``A`` (``t_*`` rows are the ordering)."""
        k, p, m, q = self.k, self.p, self.m, int(self.in_unit.size)
        edges = np.cumsum([0, m, p, q, q, p, k])
        names = ("r_needs_achiever", "f_le_x", "x_le_r_inputs", "t_inputs", "t_achiever",
                 "x_le_sum_f")
        return {nm: slice(int(a), int(b)) for nm, a, b in zip(names, edges[:-1], edges[1:])}

    def __repr__(self) -> str:
        return f"<MilpModel: {self.k} units, {self.n_vars} variables, {self.n_constraints} rows>"

    def objective_vector(self, unit_cost: np.ndarray) -> np.ndarray:
        """Cost over ``z`` from a cost per *global* unit."""
        c = np.zeros(self.n_vars)
        c[: self.k] = np.asarray(unit_cost, dtype=float)[self.units]
        return c

    def encode(self, plan: list[int]) -> np.ndarray:
        """A feasible ``z`` for a valid plan (global ids, execution order).

        Units that first-achieve nothing new are left out (``x_u <= sum f``).  Used by
        the tests to show that no valid plan is cut off by pruning or landmarks.
        """
        k, p, m = self.k, self.p, self.m
        sl = self.slices()
        z = np.zeros(self.n_vars)
        local = {int(u): j for j, u in enumerate(self.units.tolist())}
        pos = np.full(k, -1, dtype=np.int64)
        rank = 0
        t_o = np.zeros(m)
        achieved = np.zeros(m, dtype=bool)
        f = np.zeros(p)
        order_pairs = np.argsort(self.pair_unit, kind="stable")
        starts = np.searchsorted(self.pair_unit[order_pairs], np.arange(k + 1))
        for u in plan:
            j = local[int(u)]
            mine = order_pairs[starts[j]:starts[j + 1]]
            new = mine[~achieved[self.pair_obj[mine]]]
            if new.size == 0:
                continue  # achieves nothing new: leave it out (x <= sum f)
            pos[j] = rank
            rank += 1
            f[new] = 1.0
            achieved[self.pair_obj[new]] = True
            t_o[self.pair_obj[new]] = pos[j] + 1
        used = pos >= 0
        z[sl["x"]] = used
        z[sl["f"]] = f
        z[sl["r"]] = achieved
        t_u = np.where(used, pos, 0).astype(float)
        # unused units: any label >= their inputs' labels
        if self.in_unit.size:
            mx = np.zeros(k)
            np.maximum.at(mx, self.in_unit, t_o[self.in_obj])
            t_u = np.where(used, t_u, mx)
        z[sl["t_u"]] = t_u
        z[sl["t_o"]] = t_o
        return z

    def cost_row(self, unit_cost) -> np.ndarray:
        """A dense row over ``z`` with each model unit's cost on its ``x`` (a cap or a cut)."""
        return self.objective_vector(unit_cost)

    def units_row(self, units, coef: float = 1.0) -> np.ndarray:
        """A dense row over ``z`` with ``coef`` on the ``x`` of the given global units."""
        row = np.zeros(self.n_vars)
        row[np.searchsorted(self.units, np.asarray(sorted(units), dtype=np.int64))] = coef
        return row

    def decode(self, z: np.ndarray) -> list[int] | None:
        """Global unit ids with ``x = 1``, in a valid order by ``t_u`` (ties by id), trimmed.

        Returns None when ``z`` is not a plan (e.g. zeros returned on a time limit).
        """
        if z is None or not np.all(np.isfinite(z)):
            return None
        sl = self.slices()
        x = z[sl["x"]] > 0.5
        local = np.flatnonzero(x)
        t_u = np.round(z[sl["t_u"]][local], 6)
        glob = self.units[local]
        order = [int(glob[i]) for i in np.lexsort((glob, t_u))]
        if not is_valid_plan(self.problem, order):
            order = execution_order(self.problem, order)  # numerically tied labels
            if order is None or not is_valid_plan(self.problem, order):
                return None
        return trim_plan(self.problem, order)


def build_model(problem: PlanningProblem, units: np.ndarray | None = None,
                landmarks: bool = True, deadline=None) -> MilpModel:
    """Assemble the first-achiever IP of the goal over the given (pruned) units.

    Parameters
    ----------
    problem : PlanningProblem
        Its goal must be reachable and not initial.
    units : numpy.ndarray, optional
        Global unit ids to model; default: forward reachable and backward relevant.
    landmarks : bool
        Fix Zhu-Givan landmark objects to ``r = 1`` (skipped above
        :data:`~.landmarks.LANDMARK_MAX_UNITS` units).
    deadline : Deadline, optional
        Ends the landmark pass early when the query's time runs out.

    Returns
    -------
    MilpModel

    References
    ----------
    Imai & Fukunaga, JAIR 54 (2015), section 3 (IP(T+), first-achiever variables).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> m = build_model(p)
    >>> m.k, m.m, m.n_vars, m.landmarks.tolist()
    (2, 2, 10, [0, 1])
    """
    if problem.initial[problem.goal]:
        raise ValueError("the goal is initially available: there is nothing to model")
    if units is None:
        _, usable = forward_reachable(problem)
        units = np.flatnonzero(backward_relevant(problem, usable))
    units = np.asarray(units, dtype=np.int64)
    ini = problem.initial
    k = units.size
    # input pairs (u, o) with o not initial
    pre_u = problem.pre_by_unit
    in_unit = np.repeat(np.arange(k), np.diff(pre_u.indptr)[units])
    in_glob = gather_rows(pre_u.indptr, pre_u.indices, units).astype(np.int64)
    keep = ~ini[in_glob]
    in_unit, in_glob = in_unit[keep], in_glob[keep]
    objects = np.unique(np.concatenate([[problem.goal], in_glob]))
    m = objects.size
    in_obj = np.searchsorted(objects, in_glob)
    # achiever pairs (u, o): o an effective output of u and a model object
    out_u = problem.add_eff_by_unit
    pair_unit = np.repeat(np.arange(k), np.diff(out_u.indptr)[units])
    out_glob = gather_rows(out_u.indptr, out_u.indices, units).astype(np.int64)
    loc = np.minimum(np.searchsorted(objects, out_glob), m - 1)
    keep = objects[loc] == out_glob
    pair_unit, pair_obj = pair_unit[keep], loc[keep]
    p, q = pair_unit.size, in_unit.size
    goal_index = int(np.searchsorted(objects, problem.goal))

    t_max = int(max(1, min(k, m)))
    big_m = float(t_max + 1)
    ox, of, orr, otu, oto = 0, k, k + p, k + p + m, 2 * k + p + m
    n = 2 * k + p + 2 * m
    ar_m, ar_p, ar_q, ar_k = np.arange(m), np.arange(p), np.arange(q), np.arange(k)
    r1, r2, r3, r4, r5, r6 = 0, m, m + p, m + p + q, m + p + 2 * q, m + 2 * p + 2 * q
    rows = np.concatenate([
        r1 + ar_m, r1 + pair_obj,              # r_o - sum f_{.,o} <= 0
        r2 + ar_p, r2 + ar_p,                  # f_{u,o} - x_u <= 0
        r3 + ar_q, r3 + ar_q,                  # x_u - r_o <= 0 (inputs)
        r4 + ar_q, r4 + ar_q,                  # t_o - t_u <= 0 (inputs)
        r5 + ar_p, r5 + ar_p, r5 + ar_p,       # t_u - t_o + M f <= M - 1
        r6 + ar_k, r6 + pair_unit,             # x_u - sum f_{u,.} <= 0
    ])
    cols = np.concatenate([
        orr + ar_m, of + ar_p,
        of + ar_p, ox + pair_unit,
        ox + in_unit, orr + in_obj,
        oto + in_obj, otu + in_unit,
        otu + pair_unit, oto + pair_obj, of + ar_p,
        ox + ar_k, of + ar_p,
    ])
    vals = np.concatenate([
        np.ones(m), -np.ones(p),
        np.ones(p), -np.ones(p),
        np.ones(q), -np.ones(q),
        np.ones(q), -np.ones(q),
        np.ones(p), -np.ones(p), np.full(p, big_m),
        np.ones(k), -np.ones(p),
    ])
    n_rows = m + 2 * p + 2 * q + k
    A = sp.csr_matrix((vals, (rows, cols)), shape=(n_rows, n))
    b = np.zeros(n_rows)
    b[r5:r6] = big_m - 1.0
    lb = np.zeros(n)
    ub = np.concatenate([np.ones(k + p + m), np.full(k + m, float(t_max))])
    integrality = np.zeros(n, dtype=bool)
    integrality[: k + p + m] = True
    lb[orr + goal_index] = 1.0

    lm_objs = np.array([goal_index], dtype=np.int64)
    act = np.empty(0, dtype=np.int64)
    if landmarks and k <= LANDMARK_MAX_UNITS:
        lm = zhu_givan(k, m, in_unit, in_obj, pair_unit, pair_obj, deadline)
        bits = lm[goal_index] if lm is not None else None
        if bits is not None:  # None if the pass gave up, or the units cannot make the goal
            lm_objs = np.array([i for i in range(m) if bits >> i & 1], dtype=np.int64)
    lb[orr + lm_objs] = 1.0
    # sole achiever of a landmark: used by every plan
    n_ach = np.bincount(pair_obj, minlength=m)
    sole = lm_objs[n_ach[lm_objs] == 1]
    if sole.size:
        is_sole_pair = np.isin(pair_obj, sole)
        act = np.unique(pair_unit[is_sole_pair])
        lb[ox + act] = 1.0
        lb[of + np.flatnonzero(is_sole_pair)] = 1.0
    return MilpModel(problem, units, objects, goal_index, pair_unit, pair_obj, in_unit,
                     in_obj, t_max, A, b, lb, ub, integrality, lm_objs, act)
