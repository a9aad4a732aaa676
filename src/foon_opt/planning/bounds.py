"""Solver-free analysis of a delete-free task: reachability, relevance, blockers.

Everything here is pure numpy/scipy and linear (or ``O(E log E)``) in the size of
the FOON, so it can run on every query before any model is built.  The batched
"counter queue" pattern recurs: a frontier of objects decrements the count of
unsatisfied inputs of their consumers, units whose count reaches zero fire, their
new outputs form the next frontier.  Each edge is touched once, and each round
is a handful of numpy calls instead of one Python step per edge.

The upper bound (Knuth's cheapest tree) is :mod:`.knuth`.

References
----------
B. Bonet and H. Geffner, "Planning as heuristic search", Artificial Intelligence
129 (2001) 5-33 (relaxed reachability, h_add).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .graphs import strong_components
from .problem import PlanningProblem, gather_rows

__all__ = [
    "forward_reachable", "backward_relevant", "relevant_units", "blocking_objects",
    "explain_unreachable", "Unreachability",
]


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


def forward_reachable(problem: PlanningProblem) -> tuple[np.ndarray, np.ndarray]:
    """Relaxed fixpoint from the kitchen: which objects can be made, which units can run.

    Parameters
    ----------
    problem : PlanningProblem

    Returns
    -------
    reached_objects : numpy.ndarray
        ``bool[n_objects]``, read-only.
    usable_units : numpy.ndarray
        ``bool[n_units]``: all inputs reachable, read-only.

    Notes
    -----
    Counter-based queue, ``O(objects + units + edges)``; the result does not depend
    on the goal and is cached on the problem (shared by :meth:`~PlanningProblem.with_goal`).

    References
    ----------
    Bonet & Geffner (2001), relaxed reachability.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [1], [3]], [[1], [2], [0]], [0], 2)
    >>> r, u = forward_reachable(p)
    >>> r.tolist(), u.tolist()
    ([True, True, True, False], [True, True, False])
    """
    return problem.cached("forward", lambda: _forward(problem))


#: Below this many objects a level of the fixpoints is walked in Python: a numpy step costs
#: some 25 us whatever its size, which on a 100k-unit chain (100k levels of one object) was
#: most of the query.
SMALL_LEVEL = 16


def _fresh(indptr: np.ndarray, indices: np.ndarray, rows, skip) -> list[int]:
    """The distinct column indices of a few CSR rows, in order, leaving out those ``skip`` marks."""
    out: list[int] = []
    for r in rows:
        out.extend(indices[indptr[r]:indptr[r + 1]].tolist())
    return [i for i in dict.fromkeys(out) if not skip(i)]


def _unseen(indptr: np.ndarray, indices: np.ndarray, rows: np.ndarray, seen: np.ndarray) -> np.ndarray:
    """``_fresh`` for a large level, in numpy: the distinct indices of ``rows`` not ``seen``."""
    new = np.unique(gather_rows(indptr, indices, rows))
    return new[~seen[new]]


def _forward(problem: PlanningProblem) -> tuple[np.ndarray, np.ndarray]:
    pre = problem.pre
    out = problem.add_eff_by_unit
    need = problem.n_inputs.copy()
    reached = problem.initial.copy()
    usable = np.zeros(problem.n_units, dtype=bool)
    ready = np.flatnonzero(need == 0)  # units without inputs fire at once
    frontier = np.flatnonzero(reached)
    while True:
        if frontier.size < SMALL_LEVEL and ready.size < SMALL_LEVEL:
            fired = ready.tolist()
            for o in frontier.tolist():
                for u in pre.indices[pre.indptr[o]:pre.indptr[o + 1]].tolist():
                    need[u] -= 1
                    if need[u] == 0:
                        fired.append(u)
            if not fired:
                break
            usable[fired] = True
            frontier = np.array(_fresh(out.indptr, out.indices, fired, reached.__getitem__), dtype=np.int64)
        else:
            consumers = gather_rows(pre.indptr, pre.indices, frontier)
            if consumers.size:
                units, counts = np.unique(consumers, return_counts=True)
                need[units] -= counts
                ready = np.concatenate([ready, units[need[units] == 0]])
            if ready.size == 0:
                break
            usable[ready] = True
            frontier = _unseen(out.indptr, out.indices, ready, reached)
        reached[frontier] = True
        ready = ready[:0]
    return _readonly(reached), _readonly(usable)


def _backward(problem: PlanningProblem, allowed: np.ndarray | None, stop: np.ndarray,
              add: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray]:
    """Units (and objects) on producer paths to the goal, not expanding objects in ``stop``."""
    relevant = np.zeros(problem.n_units, dtype=bool)
    needed = np.zeros(problem.n_objects, dtype=bool)
    needed[problem.goal] = True
    frontier = np.array([problem.goal], dtype=np.int64)
    frontier = frontier[~stop[frontier]]
    pre_u = problem.pre_by_unit
    barred = relevant.__getitem__ if allowed is None else (lambda p: relevant[p] or not allowed[p])
    while frontier.size:
        if frontier.size < SMALL_LEVEL:
            prods = _fresh(add.indptr, add.indices, frontier.tolist(), barred)
            if not prods:
                break
            relevant[prods] = True
            ins = np.array(_fresh(pre_u.indptr, pre_u.indices, prods, needed.__getitem__), dtype=np.int64)
        else:
            prods = np.unique(gather_rows(add.indptr, add.indices, frontier))
            keep = ~relevant[prods]
            if allowed is not None:
                keep &= allowed[prods]
            prods = prods[keep]
            if prods.size == 0:
                break
            relevant[prods] = True
            ins = _unseen(pre_u.indptr, pre_u.indices, prods, needed)
        needed[ins] = True
        frontier = ins[~stop[ins]]
    return relevant, needed


def backward_relevant(problem: PlanningProblem, usable_units: np.ndarray) -> np.ndarray:
    """Usable units that (transitively) supply the goal.

    Parameters
    ----------
    problem : PlanningProblem
    usable_units : numpy.ndarray
        ``bool[n_units]``, normally the second result of :func:`forward_reachable`.

    Returns
    -------
    numpy.ndarray
        ``bool[n_units]``: usable units that are a first-achiever candidate of the goal
        or of an input of a relevant unit.  The search stops at objects in ``initial``
        (they need no producer); a unit is never counted as a supplier of an object
        that is also its own input.

    References
    ----------
    Imai & Fukunaga, JAIR 54 (2015), section 5.1 (backward relevance analysis).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [1], [0]], [[1], [2], [3]], [0], 2)
    >>> backward_relevant(p, forward_reachable(p)[1]).tolist()
    [True, True, False]
    """
    usable_units = np.asarray(usable_units, dtype=bool)
    # one slot: the backend choice and the backend it chose ask for the same goal in a row
    # (a slot per goal would keep n_units bytes for every goal of a batch)
    last = problem.cached("relevant_last", dict)
    if last.get("goal") == problem.goal and last.get("usable") is usable_units:
        return last["relevant"]
    relevant = _readonly(_backward(problem, usable_units, problem.initial, problem.add_eff)[0])
    last.update(goal=problem.goal, usable=usable_units, relevant=relevant)
    return relevant


def relevant_units(problem: PlanningProblem) -> np.ndarray:
    """Ids of the units that survive pruning (forward reachable and backward relevant).

    Returns an empty array when the goal is unreachable or initially available.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [1], [0]], [[1], [2], [3]], [0], 2)
    >>> relevant_units(p).tolist()
    [0, 1]
    """
    reached, usable = forward_reachable(problem)
    if problem.initial[problem.goal] or not reached[problem.goal]:
        return np.empty(0, dtype=np.int64)
    return np.flatnonzero(backward_relevant(problem, usable))


def blocking_objects(problem: PlanningProblem) -> list[int]:
    """Missing objects that stop the goal from being made.

    Parameters
    ----------
    problem : PlanningProblem

    Returns
    -------
    list of int
        Sorted ids of objects that are inputs of units on some producer path to the
        goal (searched backward over all units, not expanding objects that are
        reachable), are not reachable, and have no producer at all.  The goal
        itself is listed if it is unreachable and nothing makes it.  Empty when the
        goal is reachable; see :func:`explain_unreachable` when it is empty although
        the goal is unreachable.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0, 1], [3]], [[2], [2]], [0], 2)
    >>> blocking_objects(p)   # object 1 is missing; object 3 too; nothing makes them
    [1, 3]
    """
    reached, _ = forward_reachable(problem)
    if reached[problem.goal]:
        return []
    _, cone = _backward(problem, None, reached, problem.add)
    producers = np.diff(problem.add.indptr)
    return np.flatnonzero(cone & ~reached & (producers == 0)).tolist()


@dataclass(frozen=True)
class Unreachability:
    """Why a goal cannot be made (see :func:`explain_unreachable`).

    Attributes
    ----------
    reachable : bool
        The goal can be made (then every other field is empty).
    blockers : list of int
        :func:`blocking_objects`.
    cycle_objects : list of int
        Unreachable objects on producer paths to the goal that can only be made from
        each other (a strongly connected "needs" cycle, or a unit needing its own output).
    self_loop_units : list of int
        Units on those paths that need an object they output.
    message : str
        One sentence in object ids, for logs.
    """

    reachable: bool
    blockers: list[int] = field(default_factory=list)
    cycle_objects: list[int] = field(default_factory=list)
    self_loop_units: list[int] = field(default_factory=list)
    message: str = ""


def explain_unreachable(problem: PlanningProblem) -> Unreachability:
    """Say why the goal is unreachable: missing objects, or support that only cycles give.

    When :func:`blocking_objects` is empty but the goal is unreachable, every
    unreachable object on the producer paths has a producer, and each such producer
    needs another unreachable object; following those needs must close a cycle.
    This function reports the objects on such cycles (strongly connected components
    of the "object needs object" graph) and the units that need their own output.

    Examples
    --------
    >>> # k initial; A: p -> q, B: q -> p, C: q -> g
    >>> p = PlanningProblem.from_lists(4, [[1], [2], [2]], [[2], [1], [3]], [0], 3)
    >>> e = explain_unreachable(p)
    >>> e.blockers, e.cycle_objects
    ([], [1, 2])
    """
    reached, _ = forward_reachable(problem)
    g = problem.goal
    if reached[g]:
        return Unreachability(True, message=f"goal {g} is reachable")
    blockers = blocking_objects(problem)
    units_mask, cone = _backward(problem, None, reached, problem.add)
    units = np.flatnonzero(units_mask)
    # "o needs i" edges: u outputs unreachable o, u has unreachable input i.
    add_u = problem.add[:, units].tocsc()
    pre_u = problem.pre[:, units].tocsc()
    rows_o, cols_o = add_u.nonzero()
    rows_i, cols_i = pre_u.nonzero()
    keep_o, keep_i = ~reached[rows_o], ~reached[rows_i]
    rows_o, cols_o, rows_i, cols_i = rows_o[keep_o], cols_o[keep_o], rows_i[keep_i], cols_i[keep_i]
    n = problem.n_objects
    out_m = sp.csr_matrix((np.ones(rows_o.size), (rows_o, cols_o)), shape=(n, units.size))
    in_m = sp.csr_matrix((np.ones(rows_i.size), (cols_i, rows_i)), shape=(units.size, n))
    needs = (out_m @ in_m).tocoo()  # objects x objects
    labels = strong_components(n, needs.row, needs.col)
    sizes = np.bincount(labels, minlength=labels.max() + 1 if labels.size else 0)
    self_edge = np.zeros(n, dtype=bool)
    self_edge[needs.row[needs.row == needs.col]] = True
    on_cycle = (sizes[labels] > 1) | self_edge
    cycle_objects = np.flatnonzero(on_cycle & cone & ~reached).tolist()
    # Only a unit that needs an *unreachable* object it also outputs blocks anything; one that
    # passes a reachable object through unchanged (a pot staying on the stove) is harmless.
    unreached = sp.diags((~reached).astype(float))
    both = (unreached @ problem.add[:, units].multiply(problem.pre[:, units])).tocsc()
    both.eliminate_zeros()
    loops = units[np.flatnonzero(np.diff(both.indptr) > 0)].tolist()
    parts = []
    if blockers:
        parts.append(f"missing objects that nothing produces: {blockers}")
    if cycle_objects:
        parts.append(f"objects {cycle_objects} can only be made from each other")
    if loops:
        parts.append(f"units {loops} need an object they output")
    msg = f"goal {g} is unreachable: " + ("; ".join(parts) if parts else "no producer path")
    return Unreachability(False, blockers, cycle_objects, loops, msg)
