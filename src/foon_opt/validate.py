"""The one judge of "can this task tree run": an execution simulator.

Every tree any retriever returns, and every tree file read from another program, passes
through :func:`validate` before it is reported as valid.
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from .model import FunctionalUnit, ObjectNode
from .semantics import Semantics, is_free, needed_inputs


@dataclass(frozen=True)
class Issue:
    """Why a tree cannot run (or a remark about it)."""

    kind: str            # missing | cycle | needs_own_output | goal_not_made | self_loop (remark)
    message: str
    units: tuple[int, ...] = ()
    objects: tuple[ObjectNode, ...] = ()

    def to_dict(self) -> dict:
        return {"kind": self.kind, "message": self.message, "units": list(self.units),
                "objects": [o.to_dict() for o in self.objects]}


@dataclass
class ValidationReport:
    semantics: Semantics
    valid: bool
    n_units: int
    order: list[int] | None          # indices into the tree's units, an execution order
    file_order_ok: bool
    goal_made: bool
    problems: list[Issue] = field(default_factory=list)
    remarks: list[Issue] = field(default_factory=list)

    @property
    def reason(self) -> str:
        return self.problems[0].message if self.problems else ""

    def to_dict(self) -> dict:
        return {"semantics": self.semantics.value, "valid": self.valid, "n_units": self.n_units,
                "order": self.order, "file_order_ok": self.file_order_ok, "goal_made": self.goal_made,
                "problems": [p.to_dict() for p in self.problems],
                "remarks": [r.to_dict() for r in self.remarks]}


def _find_cycle(edges: dict[int, list[int]]) -> list[int]:
    """A cycle in a small graph of waiting units (DFS by ascending id, for determinism)."""
    color: dict[int, int] = {}
    stack: list[int] = []

    def dfs(v: int) -> list[int] | None:
        color[v] = 1
        stack.append(v)
        for w in edges.get(v, ()):
            if color.get(w) == 1:
                return stack[stack.index(w):]
            if w not in color:
                found = dfs(w)
                if found:
                    return found
        stack.pop()
        color[v] = 2
        return None

    for v in sorted(edges):
        if v not in color:
            found = dfs(v)
            if found:
                return found
    return []


def validate(units: Sequence[FunctionalUnit], kitchen: Iterable[ObjectNode], goal: ObjectNode,
             semantics: Semantics | str = Semantics.STRICT,
             utensils: frozenset[str] = frozenset()) -> ValidationReport:
    """Simulate ``units`` from ``kitchen`` and say whether they make ``goal``.

    Returns an execution order (the file's own order when it works), or every reason the
    tree cannot run: an input that is neither in the kitchen nor made by another unit, a
    cycle of units waiting on each other, a unit that waits on its own output, or a goal
    that is never made. A unit's own output never satisfies its own input.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> k, q, g = O.make("k", ["raw"]), O.make("q", ["cut"]), O.make("g", ["done"])
    >>> validate([U((q,), "cook", (g,)), U((k,), "cut", (q,))], [k], g).order
    [1, 0]
    """
    semantics = Semantics.parse(semantics)
    identity = next((o.identity for u in units for o in u.inputs), goal.identity)
    kitchen = {o.with_identity(identity) for o in kitchen}
    goal = goal.with_identity(identity)
    needs = [needed_inputs(u, semantics, utensils) for u in units]

    def ready(o: ObjectNode, avail: set[ObjectNode]) -> bool:
        return o in avail or is_free(o, semantics)

    remarks = [Issue("no_op", f"unit {i + 1} ({u.motion}) gives back exactly its inputs: it changes nothing",
                     (i,)) for i, u in enumerate(units) if set(u.inputs) == set(u.outputs)]

    avail = set(kitchen)
    file_ok = True
    for i, u in enumerate(units):
        if not all(ready(o, avail) for o in needs[i]):
            file_ok = False
            break
        avail.update(u.outputs)
    file_ok = file_ok and ready(goal, avail)

    # Execution order: always run the lowest-index runnable unit, so a working file order is kept.
    avail = set(kitchen)
    pending = list(range(len(units)))
    order: list[int] = []
    progress = True
    while pending and progress:
        progress = False
        for i in pending:
            if all(ready(o, avail) for o in needs[i]):
                order.append(i)
                avail.update(units[i].outputs)
                pending.remove(i)
                progress = True
                break
    goal_made = ready(goal, avail)
    problems: list[Issue] = []
    if pending:
        made_by: dict[ObjectNode, list[int]] = {}
        for i in pending:
            for o in units[i].outputs:
                made_by.setdefault(o, []).append(i)
        waits: dict[int, list[int]] = {}
        for i in pending:
            for o in needs[i]:
                if ready(o, avail):
                    continue
                makers = made_by.get(o, [])
                others = [j for j in makers if j != i]
                if not makers:
                    problems.append(Issue(
                        "missing", f"unit {i + 1} ({units[i].motion}) needs {o.describe()}, which is neither in "
                                   "the kitchen nor made by another unit of the tree", (i,), (o,)))
                elif not others:
                    problems.append(Issue(
                        "needs_own_output", f"unit {i + 1} ({units[i].motion}) needs {o.describe()}, which only "
                                            "it makes itself", (i,), (o,)))
                else:
                    waits.setdefault(i, []).extend(others)
        cycle = _find_cycle(waits) if not any(p.kind in ("missing", "needs_own_output") for p in problems) else []
        if cycle:
            names = " -> ".join(f"{c + 1} ({units[c].motion})" for c in cycle + cycle[:1])
            problems.append(Issue("cycle", f"units wait on each other in a cycle: {names}", tuple(cycle)))
    if not goal_made:
        problems.append(Issue("goal_not_made", f"the goal {goal.describe()} is never made"
                              + (" (blocked by the problems above)" if problems else ""), (), (goal,)))
    problems.sort(key=lambda p: (p.kind == "goal_not_made", p.units[:1] or (len(units),)))
    valid = goal_made and not pending
    return ValidationReport(semantics, valid, len(units), order if valid else None,
                            file_ok, goal_made, problems, remarks)
