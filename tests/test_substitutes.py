"""Substitutes: kitchen objects standing in for missing ones at a penalty, against brute force."""
from __future__ import annotations

import pytest
from brute import DISHES, reached, small_foons, subsets
from conftest import need_shared, run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, Status
from foon_opt.analysis.substitutes import (
    read_substitutes,
    retrieve_with_substitutes,
    substitute_text,
    substitutions,
    swap,
)
from foon_opt.errors import InputError, ParseError
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode

o = ObjectNode.make
oil = o("olive oil", ["liquid"], container="bottle")
veg = o("vegetable oil", ["liquid"], container="bottle")
bowl, mixing = o("bowl", ["empty"]), o("mixing bowl", ["empty"])
dressing = o("bowl", ingredients=["olive oil"])
salad = o("salad", ["mixed"], ["olive oil"], "bowl")
UNITS = [U((oil, bowl), "pour", (dressing,)), U((dressing,), "mix", (salad,))]


def test_swap_replaces_a_label_wherever_it_occurs():
    assert swap(oil, "olive oil", "vegetable oil") == veg
    assert swap(dressing, "olive oil", "vegetable oil") == o("bowl", ingredients=["vegetable oil"])
    assert swap(o("salt", container="bowl"), "bowl", "jar") == o("salt", container="jar")
    assert swap(oil, "butter", "oil") is None


def test_a_stand_in_makes_the_goal_and_the_report_names_it():
    cx = Context(Foon.from_units(UNITS), frozenset({veg, mixing}), None, "strict")
    gid = cx.foon.object_id[salad]
    r = retrieve_with_substitutes(cx, gid, [("olive oil", "vegetable oil", 1), ("bowl", "mixing bowl", 0.5)])
    assert r.status is Status.OPTIMAL and r.valid and r.n_units == 2
    assert r.penalty == 1.5 and r.value == 3.5 and r.considered == 2
    assert sorted(s.have.label for s in r.used) == ["mixing bowl", "vegetable oil"]
    text = substitute_text(r)
    assert "stand-ins 2 used of 2 possible" in text and "use vegetable oil (liquid; in [bottle]) for olive oil" in text
    # the tree runs from the kitchen plus what was stood in for, not from the bare kitchen
    assert r.validity["strict"].valid
    from foon_opt.present.steps import result_recipe
    rec = result_recipe(r, cx)
    assert any("standing in for" in line for line in rec.lines())


def test_every_listing_of_the_steps_names_the_stand_in_and_the_tree_file_the_foon_object():
    import json

    from foon_opt.io.foonfile import format_tree
    from foon_opt.present.steps import result_recipe
    cx = Context(Foon.from_units(UNITS), frozenset({veg, mixing}), None, "strict")
    r = retrieve_with_substitutes(cx, cx.foon.object_id[salad], [("olive oil", "vegetable oil", 1),
                                                                  ("bowl", "mixing bowl", 0.5)])
    rec = result_recipe(r, cx)
    # the step that consumes them says what to use, not what the kitchen lacks
    assert rec.steps[0][0] == "pour vegetable oil (instead of olive oil) from bottle into mixing bowl (instead of bowl)"
    assert rec.replaced == [[oil, bowl], []]
    # the report's unit list (no --steps) and its JSON name the stand-in, the FOON object beside it
    text = substitute_text(r)
    assert ("1. pour: vegetable oil (liquid; in [bottle]) (instead of olive oil (liquid; in [bottle])), "
            "mixing bowl (empty) (instead of bowl (empty)) -> bowl (contains olive oil)") in text
    first = json.loads(json.dumps(r.to_dict()))["units"][0]["inputs"]
    assert [(i["label"], i["instead_of"]["label"]) for i in first] == [("vegetable oil", "olive oil"),
                                                                        ("mixing bowl", "bowl")]
    step = json.loads(json.dumps(rec.to_dict()))["steps"][0]
    assert [(x["uses"]["label"], x["for"]["label"]) for x in step["stand_ins"]] == [("vegetable oil", "olive oil"),
                                                                                  ("mixing bowl", "bowl")]
    # the tree file still means the FOON's own objects
    tree = format_tree(r.units, "course")
    assert "olive oil" in tree and "vegetable oil" not in tree and "mixing bowl" not in tree


def test_a_step_names_a_stand_in_it_cannot_say_by_a_word_at_its_end():
    from foon_opt.present.steps import phrase
    spray, tray = o("cooking spray", ingredients=["vegetable oil"]), o("baking tray", ["empty"])
    can = o("vegetable oil", container="spray bottle")
    unit = U((tray, spray, can), "spray", (o("baking tray", ingredients=["vegetable oil"]),))
    olive = o("cooking spray", ingredients=["olive oil"])
    # 'vegetable oil' is the real oil of the spray bottle here: renaming it would misname that input
    assert phrase(unit, stand_ins=[(spray, olive)]) == ("spray vegetable oil from spray bottle onto baking tray, using "
                                                        "cooking spray (contains olive oil) instead of cooking spray "
                                                        "(contains vegetable oil)")
    # the shaker holding the salt is the salt's container, not another input: it becomes the grinder
    salt, grinder_salt = o("salt", ["granulated"], container="shaker"), o("salt", ["granulated"], container="grinder")
    pot = o("pot", ["hot"], ["water"], "stove")
    sprinkle = U((pot, o("shaker", ingredients=["salt"]), salt), "sprinkle",
                 (o("pot", ["hot"], ["salt", "water"], "stove"), o("salt", ["granulated"], container="pot")))
    said = phrase(sprinkle, stand_ins=[(salt, grinder_salt)])
    assert said == "sprinkle salt from grinder (instead of shaker) into pot"
    assert phrase(sprinkle) == "sprinkle salt from shaker into pot"


def test_a_cheaper_route_beats_a_penalty_and_none_helps_when_nothing_fits():
    cx = Context(Foon.from_units(UNITS), frozenset({oil, bowl, veg}), None, "strict")
    r = retrieve_with_substitutes(cx, cx.foon.object_id[salad], [("olive oil", "vegetable oil", 1)])
    assert r.status is Status.OPTIMAL and not r.used and r.value == 2 and r.considered == 0   # nothing missing
    bare = Context(Foon.from_units(UNITS), frozenset({veg}), None, "strict")
    r = retrieve_with_substitutes(bare, bare.foon.object_id[salad], [("olive oil", "vegetable oil", 1)])
    assert r.status is Status.UNREACHABLE and "proved: no tree even with the 1 possible" in r.message
    assert bowl in r.blockers


def test_object_rules_and_the_file(tmp_path):
    f = tmp_path / "s.txt"
    f.write_text("# swaps\nolive oil (liquid; in [bottle])\tvegetable oil (liquid; in [bottle])\t2\n")
    rules = read_substitutes(f)
    assert rules[0].exact and rules[0].penalty == 2 and rules[0].where == "s.txt:2"
    cx = Context(Foon.from_units(UNITS), frozenset({veg, bowl}), None, "strict")
    assert [s.have for s in substitutions(cx, rules)] == [veg]
    for bad in ("a\tb\n", "a\tb\t-1\n", "a\ta\t1\n", "a\tb\tx\n", "# only\n"):
        f.write_text(bad)
        with pytest.raises(ParseError):
            read_substitutes(f)
    with pytest.raises(InputError):
        retrieve_with_substitutes(cx, 0, [("a", "b")])


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons(n_max=5), st.lists(st.tuples(st.sampled_from(["x", "y", "z", "d1"]),
                                                st.sampled_from(["x", "y", "z", "d2"]),
                                                st.sampled_from([0.0, 0.5, 1.0, 2.5])), max_size=3))
def test_penalised_optimum_equals_brute_force(data, raw_rules):
    units, kitchen, _ = data
    rules = [(a, b, pen) for a, b, pen in raw_rules if a != b]
    foon = Foon.from_units(units)
    cx = Context(foon, kitchen, None, "strict")
    goal = next((d for d in DISHES if d in foon.object_id), foon.objects[-1])
    subs = substitutions(cx, rules)
    # independently: each possible stand-in, written out from the rule (same states, label swapped),
    # for the objects no set of units makes from the kitchen
    makeable = reached(foon.units, kitchen, range(foon.n_units))
    expected = {(x, swap(x, a, b)) for x in foon.objects if x not in makeable for a, b, _ in rules
                if swap(x, a, b) in kitchen}
    assert {(s.missing, s.have) for s in subs} == expected
    best = None
    for k in range(len(subs) + 1):
        for chosen in subsets(len(subs), k):
            if len(chosen) != k:
                continue
            extra = {subs[i].missing for i in chosen}
            pen = sum(subs[i].penalty for i in chosen)
            for s in subsets(foon.n_units):
                if goal in reached(foon.units, kitchen | extra, s):
                    best = min(best, len(s) + pen) if best is not None else len(s) + pen
                    break
    r = retrieve_with_substitutes(cx, foon.object_id[goal], rules)
    if best is None:
        assert r.status is Status.UNREACHABLE
        return
    assert r.status is Status.OPTIMAL and r.valid and r.value == pytest.approx(best)
    assert goal in reached(foon.units, kitchen | {s.missing for s in r.used}, r.unit_ids)


def test_course_greek_salad_without_olive_oil_uses_vegetable_oil():
    import foon_opt

    ws = foon_opt.load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    item = o("olive oil", ["liquid"], container="bottle")
    assert item in ws.kitchen
    cx = Context(ws.foon, ws.kitchen - {item}, ws.profile, "course", ws.utensils)
    gid = ws.goal_id("greek salad")
    assert ws.retrieve(gid, method="ilp").status is Status.OPTIMAL
    from foon_opt.retrieval import retrieve
    assert retrieve(cx, gid, "ilp").status is Status.UNREACHABLE
    r = retrieve_with_substitutes(cx, gid, read_substitutes(foon_opt.defaults.models_dir() / "substitutes-course.txt"))
    assert r.status is Status.OPTIMAL and r.valid and [s.rule.substitute for s in r.used] == ["vegetable oil"]
    # every step that pours the stood-in-for oil says to pour the vegetable oil instead
    from foon_opt.present.steps import result_recipe
    (sub,) = r.used
    rec = result_recipe(r, cx)
    in_recipe = [r.units[r.unit_ids.index(i)] for i in rec.unit_ids]     # a cook's order may differ
    using = [i for i, u in enumerate(in_recipe) if sub.missing in u.inputs]
    assert using and [i for i, here in enumerate(rec.replaced) if here] == using
    for i in using:
        text = rec.steps[i][0]
        assert "vegetable oil (instead of olive oil)" in text
        assert "olive oil" not in text.replace("(instead of olive oil)", "")


def test_the_45_one_item_missing_kitchens_never_ask_for_the_missing_item(monkeypatch):
    """experiments/substitutes.py's kitchens: every step that consumes an object stood in for
    names its stand-in, in the recipe and in the report's unit list."""
    import sys
    from pathlib import Path

    import foon_opt
    from foon_opt.present.steps import result_recipe
    monkeypatch.syspath_prepend(str(Path(__file__).resolve().parents[1] / "experiments"))
    monkeypatch.delitem(sys.modules, "substitutes", raising=False)
    from substitutes import cases

    ws = foon_opt.load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    rules = read_substitutes(foon_opt.defaults.models_dir() / "substitutes-course.txt")
    consuming = makeable = 0
    for _, gid, _, cx, _ in cases(ws, 45):
        r = retrieve_with_substitutes(cx, gid, rules)
        if not r.status.has_tree:
            continue
        makeable += 1
        rec, text = result_recipe(r, cx), substitute_text(r)
        in_recipe = [r.units[r.unit_ids.index(i)] for i in rec.unit_ids]     # a cook's order may differ
        for u, here, (step, _) in zip(in_recipe, rec.replaced, rec.steps):
            assert set(here) == {m for m in r.stand_ins if m in u.inputs}   # none of these is made by a unit
            for m in here:
                have = r.stand_ins[m]
                consuming += 1
                assert "(instead of " in step or f"using {have.describe()} instead of {m.describe()}" in step, step
                assert f"{have.describe()} (instead of {m.describe()})" in text
    assert makeable and consuming >= makeable       # each such tree consumes at least one stand-in


def test_cli_substitutes_and_explain(capsys, tmp_path):
    f = tmp_path / "s.txt"
    f.write_text("macaroni (uncooked; in [box])\tegg (uncracked)\t3\n")     # a silly stand-in, but one at hand
    rc, out, _ = run_cli(capsys, "retrieve", "--kitchen", "kitchen-bare.json", "--data", "models", "--goal", "macaroni",
                         "--method", "ilp", "--substitutes", f, "--steps")
    assert rc == 0 and "stand-ins 1 used" in out and "egg (uncracked) (standing in for macaroni" in out
    # the states differ, so no word of the sentence can be swapped: the step ends with what to use
    assert "using egg (uncracked) instead of macaroni (uncooked; in [box]); success" in out
    rc, _, _ = run_cli(capsys, "retrieve", "--kitchen", "kitchen-bare.json", "--data", "models", "--goal", "macaroni",
                       "--method", "ilp", "--substitutes", f, "-o", tmp_path / "t.txt")
    tree = (tmp_path / "t.txt").read_text()
    assert rc == 0 and "macaroni" in tree and "egg" not in tree     # the tree file names the FOON's objects
    rc, out, _ = run_cli(capsys, "explain", "--data", "models", "--kitchen", "kitchen-bare.json", "--goal", "macaroni",
                         "--substitutes", f)
    assert "or with substitutes instead of buying" in out and "buy: macaroni" in out
