"""The integer core: delete-free planning on object and unit ids, bounds, the MILP, the solvers.

Nothing here imports the rest of foon_opt. A FOON query becomes a
:class:`~.problem.PlanningProblem`; :mod:`.bounds` proves reachability and gives the cheap
bounds, :mod:`.plans` is the one simulator, :mod:`.model` the first-achiever MILP,
:mod:`.solvers` the one gateway to HiGHS (:mod:`.highs`), scipy, cvxpy and Clarabel,
:mod:`.driver` the staged solve under one :class:`~.limits.Deadline`, and :mod:`.status` the one status vocabulary.
"""
from .driver import Query, Solution, solve, solve_scipy
from .limits import Deadline, Limits
from .problem import PlanningProblem
from .status import Status

__all__ = ["Deadline", "Limits", "PlanningProblem", "Query", "Solution", "Status", "solve", "solve_scipy"]
