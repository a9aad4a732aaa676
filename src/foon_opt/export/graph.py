"""A FOON or a tree as a networkx graph, and as GraphML.

Objects and units are the nodes of a bipartite directed graph; GraphML cannot hold lists, so
states and ingredients are flattened to ``"a; b"`` strings.

GraphML is XML 1.0, which cannot hold NUL, ESC or most other control characters at all, and
whose readers turn a CR into a line feed. Rather than write a file no XML parser accepts, or
encode labels in a way other tools would show as escapes, :func:`format_graphml` refuses a
graph with such a label (naming the node) before anything is written; every other label
(TAB, line feed, quotes, ``<``, ``&``, any Unicode text) is escaped by the XML writer and
reads back the same.
"""
from __future__ import annotations

import re
from collections.abc import Sequence

from ..foon import Foon
from ..io.files import Unwritable

# Characters XML 1.0 cannot hold, and CR, which XML readers turn into a line feed.
_NOT_XML = re.compile("[^\t\n\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


class GraphMLError(Unwritable):
    """A label GraphML cannot hold; raised before anything is written (the caller names the file)."""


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


def check_xml_text(g) -> None:
    r"""Raise :class:`GraphMLError` naming the first node, edge or graph attribute of ``g`` that
    XML cannot hold as it is (see the module notes).

    >>> import networkx as nx
    >>> g = nx.DiGraph()
    >>> g.add_node("o1", label="egg\x1b[31m")
    >>> check_xml_text(g)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    foon_opt.export.graph.GraphMLError: cannot write node o1 ... holds '\x1b', which XML cannot hold ...
    """
    def bad(attrs: dict) -> tuple[str, str] | None:
        for key, value in attrs.items():
            if isinstance(value, str) and _NOT_XML.search(value):
                return key, value
        return None

    def fail(what: str, key: str, value: str) -> None:
        ch = _NOT_XML.search(value).group()
        raise GraphMLError(f"cannot write {what} as GraphML: its {key} {value[:80]!r} holds {ch!r}, which XML "
                           "cannot hold (or turns into a line feed); nothing was written (FOON JSON holds any "
                           "label: --format foon-json)")

    hit = bad(g.graph)
    if hit:
        fail("the graph", *hit)
    for node, attrs in g.nodes(data=True):
        hit = bad(attrs)
        if hit:
            fail(f"node {node} ({attrs.get('kind', '')} {attrs.get('label', '')[:60]!r})", *hit)
    for a, b, attrs in g.edges(data=True):
        hit = bad(attrs)
        if hit:
            fail(f"the edge {a} -> {b}", *hit)


def format_graphml(foon: Foon, unit_ids: Sequence[int] | None = None, ctx=None, goal: int | None = None,
                   who: Sequence[str] | None = None) -> str:
    """GraphML text of :func:`foon_graph`; a label XML cannot hold raises :class:`GraphMLError`.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> format_graphml(ctx.foon).count("<node ")
    7
    """
    import networkx as nx

    g = foon_graph(foon, unit_ids, ctx, goal, who)
    check_xml_text(g)
    return "\n".join(nx.generate_graphml(g)) + "\n"
