"""The one simulator of execution on integer ids, and what is built on it.

A plan is a sequence of unit ids. :func:`run` fires units from the objects at hand: either
in the order given, stopping at the first unit that cannot run, or any unit that can run,
the lowest id first. Everything else here (validity, an execution order, the units that
can run, trimming, minimal sub-trees) and the object-level validator
(:func:`foon_opt.validate.validate`) are answers read off :func:`run`. A unit's own output
never satisfies its own input: a unit runs only on what was at hand before it.
"""
from __future__ import annotations

import heapq
from collections.abc import Iterable, Sequence

import numpy as np

from .problem import PlanningProblem
from .proof import PROOF_TOL

__all__ = ["run", "is_valid_plan", "execution_order", "runnable", "trim_plan", "minimal_subtree",
           "plan_cost"]


def run(initial: Sequence[bool], inputs: Sequence[Sequence[int]], outputs: Sequence[Sequence[int]],
        units: Iterable[int], *, in_order: bool = False, once: bool = True) -> tuple[list[int], set[int]]:
    """Fire ``units`` from the objects ``initial`` marks; the fired units and what they made.

    Parameters
    ----------
    initial : sequence of bool
        Per object id: at hand before anything runs.
    inputs, outputs : sequence of sequences of int
        Per unit id, the objects it needs and the objects it makes.
    units : iterable of int
        The plan (unit ids); repeats are run once.
    in_order : bool
        True: run them in the order given and stop at the first that cannot run. False: run
        any unit that can run, the lowest id first, until none can.
    once : bool
        With ``in_order``, False runs a repeated unit again where it recurs (as the validator
        runs the positions of a tree) and spares the de-duplication; ignored otherwise.

    Returns
    -------
    (list of int, set of int)
        The units fired, in firing order, and every object they output (objects at hand
        included: what is at hand after the run is ``initial`` or this set).

    Examples
    --------
    >>> ins, outs = [[1], [0]], [[2], [1]]          # unit 0 needs 1, unit 1 makes 1 from 0
    >>> run([True, False, False], ins, outs, [0, 1])
    ([1, 0], {1, 2})
    >>> run([True, False, False], ins, outs, [0, 1], in_order=True)
    ([], set())
    """
    made: set[int] = set()
    fired: list[int] = []
    # a range has no repeats: the de-duplicating dict is spared (the validator passes positions)
    plan = units if type(units) is range or (in_order and not once) else dict.fromkeys(units)
    if in_order:
        add = made.add
        for u in plan:
            # made first: inputs given without the objects at hand (the retrievers' trees) never
            # look at `initial`
            for o in inputs[u]:
                if o not in made and not initial[o]:
                    return fired, made
            fired.append(u)
            for o in outputs[u]:
                add(o)
        return fired, made
    # Each unit counts its distinct inputs not at hand; each such object lists the units that
    # wait for it: one unit as a plain int (the common case: no list to make), several in a list.
    # (A unit adds itself at most once per object: its own earlier entry for that object is the
    # last one, since no other unit registers meanwhile.) `need` holds the count minus one, so a
    # unit that waits for one object needs no entry. Positions 0..n-1 with about as many objects
    # (the validator's case) keep both in lists, whose indexing is cheaper than a dict's hashing;
    # ids into a large FOON keep dicts.
    n = len(plan)
    dense = type(plan) is range and plan.start == 0 and plan.step == 1 and len(initial) <= 4 * n + 64
    need: dict[int, int] | list[int] = [0] * n if dense else {}
    waiting: dict | list = [None] * len(initial) if dense else {}
    wait_get = waiting.__getitem__ if dense else waiting.get
    need_get = need.__getitem__ if dense else need.get
    heap: list[int] = []
    for u in plan:
        k = 0
        for o in inputs[u]:
            if initial[o]:
                continue
            w = wait_get(o)
            if w is None:
                waiting[o] = u
            elif w.__class__ is int:
                if w == u:
                    continue
                waiting[o] = [w, u]
            elif w[-1] == u:
                continue
            else:
                w.append(u)
            k += 1
        if k > 1:
            need[u] = k - 1
        elif not k:
            heap.append(u)
    heapq.heapify(heap)
    pop, push, add = heapq.heappop, heapq.heappush, made.add
    while heap:
        u = pop(heap)
        fired.append(u)
        for o in outputs[u]:
            if o in made:
                continue
            add(o)
            w = wait_get(o)               # nobody waits for an object at hand
            if w is None:
                continue
            if w.__class__ is int:
                k = need_get(w)
                if k:
                    need[w] = k - 1
                else:
                    push(heap, w)
                continue
            for v in w:
                k = need_get(v)
                if k:
                    need[v] = k - 1
                else:
                    push(heap, v)
    return fired, made


def _lists(problem: PlanningProblem):
    return problem.initial, problem.unit_input_lists, problem.unit_output_lists


def is_valid_plan(problem: PlanningProblem, units) -> bool:
    """Does executing ``units`` in this order from the kitchen make the goal?

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> is_valid_plan(p, [0, 1]), is_valid_plan(p, [1, 0])
    (True, False)
    """
    units, n = [int(u) for u in units], problem.n_units
    if any(not 0 <= u < n for u in units):
        return False
    fired, made = run(*_lists(problem), units, in_order=True)
    return len(fired) == len(set(units)) and bool(problem.initial[problem.goal] or problem.goal in made)


def execution_order(problem: PlanningProblem, units) -> list[int] | None:
    """An execution order of a set of units (lowest id first among those that can run), or
    ``None`` when some cannot run. Whether the goal is made is not checked.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> execution_order(p, [1, 0])
    [0, 1]
    """
    units = sorted({int(u) for u in units})
    # When the ids run in increasing order (a chain read in file order), that is the order: each
    # unit is then the lowest that can run. One plain pass; the general run keeps a heap.
    fired, _ = run(*_lists(problem), units, in_order=True, once=False)
    if len(fired) < len(units):
        fired, _ = run(*_lists(problem), units)
    return fired if len(fired) == len(units) else None


def runnable(problem: PlanningProblem, units) -> list[int]:
    """The units of ``units`` that can run from the kitchen, in firing order (lowest id first)."""
    return run(*_lists(problem), {int(u) for u in units})[0]


def trim_plan(problem: PlanningProblem, order: list[int]) -> list[int]:
    """Drop units of a valid plan that the goal does not need (keeps the order).

    Simulates ``order``, records each object's first achiever, and keeps the first
    achievers reachable backward from the goal. Never increases a nonnegative cost.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [1]], [[1], [3], [2]], [0], 2)
    >>> trim_plan(p, [0, 1, 2])
    [0, 2]
    """
    initial, ins, outs = _lists(problem)
    first: dict[int, int] = {}
    for u in order:
        for o in outs[u]:
            if not initial[o] and o not in first:
                first[o] = u
    keep, stack, seen = set(), [problem.goal], {problem.goal}
    while stack:
        o = stack.pop()
        if initial[o]:
            continue
        u = first[o]
        if u in keep:
            continue
        keep.add(u)
        for i in ins[u]:
            if i not in seen:
                seen.add(i)
                stack.append(i)
    return [u for u in order if u in keep]


def minimal_subtree(problem: PlanningProblem, plan: list[int], cost=None) -> list[int]:
    """An inclusion-minimal valid sub-plan of a valid plan, in an execution order.

    A unit ``u`` is dropped when the units of ``plan`` other than ``u`` that can still run
    make the goal; the units that then cannot run, or that the goal no longer needs, go too
    (:func:`trim_plan`). Repeated until no unit can be dropped. The result has no valid
    proper subset: if ``T'`` inside ``T`` were a valid plan, any ``u`` of ``T`` outside ``T'``
    would have been dropped, because the units of ``T'`` still run without it. With
    nonnegative costs it is never dearer than ``plan``.

    Parameters
    ----------
    problem : PlanningProblem
    plan : list of int
        A valid plan (unit ids).
    cost : array_like, optional
        Cost per unit: dearer units are tried first (then later ones).

    Raises
    ------
    ValueError
        ``plan`` is not a valid plan.

    Examples
    --------
    >>> # unit 0 makes 1 and 2; unit 1 makes 1 again; goal 3 needs 1 and 2 (unit 2)
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [1, 2]], [[1, 2], [1], [3]], [0], 3)
    >>> minimal_subtree(p, [1, 0, 2])
    [0, 2]
    """
    keep = execution_order(problem, plan)
    if keep is None or not is_valid_plan(problem, keep):
        raise ValueError("minimal_subtree needs a valid plan (every unit runs, the goal is made)")
    c = None if cost is None else np.asarray(cost, dtype=float)
    changed = True
    while changed:
        changed = False
        pos = {u: i for i, u in enumerate(keep)}
        for u in sorted(keep, key=lambda u: (-(c[u] if c is not None else 0.0), -pos[u])):
            rest = runnable(problem, [v for v in keep if v != u])
            if is_valid_plan(problem, rest):
                keep = trim_plan(problem, rest)
                changed = True
                break
    return keep


def plan_cost(unit_cost, units) -> float:
    """Sum of the costs of the distinct units of a plan.

    Examples
    --------
    >>> plan_cost([1.0, 2.0, 4.0], [2, 0, 2])
    5.0
    """
    ids = sorted({int(u) for u in units})
    return float(np.asarray(unit_cost, dtype=float)[ids].sum()) if ids else 0.0


def within_caps(plan: Sequence[int], caps) -> bool:
    """Does ``plan`` meet every cap ``(costs, rhs)``: ``cost of plan <= rhs`` (proof tolerance)?
    The caps of a lexicographic second stage.

    >>> within_caps([0, 1], [(np.array([1.0, 2.0]), 3.0)]), within_caps([1], [(np.array([1.0, 2.0]), 1.5)])
    (True, False)
    """
    return all(plan_cost(w, plan) <= r + PROOF_TOL * max(1.0, abs(r)) for w, r in caps)
