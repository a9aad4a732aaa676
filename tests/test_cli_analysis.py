"""The research subcommands: explain (shopping list), pareto, retrieve --k."""
from __future__ import annotations

import json

from conftest import run_cli as run

from foon_opt.defaults import models_dir

BARE = str(models_dir() / "kitchen-bare.json")




def test_explain_buys_the_missing_macaroni(capsys):
    rc, out, err = run(capsys, "explain", "--data", "models", "--goal", "macaroni", "--kitchen", BARE)
    assert rc == 0, err
    assert "buy: macaroni (uncooked; in [box])" in out and "the tree that then works" in out
    rc, out, _ = run(capsys, "explain", "--data", "models", "--goal", "macaroni", "--kitchen", BARE, "--json")
    d = json.loads(out)
    assert d["status"] == "optimal" and [p["label"] for p in d["purchases"]] == ["macaroni"]


def test_explain_on_a_reachable_goal_buys_nothing(capsys):
    rc, out, _ = run(capsys, "explain", "--goal", "tea cup")
    assert rc == 0 and "nothing to buy" in out


def test_retrieve_names_the_shopping_list_when_unreachable(capsys):
    rc, out, _ = run(capsys, "retrieve", "--data", "models", "--goal", "macaroni", "--kitchen", BARE, "--method", "ilp")
    assert rc == 1 and "proved: no task tree exists" in out
    assert "to make it reachable, buy: macaroni (uncooked; in [box])" in out


def test_pareto_whipped_cream_front(capsys):
    rc, out, _ = run(capsys, "pareto", "--goal", "whipped cream", "--json")
    assert rc == 0
    pts = [(r["n_units"], round(r["reliability"], 4)) for r in json.loads(out)["results"]]
    assert pts == [(3, 0.1688), (5, 0.4906)]
    assert all(r["status"] == "optimal" for r in json.loads(out)["results"])


def test_k_best_lists_distinct_trees(capsys):
    rc, out, _ = run(capsys, "retrieve", "--goal", "whipped cream", "--method", "ilp", "--k", "3", "--json")
    assert rc == 0
    results = json.loads(out)["results"]
    sets = [frozenset(r["unit_ids"]) for r in results if r["n_units"]]
    assert len(sets) == len(set(sets)) >= 2
    assert [r["n_units"] for r in results][:2] == [3, 5]
    rc, _, err = run(capsys, "retrieve", "--goal", "whipped cream", "--method", "h1", "--k", "3")
    assert rc == 2 and "--k needs --method ilp" in err
