"""How a drawing becomes DOT text: node styles, and the two layouts.

*plain* (small trees, neighbourhoods, whole FOONs): one Graphviz ``dot`` graph, every edge
drawn, as the paper's Fig. 1-2.

*panels* (large task trees): the tree is cut into sub-dishes. Each unit's *parent* is the
first later unit that takes one of its outputs, which makes the tree an in-tree; its trunk
(from the goal, following the largest sub-tree, up to the last unit where branches meet) is
the goal's panel, and each branch off it is a panel of its own, named after what it makes
most (``tomato``), recursively while a branch has more than :data:`PANEL_UNITS` units. A
panel draws its units with real edges; an input made in another panel, or far up the same
panel, is listed in a blue *from earlier steps* box under its step number, and the object
where it is made says where it goes (``to step 22``). Panels are packed into rows at most
:data:`ROW_WIDTH` pixels wide (widths estimated from the label lengths), in the order they
finish, the goal's panel last: a 35-unit tree reads at 1600 px screen width.
Left to right (``rankdir`` LR or RL) the rows are built as :mod:`~foon_opt.present.rows` says.

Only this module writes node and edge attributes; every text goes through
:mod:`~foon_opt.present.dottext`.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from ..errors import InputError
from .dottext import CAPTION_CHARS, dot_string, html_text

# The paper's colours: green input objects, red motion nodes, blue output objects.
COLOURS = {
    "start": ("#c8e6c9", "#2e7d32"),      # fill, border: an object the tree starts from
    "made": ("#bbdefb", "#1565c0"),       # an object some unit of the drawing makes
    "byproduct": ("#e3f2fd", "#90a4ae"),  # made, but used by no unit of the drawing (and not the goal)
    "goal": ("#64b5f6", "#0d47a1"),
    "on_hand": ("#c8e6c9", "#2e7d32"),    # the goal of a tree of no units: in the kitchen already (double border)
    "centre": ("#ffe082", "#ff8f00"),     # the object a neighbourhood is drawn around
    "tool": ("#e8f5e9", "#66bb6a"),       # taken and given back unchanged by one unit
    "paired": ("#f5f5f5", "#9e9e9e"),     # an input the semantics does not need (a utensil paired with its content)
    "motion": ("#ef9a9a", "#c62828"),
    "link": ("#e3f2fd", "#1565c0"),       # panels: inputs made in another panel or far up this one
    "kitchen": ("#c8e6c9", "#2e7d32"),    # panels: the many kitchen inputs of one unit, in one box
    "onward": ("#bbdefb", "#1565c0"),     # panels: the many outputs of one unit used only elsewhere, in one box
    "absent": ("#ffffff", "#757575"),     # a FOON drawing: neither in the kitchen nor made by a drawn unit
    "missing": ("#ffffff", "#b71c1c"),    # an input neither in the kitchen nor made by the tree
    "alert": ("#c62828", "#7f0000"),      # a unit that cannot run (cycle, needs its own output, missing input)
}
ALERT_TEXT = "#b71c1c"
PANEL_UNITS = 9          # a branch with more units is cut into panels of its own
TRUNK_UNITS = 12         # the goal's panel holds at most this many units of its trunk (longer: wrapped)
ROW_WIDTH = 1500         # pixels per row of panels (a 1600 px screen, with margins)
SMALL = 1                # a branch of this many units stays in the panel it feeds
NEAR = 2                 # an input made at most this many levels up the same panel keeps its edge
#: what a green (start) node of a tree means, and the title of a box of many of them
KITCHEN = "from the kitchen"
BOXED = 4                # panels: more kitchen inputs (or outputs for later panels) of one unit go in one box
LAYOUTS = ("auto", "plain", "panels")
RANKDIRS = ("TB", "LR", "BT", "RL")
HORIZONTAL = ("LR", "RL")   # directions whose ranks run across: rows of panels are built otherwise
BOXES = ("link", "kitchen", "onward")   # nodes that list several objects, one a row
SIDE = ("tool", "paired")               # small nodes beside their one unit (and their edges)


def check_drawing(layout: str, rankdir: str) -> None:
    """``layout`` and ``rankdir`` are ones a picture is drawn with, else an :class:`InputError` naming them
    (checked when a picture is asked for, not when it is first shown)."""
    if layout not in LAYOUTS:
        raise InputError(f"unknown layout {layout!r}; choose from {', '.join(LAYOUTS)}")
    if rankdir not in RANKDIRS:
        raise InputError(f"unknown rankdir {rankdir!r}; choose from {', '.join(RANKDIRS)}")


@dataclass
class Node:
    id: str
    kind: str                      # start | made | byproduct | goal | on_hand | centre | tool | paired | motion | link | missing
    title: str
    detail: list[str] = field(default_factory=list)
    tooltip: str = ""
    obj: object = None             # the ObjectNode drawn (None for motions and links)
    alert: str = ""                # why this unit cannot run, or why this input is missing (drawn in red)
    note: str = ""                 # one small line (panels: where a made object goes)
    rows: list[tuple[str, str]] = field(default_factory=list)     # boxes: (object text, "step N" or a note)


@dataclass
class Tree:
    """The drawing's units as an in-tree: each unit's parent is the first later unit taking its output."""

    motions: list[str]
    index: dict[str, int]
    parent: dict[str, str | None]
    children: dict[str, list[str]]
    size: dict[str, int]
    level: dict[str, int]


def tree_of(nodes: Sequence[Node], edges) -> Tree:
    """The units of a drawing (motions in execution order) as an in-tree."""
    motions = [n.id for n in nodes if n.kind == "motion"]
    index = {m: i for i, m in enumerate(motions)}
    users: dict[str, list[str]] = {}
    for t, h, k in edges:
        if k == "in":
            users.setdefault(t, []).append(h)
    later: dict[str, list[str]] = {m: [] for m in motions}
    for t, h, k in edges:
        if k == "out":
            later[t] += [u for u in users.get(h, []) if index[u] > index[t]]
    parent = {m: min(later[m], key=index.__getitem__) if later[m] else None for m in motions}
    children: dict[str, list[str]] = {m: [] for m in motions}
    size = dict.fromkeys(motions, 1)
    level = dict.fromkeys(motions, 0)
    for m in motions:                      # a parent comes after its children: one pass in order
        p = parent[m]
        if p is not None:
            children[p].append(m)
            size[p] += size[m]
            level[p] = max(level[p], level[m] + 1)
    return Tree(motions, index, parent, children, size, level)



# -- nodes and edges --------------------------------------------------------------------------------

def _row_lines(text: str) -> str:
    """A box row of several lines (an object's ingredients under its states: ``panels.row_text``)."""
    return "<br/>".join(html_text(line, 48) for line in text.split("\n"))


def _label(n: Node, compact: bool) -> str:
    if n.kind in BOXES:
        head = f'<font point-size="8"><i>{html_text(n.title)}</i></font>'
        rows = "".join(f'<tr><td align="left">{_row_lines(t)}</td><td align="right">'
                       + (f"<b>{html_text(s)}</b>" if s else " ") + "</td></tr>" for t, s in n.rows)
        return (f'<<table border="0" cellborder="0" cellspacing="0" cellpadding="1"><tr><td colspan="2">{head}'
                f'</td></tr>{rows}</table>>')
    text = html_text(n.title)
    head = f"<b>{text}</b>" if n.kind == "motion" else text
    size = 8 if n.kind in SIDE or compact else 9
    colour = "#ffffff" if n.kind == "motion" and n.alert else "#333333"
    lines = [html_text(d) for d in n.detail]
    small = "<br/>".join(lines)
    parts = [head] + ([f'<font point-size="{size}" color="{colour}">{small}</font>'] if lines else [])
    if n.note:
        parts.append(f'<font point-size="8" color="#0d47a1"><i>{html_text(n.note)}</i></font>')
    if n.alert:
        col = "#ffffff" if n.kind == "motion" else ALERT_TEXT
        parts.append(f'<font point-size="8" color="{col}"><b>'
                     + "<br/>".join(html_text(a) for a in _wrap(n.alert, 34)) + "</b></font>")
    return "<" + "<br/>".join(parts) + ">"


def _wrap(text: str, width: int, lines: int = 4) -> list[str]:
    import textwrap
    out = textwrap.wrap(text, width, break_long_words=True) or [""]
    return out[:lines - 1] + ["…"] if len(out) > lines else out


def node_line(n: Node, compact: bool = False) -> str:
    """The DOT statement of one node."""
    kind = "alert" if n.kind == "motion" and n.alert else n.kind
    fill, line = COLOURS[kind]
    attrs = {"label": _label(n, compact), "fillcolor": f'"{fill}"', "color": f'"{line}"'}
    if n.tooltip:
        attrs["tooltip"] = dot_string(n.tooltip)
    if n.kind == "motion":
        attrs.update(shape="box", style='"filled,rounded"', penwidth="3" if n.alert else "1.5")
        if n.alert:
            attrs["fontcolor"] = '"#ffffff"'
    elif n.kind in SIDE:
        line = "dashed" if n.kind == "tool" else "dotted"
        attrs.update(shape="ellipse", style=f'"filled,{line}"', fontsize="8" if compact else "9")
    elif n.kind in BOXES:
        line = "dotted," if n.kind == "link" else ""
        attrs.update(shape="box", style=f'"filled,{line}rounded"', margin='"0.04,0.02"')
    elif n.kind == "missing":
        attrs.update(shape="box" if compact else "ellipse", style='"filled,dashed,rounded"', penwidth="2.5")
    else:
        attrs.update(shape="box", style='"filled,rounded"') if compact else attrs.update(shape="ellipse")
        if n.kind == "byproduct":
            attrs["fontcolor"] = '"#607d8b"'
    if n.kind in ("goal", "centre", "on_hand"):
        attrs.update(peripheries="2", penwidth="2")
    return f"{n.id} [" + ", ".join(f"{k}={v}" for k, v in attrs.items()) + "];"


def edge_line(tail: str, head: str, kind: str, alert: bool = False, extra: str = "") -> str:
    attrs = []
    if kind in SIDE:
        attrs += ["style=dashed" if kind == "tool" else "style=dotted", f'color="{COLOURS[kind][1]}"']
    if alert:
        attrs += [f'color="{ALERT_TEXT}"', "penwidth=2.2"]
    if extra:
        attrs.append(extra)
    return f"{tail} -> {head}" + (f" [{', '.join(attrs)}]" if attrs else "") + ";"


def alert_edges(nodes: Sequence[Node], edges) -> set[tuple[str, str]]:
    """Edges into and out of a unit that cannot run, from or to an object in its trouble
    (missing, made only by itself, made or taken by another such unit): drawn in red."""
    bad = {n.id for n in nodes if n.alert}
    made_by_bad = {h for t, h, k in edges if k == "out" and t in bad}
    used_by_bad = {t for t, h, k in edges if k != "out" and h in bad}
    return {(t, h) for t, h, k in edges
            if (k == "out" and t in bad and (h in bad or h in used_by_bad))
            or (k != "out" and h in bad and (t in bad or t in made_by_bad))}


def spine(nodes: Sequence[Node], edges) -> set[tuple[str, str]]:
    """The edges from each unit's largest sub-tree through its output into it: drawn heavy
    (weight), so the main line of a tree runs straight down instead of drifting sideways."""
    t = tree_of(nodes, edges)
    into = {(a, b) for a, b, k in edges if k == "in"}
    heavy = {max(kids, key=lambda c: (t.size[c], t.index[c])) for kids in t.children.values() if kids}
    out = set()
    for a, b, k in edges:
        p = t.parent.get(a) if k == "out" and a in heavy else None
        if p is not None and (b, p) in into:
            out |= {(a, b), (b, p)}
    return out


def _caption(text: str, compact: bool) -> str:
    """The caption: the title, the reason a tree cannot run (red), the legend (smaller in panels),
    each line wrapped at 150 characters so that the caption never sets the picture's width."""
    if not text:
        return '""'
    parts = []
    for i, line in enumerate(text.split("\n")):
        for piece in _wrap(line, 150, 3):
            body = html_text(piece, CAPTION_CHARS)
            if line.startswith("cannot run"):
                body = f'<font color="{ALERT_TEXT}"><b>{body}</b></font>'
            elif i and compact:
                body = f'<font point-size="10">{body}</font>'
            parts.append(body)
    return "<" + "<br/>".join(parts) + ">"


def header(caption: str, rankdir: str, compact: bool, pack: bool = True) -> list[str]:
    """The graph, node and edge defaults; ``compact``: panels, one component per row, packed one
    row under the other in order (``pack=False``: unpacked, so that Graphviz reports each panel's box)."""
    # no newrank: with pack, Graphviz 2.43 then drops every cluster
    sep = "nodesep=0.12, ranksep=0.25" if compact else "nodesep=0.18, ranksep=0.32"
    if compact and pack:
        # one component per row, in order, one under the other; left to right, Graphviz packs before
        # it turns the picture: a row there ("c": column-major, "t": flush with the start side)
        sep += f', pack=16, packmode="{"array_ctu1" if rankdir in HORIZONTAL else "array_u1"}"'
    size = 10 if compact else 11
    return ["digraph foon {",
            f'  graph [rankdir={rankdir}, {sep}, fontname="Helvetica", fontsize=12, labelloc=t, '
            f'label={_caption(caption, compact)}];',
            f'  node [fontname="Helvetica", fontsize={size}, style=filled, margin="0.06,0.03", height=0.3];',
            '  edge [color="#555555", arrowsize=0.6];']


def plain_dot(nodes: Sequence[Node], edges, caption: str, rankdir: str, tree: bool = False,
              compact: bool = False) -> str:
    """Every node and edge in one ``dot`` graph (``tree``: motions in execution order, main line
    heavy; ``compact``: boxes and smaller fonts, as in panels)."""
    out = header(caption, rankdir, compact, pack=False)
    out += ["  " + node_line(n, compact) for n in nodes]
    red = alert_edges(nodes, edges)
    heavy = spine(nodes, edges) if tree else set()
    out += ["  " + edge_line(t, h, k, (t, h) in red, "weight=6" if (t, h) in heavy else "") for t, h, k in edges]
    return "\n".join(out + ["}"]) + "\n"
