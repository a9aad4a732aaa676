"""One goal's pruned delete-free task in local ids and plain Python lists, for the landmark code.

:mod:`.lmcut` and :mod:`.hitting_set` walk the task one fact and one unit at a time; Python
lists are several times faster than numpy element access for that. A :class:`LocalTask` keeps
only what those walks need: the units that survive pruning (forward reachable, backward
relevant), the facts that matter (non-initial inputs of those units and the goal), and an
artificial fact ``init`` (the last id) that is the sole precondition of units whose inputs are
all in the kitchen, so that every unit has at least one precondition. A unit's output that is
also its own input is left out of its effects (a unit's own output never satisfies its own
input), as everywhere in :mod:`foon_opt.planning`.

References
----------
M. Helmert and C. Domshlak, "Landmarks, critical paths and abstractions: what's the difference
anyway?", ICAPS 2009 (the artificial initial fact of LM-cut).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .bounds import backward_relevant, forward_reachable
from .knuth import cheapest_tree
from .landmarks import zhu_givan
from .problem import PlanningProblem, gather_rows

__all__ = ["LocalTask", "local_task", "reach", "landmark_facts", "sole_achievers", "reduce", "shorten_goal"]


@dataclass(eq=False)
class LocalTask:
    """A pruned task on local ids ``0 .. k-1`` (units) and ``0 .. m`` (facts; ``m`` = init).

    Attributes
    ----------
    problem : PlanningProblem
        The task it was cut from.
    units : numpy.ndarray
        Global id of each local unit (sorted).
    facts : numpy.ndarray
        Global object id of each local fact ``0 .. m-1``.
    goal : int
        Local id of the goal fact.
    pre, eff : list of list of int
        Per local unit, its preconditions (``[init]`` when all inputs are initial) and its
        effects among the task's facts.
    consumers, achievers : list of list of int
        Per local fact (``init`` included), the units that need it and the units that add it.
    base, tail : list of int
        Global units every plan uses that have left the task: ``base`` runs before a plan of
        the task (it made facts of ``init``), ``tail`` after it (it makes the original goal
        from the task's goal), each in execution order.
    done : bool
        True when ``base`` and ``tail`` alone make the goal (the task is then empty).
    """

    problem: PlanningProblem
    units: np.ndarray
    facts: np.ndarray
    goal: int
    pre: list
    eff: list
    consumers: list
    achievers: list
    base: list = field(default_factory=list)
    done: bool = False
    tail: list = field(default_factory=list)

    @property
    def k(self) -> int:
        return int(self.units.size)

    @property
    def m(self) -> int:
        return int(self.facts.size)

    @property
    def init(self) -> int:
        """The artificial fact that holds at the start."""
        return int(self.facts.size)

    def __repr__(self) -> str:
        return f"<LocalTask: {self.k} units, {self.m} facts, goal {self.problem.goal}>"

    @property
    def fixed(self) -> list[int]:
        """The global units every plan uses that have left the task (``base`` and ``tail``)."""
        return self.base + self.tail

    def plan(self, local) -> list[int]:
        """A plan of the original goal from local units that make the task's goal, in order."""
        return self.base + self.global_units(local) + self.tail

    def local_costs(self, unit_cost) -> list[float]:
        """The costs of the task's units from a cost per global unit."""
        return np.asarray(unit_cost, dtype=float)[self.units].tolist()

    def completion(self, unit_cost, chosen) -> list[int] | None:
        """Knuth's cheapest tree (global ids) with the ``chosen`` local units (a mask) and the
        fixed ones free: a plan near a set of units that is not one (the loops' upper bound)."""
        free = np.asarray(unit_cost, dtype=float).copy()
        fixed = np.asarray(self.fixed, dtype=np.int64)
        free[self.units[np.asarray(chosen, dtype=bool)]] = 0.0
        free[fixed] = 0.0
        found = cheapest_tree(self.problem, free, allowed=np.concatenate([self.units, fixed]))
        return None if found is None else found[1]

    def global_units(self, local) -> list[int]:
        """Global ids of local units, in the order given."""
        g = self.units
        return [int(g[j]) for j in local]


def local_task(problem: PlanningProblem, units: np.ndarray | None = None) -> LocalTask:
    """The pruned task of ``problem.goal`` over ``units`` (default: reachable and relevant).

    The goal must be reachable and not initial.

    Examples
    --------
    >>> # 0 in the kitchen; unit 0: 0 -> 1, unit 1: 1 -> 2 (goal)
    >>> t = local_task(PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2))
    >>> t.facts.tolist(), t.pre, t.eff, t.init
    ([1, 2], [[2], [0]], [[0], [1]], 2)
    """
    if problem.initial[problem.goal]:
        raise ValueError("the goal is initially available: there is no task")
    if units is None:
        units = np.flatnonzero(backward_relevant(problem, forward_reachable(problem)[1]))
    units = np.asarray(units, dtype=np.int64)
    k = int(units.size)
    initial = problem.initial
    by_unit, eff_by_unit = problem.pre_by_unit, problem.add_eff_by_unit
    n_pre = np.diff(by_unit.indptr)[units]
    pre_owner = np.repeat(np.arange(k), n_pre)
    pre_obj = gather_rows(by_unit.indptr, by_unit.indices, units).astype(np.int64)
    wanted = ~initial[pre_obj]
    pre_owner, pre_obj = pre_owner[wanted], pre_obj[wanted]
    facts = np.union1d(pre_obj, [problem.goal])
    m = int(facts.size)
    pre_fact = np.searchsorted(facts, pre_obj)
    eff_owner = np.repeat(np.arange(k), np.diff(eff_by_unit.indptr)[units])
    eff_obj = gather_rows(eff_by_unit.indptr, eff_by_unit.indices, units).astype(np.int64)
    where = np.searchsorted(facts, eff_obj).clip(max=m - 1)
    hit = facts[where] == eff_obj
    eff_owner, eff_fact = eff_owner[hit], where[hit]
    # the pairs are sorted by unit (then fact): each list is a slice, cut in one pass
    pre = _cut(pre_fact, pre_owner, k)
    eff = _cut(eff_fact, eff_owner, k)
    starters = np.flatnonzero(np.bincount(pre_owner, minlength=k) == 0)
    for u in starters.tolist():
        pre[u] = [m]
    by_fact = np.argsort(pre_fact, kind="stable")      # consumers in unit order, as appended
    consumers = _cut(pre_owner[by_fact], pre_fact[by_fact], m + 1)
    consumers[m] = starters.tolist()
    by_fact = np.argsort(eff_fact, kind="stable")
    achievers = _cut(eff_owner[by_fact], eff_fact[by_fact], m + 1)
    goal = int(np.searchsorted(facts, problem.goal))
    return LocalTask(problem, units, facts, goal, pre, eff, consumers, achievers)


def _cut(values: np.ndarray, keys: np.ndarray, n: int) -> list[list[int]]:
    """``values`` grouped by ``keys`` (sorted) into ``n`` Python lists, in their order."""
    ptr = np.searchsorted(keys, np.arange(n + 1)).tolist()
    flat = values.tolist()
    return [flat[a:b] for a, b in zip(ptr[:-1], ptr[1:])]


def reach(task: LocalTask, chosen) -> tuple[bool, bytearray, list[int]]:
    """Fire the units of ``chosen`` (a bytearray mask over local units) from ``init``.

    Returns (goal reached, facts reached as a mask, the units fired in firing order).

    Examples
    --------
    >>> t = local_task(PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2))
    >>> reach(t, bytearray([1, 1]))[0], reach(t, bytearray([0, 1]))[0]
    (True, False)
    """
    m, pre, eff, cons = task.m, task.pre, task.eff, task.consumers
    have = bytearray(m + 1)
    have[m] = 1
    need = [len(p) for p in pre]
    stack = [m]
    fired: list[int] = []
    while stack:
        f = stack.pop()
        for a in cons[f]:
            need[a] -= 1
            if need[a] == 0 and chosen[a]:
                fired.append(a)
                for e in eff[a]:
                    if not have[e]:
                        have[e] = 1
                        stack.append(e)
    return bool(have[task.goal]), have, fired


def landmark_facts(task: LocalTask, deadline=None) -> list[int]:
    """Local facts every plan reaches (Zhu-Givan; the goal at least), sorted.

    Examples
    --------
    >>> t = local_task(PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2))
    >>> landmark_facts(t)
    [0, 1]
    """
    m = task.m
    in_unit = [u for u, ps in enumerate(task.pre) for f in ps if f < m]
    in_obj = [f for ps in task.pre for f in ps if f < m]
    pair_unit = [u for u, es in enumerate(task.eff) for _ in es]
    pair_obj = [f for es in task.eff for f in es]
    lm = zhu_givan(task.k, m, np.array(in_unit, dtype=np.int64), np.array(in_obj, dtype=np.int64),
                   np.array(pair_unit, dtype=np.int64), np.array(pair_obj, dtype=np.int64), deadline)
    bits = lm[task.goal] if lm is not None else None
    if bits is None:
        return [task.goal]
    return [f for f in range(m) if bits >> f & 1]


def sole_achievers(task: LocalTask) -> list[int]:
    """Local units every plan uses because they are the only way to a fact every plan needs.

    From the goal backwards: a needed fact with one achiever makes that unit forced, and the
    unit's preconditions needed. Linear in the task's size; on a chain it finds every unit,
    where Zhu-Givan's landmark sets (one per fact, each the chain before it) grow
    quadratically.

    Examples
    --------
    >>> # 0 -> 1 -> 2 (goal), and a second way to 1 from 0
    >>> t = local_task(PlanningProblem.from_lists(3, [[0], [1], [0]], [[1], [2], [1]], [0], 2))
    >>> sole_achievers(t)
    [1]
    """
    m, pre, ach = task.m, task.pre, task.achievers
    needed = bytearray(m + 1)
    needed[task.goal] = 1
    todo, forced = [task.goal], []
    while todo:
        f = todo.pop()
        if len(ach[f]) != 1:
            continue
        a = ach[f][0]
        forced.append(a)
        for q in pre[a]:
            if q < m and not needed[q]:
                needed[q] = 1
                todo.append(q)
    return sorted(set(forced))


def reduce(task: LocalTask, forced: list[int]) -> LocalTask:
    """The task left once the units every plan uses have run as far as they can on their own.

    ``forced`` (local units that every plan uses) fire from ``init`` as long as they can; the
    facts they make join ``init`` and the units that fired become :attr:`LocalTask.base`.
    Every plan of the original task contains them, so it is ``base`` plus a plan of the
    reduced task and costs ``cost(base)`` more (Imai and Fukunaga's landmark substitution).
    What the goal no longer needs is pruned (backward relevance from the goal).

    Examples
    --------
    >>> # unit 0 (0 -> 1) is the only way to 1; the goal 2 needs 1 (unit 1) or nothing (unit 2: 0 -> 2)
    >>> t = local_task(PlanningProblem.from_lists(3, [[0], [1], [0]], [[1], [2], [2]], [0], 2))
    >>> r = reduce(t, [0])
    >>> r.base, r.units.tolist(), r.pre, r.done
    ([0], [1, 2], [[1], [1]], False)
    """
    is_forced = bytearray(task.k)
    for u in forced:
        is_forced[u] = 1
    _, have, fired = reach(task, is_forced)
    if not fired:
        return task
    base = list(task.base) + task.global_units(fired)
    gone = bytearray(task.k)
    for a in fired:
        gone[a] = 1
    return _rebuild(task, have, task.goal, gone, base, task.tail, bool(have[task.goal]))


def shorten_goal(task: LocalTask) -> LocalTask:
    """The task left once the units every plan uses at the goal's end have left it.

    While the goal has one achiever ``a`` that needs at most one fact not at hand ``q``,
    every plan ends with ``a``, so the goal becomes ``q`` and ``a`` joins :attr:`LocalTask.tail`
    (landmark substitution from the goal's side; :func:`reduce` works from ``init``). No unit
    that needs ``q`` can help to make ``q`` in a delete-free task, so ``a`` leaves the task.
    On a chain whose middle has two ways, this takes the half after the fork out of LM-cut,
    which would otherwise need one round per unit there.

    Examples
    --------
    >>> # 0 -> 1 by unit 0 or unit 1; then 1 -> 2 -> 3 (goal) by units 2 and 3 alone
    >>> t = local_task(PlanningProblem.from_lists(4, [[0], [0], [1], [2]], [[1], [1], [2], [3]], [0], 3))
    >>> r = shorten_goal(t)
    >>> r.tail, r.units.tolist(), int(r.facts[r.goal]), r.done
    ([2, 3], [0, 1], 1, False)
    """
    m, pre, ach = task.m, task.pre, task.achievers
    goal, tail = task.goal, []
    gone = bytearray(task.k)
    while True:
        makers = [a for a in ach[goal] if not gone[a]]
        if len(makers) != 1:
            break
        a = makers[0]
        open_ = [q for q in pre[a] if q < m]
        if len(open_) > 1:
            break
        gone[a] = 1
        tail.append(a)
        if not open_:                 # ``a`` runs from ``init``: nothing is left to plan
            goal = m
            break
        goal = open_[0]
    if not tail:
        return task
    tail = task.global_units(reversed(tail)) + list(task.tail)
    have = bytearray(m + 1)
    have[m] = 1
    if goal == m:
        return _rebuild(task, have, task.goal, bytearray([1]) * task.k, list(task.base), tail, True)
    return _rebuild(task, have, goal, gone, list(task.base), tail, False)


def _rebuild(task: LocalTask, have: bytearray, goal: int, gone: bytearray, base: list, tail: list,
             done: bool) -> LocalTask:
    """``task`` without the units of ``gone`` and the facts of ``have``, pruned to what ``goal``
    needs (backward relevance), on new local ids."""
    m, pre, eff = task.m, task.pre, task.eff
    keep_unit = bytearray(task.k)
    needed = bytearray(m + 1)
    todo = [] if done else [goal]
    for f in todo:
        needed[f] = 1
    while todo:
        f = todo.pop()
        for a in task.achievers[f]:
            if gone[a] or keep_unit[a]:
                continue
            keep_unit[a] = 1
            for q in pre[a]:
                if q < m and not have[q] and not needed[q]:
                    needed[q] = 1
                    todo.append(q)
    units = [a for a in range(task.k) if keep_unit[a]]
    facts = [f for f in range(m) if needed[f] or f == goal]
    where = {f: i for i, f in enumerate(facts)}
    new_m = len(facts)
    new_pre = [[where[q] for q in pre[a] if q < m and not have[q]] or [new_m] for a in units]
    new_eff = [[where[e] for e in eff[a] if e in where and not have[e]] for a in units]
    consumers: list[list[int]] = [[] for _ in range(new_m + 1)]
    achievers: list[list[int]] = [[] for _ in range(new_m + 1)]
    for j, (ps, es) in enumerate(zip(new_pre, new_eff)):
        for q in ps:
            consumers[q].append(j)
        for e in es:
            achievers[e].append(j)
    return LocalTask(task.problem, task.units[np.array(units, dtype=np.int64)],
                     task.facts[np.array(facts, dtype=np.int64)], where[goal], new_pre, new_eff, consumers,
                     achievers, base, done, tail)
