"""The Python API for notebooks: load a data folder once, query by goal label, short reprs,
and the README's API example runs as it is written."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

import foon_opt
from conftest import need_shared
from foon_opt import Status, load
from foon_opt.errors import FoonError

README = Path(__file__).resolve().parents[1] / "README.md"


def _api_blocks() -> list[str]:
    """The ```python blocks of the README's API section."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## Python API", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_readme_api_example_runs(monkeypatch, capsys):
    need_shared("foon", "course-2021-10")
    blocks = _api_blocks()
    assert blocks, "the README has a Python API section with a python block"
    monkeypatch.chdir(README.parent)            # the README's paths are relative to the checkout
    scope: dict = {}
    capsys.readouterr()
    for block in blocks:
        exec(compile(block, str(README), "exec"), scope)   # noqa: S102 - the README's own example
    assert scope["r"].n_units == 25 and scope["r"].status is Status.OPTIMAL
    # what each print() line's comment says it prints is what it prints
    said = [line.split("#", 1)[1].strip() for b in blocks for line in b.splitlines()
            if line.startswith("print(") and "#" in line]
    assert said and capsys.readouterr().out.splitlines() == said


def test_help_lists_the_entry_points():
    doc = foon_opt.__doc__
    for name in ("load", "Workspace.retrieve", "Workspace.validate", "Workspace.compare", "RETRIEVERS",
                 "read_foon", "validate", "foon_graph"):
        assert name in doc


def test_reprs_are_short(course10_ctx):
    ws = load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    res = ws.retrieve("greek salad", method="ilp")
    rep = ws.validate(res)
    objects = [ws, ws.foon, ws.context(), res, rep, res.validity, ws.foon.objects[0], ws.foon.units[0],
               ws.profile, ws.context().rules, ws.context().problem(0), res.goal]
    for obj in objects:
        assert len(repr(obj)) < 200, type(obj)
    assert repr(res).startswith("<Result ilp 'greek salad': optimal, 25 units")


def test_workspace_by_label_object_or_id():
    ws = load("models")
    a = ws.retrieve("tea cup", method="h2")
    b = ws.retrieve(a.goal, method="h2")
    c = ws.retrieve(ws.foon.object_id[a.goal], method="h2")
    assert a.unit_ids == b.unit_ids == c.unit_ids and a.valid
    assert str(a) == foon_opt.retrieval.result.result_text(a)          # print(r) as the CLI prints it
    assert a.to_dict()["status"] == "feasible"
    g = ws.graph(a)
    assert g.number_of_nodes() > a.n_units


_WS = {}


def _models():
    if "ws" not in _WS:
        _WS["ws"] = load("models")
    return _WS["ws"]


@pytest.mark.parametrize("call, phrase", [
    (lambda ws: ws.retrieve("tea cup", method="ilp", time_limit=-1), "positive number of seconds, got -1"),
    (lambda ws: ws.retrieve("tea cup", method="ilp", time_limit="5"), "got '5'"),
    (lambda ws: ws.retrieve("tea cup", method="ilp", mip_gap=-1), "MIP gap"),
    (lambda ws: ws.retrieve("tea cup", method="h1", objective="reliability"),
     "method 'h1' takes no option 'objective'"),
    (lambda ws: ws.retrieve("tea cup", method="ilp", k=2), "method 'ilp' takes no option 'k'"),
    (lambda ws: ws.retrieve("tea cup", method="ilp", backend="gurobi"), "unknown MIP engine 'gurobi'"),
    (lambda ws: ws.retrieve(None), "a goal is a label"),
    (lambda ws: ws.retrieve(["tea cup"]), "got list"),
    (lambda ws: ws.validate(None, "tea cup"), "tree: expected"),
    (lambda ws: ws.graph("tea cup"), "what: expected a Result or unit ids"),
    (lambda ws: ws.picture(None), "what: expected a Result or functional units"),
    (lambda ws: load(5), "load(data=...): expected a path"),
], ids=["negative-limit", "text-limit", "gap", "h1-objective", "k", "engine", "none-goal", "list-goal",
        "validate-none", "graph-label", "picture-none", "load-int"])
def test_api_mistakes_are_foon_errors_that_say_what_to_give(call, phrase):
    with pytest.raises(FoonError) as ei:
        call(_models())
    assert phrase in str(ei.value)


def test_compare_takes_one_goal_as_a_string():
    ws = _models()
    assert [r.goal for r in ws.compare("tea cup", methods=["h2"])] == [r.goal for r in ws.compare(["tea cup"],
                                                                                                  methods=["h2"])]


def test_a_meal_and_a_menu_take_one_goal_as_a_string():
    """One label is one goal, not its letters (ws.meal("tea cup") failed on the goal 't')."""
    ws = _models()
    one, listed = ws.meal("tea cup"), ws.meal(["tea cup"])
    assert one.status is listed.status is Status.OPTIMAL and one.unit_ids == listed.unit_ids
    assert [d.goal for d in ws.menu(dishes=1, goals="tea cup").chosen] == [ws.goal("tea cup")]
