"""The upper bound of every query: Knuth's cheapest tree, an executable plan found without a solver.

References
----------
D. E. Knuth, "A generalization of Dijkstra's algorithm", Information Processing
Letters 6(1) (1977) 1-5.
"""
from __future__ import annotations

import heapq

import numpy as np

from .problem import PlanningProblem, gather_rows

__all__ = ["cheapest_tree", "check_costs"]


def check_costs(problem: PlanningProblem, unit_cost) -> np.ndarray:
    c = np.asarray(unit_cost, dtype=float).ravel()
    if c.shape != (problem.n_units,):
        raise ValueError(f"need one cost per unit ({problem.n_units}), got shape {c.shape}")
    if not np.all(np.isfinite(c)) or np.any(c < 0):
        raise ValueError("unit costs must be finite and nonnegative")
    return c


def cheapest_tree(problem: PlanningProblem, unit_cost, allowed: np.ndarray | None = None
                  ) -> tuple[float, list[int]] | None:
    """Cheapest task tree under tree-cost (sub-trees counted per use): Knuth's algorithm.

    Parameters
    ----------
    problem : PlanningProblem
    unit_cost : array_like
        Nonnegative cost per unit.
    allowed : numpy.ndarray, optional
        ``bool[n_units]`` or unit ids: only these units may be used (e.g. the pruned set).

    Returns
    -------
    (float, list of int) or None
        The de-duplicated cost of the extracted tree and its units in a valid
        execution order; ``(0.0, [])`` if the goal is initially available; ``None``
        if the goal cannot be made with the allowed units.

    Notes
    -----
    Object cost ``d(o) = 0`` for initial objects, else the minimum over units ``u``
    that can supply ``o`` of ``c_u + sum of d(i)`` over inputs ``i`` of ``u`` (a
    superior function, so Knuth's generalisation of Dijkstra applies).  Shared
    sub-trees are counted once per use in ``d``, but the extracted tree is
    de-duplicated, so the returned cost is that of a real plan: an executable upper
    bound on the optimum (exact when no sub-tree is shared).  Ties break on the
    lowest unit id (heap entries are ``(cost, unit, object)``).

    References
    ----------
    Knuth, IPL 6 (1977) 1-5.

    Examples
    --------
    >>> # two routes to 3: unit 0 (cost 5) or units 1, 2 (cost 1 each)
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> cheapest_tree(p, [5, 1, 1])
    (2.0, [1, 2])
    """
    c = check_costs(problem, unit_cost)
    initial, goal = problem.initial, problem.goal
    if initial[goal]:
        return 0.0, []
    n_units = problem.n_units
    if allowed is None:
        mask = np.ones(n_units, dtype=bool)
    else:
        allowed = np.asarray(allowed)
        if allowed.dtype == bool:
            mask = allowed
        else:
            mask = np.zeros(n_units, dtype=bool)
            mask[allowed.astype(np.int64)] = True
    ids = np.flatnonzero(mask)
    pre_u, out_u, pre = problem.pre_by_unit, problem.add_eff_by_unit, problem.pre
    # Unsatisfied (non-initial) inputs per allowed unit.
    row_of = np.repeat(ids, np.diff(pre_u.indptr)[ids])
    ins = gather_rows(pre_u.indptr, pre_u.indices, ids)
    need_arr = np.bincount(row_of[~initial[ins]], minlength=n_units)
    need = dict(zip(ids.tolist(), need_arr[ids].tolist()))
    acc: dict[int, float] = {}
    best: dict[int, tuple[float, int]] = {}
    settled: dict[int, int] = {}   # object -> settle rank
    pred: dict[int, int] = {}
    heap: list[tuple[float, int, int]] = []
    out_ptr, out_idx, pre_ptr, pre_idx = out_u.indptr, out_u.indices, pre.indptr, pre.indices

    def fire(u: int) -> None:
        val = float(c[u]) + acc.get(u, 0.0)
        for o in out_idx[out_ptr[u]:out_ptr[u + 1]].tolist():
            if initial[o] or o in settled:
                continue
            cur = best.get(o)
            if cur is None or (val, u) < cur:
                best[o] = (val, u)
                heapq.heappush(heap, (val, u, o))

    for u in ids[need_arr[ids] == 0].tolist():
        fire(u)
    while heap:
        val, u, o = heapq.heappop(heap)
        if o in settled or best[o] != (val, u):
            continue  # stale entry
        settled[o] = len(settled)
        pred[o] = u
        if o == goal:
            break
        cons = pre_idx[pre_ptr[o]:pre_ptr[o + 1]]
        for v in cons[mask[cons]].tolist():
            need[v] -= 1
            acc[v] = acc.get(v, 0.0) + val
            if need[v] == 0:
                fire(v)
    if goal not in settled:
        return None
    # Extract the tree; order each unit by the earliest settle rank it is used for.
    key: dict[int, int] = {}
    stack, seen = [goal], {goal}
    while stack:
        o = stack.pop()
        u = pred[o]
        key[u] = min(key.get(u, settled[o]), settled[o])
        for i in pre_u.indices[pre_u.indptr[u]:pre_u.indptr[u + 1]].tolist():
            if not initial[i] and i not in seen:
                seen.add(i)
                stack.append(i)
    order = sorted(key, key=lambda u: (key[u], u))
    return float(c[order].sum()) if order else 0.0, order
