"""Rows of panels in a drawing that runs left to right (``rankdir`` LR or RL).

Top-down panels are packed in rows by an invisible anchor above each row (:mod:`~foon_opt.present.panels`).
Left to right, Graphviz's ranks run across, so that anchor would stack a row's panels one under the
other: here each panel of a row is tied to the one before it by one invisible edge, from the
before's last node to its own first, and the rows are packed one under the other. A row is as wide
as the widest panel (a 5-unit trunk is about 2,600 px left to right), so that narrow panels share it.

>>> from foon_opt.present.layout import Node
>>> nodes = [Node("a", "start", "a"), Node("m0", "motion", "1. cut"), Node("b", "made", "b")]
>>> ends(nodes, [("a", "m0", "in"), ("m0", "b", "out")], set())
('a', 'b')
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

from .layout import HORIZONTAL, ROW_WIDTH, Node

RANKSEP = 18          # points between ranks in panels (ranksep=0.25 in the header)


def row_budget(widths: Sequence[float], rankdir: str = "TB") -> float:
    """The width of a row of panels: :data:`ROW_WIDTH`; left to right as wide as the widest panel.

    >>> row_budget([700, 2600, 900], "LR"), row_budget([700, 2600, 900], "TB")
    (2600, 1500)
    """
    return max([ROW_WIDTH, *widths]) if rankdir in HORIZONTAL else ROW_WIDTH


def longest(pairs: Sequence[tuple[str, str]], seeds: Sequence[str], most: int) -> dict[str, int]:
    """The most pairs on a path from a seed to each node it reaches (``a -> b`` for each pair),
    capped at ``most``, so that a cycle (a tree that cannot run) ends it.

    >>> longest([("a", "b"), ("b", "c"), ("a", "c")], ["a"], 9)
    {'a': 0, 'b': 1, 'c': 2}
    """
    far = dict.fromkeys(seeds, 0)
    for _ in range(most + 1):
        grown = False
        for a, b in pairs:
            if a in far and far.get(b, -1) < far[a] + 1 <= most:
                far[b], grown = far[a] + 1, True
        if not grown:
            break
    return far


def ends(nodes: Sequence[Node], edges, heavy: set[tuple[str, str]]) -> tuple[str, str]:
    """A panel's first and last node left to right, on its main line where it can: the node farthest
    up from its last unit (one with a ``heavy`` edge first, then the first in the panel's order),
    and the last unit's first output that a unit takes (else its first output)."""
    motions = [n.id for n in nodes if n.kind == "motion"]
    last = motions[-1] if motions else nodes[-1].id
    up = longest([(b, a) for a, b, _ in edges], [last], len(nodes))
    main = {a for a, _ in heavy}
    order = {n.id: i for i, n in enumerate(nodes)}
    first = max(order, key=lambda x: (up.get(x, -1), x in main, -order[x]))
    kinds = {n.id: n.kind for n in nodes}
    outs = [b for a, b, _ in edges if a == last]
    return first, next((b for b in outs if kinds[b] != "byproduct"), outs[0] if outs else last)


def chain_lines(panels: Sequence, rows: Sequence[Sequence[int]], heavy: set[tuple[str, str]]) -> list[str]:
    """The invisible edges that make each row one component, its panels one after the other.

    One rank on from the last node of a panel to the first of the next: dot keeps an edge between
    clusters only as a pull, an edge across ranks of a panel runs outside it and pushes it up or
    down, and edges to every first node would drag kitchen inputs away from the units taking
    them. The pull (weight 8) draws the main lines of a row level."""
    out = []
    for row in rows:
        for a, b in zip(row, row[1:]):
            tail = ends(panels[a].nodes, panels[a].edges, heavy)[1]
            head = ends(panels[b].nodes, panels[b].edges, heavy)[0]
            out.append(f"  {tail} -> {head} [style=invis, weight=8];")
    return out


def across(nodes: Sequence[Node], edges, width: Callable[[Node], float]) -> float:
    """An estimate of a drawing's width in points left to right: its ranks side by side, each as
    wide as its widest node (``width``)."""
    rank = longest([(a, b) for a, b, _ in edges], [n.id for n in nodes], len(nodes))
    widest: dict[int, float] = {}
    for n in nodes:
        widest[rank[n.id]] = max(widest.get(rank[n.id], 0.0), width(n))
    return sum(widest.values()) + RANKSEP * max(len(widest) - 1, 0)
