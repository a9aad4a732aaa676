"""Pictures that read at screen width, trees that cannot run drawn in red, neighbourhoods
with a cap, hostile labels, Graphviz failures and the Jupyter side of a Graph.

Sizes are measured on the real PNG (its header), labels on the SVG parsed back, so what is
asserted is what a reader sees.
"""
from __future__ import annotations

import re
import sys
import xml.etree.ElementTree as ET

import pytest
from cases import CASES
from conftest import need_shared
from conftest import run_cli as run
from test_render import need_graphviz

from foon_opt import resolve_goal, retrieve
from foon_opt.errors import FoonError
from foon_opt.foon import Foon
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.present.around import neighbourhood, neighbourhood_graph
from foon_opt.present.dottext import LINE_CHARS, TOOLTIP_CHARS, clip, dot_string, tooltip_text, visible
from foon_opt.present.layout import COLOURS
from foon_opt.present.panels import pack_rows, row_text
from foon_opt.present.picture import GraphvizError, write_picture
from foon_opt.present.render import Graph, object_detail, result_graph, tree_graph
from foon_opt.validate import validate
from foon_opt.workspace import load

o = ObjectNode.make
SVG = "{http://www.w3.org/2000/svg}"
XLINK = "{http://www.w3.org/1999/xlink}"
SCREEN = 1600


def png_size(path) -> tuple[int, int]:
    data = path.read_bytes()[:24]
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def svg_texts(svg: str | bytes) -> tuple[list[str], list[str]]:
    """Every text line and every tooltip of an SVG (Graphviz keeps runs of spaces as NBSP)."""
    root = ET.fromstring(svg)
    texts = [(t.text or "").replace("\xa0", " ") for t in root.iter(f"{SVG}text")]
    tips = [(a.get(f"{XLINK}title") or "").replace("\xa0", " ") for a in root.iter(f"{SVG}a")]
    return texts, tips


def course_tree(ctx, goals, label, method):
    goal = resolve_goal(ctx.foon, label, goals)
    return retrieve(ctx, ctx.foon.object_id[goal], method)


# -- panels ------------------------------------------------------------------------------------------

def _branchy():
    """Three vegetables cut (two steps each) and put into one bowl, then mixed: 9 units."""
    units, bowl = [], o("bowl", ["empty"])
    for veg in ("tomato", "onion", "cucumber"):
        whole, cut, diced = o(veg, ["whole"]), o(veg, ["sliced"]), o(veg, ["diced"])
        units += [U((whole, o("knife")), "slice", (cut,)), U((cut, o("knife")), "dice", (diced,))]
    filled = bowl
    for veg in ("tomato", "onion", "cucumber"):
        nxt = o("bowl", ingredients=sorted({veg} | set(filled.ingredients)))
        units.append(U((filled, o(veg, ["diced"])), "add", (nxt,)))
        filled = nxt
    salad = o("salad", ["mixed"])
    return units + [U((filled,), "mix", (salad,))], salad


def test_panels_cut_a_tree_into_its_sub_dishes():
    units, salad = _branchy()
    g = tree_graph(units, goal=salad, layout="panels")
    panels = g.panels()
    # the trunk (the bowl filling up) ends where the last branch joins it: the first filling goes
    # with the tomato; panels in the order they finish, the goal's last
    assert [p.title for p in panels] == ["onion", "cucumber", "tomato", "salad"]
    assert [p.steps for p in panels] == [[3, 4], [5, 6], [1, 2, 7], [8, 9, 10]]
    # every unit is drawn once, in the panel of its sub-dish
    motions = [n.title for p in panels for n in p.nodes if n.kind == "motion"]
    assert sorted(motions, key=lambda t: int(t.split(".")[0])) == [n.title for n in g.nodes if n.kind == "motion"]
    # a sub-dish's result says where it goes; the unit taking it lists it under its step number
    onion = next(n for n in panels[0].nodes if n.title == "onion" and n.detail == ["diced"])
    assert onion.note == "to step 8"
    box = next(n for n in panels[3].nodes if n.kind == "link" and any("onion" in a for a, _ in n.rows))
    assert box.rows == [("bowl · {tomato}", "step 7"), ("onion · diced", "step 4")]
    dot = g.to_dot()
    assert dot.count("subgraph cluster_p") == 4 and "from earlier steps" in dot
    assert "<b>tomato</b>" in dot and "steps 1, 2, 7" in dot and "steps 8-10" in dot


def test_small_trees_stay_plain_and_layout_can_be_forced():
    units, salad = _branchy()
    assert tree_graph(units, goal=salad).panels() == []                 # 10 units: plain
    assert "cluster" not in tree_graph(units, goal=salad).to_dot()
    assert "cluster" not in tree_graph(units, goal=salad, layout="plain").to_dot()
    with pytest.raises(FoonError, match="unknown layout"):
        tree_graph(units, goal=salad, layout="grid").to_dot()
    # a whole FOON (units in no execution order) is never cut
    assert tree_graph(units, numbered=False, layout="panels").panels() == []


def test_rows_fill_the_width_in_order():
    assert pack_rows([400, 500, 700, 1600, 200]) == [[0, 1], [2], [3], [4]]
    assert pack_rows([300] * 5) == [[0, 1, 2, 3], [4]]
    assert pack_rows([]) == [[]]


def test_the_main_line_is_heavy():
    """The edges from a unit's largest sub-tree into it weigh more, so the line runs straight."""
    units, salad = _branchy()
    dot = tree_graph(units, goal=salad).to_dot()
    heavy = [line for line in dot.splitlines() if "weight=6" in line]
    assert heavy and all("->" in line for line in heavy)


def test_greek_salad_h1_fits_a_1600_px_screen(course10_ctx, course10, tmp_path):
    """The 35-unit tree: 4208x2116 px in one graph, now panels that fit the screen at 100 %."""
    need_graphviz()
    res = course_tree(course10_ctx, course10[2], "greek salad", "h1")
    assert res.n_units == 35
    g = result_graph(res, course10_ctx)
    out = g.write(tmp_path / "greek.png")
    width, height = png_size(out.path)
    assert width <= SCREEN and height < 4000, (width, height)
    svg = g.svg()
    texts, _ = svg_texts(svg)
    steps = [t for t in texts if re.fullmatch(r"\d+\. .+", t)]
    assert sorted(int(t.split(".")[0]) for t in steps) == list(range(1, 36))      # every unit once
    panels = g.panels(measure=True)
    assert len(panels) >= 5 and panels[-1].title == "greek salad"
    assert all(p.width <= 1500 for p in panels)
    # fonts: 10 pt titles, 8 pt details (13 px and 11 px at 96 dpi): legible at 100 % zoom
    assert 'fontsize=10' in g.to_dot() and 'point-size="8"' in g.to_dot()


@pytest.mark.parametrize("goal, method", [("beef stroganoff", "h2"), ("coleslaw", "h1"), ("shrimp mango salad", "h1"),
                                          ("cocktail", "h1")])
def test_large_course_trees_fit_the_screen(course10_ctx, course10, tmp_path, goal, method):
    need_graphviz()
    g = result_graph(course_tree(course10_ctx, course10[2], goal, method), course10_ctx)
    width, _ = png_size(g.write(tmp_path / "t.png").path)
    assert width <= SCREEN


def test_left_to_right_panels_wrap_in_rows_that_read_top_down():
    """LR: a row of panels is chained left to right by one invisible edge per pair (the top-down
    anchor would stack them), rows are packed as a column, written last row first (Graphviz packs
    before it turns the picture), and top-down drawings keep their anchors."""
    units, salad = _branchy()
    g = tree_graph(units, goal=salad, layout="panels", rankdir="LR")
    panels = g.panels()
    rows = pack_rows([p.width for p in panels], max(1500, *(p.width for p in panels)))
    assert len(rows) >= 2 and any(len(r) > 1 for r in rows)
    dot = g.to_dot()
    assert 'packmode="array_ctu1"' in dot and "row0" not in dot
    written = [int(k) for k in re.findall(r"subgraph cluster_p(\d+)", dot)]
    assert written == [k for r in reversed(rows) for k in r]
    home = {n.id: k for k, p in enumerate(panels) for n in p.nodes}
    chained = [(home[a], home[b]) for a, b in re.findall(r"^  (\w+) -> (\w+) \[style=invis, weight=8\];", dot, re.M)]
    assert chained == [(a, b) for r in rows for a, b in zip(r, r[1:])]
    top_down = tree_graph(units, goal=salad, layout="panels").to_dot()
    assert 'packmode="array_u1"' in top_down and "weight=8" not in top_down


def test_beef_stroganoff_left_to_right_wraps(course10_ctx, course10, tmp_path):
    """46 ILP units drawn LR were one row of panels, 13,603x697 px; now rows of panels, each read
    left to right and the rows top down, in the order of the steps."""
    need_graphviz()
    from foon_opt.present.picture import graphviz_json

    g = result_graph(course_tree(course10_ctx, course10[2], "beef stroganoff", "ilp"), course10_ctx, rankdir="LR")
    width, height = png_size(g.write(tmp_path / "beef.png").path)
    assert width < 3000 and 1 / 3 < width / height < 3, (width, height)
    panels = g.panels(measure=True)
    assert panels[-1].title == "beef stroganoff" and len(panels) >= 8
    texts, _ = svg_texts(g.svg())
    steps = [t for t in texts if re.fullmatch(r"\d+\. .+", t)]
    assert sorted(int(t.split(".")[0]) for t in steps) == list(range(1, 47))        # every unit once
    boxes = {int(o["name"][len("cluster_p"):]): [float(v) for v in o["bb"].split(",")]
             for o in graphviz_json(g.to_dot(measure=True))["objects"] if o.get("name", "").startswith("cluster_p")}
    assert sorted(boxes) == list(range(len(panels)))
    for k in range(len(panels) - 1):       # y grows upwards: the next panel is to the right, or in a lower row
        (_, y0, x1, y1), (u0, v0, _, v1) = boxes[k], boxes[k + 1]
        assert (u0 >= x1 and v0 < y1 and v1 > y0) or v1 <= y0 + 1, (k, boxes[k], boxes[k + 1])
    assert boxes[0][0] == min(b[0] for b in boxes.values()) and boxes[0][3] == max(b[3] for b in boxes.values())


def assert_nothing_lost(g: Graph) -> None:
    """Panels lose nothing: each edge of the drawing is an edge of a panel or a row of a box."""
    panels = g.panels()
    by_id = {n.id: n for p in panels for n in p.nodes}
    seen = set()
    for p in panels:
        for a, b, _ in p.edges:
            if by_id[a].kind in ("link", "kitchen"):
                seen |= {(row, b) for row, _ in by_id[a].rows}
            elif by_id[b].kind == "onward":
                seen |= {(a, row) for row, _ in by_id[b].rows}
            else:
                seen.add((by_id[a].tooltip if not a.startswith("m") else a,
                          by_id[b].tooltip if not b.startswith("m") else b))
    original = {n.id: n for n in g.nodes}
    for a, b, _ in g.edges:
        if b.startswith("m"):
            n = original[a]
            assert (n.tooltip, b) in seen or (row_text(n), b) in seen, (n.tooltip, b)
        else:
            n = original[b]
            assert (a, n.tooltip) in seen or (a, row_text(n)) in seen, (a, n.tooltip)


def test_every_edge_is_drawn_or_listed(course10_ctx, course10):
    res = course_tree(course10_ctx, course10[2], "greek salad", "h1")
    assert_nothing_lost(result_graph(res, course10_ctx))


def test_many_kitchen_inputs_and_left_overs_go_in_boxes():
    kitchen = [o(f"spice {i}", ["ground"]) for i in range(6)]
    made = [o(f"part {i}", ["mixed"]) for i in range(6)]
    soup = o("soup", ["hot"])
    g = tree_graph([U(tuple(kitchen), "mix", tuple(made)), U((made[0],), "cook", (soup,))], goal=soup,
                   layout="panels")
    (panel,) = g.panels()
    kinds = [n.kind for n in panel.nodes]
    assert kinds.count("kitchen") == 1 and kinds.count("start") == 0 and kinds.count("onward") == 1
    box = next(n for n in panel.nodes if n.kind == "kitchen")
    assert box.title == "from the kitchen" and [r for r, _ in box.rows] == [f"spice {i} · ground" for i in range(6)]
    later = next(n for n in panel.nodes if n.kind == "onward")
    assert later.rows == [(f"part {i} · mixed", "left over") for i in range(1, 6)]
    assert_nothing_lost(g)
    assert "from the kitchen" in g.to_dot()


# -- trees that cannot run -------------------------------------------------------------------------------

def test_a_missing_input_is_red():
    a, b, g_ = o("a", ["raw"]), o("b", ["raw"]), o("g", ["done"])
    units = [U((a, b), "mix", (g_,))]
    rep = validate(units, [a], g_, "course")
    g = tree_graph(units, goal=g_, report=rep)
    missing = [n for n in g.nodes if n.kind == "missing"]
    assert [n.title for n in missing] == ["b"] and "not in the kitchen" in missing[0].alert
    motion = next(n for n in g.nodes if n.kind == "motion")
    assert "needs b (raw): missing" in motion.alert and g.counts()["alerts"] == 1
    dot = g.to_dot()
    assert f'fillcolor="{COLOURS["alert"][0]}"' in dot and "cannot run under course" in dot
    assert f'color="{COLOURS["missing"][1]}"' in dot and "penwidth=2.2" in dot           # the red edge


def test_a_cycle_is_red_with_its_steps():
    case = CASES[0]                      # p needs q, q needs p
    units = case.units[:2]
    goal = next(x for u in units for x in u.outputs)
    rep = validate(units, case.kitchen, goal, "course")
    assert any(p.kind.value == "cycle" for p in rep.problems)
    g = tree_graph(units, goal=goal, report=rep)
    alerts = [n.alert for n in g.nodes if n.kind == "motion" and n.alert]
    assert len(alerts) == 2 and all("cycle: steps" in a for a in alerts)
    assert "cannot run under course: units wait on each other in a cycle" in g.caption


def test_course_trees_that_cannot_run(course10_ctx, course10):
    """macaroni by H1: three units in a cycle; whipped cream by H1: units that need their own output."""
    mac = result_graph(course_tree(course10_ctx, course10[2], "macaroni", "h1"), course10_ctx)
    red = {n.title: n.alert for n in mac.nodes if n.kind == "motion" and n.alert}
    assert set(red) == {"1. pick-and-place", "3. pour", "4. remove"}     # H1's tree in its post-order
    assert all(a == "cycle: steps 1 -> 4 -> 3 -> 1" for a in red.values())
    cream = result_graph(course_tree(course10_ctx, course10[2], "whipped cream", "h1"), course10_ctx)
    red = {n.title: n.alert for n in cream.nodes if n.kind == "motion" and n.alert}
    assert "1. pour and blend" in red and "which only it makes" in red["1. pour and blend"]
    assert any("only the unit taking it makes it" in n.alert for n in cream.nodes if n.kind != "motion")
    assert "cannot run under course" in cream.caption
    # a tree that runs has no red at all
    ok = result_graph(course_tree(course10_ctx, course10[2], "macaroni", "ilp"), course10_ctx)
    assert ok.counts()["alerts"] == 0 and "cannot run" not in ok.to_dot()


def test_cli_render_of_trees_that_cannot_run_warns_and_draws_red(capsys, tmp_path):
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run(capsys, "render", "--data", d, "--goal", "macaroni", "--method", "h1", "-o", tmp_path / "m.dot")
    # drawn, and exit 1: the tree cannot run (cannot_run), as retrieve and validate exit
    assert rc == 1 and "warning: the tree cannot run under course: units wait on each other" in err
    assert (tmp_path / "m.dot").read_text().count(f'fillcolor="{COLOURS["alert"][0]}"') == 3
    tree = tmp_path / "mac.txt"
    run(capsys, "retrieve", "--data", d, "--goal", "macaroni", "--method", "h1", "-o", tree, "--quiet")
    rc, out, err = run(capsys, "render", "--tree", tree, "--data", d, "--goal", "macaroni", "-o", tmp_path / "t.dot")
    dot = (tmp_path / "t.dot").read_text()
    assert rc == 1 and "warning: the tree cannot run" in err and "drawn in file order" in dot
    assert dot.count(f'fillcolor="{COLOURS["alert"][0]}"') == 3 and "cycle: steps 1 -&gt; 4 -&gt; 3 -&gt; 1" in dot


# -- neighbourhoods ----------------------------------------------------------------------------------

def test_neighbourhood_prefers_specific_objects_and_counts_what_it_leaves_out():
    c, s, hub = o("c", ["done"]), o("s", ["special"]), o("bowl", ["empty"])
    units = [U((hub, s), "make", (c,)), U((o("x"),), "prepare", (s,))]
    units += [U((hub, o(f"i{k}")), "fill", (o(f"j{k}"),)) for k in range(5)]
    foon = Foon.from_units(units)
    centre = foon.object_id[c]
    hood = neighbourhood(foon, [centre], levels=2, max_units=2)
    assert hood.unit_ids == [0, 1]                  # through s (one producer) before the bowl (six users)
    assert hood.truncated == 5 and hood.left_out == [(foon.object_id[hub], 5)]
    assert hood.summary(foon) == ("5 more units within 2 levels left out (5 through bowl (empty)); "
                                  "raise --max-units to draw them")
    g, _ = neighbourhood_graph(foon, [centre], levels=2, max_units=2)
    assert "5 more units within 2 levels left out" in g.caption and g.compact
    with pytest.raises(FoonError):
        neighbourhood(foon, [centre], levels=1, max_units=0)


def test_cli_around_is_capped_with_a_note(capsys, tmp_path):
    need_graphviz()
    d = need_shared("foon", "course-2021-10")
    out = tmp_path / "around.png"
    rc, _, err = run(capsys, "render", "--data", d, "--around", "whipped cream", "--levels", "2", "-o", out)
    assert rc == 0 and "warning: drew 12 units; " in err and "left out (" in err and "through bowl (empty)" in err
    width, height = png_size(out)
    assert width * height < 4837 * 7436 / 10                 # a tenth of the area it had
    assert width <= SCREEN, (width, height)                  # LR was 2593 px: its parts are TB panels now
    rc, _, _ = run(capsys, "render", "--data", d, "--around", "whipped cream", "--levels", "2", "--layout", "plain",
                   "-o", tmp_path / "plain.png")
    assert rc == 0 and png_size(tmp_path / "plain.png")[0] > SCREEN      # what plain gives, kept on request
    rc, _, _ = run(capsys, "render", "--data", d, "--around", "whipped cream", "--levels", "2", "-o", tmp_path / "a.svg")
    texts, _ = svg_texts((tmp_path / "a.svg").read_bytes())
    assert rc == 0 and any("more units within 2 levels left out" in t for t in texts)


def test_a_neighbourhood_is_cut_only_into_its_connected_parts():
    need_graphviz()
    # two parts: a -> cut -> b and x -> fry -> y; each part is a panel titled by its unit numbers
    a, b, x, y = o("a"), o("b"), o("x"), o("y")
    foon = Foon.from_units([U((a,), "cut", (b,)), U((x,), "fry", (y,))])
    g, _ = neighbourhood_graph(foon, [foon.object_id[b], foon.object_id[y]], layout="panels")
    panels = g.panels(measure=True)
    assert [p.title for p in panels] == ["unit #1", "unit #2"]
    assert sorted(n.title for p in panels for n in p.nodes) == sorted(n.title for n in g.nodes)
    assert "rankdir=TB" in g.to_dot(measure=True) and "rankdir=LR" in g.to_dot()   # panels TB, plain LR
    g, _ = neighbourhood_graph(foon, [foon.object_id[b]], layout="auto")
    assert g.panels(measure=True) == []                          # narrow: plain


def test_a_neighbourhood_box_of_inputs_says_what_green_means_there():
    need_graphviz()
    # a drawing around an object knows no kitchen: its green inputs are made by no drawn unit, and a
    # box of many of them says so (it said "from the kitchen", listing objects no kitchen holds)
    spices = tuple(o(f"spice {i}", ["ground"]) for i in range(6))
    foon = Foon.from_units([U(spices, "mix", (o("blend"),)), U((o("x"),), "fry", (o("y"),))])
    g, _ = neighbourhood_graph(foon, [foon.object_id[o("blend")], foon.object_id[o("y")]], layout="panels")
    box, = (n for p in g.panels(measure=True) for n in p.nodes if n.kind == "kitchen")
    assert box.title == "made by no drawn unit" and "green: made by no drawn unit" in g.caption
    assert "from the kitchen" not in g.to_dot(measure=True)


# -- hostile labels ---------------------------------------------------------------------------------------

HOSTILE = ["egg\n#x", "a\rb", "\x00nul", "\x1besc", "f\x0cf", "v\x0bt", "tab\there", '"; rankdir=LR; x="',
           "<script>alert(1)</script>", "&amp; &lt; &#38; & &#x0;", "\\N \\G \\L \\n \\", "}{][", "'quoted'",
           "x" * 10_000, "\ud800 lone", "a\udfffb", "tomato 🍅", "\u202eRTL", "ls\u2028ps\u2029", "d\x7fel",
           "n\x85el", "\ufffe\uffff", "spaced  out", "<b>bold</b>", "]]>", "<!-- c -->", "a;b,c=d", '\\"', "<<>>",
           "%s {0}", "-> m0"]


@pytest.mark.parametrize("label", HOSTILE, ids=lambda s: repr(s[:12]))
def test_hostile_labels_cannot_break_the_dot_text(label):
    a, b = o(label, [label], [label], label), o("out", [label])
    g = tree_graph([U((a,), label, (b,))], goal=b, title=label)
    dot = g.to_dot()
    # the text itself: no raw control character, every quoted string closed, no string too long
    assert not re.search("[\x00-\x08\x0b-\x1f\x7f-\x9f\ud800-\udfff]", dot)
    assert max(len(line) for line in dot.splitlines()) < 16_000
    assert len(re.findall(r"^  \w+ \[label=", dot, re.M)) == len(g.nodes)
    assert dot_string(label).startswith('"') and not re.search(r'(?<!\\)"', dot_string(label)[1:-1])


@pytest.mark.parametrize("label", HOSTILE, ids=lambda s: repr(s[:12]))
def test_hostile_labels_come_back_from_the_svg(label):
    """dot parses the text, and every label shows as its visible form (control characters as \\xNN)."""
    need_graphviz()
    a, b = o(label, [label], [label], label), o("out", [label])
    g = tree_graph([U((a,), label, (b,))], goal=b, title=label)
    texts, tips = svg_texts(g.svg())
    assert clip(a.label) in texts                              # the object's label
    assert clip(f"1. {label}") in texts                        # the motion
    assert all(clip(line) in texts for line in object_detail(a) + object_detail(b))       # states, contents
    assert any(line.startswith(clip(label, 150)[:40]) for line in texts)                 # the title
    assert tooltip_text(a.describe()) in tips                  # the whole object, in its tooltip
    assert all(len(t) <= TOOLTIP_CHARS + 80 for t in tips)
    if len(a.describe()) > TOOLTIP_CHARS:
        assert any("more characters; Graphviz limit" in t for t in tips)


def test_visible_forms_are_documented():
    assert visible("a\x00b\x1b\n") == "a\\x00b\\x1b\\x0a"
    assert visible("\ud800") == "\\ud800" and visible("ok é 🍅") == "ok é 🍅"
    assert clip("y" * 100) == "y" * (LINE_CHARS - 1) + "…"
    assert tooltip_text("z" * 20_000).endswith("… (cut here: 18,000 more characters; Graphviz limit)")
    # "\N" would be the node's name in Graphviz: the backslash is written so that it stays a backslash
    assert dot_string("\\N") == '"' + "\\" * 4 + 'N"'


def test_a_16384_character_tooltip_is_drawn(tmp_path):
    need_graphviz()
    big = o("bowl", ingredients=[f"ingredient {i}" for i in range(2000)])          # describe(): ~30,000 chars
    g = tree_graph([U((big,), "stir", (o("soup", ["hot"]),))])
    out = g.write(tmp_path / "big.svg")
    _, tips = svg_texts(out.path.read_bytes())
    assert out.complete and any(t.endswith("more characters; Graphviz limit)") for t in tips)


# -- Graphviz failures ---------------------------------------------------------------------------------

def test_a_graphviz_failure_is_a_clear_error(tmp_path):
    need_graphviz()
    with pytest.raises(GraphvizError, match=r"could not draw .*bad\.svg \(exit 1\): .*not well-formed") as e:
        write_picture("digraph { a [label=<x\x1by>]; }", tmp_path / "bad.svg")
    assert isinstance(e.value, FoonError) and not (tmp_path / "bad.svg").exists()


def test_no_output_from_graphviz_is_an_error(tmp_path, monkeypatch):
    graphviz = pytest.importorskip("graphviz")
    monkeypatch.setattr(graphviz.Source, "pipe", lambda self, **kw: b"")
    with pytest.raises(GraphvizError, match="drew nothing"):
        write_picture("digraph { a; }", tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_cli_graphviz_failure_exits_2_without_a_traceback(capsys, tmp_path, monkeypatch):
    need_graphviz()
    monkeypatch.setattr(Graph, "to_dot", lambda self, measure=False: "digraph { a [label=<\x0c>]; }")
    rc, out, err = run(capsys, "render", "--goal", "tea cup", "-o", tmp_path / "tea.svg")
    assert rc == 2 and err.startswith("error: Graphviz's dot could not draw") and "Traceback" not in err
    assert "not well-formed" in err and not (tmp_path / "tea.svg").exists()


# -- Jupyter --------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def models_ws():
    return load("models")


def test_graph_shows_inline_in_jupyter(models_ws):
    need_graphviz()
    g = models_ws.picture(models_ws.retrieve("tea cup", method="ilp"))
    svg = g._repr_svg_()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg and "9. stir" in svg
    assert len(repr(g)) < 200 and repr(g).startswith("<Graph: 9 motions")


def test_graph_without_graphviz_falls_back_to_text(models_ws, monkeypatch, tmp_path):
    g = models_ws.picture(models_ws.retrieve("tea cup", method="ilp"))
    monkeypatch.setitem(sys.modules, "graphviz", None)               # import graphviz -> ImportError
    assert g._repr_svg_() is None
    monkeypatch.delitem(sys.modules, "graphviz")
    pytest.importorskip("graphviz")
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))        # the package, but no dot program
    assert g._repr_svg_() is None


def test_graph_write_saves_every_format(models_ws, tmp_path):
    need_graphviz()
    g = models_ws.picture(models_ws.retrieve("whipped cream", method="ilp"))
    magic = {"svg": b"<?xml", "png": b"\x89PNG", "pdf": b"%PDF", "dot": b"digraph foon {"}
    for fmt, head in magic.items():
        out = g.write(tmp_path / f"cream.{fmt}")
        assert out.complete and out.format == fmt and out.path.read_bytes().startswith(head)
    with pytest.raises(FoonError, match=r"\.svg, \.png"):
        g.write(tmp_path / "cream.jpg")


def test_picture_of_units_validates_them(models_ws):
    res = models_ws.retrieve("tea cup", method="ilp")
    g = models_ws.picture(list(reversed(res.units)), goal="tea cup")       # put back in an order that runs
    assert [n.title for n in g.nodes if n.kind == "motion"][0] == "1. turn on" and g.counts()["alerts"] == 0
    broken = models_ws.picture(res.units[1:], goal="tea cup")             # the faucet is never turned on
    assert broken.counts()["alerts"] >= 1 and "cannot run" in broken.caption


# -- a tree of no units ---------------------------------------------------------------------------------

@pytest.mark.parametrize("method", ["ilp", "h1", "iddfs"])
def test_a_goal_already_in_the_kitchen_is_drawn_on_hand(capsys, tmp_path, method):
    """models/ with whipped cream in its kitchen: every method's tree has no units, and the picture
    shows the goal as a kitchen object (green, double border) with a caption saying it is on hand."""
    import json
    import shutil

    from foon_opt.defaults import default_paths

    paths = default_paths()
    for key in ("foon", "goals", "profile", "utensils"):
        shutil.copy(paths[key], tmp_path / paths[key].name)
    goals = json.loads(paths["goals"].read_text())
    cream = next(g for g in goals if g["label"] == "whipped cream")
    kitchen = json.loads(paths["kitchen"].read_text()) + [cream]
    (tmp_path / "kitchen.json").write_text(json.dumps(kitchen))
    rc, out, err = run(capsys, "render", "--data", tmp_path, "--goal", "whipped cream", "--method", method, "--json",
                       "-o", tmp_path / "cream.dot")
    assert rc == 0 and json.loads(out)["units"] == 0 and json.loads(out)["counts"]["objects"] == 1
    dot = (tmp_path / "cream.dot").read_text()
    (node,) = [line for line in dot.splitlines() if line.startswith("  o")]
    assert "<i>on hand: in the kitchen</i>" in node and "peripheries=2" in node
    assert f'fillcolor="{COLOURS["start"][0]}"' in node and "the goal is on hand in the kitchen" in dot
    need_graphviz()
    run(capsys, "render", "--data", tmp_path, "--goal", "whipped cream", "--method", method, "-o", tmp_path / "c.svg")
    texts, tips = svg_texts((tmp_path / "c.svg").read_bytes())
    assert "whipped cream" in texts and "on hand: in the kitchen" in texts
    assert any("the goal is on hand in the kitchen" in t for t in texts)
    assert "whipped cream (whipped; contains heavy cream, sugar; in [mixing bowl])" in tips


def test_a_tree_of_no_units_for_a_goal_not_on_hand_shows_it_missing(models_ws):
    g = models_ws.picture([], goal="whipped cream")
    (node,) = g.nodes
    assert node.kind == "missing" and node.title == "whipped cream" and "not in the kitchen" in node.alert
    assert "cannot run under course: the goal whipped cream" in g.caption and "on hand" not in g.to_dot()
    assert tree_graph([], goal=node.obj).nodes[0].note == "no steps"          # on hand or not: not known


def test_every_picture_format_is_the_same_bytes_twice(models_ws, tmp_path, monkeypatch):
    # cairo stamps a PDF with the time of drawing: two drawings a second apart must still match
    need_graphviz()
    import foon_opt.present.picture as picture
    monkeypatch.setenv("TZ", "America/New_York")     # cairo writes the local offset (-05'00) outside UTC
    g = models_ws.picture(models_ws.retrieve("whipped cream", method="ilp"))
    for fmt in ("svg", "png", "pdf"):
        first = g.write(tmp_path / f"a.{fmt}").path.read_bytes()
        real = picture.pipe_dot
        monkeypatch.setattr(picture, "pipe_dot", lambda *a: re.sub(rb"D:\d{14}", b"D:20991231235959", real(*a)))
        second = g.write(tmp_path / f"b.{fmt}").path.read_bytes()
        monkeypatch.setattr(picture, "pipe_dot", real)
        assert first == second, fmt
    assert b"/CreationDate (D:19700101000000Z)" in first


def test_a_tree_drawn_without_a_goal_ends_in_made_objects_not_by_products():
    """A course tree file marks no goal: its last step's outputs are the tree's end."""
    from foon_opt.model import FunctionalUnit as U
    from foon_opt.model import ObjectNode as O
    from foon_opt.present.render import tree_graph

    bread, toast, knife = O.make("bread", ["sliced"]), O.make("bread", ["toasted"]), O.make("knife")
    units = [U((bread, knife), "toast", (toast, knife))]
    kinds = {n.obj: n.kind for n in tree_graph(units).nodes if n.obj is not None}
    assert kinds[toast] == "made"
    assert "no goal given: the last step's outputs are blue" in tree_graph(units).caption
    assert {n.obj: n.kind for n in tree_graph(units, goal=toast).nodes if n.obj is not None}[toast] == "goal"


def test_render_tree_without_a_goal_says_it_is_not_judged(capsys, tmp_path):
    d = need_shared("foon", "course-2021-10")
    tree = tmp_path / "mac.txt"
    run(capsys, "retrieve", "--data", d, "--goal", "macaroni", "--method", "h1", "-o", tree, "--quiet")
    rc, out, err = run(capsys, "render", "--tree", tree, "--data", d, "-o", tmp_path / "t.dot")
    assert rc == 0 and "drawn without being judged; give --goal LABEL" in err and (tmp_path / "t.dot").is_file()
