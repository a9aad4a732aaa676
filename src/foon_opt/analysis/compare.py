"""Cross-checking: every method, and task-tree files other programs wrote, against the proven optimum.

Each row is one (goal, method or tree file): units, reliability, total inputs, validity under
each semantics with the reason, the gap to the ILP's proven optimum, and the time. A tree
file is scored exactly as a retriever's tree is: the validator is the only judge.
"""
from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from pathlib import Path

from ..errors import InputError
from ..io.foonfile import read_parsed
from ..model import FunctionalUnit, ObjectNode
from ..retrieval import retrieve
from ..retrieval.context import Context
from ..retrieval.result import Status
from ..semantics import Semantics
from ..validate import validate

DEFAULT_METHODS = ("iddfs", "iddfs-full", "h1", "h2", "ilp:units", "ilp:reliability")


@dataclass
class Row:
    goal: str
    method: str
    status: str
    units: int | None
    reliability: float | None
    total_inputs: int | None
    valid_course: bool
    valid_strict: bool
    why_not: str
    gap_units: int | None           # units - proven fewest units
    gap_reliability: float | None   # proven best reliability / this reliability (>= 1)
    ms: float | None

    def to_dict(self) -> dict:
        return asdict(self)


def _score(ctx: Context, goal: ObjectNode, units: list[FunctionalUnit]) -> tuple:
    reps = {s: validate(units, ctx.kitchen, goal, s, ctx.utensils) for s in Semantics}
    rel = math.prod(ctx.profile.rate(u) for u in units) if units else 1.0
    main = reps[ctx.semantics]
    why = "" if main.valid else main.reason
    if main.valid and not reps[Semantics.STRICT].valid:
        why = "strict: " + reps[Semantics.STRICT].reason
    return reps[Semantics.COURSE].valid, reps[Semantics.STRICT].valid, rel, why


def _gaps(n: int, rel: float, valid: bool, opt_units: int | None, opt_rel: float | None):
    """Extra units over the fewest, and best reliability / this one; None for a tree that cannot run."""
    if not valid:
        return None, None
    gu = n - opt_units if opt_units is not None else None
    gr = (opt_rel / rel) if (opt_rel is not None and rel) else None
    return gu, gr


def tree_files(folder: str | Path, goals: list[ObjectNode]) -> dict[str, dict[str, Path]]:
    """Group the files of a folder by name prefix: ``output_IDDFS_greek salad.txt`` ->
    ``{"output_IDDFS": {"greek salad": path}}`` for the goals given."""
    labels = sorted({g.label for g in goals}, key=len, reverse=True)
    out: dict[str, dict[str, Path]] = {}
    for f in sorted(Path(folder).iterdir()):
        if not f.is_file():
            continue
        for label in labels:
            m = re.fullmatch(rf"(.*?)[_ -]?{re.escape(label)}\.\w+", f.name)
            if m:
                out.setdefault(m.group(1) or f.stem, {})[label] = f
                break
    return out


def pattern_files(spec: str, goals: list[ObjectNode]) -> tuple[str, dict[str, Path]]:
    """``NAME=PATH`` with ``{goal}`` in PATH: the name, and the file of each goal that has one.

    The goal's label replaces ``{goal}`` as it is (peer files are named after labels with
    blanks), but a label that would leave the pattern's folder (a path separator, ``..``, a
    NUL) is never substituted.
    """
    name, sep, pattern = spec.partition("=")
    if not sep or not name or not pattern:
        raise InputError(f"--tree expects NAME=PATH, got {spec!r}")
    found: dict[str, Path] = {}
    for g in goals:
        label = g.label
        if "{goal}" in pattern and (any(c in label for c in "/\\\0") or label.startswith(".")):
            continue
        path = Path(pattern.replace("{goal}", label))
        if path.is_file():
            found[label] = path
    if not found:
        raise InputError(f"--tree {spec}: no such file for any goal (use {{goal}} in PATH for several goals)")
    return name, found


def compare(ctx: Context, goals: list[ObjectNode], methods=DEFAULT_METHODS,
            trees: dict[str, dict[str, Path]] | None = None, time_limit: float | None = None) -> list[Row]:
    """One row per goal and method (``ilp:<objective>`` for the ILP), then per tree file."""
    rows: list[Row] = []
    for goal in goals:
        gid = ctx.foon.object_id[goal]
        best_units = retrieve(ctx, gid, "ilp", objective="units", time_limit=time_limit)
        best_rel = retrieve(ctx, gid, "ilp", objective="reliability", time_limit=time_limit)
        opt_units = best_units.n_units if best_units.status is Status.OPTIMAL else None
        opt_rel = best_rel.reliability if best_rel.status is Status.OPTIMAL else None

        for m in methods:
            name, _, objective = m.partition(":")
            if name == "ilp":
                res = best_units if objective in ("", "units") else (
                    best_rel if objective == "reliability" else
                    retrieve(ctx, gid, "ilp", objective=objective, time_limit=time_limit))
            else:
                res = retrieve(ctx, gid, name)
            has = res.status.has_tree
            vc, vs = res.validity["course"].valid, res.validity["strict"].valid
            main = res.validity[ctx.semantics.value]
            why = "" if main.valid else (main.reason or res.message)
            if main.valid and not vs:
                why = "strict: " + res.validity["strict"].reason
            gu, gr = _gaps(res.n_units, res.reliability, has and main.valid, opt_units, opt_rel)
            rows.append(Row(goal.label, m, res.status.value, res.n_units if has else None,
                            res.reliability if has else None, res.total_inputs if has else None,
                            vc and has, vs and has, why if has else res.message, gu, gr,
                            round(res.seconds * 1e3, 3)))
        for name, files in (trees or {}).items():
            path = files.get(goal.label)
            if path is None:
                continue
            units = read_parsed(path).units
            vc, vs, rel, why = _score(ctx, goal, units)
            valid = vc if ctx.semantics is Semantics.COURSE else vs
            gu, gr = _gaps(len(units), rel, valid, opt_units, opt_rel)
            rows.append(Row(goal.label, name, "file", len(units), rel, sum(len(u.inputs) for u in units),
                            vc, vs, why, gu, gr, None))
    return rows


COLUMNS = ["goal", "method", "status", "units", "reliability", "total_inputs", "valid_course", "valid_strict",
           "gap_units", "gap_reliability", "ms", "why_not"]


def format_table(rows: list[Row]) -> str:
    def cell(v) -> str:
        if v is None:
            return "-"
        if isinstance(v, bool):
            return "yes" if v else "no"
        if isinstance(v, float):
            return f"{v:.4g}"
        return str(v)

    table = [COLUMNS] + [[cell(getattr(r, c)) for c in COLUMNS] for r in rows]
    widths = [max(len(row[i]) for row in table[:]) if i < len(COLUMNS) - 1 else 0 for i in range(len(COLUMNS))]
    lines = []
    for row in table:
        lines.append("  ".join(v.ljust(w) if w else v[:100] for v, w in zip(row, widths)).rstrip())
    return "\n".join(lines)


def format_csv(rows: list[Row]) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for r in rows:
        w.writerow(["" if getattr(r, c) is None else getattr(r, c) for c in COLUMNS])
    return buf.getvalue()
