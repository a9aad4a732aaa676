"""Exports of a universal FOON or of a task tree: official text, FOON JSON, GraphML, PDDL, DOT.

* ``official``: the official FOON text format with ids (:func:`~foon_opt.io.text.format_official`).
* ``foon-json``: the FOON_API JSON layout the lab's FOON_view reads
  (:func:`~foon_opt.io.jsonwrite.format_foon_api_json`).
* ``graphml``: objects and units as the nodes of a bipartite directed graph (:mod:`.graph`).
* ``pddl``: the query as a delete-free STRIPS task (:mod:`.pddl`).
* ``dot``: the Graphviz text of :mod:`foon_opt.present.render`.
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError
from ..foon import Foon
from ..io.files import make_folder, write_atomic
from ..io.jsonwrite import format_foon_api_json
from ..io.foonfile import mark_goals
from ..io.text import format_official
from ..present.render import available_objects, foon_legend, tree_graph
from .graph import foon_graph, format_graphml
from .pddl import (
    action_name,
    format_pddl,
    plan_with_pyperplan,
    relevant_unit_ids,
    unit_of_action,
)

FORMATS = ("official", "foon-json", "graphml", "pddl", "dot")
SUFFIX = {"official": ".txt", "foon-json": ".json", "graphml": ".graphml", "pddl": ".pddl", "dot": ".dot"}

__all__ = ["FORMATS", "export_texts", "write_export", "who_header", "foon_graph", "format_graphml", "format_pddl",
           "action_name", "unit_of_action", "relevant_unit_ids", "plan_with_pyperplan"]


def who_header(who: Sequence[str], units: Sequence, comment: str = "#") -> str:
    """Comment lines saying who does each step of a tree (read back as a header, ignored by readers).

    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> print(who_header(["human"], [U((O.make("egg"),), "crack", (O.make("egg", ["cracked"]),))]), end="")
    # who does each step (foon_opt): 1 by the human, 0 by the robot
    #   step 1 crack: human
    """
    if not who:
        return ""
    n = sum(w == "human" for w in who)
    lines = [f"{comment} who does each step (foon_opt): {n} by the human, {len(who) - n} by the robot"]
    lines += [f"{comment}   step {i} {u.motion}: {w}" for i, (w, u) in enumerate(zip(who, units), 1)]
    return "\n".join(lines) + "\n"


def export_texts(fmt: str, foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None,
                 goal: int | None = None, rates: Sequence[float] | None = None,
                 who: Sequence[str] | None = None, tree: bool = False) -> dict[str, str]:
    """The text(s) of one export: ``{"": text}``, or ``{"domain": .., "problem": ..}`` for PDDL.
    ``who`` (one ``"robot"``/``"human"`` per unit of a tree) says who does each step: a comment
    header in official text and PDDL, a ``who`` attribute in GraphML, the motion node's title in
    DOT (FOON JSON has no place for it and is left as is). ``tree``: ``unit_ids`` are a task tree
    in execution order, whose DOT numbers the steps; otherwise (a FOON, or its part relevant to a
    goal, which has no order) motions are named with their FOON unit number (``#12 fill``), as in
    neighbourhood pictures, and every object is one node. With ``ctx``, DOT colours an object
    green only when the kitchen has it (or it is free under the semantics)."""
    units = [foon.units[u] for u in (range(foon.n_units) if unit_ids is None else unit_ids)]
    who = list(who) if who is not None and unit_ids is not None else None
    if fmt == "official":
        if tree and goal is not None:
            # a tree marks its own goal and no other recipe's, as retrieve's tree files do, so that
            # validate FILE picks the same object
            units = mark_goals(units, [foon.objects[goal]])
        # the whole FOON gives back the files' sources (their video URLs), as the official loader
        # reads them; a tree or a part does not claim them
        sources = [f"# Source:\t{u}" for u in foon.source_urls] if unit_ids is None else None
        return {"": (who_header(who, units) if who else "") + format_official(units, sources)}
    if fmt == "foon-json":
        return {"": format_foon_api_json(units, foon.source_urls if unit_ids is None else ())}
    if fmt == "graphml":
        return {"": format_graphml(foon, unit_ids, ctx, goal, who)}
    if fmt == "pddl":
        if ctx is None or goal is None:
            raise InputError("a PDDL problem needs a goal: give --goal LABEL")
        dom, prob = format_pddl(ctx, goal, unit_ids)
        return {"domain": (who_header(who, units, ";") if who else "") + dom, "problem": prob}
    if fmt == "dot":
        return {"": dot_text(foon, units, unit_ids, ctx, goal, rates, who, tree)}
    raise InputError(f"unknown export format {fmt!r}; choose from {', '.join(FORMATS)}")


def dot_text(foon: Foon, units: Sequence, unit_ids: Sequence[int] | None, ctx, goal: int | None,
             rates: Sequence[float] | None, who: Sequence[str] | None, tree: bool) -> str:
    """The DOT export (see :func:`export_texts`)."""
    numbered = tree and unit_ids is not None
    available = rules = None
    if ctx is not None:
        available = available_objects(units, ctx.kitchen, ctx.semantics, ctx.utensils)
        rules = ctx.rules
    g = tree_graph(units, goal=foon.objects[goal] if goal is not None else None, rates=rates, numbered=numbered,
                   notes=who, available=available, rules=rules if numbered else None)
    if not numbered:
        ids = range(foon.n_units) if unit_ids is None else unit_ids
        for node, u in zip((n for n in g.nodes if n.kind == "motion"), ids):
            node.title = f"#{u + 1} {node.title}"
        g.caption = foon_legend(g, available is not None)
    return g.to_dot()


def write_export(texts: dict[str, str], fmt: str, target: str | Path, stem: str = "foon") -> list[Path]:
    """Write the texts of :func:`export_texts` atomically. ``target`` is a file, or an existing
    folder (or a name ending in ``/``) that gets ``<stem><suffix>`` (PDDL: ``domain.pddl`` and
    ``problem.pddl``). For PDDL and a file name, the problem goes beside it as ``<name>-problem.pddl``."""
    raw = str(target)                      # before Path() drops a trailing slash
    target = Path(raw)
    folder = target.is_dir() or raw.endswith(("/", "\\"))
    if folder:
        make_folder(target, "-o")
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
