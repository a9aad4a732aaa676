"""A tree that cannot run, drawn so: the validator's problems marked on the picture's nodes.

Units in a cycle, waiting on their own output, missing an input or not of the FOON turn dark
red with the validator's reason in their box; a missing input becomes a red dashed node. The problems are
the validator's own (:class:`~foon_opt.validate.ValidationReport`): nothing is judged here.
"""
from __future__ import annotations

from .layout import Node

__all__ = ["mark_problems"]


def mark_problems(g, report) -> str:
    """Draw the validator's problems (``report``: a ValidationReport of the units in the order drawn)
    into ``g``: units in a cycle, waiting on their own output or missing an input dark red with the
    reason, a missing input as a red dashed node. Returns the caption line (empty: it runs)."""
    if report is None or report.valid:
        return ""
    motions = [n for n in g.nodes if n.kind == "motion"]
    by_id = {n.id: n for n in g.nodes}

    def add(n: Node, text: str) -> None:
        n.alert = f"{n.alert}; {text}" if n.alert and text not in n.alert else (n.alert or text)

    for p in report.problems:
        kind = getattr(p.kind, "value", p.kind)
        units = [i for i in p.units if 0 <= i < len(motions)]
        if kind == "cycle":
            ring = " -> ".join(str(i + 1) for i in units + units[:1])
            for i in units:
                add(motions[i], f"cycle: steps {ring}")
        elif kind == "not_in_foon":
            for i in units:
                add(motions[i], "not a unit of the FOON")
        elif kind in ("needs_own_output", "missing"):
            for i in units:
                for obj in p.objects:
                    what = obj.label if len(obj.describe()) > 40 else obj.describe()
                    add(motions[i], f"needs {what}, which only it makes" if kind == "needs_own_output"
                        else f"needs {what}: missing")
                    for tail, head, _ in g.edges:
                        n = by_id[tail]
                        if head == motions[i].id and n.obj == obj:
                            if kind == "missing":
                                n.kind, n.alert = "missing", "not in the kitchen, made by no unit"
                            else:
                                # not in the kitchen either: not green
                                n.kind = "missing" if n.kind == "start" else n.kind
                                n.alert = "only the unit taking it makes it"
    first = report.problems[0].message if report.problems else "the goal is never made"
    more = len(report.problems) - 1
    return f"cannot run under {report.semantics.value}: {first}" + (f" (and {more} more)" if more > 0 else "")
