"""The Python API refuses a bad argument at the call, with the InputError the command line gives for
the same input (a typo is never silently ignored, nor a raw TypeError/AttributeError deep inside)."""
from __future__ import annotations

import math
import shutil

import pytest

from conftest import need_shared, run_cli
from foon_opt import load
from foon_opt.errors import InputError, ParseError

_WS = {}


def _course():
    if "ws" not in _WS:
        _WS["ws"] = load(need_shared("foon", "course-2021-10"))
    return _WS["ws"]


def test_an_unknown_motion_to_avoid_is_refused_as_the_cli_refuses_it(capsys):
    data = need_shared("foon", "course-2021-10")
    with pytest.raises(InputError) as ei:
        _course().retrieve("ice", avoid_motions="pourr")
    rc, _, err = run_cli(capsys, "retrieve", "--data", data, "--goal", "ice", "--avoid-motion", "pourr")
    assert rc == 2 and str(ei.value) in err
    assert "motion 'pourr' to avoid: no unit of this FOON has it; closest: 'pour'" in str(ei.value)
    with pytest.raises(InputError, match="motion 'pourr' to avoid"):
        _course().compare_variants("ice", with_=["water"], avoid_motions=["pourr"])



def test_an_unknown_motion_in_a_pattern_is_refused_as_avoid_motion_refuses_it(capsys, tmp_path):
    from foon_opt.goal_patterns import GoalPattern

    data = need_shared("foon", "course-2021-10")
    pattern = GoalPattern("salad bowl", with_=["avocado"], avoid_motions=["slicee"])
    want = "pattern 'salad bowl': motion 'slicee' to avoid: no unit of this FOON has it; closest: 'slice', 'dice'"
    with pytest.raises(InputError) as ei:
        _course().retrieve(pattern, method="h2")
    assert str(ei.value) == want
    with pytest.raises(InputError, match="motion 'slicee' to avoid"):
        _course().compare_variants(pattern)
    f = tmp_path / "p.json"
    f.write_text('[{"label": "salad bowl", "with": ["avocado"], "avoid_motions": ["slicee"]}]')
    for command in ("retrieve", "compare"):
        rc, out, err = run_cli(capsys, command, "--data", data, "--patterns", f, "--method", "h2")
        assert rc == 2 and f"error: {f}: {want}" in err and "Traceback" not in err and not out



def test_a_goal_pattern_checks_its_lists_as_the_workspace_does():
    """One rule reads a list of names (goal_patterns.words): GoalPattern gave a TypeError for with_=5."""
    from foon_opt.goal_patterns import GoalPattern

    for bad, want in ((5, "with_: expected a string or a list of strings, got int"),
                      (["salt", 1], "with_: expected strings, got an item of type int")):
        with pytest.raises(InputError) as direct:
            GoalPattern("salad bowl", with_=bad)
        with pytest.raises(InputError) as via:
            _course().retrieve("salad bowl", with_=bad, method="h2")
        assert str(direct.value) == str(via.value) == want
    assert GoalPattern("salad bowl", with_=" Black Pepper", avoid_motions="Slice").with_ == ("black pepper",)


_HUMAN = {"*": 1.0}
_WITH_LIMIT = {
    "meal": lambda ws, **o: ws.meal(["tea cup"], **o),
    "menu": lambda ws, **o: ws.menu(dishes=1, goals=["tea cup"], **o),
    "assign": lambda ws, **o: ws.assign("tea cup", _HUMAN, **o),
    "human_pareto": lambda ws, **o: ws.human_pareto("tea cup", _HUMAN, **o),
    "with_substitutes": lambda ws, **o: ws.with_substitutes("tea cup", [], **o),
    "compare_variants": lambda ws, **o: ws.compare_variants("tea cup", with_=["tea"], **o),
}


@pytest.mark.parametrize("limit", [-3, 0, math.nan])
@pytest.mark.parametrize("name", sorted(_WITH_LIMIT))
def test_a_bad_time_limit_is_the_input_error_retrieve_gives(name, limit):
    ws = load("models")
    with pytest.raises(InputError) as ei:
        _WITH_LIMIT[name](ws, time_limit=limit)
    with pytest.raises(InputError) as same:
        ws.retrieve("tea cup", time_limit=limit)
    assert str(ei.value) == str(same.value)
    assert f"the time limit must be a positive number of seconds, got {limit!r}" in str(ei.value)


@pytest.mark.parametrize("name, call, phrase", [
    ("meal", lambda ws: ws.meal(["tea cup"], k=3), "meal() takes no option 'k' (its options: objective, costs"),
    ("meal-h2", lambda ws: ws.meal(["tea cup"], "h2", k=3), "meal() takes no option 'k'"),
    ("menu", lambda ws: ws.menu(dishes=2, foo=3), "menu() takes no option 'foo' (its options: objective"),
    ("assign", lambda ws: ws.assign("tea cup", _HUMAN, foo=1), "assign() takes no option 'foo' (its options:"),
    ("pareto", lambda ws: ws.human_pareto("tea cup", _HUMAN, foo=1), "human_pareto() takes no option 'foo'"),
    ("substitutes", lambda ws: ws.with_substitutes("tea cup", [], foo=1), "with_substitutes() takes no option"),
])
def test_an_unknown_option_names_the_accepted_ones(name, call, phrase):
    with pytest.raises(InputError) as ei:
        call(load("models"))
    assert phrase in str(ei.value)


def test_a_meal_still_takes_its_options():
    """The check names what each method takes: the ILP's backend, h2's count."""
    ws = load("models")
    assert ws.meal(["tea cup"], ilp_backend="milp").status.value == "optimal"
    assert ws.meal(["tea cup"], "h2", count="inputs").status.has_tree


@pytest.mark.parametrize("ids, phrase", [
    ([-1], "unit id -1 is not in [0, "), ([10**9], "unit id 1000000000 is not in [0, "),
    ([True], "got an item of type bool"),
])
def test_graph_refuses_unit_ids_out_of_range(ids, phrase):
    ws = load("models")
    with pytest.raises(InputError) as ei:
        ws.graph(ids)
    assert phrase in str(ei.value) and (phrase[-4:] != "[0, " or f"{ws.foon.n_units})" in str(ei.value))


def test_a_bool_is_not_an_object_id():
    ws = load("models")
    with pytest.raises(InputError, match="a goal is a label .* got bool True"):
        ws.retrieve(True)
    with pytest.raises(InputError, match="got bool False"):
        ws.goal_id(False)
    with pytest.raises(InputError, match=r"object id -1 is not in \[0, "):
        ws.retrieve(-1)


@pytest.mark.parametrize("call", [lambda ws: ws.retrieve("macaroni", container=5),
                                  lambda ws: ws.goal_id("macaroni", container=3),
                                  lambda ws: ws.retrieve("macaroni", with_=["cheese"], container=3)],
                         ids=["retrieve", "goal_id", "pattern"])
def test_a_container_is_a_string(call):
    with pytest.raises(InputError, match="container: expected a string, got int"):
        call(_course())


def test_a_costs_path_is_read_as_the_cli_reads_it(tmp_path, capsys):
    data = need_shared("foon", "course-2021-10")
    table = tmp_path / "costs.txt"
    table.write_text("pour\t5\n*\t1\n")
    ws = _course()
    by_path = ws.retrieve("ice", objective="cost", costs=str(table))
    by_dict = ws.retrieve("ice", objective="cost", costs={"pour": 5.0, "*": 1.0})
    assert by_path.status.value == "optimal" and by_path.unit_ids == by_dict.unit_ids
    with pytest.raises(ParseError) as ei:     # the file reader's own error, as --costs gives it
        ws.retrieve("ice", objective="cost", costs="/nope")
    rc, _, err = run_cli(capsys, "retrieve", "--data", data, "--goal", "ice", "--method", "ilp",
                         "--objective", "cost", "--costs", "/nope")
    assert rc == 2 and str(ei.value) in err and "/nope: no such file" in str(ei.value)
    with pytest.raises(InputError, match=r"costs: expected a dict \{motion: cost\}"):
        ws.retrieve("ice", objective="cost", costs=5)
    with pytest.raises(InputError, match="limits: expected a foon_opt.planning.limits.Limits, got int 5"):
        ws.retrieve("ice", limits=5)


@pytest.mark.parametrize("option, phrase", [({"layout": "weird"}, "unknown layout 'weird'; choose from auto"),
                                            ({"rankdir": "XX"}, "unknown rankdir 'XX'; choose from TB, LR")])
def test_picture_checks_layout_and_rankdir_at_the_call(option, phrase):
    ws = load("models")
    r = ws.retrieve("tea cup")
    with pytest.raises(InputError, match=phrase):
        ws.picture(r, **option)
    with pytest.raises(InputError, match=phrase):
        ws.picture(r.units, "tea cup", **option)


def test_validate_uses_the_goal_a_tree_file_marks(tmp_path, capsys):
    data = need_shared("foon", "course-2021-10")
    tree = tmp_path / "ice.txt"
    rc, _, err = run_cli(capsys, "export", "--data", data, "--goal", "ice", "--method", "ilp",
                         "--format", "official", "-o", tree)
    assert rc == 0, err
    rc, out, _ = run_cli(capsys, "validate", tree, "--data", data)
    report = _course().validate(tree)
    assert rc == 0 and report.valid
    assert report.to_dict() == _course().validate(tree, "ice").to_dict()
    plain = tmp_path / "ice-plain.txt"
    assert run_cli(capsys, "retrieve", "--data", data, "--goal", "ice", "--method", "ilp", "-o", plain)[0] == 0
    with pytest.raises(InputError, match=r"give the goal the tree should make \(goal=LABEL\): the tree file "
                                         "marks no goal object"):
        _course().validate(plain)


def test_compare_without_goals_is_refused(tmp_path, capsys):
    src = need_shared("foon", "course-2021-10")
    for name in ("FOON.txt", "kitchen.json"):
        shutil.copy(src / name, tmp_path / name)
    ws = load(tmp_path)
    assert not ws.all_goals()
    with pytest.raises(InputError, match="compare needs goals: give goals=LABEL"):
        ws.compare()
    rc, _, err = run_cli(capsys, "compare", "--data", tmp_path)
    assert rc == 2 and "compare needs --goal LABEL" in err


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_quirks_is_a_bool(value):
    with pytest.raises(InputError, match="load\\(quirks=...\\): expected True or False"):
        load("models", quirks=value)


def test_a_pattern_ranks_a_heuristic_by_objective_and_a_later_retriever_joins_a_meal():
    # the command line takes --objective with a pattern for every method; so does the API
    from foon_opt.retrieval import RETRIEVERS
    ws = load("models")
    r = ws.retrieve("tea cup", method="iddfs", avoid_motions=["stir"], objective="reliability")
    assert r.status.value == "unreachable"
    RETRIEVERS["h1-again"] = RETRIEVERS["h1"]
    try:
        assert ws.meal(["tea cup", "whipped cream"], method="h1-again").status.has_tree
    finally:
        del RETRIEVERS["h1-again"]
