"""The validator on hand-made trees and on every task-tree file other programs wrote."""
from __future__ import annotations

import re

import pytest
from cases import CASES, a, c, g, k, p, q
from conftest import need_shared

from foon_opt import read_goals, read_kitchen, read_utensils, validate
from foon_opt.io.foonfile import read_parsed
from foon_opt.model import FunctionalUnit as U


def test_reorders_a_tree_given_out_of_order():
    units = [U((c,), "cook", (g,)), U((k,), "cut", (c,))]
    rep = validate(units, [k], g)
    assert rep.valid and not rep.file_order_ok and rep.order == [1, 0]


def test_missing_input_named():
    rep = validate([U((k, a), "mix", (g,))], [k], g)
    assert not rep.valid and rep.problems[0].kind == "missing" and rep.problems[0].objects == (a,)
    assert "neither in the kitchen nor made by another unit" in rep.reason


def test_cycle_named():
    units = [U((p,), "a", (q,)), U((q,), "b", (p,)), U((q,), "c", (g,))]
    rep = validate(units, [k], g)
    assert not rep.valid and rep.problems[0].kind == "cycle" and set(rep.problems[0].units) == {0, 1}


def test_a_cycle_is_named_beside_a_missing_item():
    """beef stroganoff's H1 tree: a missing item elsewhere once hid the cycle of units 11 and 12."""
    units = [U((k, a), "mix", (c,)), U((p,), "a", (q,)), U((q,), "b", (p,)), U((q, c), "c", (g,))]
    rep = validate(units, [k], g)
    assert not rep.valid and {x.kind for x in rep.problems} == {"missing", "cycle", "goal_not_made"}
    assert set(next(x for x in rep.problems if x.kind == "cycle").units) == {1, 2}


def test_own_output_never_satisfies_own_input():
    rep = validate([U((q, k), "stir", (q,)), U((q,), "cook", (g,))], [k], g)
    assert not rep.valid and rep.problems[0].kind == "needs_own_output"


def test_goal_never_made():
    rep = validate([U((k,), "cut", (c,))], [k], g)
    assert not rep.valid and [x.kind for x in rep.problems] == ["goal_not_made"]


def test_unit_that_cannot_run_spoils_the_tree_even_if_goal_is_made():
    rep = validate([U((k,), "cook", (g,)), U((a,), "cut", (c,))], [k], g)
    assert not rep.valid and rep.problems[0].kind == "missing"


def test_course_semantics_bare_objects_and_utensil_pairs():
    from foon_opt import ObjectNode as O

    knife = O.make("knife")
    onion_in_bowl = O.make("onion", ["chopped"], container="bowl")
    bowl_onion = O.make("bowl", ingredients=["onion"])
    unit = U((bowl_onion, onion_in_bowl, knife), "mix", (g,))
    kitchen = [onion_in_bowl]
    assert not validate([unit], kitchen, g, "strict", frozenset({"bowl"})).valid
    rep = validate([unit], kitchen, g, "course", frozenset({"bowl"}))
    assert rep.valid and rep.semantics.value == "course"
    assert not validate([unit], kitchen, g, "course", frozenset()).valid   # bowl is no utensil then


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_all_units_of_each_case_judged(case):
    rep = validate(case.units, case.kitchen, case.goal)
    if case.fewest_units is None:
        assert not rep.valid and rep.problems
    elif case.name not in ("two_producers",):
        assert rep.valid


# -- the peer outputs ----------------------------------------------------------------------------------
# Verdict per file on course-2021-10, two letters: course then strict. 1 = can run; otherwise the
# kind of the first problem: M an input neither in the kitchen nor made in the tree, C a cycle of
# units waiting on each other, O a unit waiting on its own output. Columns: the paper's 5 goals.
GOALS = ["greek salad", "ice", "macaroni", "sweet potato", "whipped cream"]
CODE = {"missing": "M", "cycle": "C", "needs_own_output": "O", "goal_not_made": "G"}
PEERS = """
Ambeeru-Vignesh+Knowledge-Retrieval/output_AStar_{} 1M 11 11 11 OO
Ambeeru-Vignesh+Knowledge-Retrieval/output_IDS_{} 1M 11 11 11 OO
FarhatBuet14+KitchenHelp-Task-Tree-Retrieval/output_ids_{} 1M 11 CC 11 OO
FarhatBuet14+KitchenHelp-Task-Tree-Retrieval/output_input_objects_{} 1M 11 11 11 OO
FarhatBuet14+KitchenHelp-Task-Tree-Retrieval/output_success_rate_{} 1M 11 CC 11 OO
ShivaKrishnaReddyKotha+Trask-Tree-Retrieval/output_BFS_h1_{} 11 11 11 11 OO
ShivaKrishnaReddyKotha+Trask-Tree-Retrieval/output_BFS_h2_{} 11 11 11 11 OO
ShivaKrishnaReddyKotha+Trask-Tree-Retrieval/output_IDS_{} 11 11 CC 11 OO
rajp235+machine_learning_receipe_generation/output_BFS_{} 1M 11 11 11 OO
rajp235+machine_learning_receipe_generation/output_IDS_{} 1M 11 11 11 OO
rajp235+machine_learning_receipe_generation/output_greedy_input_{} 1M 11 11 11 OO
rajp235+machine_learning_receipe_generation/output_greedy_success_{} 1M 11 11 11 OO
rajp235+machine_learning_receipe_generation/variant_course_motion_txt/output_greedy_success_{} 1M 11 CC 11 OO
ryanstapf+FOONSearch/output_BFS_{} 1M 11 11 11 OO
ryanstapf+FOONSearch/output_Greedy_BFS_NumObjects_{} 1M 11 11 11 OO
ryanstapf+FOONSearch/output_Greedy_BFS_SuccessRate_{} 1M 11 CC 11 OO
ryanstapf+FOONSearch/output_Iter_Deep_{} 1M 11 11 11 OO
sainikhil08+AI_MonteCarloTreeSearch/run1/output_mcts_{} 1M 11 CC 11 OO
sainikhil08+AI_MonteCarloTreeSearch/run2/output_mcts_{} 1M 11 11 11 OO
sainikhil08+AI_MonteCarloTreeSearch/run3/output_mcts_{} 1M 11 CC 11 OO
sandeep24599+Task-Tree-Retrival-for-Robotic-cooking/output_Heuristic1_{} 1M 11 CC 11 OO
sandeep24599+Task-Tree-Retrival-for-Robotic-cooking/output_Heuristic2_{} 1M 11 11 11 OO
sandeep24599+Task-Tree-Retrival-for-Robotic-cooking/output_IDDFS_{} 1M 11 11 11 OO
tarungarimella+Ml-Project/IDDFS_{} 1M 11 11 11 OO
tarungarimella+Ml-Project/h1_greedy_{} 1M 11 CC 11 OO
tarungarimella+Ml-Project/h2_greedy_{} 1M 11 1M 11 OO
"""


def _code(rep) -> str:
    return "1" if rep.valid else CODE[rep.problems[0].kind]


@pytest.fixture(scope="module")
def course_world():
    d = need_shared("foon", "course-2021-10")
    return (read_kitchen(d / "kitchen.json"), {x.label: x for x in read_goals(d / "goal_nodes.json")},
            read_utensils(d / "utensils.txt"))


def test_every_peer_output_on_course_2021_10(course_world):
    kitchen, goals, utensils = course_world
    root = need_shared("peer-outputs")
    rows = [(pattern.format(goal) + ".txt", goal, want) for pattern, *codes in map(str.split, PEERS.strip().splitlines())
            for goal, want in zip(GOALS, codes)]
    assert len(rows) == 130
    on_disk = {str(f.relative_to(root)) for f in root.rglob("*.txt") if "sivaa-s" not in str(f)}
    assert {r[0] for r in rows} == on_disk                      # every file is judged
    for rel, goal, want in rows:
        units = read_parsed(root / rel).units
        got = "".join(_code(validate(units, kitchen, goals[goal], sem, utensils)) for sem in ("course", "strict"))
        assert got == want, (rel, got, want)
    # What the table says: only whipped cream never runs; strict rejects most greek salad trees.
    assert all(w == "OO" for _, g, w in rows if g == "whipped cream")
    assert sum(w == "1M" for _, g, w in rows if g == "greek salad") == 23


def test_no_whipped_cream_tree_can_run_and_why(course_world):
    """Every peer whipped-cream tree needs the 'pour and blend' unit, which waits on its own output."""
    kitchen, goals, utensils = course_world
    root = need_shared("peer-outputs")
    files = sorted(f for f in root.rglob("*whipped cream.txt"))
    assert len(files) == 26
    for f in files:
        units = read_parsed(f).units
        for sem in ("course", "strict"):
            rep = validate(units, kitchen, goals["whipped cream"], sem, utensils)
            assert not rep.valid
            first = rep.problems[0]
            assert first.kind == "needs_own_output", (f.name, sem, rep.reason)
            blend = [x for x in rep.problems if x.kind == "needs_own_output"
                     and units[x.units[0]].motion == "pour and blend"]
            assert blend and blend[0].objects[0].label == "mixing bowl"
            assert "pudding mix" in blend[0].objects[0].ingredients


def test_greek_salad_trees_need_the_course_utensil_rule(course_world):
    """The paper's greek salad trees run only when 'bottle contains {olive oil}' is implied by
    'olive oil in [bottle]' (course): the kitchen has the oil in its bottle, not the bottle state."""
    kitchen, goals, utensils = course_world
    f = need_shared("peer-outputs", "sandeep24599+Task-Tree-Retrival-for-Robotic-cooking",
                    "output_IDDFS_greek salad.txt")
    units = read_parsed(f).units
    assert validate(units, kitchen, goals["greek salad"], "course", utensils).valid
    strict = validate(units, kitchen, goals["greek salad"], "strict", utensils)
    assert not strict.valid and strict.problems[0].kind == "missing"
    assert strict.problems[0].objects[0].describe() == "bottle (contains olive oil)"


def test_sivaa_outputs_on_course_2021_09():
    d = need_shared("foon", "course-2021-09")
    kitchen, goals = read_kitchen(d / "kitchen.txt"), read_goals(d / "goal_nodes.txt")
    utensils = read_utensils(need_shared("foon", "course-2021-10", "utensils.txt"))
    root = need_shared("peer-outputs", "sivaa-s+AI-Recipe_Detector")
    # N: 0 greek salad, 1 whipped cream, 2 sweet potato, 3 macaroni, 4 ice (goal_nodes.txt order).
    expected = {"solutionfile0": (True, False), "solutionfile1": (False, False), "solutionfile2": (True, False),
                "solutionfile3": (True, True), "solutionfile4": (True, True),
                "modifiedsolutionfile0": (False, False), "modifiedsolutionfile1": (False, False),
                "modifiedsolutionfile2": (True, False), "modifiedsolutionfile3": (False, False),
                "modifiedsolutionfile4": (True, True)}
    for name, (want_course, want_strict) in expected.items():
        n = int(re.search(r"(\d)$", name).group(1))
        units = read_parsed(root / f"{name}.txt").units
        got = tuple(validate(units, kitchen, goals[n], s, utensils).valid for s in ("course", "strict"))
        assert got == (want_course, want_strict), name


def test_a_unit_the_file_lists_twice_is_a_remark_and_counts_twice():
    """sivaa-s's sweet potato tree lists two pick-and-place units twice: scored as written (7
    units), each repeat named, and compare's row says so."""
    d = need_shared("foon", "course-2021-09")
    kitchen, goals = read_kitchen(d / "kitchen.txt"), read_goals(d / "goal_nodes.txt")
    units = read_parsed(need_shared("peer-outputs", "sivaa-s+AI-Recipe_Detector", "solutionfile2.txt")).units
    rep = validate(units, kitchen, goals[2], "course")
    repeats = [(r.units, r.message) for r in rep.remarks if r.kind.value == "repeated"]
    assert rep.valid and rep.n_units == len(units) == 7
    assert [u for u, _ in repeats] == [(0, 1), (4, 5)]
    assert repeats[0][1] == "unit 2 (pick-and-place) repeats unit 1: the tree lists it again, and counts each listing"
    once = list(dict.fromkeys(units))
    assert not [r for r in validate(once, kitchen, goals[2], "course").remarks if r.kind.value == "repeated"]


def test_a_unit_listed_again_is_no_other_maker_of_what_it_needs():
    """sivaa-s's solutionfile1 lists 'pour and blend', which needs its own output, twice: that read
    as a cycle of the unit with its copy ('3 -> 8 -> 3'); it is one unit that needs its own output."""
    loop = U((p, k), "blend", (p, g))
    rep = validate([loop, loop], [k], g)
    assert not rep.valid and {x.kind for x in rep.problems} == {"needs_own_output", "goal_not_made"}
    assert "which the kitchen lacks and only this unit makes (the tree lists it again as unit 2)" in rep.reason


def test_the_report_says_when_the_goal_is_made_and_how_many_problems_it_left_out():
    from foon_opt.present.report import validation_text
    from foon_opt.semantics import Semantics

    # the goal is made by unit 1; units 2-8 each need an object nobody makes
    units = [U((k,), "make", (g,))] + [U((k, a), f"n{i}", (c,)) for i in range(7)]
    rep = validate(units, [k], g)
    assert not rep.valid and rep.goal_made and len(rep.problems) == 7
    text = validation_text("t.txt", units, g, {Semantics.COURSE: rep}, rep)
    assert text.count("also:") == 5 and "... and 1 more (--json lists them all)" in text
    assert "the goal is made all the same: the tree fails only by the units above" in text


def test_compare_says_how_many_more_problems_validate_lists():
    from foon_opt.analysis.compare import why_not
    from foon_opt.semantics import Semantics

    units = [U((k, a), "mix", (c,)), U((p,), "a", (q,)), U((q,), "b", (p,)), U((q, c), "c", (g,))]
    reps = {s: validate(units, [k], g, s) for s in Semantics}
    assert why_not(reps, Semantics.COURSE).endswith("(and 1 more problem; foon-opt validate lists them)")


def test_a_repeated_unit_that_cannot_run_is_reported_once():
    """Each listing of a unit fails as the first does: the problem is said once, at the first
    listing, which names the others; the remarks name each repeat."""
    loop = U((p, k), "blend", (p, g))
    rep = validate([loop, loop, loop], [k], g)
    own = [x for x in rep.problems if x.kind.value == "needs_own_output"]
    assert [x.units for x in own] == [(0,)] and own[0].message.endswith("(the tree lists it again as units 2, 3)")
    lacking = U((k, a), "mix", (g,))
    rep = validate([lacking, lacking], [k], g)
    assert [(x.kind.value, x.units) for x in rep.problems] == [("missing", (0,)), ("goal_not_made", ())]
    assert [x.units for x in rep.remarks if x.kind.value == "repeated"] == [(0, 1)]


def test_a_unit_listed_three_times_is_counted_by_listings_and_a_foreign_one_said_once():
    from foon_opt.foon import Foon
    from foon_opt.validate import repeats_note

    mix = U((k,), "mix", (g,))
    rep = validate([mix, mix, mix], [k], g)
    assert repeats_note(rep.remarks) == ("the tree repeats 2 listings, and counts each: unit 2 (mix) repeats unit 1, "
                                         "unit 3 (mix) repeats unit 1")
    other = Foon.from_units([U((k,), "stir", (g,))])
    rep = validate([mix, mix], [k], g, foon=other)
    assert [(x.kind.value, x.units) for x in rep.problems] == [("not_in_foon", (0,))]


def test_repeats_are_found_whatever_the_listing_order_and_only_among_equal_units():
    """A unit listed again with its objects in another order is a repeat; units that share a
    motion and an output but differ are not (the validator buckets units by motion and lowest
    output before it compares them)."""
    from foon_opt.model import ObjectNode as O
    from foon_opt.validate import first_listings

    x, y, z, w = O.make("x"), O.make("y", ["cut"]), O.make("z", ["cut"]), O.make("w")
    units = [U((x, w), "cut", (y, z)), U((x,), "cut", (y, z)), U((w, x), "cut", (z, y)), U((x,), "cut", (y,))]
    rep = validate(units, [x, w], z, "strict")
    assert [r.units for r in rep.remarks if r.kind.value == "repeated"] == [(0, 2)]
    ids = {x: 0, w: 1, y: 2, z: 3}
    assert first_listings(units, [[ids[o] for o in u.outputs] for u in units]) == [0, 1, 0, 3]


def test_a_repeat_whose_first_listing_ran_still_says_why_it_cannot_run():
    """Under the official identity two equal units may need different inputs (the set of salt's
    relation lines is the same, its container, the last [x], is not; a paired utensil reads the
    container): the first listing runs, the repeat does not, and it must say why (it was left
    without a reason, as a copy of a listing that had run)."""
    from foon_opt.identity import StateLine as L
    from foon_opt.model import ObjectNode as O

    bowl = O("bowl", (L("contains", "{", ("salt",)),), identity="official")
    salt1 = O("salt", (L("from", "[", "shaker"), L("in", "[", "bowl")), identity="official")
    salt2 = O("salt", (L("in", "[", "bowl"), L("from", "[", "shaker")), identity="official")
    pot = O("pot", (L("contains", "{", ("salt",)),), identity="official")
    first, again = U((bowl, salt1), "pour", (pot,)), U((bowl, salt2), "pour", (pot,))
    assert first == again and salt1.container != salt2.container
    for tree, late in (([first, again], 2), ([again, first], 1)):
        rep = validate(tree, [salt1], pot, "course", frozenset({"bowl"}))
        assert not rep.valid and [p.kind.value for p in rep.problems] == ["missing"], rep.problems
        assert rep.problems[0].message.startswith(f"unit {late} (pour) needs bowl (contains salt)")
