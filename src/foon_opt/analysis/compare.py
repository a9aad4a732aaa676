"""Cross-checking: every method, and task-tree files other programs wrote, against the proven optimum.

Each row is one (goal, method or tree file): units, reliability, total inputs, validity under
each semantics with the reason, the gap to the ILP's proven optimum, and the time. A tree
file is scored exactly as a retriever's tree is: the validator is the only judge.
"""
from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

from ..errors import FoonError
from ..io.files import reader_warning
from ..io.foonfile import read_parsed
from ..model import FunctionalUnit, ObjectNode
from ..retrieval import retrieve
from ..retrieval.context import Context
from ..retrieval.result import Status
from ..semantics import Semantics
from ..timing import visible
from ..validate import IssueKind, repeats_note, validate
from ..wording import WHY_WIDTH, counted, cut, cut_note
from .treefiles import check_tree_names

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


def why_not(reports, semantics: Semantics, message: str = "") -> str:
    """A row's ``why_not`` from its tree's validation ``reports`` (by semantics): why the tree
    cannot run under ``semantics`` (its first problem, else ``message``), or, when it runs there
    but not under strict semantics, why not under strict; and, beside it, one note for the units
    the tree lists again. Empty for a tree that runs under both and lists no unit twice.

    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> a, b, c = O.make("a"), O.make("b", ["cut"]), O.make("c", ["cut"])
    >>> cut, chop = U((a,), "cut", (b,)), U((a,), "chop", (c,))
    >>> reps = {s: validate([cut, chop, cut, chop], [a], c, s) for s in Semantics}
    >>> why_not(reps, Semantics.COURSE)
    'the tree repeats 2 listings, and counts each: unit 3 (cut) repeats unit 1, unit 4 (chop) repeats unit 2'
    """
    main, strict = reports[semantics], reports[Semantics.STRICT]
    if not main.valid:
        why = (main.reason or message) + _more(main)
    else:
        why = "" if strict.valid else "strict: " + strict.reason + _more(strict)
    # a unit listed twice counts twice (scored as written); the row says so, once, beside any reason
    return "; ".join(x for x in (why, repeats_note(main.remarks)) if x)


def _more(report) -> str:
    """How many problems of ``report`` its reason (the first) leaves out, as a note to append;
    the goal not made is the others' consequence, so only the problems that stop units count."""
    more = sum(p.kind is not IssueKind.GOAL_NOT_MADE for p in report.problems[1:])
    return f" (and {counted(more, 'more problem')}; foon-opt validate lists them)" if more else ""


def _score(ctx: Context, goal: ObjectNode, units: list[FunctionalUnit]) -> tuple:
    reps = {s: validate(units, ctx.kitchen, goal, s, ctx.utensils, ctx.foon) for s in Semantics}
    rel = math.prod(ctx.profile.rate(u) for u in units) if units else 1.0
    return reps[Semantics.COURSE].valid, reps[Semantics.STRICT].valid, rel, why_not(reps, ctx.semantics)


def reliability_ratio(best: float | None, rel: float | None) -> float | None:
    """Best reliability over this tree's (1 = as reliable as the best); None without both.

    >>> reliability_ratio(0.5, 0.25), reliability_ratio(0.3 * 0.7, 0.7 * 0.3), reliability_ratio(None, 0.5)
    (2.0, 1.0, None)
    """
    if best is None or not rel:
        return None
    ratio = best / rel
    # the same product taken in another order differs in its last bits (0.9999999999999996):
    # an equally reliable tree is at ratio 1, and never reads as beating the proved optimum
    return 1.0 if abs(ratio - 1.0) <= 1e-9 else ratio


def _gaps(n: int, rel: float, valid: bool, opt_units: int | None, opt_rel: float | None):
    """Extra units over the fewest, and best reliability / this one; None for a tree that cannot run."""
    if not valid:
        return None, None
    return (n - opt_units if opt_units is not None else None), reliability_ratio(opt_rel, rel)


def _result_row(goal: str, method: str, res, opt_units: int | None, opt_rel: float | None,
                semantics: Semantics) -> Row:
    """A retrieval's row: its tree's scores, validity and gaps to the proved optima given."""
    has = res.status.has_tree
    vc, vs = res.validity["course"].valid, res.validity["strict"].valid
    main = res.validity[semantics.value]
    why = why_not(res.validity, semantics, res.message)
    gu, gr = _gaps(res.n_units, res.reliability, has and main.valid, opt_units, opt_rel)
    return Row(goal, method, res.status.value, res.n_units if has else None, res.reliability if has else None,
               res.total_inputs if has else None, vc and has, vs and has, why if has else res.message, gu, gr,
               round(res.seconds * 1e3, 3))


def _file_row(ctx: Context, goal: ObjectNode, shown: str, name: str, path: Path, opt_units, opt_rel,
              warn: Callable[[str], None] | None) -> Row:
    """A tree file's row, scored as a retriever's tree is; a file that cannot be read gets a row
    that says why (the reader's message, file:line), and a warning."""
    try:
        units = read_parsed(path).units
    except FoonError as e:
        (warn or reader_warning)(f"{e} (tree file of {name} for {shown!r}: its row says it could not be read)")
        return Row(shown, name, UNREADABLE, None, None, None, False, False,
                   f"could not read the file: {e}", None, None, None)
    vc, vs, rel, why = _score(ctx, goal, units)
    valid = vc if ctx.semantics is Semantics.COURSE else vs
    gu, gr = _gaps(len(units), rel, valid, opt_units, opt_rel)
    return Row(shown, name, "file", len(units), rel, sum(len(u.inputs) for u in units), vc, vs, why, gu, gr,
               None)


def goal_names(ctx: Context, goals: list[ObjectNode]) -> list[str]:
    """A name per goal for the rows: its label, unless another goal has it too.

    Goals that share a label (foon-111 marks five omelettes) are named by their source file
    (``omelette [0063-plain_omelette_mahalo.txt]``), else by the whole object, else by the
    whole object and its id, whichever first tells them apart.
    """
    def source(g: ObjectNode) -> str | None:
        path = ctx.foon.goal_files.get(g)
        return Path(path).name if path else None

    share = Counter(g.label for g in goals)
    names = [g.label if share[g.label] == 1 else None for g in goals]
    for rule in (lambda g: source(g) and f"{g.label} [{source(g)}]", lambda g: g.describe(),
                 lambda g: f"{g.describe()} #{ctx.foon.object_id[g]}"):
        asked = [rule(g) if n is None else None for g, n in zip(goals, names)]
        count = Counter(a for a in asked if a)
        names = [n if n is not None else (a if a and count[a] == 1 else None) for n, a in zip(names, asked)]
    return [n or g.label for n, g in zip(names, goals)]     # the same goal given twice: its label


#: The status of a tree file's row when the file could not be read.
UNREADABLE = "unreadable"


def compare(ctx: Context, goals: list[ObjectNode], methods=DEFAULT_METHODS,
            trees: dict[str, dict[str, Path]] | None = None, time_limit: float | None = None,
            warn: Callable[[str], None] | None = None) -> list[Row]:
    """One row per goal and method (``ilp:<objective>`` for the ILP), then per tree file.

    A tree file that cannot be read (empty, malformed) gets a row with status ``unreadable``
    and the reader's message in ``why_not``, and a warning to ``warn`` (default: stderr); the
    other rows are made. A tree name that is also one of ``methods`` is refused.
    """
    methods = (methods,) if isinstance(methods, str) else tuple(methods)
    check_tree_names(trees or (), methods, "trees:")
    rows: list[Row] = []
    for goal, shown in zip(goals, goal_names(ctx, goals)):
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
            rows.append(_result_row(shown, m, res, opt_units, opt_rel, ctx.semantics))
        for name, files in (trees or {}).items():
            # by the goal's description (a folder retrieve wrote), else by its label (a peer's files)
            path = files.get(goal.describe(), files.get(goal.label))
            if path is not None:
                rows.append(_file_row(ctx, goal, shown, name, Path(path), opt_units, opt_rel, warn))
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

    columns = visible(COLUMNS)
    table = [columns] + [[cell(getattr(r, c)) for c in columns] for r in rows]
    widths = [max(len(row[i]) for row in table[:]) if i < len(columns) - 1 else 0 for i in range(len(columns))]
    # the last column (why_not) is unpadded and cut at a word, the cut said once below the table
    last = [row[-1] for row in table]
    lines = ["  ".join(v.ljust(w) if w else cut(v, WHY_WIDTH) for v, w in zip(row, widths)).rstrip() for row in table]
    return "\n".join(lines + cut_note(columns[-1], last[1:]))


def format_csv(rows: list[Row], columns: list[str] = COLUMNS) -> str:
    """Rows (of :func:`compare`, or of :func:`compare_variants` with ``VARIANT_COLUMNS``) as CSV."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    columns = visible(columns)
    w.writerow(columns)
    for r in rows:
        w.writerow(["" if getattr(r, c) is None else getattr(r, c) for c in columns])
    return buf.getvalue()


# -- recipe variants side by side --------------------------------------------------------------------

@dataclass
class VariantRow(Row):
    """One (variant, method) cell, or (``variant`` None) the variant a method picks for the pattern;
    ``goal`` is the variant's object. Gaps are against the proved optimum of the same variant
    (a pick's: of the whole pattern)."""

    pattern: str = ""
    variant: int | None = None      # 1-based match number; None: the method's pick over all matches
    valid: bool = False             # runs under the semantics of the comparison
    chosen: bool = False            # this method picks this variant


def _variant_row(pattern: str, number: int | None, goal: ObjectNode, method: str, res, opt_units, opt_rel,
                 chosen: bool, main: Semantics) -> VariantRow:
    row = _result_row(goal.describe(), method, res, opt_units, opt_rel, main)
    valid = res.status.has_tree and res.validity[main.value].valid
    return VariantRow(**asdict(row), pattern=pattern, variant=number, valid=valid, chosen=chosen)


def compare_variants(ctx: Context, what, avoid=None, methods=DEFAULT_METHODS,
                     time_limit: float | None = None) -> list[VariantRow]:
    """Every method on every variant of a pattern (or of the given goal ids), under the same
    avoidance: per variant its tree and its gap to that variant's proved optimum, then per
    method the variant it picks and the gap to the pattern's optimum (one model over all
    matches). Heuristics pick by fewest units, the ILP by its objective.

    >>> from foon_opt.goal_patterns import GoalPattern
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, _ = tiny_context()
    >>> rows = compare_variants(ctx, GoalPattern("bowl", with_=["egg"]), methods=["h2", "ilp"])
    >>> [(r.variant, r.method, r.units, r.gap_units, r.chosen) for r in rows]
    [(1, 'h2', 1, 0, True), (None, 'h2', 1, 0, True), (1, 'ilp', 1, 0, True), (None, 'ilp', 1, 0, True)]
    """
    from ..retrieval.variants import retrieve_variants

    def best(target, objective):
        return retrieve_variants(ctx, target, "ilp", avoid=avoid, objective=objective, time_limit=time_limit)

    def proved(res, units: bool):
        if res.status is not Status.OPTIMAL:
            return None
        return res.n_units if units else res.reliability

    whole = {o: best(what, o) for o in ("units", "reliability")}
    name = whole["units"].query
    avoid = whole["units"].avoid        # the pattern's own avoidance too: each variant alone obeys it
    variants = whole["units"].variants
    if not variants:
        return [_variant_row(name, None, whole["units"].goal, m, whole["units"], None, None, False, ctx.semantics)
                for m in methods]
    single = {(v.number, o): best([v.goal_id], o) for v in variants for o in ("units", "reliability")}
    rows: list[VariantRow] = []
    for m in methods:
        method, _, objective = m.partition(":")
        if method == "ilp":
            objective = objective or "units"
            pick = whole.get(objective) or best(what, objective)
            each = [single.get((v.number, objective)) or best([v.goal_id], objective) for v in variants]
        else:
            pick = retrieve_variants(ctx, what, method, avoid=avoid)
            each = pick.per_match
        for v, res in zip(variants, each):
            rows.append(_variant_row(name, v.number, v.goal, m, res, proved(single[(v.number, "units")], True),
                                     proved(single[(v.number, "reliability")], False), pick.chosen == v.number - 1,
                                     ctx.semantics))
        rows.append(_variant_row(name, None, pick.goal, m, pick, proved(whole["units"], True),
                                 proved(whole["reliability"], False), pick.chosen is not None, ctx.semantics))
    return rows


VARIANT_COLUMNS = ["pattern", "variant", "goal", "method", "status", "units", "reliability", "total_inputs",
                   "valid", "valid_course", "valid_strict", "gap_units", "gap_reliability", "chosen", "ms", "why_not"]


def format_variants(rows: list[VariantRow]) -> str:
    """Variants side by side: a line per variant, a column per method with its units (``*``: the
    variant the method picks, ``!``: the tree cannot run, ``-``: no tree), then each pick's gap."""
    if not rows:
        return ""
    methods = list(dict.fromkeys(r.method for r in rows))
    numbers = sorted({r.variant for r in rows if r.variant is not None})
    cells = {(r.variant, r.method): r for r in rows}

    def cell(r: VariantRow | None) -> str:
        if r is None or r.units is None:
            return "unreach." if r is not None and r.status == "unreachable" else "-"
        return f"{r.units}{'' if r.valid else '!'}{'*' if r.chosen else ''}"

    goals = {r.variant: r.goal for r in rows if r.variant is not None}
    number = {g: n for n, g in goals.items()}
    head = ["#"] + methods
    table = [head]
    for n in numbers:
        table.append([str(n)] + [cell(cells.get((n, m))) for m in methods])

    def pick(p: VariantRow | None) -> str:
        if p is None or p.units is None:
            return "-"
        gap = f" (+{p.gap_units})" if p.gap_units is not None else ""
        return f"#{number.get(p.goal, '?')}: {p.units}{'' if p.valid else '!'}{gap}"

    table.append(["pick"] + [pick(cells.get((None, m))) for m in methods])
    widths = [max(len(row[i]) for row in table) for i in range(len(head))]
    lines = [f"pattern: {rows[0].pattern}"] + [f"  #{n} {goals[n]}" for n in numbers]
    lines += ["units per variant and method (* the variant the method picks, ! cannot run, - no tree, unreach. "
              "proved unreachable); pick: the method's variant and units (+ units over the pattern's optimum)"]
    lines += ["  ".join(v.ljust(w) for v, w in zip(row, widths)).rstrip() for row in table]
    return "\n".join(lines)
