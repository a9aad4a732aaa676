"""The reachability LP: a lower bound from the delete-free IP without its ordering rows.

Variables ``x_u`` (unit used) and ``r_f`` (fact reached), all in ``[0, 1]``::

    min  sum_u c_u x_u
    s.t. r_goal = 1
         r_f <= sum_{u adds f} x_u         (a reached fact has an achiever)
         x_u <= r_f   for f in pre(u)       (a used unit has its inputs)

Every plan satisfies these rows (``x`` and ``r`` its 0/1 indicators), so the LP optimum is a
lower bound on every plan's cost: the first-achiever IP of :mod:`.model` (Imai and Fukunaga,
JAIR 2015) with its ``f`` variables merged into ``x`` and its ordering rows (``t``, big-M)
dropped. Dropping them costs nothing measurable here: on the uniform synthetic FOON at 1e4
units (item 1983) the LP of the whole first-achiever model and of this one are both 72.6
(LM-cut: 42; the hitting sets after 60 s: 65), and this one has 13,150 columns instead of
35,724 and solves in 0.7 s (HiGHS) instead of 2.2 s. At 1e5 units neither LP finishes in
60 s (HiGHS simplex, IPM and PDLP tried), so :func:`reachability_lp` is meant for tasks up
to :data:`LP_MAX_UNITS` units.

HiGHS (dual simplex, in this process: these LPs are small) solves it; Clarabel's interior
point, the driver's LP engine, did not finish it in 30 s. The bound is not HiGHS's objective
but the weak-duality value of its row duals, recomputed here (:func:`dual_bound`): any duals of
the right sign give a valid bound, so the proof does not rest on the solver's tolerances.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .answers import quiet_output
from .highs_worker import build
from .limits import Deadline
from .task import LocalTask

__all__ = ["reachability_lp", "reachability_model", "lp_guided_costs", "dual_bound", "LP_MAX_UNITS"]

#: Above this many units the LP is not tried (uniform 1e4: 9,424 units, 0.7-2 s; uniform 1e5:
#: 94,275 units, no LP solver finished in 60 s).
LP_MAX_UNITS = 20_000


def _matrix(task: LocalTask) -> sp.csr_matrix:
    """The LP's rows over ``z = [x (k), r (m)]``: achiever rows first, then precondition rows."""
    k, m, init = task.k, task.m, task.init
    ach_f = np.fromiter((f for f in range(m) for _ in task.achievers[f]), dtype=np.int64)
    ach_u = np.fromiter((u for f in range(m) for u in task.achievers[f]), dtype=np.int64)
    pre_u = np.fromiter((u for u in range(k) for f in task.pre[u] if f != init), dtype=np.int64)
    pre_f = np.fromiter((f for u in range(k) for f in task.pre[u] if f != init), dtype=np.int64)
    q = pre_u.size
    ar_m, ar_q = np.arange(m), np.arange(q)
    rows = np.concatenate([ar_m, ach_f, m + ar_q, m + ar_q])
    cols = np.concatenate([k + ar_m, ach_u, pre_u, k + pre_f])
    vals = np.concatenate([np.ones(m), -np.ones(ach_u.size), np.ones(q), -np.ones(q)])
    return sp.csr_matrix((vals, (rows, cols)), shape=(m + q, k + m))


def _solve(A: sp.csr_matrix, b: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray, deadline: Deadline
           ) -> tuple[np.ndarray, np.ndarray] | None:
    """HiGHS's primal and row duals of ``min c z, A z <= b, lb <= z <= ub``; None if not optimal."""
    n, rows = A.shape[1], A.shape[0]
    csc = A.tocsc()
    csc.sort_indices()
    arrays = {"shape": np.array(csc.shape), "start": csc.indptr, "index": csc.indices, "value": csc.data,
              "b": b, "c": c, "lb": lb, "ub": ub, "integer": np.zeros(n, dtype=np.int32)}
    options: dict = {"solver": "simplex"}
    left = deadline.for_solver()
    if left is not None:
        if left <= 0:
            return None
        options["time_limit"] = left
    try:
        with quiet_output():
            h = build(arrays, options)
            h.run()
            status = h.modelStatusToString(h.getModelStatus())
            sol = h.getSolution()
            x, y = np.asarray(sol.col_value, dtype=float), np.asarray(sol.row_dual, dtype=float)
    except (ImportError, ValueError, RuntimeError, ArithmeticError):
        return None
    if status != "Optimal" or x.size != n or y.size != rows:
        return None
    return x, y


def reachability_lp(task: LocalTask, cost: list[float], deadline: Deadline | None = None,
                    landmarks=()) -> tuple[float | None, np.ndarray | None]:
    """The reachability LP's bound on ``task`` under local unit costs, and its ``x``.

    ``landmarks`` (lists of local units, e.g. LM-cut's cuts) join as rows ``sum x_u >= 1``:
    the LP lets cycles support each other fractionally, which a landmark cuts off (uniform
    1e4, item 1983: 72.6 alone, 75.0 with LM-cut's 42 cuts; more cuts, separated by a
    min cut in the justification graph, crept to 75.4 in 200 s: not worth it).

    Returns ``(None, None)`` when the solver gave no proved optimum (time limit, failure).

    Examples
    --------
    >>> from foon_opt.planning.problem import PlanningProblem as P
    >>> from foon_opt.planning import task
    >>> # the goal 3 needs 1 and 2: unit 0 or 1 makes 1 (cost 2 or 3), unit 2 makes 2 (cost 1)
    >>> t = task.local_task(P.from_lists(4, [[0], [0], [0], [1, 2]], [[1], [1], [2], [3]], [0], 3))
    >>> bound, x = reachability_lp(t, [2.0, 3.0, 1.0, 1.0]); (round(bound, 6), (x > 0.5).tolist())
    (4.0, [True, False, True, True])
    >>> round(reachability_lp(t, [2.0, 3.0, 1.0, 1.0], landmarks=[[0, 1], [2]])[0], 6)
    4.0
    """
    A, b, c, lb, ub = reachability_model(task, cost, landmarks)
    got = _solve(A, b, c, lb, ub, deadline or Deadline())
    if got is None:
        return None, None
    x, y = got
    return max(0.0, dual_bound(A, b, c, lb, ub, y)), np.clip(x[:task.k], 0.0, 1.0)


def reachability_model(task: LocalTask, cost, landmarks=()) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray,
                                                                       np.ndarray, np.ndarray]:
    """``(A, b, c, lb, ub)`` of the reachability LP over ``z = [x (k), r (m)]`` (``A z <= b``),
    with a row ``sum x_u >= 1`` for each of ``landmarks`` (lists of local units). The LP of
    :func:`reachability_lp`, and with ``z`` integral the IP of :mod:`.reach_ip`.

    >>> from foon_opt.planning.problem import PlanningProblem as P
    >>> from foon_opt.planning import task
    >>> t = task.local_task(P.from_lists(3, [[0], [1]], [[1], [2]], [0], 2))
    >>> A, b, c, lb, ub = reachability_model(t, [1.0, 1.0], [[0]])
    >>> A.shape, c.tolist(), lb.tolist()
    ((4, 4), [1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
    """
    k, m = task.k, task.m
    A = _matrix(task)
    c = np.concatenate([np.asarray(cost, dtype=float), np.zeros(m)])
    lb, ub = np.zeros(k + m), np.ones(k + m)
    lb[k + task.goal] = 1.0
    b = np.zeros(A.shape[0])
    landmarks = [sorted(set(int(u) for u in L)) for L in landmarks]
    if landmarks:
        rows = np.repeat(np.arange(len(landmarks)), [len(L) for L in landmarks])
        cols = np.fromiter((u for L in landmarks for u in L), dtype=np.int64, count=rows.size)
        cuts = sp.csr_matrix((-np.ones(rows.size), (rows, cols)), shape=(len(landmarks), k + m))
        A, b = sp.vstack([A, cuts]).tocsr(), np.concatenate([b, -np.ones(len(landmarks))])
    return A, b, c, lb, ub


def dual_bound(A: sp.csr_matrix, b: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray,
               y: np.ndarray) -> float:
    """A lower bound on ``min c z  s.t.  A z <= b, lb <= z <= ub`` from any row duals ``y``.

    With ``y <= 0`` (clipped here), ``c z = (c - A'y) z + y'A z >= sum_j min(d_j lb_j, d_j ub_j)
    + y'b`` for every feasible ``z`` (``d = c - A'y``): weak duality, whatever ``y`` is.

    >>> A = sp.csr_matrix([[-1.0, -1.0]])            # z0 + z1 >= 1, costs 2 and 1
    >>> dual_bound(A, np.array([-1.0]), np.array([2.0, 1.0]), np.zeros(2), np.ones(2), np.array([-1.0]))
    1.0
    """
    y = np.minimum(np.asarray(y, dtype=float), 0.0)
    d = np.asarray(c, dtype=float) - A.T @ y
    return float(y @ b + np.minimum(d * lb, d * ub).sum())


def lp_guided_costs(cost, x: np.ndarray) -> np.ndarray:
    """Costs that make the units the LP uses cheap (``c / (x + 0.01)``): for Knuth's tree.

    >>> lp_guided_costs([1.0, 1.0], np.array([1.0, 0.0])).round(3).tolist()
    [0.99, 100.0]
    """
    return np.asarray(cost, dtype=float) / (np.clip(x, 0.0, 1.0) + 0.01)
