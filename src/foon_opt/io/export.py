"""Exports of a universal FOON or of a task tree: official text, FOON JSON, GraphML, PDDL, DOT.

* ``official``: the official FOON text format with ids (:func:`~foon_opt.io.text.format_official`).
* ``foon-json``: the FOON_API JSON layout the lab's FOON_view reads
  (:func:`~foon_opt.io.jsonfmt.format_foon_api_json`).
* ``graphml``: objects and units as the nodes of a bipartite directed graph (networkx);
  GraphML cannot hold lists, so states and ingredients are flattened to ``"a; b"`` strings.
* ``pddl``: the query as a delete-free STRIPS task. One predicate per object id,
  ``(have-oN)``; one action per unit whose preconditions are the inputs it needs under
  the chosen semantics and whose add effects are its outputs; the problem's ``:init``
  holds the kitchen and the objects free under the semantics, its ``:goal`` the goal.
  Any optimal sequential plan of it is a fewest-units task tree.
* ``dot``: the Graphviz text of :mod:`foon_opt.render`.
"""
from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from ..foon import Foon
from ..semantics import Semantics

FORMATS = ("official", "foon-json", "graphml", "pddl", "dot")
SUFFIX = {"official": ".txt", "foon-json": ".json", "graphml": ".graphml", "pddl": ".pddl", "dot": ".dot"}


def _ids(foon: Foon, unit_ids: Sequence[int] | None) -> list[int]:
    return list(range(foon.n_units)) if unit_ids is None else list(unit_ids)


# -- GraphML -------------------------------------------------------------------------------------

def foon_graph(foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None, goal: int | None = None):
    """A networkx DiGraph: object nodes ``oN`` and unit nodes ``uN`` (FOON ids), edges object -> unit
    (``role="input"``) and unit -> object (``role="output"``). Every attribute is a string, number or
    bool. With ``ctx`` (a :class:`~foon_opt.retrieval.context.Context`) units get their success
    rate, objects whether they are available at the start, input edges whether the unit needs them.
    """
    import networkx as nx

    ids = _ids(foon, unit_ids)
    g = nx.DiGraph(name="foon", semantics=ctx.semantics.value if ctx is not None else "")
    needs = ctx.needs if ctx is not None else None
    avail = ctx.available_list if ctx is not None else None

    def add_object(o: int) -> str:
        key = f"o{o}"
        if key not in g:
            obj = foon.objects[o]
            attrs = {"kind": "object", "object_id": o, "label": obj.label, "states": "; ".join(obj.states),
                     "ingredients": "; ".join(obj.ingredients), "container": obj.container or "",
                     "description": obj.describe(), "goal": o == goal}
            if avail is not None:
                attrs["available"] = bool(avail[o])
            g.add_node(key, **attrs)
        return key

    for step, u in enumerate(ids, 1):
        unit = foon.units[u]
        attrs = {"kind": "unit", "unit_id": u, "motion": unit.motion, "label": unit.motion,
                 "description": unit.describe(), "source": unit.source or ""}
        if unit_ids is not None:
            attrs["step"] = step
        if ctx is not None:
            attrs["success_rate"] = float(ctx.rates[u])
        g.add_node(f"u{u}", **attrs)
        for o in foon.unit_inputs[u]:
            edge = {"role": "input"}
            if needs is not None:
                edge["needed"] = o in needs[u]
            g.add_edge(add_object(o), f"u{u}", **edge)
        for o in foon.unit_outputs[u]:
            g.add_edge(f"u{u}", add_object(o), role="output")
    if goal is not None:
        add_object(goal)
    return g


def format_graphml(foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None, goal: int | None = None) -> str:
    import networkx as nx

    return "\n".join(nx.generate_graphml(foon_graph(foon, unit_ids, ctx, goal))) + "\n"


# -- PDDL ----------------------------------------------------------------------------------------

def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "motion"


def _comment(text: str) -> str:
    return text.replace("\n", " ")


def action_name(foon: Foon, u: int) -> str:
    """``u12-pick-and-place``: the FOON unit id and the motion."""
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
    """
    foon = ctx.foon
    sem: Semantics = ctx.semantics
    ids = [u for u in _ids(foon, unit_ids) if foon.unit_outputs[u]]
    needs = ctx.needs
    facts = sorted({o for u in ids for o in needs[u]} | {o for u in ids for o in foon.unit_outputs[u]} | {goal})
    d = [f"; {foon.n_units if unit_ids is None else len(ids)} FOON units as a delete-free STRIPS domain "
         f"(written by foon_opt).",
         f"; Semantics: {sem.value}: preconditions are the inputs a unit needs under it.",
         "; (have-oN): object N of the FOON is at hand; nothing is ever deleted.",
         f"(define (domain {domain_name})",
         "  (:requirements :strips)",
         "  (:predicates"]
    d += [f"    (have-o{o})  ; {_comment(foon.objects[o].describe())}" for o in facts]
    d.append("  )")
    for u in ids:
        unit = foon.units[u]
        pre = " ".join(f"(have-o{o})" for o in needs[u])
        eff = " ".join(f"(have-o{o})" for o in foon.unit_outputs[u])
        d.append(f"  (:action {action_name(foon, u)}  ; unit {u + 1}: {_comment(unit.describe())}")
        d.append("    :parameters ()")
        if pre:
            d.append(f"    :precondition (and {pre})")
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
    from ..retrieval.bounds import relevant_units
    from ..retrieval.ilp import planning_problem

    return [int(u) for u in relevant_units(planning_problem(ctx, goal))]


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


# -- one entry point for the command line -------------------------------------------------------

def export_texts(fmt: str, foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None,
                 goal: int | None = None, rates: Sequence[float] | None = None) -> dict[str, str]:
    """The text(s) of one export: ``{"": text}``, or ``{"domain": .., "problem": ..}`` for PDDL."""
    from .jsonfmt import format_foon_api_json
    from .text import format_official

    units = [foon.units[u] for u in _ids(foon, unit_ids)]
    if fmt == "official":
        return {"": format_official(units)}
    if fmt == "foon-json":
        return {"": format_foon_api_json(units, foon.sources if unit_ids is None else ())}
    if fmt == "graphml":
        return {"": format_graphml(foon, unit_ids, ctx, goal)}
    if fmt == "pddl":
        if ctx is None or goal is None:
            raise ValueError("a PDDL problem needs a goal: give --goal LABEL")
        dom, prob = format_pddl(ctx, goal, unit_ids)
        return {"domain": dom, "problem": prob}
    if fmt == "dot":
        from ..render import tree_graph

        g = tree_graph(units, goal=foon.objects[goal] if goal is not None else None,
                       rates=rates, numbered=unit_ids is not None)
        return {"": g.to_dot()}
    raise ValueError(f"unknown export format {fmt!r}; choose from {', '.join(FORMATS)}")


def write_export(texts: dict[str, str], fmt: str, target: str | Path, stem: str = "foon") -> list[Path]:
    """Write the texts of :func:`export_texts` atomically. ``target`` is a file, or an existing
    folder (or a name ending in ``/``) that gets ``<stem><suffix>`` (PDDL: ``domain.pddl`` and
    ``problem.pddl``). For PDDL and a file name, the problem goes beside it as ``<name>-problem.pddl``."""
    from ._atomic import write_atomic

    raw = str(target)                      # before Path() drops a trailing slash
    target = Path(raw)
    folder = target.is_dir() or raw.endswith(("/", "\\"))
    if folder and not target.exists():
        if not target.parent.is_dir():
            raise FileNotFoundError(f"folder {target.parent} does not exist; create it first")
        target.mkdir()
    written: list[Path] = []
    for part, text in texts.items():
        if folder:
            path = target / (f"{part}.pddl" if part else f"{stem}{SUFFIX[fmt]}")
        elif part == "problem":
            path = target.with_name(f"{target.stem}-problem{target.suffix or '.pddl'}")
        else:
            path = target
        write_atomic(path, text)
        written.append(path)
    return written
