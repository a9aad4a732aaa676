"""Robot and human: the tree and who does each step chosen together, against brute force over
unit subsets and assignments; the Pareto front; the two-step baseline; reports and exports."""
from __future__ import annotations

import math

import pytest
from brute import DISHES, reached, small_foons, subsets
from conftest import need_shared, run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, Status
from foon_opt.analysis.assignment import HumanCosts, assign, assign_after, assignment_text, human_pareto
from foon_opt.errors import InputError, ParseError
from foon_opt.io.profile import read_human_costs
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.profile import Profile

o = ObjectNode.make
k, a, b, g = o("k", ["raw"]), o("a", ["x"]), o("b", ["y"]), o("g", ["done"])
# short: k -> g in one risky step (0.2); long: k -> a -> b -> g, each 0.9
UNITS = [U((k,), "risky", (g,)), U((k,), "m1", (a,)), U((a,), "m2", (b,)), U((b,), "m3", (g,))]
RATES = {"risky": 0.2, "m1": 0.9, "m2": 0.9, "m3": 0.9}


def ctx() -> Context:
    return Context(Foon.from_units(UNITS), frozenset({k}), Profile(RATES, {}, 1.0), "strict")


def test_one_human_step_makes_the_short_tree_best_and_the_baseline_misses_nothing_here():
    cx = ctx()
    gid = cx.foon.object_id[g]
    robot = assign(cx, gid, HumanCosts({"*": 1.0}), max_human=0)
    assert robot.status is Status.OPTIMAL and robot.n_units == 3 and robot.reliability == pytest.approx(0.729)
    one = assign(cx, gid, HumanCosts({"*": 1.0}), max_human=1)
    assert one.n_units == 1 and one.human_steps == 1 and one.reliability == 1.0 and one.human_cost == 1.0
    assert one.who(0) == "human" and one.rates == {0: 1.0}


def test_joint_choice_beats_fewest_units_first_when_the_human_rate_is_below_one():
    cx = ctx()
    gid = cx.foon.object_id[g]
    human = HumanCosts({"*": 1.0}, {"risky": 0.5})            # the human does the risky step at 0.5
    from foon_opt.retrieval import retrieve

    first = retrieve(cx, gid, "ilp")                          # the fewest units: the risky step alone
    assert first.unit_ids == [0]
    after = assign_after(cx, gid, first, human, max_human=1)
    joint = assign(cx, gid, human, max_human=1)
    assert after.reliability == pytest.approx(0.5) and after.n_units == 1
    assert joint.reliability == pytest.approx(0.81) and joint.n_units == 3 and joint.human_steps == 1
    assert "assigned after ilp" == after.method


def test_least_human_cost_for_a_reliability():
    cx = ctx()
    gid = cx.foon.object_id[g]
    human = HumanCosts({"*": 2.0, "risky": 5.0})
    r = assign(cx, gid, human, min_reliability=0.7)           # the robot alone: 0.729
    assert r.status is Status.OPTIMAL and r.human_cost == 0 and r.n_units == 3
    r = assign(cx, gid, human, min_reliability=0.85)          # one human step on the long tree: 0.81 < 0.85
    assert r.human_cost == 4.0 and r.reliability == pytest.approx(0.9)
    r = assign(cx, gid, human, min_reliability=0.95)          # the risky step by the human (5) or all three (6)
    assert r.human_cost == 5.0 and r.unit_ids == [0]
    r = assign(cx, gid, human, min_reliability=1.0, max_human=0)
    assert r.status is Status.UNREACHABLE and "proved: no tree" in r.message


def test_the_pareto_front():
    cx = ctx()
    pts = human_pareto(cx, cx.foon.object_id[g], HumanCosts({"*": 2.0, "risky": 5.0}))
    assert [(p.human_cost, round(p.reliability, 3)) for p in pts] == [(0, 0.729), (2, 0.81), (4, 0.9), (5, 1.0)]
    assert all(p.status is Status.OPTIMAL and p.valid for p in pts)


def test_reports_recipes_and_exports_say_who_does_each_step(tmp_path):
    from foon_opt.export import export_texts
    from foon_opt.io.foonfile import read_parsed
    from foon_opt.present.steps import result_recipe

    cx = ctx()
    gid = cx.foon.object_id[g]
    r = assign(cx, gid, HumanCosts({"*": 1.0}), max_human=1, min_reliability=0.8)
    text = assignment_text(r)
    assert "[human 1.00]" in text and "1 by the human" in text
    rec = result_recipe(r, cx)
    assert rec.who == ["human"] and "[human]" in rec.text() and rec.to_dict()["steps"][0]["who"] == "human"
    who = [r.who(u) for u in r.unit_ids]
    off = export_texts("official", cx.foon, r.unit_ids, cx, gid, who=who)[""]
    assert off.startswith("# who does each step") and "step 1 risky: human" in off
    (tmp_path / "t.txt").write_text(off)
    assert read_parsed(tmp_path / "t.txt").units == r.units              # the header is a comment
    graphml = export_texts("graphml", cx.foon, r.unit_ids, cx, gid, who=who)[""]
    assert 'attr.name="who"' in graphml and ">human<" in graphml
    assert "risky (human)" in export_texts("dot", cx.foon, r.unit_ids, cx, gid, who=who)[""]
    assert r.to_dict()["units"][0]["who"] == "human"


def test_the_human_cost_file(tmp_path):
    f = tmp_path / "h.txt"
    f.write_text("# comment\n*\t2\nslice*\t1\t0.95\n")
    assert read_human_costs(f) == ({"*": 2.0, "slice": 1.0}, {"slice": 0.95})
    for bad in ("slice\t-1\n", "slice\t1\t0\n", "slice\n", "slice\tx\n", "a\t1\na\t2\n", "# nothing\n"):
        f.write_text(bad)
        with pytest.raises(ParseError):
            read_human_costs(f)
    with pytest.raises(InputError):
        HumanCosts({"cut": 1.0}).cost(UNITS[0])
    with pytest.raises(InputError):
        assign(ctx(), 0, HumanCosts({"*": 1.0}), min_reliability=0)


def _brute(units, kitchen, goal, rates, human_cost, human_rate, max_human=None, min_rel=None):
    """Every unit subset that makes the goal, every assignment: the best by the question."""
    best = None
    for s in subsets(len(units)):
        if goal not in reached(units, kitchen, s):
            continue
        for mask in range(1 << len(s)):
            hum = [u for i, u in enumerate(s) if mask >> i & 1]
            rel = math.prod(human_rate[units[u].motion] if u in hum else rates[units[u].motion] for u in s)
            cost = sum(human_cost[units[u].motion] for u in hum)
            if max_human is not None and len(hum) > max_human:
                continue
            if min_rel is not None and rel < min_rel * (1 - 1e-9):
                continue
            key = (-rel, cost) if min_rel is None else (cost, -rel)
            best = key if best is None or key < best else best
    return best


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons(n_max=5), st.integers(0, 2), st.sampled_from([None, 0.1, 0.5, 0.9]),
       st.dictionaries(st.sampled_from(["m0", "m1", "m2"]), st.sampled_from([1.0, 2.0, 3.0])),
       st.sampled_from([{}, {"m0": 0.8}, {"*": 0.95}]))
def test_tree_and_assignment_together_equal_brute_force(data, max_human, min_rel, costs, hrates):
    units, kitchen, rates = data
    foon = Foon.from_units(units)
    cx = Context(foon, kitchen, Profile(rates, {}, 1.0), "strict")
    goal = next((d for d in DISHES if d in foon.object_id), foon.objects[-1])
    human = HumanCosts({"*": 1.5, **costs}, hrates)
    h_cost = {m: human.costs.get(m, 1.5) for m in ("m0", "m1", "m2")}
    h_rate = {m: hrates.get(m, hrates.get("*", 1.0)) for m in ("m0", "m1", "m2")}
    if min_rel is None:
        want = _brute(foon.units, kitchen, goal, rates, h_cost, h_rate, max_human=max_human)
        r = assign(cx, foon.object_id[goal], human, max_human=max_human)
    else:
        want = _brute(foon.units, kitchen, goal, rates, h_cost, h_rate, max_human=max_human, min_rel=min_rel)
        r = assign(cx, foon.object_id[goal], human, max_human=max_human, min_reliability=min_rel)
    if want is None:
        assert r.status is Status.UNREACHABLE and not r.units
        return
    assert r.status is Status.OPTIMAL and r.valid
    assert (max_human is None or r.human_steps <= max_human) and goal in reached(foon.units, kitchen, r.unit_ids)
    if min_rel is None:
        assert r.reliability == pytest.approx(-want[0]) and r.human_cost == pytest.approx(want[1])
    else:
        assert r.human_cost == pytest.approx(want[0]) and r.reliability == pytest.approx(-want[1])
        assert r.reliability >= min_rel * (1 - 1e-9)


def test_course_macaroni_joint_beats_fewest_units_first():
    import foon_opt

    ws = foon_opt.load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    human = ws.human_costs(foon_opt.defaults.models_dir() / "human-costs-course.txt")
    gid = ws.goal_id("macaroni")
    fewest = ws.retrieve(gid, method="ilp")
    joint = ws.assign(gid, human, max_human=1)
    after = assign_after(ws.context(), gid, fewest, human, max_human=1)
    assert fewest.n_units == 5 and after.n_units == 5 and joint.n_units == 6
    assert after.reliability == pytest.approx(0.027) and joint.reliability == pytest.approx(0.10935)
    # HiGHS 1.16 through cvxpy once called this model infeasible; the answer must stay proved
    r = ws.assign(gid, human, min_reliability=0.5)
    assert r.status is Status.OPTIMAL and r.human_cost == 3 and r.reliability == pytest.approx(0.729)


def test_cli_human(capsys, tmp_path):
    h = tmp_path / "h.txt"
    h.write_text("*\t1\n")
    rc, out, _ = run_cli(capsys, "retrieve", "--goal", "whipped cream", "--method", "ilp", "--human-costs", h,
                         "--max-human", "1", "--steps", "-o", tmp_path / "t.txt")
    assert rc == 0 and "Shared work: 1 step by the human" in out and "[human]" in out
    assert (tmp_path / "t.txt").read_text().startswith("# who does each step")
    rc, out, _ = run_cli(capsys, "pareto", "--goal", "whipped cream", "--human", h)
    assert rc == 0 and "human cost against reliability" in out
    rc, _, err = run_cli(capsys, "retrieve", "--goal", "whipped cream", "--method", "ilp", "--max-human", "1")
    assert rc == 2 and "--human-costs" in err
    rc, _, err = run_cli(capsys, "retrieve", "--goal", "whipped cream", "--human-costs", h)
    assert rc == 2 and "--method ilp" in err


def test_cli_render_and_export_say_who_does_each_step(capsys, tmp_path):
    h = tmp_path / "h.txt"
    h.write_text("*\t1\n")
    rc, out, _ = run_cli(capsys, "render", "--goal", "whipped cream", "--method", "ilp", "--human-costs", h,
                         "--max-human", "1")
    assert rc == 0 and "(human)" in out and "; 1 step by the human" in out    # one human step: not "1 steps"
    rc, out, _ = run_cli(capsys, "export", "--format", "official", "--goal", "whipped cream", "--method", "ilp",
                         "--human-costs", h, "--max-human", "1")
    assert rc == 0 and out.startswith("# who does each step (foon_opt): 1 by the human")


def test_limits_that_no_tree_meets_are_not_called_unreachable_by_reachability(capsys):
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run_cli(capsys, "retrieve", "--data", d, "--goal", "macaroni", "--method", "ilp",
                           "--human-costs", "human-costs-course.txt", "--max-human", "1", "--min-reliability", "0.2")
    assert rc == 1 and "the solver proved these limits infeasible; the goal itself is reachable" in out
    assert "forward reachability" not in out
    rc, out, err = run_cli(capsys, "retrieve", "--data", d, "--goal", "macaroni", "--method", "ilp",
                           "--human-costs", "human-costs-course.txt", "--avoid-motion", "cook")
    assert rc == 2 and "--human-costs does not combine with a pattern (--with, --without, --avoid-motion" in err


def test_a_human_cost_for_a_motion_the_foon_lacks_is_a_warning(capsys, tmp_path):
    costs = tmp_path / "hc.txt"
    costs.write_text("*\t2\nstirr\t1\n")
    rc, out, err = run_cli(capsys, "retrieve", "--goal", "tea cup", "--method", "ilp", "--human-costs", costs,
                           "--max-human", "1")
    assert rc == 0 and f"warning: {costs}: motion 'stirr' is not a motion of this FOON (closest: 'stir')" in err
