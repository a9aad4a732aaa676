"""Substitutes for what the kitchen lacks: a kitchen object stands in for a missing leaf, at a penalty.

A substitutes file has ``object<TAB>substitute<TAB>penalty`` lines: the object the tree needs
and the kitchen lacks, what may stand in for it, and the penalty of doing so (``#`` starts a
comment). Each side is a label (``olive oil``) or one object as the reports write it
(``olive oil (liquid; in [bottle])``). A label rule swaps the label wherever it occurs in the
missing object: as its label, an ingredient or its container, so ``olive oil -> vegetable
oil`` lets ``vegetable oil (liquid; in [bottle])`` stand in for ``olive oil (liquid; in
[bottle])`` and ``bowl (contains vegetable oil)`` for ``bowl (contains olive oil)``, and
``bowl -> mixing bowl`` lets ``salt (in [mixing bowl])`` stand in for ``salt (in [bowl])``.
An object rule pairs exactly those two objects. The stand-in must be in the kitchen (or free
under the semantics).

Each possible substitution is a pseudo-unit of the planning problem
(:meth:`~foon_opt.retrieval.extend.Extension.substitute`): its input is the stand-in, its
output the missing object (an object the kitchen lacks and no tree can make from it: a leaf
the kitchen should hold, or an object only such leaves lead to; the stand-in makes it a leaf of
the tree), its cost the penalty, added to the objective (a penalty of 1 weighs as much as one unit under ``units``).
The optimum is proved as any retrieval's; the tree is validated on the real FOON from the
kitchen plus the objects stood in for, and the report names every substitution used.

References
----------
D. Paulius, A. B. Jelodar and Y. Sun, "Functional object-oriented network: construction &
expansion", ICRA 2018; M. S. Sakib et al., approximate task tree retrieval, RA-L 2022
(objects replaced by similar ones).
"""
from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from ..errors import InputError, ParseError
from ..identity import INGREDIENTS, RELATION, StateLine
from ..io.profile import nonnegative, table_rows
from ..model import ObjectNode
from ..planning.bounds import forward_reachable
from ..planning.limits import Limits
from ..planning.plans import plan_cost
from ..planning.status import Status
from ..retrieval.context import Context
from ..retrieval.extend import Extension
from ..retrieval.ilp import claim, objective_costs, solution_stats
from ..retrieval.result import Result, finish, stood_in

__all__ = ["Rule", "Substitution", "SubstituteResult", "read_substitutes", "substitutions",
           "retrieve_with_substitutes", "substitute_text", "swap"]

WHAT = "a substitutes table: 'object<TAB>substitute<TAB>penalty' lines (labels, or objects as reports write them)"


@dataclass(frozen=True)
class Rule:
    """``substitute`` may stand in for ``missing`` at ``penalty`` (labels, or described objects)."""

    missing: str
    substitute: str
    penalty: float
    where: str = ""

    @property
    def exact(self) -> bool:
        return "(" in self.missing or "(" in self.substitute


@dataclass(frozen=True)
class Substitution:
    """One possible stand-in: ``have`` (in the kitchen; ``have_id`` None when no FOON unit
    mentions it) for the missing leaf ``missing_id``."""

    missing: ObjectNode
    missing_id: int
    have: ObjectNode
    have_id: int | None
    penalty: float
    rule: Rule

    def describe(self) -> str:
        return f"{self.have.describe()} for {self.missing.describe()} (penalty {self.penalty:g})"

    def to_dict(self) -> dict:
        return {"missing": self.missing.to_dict(), "substitute": self.have.to_dict(), "penalty": self.penalty,
                "rule": [self.rule.missing, self.rule.substitute]}


def read_substitutes(path) -> list[Rule]:
    """Read ``object<TAB>substitute<TAB>penalty`` lines (penalty >= 0).

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "subs.txt"
    >>> _ = f.write_text("# oils\\nolive oil\\tvegetable oil\\t1\\n")
    >>> read_substitutes(f)[0]
    Rule(missing='olive oil', substitute='vegetable oil', penalty=1.0, where='subs.txt:2')
    """
    p = str(path)
    rules = []
    for no, parts, line in table_rows(path, WHAT):
        if len(parts) != 3:
            raise ParseError(p, no, f"expected 'object<TAB>substitute<TAB>penalty', got {line[:60]!r}")
        penalty = nonnegative(parts[2], p, no, "penalty")
        if parts[0].lower() == parts[1].lower():
            raise ParseError(p, no, f"{parts[0]!r} cannot stand in for itself")
        rules.append(Rule(parts[0].lower(), parts[1].lower(), penalty, f"{Path(p).name}:{no}"))
    if not rules:
        raise ParseError(p, None, f"no substitutes found; expected {WHAT}")
    return rules


def as_rules(rules) -> list[Rule]:
    """Rules from :class:`Rule` objects or ``(missing, substitute, penalty)`` triples."""
    out = []
    for r in rules:
        if isinstance(r, Rule):
            out.append(r)
            continue
        try:
            a, b, p = r
            out.append(Rule(str(a).lower(), str(b).lower(), float(p), "<memory>"))
        except (TypeError, ValueError):
            raise InputError(f"a substitute is (object, substitute, penalty), got {r!r}") from None
        if not (out[-1].penalty >= 0 and math.isfinite(out[-1].penalty)):
            raise InputError(f"the penalty of {r!r} must be a finite number >= 0")
    return out


def swap(obj: ObjectNode, a: str, b: str) -> ObjectNode | None:
    """``obj`` with label ``a`` replaced by ``b`` wherever it occurs (label, ingredient, container,
    any related object); None when ``a`` does not occur.

    >>> swap(ObjectNode.make("salt", ["granulated"], container="bowl"), "bowl", "jar").describe()
    'salt (granulated; in [jar])'
    >>> swap(ObjectNode.make("bowl", ingredients=["olive oil"]), "olive oil", "vegetable oil").describe()
    'bowl (contains vegetable oil)'
    """
    hit = obj.label == a
    lines = []
    for line in obj.lines:
        if line.kind == RELATION and line.value == a:
            line, hit = StateLine(line.word, line.kind, b, line.sid), True
        elif line.kind == INGREDIENTS and any(s.strip() == a for s in line.value):
            line, hit = StateLine(line.word, line.kind, tuple(b if s.strip() == a else s for s in line.value),
                                  line.sid), True
        lines.append(line)
    return ObjectNode(b if obj.label == a else obj.label, lines, obj.identity) if hit else None


def missing_objects(ctx: Context) -> np.ndarray:
    """Object ids the kitchen lacks and no tree can make from it (forward reachability): what a
    stand-in may replace. An object some tree can make is never replaced, so a substitution fills
    a gap and never shortens a tree that already runs.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> missing_objects(tiny_context()[0]).tolist()
    []
    """
    reached, _ = forward_reachable(ctx.problem(0))
    return np.flatnonzero(~ctx.available & ~reached[: ctx.foon.n_objects])


def substitutions(ctx: Context, rules: Iterable[Rule], targets: Sequence[int] | None = None) -> list[Substitution]:
    """Every stand-in the rules allow for the missing objects (``targets``, default
    :func:`missing_objects`), in target order, then rule order."""
    rules = as_rules(rules)
    targets = missing_objects(ctx).tolist() if targets is None else list(targets)
    foon = ctx.foon
    by_text = {o.describe(): o for o in ctx.kitchen}
    at_hand = set(ctx.kitchen)
    out = []
    for x in targets:
        obj = foon.objects[x]
        for rule in rules:
            if rule.exact:
                if obj.describe() != rule.missing and not (obj.label == rule.missing and "(" in rule.substitute):
                    continue
                have = by_text.get(rule.substitute)
            else:
                have = swap(obj, rule.missing, rule.substitute)
            if have is None:
                continue
            hid = foon.object_id.get(have)
            if have not in at_hand and not (hid is not None and ctx.available[hid]):
                continue
            out.append(Substitution(obj, int(x), have, hid, rule.penalty, rule))
    return out


@dataclass(repr=False)
class SubstituteResult(Result):
    """A :class:`Result` whose tree may use stand-ins: ``used`` lists them, ``penalty`` is their
    sum, ``value`` the objective with the penalties; ``considered`` counts the possible ones."""

    used: list[Substitution] = field(default_factory=list)
    penalty: float = 0.0
    value: float | None = None
    considered: int = 0
    objective: str = "units"

    def __str__(self) -> str:
        return substitute_text(self)

    @property
    def stand_ins(self) -> dict[ObjectNode, ObjectNode]:
        """Missing object -> the kitchen object standing in for it, for every substitution used."""
        return {s.missing: s.have for s in self.used}

    def to_dict(self) -> dict:
        """The result's dict; a unit input a stand-in replaces is the stand-in, with the FOON's
        object under ``instead_of`` (``unit_ids`` and tree files keep the FOON's objects)."""
        d = super().to_dict()
        have = self.stand_ins
        for entry, u, here in zip(d["units"], self.units, stood_in(self.units, have)):
            entry["inputs"] = [dict(have[o].to_dict(), instead_of=o.to_dict()) if o in here else o.to_dict()
                               for o in u.inputs]
        d.update(substitutions=[s.to_dict() for s in self.used], penalty=self.penalty, value=self.value,
                 considered=self.considered, objective=self.objective)
        return d


def retrieve_with_substitutes(ctx: Context, goal: int, rules, *, objective: str = "units",
                              costs: dict[str, float] | None = None, limits: Limits | None = None,
                              time_limit: float | None = None, mip_gap: float | None = None,
                              backend: str = "highs", method: str = "ilp") -> SubstituteResult:
    """The best tree for ``goal`` when kitchen objects may stand in for missing leaves.

    Parameters
    ----------
    ctx : Context
    goal : int
    rules : sequence of Rule or (object, substitute, penalty)
        :func:`read_substitutes` reads them from a file.
    objective, costs
        What the tree minimises; every substitution used adds its penalty.
    limits, time_limit, mip_gap, backend
        As for the ILP retriever.

    Returns
    -------
    SubstituteResult
        ``optimal`` (proved), ``unreachable`` (proved: not even with every stand-in), or the
        solver's status; the tree validated from the kitchen plus the objects stood in for.

    Examples
    --------
    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> bare = Context(ctx.foon, frozenset({ObjectNode.make("egg", ["raw"]), ObjectNode.make("plate", ["empty"])}))
    >>> r = retrieve_with_substitutes(bare, goal, [("bowl", "plate", 0.5)])
    >>> r.status.value, r.n_units, r.value, [s.describe() for s in r.used]
    ('optimal', 2, 2.5, ['plate (empty) for bowl (empty) (penalty 0.5)'])
    """
    if method != "ilp":
        raise InputError("substitutes are pseudo-units of the exact model: use --method ilp")
    c1, c2 = objective_costs(ctx, objective, costs)
    ctx.prepare()
    t0 = time.perf_counter()
    subs = substitutions(ctx, rules)
    ext = Extension(ctx)
    for s in subs:
        ext.add("substitute", () if s.have_id is None else (s.have_id,), (s.missing_id,), s.penalty, s,
                s.describe())
    extended = ext.build(goal)
    sol = extended.solve(extended.vector(c1), extended.vector(c2, pseudo=0.0) if c2 is not None else None,
                         limits or Limits(time_limit, mip_gap), backend=backend)
    stats, timings = solution_stats(sol, objective + " + penalties")
    stats["substitutes_considered"] = len(subs)
    units, used = extended.split(sol.units)
    chosen = sorted((p.ref for p in used), key=lambda s: (s.missing.sort_key, s.have.sort_key))
    message = claim(sol, objective + " plus the penalties")
    if sol.status is Status.UNREACHABLE:
        why = extended.unreachability()
        names = "; ".join(ctx.foon.objects[b].describe() for b in why.blockers[:8])
        message = (f"proved: no tree even with the {len(subs)} possible substitutions"
                   + (f"; blocking objects nothing makes or stands in for: {names}" if names else ""))
    judge_ctx = Context(ctx.foon, ctx.kitchen | {s.missing for s in chosen}, ctx.profile, ctx.semantics,
                        ctx.utensils)
    base = finish(judge_ctx, "ilp+substitutes", goal, sol.status, units, time.perf_counter() - t0, stats,
                  message=message)
    res = SubstituteResult(**{f.name: getattr(base, f.name) for f in fields(Result)}, used=chosen,
                           penalty=float(sum(s.penalty for s in chosen)), considered=len(subs), objective=objective)
    if sol.status is Status.UNREACHABLE:
        res.blockers = [ctx.foon.objects[b] for b in extended.unreachability().blockers]
    if res.status.has_tree:
        res.value = plan_cost(c1, res.unit_ids) + res.penalty
        if not res.valid:   # a hard check, kept under python -O
            raise RuntimeError(f"internal error: the tree with substitutes for {res.goal.describe()} does not run "
                               "from the kitchen plus the stand-ins; please report it")
    res.timings = timings
    return res


def substitute_text(res: SubstituteResult, recipe=None) -> str:
    """The report: the retrieval's, with every substitution used (or that none was needed), and
    each step that consumes a stood-in-for object naming the stand-in."""
    from ..retrieval.result import result_text

    lines = result_text(res, recipe, res.stand_ins).split("\n")
    at = 3 + res.message.count("\n")
    extra = [f"stand-ins {len(res.used)} used of {res.considered} possible"
             + (f", penalty {res.penalty:g}; objective with penalties {res.value:g}" if res.value is not None else "")]
    extra += [f"  - use {s.have.describe()} for {s.missing.describe()} (penalty {s.penalty:g}; rule "
              f"{s.rule.missing} -> {s.rule.substitute}, {s.rule.where})" for s in res.used]
    return "\n".join(lines[:at] + extra + lines[at:])

