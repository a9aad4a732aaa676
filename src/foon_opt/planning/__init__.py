"""The integer core: delete-free planning on object and unit ids, bounds, the MILP, the solvers.

Nothing here imports the rest of foon_opt. A FOON query becomes a
:class:`~.problem.PlanningProblem`; :mod:`.bounds` proves reachability and gives the cheap
bounds, :mod:`.plans` is the one simulator, :mod:`.model` the first-achiever MILP,
:mod:`.solvers` the one gateway to HiGHS (:mod:`.highs`), scipy, cvxpy and Clarabel,
:mod:`.driver` the staged solve under one :class:`~.limits.Deadline`, and :mod:`.status` the one status vocabulary.
"""
from .lazy import lazy_names

# imported on first use: a module of the core (plans, status) costs no import of the solvers
_LAZY = {"Query": "driver", "Solution": "driver", "solve": "driver", "solve_scipy": "driver", "Deadline": "limits",
         "Limits": "limits", "PlanningProblem": "problem", "Status": "status"}

__all__ = ["Deadline", "Limits", "PlanningProblem", "Query", "Solution", "Status", "solve", "solve_scipy"]
__getattr__, __dir__ = lazy_names(__name__, _LAZY, __all__)
