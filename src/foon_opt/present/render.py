"""Graphviz pictures of task trees, drawn as the paper's Fig. 1-2.

Object nodes are ellipses, motion nodes red boxes with the step number and the success
rate. Objects the tree starts from are green, objects a unit makes are blue, the goal is
blue with a double border; an object made by one unit and used by the next is drawn once.
An object a unit takes and gives back unchanged (a tool: ``knife``, ``spoon``) is drawn as
a small dashed node beside that one unit, so that tools do not tie the picture in knots; only an
object at hand before the unit is a tool. An input the semantics does not need (under ``course``,
``pot (contains water)`` beside ``water (in [pot])``: the pair describes one thing twice) is a small
grey dotted node beside its unit, and when the unit gives it out, the unit makes it.
Labels are compact: the object's label on one line, its states, ingredients and
container below in a smaller font. A unit that cannot run (in a cycle, waiting on its own
output, or missing an input) is dark red with the validator's reason in its box; a
missing input is a red dashed node. A tree of no units (the goal is in the kitchen already) is
the goal alone, green as a kitchen object, with its double border and a caption saying it is on
hand. A tree whose plain picture would be wider than a
1600 px screen is drawn as panels of sub-dishes (:mod:`~foon_opt.present.panels`).

The DOT text is built here without any dependency; pictures (SVG, PNG, PDF) come from the
``graphviz`` Python package and the ``dot`` binary, imported only when a picture is asked
for. When either is missing the DOT file is still written and the caller is told how to
finish the job; when ``dot`` fails, :class:`GraphvizError` carries its message.

>>> from foon_opt.retrieval.examples import tiny_context
>>> ctx, goal = tiny_context()
>>> g = tree_graph(ctx.foon.units[:2], goal=ctx.foon.objects[goal], rates=[0.3, 0.9])
>>> g.counts()
{'motions': 2, 'objects': 4, 'start': 2, 'made': 2, 'tools': 0, 'edges': 5, 'alerts': 0}
>>> repr(g)
'<Graph: 2 motions, 4 objects, plain layout>'
"""
from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..model import FunctionalUnit, ObjectNode
from ..semantics import Rules
from ..wording import counted
from .dottext import clip, visible
from .layout import (
    COLOURS,
    KITCHEN,
    PANEL_UNITS,
    ROW_WIDTH,
    SMALL,
    TRUNK_UNITS,
    Node,
    check_drawing,
    plain_dot,
)
from .alerts import mark_problems
from .panels import Panel, component_panels, cut_panels, drawn_width, panel_dot, tree_width
from .panels import measure as measure_panels
from .picture import (
    GraphvizError,
    RenderOutcome,
    output_format,
    pipe_dot,
    write_picture,
)

__all__ = ["COLOURS", "Graph", "GraphvizError", "Node", "RenderOutcome", "available_objects", "foon_legend",
           "mark_problems",
           "object_detail", "output_format", "result_graph", "tree_graph", "write_picture"]
WRAP = 34          # characters per line of the small detail text
SCREEN = 1600      # px: a plain picture wider than this is drawn as panels (layout "auto")
ON_HAND = f"the goal is on hand in the kitchen: no step to do · green: {KITCHEN} · double border: goal"
LEGEND = (f"green: {KITCHEN} · dashed: tool · red: motion (step, success rate) · blue: made · "
          "pale: by-product · double border: goal")
PAIRED = "grey dotted: described by the paired input, not needed (course)"


@dataclass
class Graph:
    """A drawing: nodes, edges and a caption; :meth:`to_dot` gives the Graphviz text.

    In Jupyter a Graph shows itself as SVG (when Graphviz is installed); :meth:`write`
    saves it as SVG, PNG, PDF or DOT.
    """

    nodes: list[Node] = field(default_factory=list)
    edges: list[tuple[str, str, str]] = field(default_factory=list)     # (tail, head, kind: in | out | tool)
    caption: str = ""
    rankdir: str = "TB"
    numbered: bool = False          # motions in execution order (a task tree), so panels can be cut
    layout: str = "auto"            # auto | plain | panels
    goal_title: str = ""
    compact: bool = False           # plain layout in the panels' style (boxes, smaller fonts): neighbourhoods
    panel_rankdir: str = ""         # the panels' direction when it is not ``rankdir`` (a neighbourhood's: TB)
    start_meaning: str = KITCHEN    # what a green (start) node means here; titles a box of many of them

    def counts(self) -> dict[str, int]:
        kinds = [n.kind for n in self.nodes]
        return {"motions": kinds.count("motion"),
                "objects": sum(k in ("start", "made", "byproduct", "goal", "on_hand", "centre", "missing", "absent")
                               for k in kinds),
                "start": kinds.count("start") + kinds.count("on_hand"),
                "made": kinds.count("made") + kinds.count("byproduct") + kinds.count("goal"),
                "tools": kinds.count("tool"), "edges": len(self.edges),
                "alerts": sum(bool(n.alert) and n.kind == "motion" for n in self.nodes)}

    def panels(self, measure: bool = False) -> list[Panel]:
        """The panels this drawing is laid out in (empty: the plain layout). ``measure``: size
        them with Graphviz (when installed) instead of estimating from the label lengths."""
        check_drawing(self.layout, self.rankdir)
        if self.layout == "plain":
            return []
        if not self.numbered:
            return self._part_panels(measure)
        if self.layout == "auto":
            # a tree stays plain unless its plain picture is wider than the screen
            width = drawn_width(plain_dot(self.nodes, self.edges, "", self.rankdir, True)) if measure else None
            if (width if width is not None else tree_width(self.nodes, self.edges, self.rankdir)) <= SCREEN:
                return []
        best: list[Panel] = []
        # a panel still too wide: every branch its own panel, then smaller panels and a shorter trunk
        for small, most, trunk_most in ((SMALL, PANEL_UNITS, TRUNK_UNITS), (0, PANEL_UNITS, TRUNK_UNITS), (0, 4, 5)):
            found = cut_panels(self.nodes, self.edges, self.goal_title, 1 if self.layout == "panels" else 2, small,
                               most, trunk_most, self.rankdir)
            if measure:
                measure_panels(found, self.rankdir)
            if found and (not best or max(p.width for p in found) < max(p.width for p in best)):
                best = found
            if best and max(p.width for p in best) <= ROW_WIDTH:
                break
        return best

    def _part_panels(self, measure: bool) -> list[Panel]:
        # a drawing that is not a tree (a neighbourhood) is cut only into its connected parts,
        # and only when Graphviz says that the plain picture is wider than the screen
        if not self.compact or not measure:
            return []
        if self.layout == "auto":
            width = drawn_width(plain_dot(self.nodes, self.edges, "", self.rankdir, False, True))
            if width is None or width <= SCREEN:
                return []
        found = component_panels(self.nodes, self.edges, start_title=self.start_meaning)
        if len(found) < 2 and self.panel_rankdir in ("", self.rankdir):
            return []                   # one part in the same direction: nothing to gain
        measure_panels(found, self.panel_rankdir or self.rankdir)
        return found

    def to_dot(self, measure: bool = False) -> str:
        """The Graphviz text; ``measure``: lay panels out by the widths Graphviz draws (needs it installed)."""
        panels = self.panels(measure)
        if panels:
            return panel_dot(panels, self.caption, self.panel_rankdir or self.rankdir)
        return plain_dot(self.nodes, self.edges, self.caption, self.rankdir, self.numbered, self.compact)

    def __repr__(self) -> str:
        c = self.counts()
        head = clip(self.caption.split("\n", 1)[0], 80) if self.caption and not self.caption.startswith("green") else ""
        return (f"<Graph: {counted(c['motions'], 'motion')}, {counted(c['objects'], 'object')}, "
                f"{'panels' if self.panels() else 'plain'} layout" + (f": {head}" if head else "") + ">")

    def write(self, path: str | Path) -> RenderOutcome:
        """Save as ``path`` says (.svg, .png, .pdf or .dot); see :func:`write_picture`."""
        return write_picture(self.to_dot(measure=output_format(path) != "dot"), path)

    def svg(self) -> str:
        """The picture as SVG text (needs Graphviz: the graphviz package and the dot program)."""
        return pipe_dot(self.to_dot(measure=True), "svg", "the picture").decode("utf-8")

    def _repr_svg_(self) -> str | None:
        """Jupyter's inline picture; None (so Jupyter shows the repr) when Graphviz is missing."""
        try:
            import graphviz
        except ImportError:
            return None
        try:
            return self.svg()
        except graphviz.ExecutableNotFound:
            return None


def object_detail(o: ObjectNode, max_lines: int = 2) -> list[str]:
    """The small lines under an object's label: states, ``{ingredients}``, ``in [container]``.

    Long ingredient lists are cut to ``max_lines`` lines (``+N more``); the full object is
    in the node's tooltip.

    >>> object_detail(ObjectNode.make("bowl", ["mixed"], list("abcdefghijklmnopqrstuvwxyz"), "fridge"))
    ['mixed; in [fridge]', '{a, b, c, d, e, f, g, h, +18 more}']
    >>> object_detail(ObjectNode.make("macaroni", relations=[("on", "plate")]).with_identity("official"))
    ['on [plate]']
    """
    # visible first: wrapping would turn a newline or tab inside a state into a space; the
    # relations as describe() gives them (their own words: foon-111's "on [plate]", not "in")
    head = [visible(s) for s in o.states] + [f"{w} [{visible(t)}]" for w, t in o.compared_relations]
    lines = textwrap.wrap("; ".join(head), WRAP, break_long_words=False) if head else []
    lines = lines[:max_lines]
    if o.ingredients:
        room = max(max_lines - len(lines), 1)
        items = [visible(i) for i in o.ingredients]
        # the list's own word when the rule keeps it, as describe() shows it (foon-111's "in {packet}")
        word = o.shown_ingredient_word
        opening = f"{visible(word)} {{" if word is not None else "{"
        for n in range(len(items), 0, -1):
            more = f", +{len(items) - n} more" if n < len(items) else ""
            wrapped = textwrap.wrap(opening + ", ".join(items[:n]) + more + "}", WRAP, break_long_words=False)
            if len(wrapped) <= room:
                break
        lines += wrapped[:room]
    return lines


def _motion_node(nid: str, unit: FunctionalUnit, step: int | None, rate: float | None, note: str | None = None
                 ) -> Node:
    title = f"{step}. {unit.motion}" if step is not None else unit.motion
    title += f" ({note})" if note else ""        # e.g. who does the step
    return Node(nid, "motion", title, [f"{rate:.2f}"] if rate is not None else [], unit.describe())


def draw_units(units: Sequence[FunctionalUnit], *, steps: Sequence[int | None], rates: Sequence[float | None],
               highlight: dict[ObjectNode, str], caption: str, rankdir: str,
               available: frozenset[ObjectNode] | set[ObjectNode] | None = None, sequential: bool = False,
               notes: Sequence[str | None] | None = None, rules: Rules | None = None) -> Graph:
    """One node per object, a unit's unchanged in-out objects (and bare tools used several
    times) as tool nodes of their own.

    ``rules``: the inputs each unit needs, as the validator reads them; an input it does not need
    (a utensil paired with what it holds, course) is drawn as any other input when ``available``
    has it or an earlier unit made it, else as a ``paired`` node beside the unit; an output equal
    to it is made by the unit (without ``rules`` every input is needed).

    ``sequential`` (units in execution order): an object the tree starts from that a later
    unit makes again (``kettle (empty)``: in the kitchen, and left behind by ``pour``) is
    drawn twice, as a start node and as a made node, so no edge runs back up the tree. An
    input no earlier unit made that is not ``available`` joins its later producer's node, which
    shows a cycle or a unit waiting on its own output.
    """
    needs = [set(rules.needed_inputs(u)) if rules is not None else set(u.inputs) for u in units]
    # made: an output the unit does not need as an input (kept tools are not made)
    made = {o for u, need in zip(units, needs) for o in u.outputs if o not in need}
    uses: dict[ObjectNode, int] = {}
    for u in units:
        for o in set(u.inputs):
            uses[o] = uses.get(o, 0) + 1
    g = Graph(caption=caption, rankdir=rankdir, numbered=sequential)
    node_of: dict[ObjectNode, Node] = {}
    count = 0

    def new_node(o: ObjectNode, kind: str) -> Node:
        nonlocal count
        n = Node(f"o{count}", highlight.get(o) or kind, o.label, object_detail(o), o.describe(), o)
        count += 1
        node_of[o] = n
        g.nodes.append(n)
        return n

    def unordered(o: ObjectNode) -> str:
        # no order (a FOON): with the kitchen known, green says the kitchen has it, whoever makes it
        if available is None:
            return "made" if o in made else "start"
        return "start" if o in available else "made" if o in made else "absent"

    def source(o: ObjectNode) -> str:
        n = node_of.get(o)
        if n is None:
            later = o in made and available is not None and o not in available
            n = new_node(o, ("made" if later else "start") if sequential else unordered(o))
        return n.id

    def target(o: ObjectNode) -> str:
        n = node_of.get(o)
        if n is None or (sequential and n.kind == "start"):
            n = new_node(o, "made" if sequential else unordered(o))
        return n.id

    def tool(o: ObjectNode, kept: set[ObjectNode]) -> bool:
        """Drawn beside its unit: given back unchanged, or a bare tool (knife) several units take."""
        if o in made or o in highlight:
            return False
        # given back: a tool only when at hand before the unit (not one waiting on its own output)
        at_hand = available is None or o in available
        return (o in kept and at_hand) or (o.is_bare and uses.get(o, 0) > 1)

    for i, u in enumerate(units):
        m = f"m{i}"
        g.nodes.append(_motion_node(m, u, steps[i], rates[i], notes[i] if notes is not None else None))
        kept, taken = needs[i] & set(u.outputs), set()
        for j, o in enumerate(dict.fromkeys(u.inputs)):
            # not needed, not at hand, and made by no earlier unit: drawn apart, not as a kitchen object
            if o not in needs[i] and (available is None or o not in available) and o not in node_of:
                t = f"t{i}_{j}"
                g.nodes.append(Node(t, "paired", o.label, object_detail(o),
                                    f"{o.describe()}: not needed, its paired input describes it", o))
                g.edges.append((t, m, "paired"))
            elif tool(o, kept):
                t = f"t{i}_{j}"
                g.nodes.append(Node(t, "tool", o.label, object_detail(o), o.describe(), o))
                g.edges.append((t, m, "tool"))
            else:
                g.edges.append((source(o), m, "in"))
                taken.add(o)
        for o in dict.fromkeys(u.outputs):
            # an input given back goes on in the node it came from (a tool's: beside the unit); one
            # that was not at hand (the unit waits on its own output) is drawn as made, for the
            # later units that take it
            if o in taken and (available is None or o in available or not sequential or node_of[o].kind != "start"):
                continue
            if o in kept and o not in taken:
                continue                    # drawn as a tool
            g.edges.append((m, target(o), "out"))
    consumed = {tail for tail, _, _ in g.edges}
    for n in g.nodes:
        if n.kind == "made" and n.id not in consumed:
            n.kind = "byproduct"
    return g


def foon_legend(g: Graph, kitchen: bool) -> str:
    """The caption of a drawing of FOON units in no order (a whole FOON, or its part relevant to a
    goal): motions by FOON unit number; ``kitchen``: the colours say what the kitchen has. What
    green means is kept on ``g`` too (``start_meaning``), so that a box of many green inputs is
    titled by it (without a kitchen, ``made by no drawn unit``: not *from the kitchen*)."""
    made = "blue: made by a drawn unit" + (", not in the kitchen" if kitchen else "")
    g.start_meaning = "in the kitchen" if kitchen else "made by no drawn unit"
    parts = ["green: " + g.start_meaning, "red: motion (FOON unit number, success rate)", made, "pale: used by no drawn unit",
             "dashed: tool"]
    if any(n.kind == "absent" for n in g.nodes):
        parts.append("white: neither in the kitchen nor made by a drawn unit")
    if any(n.kind == "goal" for n in g.nodes):
        parts.append("double border: goal")
    return " · ".join(parts)


def tree_graph(units: Sequence[FunctionalUnit], goal: ObjectNode | None = None,
               rates: Sequence[float] | None = None, title: str = "", rankdir: str = "TB",
               numbered: bool = True, available: frozenset[ObjectNode] | set[ObjectNode] | None = None,
               report=None, layout: str = "auto", notes: Sequence[str | None] | None = None,
               rules: Rules | None = None) -> Graph:
    """A task tree as a :class:`Graph`; ``units`` in execution order (numbered steps), unless
    ``numbered=False`` (any set of units, e.g. a whole FOON: one node per object).
    ``available``: the kitchen and the objects free under the semantics. ``report``: the
    validator's report on ``units`` in this order (its problems are drawn in red).
    ``layout``: ``auto`` (panels when the plain picture would be wider than 1600 px), ``plain`` or
    ``panels``. ``notes``: a word per unit shown after its motion (who does the step). ``rules``: the
    semantics (and utensils) the validator reads the units with; its unneeded inputs are drawn apart."""
    check_drawing(layout, rankdir)
    units = list(units)
    highlight = {goal: "goal"} if goal is not None else {}
    steps = list(range(1, len(units) + 1)) if numbered else [None] * len(units)
    g = draw_units(units, steps=steps, rates=list(rates) if rates is not None else [None] * len(units),
                   highlight=highlight, caption="", rankdir=rankdir, available=available, sequential=numbered,
                   notes=notes, rules=rules)
    g.layout, g.goal_title = layout, goal.label if goal is not None else ""
    # no rates (every rate is 1: no robot profile): a motion carries its step alone
    legend = LEGEND if rates is not None else LEGEND.replace("(step, success rate)", "(step)")
    if goal is None and numbered and units:
        # no goal named (a course tree file marks none): the last step's outputs are the tree's
        # end, not by-products of a goal the picture does not know
        for n in g.nodes:
            if n.kind == "byproduct" and n.obj in units[-1].outputs:
                n.kind = "made"
        legend = legend.replace("double border: goal", "no goal given: the last step's outputs are blue")
    problem = mark_problems(g, report)
    legend += f" · {PAIRED}" if any(n.kind == "paired" for n in g.nodes) else ""
    legend += " · dark red: cannot run (the reason in its box) · red dashed: missing" if problem else ""
    if not units and goal is not None:
        alone = goal_alone(goal, available)
        g.nodes.append(alone)
        legend = ON_HAND if alone.kind == "on_hand" else legend
    g.caption = "\n".join(filter(None, [title, problem, legend]))
    return g


def goal_alone(goal: ObjectNode, available: frozenset[ObjectNode] | set[ObjectNode] | None) -> Node:
    """The one node of a tree of no units: the goal on hand (green, as the kitchen's objects, with
    the goal's double border), missing (red dashed: the tree cannot make it), or, when ``available``
    is not known, the goal alone."""
    kind = "goal" if available is None else "on_hand" if goal in available else "missing"
    note = {"on_hand": "on hand: in the kitchen", "goal": "no steps"}.get(kind, "")
    return Node("o0", kind, goal.label, object_detail(goal), goal.describe(), goal, note=note,
                alert="not in the kitchen, made by no unit" if kind == "missing" else "")


def available_objects(units: Iterable[FunctionalUnit], kitchen: Iterable[ObjectNode], semantics="course",
                      utensils: Iterable[str] = ()) -> frozenset[ObjectNode]:
    """The kitchen and the inputs of ``units`` that are free under ``semantics`` (bare tools, course).

    An input no unit needs (a utensil holding the object it is paired with, course convention) is
    not among them unless the kitchen has it: :func:`tree_graph` given the same ``rules`` draws it
    beside its unit, so a picture never calls it *from the kitchen* when it is not there."""
    rules = Rules(semantics, frozenset(utensils))
    return frozenset(kitchen) | {o for u in units for o in u.inputs if rules.is_free(o)}


def result_graph(res, ctx, title: str | None = None, rankdir: str = "TB", layout: str = "auto",
                 rates: Sequence[float] | None = None, notes: Sequence[str | None] | None = None) -> Graph:
    """The picture of a retrieval result: rates from ``ctx`` (none when every rate is 1) or
    ``rates`` (one per step), a default title, who does each step (``notes``), and, when the
    tree cannot run, the validator's problems (re-judged on the units in the order drawn).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> from foon_opt.retrieval import retrieve
    >>> ctx, goal = tiny_context()
    >>> result_graph(retrieve(ctx, goal, "ilp"), ctx).counts()["motions"]
    2
    """
    from ..validate import validate

    if title is None and not res.status.has_tree:
        title = f"{res.goal.label}: {res.method}, {res.status.value}, no tree"
    if title is None:
        runs = ", ".join(f"{k} {'yes' if v.valid else 'no'}" for k, v in res.validity.items())
        title = (f"{res.goal.label}: {res.method}, {counted(res.n_units, 'unit')}, reliability {res.reliability:.3g} "
                 f"({res.semantics.value} semantics; runs under {runs})")
        if notes and "human" in notes:
            title += f"; {counted(list(notes).count('human'), 'step')} by the human"
    report = None if res.valid else validate(res.units, ctx.kitchen, res.goal, res.semantics, ctx.utensils)
    if rates is None:       # every rate is 1 (no profile): none is drawn, as render --tree does
        rates = None if ctx.profile.all_one else [ctx.rates[u] for u in res.unit_ids]
    else:
        rates = list(rates)
    return tree_graph(res.units, goal=res.goal, rates=rates, title=title, rankdir=rankdir,
                      available=available_objects(res.units, ctx.kitchen, ctx.semantics, ctx.utensils),
                      report=report, layout=layout, notes=notes, rules=ctx.rules)
