"""A FOON or a tree as a networkx graph, and as GraphML.

Objects and units are the nodes of a bipartite directed graph; GraphML cannot hold lists, so
states and ingredients are flattened to ``"a; b"`` strings.
"""
from __future__ import annotations

from collections.abc import Sequence

from ..foon import Foon


def foon_graph(foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None, goal: int | None = None,
               who: Sequence[str] | None = None):
    """A networkx DiGraph: object nodes ``oN`` and unit nodes ``uN`` (FOON ids), edges object -> unit
    (``role="input"``) and unit -> object (``role="output"``). Every attribute is a string, number or
    bool. With ``ctx`` (a :class:`~foon_opt.retrieval.context.Context`) units get their success
    rate, objects whether they are available at the start, input edges whether the unit needs them;
    with ``who`` (one per unit of ``unit_ids``) units say who does them.
    """
    import networkx as nx

    ids = list(range(foon.n_units)) if unit_ids is None else list(unit_ids)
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
        if who is not None:
            attrs["who"] = who[step - 1]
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


def format_graphml(foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None, goal: int | None = None,
                   who: Sequence[str] | None = None) -> str:
    import networkx as nx

    return "\n".join(nx.generate_graphml(foon_graph(foon, unit_ids, ctx, goal, who))) + "\n"
