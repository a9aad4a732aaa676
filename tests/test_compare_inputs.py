"""compare's tree-file inputs: names that would merge rows, files that cannot be read, files that
match no goal, paths that leave their folder or are folders; the same from the Python API."""
from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest
from conftest import run_cli

from foon_opt import load
from foon_opt.analysis.compare import UNREADABLE
from foon_opt.analysis.treefiles import files_for_pattern, pattern_files, unmatched_files
from foon_opt.errors import FoonError, InputError
from foon_opt.model import ObjectNode as O


@pytest.fixture(scope="module")
def ws():
    return load("models")


@pytest.fixture
def tree_dir(tmp_path, capsys) -> Path:
    """A folder as a peer program leaves it: a good tree, an empty one, a malformed one, a typo, notes."""
    folder = tmp_path / "peer"
    folder.mkdir()
    rc, _, _ = run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "-o", folder / "out_ILP_tea cup.txt")
    assert rc == 0
    (folder / "out_Empty_tea cup.txt").write_text("")
    (folder / "out_Bad_tea cup.txt").write_text("O\tcup\t0\nthis is not a FOON line\n")
    (folder / "out_ILP_tea cupp.txt").write_text("x")
    (folder / "notes.txt").write_text("x")
    return folder


def _csv(out: str) -> list[dict]:
    return list(csv.DictReader(io.StringIO(out)))


def test_a_tree_name_given_twice_or_equal_to_a_method_is_refused(tree_dir, capsys):
    good = f"{tree_dir}/out_ILP_{{goal}}.txt"
    rc, out, err = run_cli(capsys, "compare", "--goal", "tea cup", "--method", "h1",
                           "--tree", f"x={good}", "--tree", f"x={good}")
    assert rc == 2 and out == "" and "error: --tree x: the name is given twice" in err
    rc, out, err = run_cli(capsys, "compare", "--goal", "tea cup", "--method", "h1", "--tree", f"h1={good}")
    assert rc == 2 and out == "" and "error: --tree h1: the name is also a method's row" in err
    # a name equal to a method that is not compared is fine
    rc, out, _ = run_cli(capsys, "compare", "--goal", "tea cup", "--method", "h1", "--tree", f"h2={good}", "--csv")
    assert rc == 0 and [r["method"] for r in _csv(out)] == ["h1", "h2"]


def test_an_unreadable_file_gets_its_row_and_the_others_go_on(tree_dir, capsys):
    rc, out, err = run_cli(capsys, "compare", "--goal", "tea cup", "--method", "ilp:units", "--trees", tree_dir,
                           "--csv")
    assert rc == 1                       # every row made, but a file given could not be scored
    rows = {r["method"]: r for r in _csv(out)}
    assert list(rows) == ["ilp:units", "out_Bad", "out_Empty", "out_ILP"]
    assert rows["out_ILP"]["status"] == "file" and rows["out_ILP"]["units"] == rows["ilp:units"]["units"]
    bad, empty = rows["out_Bad"], rows["out_Empty"]
    assert bad["status"] == empty["status"] == UNREADABLE and bad["units"] == "" and bad["valid_course"] == "False"
    assert "out_Bad_tea cup.txt:2: " in bad["why_not"] and bad["why_not"].startswith("could not read the file: ")
    assert "out_Empty_tea cup.txt: empty file" in empty["why_not"]
    assert "warning: " in err and "out_Bad_tea cup.txt:2: " in err and "its row says it could not be read" in err
    # one note names the files matched to no goal; files of other goals of the data are not listed
    notes = [line for line in err.splitlines() if "named after no goal" in line]
    assert notes == [f"note: --trees {tree_dir}: 2 files named after no goal, not compared (files are named "
                     "PREFIX<goal label>.txt): notes.txt, out_ILP_tea cupp.txt"]
    rc, out, _ = run_cli(capsys, "compare", "--goal", "tea cup", "--method", "ilp:units", "--trees", tree_dir,
                         "--json")
    doc = json.loads(out)
    assert rc == 1 and [r["status"] for r in doc["rows"]] == ["optimal", UNREADABLE, UNREADABLE, "file"]


def test_files_of_goals_not_chosen_are_not_called_unmatched(tree_dir):
    (tree_dir / "out_ILP_whipped cream.txt").write_text("x")
    goals = [O.make("tea cup", ["sweetened tea"]), O.make("whipped cream")]
    assert unmatched_files(tree_dir, goals) == ["notes.txt", "out_ILP_tea cupp.txt"]
    assert "out_ILP_whipped cream.txt" in unmatched_files(tree_dir, goals[:1])


def test_a_folder_given_to_tree_says_to_use_trees(tree_dir, capsys):
    rc, out, err = run_cli(capsys, "compare", "--goal", "tea cup", "--tree", f"t={tree_dir}/")
    assert rc == 2 and out == ""
    assert err.strip().endswith(f"error: --tree t={tree_dir}/: {tree_dir}/ is a folder, not a tree file; use --trees "
                                "DIR for a folder (its files named PREFIX<goal label>.txt)")


def test_a_goal_path_that_leaves_the_folder_says_so(tmp_path):
    (tmp_path / "trees").mkdir()
    (tmp_path / "trees" / "macaroni.txt").write_text("x")
    (tmp_path / "secret.txt").write_text("x")
    leaving = O.make("../secret")
    with pytest.raises(InputError, match=r"file of goal '\.\./secret' was not read: its label would take the path "
                                         r"out of the folder of PATH"):
        pattern_files(f"peer={tmp_path}/trees/{{goal}}.txt", [leaving])
    warned: list[str] = []
    found = files_for_pattern(f"{tmp_path}/trees/{{goal}}.txt", [O.make("macaroni"), leaving], "--tree peer",
                              warn=warned.append)
    assert list(found) == ["macaroni"]
    assert warned == ["--tree peer: the file of goal '../secret' is left out: its label would take the path out of "
                      "the folder of PATH (a '/', a '\\' or a leading '.'), so it is refused"]
    # a label that leaves the folder but names no file is not worth a word
    with pytest.raises(InputError, match="no such file for any goal"):
        pattern_files(f"a={tmp_path}/trees/{{goal}}.txt", [O.make("../nothing")])


def test_api_trees_take_a_path_a_mapping_or_say_what_to_give(ws, tree_dir, capsys):
    good = tree_dir / "out_ILP_tea cup.txt"
    rows = ws.compare("tea cup", methods="ilp:units", trees={
        "pattern": tree_dir / "out_ILP_{goal}.txt", "text": str(good), "mapping": {"tea cup": good},
        "empty": tree_dir / "out_Empty_{goal}.txt"})
    by = {r.method: r for r in rows}
    assert list(by) == ["ilp:units", "pattern", "text", "mapping", "empty"]
    assert {by[n].units for n in ("pattern", "text", "mapping")} == {by["ilp:units"].units}
    assert by["empty"].status == UNREADABLE and "empty file" in by["empty"].why_not
    assert "warning: " in capsys.readouterr().err
    for trees, said in [({"n": 3}, r"trees\['n'\]: expected a path \(str or Path; \{goal\}"),
                        ([good], "trees: expected a dict from a row name"),
                        ({"n": {"tea cup": 3}}, r"trees\['n'\]: expected a path"),
                        ({"n": tree_dir}, "is a folder, not a tree file; foon_opt.analysis.treefiles.tree_files"),
                        ({"ilp:units": good}, "trees: ilp:units: the name is also a method's row")]:
        with pytest.raises(FoonError, match=said):
            ws.compare("tea cup", methods=["ilp:units"], trees=trees)


def test_api_a_string_is_one_method_or_one_state(ws):
    assert [r.method for r in ws.compare("tea cup", methods="h1")] == ["h1"]
    one = ws.retrieve("tea cup", method="h1", states="sweetened tea")
    assert one.goal.states == ws.retrieve("tea cup", method="h1", states=["sweetened tea"]).goal.states
    with pytest.raises(FoonError, match="No object with that label has those states"):
        ws.retrieve("tea cup", method="h1", states="cooked")
    with pytest.raises(FoonError, match="states: expected strings"):
        ws.retrieve("tea cup", method="h1", states=[3])


def test_a_result_without_a_tree_has_no_size_or_reliability(ws):
    r = ws.retrieve("tea cup", method="ilp", avoid_motions="stir")
    assert not r.status.has_tree
    assert (r.n_units, r.reliability, r.total_inputs) == (None, None, None)
    d = r.to_dict()
    assert (d["n_units"], d["reliability"], d["total_inputs"]) == (None, None, None)
    assert "no tree" in ws.picture(r).caption            # was "0 units, reliability 1"
    t = ws.retrieve("tea cup", method="ilp")
    assert (t.n_units, t.total_inputs) == (9, t.to_dict()["total_inputs"]) and 0 < t.reliability < 1


def test_a_folder_prefix_equal_to_a_method_gets_the_folder_name(tree_dir, capsys):
    (tree_dir / "h1_tea cup.txt").write_bytes((tree_dir / "out_ILP_tea cup.txt").read_bytes())
    rc, out, _ = run_cli(capsys, "compare", "--goal", "tea cup", "--method", "h1", "--trees", tree_dir, "--csv")
    methods = [r["method"] for r in _csv(out)]
    assert rc == 1 and methods[0] == "h1" and "peer/h1" in methods and methods.count("h1") == 1
