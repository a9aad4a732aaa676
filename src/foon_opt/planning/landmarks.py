"""Landmarks of a delete-free task: objects every plan must reach, and the bound they give.

References
----------
L. Zhu and R. Givan, "Landmark extraction via planning graph propagation", ICAPS Doctoral
Consortium (2003).

M. Helmert and C. Domshlak, "Landmarks, critical paths and abstractions: what's the difference
anyway?", ICAPS 2009 (landmark-based admissible bounds).
"""
from __future__ import annotations

import numpy as np

__all__ = ["zhu_givan", "landmark_bound", "LANDMARK_MAX_UNITS", "LANDMARK_MAX_WORK"]

#: Models with more units skip the Python-level landmark pass (bitset work grows ~k^2/64;
#: 0.3 s at 29k units).
LANDMARK_MAX_UNITS = 200000
#: Bitset words the landmark pass may touch before it gives up (about 0.3 s). On FOON-shaped
#: models (tens of units) it never gets near; on the uniform 1e4-unit synthetic FOON the full
#: pass took 2 s and found only the goal itself.
LANDMARK_MAX_WORK = 5 * 10**7


def zhu_givan(n_units: int, m: int, in_unit, in_obj, pair_unit, pair_obj, deadline=None) -> list | None:
    """Zhu-Givan landmarks of every model object, as Python-int bitsets (None: unreached).

    ``LM(o) = {o} | intersection over achievers u of (union of LM(i), i input of u)``,
    by a worklist from the units whose inputs are all initial.  Returns the list, or None
    when the work (bitset words touched) passes :data:`LANDMARK_MAX_WORK`: on large cyclic
    models the worklist revisits units many times (a uniform 1e5-unit FOON ran for more
    than 20 minutes), and landmarks only strengthen the model. Counting work, not seconds,
    keeps the model, and so the answer, deterministic; a ``deadline`` that runs out (checked
    every few thousand units) also ends the pass, so a query keeps its time limit.
    """
    words = m // 64 + 1
    work = steps = 0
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
        steps += 1
        if deadline is not None and steps % 4096 == 0 and deadline.expired():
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


def landmark_bound(model, unit_cost) -> float:
    """Lower bound from landmarks with pairwise disjoint achiever sets (no solver).

    Every plan reaches each landmark object, so it uses one of its achievers; for
    landmarks whose achiever sets are pairwise disjoint those units are distinct,
    and the sum of their cheapest achievers' costs is a lower bound.  Greedy pick:
    fewest achievers first (sole achievers = action landmarks), then dearest.

    Examples
    --------
    >>> from foon_opt.planning.model import build_model
    >>> from foon_opt.planning.problem import PlanningProblem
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
