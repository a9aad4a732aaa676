"""Units and facts on every way to the goal: dominators in the task's OR-graph, in linear time.

Read every unit as needing *one* of its preconditions instead of all of them (an OR-graph of
facts and units, from ``init``). Every plan still holds a path from ``init`` to the goal in
that graph: from the goal, step to the unit of the plan that made it first, then to any of
that unit's preconditions, and so on down to ``init``. So a node that lies on every such path
(a dominator of the goal) is in every plan: a unit every plan uses, or a fact every plan
reaches. These are fewer than the Zhu-Givan landmarks (a unit's other preconditions are not
followed), but they cost a few linear passes instead of a set per fact, which grows
quadratically on long chains; :func:`~.task.sole_achievers` adds what the AND side gives.

The immediate dominators come from the iterative algorithm of Cooper, Harvey and Kennedy on
a reverse postorder; it converges in a few passes on FOON-shaped graphs, and a bound on the
passes keeps the worst case linear (nothing is claimed when it is reached).

References
----------
K. D. Cooper, T. J. Harvey and K. Kennedy, "A simple, fast dominance algorithm",
Software Practice and Experience 4 (2001). T. Imai and A. Fukunaga, JAIR 54 (2015) 631-677
(landmark substitution).
"""
from __future__ import annotations

from .task import LocalTask, reduce, shorten_goal, sole_achievers

__all__ = ["goal_dominators", "substitute_forced", "MAX_PASSES"]

#: Passes of the dominance iteration before it gives up (and claims nothing).
MAX_PASSES = 12


def goal_dominators(task: LocalTask, max_passes: int = MAX_PASSES) -> tuple[list[int], list[int]]:
    """Local units and local facts (not ``init``) on every path from ``init`` to the goal.

    Both lists are sorted; both are empty when the iteration did not settle in
    ``max_passes`` passes.

    Examples
    --------
    >>> from foon_opt.planning.problem import PlanningProblem
    >>> from foon_opt.planning.task import local_task
    >>> # 0 -> 1 (unit 0); 1 -> 3 by unit 1, or 1 -> 2 -> 3 by units 2 and 3; 3 -> 4 (unit 4)
    >>> p = PlanningProblem.from_lists(5, [[0], [1], [1], [2], [3]], [[1], [3], [2], [3], [4]], [0], 4)
    >>> t = local_task(p)
    >>> units, facts = goal_dominators(t)
    >>> t.global_units(units), t.facts[facts].tolist()
    ([0, 4], [1, 3, 4])
    """
    m, k = task.m, task.k
    root, n = m, m + 1 + k                 # facts 0 .. m (m is init), then unit a as m + 1 + a
    succ = [[m + 1 + a for a in task.consumers[f]] for f in range(m + 1)] + [list(e) for e in task.eff]
    post = _postorder(succ, root, n)
    number = [-1] * n
    for i, v in enumerate(post):
        number[v] = i
    pre, ach = task.pre, task.achievers
    idom = [-1] * n
    idom[root] = root
    order = post[-2::-1]                   # reverse postorder without the root
    for _ in range(max_passes):
        changed = False
        for v in order:
            preds = [m + 1 + a for a in ach[v]] if v < m else pre[v - m - 1]
            new = -1
            for p in preds:
                if idom[p] == -1:
                    continue
                if new == -1:
                    new = p
                    continue
                a, b = p, new
                while a != b:
                    while number[a] < number[b]:
                        a = idom[a]
                    while number[b] < number[a]:
                        b = idom[b]
                new = a
            if idom[v] != new:
                idom[v] = new
                changed = True
        if not changed:
            break
    else:
        return [], []
    units, facts = [], [task.goal]
    v = idom[task.goal]
    if v == -1:                            # the goal is not reachable: nothing to say
        return [], []
    while v != root:
        if v > m:
            units.append(v - m - 1)
        else:
            facts.append(v)
        v = idom[v]
    return sorted(units), sorted(facts)


def substitute_forced(task: LocalTask) -> LocalTask:
    """The task left by the linear landmark substitutions, before any quadratic one.

    The sole achievers (the AND side) and the goal's dominators (the OR side) run from
    ``init`` as far as they can (:func:`~.task.reduce`), then the goal's end leaves
    (:func:`~.task.shorten_goal`). On chain-like tasks this takes every unit but the forks,
    so LM-cut, Zhu-Givan's sets and the MIP see only those.

    Examples
    --------
    >>> from foon_opt.planning.problem import PlanningProblem
    >>> from foon_opt.planning.task import local_task
    >>> p = PlanningProblem.from_lists(5, [[0], [1], [1], [2], [3]], [[1], [3], [2], [3], [4]], [0], 4)
    >>> r = substitute_forced(local_task(p))
    >>> r.base, r.tail, r.global_units(range(r.k))
    ([0], [4], [1, 2, 3])
    """
    forced = set(sole_achievers(task)).union(goal_dominators(task)[0])
    return shorten_goal(reduce(task, sorted(forced)))


def _postorder(succ: list[list[int]], root: int, n: int) -> list[int]:
    """The nodes reachable from ``root`` in depth-first postorder (iterative, no recursion)."""
    seen = bytearray(n)
    seen[root] = 1
    pos = [0] * n
    stack, post = [root], []
    while stack:
        v = stack[-1]
        s = succ[v]
        i = pos[v]
        if i < len(s):
            pos[v] = i + 1
            w = s[i]
            if not seen[w]:
                seen[w] = 1
                stack.append(w)
        else:
            stack.pop()
            post.append(v)
    return post
