"""Graphviz pictures of task trees and FOON neighbourhoods, drawn as the paper's Fig. 1-2.

Object nodes are ellipses, motion nodes red boxes with the step number and the success
rate. Objects the tree starts from are green, objects a unit makes are blue, the goal is
blue with a double border; an object made by one unit and used by the next is drawn once.
An object a unit takes and gives back unchanged (a tool: ``knife``, ``spoon``) is drawn as
a small dashed node beside that one unit, so that tools do not tie the picture in knots.
Labels are compact: the object's label on one line, its states, ingredients and
container below in a smaller font.

The DOT text is built here without any dependency; pictures (SVG, PNG, PDF) come from the
``graphviz`` Python package and the ``dot`` binary, imported only when a picture is asked
for. When either is missing the DOT file is still written and the caller is told how to
finish the job.

>>> from foon_opt.retrieval.examples import tiny_context
>>> ctx, goal = tiny_context()
>>> g = tree_graph(ctx.foon.units[:2], goal=ctx.foon.objects[goal], rates=[0.3, 0.9])
>>> g.counts()
{'motions': 2, 'objects': 4, 'start': 2, 'made': 2, 'tools': 0, 'edges': 5}
"""
from __future__ import annotations

import html
import textwrap
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from ..io.files import write_atomic
from ..model import FunctionalUnit, ObjectNode
from ..semantics import Rules

# The paper's colours: green input objects, red motion nodes, blue output objects.
COLOURS = {
    "start": ("#c8e6c9", "#2e7d32"),      # fill, border: an object the tree starts from
    "made": ("#bbdefb", "#1565c0"),       # an object some unit of the drawing makes
    "byproduct": ("#e3f2fd", "#90a4ae"),  # made, but used by no unit of the drawing (and not the goal)
    "goal": ("#64b5f6", "#0d47a1"),
    "centre": ("#ffe082", "#ff8f00"),     # the object a neighbourhood is drawn around
    "tool": ("#e8f5e9", "#66bb6a"),       # taken and given back unchanged by one unit
    "motion": ("#ef9a9a", "#c62828"),
}
PICTURE_FORMATS = ("svg", "png", "pdf")
WRAP = 34          # characters per line of the small detail text


@dataclass
class Node:
    id: str
    kind: str                      # start | made | byproduct | goal | centre | tool | motion
    title: str
    detail: list[str] = field(default_factory=list)
    tooltip: str = ""


@dataclass
class Graph:
    """A drawing: nodes, edges and a caption; :meth:`to_dot` gives the Graphviz text."""

    nodes: list[Node] = field(default_factory=list)
    edges: list[tuple[str, str, str]] = field(default_factory=list)     # (tail, head, kind: in | out | tool)
    caption: str = ""
    rankdir: str = "TB"

    def counts(self) -> dict[str, int]:
        kinds = [n.kind for n in self.nodes]
        return {"motions": kinds.count("motion"),
                "objects": sum(k in ("start", "made", "byproduct", "goal", "centre") for k in kinds),
                "start": kinds.count("start"),
                "made": kinds.count("made") + kinds.count("byproduct") + kinds.count("goal"),
                "tools": kinds.count("tool"), "edges": len(self.edges)}

    def to_dot(self) -> str:
        out = ["digraph foon {",
               f'  graph [rankdir={self.rankdir}, nodesep=0.18, ranksep=0.32, fontname="Helvetica", '
               f'fontsize=12, labelloc=t, label={_html_caption(self.caption)}];',
               '  node [fontname="Helvetica", fontsize=11, style=filled, margin="0.06,0.03", height=0.3];',
               '  edge [color="#555555", arrowsize=0.6];']
        for n in self.nodes:
            fill, line = COLOURS[n.kind]
            attrs = {"label": _html_label(n), "fillcolor": f'"{fill}"', "color": f'"{line}"'}
            if n.tooltip:
                attrs["tooltip"] = '"' + n.tooltip.replace("\\", "\\\\").replace('"', '\\"') + '"'
            if n.kind == "motion":
                attrs.update(shape="box", style='"filled,rounded"', penwidth="1.5")
            elif n.kind == "tool":
                attrs.update(shape="ellipse", style='"filled,dashed"', fontsize="9")
            elif n.kind == "byproduct":
                attrs.update(shape="ellipse", fontcolor='"#607d8b"')
            else:
                attrs.update(shape="ellipse")
            if n.kind in ("goal", "centre"):
                attrs.update(peripheries="2", penwidth="2")
            out.append(f"  {n.id} [" + ", ".join(f"{k}={v}" for k, v in attrs.items()) + "];")
        for tail, head, kind in self.edges:
            if kind == "tool":
                out.append(f'  {tail} -> {head} [style=dashed, color="#66bb6a"];')
            else:
                out.append(f"  {tail} -> {head};")
        out.append("}")
        return "\n".join(out) + "\n"


def _esc(text: str) -> str:
    return html.escape(text, quote=False)


def _html_label(n: Node) -> str:
    head = f"<b>{_esc(n.title)}</b>" if n.kind == "motion" else _esc(n.title)
    if not n.detail:
        return f"<{head}>"
    size = 8 if n.kind == "tool" else 9
    small = "<br/>".join(_esc(line) for line in n.detail)
    return f'<{head}<br/><font point-size="{size}" color="#333333">{small}</font>>'


def _html_caption(text: str) -> str:
    return "<" + "<br/>".join(_esc(line) for line in text.split("\n")) + ">" if text else '""'


def object_detail(o: ObjectNode, max_lines: int = 2) -> list[str]:
    """The small lines under an object's label: states, ``{ingredients}``, ``in [container]``.

    Long ingredient lists are cut to ``max_lines`` lines (``+N more``); the full object is
    in the node's tooltip.

    >>> object_detail(ObjectNode.make("bowl", ["mixed"], list("abcdefghijklmnopqrstuvwxyz"), "fridge"))
    ['mixed; in [fridge]', '{a, b, c, d, e, f, g, h, +18 more}']
    """
    head = list(o.states) + ([f"in [{o.container}]"] if o.container else [])
    lines = textwrap.wrap("; ".join(head), WRAP, break_long_words=False) if head else []
    if o.ingredients:
        room = max(max_lines - len(lines), 1)
        items = list(o.ingredients)
        for n in range(len(items), 0, -1):
            more = f", +{len(items) - n} more" if n < len(items) else ""
            wrapped = textwrap.wrap("{" + ", ".join(items[:n]) + more + "}", WRAP, break_long_words=False)
            if len(wrapped) <= room:
                break
        lines += wrapped
    return lines


def _motion_node(nid: str, unit: FunctionalUnit, step: int | None, rate: float | None, note: str | None = None
                 ) -> Node:
    title = f"{step}. {unit.motion}" if step is not None else unit.motion
    title += f" ({note})" if note else ""        # e.g. who does the step
    return Node(nid, "motion", title, [f"{rate:.2f}"] if rate is not None else [], unit.describe())


def _draw(units: Sequence[FunctionalUnit], *, steps: Sequence[int | None], rates: Sequence[float | None],
          highlight: dict[ObjectNode, str], caption: str, rankdir: str,
          available: frozenset[ObjectNode] | set[ObjectNode] | None = None, sequential: bool = False,
          notes: Sequence[str | None] | None = None) -> Graph:
    """One node per object, a unit's unchanged in-out objects (and bare tools used several
    times) as tool nodes of their own.

    ``sequential`` (units in execution order): an object the tree starts from that a later
    unit makes again (``kettle (empty)``: in the kitchen, and left behind by ``pour``) is
    drawn twice, as a start node and as a made node, so no edge runs back up the tree. An
    input no earlier unit made that is not ``available`` joins its later producer's node, which
    shows a cycle or a unit waiting on its own output.
    """
    made = {o for u in units for o in u.outputs if o not in set(u.inputs)}
    uses: dict[ObjectNode, int] = {}
    for u in units:
        for o in set(u.inputs):
            uses[o] = uses.get(o, 0) + 1
    g = Graph(caption=caption, rankdir=rankdir)
    node_of: dict[ObjectNode, Node] = {}
    count = 0

    def new_node(o: ObjectNode, kind: str) -> Node:
        nonlocal count
        n = Node(f"o{count}", highlight.get(o) or kind, o.label, object_detail(o), o.describe())
        count += 1
        node_of[o] = n
        g.nodes.append(n)
        return n

    def source(o: ObjectNode) -> str:
        n = node_of.get(o)
        if n is None:
            later = sequential and o in made and available is not None and o not in available
            n = new_node(o, "made" if (o in made and (not sequential or later)) else "start")
        return n.id

    def target(o: ObjectNode) -> str:
        n = node_of.get(o)
        if n is None or (sequential and n.kind == "start"):
            n = new_node(o, "made")
        return n.id

    def tool(o: ObjectNode, kept: set[ObjectNode]) -> bool:
        """Drawn beside its unit: given back unchanged, or a bare tool (knife) several units take."""
        if o in made or o in highlight:
            return False
        return o in kept or (o.is_bare and uses.get(o, 0) > 1)

    for i, u in enumerate(units):
        m = f"m{i}"
        g.nodes.append(_motion_node(m, u, steps[i], rates[i], notes[i] if notes is not None else None))
        kept = set(u.inputs) & set(u.outputs)
        for j, o in enumerate(dict.fromkeys(u.inputs)):
            if tool(o, kept):
                t = f"t{i}_{j}"
                g.nodes.append(Node(t, "tool", o.label, object_detail(o), o.describe()))
                g.edges.append((t, m, "tool"))
            else:
                g.edges.append((source(o), m, "in"))
        for o in dict.fromkeys(u.outputs):
            if o not in kept:
                g.edges.append((m, target(o), "out"))
    consumed = {tail for tail, _, _ in g.edges}
    for n in g.nodes:
        if n.kind == "made" and n.id not in consumed:
            n.kind = "byproduct"
    return g


def tree_graph(units: Sequence[FunctionalUnit], goal: ObjectNode | None = None,
               rates: Sequence[float] | None = None, title: str = "", rankdir: str = "TB",
               numbered: bool = True, available: frozenset[ObjectNode] | set[ObjectNode] | None = None,
               notes: Sequence[str | None] | None = None) -> Graph:
    """A task tree as a :class:`Graph`; ``units`` in execution order (numbered steps), unless
    ``numbered=False`` (any set of units, e.g. a whole FOON: one node per object).
    ``available``: the kitchen and the objects free under the semantics; ``notes``: a word per
    unit shown after its motion (who does the step)."""
    units = list(units)
    highlight = {goal: "goal"} if goal is not None else {}
    legend = ("green: from the kitchen · dashed: tool · red: motion (step, success rate) · blue: made · "
              "pale: by-product · double border: goal")
    steps = list(range(1, len(units) + 1)) if numbered else [None] * len(units)
    return _draw(units, steps=steps, rates=list(rates) if rates is not None else [None] * len(units),
                 highlight=highlight, caption="\n".join(filter(None, [title, legend])), rankdir=rankdir,
                 available=available, sequential=numbered, notes=notes)


def available_objects(units: Iterable[FunctionalUnit], kitchen: Iterable[ObjectNode],
                      semantics="course") -> frozenset[ObjectNode]:
    """The kitchen plus the inputs of ``units`` that are free under ``semantics`` (bare tools, course)."""
    rules = Rules(semantics)
    return frozenset(kitchen) | {o for u in units for o in u.inputs if rules.is_free(o)}


@dataclass
class Neighbourhood:
    unit_ids: list[int]
    centres: list[int]
    truncated: int = 0          # units left out by max_units


def neighbourhood(foon, centres: Iterable[int], levels: int = 1, max_units: int = 60) -> Neighbourhood:
    """Units within ``levels`` steps of the centre objects: their producers and consumers,
    then the producers and consumers of those units' objects, and so on (breadth first,
    in FOON order; at most ``max_units``)."""
    if levels < 1:
        raise InputError("--levels must be at least 1")
    centres = list(dict.fromkeys(centres))
    chosen: dict[int, None] = {}
    frontier = list(centres)
    seen_objects = set(frontier)
    truncated = 0
    for _ in range(levels):
        nxt: list[int] = []
        for o in frontier:
            for u in sorted(set(foon.producers[o]) | set(foon.consumers[o])):
                if u in chosen:
                    continue
                if len(chosen) >= max_units:
                    truncated += 1
                    continue
                chosen[u] = None
                for x in foon.unit_inputs[u] + foon.unit_outputs[u]:
                    if x not in seen_objects:
                        seen_objects.add(x)
                        nxt.append(x)
        frontier = nxt
    return Neighbourhood(sorted(chosen), centres, truncated)


def neighbourhood_graph(foon, centres: Iterable[int], levels: int = 1, rates: Sequence[float] | None = None,
                        max_units: int = 60, rankdir: str = "LR") -> tuple[Graph, Neighbourhood]:
    """The producers and consumers of one object (or several) in a universal FOON, ``levels`` deep."""
    hood = neighbourhood(foon, centres, levels, max_units)
    units = [foon.units[u] for u in hood.unit_ids]
    highlight = {foon.objects[c]: "centre" for c in hood.centres}
    names = ", ".join(foon.objects[c].describe() for c in hood.centres[:3])
    if len(hood.centres) > 3:
        names += f" and {len(hood.centres) - 3} more"
    title = f"around {names}: {len(units)} units, {levels} level{'s' if levels != 1 else ''}"
    if hood.truncated:
        title += f" ({hood.truncated} more units left out; raise --max-units)"
    legend = ("yellow: centre · red: motion (FOON unit number, success rate) · blue: made by a drawn unit · "
              "green: made by none · dashed: tool · pale: used by none")
    g = _draw(units, steps=[None] * len(units),
              rates=[rates[u] for u in hood.unit_ids] if rates is not None else [None] * len(units),
              highlight=highlight, caption=title + "\n" + legend, rankdir=rankdir)
    for node, u in zip((n for n in g.nodes if n.kind == "motion"), hood.unit_ids):
        node.title = f"#{u + 1} {node.title}"
    return g, hood


# -- writing pictures ---------------------------------------------------------------------------

@dataclass
class RenderOutcome:
    path: Path                  # the file actually written
    format: str                 # svg | png | pdf | dot
    complete: bool              # False: a picture was asked for but only DOT could be written
    message: str = ""


def output_format(path: str | Path) -> str:
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix in ("dot", "gv"):
        return "dot"
    if suffix in PICTURE_FORMATS:
        return suffix
    raise InputError(f"cannot tell the picture format from {str(path)!r}; end the name with .svg, .png, .pdf or .dot")


def write_picture(dot: str, path: str | Path) -> RenderOutcome:
    """Write ``dot`` as the file ``path`` names (.svg, .png, .pdf or .dot).

    Without the ``graphviz`` package or the ``dot`` binary, the DOT text goes to
    ``path`` with the suffix ``.dot`` and the outcome says what to install.
    """
    path = Path(path)
    fmt = output_format(path)
    if fmt == "dot":
        write_atomic(path, dot)
        return RenderOutcome(path, "dot", True)
    fallback = path.with_suffix(".dot")
    try:
        import graphviz
    except ImportError:
        write_atomic(fallback, dot)
        return RenderOutcome(fallback, "dot", False,
                             f"the graphviz Python package is not installed (pip install 'foon-opt[render]'), "
                             f"so {path} was not drawn; wrote the DOT text to {fallback} instead")
    try:
        data = graphviz.Source(dot).pipe(format=fmt)
    except graphviz.ExecutableNotFound:
        write_atomic(fallback, dot)
        return RenderOutcome(fallback, "dot", False,
                             f"Graphviz's 'dot' program was not found on PATH, so {path} was not drawn; wrote the "
                             f"DOT text to {fallback} instead. Install Graphviz (apt-get install graphviz, brew install "
                             f"graphviz) and run: dot -T{fmt} {fallback} -o {path}")
    write_atomic(path, data)
    return RenderOutcome(path, fmt, True)
