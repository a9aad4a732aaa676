"""LM-cut: disjunctive action landmarks with a cost partitioning, an admissible bound at once.

Each round computes h^max under the costs left, picks for every unit its most expensive
precondition (its supporter), and cuts the justification graph in front of the goal zone (the
facts that reach the goal over units of zero cost left): every plan must use one of the units
that cross the cut, so they form a landmark. The cheapest of them is charged to the landmark
and taken off all of them; the charges add up to an admissible bound (a cost partitioning),
and the landmarks seed the hitting-set solver of :mod:`.hitting_set`. After a cut, h^max is
updated incrementally from the cut units only (costs only go down, so values only go down),
as Fast Downward does; this is the step that makes LM-cut cheap enough to run on 1e5 units.

Costs are floats (``-log`` rates); a remainder below :data:`ZERO` of a unit's own cost is
taken as zero: that only gives away a sliver of the partition, so the bound stays admissible.

References
----------
M. Helmert and C. Domshlak, "Landmarks, critical paths and abstractions: what's the difference
anyway?", ICAPS 2009.

F. Pommerening and M. Helmert, "Incremental LM-cut", ICAPS 2013 (incremental h^max inside
the cut loop; Fast Downward's ``LandmarkCutLandmarks``).
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

from .task import LocalTask

__all__ = ["LmCut", "lmcut", "LMCUT_MAX_WORK", "ZERO"]

#: Relative remainder of a unit's cost below which it counts as spent.
ZERO = 1e-9
#: Rounds stop when rounds x task size passes this (each round walks the whole task: a chain of
#: n units takes n rounds, n^2 in all), about a second here. Stopping early keeps a bound: the
#: charges so far. The hitting-set backend, for which LM-cut is the engine, gives more.
LMCUT_MAX_WORK = 2 * 10**6


@dataclass
class LmCut:
    """The outcome of :func:`lmcut`.

    Attributes
    ----------
    value : float
        The LM-cut bound (``math.inf`` when the goal cannot be reached with the task's units).
    landmarks : list of list of int
        The cuts, as local unit ids (sorted); every plan uses a unit of each.
    charges : list of float
        What each cut took off its units (they sum to ``value``).
    complete : bool
        False when the deadline or the work budget ended the rounds early (``value`` is
        still a bound).
    """

    value: float
    landmarks: list = field(default_factory=list)
    charges: list = field(default_factory=list)
    complete: bool = True


def _hmax(task: LocalTask, cost: list[float]) -> tuple[list[float], list[int], list[float]]:
    """h^max of every fact from ``init``; per unit its supporter (-1: unreachable) and the
    supporter's h^max."""
    inf = math.inf
    m, eff, cons = task.m, task.eff, task.consumers
    hm = [inf] * (m + 1)
    supp = [-1] * task.k
    supp_h = [inf] * task.k
    unsat = [len(p) for p in task.pre]
    done = bytearray(m + 1)
    hm[m] = 0.0
    heap = [(0.0, m)]
    pop, push = heapq.heappop, heapq.heappush
    while heap:
        d, f = pop(heap)
        if done[f]:
            continue
        done[f] = 1
        for a in cons[f]:
            unsat[a] -= 1
            if unsat[a] == 0:          # f is the last precondition reached: the most expensive
                supp[a] = f
                supp_h[a] = d
                val = d + cost[a]
                for e in eff[a]:
                    if val < hm[e]:
                        hm[e] = val
                        push(heap, (val, e))
    return hm, supp, supp_h


def _update(task: LocalTask, cost: list[float], hm: list[float], supp: list[int], supp_h: list[float],
            cut: list[int]) -> None:
    """Lower h^max after the costs of ``cut`` went down (Fast Downward's incremental exploration)."""
    pre, eff, cons = task.pre, task.eff, task.consumers
    heap: list[tuple[float, int]] = []
    push, pop = heapq.heappush, heapq.heappop
    for a in cut:
        val = supp_h[a] + cost[a]
        for e in eff[a]:
            if val < hm[e]:
                hm[e] = val
                push(heap, (val, e))
    while heap:
        d, f = pop(heap)
        if d > hm[f]:
            continue                    # stale entry
        for a in cons[f]:
            if supp[a] != f or supp_h[a] <= d:
                continue                # f is not a's dearest precondition, or did not get cheaper
            old = supp_h[a]
            best, arg = -1.0, f
            for p in pre[a]:
                if hm[p] > best:
                    best, arg = hm[p], p
            supp[a], supp_h[a] = arg, best
            if best < old:              # a got cheaper: so may its effects
                val = best + cost[a]
                for e in eff[a]:
                    if val < hm[e]:
                        hm[e] = val
                        push(heap, (val, e))


def lmcut(task: LocalTask, unit_cost: list[float], deadline=None, max_rounds: int | None = None,
          max_work: int = LMCUT_MAX_WORK) -> LmCut:
    """The LM-cut bound of the task under local unit costs, with its landmarks.

    Parameters
    ----------
    task : LocalTask
    unit_cost : list of float
        Nonnegative cost per local unit (:meth:`LocalTask.local_costs`).
    deadline : Deadline, optional
        Checked every round; when it runs out the rounds stop (``complete`` is False).
    max_rounds : int, optional
        At most this many cuts.
    max_work : int
        At most this many rounds x (units + facts + precondition and effect entries): the
        rounds are what is quadratic on long chains (:data:`LMCUT_MAX_WORK`).

    Returns
    -------
    LmCut

    Examples
    --------
    >>> from foon_opt.planning.problem import PlanningProblem
    >>> from foon_opt.planning.task import local_task
    >>> # goal 3 needs 1 and 2; 1 by unit 0 (cost 2) or unit 1 (cost 3), 2 by unit 2 (cost 1)
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [0], [1, 2]], [[1], [1], [2], [3]], [0], 3)
    >>> t = local_task(p)
    >>> r = lmcut(t, t.local_costs([2, 3, 1, 1]))
    >>> r.value, len(r.landmarks)
    (4.0, 3)
    """
    cost = [float(c) for c in unit_cost]
    scale = [ZERO * max(1.0, c) for c in cost]
    g, m = task.goal, task.m
    eff, ach = task.eff, task.achievers
    hm, supp, supp_h = _hmax(task, cost)
    if hm[g] == math.inf:
        return LmCut(math.inf)
    out = LmCut(0.0)
    rounds = 0
    size = task.k + m + sum(map(len, task.pre)) + sum(map(len, eff))
    while hm[g] > 0.0:
        if (deadline is not None and deadline.expired()) or (max_rounds is not None and rounds >= max_rounds) \
                or rounds * size > max_work:
            out.complete = False
            break
        rounds += 1
        zone = bytearray(m + 1)          # the goal zone: facts that reach g at zero cost left
        stack = [g]
        while stack:
            f = stack.pop()
            if zone[f]:
                continue
            zone[f] = 1
            for a in ach[f]:
                if cost[a] == 0.0 and supp[a] >= 0 and not zone[supp[a]]:
                    stack.append(supp[a])
        # facts reached from init over the justification graph (each unit hangs under its
        # supporter) without entering the zone; the units that would enter it form the cut
        kids: list[list[int]] = [[] for _ in range(m + 1)]
        for a, s in enumerate(supp):
            if s >= 0:
                kids[s].append(a)
        before = bytearray(m + 1)
        before[m] = 1
        queue = [m]
        cut: list[int] = []
        while queue:
            for a in kids[queue.pop()]:
                es = eff[a]
                for e in es:
                    if zone[e]:
                        cut.append(a)
                        break
                else:
                    for e in es:
                        if not before[e]:
                            before[e] = 1
                            queue.append(e)
        if not cut:                      # pragma: no cover - h^max(g) > 0 guarantees a cut
            raise RuntimeError("LM-cut found an empty cut; please report it")
        charge = min(cost[a] for a in cut)
        for a in cut:
            left = cost[a] - charge
            cost[a] = left if left > scale[a] else 0.0
        out.value += charge
        out.landmarks.append(sorted(cut))
        out.charges.append(charge)
        _update(task, cost, hm, supp, supp_h, cut)
    return out
