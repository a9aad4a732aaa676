"""Files given in the wrong place and tree files read back: a kitchen of another format is
refused with its line, ``-o FILE.json`` writes the JSON tree format, the official format marks
the tree's goal (which ``validate`` then picks), and a tree judged against the embedded
models/ says so.
"""
from __future__ import annotations

import json

import pytest
from conftest import need_shared, run_cli

from foon_opt.errors import ParseError
from foon_opt.io.foonfile import format_tree, mark_goals, read_parsed
from foon_opt.io.kitchen import read_kitchen
from foon_opt.model import FunctionalUnit, ObjectNode

T = "\t"


# -- 1. kitchens ------------------------------------------------------------------------------

def test_os_kitchen_with_separators_reads_as_without(tmp_path):
    """The course programs' kitchen readers skip every line that is not O or S: a `//` between
    objects (as a FOON has) separates them and adds nothing."""
    src = need_shared("foon", "course-2021-09", "kitchen.txt")
    lines = src.read_text().splitlines()
    # a // before every O line, and one at the end, as a FOON's unit blocks have them
    spaced = [x for line in lines for x in (["//"] if line.startswith("O") else []) + [line]] + ["//"]
    f = tmp_path / "kitchen.txt"
    f.write_text("\n".join(spaced) + "\n")
    plain = read_kitchen(src)
    assert len(plain) == 803 and read_kitchen(f) == plain


def test_small_os_kitchen_with_separators(tmp_path):
    f = tmp_path / "k.txt"
    f.write_text(f"//\nO{T}tea bag\nS{T}dry\n//\nO{T}kettle\nS{T}empty\n//\n")
    assert [o.describe() for o in read_kitchen(f)] == ["tea bag (dry)", "kettle (empty)"]


@pytest.mark.parametrize("parts,count", [(("foon", "course-2021-09", "kitchen.txt"), 803),
                                         (("foon", "course-2021-09", "goal_nodes.txt"), 5),
                                         (("foon", "course-2021-10", "kitchen.json"), 1174),
                                         (("foon", "course-2021-10", "goal_nodes.json"), 25),
                                         (("foon", "course-2021-10", "goal_nodes_seed5.json"), 5),
                                         (("regressions", "highs-presolve-empty", "kitchen.json"), 3)])
def test_every_real_kitchen_and_goal_file_still_loads(parts, count):
    objs = read_kitchen(need_shared(*parts))
    assert len(objs) == count and all(o.label and "," not in o.label for o in objs)


FOREIGN = [
    ("course-foon", f"# Date created:{T}21.10.2021\n//\nO{T}bowl\nS{T}empty\nM{T}pour\nO{T}bowl\nS{T}contains{T}"
                    "{water}\n//\n", 5, "an M line (a motion): this is a FOON file of units"),
    ("official-foon", f"//\nO1{T}bowl{T}0\nS2{T}empty\nM3{T}pour{T}Assumed{T}Assumed\n", 4,
     "this is a FOON file of units"),
    ("csv-header", "label,states\ntea bag,dry\n", 1, "(a CSV file?)"),
    ("csv-rows", "tea bag,dry\nkettle,empty\n", 1, "(a CSV file?)"),
    ("plain-then-m", f"tea bag{T}dry\nM{T}boil\n", 2, "an M line (a motion): this is a FOON file"),
    ("plain-then-o", f"tea bag{T}dry\nO{T}kettle\n", 2, "an O line among lines of the one-object-a-line layout"),
    ("foon-json", '[{"input_nodes": [], "motion_node": "pour", "output_nodes": []}]', 1,
     "FOON JSON (functional units): this is a FOON file"),
]


@pytest.mark.parametrize("content,line,phrase", [c[1:] for c in FOREIGN], ids=[c[0] for c in FOREIGN])
def test_a_file_of_another_format_is_refused_with_its_line(tmp_path, content, line, phrase):
    f = tmp_path / ("kitchen.json" if content.startswith("[") else "kitchen.txt")
    f.write_text(content)
    with pytest.raises(ParseError) as ei:
        read_kitchen(f)
    assert ei.value.line == line and phrase in str(ei.value), str(ei.value)
    assert ei.value.path.endswith(f.name) and str(ei.value).startswith(f"{ei.value.path}:{line}: ")


def test_a_foon_given_as_kitchen_is_one_error_line(capsys):
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run_cli(capsys, "retrieve", "--data", d, "--kitchen", d / "FOON.txt", "--goal", "greek salad",
                           "--method", "h1")
    assert rc == 2 and out == "" and "Traceback" not in err
    first_m = next(n for n, line in enumerate((d / "FOON.txt").read_text().splitlines(), 1) if line.startswith("M"))
    assert f"error: {d / 'FOON.txt'}:{first_m}: an M line (a motion)" in err and "--data or --foon" in err, err


# -- 2. -o FILE.json --------------------------------------------------------------------------

def test_o_json_writes_the_json_tree_format_and_reads_back(capsys, tmp_path):
    tree = tmp_path / "tea.json"
    rc, out, err = run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "--json", "-o", tree)
    assert rc == 0 and json.loads(out)["n_units"] > 0
    written = json.loads(tree.read_text())
    assert {"functional_units", "source"} <= set(written)
    assert len(written["functional_units"]) == json.loads(out)["n_units"]
    rc, out, err = run_cli(capsys, "validate", tree, "--data", "models", "--goal", "tea cup")
    assert rc == 0 and "CAN RUN" in out, out + err


def test_o_json_is_the_same_as_tree_format_json(capsys, tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.txt"
    assert run_cli(capsys, "retrieve", "--goal", "macaroni", "--method", "ilp", "-o", a)[0] == 0
    assert run_cli(capsys, "retrieve", "--goal", "macaroni", "--method", "ilp", "--tree-format", "json", "-o", b)[0] == 0
    assert a.read_text() == b.read_text()


def test_a_text_format_asked_into_a_json_file_is_refused_before_any_work(capsys, tmp_path):
    tree = tmp_path / "tea.json"
    rc, out, err = run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "--tree-format", "course",
                           "-o", tree)
    assert rc == 2 and out == "" and not tree.exists() and list(tmp_path.iterdir()) == []
    assert err.startswith("error: -o ") and "tea.txt" in err and err.count("\n") == 1, err


def test_o_txt_still_writes_the_foons_own_format(capsys, tmp_path):
    tree = tmp_path / "tea.txt"
    assert run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "-o", tree)[0] == 0
    assert read_parsed(tree).dialect == "course" and not tree.read_text().lstrip().startswith("{")


# -- 3. the goal mark in official tree files -------------------------------------------------

def test_mark_goals_marks_the_goal_alone():
    egg, cracked, shell = ObjectNode.make("egg", ["whole"]), ObjectNode.make("egg", ["cracked"]), ObjectNode.make("shell")
    other = FunctionalUnit((egg,), "crack", (cracked, shell), output_marks=("", "12"))    # another recipe's mark
    own = FunctionalUnit((cracked,), "beat", (ObjectNode.make("egg", ["beaten"]),), output_marks=("7",))
    lost = FunctionalUnit((cracked,), "fry", (ObjectNode.make("egg", ["fried"]),))
    a, b, c = mark_goals([other, own, lost], [own.outputs[0], lost.outputs[0]])
    assert (a.output_marks, b.output_marks, c.output_marks) == (("", ""), ("7",), ("!",))
    assert a.inputs == other.inputs and b.key == own.key and c.key == lost.key
    text = format_tree([other, lost], "official", [lost.outputs[0]])
    assert [line.split(T)[1] for line in text.splitlines() if line.startswith("O") and line.count(T) == 3] == ["egg"]
    assert format_tree([other], "course", [cracked]) == format_tree([other], "course")


@pytest.fixture(scope="module")
def foon111_trees(tmp_path_factory):
    out = tmp_path_factory.mktemp("all111")
    d = need_shared("foon", "foon-111")
    from foon_opt.cli import main
    assert main(["-q", "retrieve", "--data", str(d), "--all-goals", "--method", "ilp", "--semantics", "strict",
                 "--out-dir", str(out), "--tree-format", "official"]) == 1       # 44 goals are out of reach
    return d, out, json.loads((out / "summary.json").read_text())


def test_every_official_tree_marks_its_own_goal_once(foon111_trees):
    _, out, summary = foon111_trees
    rows = [r for r in summary if r["tree"]]
    assert len(rows) == 67
    for r in rows:
        parsed = read_parsed(out / r["tree"], warn=lambda m: None)
        assert [g.describe() for g in parsed.goals] == [r["goal"]], r["tree"]


AMBIGUOUS = ["0002-bacon_macaroni_and_cheese.txt", "0010-cheesy_garlic_bread.txt", "0024-peanut_butter_and_jelly.txt",
             "0032-cheeseburger.txt", "0050-scrambled_eggs_with_bacon-cheese.txt", "0059-best_black_beans.txt",
             "0060-spicy_black_beans.txt", "EPIC-P04_23-massaman_curry_paste.txt"]


@pytest.mark.parametrize("name", AMBIGUOUS)
def test_validate_picks_the_goal_the_tree_file_marks(capsys, foon111_trees, name):
    d, out, summary = foon111_trees
    row = next(r for r in summary if r["tree"] == name)
    label = row["goal"].split(" (")[0]
    for extra in (["--goal", label], []):
        rc, text, err = run_cli(capsys, "validate", out / name, "--data", d, "--semantics", "strict", *extra)
        assert rc == 0 and "*strict   CAN RUN" in text, err
        assert f"goal      {row['goal']}\n" in text, text


def test_validate_without_goal_needs_a_mark(capsys, tmp_path):
    tree = tmp_path / "tea.txt"
    assert run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "-o", tree)[0] == 0
    rc, out, err = run_cli(capsys, "validate", tree, "--data", "models")
    assert rc == 2 and out == "" and "give --goal LABEL: the tree file marks no goal object" in err, err


# -- 4. the data a tree is judged against ----------------------------------------------------

def test_validate_without_data_says_it_used_the_embedded_models(capsys, tmp_path):
    tree = tmp_path / "tea.txt"
    assert run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "-o", tree)[0] == 0
    rc, out, err = run_cli(capsys, "validate", tree, "--goal", "tea cup")
    assert rc == 0 and "embedded demo data models/" in err and "give --data DIR" in err and "models/" not in out
    rc, out, err = run_cli(capsys, "validate", tree, "--data", "models", "--goal", "tea cup")
    assert rc == 0 and "embedded" not in err
    rc, out, err = run_cli(capsys, "-q", "validate", tree, "--goal", "tea cup")
    assert rc == 0 and err == ""


def test_validate_of_a_missing_tree_is_one_error_line_without_the_note(capsys, tmp_path):
    rc, out, err = run_cli(capsys, "validate", tmp_path / "none.txt")
    assert rc == 2 and out == "" and err.startswith("error: ") and err.count("\n") == 1, err


def test_export_of_a_tree_in_the_official_format_marks_its_goal_alone(capsys, tmp_path):
    """foon-111 marks two macaroni and cheese objects; an exported tree marks only its own, so
    validate FILE without --goal checks that one, as retrieve's tree files do."""
    d, out = need_shared("foon", "foon-111"), tmp_path / "mac.txt"
    rc, _, err = run_cli(capsys, "export", "--data", d, "--goal", "macaroni and cheese", "--container", "plate",
                         "--method", "ilp", "--semantics", "strict", "--format", "official", "-o", out)
    assert rc == 0, err
    tree = read_parsed(out)
    assert [g.describe() for g in tree.goals] == [
        "macaroni and cheese (contains black pepper, cheese, egg white and yolk, macaroni, milk, salt; on [plate])"]
    rc, text, err = run_cli(capsys, "validate", out, "--data", d, "--semantics", "strict")
    assert rc == 0 and "*strict   CAN RUN" in text and "on [plate]" in text.splitlines()[1], err


def test_render_of_a_marked_tree_file_takes_its_goal_without_goal(capsys, tmp_path):
    d, tree = need_shared("foon", "foon-111"), tmp_path / "mac.txt"
    assert run_cli(capsys, "export", "--data", d, "--goal", "macaroni and cheese", "--container", "plate",
                   "--method", "ilp", "--semantics", "strict", "--format", "official", "-o", tree)[0] == 0
    pictures = []
    for extra in ([], ["--goal", "macaroni and cheese"]):
        out = tmp_path / f"p{len(pictures)}.dot"
        rc, _, err = run_cli(capsys, "render", "--tree", tree, "--data", d, "--semantics", "strict", "-o", out, *extra)
        assert rc == 0, err
        pictures.append(out.read_text())
    assert pictures[0] == pictures[1] and "peripheries=2" in pictures[0]


def test_a_label_with_a_comma_and_a_space_is_a_label_not_a_csv(tmp_path):
    from foon_opt.io.kitchen import read_objects

    path = tmp_path / "k.txt"
    path.write_text("salt, kosher\npepper\n")
    assert [o.label for o in read_objects(path)] == ["salt, kosher", "pepper"]
    path.write_text("label,state\ntea bag,dry\n")
    with pytest.raises(ParseError, match="a CSV file"):
        read_objects(path)
