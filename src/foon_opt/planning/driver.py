"""Cheapest task trees with a proof: bounds first, then the LP, then the MIP, under one deadline.

:class:`Query` holds one goal's pruned model (:mod:`.model`) and the query's
:class:`~.limits.Deadline`, and solves it for any unit costs, with a lexicographic second
cost and with extra rows over the unit variables (caps, no-good cuts). Each stage:

1. trivial or unreachable goals need no solver (forward reachability is a proof);
2. the cheapest executable tree known (Knuth's, :func:`~.knuth.cheapest_tree`, when it
   satisfies the extra rows) is the upper bound; the landmark bound, always at hand, may
   already meet it;
3. else Clarabel's LP relaxation gives a bound, and an LP-guided Knuth tree (costs
   ``c_u / (x_u + 0.01)``) a better upper bound; they may meet;
4. else the MIP (:func:`~.solvers.solve_mip`) decides.

``OPTIMAL`` only when a proved bound meets the tree (a solver's "optimal" whose bound does
not, or that a known tree beats, is ``FEASIBLE``); a time limit keeps the best tree known
with the best bound (landmark, LP or the solver's); a failure of every solver is
``SOLVER_ERROR``. Every plan returned is checked by the simulator of :mod:`.plans`.

References
----------
T. Imai and A. Fukunaga, JAIR 54 (2015) 631-677; D. E. Knuth, IPL 6 (1977) 1-5.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .bounds import backward_relevant, forward_reachable
from .knuth import cheapest_tree, check_costs
from .landmarks import landmark_bound
from .limits import Deadline, Limits
from .model import MilpModel, build_model
from .plans import is_valid_plan, plan_cost
from .problem import PlanningProblem
from .proof import PROOF_TOL, SOLVER_PROOF, closes, gap, is_integral, primary_cap
from .solution import Solution, lexicographic, second_stage_runs, tie_kept
from .solvers import Outcome, solve_lp, solve_mip
from .status import Status

__all__ = ["Query", "solve", "solve_scipy", "LP_MAX_VARS"]

#: Larger models skip the Clarabel LP: measured 0.7 s at 15k variables, 10 s at 22k and
#: about 10 s per interior-point iteration at 147k (the MIP's own root LP is far cheaper).
LP_MAX_VARS = 15000

Row = tuple[np.ndarray, float]          # a dense row over z and its right-hand side


@dataclass
class _Stage:
    """What one optimisation established."""

    status: Status
    plan: list[int] | None = None
    bound: float | None = None
    proof: str = ""
    source: str = ""
    lp: float | None = None
    solver: str = "none"
    version: str = ""
    message: str = ""
    compile_s: float = 0.0
    solve_s: float = 0.0


class Query:
    """One goal's pruned model under one deadline; :meth:`solve` it for any costs and rows.

    Parameters
    ----------
    problem : PlanningProblem
    limits : Limits or Deadline, optional
        The time limit and MIP gap; a :class:`Limits` starts its deadline now.
    landmarks : bool
        Fix Zhu-Givan landmarks in the model (tests switch them off).

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> q = Query(p)
    >>> q.solve([5, 1, 1]).units, q.solve([1, 1, 1]).units
    ([1, 2], [0])
    """

    def __init__(self, problem: PlanningProblem, limits: Limits | Deadline | None = None, *,
                 landmarks: bool = True):
        self.deadline = limits if isinstance(limits, Deadline) else (limits or Limits()).start()
        t0 = time.perf_counter()
        self.problem = problem
        goal = problem.goal
        self.trivial = bool(problem.initial[goal])
        reached, usable = forward_reachable(problem)
        self.reachable = self.trivial or bool(reached[goal])
        self.model: MilpModel | None = None
        if self.reachable and not self.trivial:
            units = np.flatnonzero(backward_relevant(problem, usable))
            self.model = build_model(problem, units, landmarks=landmarks, deadline=self.deadline)
        self.build_seconds = time.perf_counter() - t0

    def __repr__(self) -> str:
        what = "trivial" if self.trivial else "unreachable" if not self.reachable else repr(self.model)
        return f"<Query goal {self.problem.goal}: {what}, {self.deadline!r}>"

    # -- helpers -------------------------------------------------------------------------------
    def _admissible(self, plan: list[int], rows: list[Row]) -> bool:
        """Does a plan satisfy every extra row (rows only weigh the unit variables)?"""
        if not rows:
            return True
        x = np.zeros(self.model.n_vars)
        x[np.searchsorted(self.model.units, np.asarray(sorted(set(plan)), dtype=np.int64))] = 1.0
        return all(float(r @ x) <= rhs + PROOF_TOL * max(1.0, abs(rhs)) for r, rhs in rows)

    def _matrices(self, rows: list[Row]) -> tuple[sp.csr_matrix, np.ndarray]:
        m = self.model
        if not rows:
            return m.A, m.b
        return (sp.vstack([m.A, sp.csr_matrix(np.vstack([r for r, _ in rows]))]).tocsr(),
                np.concatenate([m.b, [v for _, v in rows]]))

    def knuth(self, costs) -> list[int] | None:
        """Knuth's cheapest tree over the model's units (an executable upper bound)."""
        found = cheapest_tree(self.problem, check_costs(self.problem, costs), allowed=self.model.units)
        return None if found is None else found[1]

    # -- one optimisation ------------------------------------------------------------------------
    def _stage(self, c: np.ndarray, rows: list[Row], candidates: list[list[int]], use_bounds: bool,
               lp: str, backend: str) -> _Stage:
        m, dl = self.model, self.deadline
        integral = is_integral(c[m.units])
        known = [p for p in candidates if p is not None and self._admissible(p, rows)]
        best = min(known, key=lambda p: (plan_cost(c, p), len(p))) if known else None
        ub = plan_cost(c, best) if best is not None else math.inf
        bound = landmark_bound(m, c)
        by_landmarks = use_bounds and best is not None and closes(ub, bound, integral)
        landmark_proof = _Stage(Status.OPTIMAL, best, bound, "proved by landmark bound", "cheapest_tree")
        if by_landmarks and lp != "always":
            return landmark_proof
        out = _Stage(Status.TIME_LIMIT)
        want_lp = lp == "always" or (lp == "auto" and use_bounds)
        A, b = self._matrices(rows)
        cz = m.objective_vector(c)
        if want_lp and m.n_vars > LP_MAX_VARS:
            out.message = f"LP relaxation skipped ({m.n_vars} > {LP_MAX_VARS} variables)"
            if by_landmarks:
                return landmark_proof
        elif want_lp and not dl.expired():
            ans = solve_lp(A, b, cz, m.lb, m.ub, dl)
            out.solve_s += ans.seconds
            if by_landmarks:
                landmark_proof.lp, landmark_proof.solve_s = (ans.bound if ans.outcome is Outcome.OPTIMAL
                                                             else None), ans.seconds
                return landmark_proof
            if ans.outcome is Outcome.OPTIMAL:
                out.lp = ans.bound
                bound = max(bound, ans.bound)
                if use_bounds and not closes(ub, bound, integral):
                    # LP-guided rounding: Knuth on costs that make the LP's units cheap
                    guided = c.copy()
                    guided[m.units] = c[m.units] / (np.clip(ans.x[: m.k], 0.0, 1.0) + 0.01)
                    alt = self.knuth(guided)
                    if alt is not None and self._admissible(alt, rows) and plan_cost(c, alt) < ub:
                        best, ub = alt, plan_cost(c, alt)
                if use_bounds and best is not None and closes(ub, bound, integral):
                    out.__dict__.update(status=Status.OPTIMAL, plan=best, bound=bound, proof="proved by LP bound",
                                        source="cheapest_tree", solver=ans.solver, version=ans.version)
                    return out
        if dl.expired():
            out.__dict__.update(status=Status.TIME_LIMIT if best else Status.TIME_LIMIT_NO_TREE, plan=best,
                                bound=bound, source="cheapest_tree" if best else "",
                                message=(out.message + "; " if out.message else "") + "time limit before the MIP")
            return out
        ans = solve_mip(A, b, cz, m.lb, m.ub, m.integrality, dl, backend)
        out.compile_s += ans.compile_seconds
        out.solve_s += ans.seconds
        out.solver, out.version = ans.solver, ans.version
        notes = [x for x in (out.message, ans.message) if x]
        plan = m.decode(ans.x) if ans.x is not None else None
        if ans.outcome is Outcome.ERROR:
            out.__dict__.update(status=Status.SOLVER_ERROR, plan=None, bound=bound, message="; ".join(notes))
            return out
        if ans.outcome is Outcome.INFEASIBLE:
            out.__dict__.update(status=Status.UNREACHABLE, plan=None, bound=None, message="; ".join(notes))
            return out
        if ans.bound is not None:
            bound = max(bound, ans.bound)
        source = "milp"
        if plan is not None and not self._admissible(plan, rows):
            plan = None                      # never trust a point that breaks the model's rows
        if best is not None and (plan is None or plan_cost(c, best) < plan_cost(c, plan)):
            plan, source = best, "cheapest_tree"
        if plan is None:
            status = Status.TIME_LIMIT_NO_TREE if ans.outcome is Outcome.LIMIT else Status.SOLVER_ERROR
            notes.append("the solver gave no plan the simulator accepts")
        elif ans.outcome is Outcome.LIMIT:
            status = Status.TIME_LIMIT
        else:
            value = plan_cost(c, plan)
            if ans.bound is None and source == "milp":
                bound = max(bound, value)    # the solver's optimality claim is its own bound
            status = Status.OPTIMAL if closes(value, bound, integral) else Status.FEASIBLE
            if status is Status.FEASIBLE:
                notes.append(f"{ans.solver} reported optimal {value:g} but the best bound is {bound:g}; "
                             "not claimed optimal")
        out.__dict__.update(status=status, plan=plan, bound=bound, source=source if plan else "",
                            proof=SOLVER_PROOF if status is Status.OPTIMAL else "", message="; ".join(notes))
        return out

    # -- the query -------------------------------------------------------------------------------
    def solve(self, costs, secondary=None, *, rows: list[Row] = (), use_bounds: bool = True,
              lp: str = "auto", backend: str = "highs", ties: bool = False) -> Solution:
        """Cheapest plan for ``costs`` (then ``secondary`` among those), under extra ``rows``.

        Parameters
        ----------
        costs, secondary : array_like
            Nonnegative cost per unit; ``secondary`` breaks ties lexicographically (the
            second stage caps the primary cost at its optimum, ``+ 0.5`` for whole costs).
        rows : list of (numpy.ndarray, float)
            Extra constraints ``row @ z <= rhs`` over the model's unit variables.
        use_bounds : bool
            Let the landmark and LP bounds prove a Knuth tree optimal without a MIP.
        lp : {"auto", "always", "never"}
            When to solve the LP relaxation: when needed for a proof, always (to report
            ``lp_bound``), never.
        backend : {"highs", "scipy"}
            The MIP backend tried first.
        ties : bool
            ``secondary`` only breaks ties (see :func:`~.solution.lexicographic`).
        """
        if lp not in ("auto", "always", "never"):
            raise ValueError("lp must be 'auto', 'always' or 'never'")
        t0 = time.perf_counter()
        problem = self.problem
        c = check_costs(problem, costs)
        c2 = None if secondary is None else check_costs(problem, secondary)
        rows = list(rows)
        if self.trivial:
            return Solution(Status.OPTIMAL, [], 0.0, 0.0, 0.0, 0.0 if lp == "always" else None,
                            0.0 if c2 is not None else None, "goal initially available", "", 0.0,
                            build_seconds=self.build_seconds, message="goal is in the kitchen")
        if not self.reachable:
            return Solution(Status.UNREACHABLE, build_seconds=self.build_seconds,
                            message=f"goal {problem.goal} is not reachable from the kitchen "
                                    "(relaxed forward fixpoint); no solver called")
        m = self.model
        first = self.knuth(c)
        sol = Solution(Status.TIME_LIMIT, heuristic_objective=plan_cost(c, first) if first else None,
                       n_vars=m.n_vars, n_constraints=m.n_constraints + len(rows), n_units_in_model=m.k,
                       build_seconds=self.build_seconds + (time.perf_counter() - t0))
        st = self._stage(c, rows, [first], use_bounds, lp, backend)
        stages = [st]
        plan, status = st.plan, st.status
        if c2 is not None and plan is not None and second_stage_runs(status, ties):
            value = plan_cost(c, plan)
            cap = (m.cost_row(c), primary_cap(value, c[m.units]))
            st2 = self._stage(c2, rows + [cap], [plan, self.knuth(c2)], use_bounds,
                              "never" if lp == "never" else "auto", backend)
            stages.append(st2)
            if st2.plan is not None and (not ties or tie_kept(c, plan, st2.plan)):
                plan = st2.plan
            status, proof = lexicographic(status, st.proof, st2.status, st2.proof, ties=ties)
            sol.secondary_objective = plan_cost(c2, plan) if plan is not None else None
        else:
            proof = st.proof
        last = next((s for s in reversed(stages) if s.solver != "none"), st)
        if status is Status.SOLVER_ERROR:
            plan = None
        if plan is not None and not is_valid_plan(problem, plan):   # a hard check, kept under -O
            raise RuntimeError(f"internal error: the plan for goal {problem.goal} does not run; please report it")
        sol.status = status
        sol.units = list(plan) if plan is not None else []
        sol.objective = plan_cost(c, plan) if plan is not None else None
        sol.best_bound = st.bound
        sol.gap = 0.0 if status is Status.OPTIMAL else gap(sol.objective, st.bound)
        sol.lp_bound = st.lp
        sol.proof = proof if status is Status.OPTIMAL else ""
        sol.source = (stages[-1].source or st.source) if plan is not None else ""
        sol.compile_seconds = sum(s.compile_s for s in stages)
        sol.solve_seconds = sum(s.solve_s for s in stages)
        sol.solver, sol.solver_version = last.solver, last.version
        sol.message = "; ".join(s.message for s in stages if s.message)
        return sol


def solve(problem: PlanningProblem, costs, secondary_costs=None, limits: Limits | Deadline | None = None, *,
          use_bounds: bool = True, lp: str = "auto", backend: str = "highs") -> Solution:
    """Cheapest task tree for ``problem.goal``, proved optimal when the status says so.

    See :meth:`Query.solve` for the parameters; ``limits`` bounds the whole query.

    Examples
    --------
    >>> # two routes to 3: unit 0 alone, or units 1 then 2
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> s = solve(p, [1, 1, 1])
    >>> s.status.value, s.units, s.objective
    ('optimal', [0], 1.0)
    >>> solve(p, [5, 1, 1]).units
    [1, 2]
    """
    q = Query(problem, limits)
    return q.solve(costs, secondary_costs, use_bounds=use_bounds, lp=lp, backend=backend)


def solve_scipy(problem: PlanningProblem, costs, secondary_costs=None,
                limits: Limits | Deadline | None = None) -> Solution:
    """The same model solved by :func:`scipy.optimize.milp` first, with no bound shortcut and
    no LP; for cross-checks.

    Examples
    --------
    >>> p = PlanningProblem.from_lists(4, [[0], [0], [2]], [[3], [2], [3]], [0], 3)
    >>> s = solve_scipy(p, [5, 1, 1])
    >>> s.status.value, s.units, s.objective, s.solver
    ('optimal', [1, 2], 2.0, 'scipy.optimize.milp')
    """
    return solve(problem, costs, secondary_costs, limits, use_bounds=False, lp="never", backend="scipy")
