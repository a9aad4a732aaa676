"""A tree file is a task tree of the FOON it is judged against only when each of its units is one
of the FOON's units (a made-up unit would score below the proved optimum); and a tree of no
units that foon-opt writes reads back as the empty tree it is.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from conftest import need_shared, run_cli

from foon_opt import load
from foon_opt.foon import Foon
from foon_opt.io.foonfile import format_tree, read_foon, read_parsed
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode as O
from foon_opt.validate import IssueKind, validate

T = "\t"
GREEK = ("greek salad", ["mixed"], ["tomato", "onion", "cucumber", "sweet pepper", "green pepper", "oregano",
                                    "black olive", "salt", "lemon", "olive oil", "feta cheese"], "mixing bowl")


def _magic_tree(path: Path) -> Path:
    """The tester's tree: one made-up unit, onion (whole) -> the FOON's greek salad."""
    label, states, ingredients, box = GREEK
    path.write_text(f"//\nO{T}onion\nS{T}whole\nM{T}magic\nO{T}{label}\n" + "".join(f"S{T}{s}\n" for s in states)
                    + f"S{T}contains{T}{{{','.join(ingredients)}}}\nS{T}in{T}[{box}]\n//\n")
    return path


# -- 1. units that are not the FOON's ----------------------------------------------------------------

def test_a_unit_the_foon_lacks_is_a_problem_with_its_number_motion_and_closest_unit():
    a, b, c = O.make("a", ["raw"]), O.make("b", ["cut"]), O.make("c", ["cooked"])
    foon = Foon.from_units([U((a,), "cut", (b,)), U((b,), "cook", (c,))])
    tree = [U((a,), "cut", (b,)), U((b,), "fry", (c,))]     # runs, but the FOON has no fry unit
    assert validate(tree, [a], c, "strict").valid            # without the FOON: it runs
    rep = validate(tree, [a], c, "strict", foon=foon)
    assert not rep.valid and rep.order is None and [p.kind for p in rep.problems] == [IssueKind.NOT_IN_FOON]
    assert rep.problems[0].units == (1,)
    assert rep.reason == ("unit 2 (fry) is not a unit of the FOON (no unit has its motion, inputs and outputs); "
                          "the closest is FOON unit #2 (cook): its motion is 'cook'")
    # the FOON's own units, and the same unit under another order of its objects, are its units
    assert validate([U((a,), "cut", (b,)), U((b,), "cook", (c,))], [a], c, "strict", foon=foon).valid
    # an empty FOON (none read) checks nothing
    assert validate(tree, [a], c, "strict", foon=Foon.from_units([])).valid


def test_the_closest_unit_says_what_differs_in_objects():
    a, b, c, k = O.make("a", ["raw"]), O.make("b", ["cut"]), O.make("c", ["cooked"]), O.make("knife")
    foon = Foon.from_units([U((a, k), "cut", (b, k))])
    rep = validate([U((a,), "cut", (b, c))], [a], b, "strict", foon=foon)
    assert rep.reason.endswith("the closest is FOON unit #1 (cut): it also takes knife; it also makes knife; "
                               "it does not make c (cooked)"), rep.reason


@pytest.fixture(scope="module")
def course10():
    return load(need_shared("foon", "course-2021-10"), warn=lambda m: None)


def test_a_made_up_unit_is_refused_by_validate_and_gets_no_gap_in_compare(capsys, tmp_path, course10):
    """The tester's case: one made-up unit made greek salad CAN RUN, and scored -24 units against the
    proved optimum of 25."""
    fake = _magic_tree(tmp_path / "fake2.txt")
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run_cli(capsys, "validate", fake, "--data", d, "--goal", "greek salad")
    assert rc == 1 and "CAN RUN" not in out and out.count("CANNOT RUN: unit 1 (magic) is not a unit of the FOON") == 2
    rows = course10.compare("greek salad", methods="ilp:units", trees={"magic": fake})
    best, magic = rows
    assert best.units == 25 and best.gap_units == 0
    assert (magic.units, magic.valid_course, magic.valid_strict, magic.gap_units, magic.gap_reliability) == \
        (1, False, False, None, None)
    assert magic.why_not.startswith("unit 1 (magic) is not a unit of the FOON")
    # every row that has a gap against a proved optimum has a gap >= 0
    assert all(r.gap_units is None or r.gap_units >= 0 for r in rows)


def test_the_api_refuses_a_hand_built_unit_and_takes_the_foons_own(course10):
    ws = course10
    res = ws.retrieve("ice", method="ilp")
    assert ws.validate(res).valid and ws.validate(list(res.units), "ice").valid
    onion = O.make("onion", ["whole"])
    fake = [U((onion,), "magic", (ws.goal("ice"),))]
    rep = ws.validate(fake, "ice")
    assert not rep.valid and rep.problems[0].kind is IssueKind.NOT_IN_FOON and rep.problems[0].units == (0,)
    # the picture of the same units marks it, as render --tree does (it drew a tree that runs)
    assert "is not a unit of the FOON" in ws.picture(fake, "ice").to_dot()


def test_every_unit_of_every_peer_tree_is_a_unit_of_its_foon():
    """The 130 peer files on course-2021-10 and sivaa-s's 10 on course-2021-09: every unit is one
    of its FOON's, however the file lays out its states and ingredients (none is made up)."""
    root = need_shared("peer-outputs")
    foons = {v: read_foon([need_shared("foon", v, "FOON.txt")], warn=lambda m: None)
             for v in ("course-2021-10", "course-2021-09")}
    files = sorted(root.rglob("*.txt"))
    assert len(files) == 140
    for f in files:
        foon = foons["course-2021-09" if "sivaa-s" in str(f) else "course-2021-10"]
        units = read_parsed(f, warn=lambda m: None).units
        assert all(foon.unit_id(u) is not None for u in units), f


def test_sivaa_s_trees_are_not_all_trees_of_the_later_foon():
    """sivaa-s's files were written on course-2021-09: on course-2021-10 some of their units are
    not the FOON's (its ice unit needs 'drinking glass', which course-2021-10 spells 'drinking glas')."""
    foon = read_foon([need_shared("foon", "course-2021-10", "FOON.txt")], warn=lambda m: None)
    units = read_parsed(need_shared("peer-outputs", "sivaa-s+AI-Recipe_Detector", "solutionfile4.txt"),
                        warn=lambda m: None).units
    assert [foon.unit_id(u) for u in units] == [None]


# -- 2. a tree of no units reads back -------------------------------------------------------------------

@pytest.fixture()
def egg_world(tmp_path):
    """A tiny FOON whose goal, egg (whole), is already in the kitchen."""
    d = tmp_path / "egg"
    d.mkdir()
    (d / "FOON.txt").write_text(f"//\nO{T}egg\nS{T}whole\nM{T}crack\nO{T}egg\nS{T}cracked\n//\n")
    (d / "kitchen.txt").write_text(f"O{T}egg\nS{T}whole\n")
    return d


@pytest.mark.parametrize("fmt", ["course", "official", "json"])
def test_a_tree_of_no_units_written_by_retrieve_reads_back(capsys, tmp_path, egg_world, fmt):
    tree = tmp_path / f"e_{fmt}.txt"
    goal = ("--goal", "egg", "--state", "whole")
    rc, out, err = run_cli(capsys, "retrieve", "--data", egg_world, *goal, "-o", tree, "--tree-format", fmt)
    assert rc == 0 and "wrote 0 units" in err, err
    assert read_parsed(tree).units == []
    rc, out, err = run_cli(capsys, "validate", tree, "--data", egg_world, *goal)
    assert rc == 0 and "*course   CAN RUN" in out and "(0 units)" in out, err
    rc, out, err = run_cli(capsys, "compare", "--data", egg_world, *goal, "--method", "ilp", "--tree", f"t={tree}")
    assert rc == 0 and "unreadable" not in out and re.search(r"\n\S+\s+t\s+file\s+0\s", out), out


def test_format_tree_of_no_units_says_it_is_empty_and_reads_back(tmp_path):
    for fmt in ("course", "official", "json"):
        text = format_tree([], fmt)
        assert "empty" in text, fmt
        f = tmp_path / f"{fmt}.txt"
        f.write_text(text)
        assert read_parsed(f).units == [], fmt
    assert json.loads(format_tree([], "json"))["functional_units"] == []


@pytest.mark.parametrize("content, phrase", [
    ("", "empty file"),
    ("//\n", "no functional units found"),
    ("//\n//\n", "no functional units found"),
    ("# a note\n//\n", "no functional units found"),
    ("garbage\n", "expected a line starting with O, S, M, // or #"),
    ('{"functional_units": []}', "no functional units found"),
])
def test_a_file_of_no_units_without_the_empty_mark_is_still_an_error(capsys, tmp_path, egg_world, content, phrase):
    f = tmp_path / "t.txt"
    f.write_text(content)
    rc, out, err = run_cli(capsys, "validate", f, "--data", egg_world, "--goal", "egg")
    assert rc == 2 and out == "" and phrase in err and "Traceback" not in err, err


@pytest.mark.parametrize("content", ["# Tree:\tempty\n//\n", "# Tree:  Empty (the egg is on hand)\n",
                                     '{"functional_units": [], "tree": "empty"}'])
def test_a_hand_written_empty_mark_is_enough(capsys, tmp_path, egg_world, content):
    """The mark is the word 'empty' after '# Tree:' (JSON: a "tree" value starting with it), with
    any tail; a file of no units without it says how to write it."""
    f = tmp_path / ("t.json" if content.startswith("{") else "t.txt")
    f.write_text(content)
    assert read_parsed(f).units == []
    f.write_text(content.replace("mpty", "mptiness is not a mark").replace("Tree:", "Tre:"))
    rc, out, err = run_cli(capsys, "validate", f, "--data", egg_world, "--goal", "egg")
    assert rc == 2 and "no functional units found" in err and "empty" in err.split("found", 1)[1], err


def test_the_json_mark_alone_is_the_empty_tree(capsys, tmp_path, egg_world):
    """README's '"tree": "empty"' is enough without a "functional_units" list (it was refused as
    missing one); a bare list cannot hold the mark, so its error names the object that can."""
    f = tmp_path / "t.json"
    f.write_text('{"tree": "empty"}')
    rc, out, err = run_cli(capsys, "validate", f, "--data", egg_world, "--goal", "egg", "--state", "whole")
    assert rc == 0 and out.rstrip().endswith("no unit to run: the goal is at hand"), (out, err)
    for content, hint in (("[]", '{"functional_units": [], "tree": "empty"}'),
                          ('{"functional_units": []}', 'says so with "tree": "empty")')):
        f.write_text(content)
        rc, out, err = run_cli(capsys, "validate", f, "--data", egg_world, "--goal", "egg")
        assert rc == 2 and "no functional units found" in err and hint in err, err


def test_a_foreign_unit_no_foon_unit_is_near_names_the_objects_the_foon_lacks():
    """sivaa-s's greek salad opens a 'garlic press' that course-2021-10 spells 'garlic pres': no FOON
    unit shares an object with it, so the problem names what the FOON lacks and the closest label."""
    from foon_opt.foon import Foon
    from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    from foon_opt.validate import foreign_units

    def press(label, state):
        return O.make(label, ["empty", state])

    foon = Foon.from_units([U((press("garlic pres", "closed"),), "open", (press("garlic pres", "opened"),))])
    (issue,) = foreign_units([U((press("garlic press", "closed"),), "open", (press("garlic press", "opened"),))], foon)
    assert issue.message.endswith("; no FOON unit makes its outputs or takes its inputs; garlic press (closed; empty) "
                                  "and 1 more are not objects of the FOON (the closest label to 'garlic press': "
                                  "'garlic pres')")


def test_a_foreign_unit_of_known_labels_is_not_told_to_respell_them():
    """Every label is the FOON's, only the states differ: no closest label (it had offered 'onion
    ring' for 'onion'), but that the FOON's objects of that label differ."""
    from foon_opt.foon import Foon
    from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    from foon_opt.validate import foreign_units

    foon = Foon.from_units([U((O.make("onion", ["whole"]),), "cut", (O.make("onion", ["sliced"]),)),
                            U((O.make("onion ring", ["raw"]),), "fry", (O.make("onion ring", ["fried"]),))])
    (issue,) = foreign_units([U((O.make("onion", ["zzz"]),), "cut", (O.make("onion", ["yyy"]),))], foon)
    assert issue.message.endswith("onion (zzz) and 1 more are not objects of the FOON (its 2 'onion' objects "
                                  "differ in their states, relations or ingredients)"), issue.message
    (issue,) = foreign_units([U((O.make("onion", ["zzz"]),), "cut", (O.make("onoin", ["yyy"]),))], foon)
    assert issue.message.endswith("(the closest label to 'onoin': 'onion')"), issue.message


def test_validate_of_an_empty_tree_says_there_is_nothing_to_run(capsys, tmp_path, egg_world):
    f = tmp_path / "t.txt"
    f.write_text("# Tree:\tempty\n")
    rc, out, err = run_cli(capsys, "validate", f, "--data", egg_world, "--goal", "egg", "--state", "whole")
    assert rc == 0 and out.rstrip().endswith("no unit to run: the goal is at hand"), out
    assert "execution order" not in out
    rc, out, err = run_cli(capsys, "validate", f, "--data", egg_world)
    assert rc == 2 and "an empty tree has no object to mark" in err
