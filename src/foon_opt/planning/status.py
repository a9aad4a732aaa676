"""The one status vocabulary: how a query ended, for every planner, analysis and command.

A status is a proof or it is absent: ``OPTIMAL`` only when a proved lower bound meets the
tree, ``UNREACHABLE`` only from a reachability proof or a solver's infeasibility proof, and
a solver that fails gives ``SOLVER_ERROR``, never a time limit, never a proof.
"""
from __future__ import annotations

from enum import Enum


class Status(str, Enum):
    """How a retrieval ended.

    >>> Status.TIME_LIMIT.has_tree, Status.CANNOT_RUN.has_tree, Status.SOLVER_ERROR.has_tree
    (True, True, False)
    """

    OPTIMAL = "optimal"                    # a tree, and a proved bound that meets it
    FEASIBLE = "feasible"                  # a tree that runs, no optimality claim
    CANNOT_RUN = "cannot_run"              # a tree the validator says cannot run (a heuristic's, as it came)
    UNREACHABLE = "unreachable"            # proved: no tree exists
    NOT_FOUND = "not_found"                # the method found no tree (no proof that none exists)
    TIME_LIMIT = "time_limit"              # the limit was reached; the best tree so far, its bound and gap
    TIME_LIMIT_NO_TREE = "time_limit_no_tree"
    SOLVER_ERROR = "solver_error"          # every solver failed; nothing is claimed

    @property
    def has_tree(self) -> bool:
        """Whether a tree comes with the status (one that cannot run is still shown, written, drawn)."""
        return self in (Status.OPTIMAL, Status.FEASIBLE, Status.TIME_LIMIT, Status.CANNOT_RUN)

    def __str__(self) -> str:
        return self.value


def judged(status: Status, runs: bool) -> Status:
    """``status`` once the validator has judged its tree (``runs``): a tree offered with no claim
    that cannot run is ``CANNOT_RUN``, never ``FEASIBLE``. (A claimed tree that cannot run, an
    optimum, is an internal error, which the exact retrievers check themselves.)

    >>> judged(Status.FEASIBLE, False), judged(Status.CANNOT_RUN, True), judged(Status.OPTIMAL, True)
    (<Status.CANNOT_RUN: 'cannot_run'>, <Status.FEASIBLE: 'feasible'>, <Status.OPTIMAL: 'optimal'>)
    """
    if status in (Status.FEASIBLE, Status.CANNOT_RUN):   # (a judged status may come back: variants)
        return Status.FEASIBLE if runs else Status.CANNOT_RUN
    return status
