"""Implicit hitting sets over landmarks: optimal delete-free plans (Haslum, Slaney, Thiebaux 2012).

A set of units is a plan exactly when it hits every landmark (a set of units every plan uses
one of). So: keep a few landmarks, find a cheapest set ``H`` that hits them all; if the units
of ``H`` reach the goal, ``H`` is an optimal plan; if not, the facts they reach give a
landmark that ``H`` misses, and the loop goes on. The cost of an optimal hitting set is a
lower bound on the optimum at every step, and every plan found on the way is an upper bound.

This module holds the pieces: reachability of a unit set, the minimal landmark a non-plan
gives (saturated: every unit of it completes the plan), a greedy hitting set, and an exact
one by a MIP through :func:`~.solvers.solve_mip` (HiGHS). :mod:`.ihs` runs the loop.

References
----------
P. Haslum, J. Slaney and S. Thiebaux, "Minimal landmarks for optimal delete-free planning",
ICAPS 2012.

B. Bonet and M. Helmert, "Strengthening landmark heuristics via hitting sets", ECAI 2010.
"""
from __future__ import annotations

import heapq

import numpy as np
import scipy.sparse as sp

from .limits import Deadline
from .solvers import Answer, solve_mip
from .task import LocalTask, reach

__all__ = ["reach", "minimal_landmark", "greedy_hitting_set", "extend_hitting_set", "exact_hitting_set", "Landmarks"]


def minimal_landmark(task: LocalTask, chosen, cost: list[float], budget: int | None = None,
                     rank: list[int] | None = None) -> list[int]:
    """A landmark that the non-plan ``chosen`` misses, made minimal by saturation.

    The facts ``F`` that ``chosen`` reaches do not hold the goal, so every plan uses a unit
    that needs only facts of ``F`` and adds one outside it (the first such unit of the plan).
    To make that cut small, units are added to ``chosen`` (cheapest first, then by id) as long
    as the goal stays out of reach; each addition grows ``F``. What is left in the cut then
    consists of units each of which alone would complete a plan: a minimal landmark.

    Parameters
    ----------
    task : LocalTask
    chosen : bytearray
        Mask over local units; must not reach the goal (it is not changed).
    cost : list of float
        Local unit costs (the order of saturation).
    budget : int, optional
        At most this many consumer visits on tentative additions; past it the saturation stops
        and the (still valid, less minimal) cut is returned.
    rank : list of int, optional
        Tie-break among units of equal cost (lower first; default: the unit id). Other orders
        give other minimal landmarks of the same non-plan.

    Returns
    -------
    list of int
        Sorted local unit ids.

    Examples
    --------
    >>> from foon_opt.planning.problem import PlanningProblem
    >>> from foon_opt.planning.task import local_task
    >>> # goal 3 needs 1 and 2; unit 0 makes 1, unit 1 makes 2, unit 2 makes 3 from 1 and 2
    >>> t = local_task(PlanningProblem.from_lists(4, [[0], [0], [1, 2]], [[1], [2], [3]], [0], 3))
    >>> minimal_landmark(t, bytearray(3), [1.0, 1.0, 1.0])   # nothing chosen: adds 0 and 1, 2 is left
    [2]
    """
    m, g, pre, eff, cons = task.m, task.goal, task.pre, task.eff, task.consumers
    inside = bytearray(chosen)
    have = bytearray(m + 1)
    have[m] = 1
    need = [len(p) for p in pre]
    candidates: list[tuple[float, int, int]] = []
    order = range(task.k) if rank is None else rank

    def spread(start: list[int], log: list[int] | None) -> bool:
        """Propagate new facts through the units inside; False when the goal is reached."""
        stack = start
        while stack:
            f = stack.pop()
            for a in cons[f]:
                need[a] -= 1
                if log is not None:
                    log.append(a)
                if need[a] == 0:
                    if inside[a]:
                        for e in eff[a]:
                            if not have[e]:
                                if e == g:
                                    return False
                                have[e] = 1
                                if log is not None:
                                    log.append(~e)
                                stack.append(e)
                    else:
                        heapq.heappush(candidates, (cost[a], order[a], a))
        return True

    if not spread([m], None):
        raise ValueError("minimal_landmark needs a set of units that does not reach the goal")
    visits = 0
    while candidates:
        _, _, a = heapq.heappop(candidates)
        if inside[a] or need[a]:
            continue                # fired already, or pushed during an addition that was undone
        new = [e for e in eff[a] if not have[e]]
        if not new or g in new:
            continue
        if budget is not None and visits > budget:
            break
        log: list[int] = []
        inside[a] = 1
        for e in new:
            have[e] = 1
        if spread(list(new), log):
            continue
        # the goal came within reach: undo this addition
        visits += len(log)
        inside[a] = 0
        for e in new:
            have[e] = 0
        for x in log:
            if x >= 0:
                need[x] += 1
            else:
                have[~x] = 0
    return sorted(a for a in range(task.k)
                  if not inside[a] and need[a] == 0 and any(not have[e] for e in eff[a]))


class Landmarks:
    """A growing collection of landmarks over local units (duplicates are dropped).

    Examples
    --------
    >>> L = Landmarks(3)
    >>> L.add([0, 1]), L.add([1, 0]), L.add([2])
    (True, False, True)
    >>> len(L), L.occurrences[1]
    (2, [0])
    """

    def __init__(self, k: int):
        self.k = k
        self.sets: list[list[int]] = []
        self.occurrences: list[list[int]] = [[] for _ in range(k)]
        self._seen: set[tuple[int, ...]] = set()

    def __len__(self) -> int:
        return len(self.sets)

    def add(self, units) -> bool:
        key = tuple(sorted(set(int(u) for u in units)))
        if not key:
            raise ValueError("an empty landmark: no plan exists, which reachability should have shown")
        if key in self._seen:
            return False
        self._seen.add(key)
        i = len(self.sets)
        self.sets.append(list(key))
        for u in key:
            self.occurrences[u].append(i)
        return True

    def unhit(self, chosen) -> list[int]:
        """Indices of the landmarks no unit of ``chosen`` (a mask) hits."""
        return [i for i, s in enumerate(self.sets) if not any(chosen[u] for u in s)]

    def matrix(self) -> tuple[sp.csr_matrix, np.ndarray]:
        """``landmarks x columns`` 0/1 matrix over the units that occur, and those units."""
        cols = np.flatnonzero([bool(o) for o in self.occurrences])
        where = np.full(self.k, -1, dtype=np.int64)
        where[cols] = np.arange(cols.size)
        lens = [len(s) for s in self.sets]
        rows = np.repeat(np.arange(len(self.sets)), lens)
        flat = where[np.fromiter((u for s in self.sets for u in s), dtype=np.int64, count=int(sum(lens)))]
        return sp.csr_matrix((np.ones(flat.size), (rows, flat)), shape=(len(self.sets), cols.size)), cols


def greedy_hitting_set(landmarks: Landmarks, cost: list[float], start=None) -> bytearray:
    """A cheap hitting set: ``start`` (a mask) plus, greedily, the unit with the lowest cost per
    landmark it newly hits (ties: the lowest id). No optimality claim.

    Examples
    --------
    >>> L = Landmarks(3)
    >>> _ = L.add([0, 1]), L.add([1, 2])
    >>> list(greedy_hitting_set(L, [1.0, 1.0, 1.0]))
    [0, 1, 0]
    """
    chosen = bytearray(landmarks.k) if start is None else bytearray(start)
    hit = bytearray(b"\x01") * len(landmarks)
    for i in landmarks.unhit(chosen):
        hit[i] = 0
    occ = landmarks.occurrences
    count = [sum(1 for i in occ[u] if not hit[i]) if not chosen[u] else 0 for u in range(landmarks.k)]
    heap = [(cost[u] / count[u], u, count[u]) for u in range(landmarks.k) if count[u]]
    heapq.heapify(heap)
    while heap:
        _, u, n = heapq.heappop(heap)
        if chosen[u] or count[u] == 0:
            continue
        if n != count[u]:            # stale score: push the current one
            heapq.heappush(heap, (cost[u] / count[u], u, count[u]))
            continue
        chosen[u] = 1
        for i in occ[u]:
            if not hit[i]:
                hit[i] = 1
                for v in landmarks.sets[i]:
                    count[v] -= 1
    return chosen


def extend_hitting_set(landmarks: Landmarks, cost: list[float], chosen: bytearray, new: list[int]) -> None:
    """Make ``chosen`` hit the landmarks ``new`` (indices) too, one unit each: the cheapest, then
    the one in the most landmarks, then the lowest id. The incremental step of the greedy sets.

    Examples
    --------
    >>> L = Landmarks(3)
    >>> _ = L.add([0, 1]), L.add([1, 2])
    >>> h = bytearray(3); extend_hitting_set(L, [1.0, 1.0, 1.0], h, [0, 1]); list(h)
    [0, 1, 0]
    """
    occ, sets = landmarks.occurrences, landmarks.sets
    for i in new:
        units = sets[i]
        if any(chosen[u] for u in units):
            continue
        chosen[min(units, key=lambda u: (cost[u], -len(occ[u]), u))] = 1


def exact_hitting_set(landmarks: Landmarks, cost: list[float], deadline: Deadline, backend: str = "highs",
                      rows: list[tuple[list[float], float]] = (), mip_gap: float | None = None
                      ) -> tuple[Answer, bytearray | None]:
    """A cheapest hitting set by a MIP (HiGHS through :func:`~.solvers.solve_mip`).

    ``rows``: extra constraints ``sum_u w[u] x_u <= rhs`` over local units (a cost cap in a
    lexicographic second stage). ``mip_gap`` overrides the deadline's relative gap (for whole
    costs a gap below ``1 / upper bound`` still proves the optimum). Returns the solver's answer
    (its ``bound`` is a lower bound on every plan's cost that satisfies the rows) and the set
    found as a mask, if any.
    """
    A, cols = landmarks.matrix()
    n = cols.size
    c = np.asarray(cost, dtype=float)[cols]
    blocks, rhs = [-A], [-np.ones(A.shape[0])]
    for w, r in rows:
        blocks.append(sp.csr_matrix(np.asarray(w, dtype=float)[cols][None, :]))
        rhs.append(np.array([r], dtype=float))
    M = sp.vstack(blocks).tocsr()
    ans = solve_mip(M, np.concatenate(rhs), c, np.zeros(n), np.ones(n), np.ones(n, dtype=bool), deadline, backend,
                    mip_gap=mip_gap)
    if ans.x is None:
        return ans, None
    chosen = bytearray(landmarks.k)
    for j in cols[np.asarray(ans.x) > 0.5].tolist():
        chosen[j] = 1
    return ans, chosen
