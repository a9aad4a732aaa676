"""Pictures and DOT exports agree with the validator's reading of a tree (its semantics), and a
FOON drawn without an order is not numbered like a tree.

An input the course convention does not need (``pot (contains water)`` beside ``water (in [pot])``)
is not a kitchen object: when its unit gives it out, the unit makes it, and the later unit that
takes it is drawn from that node.
"""
from __future__ import annotations

import re

from foon_opt.export import export_texts, relevant_unit_ids
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.present.render import COLOURS, available_objects, tree_graph
from foon_opt.semantics import Rules
from foon_opt.validate import validate

o = ObjectNode.make
NODE = re.compile(r'^\s+(\w+) \[label=<(.*?)>, fillcolor="(#\w+)".*tooltip="([^"]*)"')
EDGE = re.compile(r"^\s+(\w+) -> (\w+)")
GREEN, BLUE = COLOURS["start"][0], COLOURS["made"][0]

POT = o("pot", ingredients=["water"], container="stove")
STOVE, WATER = o("stove", ["on"]), o("water", container="pot")
HEAT = U((POT, STOVE, WATER), "heat", (POT, o("water", ["boiling"], container="pot")))
BOIL = U((POT, STOVE), "boil", (o("pot", ["hot"], ["water"], "stove"),))
KITCHEN = frozenset({STOVE, WATER})


def nodes(dot: str) -> dict[str, tuple[str, str, str]]:
    """node id -> (label, fill colour, tooltip)."""
    return {m.group(1): (m.group(2), m.group(3), m.group(4)) for line in dot.splitlines() if (m := NODE.match(line))}


def edges(dot: str) -> list[tuple[str, str]]:
    return [(m.group(1), m.group(2)) for line in dot.splitlines() if (m := EDGE.match(line))]


def picture(semantics: str):
    units = [HEAT, BOIL]
    rep = validate(units, KITCHEN, BOIL.outputs[0], semantics, frozenset({"pot"}))
    return tree_graph(units, goal=BOIL.outputs[0], available=available_objects(units, KITCHEN, semantics, {"pot"}),
                      report=None if rep.valid else rep, rules=Rules(semantics, frozenset({"pot"})))


def test_course_paired_utensil_is_made_by_its_unit_and_feeds_the_next():
    g = picture("course")
    pots = [n for n in g.nodes if n.obj == POT]
    assert sorted(n.kind for n in pots) == ["made", "paired"]      # never "start": not in the kitchen
    made = next(n for n in pots if n.kind == "made")
    assert ("m0", made.id, "out") in g.edges and (made.id, "m1", "in") in g.edges
    paired = next(n for n in pots if n.kind == "paired")
    assert g.edges.count((paired.id, "m0", "paired")) == 1 and "grey dotted" in g.caption
    assert 'style="filled,dotted"' in g.to_dot()


def test_strict_own_output_is_missing_at_its_unit_and_made_for_the_next():
    g = picture("strict")
    pots = {n.kind: n for n in g.nodes if n.obj == POT}
    assert set(pots) == {"missing", "made"} and "only the unit taking it makes it" in pots["missing"].alert
    assert (pots["missing"].id, "m0", "in") in g.edges
    assert ("m0", pots["made"].id, "out") in g.edges and (pots["made"].id, "m1", "in") in g.edges


def test_a_tool_in_the_kitchen_stays_a_tool():
    knife = o("knife", ["clean"])
    cut = U((knife, o("onion")), "slice", (knife, o("onion", ["sliced"])))
    g = tree_graph([cut], available=frozenset({knife, o("onion")}), rules=Rules("course"))
    assert [n.kind for n in g.nodes if n.obj == knife] == ["tool"]


def test_macaroni_picture_draws_the_pot_made_at_step_1_and_taken_at_step_2(capsys, tmp_path):
    from conftest import SHARED, run_cli

    data = SHARED / "foon" / "course-2021-10"
    for argv in (["render", "-o", tmp_path / "mac.dot"], ["export", "--format", "dot", "-o", tmp_path / "e.dot"]):
        assert run_cli(capsys, *argv, "--data", data, "--goal", "macaroni", "--method", "ilp")[0] == 0
    for name in ("mac.dot", "e.dot"):
        dot = (tmp_path / name).read_text()
        ns = nodes(dot)
        pot = [k for k, v in ns.items() if v[2].split(":")[0] == "pot (contains water; in [stove])"]
        colours = sorted(ns[k][1] for k in pot)
        assert colours == sorted([BLUE, COLOURS["paired"][0]])          # made once, and the paired input
        made = next(k for k in pot if ns[k][1] == BLUE)
        assert ("m0", made) in edges(dot) and (made, "m1") in edges(dot)
        assert "<b>1. heat</b>" in dot


def test_pruned_foon_dot_one_node_per_object_coloured_by_the_kitchen(course10_ctx):
    ctx = course10_ctx
    goal = next(i for i, x in enumerate(ctx.foon.objects) if x.describe() == "macaroni (cooked; in [pot])")
    ids = relevant_unit_ids(ctx, goal)
    dot = export_texts("dot", ctx.foon, ids, ctx, goal, [ctx.rates[u] for u in ids])[""]
    ns = nodes(dot)
    objects = [v for k, v in ns.items() if not k.startswith("m")]
    described = [v[2] for v in objects]
    assert len(described) == len(set(described))                   # every object once
    faucet = [v for v in objects if v[2] == "water (from faucet)"]
    assert len(faucet) == 1 and faucet[0][1] == BLUE               # made by turn on, not in the kitchen
    by_text = {x.describe(): x for x in ctx.foon.objects}
    kitchen = set(ctx.kitchen)
    for label, fill, tip in objects:
        if fill == GREEN:
            assert by_text[tip] in kitchen or ctx.rules.is_free(by_text[tip]), tip
    titles = [v[0] for k, v in ns.items() if k.startswith("m")]
    assert len(titles) == len(ids)
    assert all(re.match(r"<b>#\d+ ", t) for t in titles) and not any(re.match(r"<b>\d+\. ", t) for t in titles)
    assert f"<b>#{ids[0] + 1} {ctx.foon.units[ids[0]].motion}</b>" in titles[0]
    assert "green: in the kitchen" in dot and "step" not in dot.split("\n", 2)[1]


def test_a_picture_writes_relation_words_as_read(capsys, tmp_path):
    """foon-111's macaroni and cheese is 'on [plate]': the picture said 'in [plate]'."""
    from conftest import need_shared, run_cli

    d, out = need_shared("foon", "foon-111"), tmp_path / "mac.dot"
    rc, _, err = run_cli(capsys, "render", "--data", d, "--goal", "macaroni and cheese", "--container", "plate",
                         "--method", "ilp", "--semantics", "strict", "-o", out)
    assert rc == 0, err
    text = out.read_text()
    assert "on [plate]" in text and "in [plate]" not in text
