"""One result type for every retriever, and the step that validates it."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

from ..model import FunctionalUnit, ObjectNode
from ..semantics import Semantics
from ..validate import ValidationReport, validate


class Status(str, Enum):
    """How a retrieval ended. Only a solver's proof gives ``OPTIMAL`` or ``UNREACHABLE``."""

    OPTIMAL = "optimal"                    # solved, optimality proved by the solver
    FEASIBLE = "feasible"                  # a tree was found, no optimality claim
    UNREACHABLE = "unreachable"            # proved: no tree exists
    NOT_FOUND = "not_found"                # the method found no tree (no proof none exists)
    TIME_LIMIT = "time_limit"              # time limit, best tree so far returned
    TIME_LIMIT_NO_TREE = "time_limit_no_tree"

    @property
    def has_tree(self) -> bool:
        return self in (Status.OPTIMAL, Status.FEASIBLE, Status.TIME_LIMIT)


@dataclass
class Result:
    method: str
    goal: ObjectNode
    status: Status
    unit_ids: list[int] = field(default_factory=list)   # ids in the FOON, execution order if one exists
    units: list[FunctionalUnit] = field(default_factory=list)
    reliability: float = 1.0
    total_inputs: int = 0
    seconds: float = 0.0
    semantics: Semantics = Semantics.COURSE
    validity: dict[str, ValidationReport] = field(default_factory=dict)
    stats: dict = field(default_factory=dict)
    blockers: list[ObjectNode] = field(default_factory=list)
    message: str = ""
    timings: dict = field(default_factory=dict)      # seconds per phase; kept out of stats so stats are deterministic

    @property
    def n_units(self) -> int:
        return len(self.unit_ids)

    @property
    def valid(self) -> bool:
        """Runs under the semantics the search used (the validator's verdict)."""
        rep = self.validity.get(self.semantics.value)
        return bool(rep and rep.valid)

    def to_dict(self) -> dict:
        return {
            "method": self.method, "goal": self.goal.to_dict(), "status": self.status.value,
            "semantics": self.semantics.value, "n_units": self.n_units,
            "reliability": self.reliability, "total_inputs": self.total_inputs,
            "seconds": self.seconds, "timings": self.timings, "unit_ids": self.unit_ids,
            "units": [{"motion": u.motion, "inputs": [o.to_dict() for o in u.inputs],
                       "outputs": [o.to_dict() for o in u.outputs]} for u in self.units],
            "validity": {k: v.to_dict() for k, v in self.validity.items()},
            "stats": self.stats, "blockers": [b.to_dict() for b in self.blockers], "message": self.message,
        }


def finish(ctx, method: str, goal_id: int, status: Status, unit_ids: list[int], seconds: float,
           stats: dict | None = None, blockers: list[int] = (), message: str = "") -> Result:
    """Validate ``unit_ids`` under both semantics and put them in an execution order."""
    foon = ctx.foon
    goal = foon.objects[goal_id]
    units = [foon.units[u] for u in unit_ids]
    validity = {s.value: validate(units, ctx.kitchen, goal, s, ctx.utensils) for s in Semantics}
    order = validity[ctx.semantics.value].order
    if order is None:
        other = [v.order for v in validity.values() if v.order is not None]
        order = other[0] if other else None
    if order is not None:
        unit_ids = [unit_ids[i] for i in order]
        units = [units[i] for i in order]
    reliability = math.prod(ctx.rates[u] for u in unit_ids) if unit_ids else 1.0
    return Result(method, goal, status, list(unit_ids), units, reliability,
                  sum(len(u.inputs) for u in units), seconds, ctx.semantics, validity,
                  stats or {}, [foon.objects[b] for b in blockers], message)
