"""A query as delete-free PDDL: one predicate per object, one action per unit.

``(have-oN)``: object ``N`` of the FOON is at hand. One action per unit whose preconditions
are the inputs it needs under the chosen semantics and whose add effects are its outputs; the
problem's ``:init`` holds the kitchen and the objects free under the semantics, its ``:goal``
the goal. Any optimal sequential plan of it is a fewest-units task tree.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from ..foon import Foon
from ..planning.bounds import relevant_units
from ..semantics import Semantics
from ..wording import counted


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "motion"


def _comment(text: str) -> str:
    """Free text for a ``;`` comment that cannot end it or carry structure: printable ASCII
    only, every other character written as a Python-style escape (``\\r``, ``\\x1b``,
    ``\\u00e9``), so no line break of any PDDL reader's definition (CR, LF, VT, FF, NEL,
    U+2028, ...) reaches the file, and the file is ASCII whatever encoding a planner assumes.

    >>> _comment("stir\\r:parameters () ; é")
    'stir\\\\r:parameters () ; \\\\xe9'
    """
    out = text.encode("ascii", "backslashreplace").decode("ascii")
    return _CONTROL.sub(lambda m: repr(m.group())[1:-1], out)


_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


def action_name(foon: Foon, u: int) -> str:
    """``u12-pick-and-place``: the FOON unit id (0-based, as ``(have-oN)`` and GraphML's ``uN``) and the motion."""
    return f"u{u}-{_slug(foon.units[u].motion_name)}"


def unit_of_action(name: str) -> int:
    """The FOON unit id of an action name written by :func:`format_pddl`."""
    m = re.match(r"\(?u(\d+)-", name.strip())
    if not m:
        raise ValueError(f"{name!r} is not an action of a foon_opt PDDL domain")
    return int(m.group(1))


def format_pddl(ctx, goal: int, unit_ids: Sequence[int] | None = None, domain_name: str = "foon"
                ) -> tuple[str, str]:
    """(domain, problem) PDDL text for reaching object ``goal`` with the units ``unit_ids``
    (default all) under the context's semantics. Units without outputs are left out (they can
    never help); a unit's own output never satisfies its own input, as in every retriever.

    No label can carry structure into the PDDL: names are ids and slugs (``u12-pick-and-place``,
    ``have-o3``), and labels appear only in comments, as printable ASCII (:func:`_comment`).
    """
    foon = ctx.foon
    domain_name = _slug(domain_name)
    sem: Semantics = ctx.semantics
    ids = [u for u in (range(foon.n_units) if unit_ids is None else unit_ids) if foon.unit_outputs[u]]
    needs = ctx.needs
    facts = sorted({o for u in ids for o in needs[u]} | {o for u in ids for o in foon.unit_outputs[u]} | {goal})
    d = [f"; {counted(foon.n_units if unit_ids is None else len(ids), 'FOON unit')} as a delete-free STRIPS domain "
         f"(written by foon_opt).",
         f"; Semantics: {sem.value}: preconditions are the inputs a unit needs under it.",
         "; (have-oN): object N of the FOON is at hand; nothing is ever deleted.",
         "; uN-MOTION: the action of unit id N. Ids count from 0, as in (have-oN) and GraphML's uN;",
         "; messages and recipes number units from 1, so unit id N is their unit N+1.",
         f"(define (domain {domain_name})",
         "  (:requirements :strips)",
         "  (:predicates"]
    d += [f"    (have-o{o})  ; {_comment(foon.objects[o].describe())}" for o in facts]
    d.append("  )")
    for u in ids:
        unit = foon.units[u]
        pre = " ".join(f"(have-o{o})" for o in needs[u])
        eff = " ".join(f"(have-o{o})" for o in foon.unit_outputs[u])
        # the name is the id (what unit_of_action reads back); the comment gives both numberings
        d.append(f"  (:action {action_name(foon, u)}  ; unit id {u} (unit {u + 1} numbered from 1): "
                 f"{_comment(unit.describe())}")
        d.append("    :parameters ()")
        d.append(f"    :precondition (and {pre})" if pre else "    :precondition (and)")   # pyperplan needs one
        d.append(f"    :effect (and {eff}))")
    d.append(")")
    wanted = set(facts)
    init = [o for o in range(foon.n_objects) if ctx.available_list[o] and o in wanted]
    p = [f"; Make {_comment(foon.objects[goal].describe())} from the kitchen ({sem.value} semantics).",
         f"(define (problem {domain_name}-o{goal})",
         f"  (:domain {domain_name})",
         "  (:init"]
    p += [f"    (have-o{o})  ; {_comment(foon.objects[o].describe())}" for o in init]
    p += ["  )", f"  (:goal (and (have-o{goal})))", ")"]
    return "\n".join(d) + "\n", "\n".join(p) + "\n"


def relevant_unit_ids(ctx, goal: int) -> list[int]:
    """The units the ILP keeps for ``goal``: forward reachable from the kitchen and backward
    relevant to the goal (empty when the goal is unreachable or already at hand)."""
    return [int(u) for u in relevant_units(ctx.problem(goal))]


def plan_with_pyperplan(domain: str, problem: str, search: str = "bfs") -> list[int] | None:
    """Solve PDDL text with pyperplan (an optional dependency); the FOON unit ids of the plan,
    in order, or ``None`` when pyperplan proves there is none. ``search``: ``bfs`` (breadth
    first: fewest actions) or ``astar`` (A* with the admissible h_max: also fewest actions)."""
    import tempfile

    from pyperplan import planner
    from pyperplan.heuristics.relaxation import hMaxHeuristic
    from pyperplan.search import astar_search, breadth_first_search

    with tempfile.TemporaryDirectory(prefix="foon-pddl-") as tmp:
        dom, prob = Path(tmp, "domain.pddl"), Path(tmp, "problem.pddl")
        dom.write_text(domain, encoding="utf-8")
        prob.write_text(problem, encoding="utf-8")
        task = planner._ground(planner._parse(str(dom), str(prob)))
    if search == "bfs":
        plan = breadth_first_search(task)
    elif search == "astar":
        plan = astar_search(task, hMaxHeuristic(task))
    else:
        raise ValueError(f"unknown search {search!r}; use 'bfs' or 'astar'")
    return None if plan is None else [unit_of_action(op.name) for op in plan]
