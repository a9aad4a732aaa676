"""Pictures (render.py) and step-by-step recipes (steps.py), and their subcommands
``foon-opt render`` and ``foon-opt retrieve --steps``.

The DOT text is checked node by node (kinds, colours, the goal's double border, edges in
execution order); pictures are made with the real ``dot`` and the SVG parsed back. A test
that needs Graphviz is skipped when it is missing on a developer machine, and fails on CI.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from cases import CASES
from conftest import run_cli as run

from foon_opt import (
    Context,
    read_foon,
    read_goals,
    read_kitchen,
    read_profile,
    read_utensils,
    resolve_goal,
    retrieve,
)
from foon_opt.defaults import default_paths
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.present.around import neighbourhood, neighbourhood_graph
from foon_opt.present.render import (
    COLOURS,
    available_objects,
    object_detail,
    tree_graph,
    write_picture,
)
from foon_opt.present.steps import phrase, recipe, result_recipe

o = ObjectNode.make
M = default_paths()
SVG = "{http://www.w3.org/2000/svg}"
NODE_LINE = re.compile(r"^  (\w+) \[label=")
EDGE_LINE = re.compile(r"^  (\w+) -> (\w+)")


def need_graphviz():
    """Skip (fail on CI) unless the graphviz package and the dot program are both there."""
    try:
        import graphviz  # noqa: F401
    except ImportError:
        graphviz = None
    if graphviz is None or shutil.which("dot") is None:
        msg = "Graphviz missing (pip install graphviz; apt-get install graphviz)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)




@pytest.fixture(scope="module")
def models():
    foon = read_foon(M["foon"])
    ctx = Context(foon, frozenset(read_kitchen(M["kitchen"])), read_profile(M["profile"]), "course",
                  read_utensils(M["utensils"]))
    return ctx, read_goals(M["goals"])


def tree_of(ctx, goals, label, method="ilp", **options):
    goal = resolve_goal(ctx.foon, label, goals)
    return retrieve(ctx, ctx.foon.object_id[goal], method, **options)


def draw(ctx, res, **kw):
    return tree_graph(res.units, goal=res.goal, rates=[ctx.rates[u] for u in res.unit_ids],
                      available=available_objects(res.units, ctx.kitchen, ctx.semantics), **kw)


def dot_nodes(dot: str) -> dict[str, str]:
    """node id -> its attribute line, from the DOT text."""
    return {m.group(1): line for line in dot.splitlines() if (m := NODE_LINE.match(line))}


def dot_edges(dot: str) -> list[tuple[str, str]]:
    return [(m.group(1), m.group(2)) for line in dot.splitlines() if (m := EDGE_LINE.match(line))]


def svg_node_count(path: Path) -> tuple[int, str]:
    root = ET.parse(path).getroot()
    nodes = [g for g in root.iter(f"{SVG}g") if g.get("class") == "node"]
    text = " ".join(t.text or "" for t in root.iter(f"{SVG}text"))
    return len(nodes), text


# -- the graph of a tree ------------------------------------------------------------------------------

def test_tea_tree_nodes_colours_and_goal(models):
    ctx, goals = models
    res = tree_of(ctx, goals, "tea cup")
    g = draw(ctx, res)
    c = g.counts()
    assert c["motions"] == 9 == res.n_units
    # the kitchen items the recipe starts from are exactly the green start nodes (plus one tool use)
    rec = result_recipe(res, ctx)
    assert c["start"] == len(rec.kitchen_items) == 6 and c["tools"] == 1
    dot = g.to_dot()
    lines = dot_nodes(dot)
    assert len(lines) == len(g.nodes)
    motion_fill, start_fill, made_fill = COLOURS["motion"][0], COLOURS["start"][0], COLOURS["made"][0]
    assert sum(f'fillcolor="{motion_fill}"' in l for l in lines.values()) == 9
    assert sum(f'fillcolor="{start_fill}"' in l for l in lines.values()) == 6
    assert sum(f'fillcolor="{made_fill}"' in l for l in lines.values()) == c["made"] - 1 - sum(
        n.kind == "byproduct" for n in g.nodes)
    goal_lines = [l for l in lines.values() if "peripheries=2" in l]
    assert len(goal_lines) == 1 and f'fillcolor="{COLOURS["goal"][0]}"' in goal_lines[0]
    assert "tea cup" in goal_lines[0] and "sweetened tea" in goal_lines[0]
    # motions carry the step number and the success rate
    assert "<b>4. pour</b>" in dot and ">0.90<" in dot and ">0.60<" in dot
    # every edge joins drawn nodes; every motion has an input and an output
    edges = dot_edges(dot)
    assert len(edges) == c["edges"] and {x for e in edges for x in e} <= set(lines)
    for i in range(9):
        assert any(h == f"m{i}" for _, h in edges) and any(t == f"m{i}" for t, _ in edges)


def test_intermediate_objects_are_drawn_once_and_edges_run_down_the_steps(models):
    ctx, goals = models
    for label in ("tea cup", "macaroni", "whipped cream", "salad", "scrambled egg"):
        res = tree_of(ctx, goals, label)
        g = draw(ctx, res)
        by_id = {n.id: n for n in g.nodes}
        made_by = {h: int(t[1:]) for t, h, _ in g.edges if t.startswith("m")}
        for t, h, kind in g.edges:
            if kind == "in" and t in made_by:
                assert made_by[t] < int(h[1:]), (label, by_id[t].tooltip)   # made before it is used
        # an object made by one unit and used by a later one has exactly one node
        for i, u in enumerate(res.units):
            for x in u.outputs:
                if any(x in v.inputs for v in res.units[i + 1:]) and x not in u.inputs:
                    assert sum(n.tooltip == x.describe() and n.kind != "tool" for n in g.nodes) >= 1
                    assert sum(n.tooltip == x.describe() and n.kind in ("made", "goal") for n in g.nodes) == 1


def test_a_kitchen_object_made_again_later_is_a_second_node(models):
    ctx, goals = models
    g = draw(ctx, tree_of(ctx, goals, "tea cup"))
    kettle = [n.kind for n in g.nodes if n.tooltip == "kettle (empty)"]
    assert sorted(kettle) == ["byproduct", "start"]      # in the kitchen, and left behind by pour


def test_a_cycle_stays_visible():
    # p needs q, q needs p: without p in the kitchen the two units point at each other
    case = CASES[0]
    units = case.units[:2]
    g = tree_graph(units, available=frozenset(case.kitchen))
    p_nodes = [n for n in g.nodes if n.title == "p"]
    assert len(p_nodes) == 1 and p_nodes[0].kind == "made"
    ids = {n.title: n.id for n in g.nodes if n.kind != "motion"}
    assert (ids["p"], "m0", "in") in g.edges and ("m1", ids["p"], "out") in g.edges


def test_tools_given_back_unchanged_are_drawn_per_unit():
    knife, board = o("knife"), o("cutting board")
    a, b = o("tomato", ["whole"]), o("cucumber", ["whole"])
    sa, sb = o("tomato", ["sliced"]), o("cucumber", ["sliced"])
    mix = o("salad", ["mixed"])
    units = [U((a, knife, board), "slice", (sa, knife, board)), U((b, knife, board), "slice", (sb, knife, board)),
             U((sa, sb), "mix", (mix,))]
    g = tree_graph(units, goal=mix)
    c = g.counts()
    assert c["tools"] == 4 and c["objects"] == 5 and c["motions"] == 3
    assert sum(1 for _, _, k in g.edges if k == "tool") == 4
    assert 'style="filled,dashed"' in g.to_dot()


def test_labels_are_compact():
    bowl = o("mixing bowl", ["mixed"], [f"ingredient {i}" for i in range(12)], "counter")
    lines = object_detail(bowl)
    assert len(lines) == 2 and lines[0] == "mixed; in [counter]" and "more}" in lines[1]
    assert object_detail(o("knife")) == []
    g = tree_graph([U((bowl,), "stir", (o("salad", ["done"]),))])
    dot = g.to_dot()
    # the label on one line, the details in a smaller font; the full object in the tooltip
    assert '<font point-size="9"' in dot and f'tooltip="{bowl.describe()}"' in dot


def test_html_is_escaped():
    g = tree_graph([U((o("a<b", ["x&y"]),), "cut", (o("c>d", ["z"]),))])
    dot = g.to_dot()
    assert "a&lt;b" in dot and "x&amp;y" in dot and "c&gt;d" in dot


# -- neighbourhoods --------------------------------------------------------------------------------

def test_neighbourhood_levels_and_limit():
    case = next(c for c in CASES if c.name == "shared")
    ctx = case.context()
    foon = ctx.foon
    cut = foon.object_id[o("c", ["cut"])]
    assert neighbourhood(foon, [cut], 1).unit_ids == [0, 1, 2]        # its producer and both consumers
    assert neighbourhood(foon, [cut], 2).unit_ids == [0, 1, 2, 3]
    small = neighbourhood(foon, [cut], 2, max_units=2)
    assert len(small.unit_ids) == 2 and small.truncated >= 1
    g, hood = neighbourhood_graph(foon, [cut], 1)
    centre = [n for n in g.nodes if n.kind == "centre"]
    assert len(centre) == 1 and centre[0].title == "c" and g.counts()["motions"] == 3
    assert "#1 cut" in [n.title for n in g.nodes if n.kind == "motion"]
    with pytest.raises(ValueError):
        neighbourhood(foon, [cut], 0)


# -- pictures ------------------------------------------------------------------------------------------

def test_svg_and_png_are_made_and_parse(models, tmp_path):
    need_graphviz()
    ctx, goals = models
    g = draw(ctx, tree_of(ctx, goals, "whipped cream", objective="reliability"), title="whipped cream test")
    out = write_picture(g.to_dot(), tmp_path / "cream.svg")
    assert out.complete and out.format == "svg" and out.path == tmp_path / "cream.svg"
    n, text = svg_node_count(out.path)
    assert n == len(g.nodes) and "whipped cream test" in text and "5. blend" in text
    png = write_picture(g.to_dot(), tmp_path / "cream.png")
    data = png.path.read_bytes()
    assert png.complete and data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert 300 < width < 3000 and 200 < height < 3000
    dot = write_picture(g.to_dot(), tmp_path / "cream.dot")
    assert dot.complete and dot.path.read_text().startswith("digraph foon {")
    assert not list(tmp_path.glob(".*.tmp"))          # atomic writes leave nothing behind


def test_missing_dot_writes_dot_and_says_so(models, tmp_path, monkeypatch):
    pytest.importorskip("graphviz")
    ctx, goals = models
    g = draw(ctx, tree_of(ctx, goals, "tea cup"))
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))
    out = write_picture(g.to_dot(), tmp_path / "tea.png")
    assert not out.complete and out.path == tmp_path / "tea.dot" and out.format == "dot"
    assert "'dot'" in out.message and "apt-get install graphviz" in out.message and "-Tpng" in out.message
    assert out.path.read_text() == g.to_dot() and not (tmp_path / "tea.png").exists()


def test_missing_graphviz_package_writes_dot(tmp_path, monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "graphviz", None)        # import graphviz -> ImportError
    g = tree_graph([U((o("a", ["x"]),), "cut", (o("b", ["y"]),))])
    out = write_picture(g.to_dot(), tmp_path / "t.svg")
    assert not out.complete and out.path.suffix == ".dot" and "foon-opt[render]" in out.message


def test_bad_suffix_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"\.svg, \.png"):
        write_picture("digraph {}", tmp_path / "x.jpg")


def test_greek_salad_h1_35_units(course10_ctx, course10, tmp_path):
    """The paper's largest tree: every unit drawn, the knife as per-use tools, SVG parses."""
    ctx = course10_ctx
    goal = resolve_goal(ctx.foon, "greek salad", course10[2])
    res = retrieve(ctx, ctx.foon.object_id[goal], "h1")
    assert res.n_units == 35
    g = draw(ctx, res, title="greek salad h1")
    c = g.counts()
    assert c["motions"] == 35 and c["tools"] >= 8
    assert not any(n.title == "knife" and n.kind == "start" for n in g.nodes)
    assert all(len(n.detail) <= 2 for n in g.nodes)
    need_graphviz()
    dot = g.to_dot()
    out = write_picture(dot, tmp_path / "greek.svg")
    n, text = svg_node_count(out.path)
    # panels: copies of kitchen objects and "from earlier steps" boxes besides (row anchors are invisible)
    drawn = sum(len(p.nodes) for p in g.panels())
    assert out.complete and n == drawn > len(g.nodes) and "35. pour" in text


# -- the render subcommand ------------------------------------------------------------------------

def test_cli_render_retrieved_tree(capsys, tmp_path):
    need_graphviz()
    rc, out, err = run(capsys, "render", "--goal", "tea cup", "--method", "ilp", "-o", tmp_path / "tea.svg")
    assert rc == 0 and out == "" and "wrote" in err
    n, text = svg_node_count(tmp_path / "tea.svg")
    assert n == 9 + 6 + 1 + 15 and "9. stir" in text and "ilp, 9 units" in text


def test_cli_render_dot_on_stdout_and_json(capsys, tmp_path):
    rc, out, err = run(capsys, "render", "--goal", "whipped cream", "--method", "h2")
    assert rc == 0 and out.startswith("digraph foon {") and len(dot_nodes(out)) > 3
    assert sum(f'fillcolor="{COLOURS["motion"][0]}"' in l for l in dot_nodes(out).values()) == 3
    rc, out, err = run(capsys, "render", "--goal", "whipped cream", "--method", "h1", "-o", tmp_path / "c.dot",
                       "--json")
    info = json.loads(out)
    assert rc == 0 and info["complete"] and info["counts"]["motions"] == 5 and info["units"] == 5
    assert Path(info["written"]).read_text().startswith("digraph")


def test_cli_render_tree_file_and_around(capsys, tmp_path):
    tree = tmp_path / "mac.txt"
    rc, _, _ = run(capsys, "retrieve", "--goal", "macaroni", "--method", "h1", "-o", tree)
    assert rc == 0
    rc, out, err = run(capsys, "render", "--tree", tree, "--goal", "macaroni", "--data", "models",
                       "-o", tmp_path / "mac.dot")
    dot = (tmp_path / "mac.dot").read_text()
    assert rc == 0 and "<b>9. cook</b>" in dot and ">0.30<" in dot and "peripheries=2" in dot
    rc, out, err = run(capsys, "render", "--around", "mixing bowl", "--levels", "1", "-o", tmp_path / "bowl.dot",
                       "--json")
    info = json.loads(out)
    assert rc == 0 and info["units"] >= 3 and info["centres"] == len(
        [x for x in read_foon(M["foon"]).objects if x.label == "mixing bowl"])
    assert f'fillcolor="{COLOURS["centre"][0]}"' in (tmp_path / "bowl.dot").read_text()


@pytest.mark.parametrize("quiet", [[], ["-q"]])
def test_cli_render_without_dot_exit_4(capsys, tmp_path, monkeypatch, quiet):
    """The error that makes the command fail is said under -q too (-q silences notes, not errors)."""
    pytest.importorskip("graphviz")
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))
    rc, out, err = run(capsys, "render", "--goal", "tea cup", "-o", tmp_path / "tea.svg", *quiet)
    assert rc == 4 and "'dot'" in err and (tmp_path / "tea.dot").is_file()
    assert err.startswith("error: Graphviz's 'dot' program was not found") and "Install Graphviz" in err
    assert ("\nwrote " in err) != bool(quiet)          # the note on what was written is a note


def test_cli_render_all_goals_without_dot_says_so_under_quiet(capsys, tmp_path, monkeypatch):
    pytest.importorskip("graphviz")
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))
    rc, out, err = run(capsys, "render", "--all-goals", "-o", f"{tmp_path / 'pics'}/", "-q")
    assert rc == 4 and err.startswith("error: Graphviz's 'dot' program was not found") and err.count("\n") == 1


@pytest.mark.parametrize("argv, needle", [
    (["render"], "render needs --goal"),
    (["render", "--goal", "tea cup", "-o", "x.jpg"], ".svg, .png"),
    (["render", "--around", "unicorn"], "unicorn"),
    (["render", "--tree", "a.txt", "--around", "bowl"], "only one of"),
])
def test_cli_render_mistakes(capsys, argv, needle):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and needle in err and "Traceback" not in err and out == ""


# -- steps -----------------------------------------------------------------------------------------

def test_phrases_follow_the_moved_object():
    cup_water, pot = o("measuring cup", ingredients=["water"]), o("pot", ["empty"])
    assert phrase(U((cup_water, pot), "pour", (o("pot", ingredients=["water"]), o("measuring cup", ["empty"])))) \
        == "pour water from measuring cup into pot"
    onion = o("onion", ["sliced"], container="cutting board")
    assert phrase(U((onion, o("bowl", ["empty"])), "pick-and-place",
                    (o("onion", ["sliced"], container="bowl"), o("bowl", ingredients=["onion"])))) \
        == "pick-and-place onion from cutting board into bowl"
    assert phrase(U((o("pot", ["full"]), o("stove", ["off"])), "pick-and-place",
                    (o("pot", ["full"], container="stove"),)), frozenset({"pot", "stove"})) \
        == "pick-and-place pot onto stove"
    salt = o("salt", ["granulated"], container="shaker")
    assert phrase(U((o("pot", ingredients=["water"]), salt), "sprinkle",
                    (o("pot", ingredients=["salt", "water"]), salt))) == "sprinkle salt from shaker into pot"
    knife = o("knife")
    assert phrase(U((o("tomato", ["whole"], container="cutting board"), knife), "slice",
                    (o("tomato", ["sliced"], container="cutting board"),)), frozenset({"knife", "cutting board"})) \
        == "slice tomato on cutting board with knife"
    # nothing to hold on to: the unit itself
    wipe = U((knife,), "wipe", (knife,))
    assert phrase(wipe) == "wipe: knife -> knife"


def test_recipe_lists_the_kitchen_first_and_numbers_the_steps(models):
    ctx, goals = models
    res = tree_of(ctx, goals, "macaroni")
    rec = result_recipe(res, ctx)
    lines = rec.lines()
    assert lines.index("From the kitchen:") < lines.index("Steps:")
    items = lines[lines.index("From the kitchen:") + 1:lines.index("Steps:")]
    assert "  - macaroni (uncooked; in [box])" in items and "  - pot (empty)" in items
    steps = lines[lines.index("Steps:") + 1:-1]
    assert [int(s.split(".")[0]) for s in steps] == list(range(1, 10))
    # the stove is turned on once the pot is on it (pick-and-place takes the stove off)
    assert steps[2:5] == ["  3. pour water from measuring cup into pot; success 0.90",
                          "  4. pick-and-place pot onto stove; success 0.80", "  5. turn on stove; success 0.95"]
    assert "  8. pour macaroni from box into pot; success 0.90" in steps
    assert lines[-1] == f"All steps succeed with probability {res.reliability:.3g}."
    d = rec.to_dict()
    assert d["steps"][2] == {"step": 3, "text": "pour water from measuring cup into pot", "success": 0.9,
                             "unit_id": rec.unit_ids[2]}


def test_recipe_names_what_is_missing():
    a, g = o("a", ["raw"]), o("g", ["done"])
    b = o("b", ["raw"])
    rec = recipe([U((a, b, o("spoon")), "mix", (g,))], {a}, g, "course")
    assert rec.kitchen_items == [a] and rec.missing == [b] and [t.label for t in rec.tools] == ["spoon"]
    text = rec.text()
    assert "MISSING" in text and "  - b (raw)" in text and "spoon" in text
    strict = recipe([U((a, b, o("spoon")), "mix", (g,))], {a}, g, "strict")
    assert [m.label for m in strict.missing] == ["b", "spoon"]


def test_cli_retrieve_steps(capsys):
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", "h1", "--steps")
    assert rc == 0
    assert out.index("From the kitchen:") < out.index("Steps:")
    assert "  5. dip tea bag from tea box into tea cup; success 0.85" in out
    assert "  8. pour sugar from sugar bowl into tea cup; success 0.75" in out
    assert "turn on: faucet (off) -> faucet (on)" not in out           # sentences, not unit dumps
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "--steps", "--json")
    d = json.loads(out)
    assert rc == 0 and len(d["recipe"]["steps"]) == 9 and d["recipe"]["steps"][0]["text"] == "turn on faucet"


def test_greek_salad_steps(course10_ctx, course10):
    ctx = course10_ctx
    goal = resolve_goal(ctx.foon, "greek salad", course10[2])
    res = retrieve(ctx, ctx.foon.object_id[goal], "iddfs")
    rec = result_recipe(res, ctx)
    texts = [t for t, _ in rec.steps]
    assert len(texts) == 28
    assert "pour olive oil from bottle into bowl" in texts
    assert all(":" not in t for t in texts)                  # every unit got a sentence
    assert any(k.describe() == "olive oil (liquid; in [bottle])" for k in rec.kitchen_items)
    assert not rec.missing                                    # course semantics: the tree runs
    strict = result_recipe(res, ctx.with_semantics("strict"))
    assert "bottle (contains olive oil)" in [m.describe() for m in strict.missing]


def test_a_recipe_turns_the_mixer_off_after_the_mixing(capsys):
    # foon-111's whipped cream: the search's order turned the mixer off a step before the mix
    from conftest import need_shared, run_cli
    d = need_shared("foon", "foon-111")
    for method in ("ilp", "iddfs"):
        rc, out, err = run_cli(capsys, "-q", "retrieve", "--data", d, "--goal", "whipped cream", "--method", method,
                               "--steps")
        steps = [line.split(". ", 1)[1].split(";")[0] for line in out.splitlines() if re.match(r"  \d+\. ", line)]
        assert rc == 0 and steps.index("mix mixer in mixing bowl") < steps.index("turn off mixer in mixing bowl")
        assert steps.index("turn on mixer in mixing bowl") < steps.index("pour heavy cream from measuring cup into "
                                                                         "mixing bowl"), steps


def test_a_json_recipe_names_the_unit_of_each_step(capsys):
    from conftest import need_shared, run_cli
    rc, out, _ = run_cli(capsys, "-q", "retrieve", "--data", need_shared("foon", "foon-111"), "--goal", "whipped cream",
                         "--method", "ilp", "--steps", "--json")
    res = json.loads(out)
    steps = [s["unit_id"] for s in res["recipe"]["steps"]]
    assert rc == 0 and sorted(steps) == sorted(res["unit_ids"]) and steps != res["unit_ids"]   # reordered, same units


def test_all_goals_batches_name_each_goal_without_a_tree_that_runs(capsys, tmp_path):
    """render/export --all-goals exit 1 when a goal's tree cannot run or none exists: each such goal
    gets a stdout line with its file, status and why (the exit code alone named none)."""
    from conftest import need_shared, run_cli

    d = need_shared("foon", "course-2021-10")
    goals = json.loads((d / "goal_nodes.json").read_text())
    picked = tmp_path / "goals.json"
    picked.write_text(json.dumps([g for g in goals if g["label"] in ("whipped cream", "macaroni", "ice")]))
    rc, out, err = run_cli(capsys, "export", "--data", d, "--goals", picked, "--all-goals", "--method", "h1",
                           "--format", "official", "-o", f"{tmp_path / 'h1'}/", "-q")
    lines = out.splitlines()
    assert rc == 1 and len(lines) == 2 and all(" cannot_run: " in line for line in lines), out
    assert lines[1].startswith("macaroni  cannot_run: units wait on each other in a cycle")
    assert lines[1].endswith("(written all the same)") and (tmp_path / "h1" / "macaroni.txt").is_file()
    rc, out, err = run_cli(capsys, "export", "--data", d, "--goals", picked, "--all-goals", "--method", "ilp",
                           "--format", "official", "-o", f"{tmp_path / 'ilp'}/", "--json", "-q")
    failed = json.loads(out)["failed"]
    assert rc == 1 and [(f["file"], f["status"]) for f in failed] == [("whipped_cream", "unreachable")]
    assert failed[0]["why"].startswith("proved: no task tree exists (forward reachability from the kitchen). ")
    pytest.importorskip("graphviz")
    rc, out, err = run_cli(capsys, "render", "--data", d, "--goals", picked, "--all-goals", "--method", "h1",
                           "-o", f"{tmp_path / 'pics'}/", "-q")
    assert rc == 1 and [line.split(":")[0] for line in out.splitlines()] == \
        ["whipped_cream.svg  cannot_run", "macaroni.svg  cannot_run"]
    assert out.splitlines()[1].endswith("(drawn all the same)") and (tmp_path / "pics" / "macaroni.svg").is_file()


def test_rates_are_drawn_unless_every_rate_is_one(capsys, tmp_path):
    """No profile: a motion carries its step alone, and the legend says so; a profile of a default
    rate alone (every step 0.7) still draws its rates."""
    from conftest import run_cli

    star = tmp_path / "star.txt"
    star.write_text("*\t0.7\n")
    models = Path(__file__).resolve().parents[1] / "models"
    for profile, rate, legend in ((["--profile", star], "0.70", "(step, success rate)"), ([], None, "(step)")):
        out = tmp_path / "tea.dot"
        foon = ["--foon", models / "foon.txt", "--kitchen", models / "kitchen.json", "--goals", models / "goals.json"] \
            if not profile else []
        rc, _, err = run_cli(capsys, "render", *(foon or ["--data", models]), "--goal", "tea cup", "--method", "ilp",
                             *profile, "-o", out)
        text = out.read_text()
        assert rc == 0 and f"red: motion {legend}" in text, err
        rates = re.findall(r'color="#333333">([0-9.]+)</font>', text)       # a motion node's rate line
        assert (rates == [rate] * 9) if rate else rates == []
