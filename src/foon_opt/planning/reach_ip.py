"""Optimal task trees from the reachability IP, its cycles cut by landmarks (``--ilp-backend reach``).

The delete-free IP of Imai and Fukunaga (JAIR 2015) without its ordering rows is the
reachability LP of :mod:`.relaxation` with ``x`` and ``r`` integral. Every plan satisfies it,
so its optimum is a lower bound; but its answer may hold a cycle (units that make each
other's inputs, with no way in from the kitchen). The loop, for one goal:

1. LM-cut (:mod:`.lmcut`) gives a bound and the first landmarks, which join the IP as rows
   ``sum x_u >= 1``; Knuth's cheapest tree is the first plan.
2. HiGHS solves the IP (through :func:`~.solvers.solve_mip`, under the query's deadline; with
   whole costs, a cap at the best plan's cost and a gap that still proves). Its bound is a
   proved lower bound.
3. If the chosen units reach the goal, they are a plan that costs the bound: optimal. If not,
   Knuth's tree with them free completes them to a plan, local search
   (:func:`~.improve.improve_plan`) improves the best plan, and when that meets the bound it is
   optimal; else the facts the chosen units reach give a landmark they miss
   (:func:`~.hitting_set.minimal_landmark`), which joins the IP, and step 2 runs again.

It is the hitting-set loop of :mod:`.ihs` with a far stronger master problem (the whole
reachability structure, not only the landmarks), and it pays for it in HiGHS's time. Measured
on the uniform synthetic FOON at 1e4 units, fewest units, by hand on a loaded 2-core machine:
item 1983 proved optimal at 96 units in 79-86 s (its first answer is a plan) against 443 s for the
first-achiever MIP; item 2148 at 90 in about 77 s (a 90-unit cycle first, completed to 92 and
improved to 90) against 112-262 s. Neither is under a minute; in results/hard.md, under 60 s, it
proves what the MIP proves, sooner (item 2065 in 10-12 s against 15-17 s), so ``auto`` gives it
the tasks between 3,000 and 30,000 units.

Statuses are proofs, as in :mod:`.driver`: ``OPTIMAL`` only when a proved bound meets a plan the
simulator accepts; at the deadline the best plan and bound (``TIME_LIMIT``); a MIP that fails
is ``SOLVER_ERROR``.

References
----------
T. Imai and A. Fukunaga, "On a practical, integer-linear programming model for delete-free tasks
and its use as a heuristic for cost-optimal planning", JAIR 54 (2015) 631-677.
P. Haslum, J. Slaney and S. Thiebaux, "Minimal landmarks for optimal delete-free planning",
ICAPS 2012.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .bounds import backward_relevant
from .dominators import substitute_forced
from .solution import Solution, lexicographic, second_stage_runs, settled_without_search, staged_solution, tie_kept
from .hitting_set import minimal_landmark
from .improve import improve_plan
from .knuth import cheapest_tree, check_costs
from .limits import Deadline, Limits
from .lmcut import LMCUT_MAX_WORK, lmcut
from .plans import is_valid_plan, plan_cost, trim_plan, within_caps
from .problem import PlanningProblem
from .proof import closes, is_integral, primary_cap, whole_cost_cap
from .relaxation import reachability_model
from .solvers import Outcome, solve_mip
from .status import Status
from .task import LocalTask, local_task, reach

__all__ = ["solve_reach_ip", "IMPROVE_SHARE"]

#: The share of the time left that local search may spend after each answer that is a cycle.
IMPROVE_SHARE = 0.3


@dataclass
class _Loop:
    """One cost vector's loop (under caps ``rows``: ``(global costs, cap)``, for a second stage)."""

    task: LocalTask
    costs: np.ndarray
    rows: list[tuple[np.ndarray, float]]
    deadline: Deadline
    best: list[int] | None = None
    upper: float = math.inf
    bound: float = -math.inf
    status: Status = Status.TIME_LIMIT
    proof: str = ""
    source: str = ""
    solver: str = "none"
    version: str = ""
    notes: list[str] = field(default_factory=list)
    mip_seconds: float = 0.0
    cuts: int = 0
    lmcut: float | None = None                               # LM-cut's bound, the fixed units' cost included

    def __post_init__(self) -> None:
        task = self.task
        self.local = np.asarray(task.local_costs(self.costs))
        self.integral = is_integral(self.local)
        self.fixed = np.asarray(task.fixed, dtype=np.int64)
        self.offset = float(self.costs[self.fixed].sum())     # what the units every plan uses cost

    def offer(self, plan: list[int] | None, source: str) -> None:
        """Keep ``plan`` (global ids) if it is valid, meets the caps and is cheaper."""
        if plan is None or not within_caps(plan, self.rows):
            return
        value = plan_cost(self.costs, plan)
        if value < self.upper and is_valid_plan(self.task.problem, plan):
            self.best, self.upper, self.source = plan, value, source

    def closed(self) -> bool:
        return self.best is not None and closes(self.upper, self.bound, self.integral)

    def complete(self, chosen: np.ndarray) -> None:
        """Knuth's cheapest tree with the chosen units (and the fixed ones) free, then local search."""
        task = self.task
        self.offer(task.completion(self.costs, chosen), "reach")
        allowed = np.concatenate([task.units, self.fixed])
        left = self.deadline.remaining()
        if self.best is not None and not self.closed() and not self.rows:
            share = None if left is None else Deadline(IMPROVE_SHARE * left, self.deadline.mip_gap)
            self.offer(improve_plan(task.problem, self.costs, self.best, allowed, share), "reach")

    def model(self, landmarks: list[list[int]]):
        """The IP's arrays: the reachability rows, the landmarks, the caps (and the best plan's cost)."""
        task, k = self.task, self.task.k
        A, b, c, lb, ub = reachability_model(task, self.local, landmarks)
        caps = [(w[task.units], r - float(w[self.fixed].sum())) for w, r in self.rows]
        mip_gap = None
        if self.integral and math.isfinite(self.upper):
            cap, mip_gap = whole_cost_cap(self.upper, self.offset, self.deadline.mip_gap)
            caps.append((self.local, cap))
        if caps:
            extra = sp.csr_matrix(np.vstack([np.concatenate([w, np.zeros(task.m)]) for w, _ in caps]))
            A, b = sp.vstack([A, extra]).tocsr(), np.concatenate([b, [r for _, r in caps]])
        return A, b, c, lb, ub, np.ones(k + task.m, dtype=bool), mip_gap

    def run(self, plans: list[list[int] | None]) -> "_Loop":
        task, dl = self.task, self.deadline
        for p in plans:
            self.offer(p, "cheapest_tree")
        # without a time limit a budget keeps a quadratic LM-cut case bounded (as in ihs)
        cut = lmcut(task, self.local.tolist(), dl, max_work=math.inf if dl.end is not None else 25 * LMCUT_MAX_WORK)
        self.bound = self.lmcut = self.offset + cut.value
        if self.closed():
            self.proof = "proved by LM-cut bound"
            return self.finish(Status.OPTIMAL)
        landmarks = [list(L) for L in cut.landmarks]
        while not dl.expired():
            A, b, c, lb, ub, integer, mip_gap = self.model(landmarks)
            t0 = time.perf_counter()
            ans = solve_mip(A, b, c, lb, ub, integer, dl, "highs", mip_gap=mip_gap)
            self.mip_seconds += time.perf_counter() - t0
            self.solver, self.version = ans.solver, ans.version
            if ans.message:
                self.notes.append(ans.message)
            if ans.outcome is Outcome.INFEASIBLE:
                # a known plan meets every row, so this is the solver's error, never a proof
                self.notes.append("the reachability IP was reported infeasible although a known plan meets its rows")
                return self.finish(Status.SOLVER_ERROR)
            if ans.outcome is Outcome.ERROR:
                return self.finish(Status.SOLVER_ERROR)
            if ans.bound is not None:
                self.bound = max(self.bound, self.offset + ans.bound)
            if ans.x is None:
                break
            chosen = np.asarray(ans.x[:task.k]) > 0.5
            if ans.outcome is Outcome.OPTIMAL and ans.bound is None:
                self.bound = max(self.bound, self.offset + float(self.local[chosen].sum()))
            ok, _, fired = reach(task, bytearray(chosen.astype(np.uint8).tobytes()))
            if ok:
                self.offer(trim_plan(task.problem, task.plan(fired)), "reach")
            else:
                self.complete(chosen)
            if self.closed():
                self.proof = "proved by the reachability IP"
                return self.finish(Status.OPTIMAL)
            if ans.outcome is not Outcome.OPTIMAL:
                break
            if ok:               # an optimal answer that is a plan, but the bound does not meet it
                self.notes.append("an optimal answer of the reachability IP is a plan but the bound does not meet it")
                return self.finish(Status.FEASIBLE)
            landmarks.append(minimal_landmark(task, bytearray(chosen.astype(np.uint8).tobytes()),
                                              self.local.tolist()))
            self.cuts += 1
        self.notes.append("time limit in the reachability IP loop")
        return self.finish(Status.TIME_LIMIT if self.best is not None else Status.TIME_LIMIT_NO_TREE)

    def finish(self, status: Status) -> "_Loop":
        self.status = status
        if status is Status.SOLVER_ERROR:
            self.best = None
        return self


def solve_reach_ip(problem: PlanningProblem, costs, secondary=None, limits: Limits | Deadline | None = None,
                   ties: bool = False) -> Solution:
    """Cheapest plan for ``costs`` (then ``secondary`` among those) by the reachability IP.

    Parameters
    ----------
    problem : PlanningProblem
    costs, secondary : array_like
        Nonnegative cost per unit; ``secondary`` breaks ties lexicographically (a second loop
        under a cap on the primary cost).
    limits : Limits or Deadline, optional
        The time limit of the whole query and the MIP gap.
    ties : bool
        ``secondary`` only breaks ties (see :func:`~.solution.lexicographic`).

    Returns
    -------
    Solution
        As :meth:`.driver.Query.solve` gives it; ``n_vars`` is the IP's number of columns,
        ``n_constraints`` the number of landmarks its cyclic answers added (LM-cut's not counted).

    Examples
    --------
    >>> # two routes to 3: unit 0 alone, or units 1 then 2
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> s = solve_reach_ip(p, [5, 1, 1])
    >>> s.status.value, s.units, s.objective, s.backend
    ('optimal', [1, 2], 2.0, 'reach')
    """
    deadline = limits if isinstance(limits, Deadline) else (limits or Limits()).start()
    t0 = time.perf_counter()
    c = check_costs(problem, costs)
    c2 = None if secondary is None else check_costs(problem, secondary)
    done, usable = settled_without_search(problem, c2 is not None, t0, "reach")
    if done is not None:
        return done
    units = np.flatnonzero(backward_relevant(problem, usable))
    task = substitute_forced(local_task(problem, units))
    first = cheapest_tree(problem, c, allowed=units)
    first_plan = first[1] if first is not None else None
    build = time.perf_counter() - t0
    if task.done:                 # the units every plan uses make the goal on their own
        plan = trim_plan(problem, task.plan([]))
        value = plan_cost(c, plan)
        return Solution(Status.OPTIMAL, plan, value, value, 0.0, None,
                        plan_cost(c2, plan) if c2 is not None else None,
                        "proved by landmarks (units every tree uses)", "landmarks",
                        plan_cost(c, first_plan) if first_plan is not None else None,
                        n_units_in_model=task.k + len(task.fixed), build_seconds=build, backend="reach")
    loops = [_Loop(task, c, [], deadline).run([first_plan])]
    one = loops[0]
    plan, status, proof = one.best, one.status, one.proof
    if c2 is not None and plan is not None and second_stage_runs(status, ties):
        value = plan_cost(c, plan)
        cap = primary_cap(value, c[units])
        second = cheapest_tree(problem, c2, allowed=units)
        two = _Loop(task, c2, [(c, cap)], deadline).run([plan, second[1] if second is not None else None])
        loops.append(two)
        if two.best is not None and (not ties or tie_kept(c, plan, two.best)):
            plan = two.best
        status, proof = lexicographic(status, proof, two.status, two.proof, ties=ties)
    return staged_solution(problem, loops, plan, status, proof, c, c2, first_plan,
                           n_vars=task.k + task.m, n_constraints=max(lp.cuts for lp in loops),
                           n_units_in_model=task.k + len(task.fixed), build_seconds=build, backend="reach",
                           lmcut_bound=one.lmcut)
