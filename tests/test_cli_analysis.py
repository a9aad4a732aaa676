"""The research subcommands: explain (shopping list), pareto, retrieve --k."""
from __future__ import annotations

import json

from conftest import need_shared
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


def test_explain_prices_file_speaks_of_prices_and_warns_of_unknown_objects(capsys, tmp_path):
    bad = tmp_path / "nope.txt"
    bad.write_text("caviar 1\n")                       # a space, not a TAB
    rc, out, err = run(capsys, "explain", "--data", "models", "--goal", "macaroni", "--kitchen", BARE, "--prices", bad)
    assert rc == 2 and out == "" and err == f"error: {bad}:1: expected 'object<TAB>price', got 'caviar 1'\n"
    prices = tmp_path / "prices.txt"
    prices.write_text("caviar\t1\nmacaron\t5\nmacaroni\t3\n")
    rc, out, err = run(capsys, "explain", "--data", "models", "--goal", "macaroni", "--kitchen", BARE, "--prices",
                       prices, "--json")
    assert rc == 0 and json.loads(out)["total_cost"] == 3    # macaroni's own line is read
    assert f"warning: {prices}: object 'caviar' is not an object of this FOON; its line applies to nothing" in err
    assert f"warning: {prices}: object 'macaron' is not an object of this FOON (closest: 'macaroni')" in err
    assert "macaroni'" not in err.replace("(closest: 'macaroni')", "")
    rc, out, err = run(capsys, "explain", "--data", "models", "--goal", "macaroni", "--kitchen", BARE, "--prices",
                       prices, "-q")
    assert rc == 0 and err == ""                             # a warning, which -q silences


def test_explain_and_retrieve_name_the_buyable_option_in_cli_words(capsys):
    """The library says buyable='unproduced'; the command line says the option that does it."""
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run(capsys, "explain", "--data", d, "--goal", "whipped cream", "-q")
    assert rc == 1 and "; --buyable unproduced also allows buying objects only self-loop units make." in out
    assert "buyable='" not in out
    rc, out, err = run(capsys, "explain", "--data", d, "--goal", "whipped cream", "-q", "--json")
    assert "--buyable unproduced also allows" in json.loads(out)["message"]
    rc, out, err = run(capsys, "retrieve", "--data", d, "--goal", "whipped cream", "--kitchen", BARE, "-q")
    assert rc == 1 and "; foon-opt explain --buyable unproduced also allows" in out and "buyable='" not in out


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


def test_plain_pareto_prints_the_front_as_a_table_first_and_says_how_each_point_was_proved(capsys):
    """As pareto --human does: a table of the points, then each tree; a point the MIP solver closed
    says so in the words the bounds use (a bare 'proof solver' read as no proof)."""
    d = need_shared("foon", "course-2021-10")
    rc, out, _ = run(capsys, "pareto", "--data", d, "--goal", "macaroni", "-q")
    head = out.split("\n\n#1 ")[0].splitlines()
    assert rc == 0 and head[:2] == ["Pareto front: fewest units against highest reliability",
                                    "  # units  reliability  status"]
    points = out.count("\n#")
    assert len(head) == 2 + points and all(line.endswith("  optimal") for line in head[2:])
    proofs = [line.split("proof ", 1)[1].split(",")[0] for line in out.splitlines() if line.startswith("search ")]
    assert len(proofs) == points and all(p.startswith("proved by ") for p in proofs), proofs
    assert "proved by the MIP solver" in proofs
