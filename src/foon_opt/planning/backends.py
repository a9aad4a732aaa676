"""The algorithms behind ``--method ilp``, and the rule that picks one (``auto``).

``milp``
    the staged first-achiever MIP of :mod:`.driver` (bounds, Clarabel LP, HiGHS);
``ihs``
    implicit hitting sets over LM-cut landmarks (:mod:`.ihs`);
``reach``
    the reachability IP, its cycles cut by landmarks (:mod:`.reach_ip`);
``auto``
    ``ihs``, except for pruned tasks of more than :data:`AUTO_IHS_MAX_UNITS` and at most
    :data:`AUTO_REACH_MAX_UNITS` units, which go to ``reach``: on the hard uniform synthetic
    FOONs at 1e4 units (9,424 relevant) its IP raises the bound faster than new landmarks do and
    proves what the first-achiever MIP proves, sooner (results/hard.md, two runs: item 2065 in
    10-12 s against 15-17 s, item 2313 in 0.1 s against 2.6-2.8 s; the two goals left at 60 s
    end at gaps that change from run to run for both; without a limit items 1983 and 2148 in
    110 s and 80-89 s against 443 s and 112-262 s), while the landmark loop wins on every
    smaller task measured (FOON-shaped data, uniform 1e3); from 1e5 units no root LP finishes in
    a minute, and the hitting sets' local search gives the better trees there.

Every answer is a :class:`~.solution.Solution` under the same status rules.
"""
from __future__ import annotations

from .bounds import backward_relevant, forward_reachable
from .driver import Query
from .forced import solve_forced
from .ihs import solve_ihs
from .reach_ip import solve_reach_ip
from .limits import Deadline, Limits
from .problem import PlanningProblem
from .solution import Solution

__all__ = ["ILP_BACKENDS", "AUTO_IHS_MAX_UNITS", "AUTO_REACH_MAX_UNITS", "choose_backend", "solve_with"]

ILP_BACKENDS = ("auto", "milp", "ihs", "reach")
#: Pruned tasks up to this many units go to the hitting-set loop under ``auto`` (measured:
#: uniform 1e3, 959 units, IHS 5-60x faster than the MIP; uniform 1e4, 9,424 units, the IPs
#: ahead on the three hard goals; beef stroganoff, 210 units: ihs 15 ms, reach 228 ms).
AUTO_IHS_MAX_UNITS = 3000
#: Above this many units no root LP finishes in a minute (uniform 1e5: 94,275 units), so ``auto``
#: goes back to the hitting sets, whose local search takes most of the time there (items 20853
#: and 21687: 86 and 70 units, against 102 and 83 from ``reach``).
AUTO_REACH_MAX_UNITS = 30000


def choose_backend(problem: PlanningProblem) -> str:
    """``"ihs"`` or ``"reach"``: what ``auto`` runs for this goal.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> choose_backend(p)
    'ihs'
    """
    reached, usable = forward_reachable(problem)
    if problem.initial[problem.goal] or not reached[problem.goal]:
        return "ihs"
    n = int(backward_relevant(problem, usable).sum())
    return "reach" if AUTO_IHS_MAX_UNITS < n <= AUTO_REACH_MAX_UNITS else "ihs"


def solve_with(backend: str, problem: PlanningProblem, costs, secondary=None,
               limits: Limits | Deadline | None = None, *, ties: bool = False) -> Solution:
    """Solve one query with the named algorithm (``auto``, ``milp``, ``ihs`` or ``reach``);
    with ``ties``, ``secondary`` only breaks ties among the primary's optima.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> [solve_with(b, p, [5, 1, 1]).units for b in ILP_BACKENDS]
    [[1, 2], [1, 2], [1, 2], [1, 2]]
    """
    if backend not in ILP_BACKENDS:
        raise ValueError(f"unknown ILP backend {backend!r}; choose from {', '.join(ILP_BACKENDS)}")
    deadline = limits if isinstance(limits, Deadline) else (limits or Limits()).start()
    if backend != "milp":                # the units every plan uses may make the goal alone
        sol = solve_forced(problem, costs, secondary)
        if sol is not None:
            if backend == "reach":      # the same shortcut opens the reach backend (no solver ran)
                sol.backend = "reach"
            return sol
    if backend == "auto":
        backend = choose_backend(problem)
    if backend == "ihs":
        return solve_ihs(problem, costs, secondary, deadline, ties=ties)
    if backend == "reach":
        return solve_reach_ip(problem, costs, secondary, deadline, ties=ties)
    return Query(problem, deadline).solve(costs, secondary, ties=ties)
