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

Pipeline of :func:`solve`: trivial goal / unreachable goal without a solver; the
Knuth upper bound (:func:`~foon_opt.retrieval.bounds.cheapest_tree`) is checked
against the landmark bound and then the LP relaxation (Clarabel); if they differ,
Knuth is rerun with costs ``c_u / (x_u + 0.01)`` from the LP solution ``x`` (LP-guided
rounding: on the course FOON it finds the optimum for every goal); only when the
bounds still differ does HiGHS solve the MIP.

The MIP is not warm-started: HiGHS 1.16 given a MIP start through cvxpy's solver
cache mapped it into presolve's reduced space (objective 25), proved 25 optimal
there, and then returned the original start (26) as the "optimal" solution
(course-2021-10, grilled cheese sandwich).  The Knuth tree is still used as a
fallback plan when a time limit leaves HiGHS without an incumbent.

All variables live in one cvxpy ``Variable`` ``z = [x, f, r, t_u, t_o]`` and the
rows in one sparse matrix: measured on 25 goals of 30-160 units, that compiles in
~4 ms per model against ~8 ms for five variables and six blocks, and a model with
cvxpy ``Parameter`` costs compiles in ~14 ms and re-solves save ~4 ms, so it only
pays from the third solve of one structure, which no query here does (the
lexicographic stage adds a row, i.e. changes the structure).  Constants it is.

References
----------
T. Imai and A. Fukunaga, "On a practical, integer-linear programming model for
delete-free tasks and its use as a heuristic for cost-optimal planning", JAIR 54
(2015) 631-677.

L. Zhu and R. Givan, "Landmark extraction via planning graph propagation",
ICAPS Doctoral Consortium (2003).
"""
from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import time
import warnings
from dataclasses import dataclass, field
from importlib import metadata

import numpy as np
import scipy.sparse as sp

from .bounds import (
    _check_costs,
    backward_relevant,
    cheapest_tree,
    execution_order,
    forward_reachable,
    is_valid_plan,
)
from .problem import PlanningProblem, gather_rows

__all__ = ["MilpSolution", "MilpModel", "build_model", "solve", "solve_scipy", "lp_bound",
           "STATUSES"]

STATUSES = ("optimal", "unreachable", "time_limit_feasible", "time_limit_no_solution",
            "infeasible")

#: Relative MIP gap HiGHS must close before it says OPTIMAL (its default is 1e-4).
DEFAULT_MIP_GAP = 1e-6
#: Relative tolerance when an upper bound is compared with a (float) lower bound.
PROOF_TOL = 1e-6
#: Models with more units skip the Python-level landmark pass (bitset work grows ~k^2/64;
#: 0.3 s at 29k units).
LANDMARK_MAX_UNITS = 200000
#: Bitset words the landmark pass may touch before it gives up (about a second).
LANDMARK_MAX_WORK = 3 * 10**8
#: Larger models skip the Clarabel LP: measured 0.7 s at 15k variables, 10 s at 22k,
#: 18 s at 30k and ~10 s per interior-point iteration at 147k (HiGHS's root LP is far
#: cheaper there, and the MIP computes it anyway).
LP_MAX_VARS = 15000


def _version(dist: str) -> str:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:  # pragma: no cover - depends on the install
        return "unknown"


# --------------------------------------------------------------------------- result
@dataclass
class MilpSolution:
    """Outcome of one query.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.  ``"optimal"`` means proved: by HiGHS reporting
        OPTIMAL, or by a lower bound meeting the Knuth tree (see ``proof``).
    units : list of int
        The plan in a valid execution order (MIP plans ordered by their ``t`` labels,
        ties by unit id); empty when the goal is initially available or no plan is known.
    objective : float or None
        Primary cost of ``units`` (de-duplicated; recomputed, not the solver's number).
    best_bound : float or None
        Best proved lower bound on the primary optimum (HiGHS dual bound, or the
        bound that gave the proof).
    gap : float or None
        ``(objective - best_bound) / max(|objective|, 1e-9)``, 0 when proved.
    lp_bound : float or None
        Value of the (landmark-strengthened) LP relaxation, when it was computed.
    secondary_objective : float or None
        Secondary cost of ``units`` for lexicographic queries.
    proof : str
        How optimality was shown: ``"solver"``, ``"proved by LP bound"``,
        ``"proved by landmark bound"``, ``"goal initially available"``; or ``""``.
    source : str
        Where ``units`` came from: ``"milp"``, ``"cheapest_tree"`` or ``""``.
    heuristic_objective : float or None
        Cost of the Knuth tree (the first upper bound).
    n_vars, n_constraints, n_units_in_model : int
        Size of the primary model (0 when none was built).
    build_seconds, compile_seconds, solve_seconds : float
        Pruning + bounds + matrix assembly; cvxpy compilation; solver calls.
    solver, solver_version : str
        The solver whose answer decided the status (``"HiGHS"``, ``"Clarabel"``,
        ``"scipy.optimize.milp"`` or ``"none"``) and its package version.
    message : str
        A short note for logs.
    """

    status: str
    units: list[int] = field(default_factory=list)
    objective: float | None = None
    best_bound: float | None = None
    gap: float | None = None
    lp_bound: float | None = None
    secondary_objective: float | None = None
    proof: str = ""
    source: str = ""
    heuristic_objective: float | None = None
    n_vars: int = 0
    n_constraints: int = 0
    n_units_in_model: int = 0
    build_seconds: float = 0.0
    compile_seconds: float = 0.0
    solve_seconds: float = 0.0
    solver: str = "none"
    solver_version: str = ""
    message: str = ""

    @property
    def total_seconds(self) -> float:
        """``build + compile + solve`` seconds."""
        return self.build_seconds + self.compile_seconds + self.solve_seconds

    def to_dict(self) -> dict:
        """Plain-JSON-able dict (for the CLI and experiment logs)."""
        d = dict(self.__dict__)
        d["units"] = [int(u) for u in self.units]
        return d


# ------------------------------------------------------------------ stdout hygiene
_LIBC = None


def _c_fflush() -> None:
    global _LIBC
    try:
        if _LIBC is None:
            _LIBC = ctypes.CDLL(None)
        _LIBC.fflush(None)
    except (OSError, AttributeError):  # pragma: no cover - exotic platforms
        pass


@contextlib.contextmanager
def quiet_stdout():
    """Send C-level writes to file descriptor 1 to stderr for the duration.

    HiGHS prints its banner on stdout the first time a ``Highs`` object is made in a
    process, whatever ``output_flag`` says; a JSON document the CLI prints afterwards
    must not be corrupted.  Not thread-safe (file descriptors are process-wide).
    """
    try:
        sys.stdout.flush()
    except (AttributeError, ValueError):
        pass
    try:
        saved = os.dup(1)
    except OSError:  # no fd 1 at all: nothing to protect
        yield
        return
    try:
        os.dup2(2, 1)
        yield
    finally:
        _c_fflush()
        os.dup2(saved, 1)
        os.close(saved)


# ------------------------------------------------------------------ landmarks
def _landmarks(n_units: int, m: int, in_unit, in_obj, pair_unit, pair_obj) -> list | None:
    """Zhu-Givan landmarks of every model object, as Python-int bitsets (None: unreached).

    ``LM(o) = {o} | intersection over achievers u of (union of LM(i), i input of u)``,
    by a worklist from the units whose inputs are all initial.  Returns the list, or None
    when the work (bitset words touched) passes :data:`LANDMARK_MAX_WORK`: on large cyclic
    models the worklist revisits units many times (a uniform 1e5-unit FOON ran for more
    than 20 minutes), and landmarks only strengthen the model. Counting work, not seconds,
    keeps the model, and so the answer, deterministic.
    """
    words = m // 64 + 1
    work = 0
    ins = [[] for _ in range(n_units)]
    for u, o in zip(in_unit.tolist(), in_obj.tolist()):
        ins[u].append(o)
    outs = [[] for _ in range(n_units)]
    for u, o in zip(pair_unit.tolist(), pair_obj.tolist()):
        outs[u].append(o)
    consumers = [[] for _ in range(m)]
    for u, o in zip(in_unit.tolist(), in_obj.tolist()):
        consumers[o].append(u)
    need = [len(a) for a in ins]
    lm: list = [None] * m
    stack = [u for u in range(n_units) if need[u] == 0]
    queued = [need[u] == 0 for u in range(n_units)]
    while stack:
        u = stack.pop()
        queued[u] = False
        work += (len(ins[u]) + len(outs[u])) * words
        if work > LANDMARK_MAX_WORK:
            return None
        la = 0
        for i in ins[u]:
            la |= lm[i]
        for o in outs[u]:
            cand = la | (1 << o)
            old = lm[o]
            if old is None:
                lm[o] = cand
                for v in consumers[o]:
                    need[v] -= 1
                    if need[v] == 0 and not queued[v]:
                        queued[v] = True
                        stack.append(v)
            else:
                new = old & cand
                if new != old:
                    lm[o] = new
                    for v in consumers[o]:
                        if need[v] == 0 and not queued[v]:
                            queued[v] = True
                            stack.append(v)
    return lm


# ------------------------------------------------------------------ model
@dataclass
class MilpModel:
    """The pruned first-achiever model of one goal, in matrix form ``A z <= b``.

    Built by :func:`build_model`; shared by the cvxpy (HiGHS, Clarabel) and
    :func:`solve_scipy` backends.  Local unit ``j`` is global unit ``units[j]``,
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


def trim_plan(problem: PlanningProblem, order: list[int]) -> list[int]:
    """Drop units of a valid plan that the goal does not need (keeps the order).

    Simulates ``order``, records each object's first achiever, and keeps the first
    achievers reachable backward from the goal.  Never increases a nonnegative cost.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [1]], [[1], [3], [2]], [0], 2)
    >>> trim_plan(p, [0, 1, 2])
    [0, 2]
    """
    first: dict[int, int] = {}
    have = problem.initial.copy()
    for u in order:
        for o in problem.unit_outputs[u].tolist():
            if not have[o]:
                have[o] = True
                first[o] = u
    keep, stack, seen = set(), [problem.goal], {problem.goal}
    while stack:
        o = stack.pop()
        if problem.initial[o]:
            continue
        u = first[o]
        if u in keep:
            continue
        keep.add(u)
        for i in problem.unit_inputs[u].tolist():
            if i not in seen:
                seen.add(i)
                stack.append(i)
    return [u for u in order if u in keep]


def build_model(problem: PlanningProblem, units: np.ndarray | None = None,
                landmarks: bool = True) -> MilpModel:
    """Assemble the first-achiever IP of the goal over the given (pruned) units.

    Parameters
    ----------
    problem : PlanningProblem
        Its goal must be reachable and not initial.
    units : numpy.ndarray, optional
        Global unit ids to model; default: forward reachable and backward relevant.
    landmarks : bool
        Fix Zhu-Givan landmark objects to ``r = 1`` (skipped above
        :data:`LANDMARK_MAX_UNITS` units).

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
        lm = _landmarks(k, m, in_unit, in_obj, pair_unit, pair_obj)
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


def landmark_bound(model: MilpModel, unit_cost) -> float:
    """Lower bound from landmarks with pairwise disjoint achiever sets (no solver).

    Every plan reaches each landmark object, so it uses one of its achievers; for
    landmarks whose achiever sets are pairwise disjoint those units are distinct,
    and the sum of their cheapest achievers' costs is a lower bound.  Greedy pick:
    fewest achievers first (sole achievers = action landmarks), then dearest.

    Examples
    --------
    >>> # 0 -> 1 -> 2 (goal), unit 2 is a second way to make 1
    >>> p = PlanningProblem.from_lists(3, [[0], [1], [0]], [[1], [2], [1]], [0], 2)
    >>> landmark_bound(build_model(p), [1.0, 3.0, 2.0])
    4.0
    """
    c = np.asarray(unit_cost, dtype=float)[model.units]
    lm = model.landmarks
    if lm.size == 0:
        return 0.0
    is_lm = np.zeros(model.m, dtype=bool)
    is_lm[lm] = True
    sel = is_lm[model.pair_obj]
    objs, units = model.pair_obj[sel], model.pair_unit[sel]
    order = np.lexsort((units, objs))
    objs, units = objs[order], units[order]
    starts = np.flatnonzero(np.concatenate(([True], objs[1:] != objs[:-1])))
    groups = np.split(units, starts[1:])
    mins = [float(c[g].min()) for g in groups]
    taken = np.zeros(model.k, dtype=bool)
    total = 0.0
    for i in sorted(range(len(groups)), key=lambda i: (groups[i].size, -mins[i])):
        g = groups[i]
        if not taken[g].any():
            taken[g] = True
            total += mins[i]
    return total


# ------------------------------------------------------------------ cvxpy backends
def _cvxpy_problem(model: MilpModel, cost_z: np.ndarray, integer: bool,
                   cap: tuple[np.ndarray, float] | None = None):
    import cvxpy as cp

    kw = {"boolean": (np.flatnonzero(model.integrality),)} if integer else {}
    z = cp.Variable(model.n_vars, bounds=[model.lb, model.ub], **kw)
    A, b = model.A, model.b
    if cap is not None:  # lexicographic stage: primary cost <= optimum + tolerance
        A = sp.vstack([A, sp.csr_matrix(cap[0])]).tocsr()
        b = np.append(b, cap[1])
    return cp.Problem(cp.Minimize(cost_z @ z), [A @ z <= b]), z


def _compile(prob, solver) -> tuple[dict, float]:
    t0 = time.perf_counter()
    data, _, _ = prob.get_problem_data(solver)
    return data, time.perf_counter() - t0


def lp_bound(model: MilpModel, unit_cost, cap: tuple[np.ndarray, float] | None = None,
             time_limit: float | None = None
             ) -> tuple[float | None, np.ndarray | None, float, float]:
    """The LP relaxation of ``model`` solved by Clarabel through cvxpy.

    Parameters
    ----------
    model : MilpModel
    unit_cost : array_like
        Cost per global unit.
    cap : (numpy.ndarray, float), optional
        Extra row ``cap[0] @ z <= cap[1]`` (lexicographic stage).
    time_limit : float, optional
        Seconds for Clarabel (checked between interior-point iterations).

    Returns
    -------
    (value, x, compile seconds, solve seconds)
        ``value`` and the LP's ``x`` (one entry per model unit) are ``None`` unless
        Clarabel reports an accurate optimum.  ``value`` is a lower bound on the
        optimum up to Clarabel's tolerances (1e-8).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> v, x, _, _ = lp_bound(build_model(p), [1.0, 2.0])
    >>> round(v, 6), np.round(x, 6).tolist()
    (3.0, [1.0, 1.0])
    """
    import cvxpy as cp

    prob, z = _cvxpy_problem(model, model.objective_vector(unit_cost), False, cap)
    _, t_comp = _compile(prob, cp.CLARABEL)
    t0 = time.perf_counter()
    try:
        opts = {} if time_limit is None else {"time_limit": max(float(time_limit), 1e-3)}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "inaccurate" on a time limit
            prob.solve(solver=cp.CLARABEL, verbose=False, **opts)
    except cp.error.SolverError:
        return None, None, t_comp, time.perf_counter() - t0
    t_solve = time.perf_counter() - t0
    if prob.status != cp.OPTIMAL or prob.value is None or z.value is None:
        return None, None, t_comp, t_solve
    return float(prob.value), np.clip(z.value[: model.k], 0.0, 1.0), t_comp, t_solve


@dataclass
class _MipOutcome:
    status: str          # one of STATUSES
    plan: list[int] | None
    bound: float | None
    compile_s: float
    solve_s: float
    message: str = ""


def highs_answer(prob, model: "MilpModel", z) -> tuple[float | None, list[int] | None]:
    """HiGHS's dual bound and the plan in ``z``, or None where HiGHS has none.

    On a time limit cvxpy reports ``user_limit`` even when HiGHS holds no incumbent and the
    values are zeros: the primal solution status decides whether ``z`` is a plan at all.
    """
    info = prob.solver_stats.extra_stats if prob.solver_stats is not None else None
    bound = None
    if info is not None:
        db = getattr(info, "mip_dual_bound", None)
        if db is not None and np.isfinite(db):
            bound = float(db)
    has_solution = info is None or getattr(info, "primal_solution_status", 2) == 2
    plan = model.decode(z.value) if (z.value is not None and has_solution) else None
    return bound, plan


def _mip_highs(model: MilpModel, unit_cost, time_limit, mip_gap, cap=None) -> _MipOutcome:
    import cvxpy as cp

    prob, z = _cvxpy_problem(model, model.objective_vector(unit_cost), True, cap)
    _, t_comp = _compile(prob, cp.HIGHS)
    opts = {"mip_rel_gap": DEFAULT_MIP_GAP if mip_gap is None else float(mip_gap)}
    if time_limit is not None:
        opts["time_limit"] = max(float(time_limit), 1e-3)
    t0 = time.perf_counter()
    try:
        with quiet_stdout(), warnings.catch_warnings():
            # cvxpy warns "may be inaccurate" on user_limit; the plan check below decides
            warnings.simplefilter("ignore", UserWarning)
            prob.solve(solver=cp.HIGHS, verbose=False, **opts)
    except cp.error.SolverError as exc:
        return _MipOutcome("infeasible", None, None, t_comp, time.perf_counter() - t0,
                           f"HiGHS failed: {exc}")
    t_solve = time.perf_counter() - t0
    bound, plan = highs_answer(prob, model, z)
    st = prob.status
    if st == cp.OPTIMAL and plan is not None:
        return _MipOutcome("optimal", plan, bound, t_comp, t_solve)
    if st in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        return _MipOutcome("infeasible", None, None, t_comp, t_solve, "HiGHS: infeasible")
    # user_limit comes back even with no incumbent (values are then zeros): the plan
    # check above decides between the two time-limit statuses.
    return _MipOutcome("time_limit_feasible" if plan is not None else "time_limit_no_solution",
                       plan, bound, t_comp, t_solve, f"HiGHS status {st}")


def _mip_scipy(model: MilpModel, unit_cost, time_limit, mip_gap, cap=None) -> _MipOutcome:
    from scipy.optimize import Bounds, LinearConstraint, milp

    A, b = model.A, model.b
    if cap is not None:
        A = sp.vstack([A, sp.csr_matrix(cap[0])]).tocsr()
        b = np.append(b, cap[1])
    opts = {"mip_rel_gap": DEFAULT_MIP_GAP if mip_gap is None else float(mip_gap),
            "disp": False}
    if time_limit is not None:
        opts["time_limit"] = max(float(time_limit), 1e-3)
    t0 = time.perf_counter()
    with quiet_stdout():
        res = milp(model.objective_vector(unit_cost), integrality=model.integrality.astype(int),
                   bounds=Bounds(model.lb, model.ub),
                   constraints=LinearConstraint(A, -np.inf, b), options=opts)
    t_solve = time.perf_counter() - t0
    bound = getattr(res, "mip_dual_bound", None)
    bound = float(bound) if bound is not None and np.isfinite(bound) else None
    plan = model.decode(res.x) if res.x is not None else None
    if res.status == 0 and plan is not None:
        return _MipOutcome("optimal", plan, bound, 0.0, t_solve)
    if res.status == 2:
        return _MipOutcome("infeasible", None, None, 0.0, t_solve, res.message)
    return _MipOutcome("time_limit_feasible" if plan is not None else "time_limit_no_solution",
                       plan, bound, 0.0, t_solve, res.message)


# ------------------------------------------------------------------ driver
def _proves(ub: float, lb: float | None, integral: bool) -> bool:
    if lb is None:
        return False
    if integral:  # an integral optimum is at least ceil(LP)
        lb = math.ceil(lb - PROOF_TOL * max(1.0, abs(lb)))
    return ub <= lb + PROOF_TOL * max(1.0, abs(lb))


def _cost(c: np.ndarray, plan: list[int]) -> float:
    return float(c[sorted(set(plan))].sum()) if plan else 0.0


def _cap(model: MilpModel, c: np.ndarray, value: float, integral: bool):
    row = np.zeros(model.n_vars)
    row[: model.k] = c[model.units]
    tol = 0.5 if integral else PROOF_TOL * max(1.0, abs(value))
    return row, value + tol


def _stage(model: MilpModel, c: np.ndarray, candidates: list[list[int]], time_limit, mip_gap,
           backend: str, use_bounds: bool, lp: str, cap=None, admissible=None) -> dict:
    """Optimise ``c`` over ``model`` (optionally with a cap row); returns a dict of facts.

    ``candidates`` are valid plans (upper bounds); ``admissible(plan)`` says whether a
    new heuristic plan respects the cap of a lexicographic stage.
    """
    integral = bool(np.all(c == np.round(c)))
    out = {"compile": 0.0, "solve": 0.0, "lp": None, "solver": "none", "version": "",
           "message": ""}
    best = min(candidates, key=lambda pl: (_cost(c, pl), len(pl))) if candidates else None
    ub = _cost(c, best) if best is not None else math.inf
    lm_bound = landmark_bound(model, c)
    proved = False
    if backend == "highs" and use_bounds and best is not None and _proves(ub, lm_bound, integral):
        out.update(status="optimal", plan=best, bound=lm_bound, proof="proved by landmark bound",
                   source="cheapest_tree")
        proved = True
    want_lp = lp == "always" or (lp == "auto" and use_bounds and not proved)
    if backend == "highs" and want_lp and model.n_vars > LP_MAX_VARS:
        out["message"] = f"LP relaxation skipped ({model.n_vars} > LP_MAX_VARS variables)"
    elif backend == "highs" and want_lp:
        value, x_lp, tc, ts = lp_bound(model, c, cap, time_limit)
        out["compile"] += tc
        out["solve"] += ts
        out["lp"] = value
        if proved:
            return out
        if use_bounds and x_lp is not None and not _proves(ub, value, integral):
            # LP-guided rounding: Knuth on costs that make the LP's units cheap
            guided = np.asarray(c, dtype=float).copy()
            guided[model.units] = c[model.units] / (x_lp + 0.01)
            alt = cheapest_tree(model.problem, guided, allowed=model.units)
            if alt is not None and (admissible is None or admissible(alt[1])) \
                    and _cost(c, alt[1]) < ub:
                best, ub = alt[1], _cost(c, alt[1])
        if use_bounds and best is not None and _proves(ub, value, integral):
            out.update(status="optimal", plan=best, bound=value, proof="proved by LP bound",
                       source="cheapest_tree", solver="Clarabel", version=_version("clarabel"))
            return out
    if proved:
        return out
    if time_limit is not None:  # the LP used part of the budget
        time_limit = max(time_limit - out["compile"] - out["solve"], 1e-3)
    if backend == "highs":
        res = _mip_highs(model, c, time_limit, mip_gap, cap)
        out.update(solver="HiGHS", version=_version("highspy"))
    else:
        res = _mip_scipy(model, c, time_limit, mip_gap, cap)
        out.update(solver="scipy.optimize.milp", version=_version("scipy"))
    out["compile"] += res.compile_s
    out["solve"] += res.solve_s
    status, plan, source, bound = res.status, res.plan, "milp", res.bound
    messages = [out["message"], res.message]
    if status == "optimal" and plan is not None:
        value = _cost(c, plan)
        bound = value if bound is None else min(bound, value)
        if (best is not None and _cost(c, best) < value - PROOF_TOL * max(1.0, value)) or \
                not _proves(value, bound, integral):
            # the solver's "optimal" contradicts a known plan or its own bound: unproved
            status = "time_limit_feasible"
            messages.append(f"{out['solver']} reported optimal {value} but its bound is {bound}; "
                            "not claimed optimal")
    if best is not None and (plan is None or _cost(c, best) < _cost(c, plan)):
        if status in ("time_limit_feasible", "time_limit_no_solution"):
            # a time limit left no (or a worse) incumbent: keep the heuristic plan
            plan, source, status = best, "cheapest_tree", "time_limit_feasible"
    out.update(status=status, plan=plan, bound=bound,
               proof="solver" if status == "optimal" else "", source=source if plan else "",
               message="; ".join(x for x in messages if x))
    return out


def _run(problem: PlanningProblem, costs, secondary_costs, time_limit, mip_gap, backend: str,
         use_bounds: bool, lp: str) -> MilpSolution:
    t_start = time.perf_counter()
    c = _check_costs(problem, costs)
    c2 = None if secondary_costs is None else _check_costs(problem, secondary_costs)
    g = problem.goal
    if problem.initial[g]:
        return MilpSolution("optimal", [], 0.0, 0.0, 0.0, 0.0 if lp == "always" else None,
                            0.0 if c2 is not None else None, "goal initially available", "",
                            0.0, build_seconds=time.perf_counter() - t_start,
                            message="goal is in the kitchen")
    reached, usable = forward_reachable(problem)
    if not reached[g]:
        return MilpSolution("unreachable", build_seconds=time.perf_counter() - t_start,
                            message=f"goal {g} is not reachable from the kitchen "
                                    "(relaxed forward fixpoint); no solver called")
    units = np.flatnonzero(backward_relevant(problem, usable))
    knuth = cheapest_tree(problem, c, allowed=units)
    if knuth is None:  # pragma: no cover - forward reachability guarantees a tree
        raise RuntimeError("reachable goal without a Knuth tree over the relevant units")
    model = build_model(problem, units)
    build_s = time.perf_counter() - t_start
    deadline = None if time_limit is None else t_start + float(time_limit)

    def remaining():
        return None if deadline is None else max(deadline - time.perf_counter(), 1e-3)

    st = _stage(model, c, [knuth[1]], remaining(), mip_gap, backend, use_bounds, lp)
    sol = MilpSolution(st["status"], heuristic_objective=knuth[0], n_vars=model.n_vars,
                       n_constraints=model.n_constraints, n_units_in_model=model.k,
                       build_seconds=build_s)
    compile_s, solve_s = st["compile"], st["solve"]
    plan, status, proof = st["plan"], st["status"], st["proof"]
    bound, lp_value, solver, version = st["bound"], st["lp"], st["solver"], st["version"]
    message = st.get("message", "")
    if c2 is not None and plan is not None and status in ("optimal", "time_limit_feasible"):
        primary = _cost(c, plan)
        integral = bool(np.all(c == np.round(c)))
        cap = _cap(model, c, primary, integral)

        def admissible(pl):  # respects the primary cap
            return _cost(c, pl) <= cap[1]

        cands = [plan]
        alt = cheapest_tree(problem, c2, allowed=units)
        if alt is not None and admissible(alt[1]):
            cands.append(alt[1])
        st2 = _stage(model, c2, cands, remaining(), mip_gap, backend, use_bounds,
                     "auto" if lp != "never" else "never", cap, admissible)
        compile_s += st2["compile"]
        solve_s += st2["solve"]
        if st2["plan"] is not None:
            plan = st2["plan"]
            sol.source = st2["source"]
        if st2["status"] != "optimal":
            status = "time_limit_feasible" if plan is not None else st2["status"]
        if status != "optimal":
            proof = ""
        elif proof != st2["proof"]:
            proof = f"{proof}; secondary {st2['proof']}"
        solver = st2["solver"] if st2["solver"] != "none" else solver
        version = st2["version"] or version
        message = "; ".join(x for x in (message, st2.get("message", "")) if x)
        sol.secondary_objective = _cost(c2, plan) if plan is not None else None
    else:
        sol.source = st["source"]
    sol.status = status
    sol.units = list(plan) if plan is not None else []
    sol.objective = _cost(c, plan) if plan is not None else None
    sol.best_bound = bound
    if sol.objective is not None and bound is not None:
        sol.gap = max(0.0, (sol.objective - bound) / max(abs(sol.objective), 1e-9))
        if status == "optimal":
            sol.gap = 0.0 if sol.gap < PROOF_TOL * 10 else sol.gap
    sol.lp_bound = lp_value
    sol.proof = proof
    sol.compile_seconds, sol.solve_seconds = compile_s, solve_s
    sol.solver, sol.solver_version, sol.message = solver, version, message
    return sol


def solve(problem: PlanningProblem, costs, secondary_costs=None, time_limit: float | None = None,
          mip_gap: float | None = None, *, use_bounds: bool = True, lp: str = "auto"
          ) -> MilpSolution:
    """Cheapest task tree for ``problem.goal``, proved optimal when the status says so.

    Parameters
    ----------
    problem : PlanningProblem
    costs : array_like
        Nonnegative cost per unit; minimise the sum over used units (1 for fewest
        units, ``-log(rate)`` for highest reliability, input counts, any table).
    secondary_costs : array_like, optional
        Lexicographic tie-break: after the primary optimum ``v`` is known, minimise
        these subject to ``primary <= v + tol`` (``tol = 0.5`` for integral primary
        costs, else ``1e-6 * max(1, |v|)``).
    time_limit : float, optional
        Wall-clock seconds for the whole query's MIP calls.
    mip_gap : float, optional
        Relative gap HiGHS must close (default :data:`DEFAULT_MIP_GAP`).
    use_bounds : bool
        Allow the landmark / LP bound to prove the Knuth tree optimal without a MIP
        (False: always run the MIP; for cross-checks).
    lp : {"auto", "always", "never"}
        When to solve the LP relaxation with Clarabel: only when needed for a proof,
        always (to report ``lp_bound``), or never.

    Returns
    -------
    MilpSolution

    References
    ----------
    Imai & Fukunaga, JAIR 54 (2015); Knuth, IPL 6 (1977).

    Examples
    --------
    >>> # two routes to 3: unit 0 alone, or units 1 then 2
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> s = solve(p, [1, 1, 1])
    >>> s.status, s.units, s.objective
    ('optimal', [0], 1.0)
    >>> solve(p, [5, 1, 1]).units
    [1, 2]
    """
    if lp not in ("auto", "always", "never"):
        raise ValueError("lp must be 'auto', 'always' or 'never'")
    return _run(problem, costs, secondary_costs, time_limit, mip_gap, "highs", use_bounds, lp)


def solve_scipy(problem: PlanningProblem, costs, secondary_costs=None,
                time_limit: float | None = None, mip_gap: float | None = None) -> MilpSolution:
    """Same model solved by :func:`scipy.optimize.milp` (HiGHS inside scipy); for cross-checks.

    Always runs the MIP (no bound shortcuts, no warm start, no LP).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> s = solve_scipy(p, [5, 1, 1])
    >>> s.status, s.units, s.objective, s.solver
    ('optimal', [1, 2], 2.0, 'scipy.optimize.milp')
    """
    return _run(problem, costs, secondary_costs, time_limit, mip_gap, "scipy", False, "never")
