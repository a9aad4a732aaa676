"""Meals side by side: every method's tree for the whole meal against the proved meal optimum.

The ILP answers with one model (the proved optimum); a heuristic goes goal by goal and its union
is validated for every goal and scored the same way, so the gap is that of the tree a robot would
actually cook from.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

from ..planning.status import Status
from ..retrieval.context import Context
from ..retrieval.meal import retrieve_meal
from ..timing import visible
from ..wording import WHY_WIDTH, cut, cut_note

__all__ = ["MealRow", "compare_meal", "format_meal"]

DEFAULT_MEAL_METHODS = ("iddfs", "iddfs-full", "h1", "h2", "ilp")
MEAL_COLUMNS = ["meal", "method", "status", "units", "separate_total", "saving", "gap_units", "valid", "why_not",
                "ms"]


@dataclass
class MealRow:
    meal: str
    method: str
    status: str
    units: int | None
    separate_total: float | None     # the method goal by goal (None when a goal has no tree that runs)
    saving: float | None             # separate_total - units
    gap_units: int | None            # units - the proved meal optimum (valid trees only)
    valid: bool
    why_not: str
    ms: float

    def to_dict(self) -> dict:
        return asdict(self)


def compare_meal(ctx: Context, goal_ids: Sequence[int], methods: Sequence[str] = DEFAULT_MEAL_METHODS,
                 time_limit: float | None = None) -> list[MealRow]:
    """One row per method (``ilp:OBJECTIVE`` for the ILP with another objective; gaps are in units).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> [(r.method, r.units, r.gap_units, r.saving) for r in compare_meal(ctx, [goal, 2], ["h2", "ilp"])]
    [('h2', 2, 0, 1.0), ('ilp', 2, 0, 1.0)]
    """
    best = retrieve_meal(ctx, goal_ids, "ilp", time_limit=time_limit)
    optimum = best.n_units if best.status is Status.OPTIMAL else None
    name = " + ".join(g.label for g in best.goals)
    rows = []
    for m in methods:
        method, _, objective = m.partition(":")
        if method == "ilp":
            res = best if objective in ("", "units") else retrieve_meal(ctx, goal_ids, "ilp", objective=objective,
                                                                        time_limit=time_limit)
        else:
            res = retrieve_meal(ctx, goal_ids, method)
        has = res.status.has_tree
        valid = has and res.valid
        why = "" if valid else (res.validity[ctx.semantics.value].reason if has else res.message)
        total = res.separate_total
        rows.append(MealRow(name, m, res.status.value, res.n_units if has else None, total,
                            (total - res.n_units) if has and total is not None and objective in ("", "units") else
                            res.saving, (res.n_units - optimum) if valid and optimum is not None else None, valid, why,
                            round(res.seconds * 1e3, 3)))
    return rows


def format_meal(rows: Sequence[MealRow]) -> str:
    """A table: a line per method."""
    def cell(v) -> str:
        return "-" if v is None else ("yes" if v else "no") if isinstance(v, bool) else f"{v:g}" \
            if isinstance(v, float) else str(v)

    # why_not goes last in the text (CSV keeps MEAL_COLUMNS' order), unpadded and cut at a word as in
    # compare's table, the cut said once below the table
    head = [c for c in visible(MEAL_COLUMNS[1:]) if c != "why_not"] + ["why_not"]
    table = [head] + [[cell(getattr(r, c)) for c in head] for r in rows]
    widths = [max(len(t[i]) for t in table) for i in range(len(head) - 1)] + [0]
    lines = [f"meal: {rows[0].meal}" if rows else "meal: -",
             "units: the whole meal's tree; separate_total: the same method goal by goal; gap_units: above the proved "
             "meal optimum"]
    lines += ["  ".join(v.ljust(w) if w else cut(v, WHY_WIDTH) for v, w in zip(t, widths)).rstrip() for t in table]
    return "\n".join(lines + cut_note("why_not", [t[-1] for t in table[1:]]))
