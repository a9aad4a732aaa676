"""Exports of a universal FOON or of a task tree: official text, FOON JSON, GraphML, PDDL, DOT.

* ``official``: the official FOON text format with ids (:func:`~foon_opt.io.text.format_official`).
* ``foon-json``: the FOON_API JSON layout the lab's FOON_view reads
  (:func:`~foon_opt.io.jsonfmt.format_foon_api_json`).
* ``graphml``: objects and units as the nodes of a bipartite directed graph (:mod:`.graph`).
* ``pddl``: the query as a delete-free STRIPS task (:mod:`.pddl`).
* ``dot``: the Graphviz text of :mod:`foon_opt.present.render`.
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..errors import InputError, OutputError
from ..foon import Foon
from ..io.files import write_atomic
from ..io.jsonfmt import format_foon_api_json
from ..io.text import format_official
from ..present.render import tree_graph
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

__all__ = ["FORMATS", "export_texts", "write_export", "foon_graph", "format_graphml", "format_pddl",
           "action_name", "unit_of_action", "relevant_unit_ids", "plan_with_pyperplan"]


def export_texts(fmt: str, foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None,
                 goal: int | None = None, rates: Sequence[float] | None = None) -> dict[str, str]:
    """The text(s) of one export: ``{"": text}``, or ``{"domain": .., "problem": ..}`` for PDDL."""
    units = [foon.units[u] for u in (range(foon.n_units) if unit_ids is None else unit_ids)]
    if fmt == "official":
        return {"": format_official(units)}
    if fmt == "foon-json":
        return {"": format_foon_api_json(units, foon.sources if unit_ids is None else ())}
    if fmt == "graphml":
        return {"": format_graphml(foon, unit_ids, ctx, goal)}
    if fmt == "pddl":
        if ctx is None or goal is None:
            raise InputError("a PDDL problem needs a goal: give --goal LABEL")
        dom, prob = format_pddl(ctx, goal, unit_ids)
        return {"domain": dom, "problem": prob}
    if fmt == "dot":
        g = tree_graph(units, goal=foon.objects[goal] if goal is not None else None,
                       rates=rates, numbered=unit_ids is not None)
        return {"": g.to_dot()}
    raise InputError(f"unknown export format {fmt!r}; choose from {', '.join(FORMATS)}")


def write_export(texts: dict[str, str], fmt: str, target: str | Path, stem: str = "foon") -> list[Path]:
    """Write the texts of :func:`export_texts` atomically. ``target`` is a file, or an existing
    folder (or a name ending in ``/``) that gets ``<stem><suffix>`` (PDDL: ``domain.pddl`` and
    ``problem.pddl``). For PDDL and a file name, the problem goes beside it as ``<name>-problem.pddl``."""
    raw = str(target)                      # before Path() drops a trailing slash
    target = Path(raw)
    folder = target.is_dir() or raw.endswith(("/", "\\"))
    if folder and not target.exists():
        if not target.parent.is_dir():
            raise OutputError(f"folder {target.parent} does not exist; create it first")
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
