"""Optimal task trees by implicit hitting sets over LM-cut landmarks, under one deadline.

The loop of Haslum, Slaney and Thiebaux (ICAPS 2012), for one goal:

1. LM-cut (:mod:`.lmcut`) gives the first landmarks and an admissible bound at once; Knuth's
   cheapest tree is the first plan. When they meet, the plan is proved optimal. On large
   tasks the reachability LP (:mod:`.relaxation`) may raise the bound and local search
   (:mod:`.improve`) lower the plan first (:func:`_large_task_start`).
2. A greedy hitting set ``H`` of the landmarks grows one landmark at a time: while its units do
   not reach the goal, the facts they reach give a new, minimal landmark that ``H`` misses
   (:func:`~.hitting_set.minimal_landmark`), and ``H`` takes its cheapest unit.
3. When ``H`` becomes a plan, an exact hitting set (a MIP, HiGHS through
   :func:`~.solvers.solve_mip`) raises the lower bound to its cost: every plan hits every
   landmark. If that set is a plan too, it is optimal; if not, it is completed to a plan
   (Knuth with its units free) for the upper bound, gives a new landmark, and step 2 goes on
   from it.

Statuses are proofs, as in :mod:`.driver`: ``OPTIMAL`` only when a proved bound (LM-cut, the
reachability LP's duals, or a hitting-set MIP's dual bound) meets a plan the simulator accepts; at the deadline the best plan
and the best bound (``TIME_LIMIT``); a MIP that fails is ``SOLVER_ERROR``.

References
----------
P. Haslum, J. Slaney and S. Thiebaux, "Minimal landmarks for optimal delete-free planning",
ICAPS 2012. M. Helmert and C. Domshlak, ICAPS 2009 (LM-cut).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .bounds import backward_relevant
from .knuth import cheapest_tree, check_costs
from .dominators import substitute_forced
from .solution import Solution, lexicographic, second_stage_runs, settled_without_search, staged_solution, tie_kept
from .improve import improve_plan
from .hitting_set import (Landmarks, exact_hitting_set, extend_hitting_set, greedy_hitting_set, minimal_landmark,
                          reach)
from .landmarks import LANDMARK_MAX_UNITS
from .limits import Deadline, Limits
from .lmcut import LMCUT_MAX_WORK, lmcut
from .plans import is_valid_plan, plan_cost, trim_plan, within_caps
from .problem import PlanningProblem
from .relaxation import LP_MAX_UNITS, lp_guided_costs, reachability_lp
from .proof import closes, is_integral, primary_cap, whole_cost_cap
from .solvers import Outcome
from .status import Status
from .task import LocalTask, landmark_facts, local_task, reduce

__all__ = ["solve_ihs", "IHS_MIP_BACKEND"]

#: The MIP backend of the exact hitting sets: HiGHS through highspy. Importing highspy takes
#: about 12 ms, ``scipy.optimize`` about 200 ms, which a one-goal command pays whole (measured
#: on the 25 course goals in one process, scipy's build is 0.5 ms a goal faster: less than
#: the import). ``solve_mip`` falls back to scipy, then cvxpy, if it fails.
IHS_MIP_BACKEND = "highs"
#: Tasks above this many units get an exact hitting set at the start and whenever the number of
#: landmarks has doubled, not only when the greedy set becomes a plan.
EARLY_EXACT_UNITS = 3000
#: The share of the time left that local search may spend on the first plan of a large task
#: (up to :data:`~.relaxation.LP_MAX_UNITS` units; the hitting-set loop gets the rest).
IMPROVE_SHARE = 0.3
#: The same above the LP's size, where the loop raised no bound above LM-cut's in a minute
#: (uniform 1e5, all four hard goals) while local search took item 23355 from 55 units to 34.
IMPROVE_SHARE_HUGE = 0.9


@dataclass
class _Run:
    """What one optimisation established (the IHS counterpart of the driver's stage)."""

    status: Status = Status.TIME_LIMIT
    plan: list[int] | None = None
    bound: float | None = None
    proof: str = ""
    source: str = ""
    solver: str = "none"
    version: str = ""
    notes: list[str] = field(default_factory=list)
    mip_calls: int = 0
    mip_seconds: float = 0.0
    columns: int = 0


class _Search:
    """One cost vector's loop over a shared landmark collection."""

    def __init__(self, task: LocalTask, costs: np.ndarray, deadline: Deadline, landmarks: Landmarks,
                 rows: list[tuple[np.ndarray, float]], backend: str):
        self.task, self.costs, self.deadline = task, costs, deadline
        self.local = task.local_costs(costs)
        self.integral = is_integral(self.local)
        self.landmarks, self.backend = landmarks, backend
        self.rows = rows                                   # caps over global unit costs
        fixed = np.asarray(task.fixed, dtype=np.int64)
        self.offset = float(costs[fixed].sum())           # what the units every plan uses cost
        self.local_rows = [(w[task.units], r - float(w[fixed].sum())) for w, r in rows]
        self.best: list[int] | None = None
        self.upper = math.inf
        self.out = _Run()
        self.start_bound, self.lower_proof = -math.inf, ""

    def loop_proof(self) -> str:
        """What proved a plan optimal inside the loop: the LP, while no MIP raised its bound."""
        if self.lower_proof == "proved by LP bound" and self.out.bound <= self.start_bound:
            return self.lower_proof
        return "proved by hitting set"

    # -- plans -------------------------------------------------------------------------------------
    def offer(self, plan: list[int] | None, source: str) -> None:
        """Keep ``plan`` (global ids, an execution order) if it is valid, meets the caps and is cheaper."""
        if plan is None or not within_caps(plan, self.rows):
            return
        value = plan_cost(self.costs, plan)
        if value < self.upper and is_valid_plan(self.task.problem, plan):
            self.best, self.upper, self.out.source = plan, value, source

    def plan_of(self, fired: list[int]) -> list[int]:
        return trim_plan(self.task.problem, self.task.plan(fired))

    def complete(self, chosen: bytearray) -> None:
        """Knuth's cheapest tree with the units of ``chosen`` free: a plan near a non-plan."""
        self.offer(self.task.completion(self.costs, np.frombuffer(bytes(chosen), dtype=np.uint8)), "ihs")

    def closed(self) -> bool:
        return self.best is not None and closes(self.upper, self.out.bound, self.integral)

    # -- the loop ----------------------------------------------------------------------------------
    def exact(self) -> bytearray | None:
        """An exact hitting set; raises the bound. None when the MIP gave no set."""
        t0 = time.perf_counter()
        gap_, rows = self.deadline.mip_gap, self.local_rows
        if self.integral and math.isfinite(self.upper):
            # whole costs: the best plan's units hit every landmark (see whole_cost_cap)
            cap, gap_ = whole_cost_cap(self.upper, self.offset, gap_)
            rows = rows + [(self.local, cap)]
        ans, chosen = exact_hitting_set(self.landmarks, self.local, self.deadline, self.backend, rows,
                                        mip_gap=gap_)
        out = self.out
        out.mip_calls += 1
        out.mip_seconds += time.perf_counter() - t0
        # scipy.optimize.milp is scipy's own build of HiGHS: HiGHS decided, through scipy
        out.solver, out.version = ("HiGHS", f"scipy {ans.version} (scipy.optimize.milp)") \
            if ans.solver == "scipy.optimize.milp" else (ans.solver, ans.version)
        out.columns = max(out.columns, int(sum(1 for o in self.landmarks.occurrences if o)))
        if ans.message:
            out.notes.append(ans.message)
        if ans.outcome is Outcome.ERROR or ans.outcome is Outcome.INFEASIBLE:
            # infeasible cannot happen (every landmark is non-empty, a known plan meets the rows)
            out.status = Status.SOLVER_ERROR
            return None
        if ans.bound is not None:
            out.bound = max(out.bound, self.offset + ans.bound)
        if ans.outcome is Outcome.OPTIMAL and chosen is not None and ans.bound is None:
            out.bound = max(out.bound, self.offset + sum(c for c, x in zip(self.local, chosen) if x))
        return chosen if ans.outcome is Outcome.OPTIMAL else None

    def run(self, seeds: list[list[int]], lower: float, plans: list[list[int] | None],
            lower_proof: str = "proved by LM-cut bound") -> _Run:
        """The loop from the landmarks ``seeds`` and a lower bound ``lower`` of the task left
        (without :attr:`offset`; ``lower_proof`` names it), and known plans (global; the first
        valid cheapest one names the source)."""
        out, task, dl = self.out, self.task, self.deadline
        out.bound = self.start_bound = self.offset + lower
        self.lower_proof = lower_proof
        for s in seeds:
            self.landmarks.add(s)
        for p in plans:
            self.offer(p, "cheapest_tree")
        if self.closed():
            out.proof = lower_proof
            return self.finish(Status.OPTIMAL)
        approximate = not self.rows               # a cap cannot be kept by the greedy sets
        H = greedy_hitting_set(self.landmarks, self.local) if approximate else None
        # On large tasks the greedy set may grow for a long time before it is a plan, and the
        # bound should not wait for it: an exact set at the start and whenever the landmarks have
        # doubled (cheap there: 0.1-0.2 s a MIP on uniform 1e5, against 0.5 s a landmark).
        due = len(self.landmarks) if task.k > EARLY_EXACT_UNITS else math.inf
        while not dl.expired():
            exact = H is None
            if not exact:
                ok, _, fired = reach(task, H)
                if ok:
                    self.offer(self.plan_of(fired), "ihs")
                    if self.closed():
                        out.proof = self.loop_proof()
                        return self.finish(Status.OPTIMAL)
                exact = ok or len(self.landmarks) >= due
            if exact:
                if due < math.inf:
                    due = 2 * len(self.landmarks)
                H = self.exact()
                if out.status is Status.SOLVER_ERROR:
                    return self.finish(Status.SOLVER_ERROR)
                if self.closed():
                    out.proof = self.loop_proof()
                    return self.finish(Status.OPTIMAL)
                if H is None:                     # the MIP stopped at the deadline
                    break
                ok, _, fired = reach(task, H)
                if ok:
                    self.offer(self.plan_of(fired), "ihs")
                else:
                    self.complete(H)
                if self.closed():
                    out.proof = self.loop_proof()
                    return self.finish(Status.OPTIMAL)
                if ok:                            # a plan that the bound does not meet: cannot be
                    out.notes.append("an optimal hitting set is a plan but the bound does not meet it")
                    return self.finish(Status.FEASIBLE)
            before = len(self.landmarks)
            self.landmarks.add(minimal_landmark(task, H, self.local))
            if approximate:
                extend_hitting_set(self.landmarks, self.local, H, range(before, len(self.landmarks)))
            else:
                H = None
        out.notes.append("time limit in the hitting-set loop")
        return self.finish(Status.TIME_LIMIT if self.best is not None else Status.TIME_LIMIT_NO_TREE)

    def finish(self, status: Status) -> _Run:
        self.out.status = status
        self.out.plan = self.best if status is not Status.SOLVER_ERROR else None
        return self.out


def _lmcut(task: LocalTask, costs: np.ndarray, deadline: Deadline) -> tuple[list[list[int]], float, float]:
    t0 = time.perf_counter()
    # LM-cut is this backend's engine: under a time limit the deadline ends it, without one a
    # budget 25x the default keeps a quadratic case (a long ladder of two-way steps) bounded
    budget = math.inf if deadline.end is not None else 25 * LMCUT_MAX_WORK
    cut = lmcut(task, task.local_costs(costs), deadline, max_work=budget)
    return cut.landmarks, cut.value, time.perf_counter() - t0


def _large_task_start(problem: PlanningProblem, task: LocalTask, c: np.ndarray, units: np.ndarray,
                      first: list[int] | None, lower: float, deadline: Deadline, landmarks: list[list[int]]
                      ) -> tuple[list[list[int] | None], float, str]:
    """Plans and a bound for the loop to start from; more than Knuth and LM-cut on large tasks.

    Above :data:`EARLY_EXACT_UNITS` units: the reachability LP (:mod:`.relaxation`, up to
    :data:`~.relaxation.LP_MAX_UNITS` units) when it beats LM-cut, Knuth's tree on costs the LP
    makes cheap, and local search (:func:`~.improve.improve_plan`) on the best of them for at
    most :data:`IMPROVE_SHARE` of the time left (:data:`IMPROVE_SHARE_HUGE` above the LP's size):
    on uniform 1e4 (item 1983) LM-cut gives 42, the LP with LM-cut's cuts 75.0, the hitting
    sets alone 65 after 60 s; Knuth's 117 units go down to 100.
    """
    plans, proof = [first], "proved by LM-cut bound"
    if task.k <= EARLY_EXACT_UNITS or first is None or deadline.expired():
        return plans, lower, proof
    local = task.local_costs(c)
    if task.k <= LP_MAX_UNITS:
        value, x = reachability_lp(task, local, deadline, landmarks)
        if value is not None:
            if value > lower:
                lower, proof = value, "proved by LP bound"
            guided = c.copy()
            guided[task.units] = lp_guided_costs(c[task.units], x)
            plans.append((cheapest_tree(problem, guided, allowed=units) or (None, None))[1])
    start = min((p for p in plans if p is not None), key=lambda p: (plan_cost(c, p), len(p)))
    if closes(plan_cost(c, start), plan_cost(c, task.fixed) + lower, is_integral(np.asarray(local))):
        return plans, lower, proof
    left = deadline.remaining()
    part = IMPROVE_SHARE if task.k <= LP_MAX_UNITS else IMPROVE_SHARE_HUGE
    share = None if left is None else Deadline(part * left, deadline.mip_gap)
    plans.append(improve_plan(problem, c, start, units, share))
    return plans, lower, proof


def _prepare(problem: PlanningProblem, units: np.ndarray, deadline: Deadline) -> tuple[LocalTask, list[list[int]]]:
    """The task after landmark substitution, and the achiever sets of its landmark facts.

    The landmark facts are computed after the goal has moved (:func:`~.task.shorten_goal`):
    a landmark of the original goal need not be one of the new goal's.
    """
    task = local_task(problem, units)
    # the linear substitutions first: on chain-like tasks they take every unit but the forks,
    # and the quadratic landmark sets are computed on what is left, if anything
    task = substitute_forced(task)
    if task.done:
        return task, []
    facts = landmark_facts(task, deadline) if task.k <= LANDMARK_MAX_UNITS else [task.goal]
    forced = sorted({task.achievers[f][0] for f in facts if len(task.achievers[f]) == 1})
    kept = task.facts[facts]
    task = reduce(task, forced)
    where = {int(g): i for i, g in enumerate(task.facts.tolist())}
    seeds = [task.achievers[where[g]] for g in kept.tolist() if g in where] if not task.done else []
    return task, [s for s in seeds if s]


def solve_ihs(problem: PlanningProblem, costs, secondary=None, limits: Limits | Deadline | None = None, *,
              backend: str = IHS_MIP_BACKEND, ties: bool = False) -> Solution:
    """Cheapest plan for ``costs`` (then ``secondary`` among those) by implicit hitting sets.

    Parameters
    ----------
    problem : PlanningProblem
    costs, secondary : array_like
        Nonnegative cost per unit; ``secondary`` breaks ties lexicographically (a second
        loop under a cap on the primary cost, with the landmarks of the first).
    limits : Limits or Deadline, optional
        The time limit of the whole query and the MIP gap of the hitting-set MIPs.
    backend : {"scipy", "highs"}
        The MIP backend tried first (see :data:`IHS_MIP_BACKEND`).
    ties : bool
        ``secondary`` only breaks ties (see :func:`~.solution.lexicographic`).

    Returns
    -------
    Solution
        As :meth:`.driver.Query.solve` gives it; ``n_vars`` is the number of units the
        hitting-set MIP saw, ``n_constraints`` the number of landmarks.

    Notes
    -----
    Before the loop, the units every plan uses leave the task: first by the linear passes of
    :func:`~.dominators.substitute_forced` (sole makers and the goal's dominators run from
    the kitchen, the goal's end runs after the plan), then the sole achievers of Zhu-Givan
    landmark facts (:func:`~.task.reduce`); their cost is added to every bound. The achiever
    sets of the landmark facts join LM-cut's cuts as the first landmarks.

    Examples
    --------
    >>> # two routes to 3: unit 0 alone, or units 1 then 2
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> s = solve_ihs(p, [5, 1, 1])
    >>> s.status.value, s.units, s.objective, s.proof
    ('optimal', [1, 2], 2.0, 'proved by LM-cut bound')
    """
    deadline = limits if isinstance(limits, Deadline) else (limits or Limits()).start()
    t0 = time.perf_counter()
    c = check_costs(problem, costs)
    c2 = None if secondary is None else check_costs(problem, secondary)
    done, usable = settled_without_search(problem, c2 is not None, t0, "ihs")
    if done is not None:
        return done
    units = np.flatnonzero(backward_relevant(problem, usable))
    task, landmark_seeds = _prepare(problem, units, deadline)
    first = cheapest_tree(problem, c, allowed=units)
    first_plan = first[1] if first is not None else None
    build = time.perf_counter() - t0
    landmarks = Landmarks(task.k)
    lm_seconds, lm_value = 0.0, None
    if task.done:                 # the units every plan uses make the goal on their own
        run = _Run(Status.OPTIMAL, trim_plan(problem, task.plan([])), plan_cost(c, task.fixed),
                   "proved by landmarks (units every tree uses)", "landmarks")
    else:
        seeds, lower, lm_seconds = _lmcut(task, c, deadline)
        lm_value = plan_cost(c, task.fixed) + lower
        plans, lower, lower_proof = _large_task_start(problem, task, c, units, first_plan, lower, deadline,
                                                      landmark_seeds + seeds)
        run = _Search(task, c, deadline, landmarks, [], backend).run(landmark_seeds + seeds, lower, plans,
                                                                     lower_proof)
    runs = [run]
    plan, status, proof = run.plan, run.status, run.proof
    if c2 is not None and plan is not None and second_stage_runs(status, ties):
        value = plan_cost(c, plan)
        cap = primary_cap(value, c[units])
        second = cheapest_tree(problem, c2, allowed=units)
        if task.done:
            run2 = _Run(Status.OPTIMAL, plan, plan_cost(c2, task.fixed), run.proof, "landmarks")
        else:
            # a tie-break starts from the first loop's landmarks alone (they hold for any costs;
            # LM-cut on ids adds little and cost beef stroganoff's query as much as the first loop)
            seeds2, lower2, more = _lmcut(task, c2, deadline)
            lm_seconds += more
            run2 = _Search(task, c2, deadline, landmarks, [(c, cap)], backend).run(
                landmark_seeds + seeds2, lower2, [plan, second[1] if second is not None else None])
        runs.append(run2)
        if run2.plan is not None and (not ties or tie_kept(c, plan, run2.plan)):
            plan = run2.plan
        status, proof = lexicographic(status, proof, run2.status, run2.proof, ties=ties)
    return staged_solution(problem, runs, plan, status, proof, c, c2, first_plan,
                           n_vars=max(r.columns for r in runs), n_constraints=len(landmarks),
                           n_units_in_model=task.k + len(task.fixed), build_seconds=build,
                           compile_seconds=lm_seconds, backend="ihs", lmcut_bound=lm_value)
