"""A goals file naming objects the FOON lacks, and the words of an unknown goal: every command
that takes the whole file refuses it before writing anything (compare, which reads it unasked,
warns), each missing goal named with its closest labels or the objects that carry its label."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import need_shared

from foon_opt import read_foon
from foon_opt.cli import main
from foon_opt.defaults import default_paths
from foon_opt.errors import AmbiguousGoalError, UnknownGoalError
from foon_opt.goals import goals_file_problem, resolve_goal
from foon_opt.io.kitchen import read_goals

M = {k: str(v) for k, v in default_paths().items()}


def run(capsys, *argv) -> tuple[int, str, str]:
    capsys.readouterr()
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as e:
        rc = e.code
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture
def gapped(tmp_path) -> Path:
    """The embedded goals with one label misspelt ('macaron') and a goal the FOON has no label near."""
    goals = json.loads(Path(M["goals"]).read_text())
    goals[1]["label"] = "macaron"
    goals.append({"label": "zzqxj", "states": [], "ingredients": [], "container": None})
    path = tmp_path / "g.json"
    path.write_text(json.dumps(goals))
    return path


def test_goals_file_problem_names_each_missing_goal_with_its_closest_labels(gapped):
    foon = read_foon(M["foon"], warn=lambda m: None)
    text = goals_file_problem(foon, read_goals(gapped), "g.json")
    lines = text.splitlines()
    assert lines[0] == "2 of the 6 goals in g.json are not objects of this FOON:"
    assert lines[1] == "  macaron (cooked; in [pot]): closest labels: 'macaroni'"
    assert lines[2] == "  zzqxj: no label of this FOON is close"
    assert goals_file_problem(foon, read_goals(M["goals"]), "goals.json") is None


def test_a_goal_whose_label_exists_lists_the_objects_that_carry_it(tmp_path):
    foon = read_foon(M["foon"], warn=lambda m: None)
    path = tmp_path / "g.txt"
    path.write_text("macaroni\n")
    text = goals_file_problem(foon, read_goals(path), "g.txt")
    want = sorted(o.describe() for o in foon.objects if o.label == "macaroni")
    assert text.splitlines() == ["the one goal in g.txt is not an object of this FOON:",
                                 f"  macaroni: the FOON's {len(want)} objects labelled 'macaroni': "
                                 + "; ".join(want[:3]) + (f"; ... and {len(want) - 3} more" if len(want) > 3 else "")]


@pytest.mark.parametrize("argv", [
    ["retrieve", "--all-goals", "--method", "h2", "--out-dir", "{out}"],
    ["export", "--format", "dot", "--all-goals", "--method", "h2", "-o", "{out}/"],
    ["render", "--all-goals", "--method", "h2", "-o", "{out}/"],
    ["retrieve", "--all-of", "--method", "h2"],
    ["menu", "--dishes", "2"],
    ["compare", "--all-goals", "--method", "h2"],
], ids=["retrieve", "export", "render", "meal", "menu", "compare-all-goals"])
def test_every_goal_of_a_gapped_file_is_refused_before_anything_is_written(capsys, tmp_path, gapped, argv):
    out = tmp_path / "out"
    rc, stdout, err = run(capsys, *[a.format(out=out) for a in argv], "--data", "models", "--goals", gapped)
    assert rc == 2 and stdout == "" and not out.exists()
    assert "Traceback" not in err
    assert f"2 of the 6 goals in {gapped} are not objects of this FOON:" in err
    assert "macaron (cooked; in [pot]): closest labels: 'macaroni'" in err and "zzqxj: " in err
    assert "fix the goals file" in err
    # menu has no --goal, so it is not offered
    assert ("--goal LABEL" in err) == (argv[0] != "menu")


def test_compare_warns_with_the_names_and_compares_the_rest(capsys, gapped):
    rc, out, err = run(capsys, "compare", "--data", "models", "--goals", gapped, "--method", "h2")
    assert rc == 0
    assert f"warning: 2 of the 6 goals in {gapped} are not objects of this FOON:" in err
    assert "macaron (cooked; in [pot]): closest labels: 'macaroni'" in err
    assert "compared the other 4 goals" in err
    assert "tea cup" in out and "macaron" not in out.replace("macaroni", "")


@pytest.mark.parametrize("command", [["retrieve", "--all-goals", "--method", "h2", "--out-dir", "x"], ["compare"]])
def test_no_goal_of_the_file_matching_says_so_not_that_an_option_is_missing(capsys, tmp_path, command):
    path = tmp_path / "gl.txt"
    path.write_text("coffee\ntea\n")
    rc, out, err = run(capsys, *command, "--data", "models", "--goals", path)
    assert rc == 2 and out == ""
    assert f"none of the 2 goals in {path} is an object of this FOON:" in err
    assert "coffee: " in err and "tea: closest labels: 'tea cup'" in err
    assert "no goals file given" not in err and "compare needs" not in err


def test_pick_a_label_from_the_goals_file_only_when_one_was_given(capsys, tmp_path):
    rc, _, err = run(capsys, "explain", "--goal", "coffee")
    assert rc == 2 and "goal 'coffee' is not an object of this FOON" in err and "goal file" not in err
    tree = tmp_path / "t.txt"
    assert run(capsys, "retrieve", "--goal", "tea cup", "-o", tree)[0] == 0
    rc, _, err = run(capsys, "validate", tree, "--goal", "greek salad")
    assert rc == 2 and "closest labels: 'salad'" in err and "goal file" not in err
    # with a goals file too, any FOON label is a goal: the closest labels are the FOON's
    rc, _, err = run(capsys, "retrieve", "--data", "models", "--goals", M["goals"], "--goal", "macaron")
    assert rc == 2 and "closest labels: 'macaroni'" in err and "goal file" not in err


def test_states_the_goals_file_does_not_match_are_read_among_the_foons_objects(capsys):
    """course-2021-10's goals file holds macaroni cooked; macaroni raw in a pot is a FOON object."""
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run(capsys, "retrieve", "--data", d, "--goal", "macaroni", "--state", "raw",
                       "--container", "pot", "--method", "h2")
    assert rc == 0 and "goal      macaroni (raw; in [pot])" in out, err
    rc, _, err = run(capsys, "retrieve", "--data", d, "--goal", "tea", "--method", "h2")
    # both made teas are liquid, so only --container tells them apart; the third, which no unit
    # makes, is said after the list
    assert rc == 2 and "names 3 objects of the FOON (the goals file has none with it); pick one with " \
                       "--container:" in err and "--goals FILE" not in err
    assert "\n  (not listed, as no unit makes them: tea (in [blender cup]))" in err
    # the file has macaroni, but not uncooked: the note says which
    rc, _, err = run(capsys, "retrieve", "--data", d, "--goal", "macaroni", "--state", "uncooked")
    assert rc == 2 and "(the goals file has none with these states/container)" in err


def test_validate_without_a_foon_reads_the_goal_as_retrieve_does(capsys):
    """No FOON: the tree's objects, with the goals file's rule (a label it lacks is the tree's)."""
    d = need_shared("foon", "course-2021-09")
    tree = need_shared("peer-outputs", "sivaa-s+AI-Recipe_Detector", "solutionfile2.txt")
    rc, out, err = run(capsys, "validate", "--kitchen", d / "kitchen.txt", "--goals", d / "goal_nodes.txt", tree,
                       "--goal", "tarragon", "--state", "chopped")
    assert rc in (0, 1) and "goal      tarragon (chopped; on [cutting board])" in out, err


def test_a_label_of_the_foon_missing_from_the_goals_file_is_read_among_the_foons_objects(capsys):
    """The goals file names the dishes; it does not hide the rest of the FOON."""
    foon = read_foon(M["foon"], warn=lambda m: None)
    goals = read_goals(M["goals"])
    label = next(o.label for o in foon.objects if all(g.label != o.label for g in goals)
                 and len(foon.by_label[o.label]) == 1)
    assert resolve_goal(foon, label, goals, source=None) == resolve_goal(foon, label)
    many = next(o.label for o in foon.objects if all(g.label != o.label for g in goals)
                and len(foon.by_label[o.label]) > 1)
    with pytest.raises(AmbiguousGoalError) as ei:
        resolve_goal(foon, many, goals, source=None)
    assert "not an object of this FOON" not in str(ei.value)
    rc, out, _ = run(capsys, "retrieve", "--goal", label, "--method", "h2")
    goal_line = next(line for line in out.splitlines() if line.startswith("goal "))
    assert rc in (0, 1) and goal_line.split(None, 1)[1].startswith(label), goal_line


def test_states_that_match_nothing_list_the_objects_of_the_label():
    foon = read_foon(M["foon"], warn=lambda m: None)
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(foon, "macaroni", states=["burnt"])
    want = sorted(o.describe() for o in foon.objects if o.label == "macaroni")
    assert ei.value.objects == want
    assert str(ei.value).endswith(f"the {len(want)} objects labelled 'macaroni':\n  " + "\n  ".join(want))


def test_a_misspelt_goal_file_object_gets_closest_labels_as_a_misspelt_goal_does(capsys, gapped):
    rc, _, err = run(capsys, "retrieve", "--data", "models", "--goals", gapped, "--goal", "macaron")
    assert rc == 2 and "closest labels: 'macaroni'" in err


def test_course_2021_10_the_testers_batch(capsys, tmp_path):
    S = need_shared("foon", "course-2021-10")
    goals = json.loads((S / "goal_nodes.json").read_text())[:5]
    goals[1]["label"] = "greek salat"
    goals.append({"label": "nothing", "states": [], "ingredients": [], "container": None})
    path = tmp_path / "g.json"
    path.write_text(json.dumps(goals))
    rc, out, err = run(capsys, "retrieve", "--data", S, "--goals", path, "--all-goals", "--method", "h2",
                       "--out-dir", tmp_path / "OUT")
    assert rc == 2 and out == "" and not (tmp_path / "OUT").exists()
    assert "greek salat (mixed; contains black olive" in err and "closest labels: 'greek salad'" in err
    assert "nothing: closest labels:" in err


# -- the ambiguity hint names only what tells the objects apart (fresh-eyes report, 2026-12-24) ----

def test_objects_alike_in_states_and_container_are_not_told_to_add_state(capsys, tmp_path):
    """foon-111's 5 marked omelettes are all 'cooked ... on [plate]': --state cooked repeats the error,
    so the hint names what differs (the ingredients, the file each is the goal of) and a goals file."""
    d = need_shared("foon", "foon-111")
    rc, _, err = run(capsys, "-q", "retrieve", "--data", d, "--goal", "omelette")
    first = err.splitlines()[0]
    assert rc == 2 and "names 5 objects: they differ only in their " \
                       "ingredients, which --state/--container cannot tell apart" in first, err
    assert "pick one with --goals FILE holding it (its O and S lines" in first and "add --state" not in first
    assert "(the goal of 0063-plain_omelette_mahalo.txt)" in err
    # the hint it gave before, --state cooked, still names all five
    rc, _, err = run(capsys, "-q", "retrieve", "--data", d, "--goal", "omelette", "--state", "cooked")
    assert rc == 2 and "names 5 objects" in err


def test_a_repeated_ingredient_is_named_and_a_goals_file_with_the_object_picks_it(capsys, tmp_path):
    f = need_shared("foon", "foon-111", "ACT-0054-lentil_kofta-2.txt")
    rc, _, err = run(capsys, "-q", "retrieve", "--foon", f, "--goal", "lentil kofta")
    assert rc == 2 and "they differ only in how often an ingredient is listed" in err and "add --state" not in err
    # what the hint points to works: a goals file holding the object's O and S lines, as the FOON has them
    goals = tmp_path / "goals.txt"
    goals.write_text("O252\tlentil kofta\t0\nS23\tcontains\t{lentil,bulgur,onion,salt,paprika,scallion,paprika}\n"
                     "S65\tin\t[glass tray]\n")
    rc, out, err = run(capsys, "-q", "retrieve", "--foon", f, "--goal", "lentil kofta", "--goals", goals,
                       "--method", "h2")
    assert rc in (0, 1) and "goal      lentil kofta (contains bulgur, lentil, onion, paprika, paprika, salt" in out, err


def test_the_hint_names_only_the_option_on_which_the_objects_differ():
    from foon_opt.goals import separating
    from foon_opt.model import ObjectNode

    a = ObjectNode.make("tea", ["liquid"], container="cup")
    assert separating([a, ObjectNode.make("tea", ["liquid"], container="glass")])["narrowing"] == ("--container",)
    assert separating([a, ObjectNode.make("tea", ["hot"], container="cup")])["narrowing"] == ("--state",)
    both = separating([a, ObjectNode.make("tea", ["hot"], container="glass")])["narrowing"]
    assert both == ("--state", "--container")
    e = AmbiguousGoalError("tea", ["tea (liquid; in [cup])", "tea (liquid; in [glass])"], narrowing=("--container",))
    assert str(e).splitlines()[0].endswith("or add --container:")
    e = AmbiguousGoalError("tea", ["a", "b"], in_goal_file=True, narrowing=(), differ="their ingredients")
    assert "differ only in their ingredients" in str(e) and "keep only the one you mean in the goal file" in str(e)


def test_states_one_object_has_on_top_of_another_are_no_state_hint(capsys):
    """--state S keeps every object whose states include S: 'salsa (mixed)' cannot be picked
    against 'salsa (mixed; spicy)', so the hint does not name --state (it did: 2026-12-24)."""
    from foon_opt.foon import Foon
    from foon_opt.goals import resolve_goal
    from foon_opt.model import FunctionalUnit as U
    from foon_opt.model import ObjectNode as O

    mild, spicy = O.make("salsa", ["mixed"], container="bowl"), O.make("salsa", ["mixed", "spicy"], container="bowl")
    cooked = O.make("salsa", ["cooked"], container="bowl")
    units = [U((O.make("tomato"),), "mix", (mild,)), U((mild, O.make("chili")), "stir", (spicy,))]
    with pytest.raises(AmbiguousGoalError) as ei:
        resolve_goal(Foon.from_units(units), "salsa")
    first = str(ei.value).splitlines()[0]
    assert "add --state" not in first and "pick one with --goals FILE holding it" in first
    assert "they differ only in states one has on top of another's" in first
    with pytest.raises(AmbiguousGoalError):           # what --state would have done: both again
        resolve_goal(Foon.from_units(units), "salsa", states=["mixed"])
    # a third, cooked salsa: --state picks it out, so it is named, with what it cannot separate
    with pytest.raises(AmbiguousGoalError) as ei:
        resolve_goal(Foon.from_units(units + [U((mild,), "cook", (cooked,))]), "salsa")
    assert ("add --state (it cannot tell apart those that differ only in states one has on top of "
            "another's):") in str(ei.value)
    # foon-111: an empty bag's states are within an opened one's
    rc, _, err = run(capsys, "-q", "retrieve", "--data", need_shared("foon", "foon-111"), "--goal", "bag")
    assert rc == 2 and "add --state" not in err and "states one has on top of another's and their ingredients" in err


def test_an_unknown_goal_with_no_close_label_says_what_to_do(capsys):
    """No close label: the goals file's labels are named (the file as given, else the data's), or
    without any goals what a label is and how to name the dishes."""
    goals = default_paths()["goals"]
    rc, out, err = run(capsys, "retrieve", "--data", "models", "--goals", goals, "--goal", "zzqx")
    assert rc == 2 and out == "" and err == (
        f"error: goal 'zzqx' is not an object of this FOON. No label is close to it; the labels of the goals file "
        f"{goals}: 'tea cup', 'macaroni', 'whipped cream', 'salad', 'scrambled egg'\n")
    rc, _, err = run(capsys, "retrieve", "--goal", "zzqx")
    assert rc == 2 and "the labels of the data's goals file: 'tea cup'," in err
    rc, _, err = run(capsys, "retrieve", "--foon", default_paths()["foon"], "--kitchen", default_paths()["kitchen"],
                     "--goal", "zzqx")
    assert rc == 2 and "No label is close to it: check the spelling" in err and "--goals FILE" in err
    rc, _, err = run(capsys, "retrieve", "--goal", "macaron")       # a close label is hint enough
    assert rc == 2 and "closest labels: 'macaroni'" in err and "No label is close" not in err


def test_objects_that_differ_in_their_ingredients_point_to_the_pattern_options():
    e = AmbiguousGoalError("bread", ["bread (toasted)", "bread (toasted; contains butter)"], narrowing=(),
                           differ="their ingredients", by_ingredients=True)
    assert "retrieve and compare also pick by ingredients: --with ING, --without ING" in str(e)
    twice = AmbiguousGoalError("kofta", ["kofta (a)", "kofta (b)"], narrowing=(),
                               differ="how often an ingredient is listed")
    assert "--with" not in str(twice)            # a pattern cannot count an ingredient


def test_a_json_goal_and_kitchen_with_an_empty_item_name_the_foons_object(capsys, tmp_path):
    # the S line "contains {sugar,cinnamon,}" keeps its empty item; the JSON files say it with ""
    foon = tmp_path / "f.txt"
    foon.write_text("//\nO1\tsugar\t0\nS1\tgranulated\nO2\tbowl\t1\nS2\tempty\nM1\tpour\t<Assumed>\n"
                    "O2\tbowl\t0\nS3\tcontains\t{sugar,cinnamon,}\n//\n")
    bowl = {"label": "bowl", "states": [], "ingredients": ["sugar", "cinnamon", ""], "container": None}
    kitchen, goals, tree = tmp_path / "k.json", tmp_path / "g.json", tmp_path / "t.json"
    kitchen.write_text(json.dumps([{"label": "sugar", "states": ["granulated"]}, {"label": "bowl", "states": ["empty"]}]))
    goals.write_text(json.dumps([bowl]))
    rc, out, err = run(capsys, "retrieve", "--foon", foon, "--kitchen", kitchen, "--goals", goals, "--goal", "bowl",
                       "--method", "ilp", "--json")
    assert rc == 0 and "warning" not in err, err
    res = json.loads(out)
    assert res["goal"] == bowl and res["units"][0]["outputs"] == [bowl]
    assert run(capsys, "retrieve", "--foon", foon, "--kitchen", kitchen, "--goals", goals, "--goal", "bowl",
               "-o", tree)[0] == 0
    rc, out, err = run(capsys, "validate", tree, "--foon", foon, "--kitchen", kitchen, "--goals", goals,
                       "--goal", "bowl", "--json")
    checked = json.loads(out)
    assert rc == 0 and checked["valid"] and checked["goal"] == bowl, out
