"""What a query answers: :class:`Solution`, and how the landmark backends assemble it.

Every ILP backend (:mod:`.driver`'s MIP, :mod:`.ihs`, :mod:`.reach_ip`, :mod:`.forced`) returns
a :class:`Solution` under the same status rules: ``OPTIMAL`` only when a proved bound meets a
plan the simulator of :mod:`.plans` accepts. The helpers here are the parts the landmark
backends share: the answer of a query that needs no search (:func:`settled_without_search`),
the status of a lexicographic pair of stages (:func:`lexicographic`), and the final
:class:`Solution` from the stages' bounds, notes and times (:func:`staged_solution`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .bounds import forward_reachable
from .plans import is_valid_plan, plan_cost
from .problem import PlanningProblem
from .proof import gap
from .status import Status

__all__ = ["Solution", "settled_without_search", "second_stage_runs", "tie_kept", "lexicographic",
           "staged_solution"]


@dataclass
class Solution:
    """The outcome of one query.

    Attributes
    ----------
    status : Status
        ``OPTIMAL`` (proved: see ``proof``), ``FEASIBLE``, ``UNREACHABLE``, ``TIME_LIMIT``,
        ``TIME_LIMIT_NO_TREE`` or ``SOLVER_ERROR``.
    units : list of int
        The plan in a valid execution order; empty when the goal is at hand or no plan is known.
    objective, secondary_objective : float or None
        Cost of ``units`` (recomputed, not the solver's number) under each cost.
    best_bound, gap : float or None
        The best proved lower bound on the primary optimum and the relative gap to it.
    lp_bound : float or None
        The LP relaxation's value, when it was solved.
    proof : str
        How optimality was shown: ``solver``, ``proved by LP bound``, ``proved by landmark
        bound``, ``goal initially available``; empty otherwise.
    source : str
        Where ``units`` came from: ``milp``, ``cheapest_tree``, or empty.
    heuristic_objective : float or None
        Cost of the first Knuth tree.
    n_vars, n_constraints, n_units_in_model : int
        Size of the model (0 when none was needed).
    build_seconds, compile_seconds, solve_seconds : float
        Pruning, bounds and matrices; handing the model to the solver (arrays to HiGHS, or
        cvxpy's compile); solver calls.
    solver, solver_version, message : str
        Who decided the status, its version, and a note for people.
    backend : str
        The algorithm that solved it: ``milp`` (:mod:`.driver`), ``ihs`` (:mod:`.ihs`, and the
        forced units' answer of :mod:`.forced`) or ``reach`` (:mod:`.reach_ip`).
    lmcut_bound : float or None
        The LM-cut bound, when it was computed (:mod:`.lmcut`).
    """

    status: Status
    units: list[int] = field(default_factory=list)
    objective: float | None = None
    best_bound: float | None = None
    gap: float | None = None
    lp_bound: float | None = None
    secondary_objective: float | None = None
    proof: str = ""
    source: str = ""
    heuristic_objective: float | None = None
    n_vars: int = 0
    n_constraints: int = 0
    n_units_in_model: int = 0
    build_seconds: float = 0.0
    compile_seconds: float = 0.0
    solve_seconds: float = 0.0
    solver: str = "none"
    solver_version: str = ""
    message: str = ""
    backend: str = "milp"
    lmcut_bound: float | None = None

    @property
    def total_seconds(self) -> float:
        return self.build_seconds + self.compile_seconds + self.solve_seconds

    def __repr__(self) -> str:
        value = "" if self.objective is None else f", objective {self.objective:.6g}"
        bound = "" if self.best_bound is None else f", bound {self.best_bound:.6g}"
        return f"<Solution {self.status.value}: {len(self.units)} units{value}{bound}>"

    def to_dict(self) -> dict:
        d = dict(self.__dict__)
        d["status"] = self.status.value
        d["units"] = [int(u) for u in self.units]
        return d


def settled_without_search(problem: PlanningProblem, secondary: bool, started: float, backend: str
                           ) -> tuple[Solution | None, np.ndarray | None]:
    """The answer of a query that needs no search (the goal at hand, or proved unreachable by
    the forward fixpoint), else ``(None, usable)``: the units reachability leaves. ``started``:
    the query's ``time.perf_counter()`` at its start (for ``build_seconds``). The opening of the
    landmark backends (:mod:`.ihs`, :mod:`.reach_ip`).

    >>> p = PlanningProblem.from_lists(3, [[1]], [[2]], [0], 2)      # unit 0 needs 1, which nothing makes
    >>> settled_without_search(p, False, time.perf_counter(), "ihs")[0].status.value
    'unreachable'
    """
    goal = problem.goal
    if problem.initial[goal]:
        return Solution(Status.OPTIMAL, [], 0.0, 0.0, 0.0, None, 0.0 if secondary else None,
                        "goal initially available", "", 0.0, build_seconds=time.perf_counter() - started,
                        message="goal is in the kitchen", backend=backend), None
    reached, usable = forward_reachable(problem)
    if not reached[goal]:
        return Solution(Status.UNREACHABLE, build_seconds=time.perf_counter() - started, backend=backend,
                        message=f"goal {goal} is not reachable from the kitchen (relaxed forward fixpoint); "
                                "no solver called"), None
    return None, usable


def second_stage_runs(status: Status, ties: bool) -> bool:
    """Whether a lexicographic query goes on to its second stage after a first that ended in ``status``.

    A user's pair of objectives goes on from any tree (its answer is then not optimal either);
    a tie-break (``ties``) only from a proved optimum: ties among unproved trees mean nothing.

    >>> second_stage_runs(Status.TIME_LIMIT, ties=False), second_stage_runs(Status.TIME_LIMIT, ties=True)
    (True, False)
    """
    return status is Status.OPTIMAL or (not ties and status in (Status.TIME_LIMIT, Status.FEASIBLE))


def tie_kept(costs, first: list[int], second: list[int] | None) -> bool:
    """Whether a tie-break's tree may replace the first stage's: the tie stage is capped only to the
    proof tolerance on fractional costs, and a tie-break must not trade the primary optimum, so its
    tree is kept only when it costs no more than the first (to the last bits of a float sum).

    >>> tie_kept([1.0, 1.0, 1.0 + 1e-7], [0], [1]), tie_kept([1.0, 1.0, 1.0 + 1e-7], [0], [2])
    (True, False)
    """
    if second is None:
        return False
    first_cost = plan_cost(costs, first)
    return plan_cost(costs, second) <= first_cost + 1e-12 * max(1.0, abs(first_cost))


def lexicographic(first: Status, first_proof: str, second: Status, second_proof: str, *,
                  ties: bool = False) -> tuple[Status, str]:
    """The status and proof of a lexicographic query from its two stages.

    The primary optimum stands; when the tie-break among its trees is not proved, the query is
    not optimal either (a solver error, a time limit, or feasible). With ``ties`` the second
    stage only chose among equally good trees (the smallest unit ids): the primary's proof
    stands, and the proof says the ties were left unsettled.

    >>> lexicographic(Status.OPTIMAL, "proved by the MIP solver", Status.TIME_LIMIT, "")
    (<Status.TIME_LIMIT: 'time_limit'>, 'proved by the MIP solver')
    >>> lexicographic(Status.OPTIMAL, "proved by the MIP solver", Status.TIME_LIMIT, "", ties=True)
    (<Status.OPTIMAL: 'optimal'>, 'proved by the MIP solver; ties among the optimal trees not settled (time_limit)')
    """
    if ties:
        if second is Status.OPTIMAL:
            return first, first_proof
        return first, f"{first_proof}; ties among the optimal trees not settled ({second.value})"
    status = first
    if first is Status.OPTIMAL and second is not Status.OPTIMAL:
        status = Status.SOLVER_ERROR if second is Status.SOLVER_ERROR else (
            Status.TIME_LIMIT if second in (Status.TIME_LIMIT, Status.TIME_LIMIT_NO_TREE) else Status.FEASIBLE)
    proof = first_proof if second_proof in ("", first_proof) else f"{first_proof}; secondary {second_proof}"
    return status, proof


def staged_solution(problem: PlanningProblem, stages: list, plan: list[int] | None, status: Status, proof: str,
                    costs, secondary, first_plan: list[int] | None, **fields) -> Solution:
    """The :class:`Solution` of a landmark backend (:mod:`.ihs`, :mod:`.reach_ip`) from its stages.

    ``stages`` (the primary loop, then the tie-break's, if any) each carry ``bound``, ``source``,
    ``solver``, ``version``, ``notes`` and ``mip_seconds``; the primary's bound is the query's.
    A solver error keeps no tree; a tree that does not run is an internal error, checked here
    even under ``-O``. ``fields`` are the backend's own (model size, times, LM-cut bound).

    >>> from types import SimpleNamespace as NS
    >>> p = PlanningProblem.from_lists(3, [[0], [1]], [[1], [2]], [0], 2)
    >>> one = NS(bound=2.0, source="reach", solver="highs", version="1", notes=["a"], mip_seconds=0.5)
    >>> s = staged_solution(p, [one], [0, 1], Status.OPTIMAL, "proved", [1, 1], None, None, backend="reach")
    >>> s.status.value, s.units, s.objective, s.gap, s.solver, s.message
    ('optimal', [0, 1], 2.0, 0.0, 'highs', 'a')
    """
    if status is Status.SOLVER_ERROR:
        plan = None
    if plan is not None and not is_valid_plan(problem, plan):
        raise RuntimeError(f"internal error: the plan for goal {problem.goal} does not run; please report it")
    one = stages[0]
    value = plan_cost(costs, plan) if plan is not None else None
    last = next((st for st in reversed(stages) if st.solver != "none"), one)
    return Solution(
        status, list(plan) if plan is not None else [], value, one.bound,
        0.0 if status is Status.OPTIMAL else gap(value, one.bound), None,
        plan_cost(secondary, plan) if secondary is not None and plan is not None else None,
        proof if status is Status.OPTIMAL else "", stages[-1].source or one.source if plan is not None else "",
        plan_cost(costs, first_plan) if first_plan is not None else None,
        solve_seconds=sum(st.mip_seconds for st in stages), solver=last.solver, solver_version=last.version,
        message="; ".join(dict.fromkeys(n for st in stages for n in st.notes)), **fields)
