"""The one status vocabulary: how a query ended, for every planner, analysis and command.

A status is a proof or it is absent: ``OPTIMAL`` only when a proved lower bound meets the
tree, ``UNREACHABLE`` only from a reachability proof or a solver's infeasibility proof, and
a solver that fails gives ``SOLVER_ERROR``, never a time limit, never a proof.
"""
from __future__ import annotations

from enum import Enum


class Status(str, Enum):
    """How a retrieval ended.

    >>> Status.TIME_LIMIT.has_tree, Status.SOLVER_ERROR.has_tree
    (True, False)
    """

    OPTIMAL = "optimal"                    # a tree, and a proved bound that meets it
    FEASIBLE = "feasible"                  # a tree, no optimality claim
    UNREACHABLE = "unreachable"            # proved: no tree exists
    NOT_FOUND = "not_found"                # the method found no tree (no proof that none exists)
    TIME_LIMIT = "time_limit"              # the limit was reached; the best tree so far, its bound and gap
    TIME_LIMIT_NO_TREE = "time_limit_no_tree"
    SOLVER_ERROR = "solver_error"          # every solver failed; nothing is claimed

    @property
    def has_tree(self) -> bool:
        return self in (Status.OPTIMAL, Status.FEASIBLE, Status.TIME_LIMIT)

    def __str__(self) -> str:
        return self.value
