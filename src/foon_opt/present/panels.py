"""The *panels* layout of a large task tree (see :mod:`~foon_opt.present.layout`): sub-dishes
as framed panels packed in rows, so that a 35-unit tree reads at 1600 px screen width.

>>> from foon_opt.present.layout import Node
>>> nodes = [Node("m0", "motion", "1. cut"), Node("a", "start", "a"), Node("b", "goal", "b")]
>>> cut_panels(nodes, [("a", "m0", "in"), ("m0", "b", "out")], min_units=1)[0].steps
[1]
"""
from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

from .dottext import html_text, visible
from .layout import (
    BOXED,
    BOXES,
    HORIZONTAL,
    KITCHEN,
    NEAR,
    PANEL_UNITS,
    ROW_WIDTH,
    SIDE,
    SMALL,
    TRUNK_UNITS,
    Node,
    Tree,
    alert_edges,
    edge_line,
    header,
    node_line,
    spine,
    tree_of,
)
from .picture import graphviz_json
from .rows import across, chain_lines, row_budget

PX = 96 / 72             # pixels per point in Graphviz's PNG output


@dataclass
class Panel:
    """One framed sub-dish: its title, step numbers (1-based), nodes and edges, estimated width in px."""

    title: str
    steps: list[int]
    nodes: list[Node] = field(default_factory=list)
    edges: list[tuple[str, str, str]] = field(default_factory=list)
    width: float = 0.0


def _subtree(t: Tree, top: str) -> list[str]:
    out, stack = [], [top]
    while stack:
        m = stack.pop()
        out.append(m)
        stack += t.children[m]
    return out


def _split(t: Tree, root: str, small: int, most: int = PANEL_UNITS, trunk_most: int = TRUNK_UNITS) -> list[list[str]]:
    """Groups of units: the trunk from ``root`` (in segments), its branches, recursively."""
    groups: list[list[str]] = []
    stack = [root]
    while stack:
        top = stack.pop()
        trunk = [top]
        while t.children[trunk[-1]]:
            trunk.append(max(t.children[trunk[-1]], key=lambda c: (t.size[c], t.index[c])))
        merges = [i for i, m in enumerate(trunk) if len(t.children[m]) >= 2]
        if merges:                          # the tail below the last merge is a branch like the others
            trunk = trunk[: merges[-1] + 1]
        on_trunk = set(trunk)
        segments = [trunk[i:i + trunk_most] for i in range(0, len(trunk), trunk_most)]
        for seg in segments:
            group = list(seg)
            for m in seg:
                for c in t.children[m]:
                    if c in on_trunk:
                        continue
                    if t.size[c] <= small:
                        group += _subtree(t, c)
                    elif t.size[c] <= most:
                        groups.append(_subtree(t, c))
                    else:
                        stack.append(c)
            groups.append(group)
    return groups


def _width(n: Node) -> float:
    """A node's width in points, from its text (Helvetica: about 0.55 em a character)."""
    if n.kind in BOXES:
        return 10 + max([55] + [5.0 * (min(max(map(len, a.split("\n"))), 48) + len(b) + 2) for a, b in n.rows])
    title = min(len(n.title), 60) * (6.0 if n.kind == "motion" else 5.5)
    small = max([min(len(d), 60) * 4.6 for d in n.detail + [n.note]] + [0])
    if n.alert:
        small = max(small, 34 * 4.6)
    return max(54.0, title + 12, small + 12)


def _steps_text(steps: list[int]) -> str:
    runs: list[list[int]] = []
    for s in steps:
        if runs and s == runs[-1][-1] + 1:
            runs[-1].append(s)
        else:
            runs.append([s])
    parts = [f"{r[0]}" if len(r) == 1 else f"{r[0]}-{r[-1]}" if len(r) > 2 else f"{r[0]}, {r[1]}" for r in runs]
    if not steps:
        return ""
    return ("step " if len(steps) == 1 else "steps ") + ", ".join(parts)


def cut_panels(nodes: Sequence[Node], edges, goal_title: str = "", min_units: int = 2,
               small: int = SMALL, most: int = PANEL_UNITS, trunk_most: int = TRUNK_UNITS,
               rankdir: str = "TB") -> list[Panel]:
    """The panels of a drawing whose motions are in execution order (empty when it gives fewer than
    ``min_units``); a branch of at most ``small`` units stays in the panel it feeds, one of more than
    ``most`` is cut again, a trunk is wrapped every ``trunk_most`` units; widths estimated for ``rankdir``."""
    t = tree_of(nodes, edges)
    if not t.motions:
        return []
    by_id = {n.id: n for n in nodes}
    roots = [m for m in t.motions if t.parent[m] is None]
    groups = [g for r in reversed(roots) for g in _split(t, r, small, most, trunk_most)]
    if len(groups) < min_units:
        return []
    owner: dict[str, int] = {}
    for k, group in enumerate(groups):
        for m in group:
            owner[m] = k
    producers: dict[str, list[str]] = {}
    for a, b, kind in edges:
        if kind == "out":
            producers.setdefault(b, []).append(a)
        elif kind in SIDE:
            owner[a] = owner[b]
    panels = [Panel("", sorted(t.index[m] + 1 for m in group)) for group in groups]
    placed: dict[tuple[str, int], str] = {}         # (node id, panel) -> the id drawn in that panel
    drawn_once: set[str] = set()
    links: dict[str, list[tuple[str, str]]] = {}    # consumer motion -> rows of its "from earlier" box
    goes_to: dict[str, list[int]] = {}

    def here(nid: str, k: int) -> str:
        """The node ``nid`` in panel ``k`` (a copy when another panel has it already)."""
        drawn = placed.get((nid, k))
        if drawn is None:
            drawn = f"{nid}p{k}" if nid in drawn_once else nid
            drawn_once.add(nid)
            placed[(nid, k)] = drawn
            panels[k].nodes.append(by_id[nid] if drawn == nid else replace(by_id[nid], id=drawn))
        return drawn

    def provider(obj: str, user: str) -> str | None:
        """The unit whose copy of ``obj`` ``user`` takes: the last one to make it before, else the first."""
        ps = producers.get(obj)
        if not ps:
            return None
        before = [p for p in ps if t.index[p] < t.index[user]]
        return max(before, key=t.index.__getitem__) if before else ps[0]

    for m in t.motions:
        here(m, owner[m])
    for a, b, kind in edges:
        if kind == "out":
            panels[owner[a]].edges.append((a, here(b, owner[a]), kind))
            continue
        k = owner[b]
        p = provider(a, b) if kind == "in" else None
        if p is None:
            panels[k].edges.append((here(a, k), b, kind))
            continue
        source = here(a, owner[p])
        if owner[p] == k and (t.parent[p] == b or t.level[b] - t.level[p] <= NEAR):
            panels[k].edges.append((source, b, kind))
        else:
            n = by_id[a]
            links.setdefault(b, []).append((row_text(n), f"step {t.index[p] + 1}"))
            goes_to.setdefault(source, []).append(t.index[b] + 1)
    for m, rows in links.items():
        k = owner[m]
        # in a tree that cannot run (drawn in file order) an input may come from a later step
        later = any(int(step.split()[-1]) > t.index[m] + 1 for _, step in rows)
        panels[k].nodes.append(Node(f"in_{m}", "link", "from other steps" if later else "from earlier steps", rows=rows,
                                    tooltip="; ".join(f"{a} (made in {b})" for a, b in rows)))
        panels[k].edges.append((f"in_{m}", m, "in"))
    for panel in panels:
        for i, n in enumerate(panel.nodes):
            if n.id in goes_to:
                steps = sorted(set(goes_to[n.id]))
                shown = ", ".join(map(str, steps[:4])) + (", …" if len(steps) > 4 else "")
                panel.nodes[i] = replace(n, note=f"to step{'s' if len(steps) > 1 else ''} {shown}")
    for panel in panels:
        _boxes(panel)
    goal = next((a for a, b, kind in edges if kind == "out" and by_id[b].kind == "goal"), t.motions[-1])
    for k, (panel, group) in enumerate(zip(panels, groups)):
        made = Counter(n.title for n in panel.nodes if n.kind in ("made", "byproduct", "goal")) or Counter(
            n.title for n in panel.nodes if n.obj is not None) or Counter(["steps"])
        panel.title = goal_title if goal in group and goal_title else made.most_common(1)[0][0]
        panel.width = _estimate(t, panel, set(group), rankdir)
    mine = owner[goal]                        # the goal's panel comes last, the others as they finish
    return sorted((p for k, p in enumerate(panels) if k != mine), key=lambda p: max(p.steps)) + [panels[mine]]


def row_text(n: Node) -> str:
    """An object as one row of a box, as its own node shows it: its label and the first line
    under it, then each further line (the ingredients, often) on a line of the row of its own.

    Lines are joined with a newline; the label is made :func:`~.dottext.visible` first (the
    detail lines are already), so that a newline inside a label cannot split the row."""
    return "\n".join([" · ".join([visible(n.title)] + n.detail[:1])] + n.detail[1:])


def _boxes(panel: Panel, start_title: str = KITCHEN) -> None:
    """A unit with more than :data:`BOXED` start inputs lists them in one green box titled
    ``start_title`` (what green means in the drawing: the kitchen in a tree, no drawn unit makes
    them in a neighbourhood), and one with more than :data:`BOXED` outputs that no unit of the
    panel takes lists those in one blue box."""
    node = {n.id: n for n in panel.nodes}
    out_deg = Counter(a for a, _, _ in panel.edges)
    in_deg = Counter(b for _, b, _ in panel.edges)
    for m in [n.id for n in panel.nodes if n.kind == "motion"]:
        kit = [a for a, b, k in panel.edges if b == m and k == "in" and node[a].kind == "start"
               and not node[a].alert and out_deg[a] == 1]
        later = [b for a, b, k in panel.edges if a == m and k == "out" and node[b].kind in ("made", "byproduct")
                 and not node[b].alert and not out_deg[b] and in_deg[b] == 1]
        for ids, box in ((kit, Node(f"kit_{m}", "kitchen", start_title)),
                         (later, Node(f"made_{m}", "onward", "made here for later steps"))):
            if len(ids) <= BOXED:
                continue
            box.rows = [(row_text(node[i]), node[i].note or ("" if box.kind == "kitchen" else "left over"))
                        for i in ids]
            box.tooltip = "; ".join(node[i].tooltip for i in ids)
            gone = set(ids)
            panel.nodes = [n for n in panel.nodes if n.id not in gone] + [box]
            panel.edges = [e for e in panel.edges if e[0] not in gone and e[1] not in gone]
            panel.edges.append((box.id, m, "in") if box.kind == "kitchen" else (m, box.id, "out"))


def _panel_width(t: Tree, panel: Panel, units: set[str]) -> float:
    """A tidy-tree estimate of the panel's width in pixels: a unit is as wide as its inputs side by side."""
    width = {n.id: _width(n) for n in panel.nodes}
    outs: dict[str, list[str]] = {}
    ins: dict[str, list[str]] = {}
    for a, b, _ in panel.edges:
        if a in units:
            outs.setdefault(a, []).append(b)
        if b in units:
            ins.setdefault(b, []).append(a)
    below: dict[str, float] = {}
    for m in t.motions:                       # children first: they come earlier
        if m not in units:
            continue
        kids = [c for c in t.children[m] if c in units]
        row = sum(width[a] + 9 for a in ins.get(m, []))
        above = sum(max(below[c], sum(width[x] + 9 for x in outs.get(c, []))) + 9 for c in kids)
        below[m] = max(width[m], row, above)
    best = max([max(below[m], sum(width[x] + 9 for x in outs.get(m, []))) for m in below]
               + [8 * len(panel.title) + 70])
    return (best + 24) * PX


def _estimate(t: Tree, panel: Panel, units: set[str], rankdir: str) -> float:
    """A panel's width in px before Graphviz measures it: top-down a tidy tree, left to right its ranks."""
    if rankdir in HORIZONTAL:
        return (max(across(panel.nodes, panel.edges, _width), 8 * len(panel.title) + 70) + 24) * PX
    return _panel_width(t, panel, units)


def _top(panel: Panel) -> str:
    """The node at the top of a panel: the first input of its unit farthest from the panel's last unit."""
    motions = [n.id for n in panel.nodes if n.kind == "motion"]
    users = {a: b for a, b, k in panel.edges if b in motions and a not in motions}
    made = {b: a for a, b, k in panel.edges if a in motions}
    nxt = {m: users[o] for o, m in made.items() if o in users}          # unit -> a unit taking its output
    depth: dict[str, int] = {}
    for m in motions:
        seen, x = set(), m
        while x in nxt and x not in seen:
            seen.add(x)
            x = nxt[x]
        depth[m] = len(seen)
    first = max(motions, key=lambda m: (depth[m], -motions.index(m)))
    inputs = [a for a, b, k in panel.edges if b == first and a not in motions]
    return inputs[0] if inputs else first


def component_panels(nodes: Sequence[Node], edges, most_named: int = 10,
                     start_title: str = KITCHEN) -> list[Panel]:
    """One panel per connected part of a drawing that is not a tree (a neighbourhood), in the
    order of each part's first node, titled by its FOON unit numbers; many kitchen inputs of one
    unit are listed in one box, as in a tree's panels, titled ``start_title`` (what green means).

    >>> nodes = [Node("m0", "motion", "#3 cut"), Node("a", "start", "a"), Node("m1", "motion", "#9 fry"),
    ...          Node("b", "start", "b")]
    >>> [p.title for p in component_panels(nodes, [("a", "m0", "in"), ("b", "m1", "in")])]
    ['unit #3', 'unit #9']
    """
    root = {n.id: n.id for n in nodes}

    def find(x: str) -> str:
        while root[x] != x:
            root[x] = root[root[x]]
            x = root[x]
        return x

    for a, b, _ in edges:
        root[find(a)] = find(b)
    parts: dict[str, list[Node]] = {}
    for n in nodes:
        parts.setdefault(find(n.id), []).append(n)
    by_part: dict[str, list] = {}
    for e in edges:
        by_part.setdefault(find(e[0]), []).append(e)
    panels = []
    for key, members in parts.items():
        numbers = [n.title.split(" ", 1)[0] for n in members if n.kind == "motion"]
        shown = ", ".join(numbers[:most_named]) + (f" and {len(numbers) - most_named} more"
                                                   if len(numbers) > most_named else "")
        panels.append(Panel(f"unit{'s' if len(numbers) != 1 else ''} {shown}", [], members, by_part.get(key, [])))
        _boxes(panels[-1], start_title)
    return panels


def tree_width(nodes: Sequence[Node], edges, rankdir: str = "TB") -> float:
    """An estimate of the plain picture's width in px (the whole tree as one panel)."""
    t = tree_of(nodes, edges)
    return _estimate(t, Panel("", [], list(nodes), list(edges)), set(t.motions), rankdir)


def pack_rows(widths: Sequence[float], budget: float = ROW_WIDTH) -> list[list[int]]:
    """Panels in order, as many to a row as fit in ``budget`` px.

    >>> pack_rows([400, 500, 700, 1600, 200])
    [[0, 1], [2], [3], [4]]
    """
    rows: list[list[int]] = [[]]
    used = 0.0
    for k, w in enumerate(widths):
        if rows[-1] and used + w > budget:
            rows.append([])
            used = 0.0
        rows[-1].append(k)
        used += w + 24
    return rows


def panel_dot(panels: Sequence[Panel], caption: str, rankdir: str = "TB", anchors: bool = True) -> str:
    """The DOT text of panels packed in rows of at most :func:`row_budget` px (``anchors=False``:
    every panel on its own, to be measured)."""
    widths = [p.width for p in panels]
    horizontal = rankdir in HORIZONTAL
    rows = pack_rows(widths, row_budget(widths, rankdir)) if anchors else []
    out = header(caption, rankdir, True, pack=anchors)
    all_nodes = [n for p in panels for n in p.nodes]
    all_edges = [e for p in panels for e in p.edges]
    red = alert_edges(all_nodes, all_edges)
    heavy = spine(all_nodes, all_edges)
    order = list(range(len(panels)))
    if rows and horizontal:
        # Graphviz packs left-to-right components before it turns the picture, so the rows,
        # packed as a column (see header), come out bottom first: written last row first,
        # they read top down
        order = [k for row in reversed(rows) for k in row]
    for k in order:
        p = panels[k]
        steps = _steps_text(p.steps)
        label = f'<<b>{html_text(p.title)}</b>' + (f'  <font point-size="9">{steps}</font>>' if steps else ">")
        out.append(f'  subgraph cluster_p{k} {{')
        out.append(f'    label={label}; style="rounded"; color="#bdbdbd"; bgcolor="#fcfcfc"; fontsize=11; '
                   f'margin=10;')
        out += ["    " + node_line(n, compact=True) for n in p.nodes]
        out += ["    " + edge_line(a, b, kind, (a, b) in red, "weight=6" if (a, b) in heavy else "")
                for a, b, kind in p.edges]
        out.append("  }")
    if horizontal:
        # to be measured, all in one row: panels on shared ranks would widen each other's ranks
        out += chain_lines(panels, rows if anchors else [order], heavy)
        rows = []
    for r, row in enumerate(rows):
        # an invisible anchor above the top of each panel of a row makes the row one component
        # (Graphviz packs the rows one under the other, in order) and starts its panels on one rank
        if len(row) > 1:
            out.append(f'  row{r} [shape=point, style=invis, width=0, height=0, label="", ordering=out];')
            out += [f"  row{r} -> {_top(panels[k])} [style=invis];" for k in row]
    return "\n".join(out + ["}"]) + "\n"


def _box_width(bb: str) -> float:
    x0, _, x1, _ = (float(v) for v in bb.split(","))
    return (x1 - x0) * PX


def measure(panels: Sequence[Panel], rankdir: str = "TB") -> bool:
    """Replace the estimated widths by the ones Graphviz draws (one ``dot`` run); False without Graphviz."""
    layout = graphviz_json(panel_dot(panels, "", rankdir, anchors=False))
    if layout is None:
        return False
    for o in layout.get("objects", []):
        name = o.get("name", "")
        if name.startswith("cluster_p") and "bb" in o:
            panels[int(name[len("cluster_p"):])].width = _box_width(o["bb"])
    return True


def drawn_width(dot: str) -> float | None:
    """The width in px of the picture Graphviz draws from ``dot`` (None without Graphviz)."""
    layout = graphviz_json(dot)
    return _box_width(layout["bb"]) if layout and "bb" in layout else None
