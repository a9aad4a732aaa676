"""Neighbourhoods: the producers and consumers of one object (or several) in a universal FOON.

Level 1 is every unit that makes or takes a centre object; level 2 adds the units that make
or take an object of those units, and so on. A FOON's hubs (``bowl (empty)``, ``spoon``)
would pull in hundreds of units at level 2, so within a level the units reached through the
most specific objects (fewest producers and consumers) come first, and at most
``max_units`` are drawn (:data:`MAX_UNITS` by default). What is left out is counted by the
object it would have been reached through and said in the picture's caption (and, by the
CLI, on stderr).

>>> from foon_opt.retrieval.examples import tiny_context
>>> ctx, goal = tiny_context()
>>> neighbourhood(ctx.foon, [goal], 1).unit_ids      # made by unit 1, made and taken by unit 2
[1, 2]
"""
from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from ..errors import InputError
from ..wording import counted
from .render import Graph, draw_units, foon_legend

MAX_UNITS = 12           # units drawn around an object by default (about a screen's worth)


@dataclass
class Neighbourhood:
    unit_ids: list[int]
    centres: list[int]
    truncated: int = 0          # units left out by max_units
    levels: int = 1
    left_out: list[tuple[int, int]] = field(default_factory=list)   # (object id reached through, units left out)

    def summary(self, foon, shown: int = 3) -> str:
        """What was left out, for people: ``12 more units within 2 levels left out (8 through bowl, ...)``."""
        if not self.truncated:
            return ""
        parts = [f"{n} through {foon.objects[o].describe()}" for o, n in self.left_out[:shown]]
        if len(self.left_out) > shown:
            rest = counted(len(self.left_out) - shown, "other object")
            parts.append(f"{sum(n for _, n in self.left_out[shown:])} through {rest}")
        return (f"{counted(self.truncated, 'more unit')} within {counted(self.levels, 'level')} "
                f"left out ({', '.join(parts)}); raise --max-units to draw them")


def neighbourhood(foon, centres: Iterable[int], levels: int = 1, max_units: int = MAX_UNITS) -> Neighbourhood:
    """Units within ``levels`` steps of the centre objects: their producers and consumers,
    then the producers and consumers of those units' objects, and so on; within a level the
    units reached through the objects with the fewest producers and consumers first, then in
    FOON order; at most ``max_units``."""
    if levels < 1:
        raise InputError("--levels must be at least 1")
    if max_units < 1:
        raise InputError("--max-units must be at least 1")
    centres = list(dict.fromkeys(centres))
    chosen: dict[int, None] = {}
    frontier = list(centres)
    seen_objects = set(frontier)
    left: dict[int, set[int]] = {}

    def degree(o: int) -> int:
        return len(foon.producers[o]) + len(foon.consumers[o])

    for _ in range(levels):
        reach: dict[int, tuple[int, int]] = {}         # unit -> (degree, object) it is reached through first
        for o in frontier:
            for u in set(foon.producers[o]) | set(foon.consumers[o]):
                if u not in chosen:
                    reach[u] = min(reach.get(u, (degree(o), o)), (degree(o), o))
        nxt: list[int] = []
        for u in sorted(reach, key=lambda u: (reach[u], u)):
            if len(chosen) >= max_units:
                left.setdefault(reach[u][1], set()).add(u)
                continue
            chosen[u] = None
            for x in foon.unit_inputs[u] + foon.unit_outputs[u]:
                if x not in seen_objects:
                    seen_objects.add(x)
                    nxt.append(x)
        frontier = nxt
    counted = sorted(((o, len(us)) for o, us in left.items()), key=lambda p: (-p[1], p[0]))
    total = len(set().union(*left.values())) if left else 0
    return Neighbourhood(sorted(chosen), centres, total, levels, counted)


def neighbourhood_graph(foon, centres: Iterable[int], levels: int = 1, rates: Sequence[float] | None = None,
                        max_units: int = MAX_UNITS, rankdir: str | None = None, layout: str = "auto"
                        ) -> tuple[Graph, Neighbourhood]:
    """The producers and consumers of one object (or several) in a universal FOON, ``levels`` deep.

    Drawn left to right; when that picture is wider than a 1600 px screen (``layout="auto"``),
    its connected parts are drawn top-down as panels packed in rows (``rankdir`` given: the
    panels keep it too; ``layout="plain"``: never panels, ``"panels"``: always)."""
    hood = neighbourhood(foon, centres, levels, max_units)
    units = [foon.units[u] for u in hood.unit_ids]
    highlight = {foon.objects[c]: "centre" for c in hood.centres}
    names = ", ".join(foon.objects[c].describe() for c in hood.centres[:3])
    if len(hood.centres) > 3:
        names += f" and {len(hood.centres) - 3} more"
    title = f"around {names}: {counted(len(units), 'unit')}, {counted(levels, 'level')}"
    g = draw_units(units, steps=[None] * len(units),
                   rates=[rates[u] for u in hood.unit_ids] if rates is not None else [None] * len(units),
                   highlight=highlight, caption="", rankdir=rankdir or "LR")
    # the legend of any drawing of FOON units in no order, the centre first
    legend = "yellow: centre · " + foon_legend(g, kitchen=False)
    g.caption = "\n".join(filter(None, [title, hood.summary(foon), legend]))
    g.compact, g.layout, g.panel_rankdir = True, layout, "" if rankdir else "TB"
    for node, u in zip((n for n in g.nodes if n.kind == "motion"), hood.unit_ids):
        node.title = f"#{u + 1} {node.title}"
    return g, hood
