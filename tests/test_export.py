"""Exports (io/export.py and ``foon-opt export``): official text and FOON JSON read back to the
same units, GraphML read back by networkx, and delete-free PDDL solved by pyperplan, whose
plan must be as short as the ILP's proven fewest-units tree.

pyperplan is an optional test dependency: the PDDL tests are skipped without it, and fail
on CI (CI=true).
"""
from __future__ import annotations

import json
import os
import re

import networkx as nx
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
    validate,
)
from foon_opt.defaults import default_paths
from foon_opt.export import (
    export_texts,
    format_graphml,
    format_pddl,
    plan_with_pyperplan,
    relevant_unit_ids,
    unit_of_action,
    write_export,
)
from foon_opt.retrieval.result import Status

M = default_paths()
MODELS = M["foon"].parent

# course-2021-10 goals whose relevant units keep pyperplan's breadth-first search fast
COURSE_GOALS = ("ice", "sweet potato", "macaroni", "vinaigrette", "rib", "breakfast muffin", "cocktail", "onigiri")


def need_pyperplan():
    try:
        import pyperplan  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            pytest.fail("pyperplan is missing (pip install pyperplan; it is in the test extra)")
        pytest.skip("pyperplan is not installed")




@pytest.fixture(scope="module")
def models():
    foon = read_foon(M["foon"])
    return foon, read_goals(M["goals"]), read_profile(M["profile"]), read_utensils(M["utensils"])


def models_ctx(models, semantics="course", kitchen="kitchen.json"):
    foon, _, profile, utensils = models
    return Context(foon, frozenset(read_kitchen(MODELS / kitchen)), profile, semantics, utensils)


# -- official text and FOON JSON ------------------------------------------------------------------

@pytest.mark.parametrize("fmt, suffix", [("official", ".txt"), ("foon-json", ".json")])
def test_text_exports_read_back_to_the_same_foon(models, tmp_path, fmt, suffix):
    foon = models[0]
    path = tmp_path / f"foon{suffix}"
    write_export(export_texts(fmt, foon), fmt, path)
    back = read_foon(path)
    assert back.n_units == foon.n_units == 39 and set(back.units) == set(foon.units)
    assert back.n_objects == foon.n_objects


def test_foon_json_is_the_foon_api_layout(models):
    text = export_texts("foon-json", models[0], [0, 1])[""]
    data = json.loads(text)
    assert list(data) == ["functional_units", "source", "identity"] and len(data["functional_units"]) == 2
    assert data["identity"] == "course"          # models/ is a course FOON; read back under its rule
    unit = data["functional_units"][1]
    assert unit["motion_node"]["motion_label"] == "fill"
    assert {n["object_label"] for n in unit["input_nodes"]} == {"kettle", "faucet"}


def test_tree_export_holds_the_tree_units(models):
    ctx = models_ctx(models)
    goal = resolve_goal(ctx.foon, "whipped cream", models[1])
    res = retrieve(ctx, ctx.foon.object_id[goal], "ilp", objective="reliability")
    text = export_texts("official", ctx.foon, res.unit_ids)[""]
    assert text.count("\nM") == 5 and "M" in text and "\tblend\t" in text


# -- GraphML -------------------------------------------------------------------------------------

def test_graphml_reads_back_with_networkx(models, tmp_path):
    ctx = models_ctx(models)
    foon = ctx.foon
    goal = foon.object_id[resolve_goal(foon, "tea cup", models[1])]
    path = tmp_path / "foon.graphml"
    path.write_text(format_graphml(foon, None, ctx, goal))
    g = nx.read_graphml(path)
    assert g.number_of_nodes() == foon.n_objects + foon.n_units
    assert g.number_of_edges() == sum(len(i) + len(o) for i, o in zip(foon.unit_inputs, foon.unit_outputs))
    units = [n for n, d in g.nodes(data=True) if d["kind"] == "unit"]
    assert len(units) == 39 and g.nodes["u0"]["motion"] == "turn on" and g.nodes["u0"]["success_rate"] == 0.95
    tea = g.nodes[f"o{goal}"]
    assert tea["goal"] is True and tea["label"] == "tea cup" and tea["states"] == "sweetened tea"
    assert tea["ingredients"] == "sugar; tea" and tea["container"] == ""          # lists flattened to strings
    assert all(isinstance(v, (str, int, float, bool)) for _, d in g.nodes(data=True) for v in d.values())
    # edges: inputs point into units, outputs out of them
    assert all(g.nodes[a]["kind"] == "object" for a, b, d in g.edges(data=True) if d["role"] == "input")
    assert all(g.nodes[a]["kind"] == "unit" for a, b, d in g.edges(data=True) if d["role"] == "output")
    assert sum(d["available"] for n, d in g.nodes(data=True) if d["kind"] == "object") >= 30


def test_graphml_of_a_tree(models):
    ctx = models_ctx(models)
    goal = resolve_goal(ctx.foon, "salad", models[1])
    res = retrieve(ctx, ctx.foon.object_id[goal], "h1")
    import io
    g = nx.read_graphml(io.BytesIO(format_graphml(ctx.foon, res.unit_ids, ctx).encode()))
    steps = sorted(d["step"] for _, d in g.nodes(data=True) if d["kind"] == "unit")
    assert steps == list(range(1, 9))


# -- PDDL -----------------------------------------------------------------------------------------

def test_pddl_shape(models):
    ctx = models_ctx(models)
    foon = ctx.foon
    goal = foon.object_id[resolve_goal(foon, "whipped cream", models[1])]
    dom, prob = format_pddl(ctx, goal)
    assert dom.count("(:action ") == foon.n_units and "(:requirements :strips)" in dom
    assert dom.count("(have-o") >= foon.n_objects           # one predicate per object, used in actions
    assert f"(:goal (and (have-o{goal})))" in prob
    init = [l for l in prob.splitlines() if l.startswith("    (have-o")]
    assert len(init) == len({o for o in read_kitchen(MODELS / "kitchen.json")} | {
        x for x in foon.objects if x.is_bare and foon.consumers[foon.object_id[x]]})
    # an action: preconditions are the needed inputs, add effects the outputs
    blend = next(u for u, unit in enumerate(foon.units) if unit.motion == "blend")
    block = dom.split(f"(:action u{blend}-blend")[1].split("(:action")[0]
    assert all(f"(have-o{o})" in block.split(":effect")[0] for o in ctx.needs[blend])
    assert all(f"(have-o{o})" in block.split(":effect")[1] for o in foon.unit_outputs[blend])
    assert unit_of_action(f"(u{blend}-blend)") == blend


def _check_plan(ctx, goal, plan, optimum):
    assert plan is not None and len(plan) == optimum
    units = [ctx.foon.units[u] for u in plan]
    rep = validate(units, ctx.kitchen, ctx.foon.objects[goal], ctx.semantics, ctx.utensils)
    assert rep.valid and rep.file_order_ok          # the plan's order is an execution order


@pytest.mark.parametrize("semantics", ["strict", "course"])
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_pddl_plan_length_equals_the_ilp_optimum_on_hand_made_cases(case, semantics):
    need_pyperplan()
    ctx = case.context(semantics)
    goal = case.goal_id(ctx)
    ilp = retrieve(ctx, goal, "ilp")
    plan = plan_with_pyperplan(*format_pddl(ctx, goal))
    if case.fewest_units is None:
        assert plan is None and ilp.status is Status.UNREACHABLE
    else:
        assert ilp.status is Status.OPTIMAL and ilp.n_units == case.fewest_units
        _check_plan(ctx, goal, plan, ilp.n_units)


@pytest.mark.parametrize("kitchen", ["kitchen.json", "kitchen-bare.json"])
@pytest.mark.parametrize("semantics", ["strict", "course"])
def test_pddl_plan_length_equals_the_ilp_optimum_on_the_models(models, kitchen, semantics):
    need_pyperplan()
    ctx = models_ctx(models, semantics, kitchen)
    for g in models[1]:
        goal = ctx.foon.object_id[g]
        ilp = retrieve(ctx, goal, "ilp")
        plan = plan_with_pyperplan(*format_pddl(ctx, goal))          # the whole FOON, no pruning
        if ilp.status is Status.UNREACHABLE:
            assert plan is None and g.label == "macaroni" and kitchen == "kitchen-bare.json"
        else:
            assert ilp.status is Status.OPTIMAL
            _check_plan(ctx, goal, plan, ilp.n_units)


@pytest.mark.parametrize("label", COURSE_GOALS)
def test_pddl_plan_length_equals_the_ilp_optimum_on_course_goals(course10_ctx, course10, label):
    need_pyperplan()
    ctx = course10_ctx
    goal = ctx.foon.object_id[resolve_goal(ctx.foon, label, course10[2])]
    ilp = retrieve(ctx, goal, "ilp")
    assert ilp.status is Status.OPTIMAL
    relevant = relevant_unit_ids(ctx, goal)
    assert set(ilp.unit_ids) <= set(relevant) and len(relevant) <= 30
    dom, prob = format_pddl(ctx, goal, relevant)
    assert dom.count("(:action ") == len(relevant)
    _check_plan(ctx, goal, plan_with_pyperplan(dom, prob, "bfs"), ilp.n_units)


def test_pddl_astar_agrees(course10_ctx, course10):
    need_pyperplan()
    ctx = course10_ctx
    goal = ctx.foon.object_id[resolve_goal(ctx.foon, "vinaigrette", course10[2])]
    dom, prob = format_pddl(ctx, goal, relevant_unit_ids(ctx, goal))
    assert len(plan_with_pyperplan(dom, prob, "astar")) == retrieve(ctx, goal, "ilp").n_units == 9


# -- the export subcommand ------------------------------------------------------------------------

def test_cli_export_formats_to_files(capsys, tmp_path):
    for fmt, name in [("official", "f.txt"), ("foon-json", "f.json"), ("graphml", "f.graphml"), ("dot", "f.dot")]:
        rc, out, err = run(capsys, "export", "--format", fmt, "-o", tmp_path / name)
        assert rc == 0 and out == "" and "the whole FOON (39 units)" in err, fmt
    assert read_foon(tmp_path / "f.txt").n_units == 39 and read_foon(tmp_path / "f.json").n_units == 39
    assert nx.read_graphml(tmp_path / "f.graphml").number_of_nodes() > 39
    assert (tmp_path / "f.dot").read_text().startswith("digraph foon {")


def test_cli_export_a_tree_and_json_report(capsys, tmp_path):
    rc, out, err = run(capsys, "export", "--format", "official", "--goal", "macaroni", "--method", "h2",
                       "-o", tmp_path, "--json")
    info = json.loads(out)
    assert rc == 0 and info["units"] == 9 and info["written"] == [str(tmp_path / "tree.txt")]
    assert read_foon(tmp_path / "tree.txt").n_units == 9


def test_cli_export_pddl_to_a_folder_and_to_stdout(capsys, tmp_path):
    need_pyperplan()
    target = tmp_path / "pddl"
    rc, out, err = run(capsys, "export", "--format", "pddl", "--goal", "whipped cream", "--prune", "-o",
                       f"{target}/")
    assert rc == 0 and sorted(p.name for p in target.iterdir()) == ["domain.pddl", "problem.pddl"]
    plan = plan_with_pyperplan((target / "domain.pddl").read_text(), (target / "problem.pddl").read_text())
    assert len(plan) == 3                      # route A by hand: the fewest units
    rc, out, err = run(capsys, "export", "--format", "pddl", "--goal", "whipped cream")
    assert rc == 0 and out.startswith(";;; domain.pddl") and ";;; problem.pddl" in out
    assert out.count("(:action ") == 39
    rc, out, err = run(capsys, "export", "--format", "pddl", "--goal", "tea cup", "-o", tmp_path / "tea.pddl")
    assert rc == 0 and (tmp_path / "tea.pddl").is_file() and (tmp_path / "tea-problem.pddl").is_file()


@pytest.mark.parametrize("argv, needle", [
    (["export", "--format", "pddl"], "needs a goal"),
    (["export", "--format", "official", "--method", "ilp"], "give --goal"),
    (["export", "--format", "official", "--prune"], "--prune"),
    (["export", "--format", "graphml", "--json"], "give -o"),
    (["export", "--format", "official", "-o", "/nonexistent-folder/x.txt"], "does not exist"),
])
def test_cli_export_mistakes(capsys, argv, needle):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and needle in err and "Traceback" not in err and out == ""


def test_cli_export_no_tree_exit_1(capsys, tmp_path):
    rc, out, err = run(capsys, "export", "--format", "official", "--goal", "macaroni", "--method", "ilp",
                       "--data", "models", "--kitchen", "kitchen-bare.json", "-o", tmp_path / "x.txt")
    assert rc == 1 and not (tmp_path / "x.txt").exists() and "unreachable" in err


def test_pddl_action_names_and_comments_give_the_same_unit(models):
    # names carry the unit id (0-based, as (have-oN) and GraphML's uN); the comment says which unit
    # that is in the 1-based numbering of messages, so the two never seem to disagree
    ctx = models_ctx(models)
    foon = ctx.foon
    goal = foon.object_id[resolve_goal(foon, "tea cup", models[1])]
    dom = export_texts("pddl", foon, None, ctx, goal)["domain"]
    actions = re.findall(r"\(:action u(\d+)-\S+  ; unit id (\d+) \(unit (\d+) numbered from 1\): ", dom)
    assert len(actions) == dom.count("(:action ") > 0
    assert all(int(name) == int(uid) == int(number) - 1 for name, uid, number in actions)
    assert "; 39 FOON units as a delete-free" in dom and "unit id N is their unit N+1" in dom


def test_a_whole_foon_export_needs_no_kitchen(capsys, tmp_path):
    """Converting a whole FOON to another format does not use the kitchen; a tree, a goal's relevant
    part and PDDL start from it, so they still need one (fresh-eyes report, 2026-12-24)."""
    from conftest import need_shared

    c10 = need_shared("foon", "course-2021-10", "FOON.txt")
    rc, _, err = run(capsys, "-q", "export", "--foon", c10, "--format", "official", "-o", tmp_path / "c10.txt")
    assert rc == 0 and err == "" and read_foon(tmp_path / "c10.txt").n_units == read_foon(c10).n_units == 2376
    rc, _, err = run(capsys, "export", "--foon", c10, "--format", "graphml", "-o", tmp_path / "c10.graphml")
    assert rc == 0 and "no kitchen given, which a whole-FOON export does not need" in err, err
    # no kitchen is not an empty one: no object is said to be missing from it
    g = nx.read_graphml(tmp_path / "c10.graphml")
    assert not any("available" in attrs for _, attrs in g.nodes(data=True))
    for argv in (["--foon", need_shared("foon", "json-subgraphs")],
                 ["--foon", need_shared("foon", "foon-111", "0063-plain_omelette_mahalo.txt"), "--identity", "course"]):
        rc, _, err = run(capsys, "-q", "export", *argv, "--format", "official", "-o", tmp_path / "x.txt")
        assert rc == 0 and "error" not in err, (argv, err)
    for extra in (["--goal", "tea", "--prune"], ["--goal", "tea", "--method", "h2"], ["--goal", "tea"]):
        fmt = "pddl" if extra == ["--goal", "tea"] else "official"
        rc, _, err = run(capsys, "-q", "export", "--foon", c10, "--format", fmt, *extra, "-o", tmp_path / "y.txt")
        assert rc == 2 and "error: no kitchen given: give --kitchen FILE" in err, (extra, err)


def test_export_of_a_tree_that_cannot_run_exits_1(capsys):
    """export --method writes the tree as retrieve does, and exits as retrieve does (cannot_run: 1)."""
    from conftest import need_shared, run_cli

    d = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "export", "--data", d, "--goal", "whipped cream", "--method", "iddfs",
                         "--format", "official", "-q")
    assert rc == 1 and out.count("\nM") >= 1
    rc, out, _ = run_cli(capsys, "export", "--data", d, "--goal", "macaroni", "--method", "ilp", "--format", "official",
                         "-q")
    assert rc == 0 and out.count("\nM") == 5


def test_a_whole_foon_export_gives_back_its_source_urls(capsys, tmp_path, monkeypatch):
    """foon-111's files name their videos on '# Source:' lines, which the official loader reads as
    its source list: a whole-FOON export writes them back (official text: the lines; FOON_API JSON:
    'source', which held local file paths before), each once, from a parse and from the cache
    alike; they read back the same; a tree claims none."""
    from conftest import need_shared

    d = need_shared("foon", "foon-111")
    urls = list(dict.fromkeys(re.findall(r"^#\s*Source:\s*(\S.*?)\s*$", "".join(
        p.read_text(encoding="utf-8", errors="replace") for p in sorted(d.glob("*.txt"))), re.M)))
    assert len(urls) > 50
    monkeypatch.setenv("FOON_OPT_CACHE_DIR", str(tmp_path / "cache"))
    texts = []
    for i in range(2):                      # the second read is the cache's
        out = tmp_path / f"f{i}.txt"
        rc, _, err = run(capsys, "export", "--data", d, "--format", "official", "-o", out)
        texts.append(out.read_text())
        assert rc == 0, err
    assert texts[0] == texts[1] and re.findall(r"^# Source:\t(.*)$", texts[0], re.M) == urls
    assert any((tmp_path / "cache").rglob("*"))           # the second export did read a cache entry
    rc, _, _ = run(capsys, "export", "--data", d, "--format", "foon-json", "-o", tmp_path / "f.json")
    assert rc == 0 and json.loads((tmp_path / "f.json").read_text())["source"] == urls
    rc, _, _ = run(capsys, "export", "--foon", tmp_path / "f.json", "--format", "official", "-o", tmp_path / "b.txt")
    assert rc == 0 and re.findall(r"^# Source:\t(.*)$", (tmp_path / "b.txt").read_text(), re.M) == urls
    rc, _, _ = run(capsys, "export", "--data", d, "--goal", "whipped cream", "--method", "ilp", "--format", "official",
                   "-o", tmp_path / "tree.txt")
    assert rc == 0 and "# Source" not in (tmp_path / "tree.txt").read_text()
