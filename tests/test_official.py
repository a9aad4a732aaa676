"""The official FOON as its own code reads it: identity, default kitchen, goal marks, both
readings' counts (FORMATS.md, section 5), and a batch over foon-111 re-validated file by file."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from conftest import need_shared, run_cli
from foon_opt import Context, read_foon, retrieve, validate
from foon_opt.io.foonfile import read_parsed
from foon_opt.retrieval.unreachable import is_reachable

QUIET = {"warn": lambda m: None}


@pytest.fixture(scope="module")
def foon111():
    return read_foon(need_shared("foon", "foon-111"), **QUIET)


def _reachable_goals(foon) -> int:
    ctx = Context(foon, foon.official_kitchen(), semantics="strict")
    return sum(is_reachable(ctx, foon.object_id[g]) for g in foon.goals)


def test_faithful_reading_counts(foon111):
    foon = foon111
    assert foon.identity == "official" and foon.dialects == ("official",)
    assert (foon.n_units, len(foon.official_kitchen()), len(foon.goals)) == (2212, 815, 111)
    assert _reachable_goals(foon) == 67


def test_official_loader_reading_counts():
    warnings: list[str] = []
    foon = read_foon(need_shared("foon", "foon-111"), quirks=True, warn=warnings.append)
    # 0018's unit without outputs is not closed at its // and takes in the next unit
    assert (foon.n_units, len(foon.official_kitchen())) == (2211, 813)
    assert _reachable_goals(foon) == 65
    assert any("0018-" in w and "official loader quirk" in w for w in warnings)


def _independent_object_count(folder: Path) -> int:
    """Objects told apart as the official code does, counted from the raw lines alone: the
    label, the set of (state word, related object) pairs, the sorted ingredient items."""
    objects = set()
    for f in sorted(folder.glob("*.txt")):
        label, states, items = None, set(), ()
        for line in f.read_text(encoding="utf-8").replace("\r", "").split("\n") + ["//"]:
            fields = [x for x in line.split("\t") if x]
            if line.startswith(("O", "M", "//")) and label is not None:
                objects.add((label, frozenset(states), items))
                label = None
            if line.startswith("O"):
                label, states, items = fields[1], set(), ()
            elif line.startswith("S"):
                rel = fields[2] if len(fields) > 2 else ""
                states.add((fields[1], rel if rel.startswith("[") else ""))
                if rel.startswith("{"):
                    items = tuple(sorted(s.strip() for s in rel[1:-1].split(",")))
    return len(objects)


def test_every_relation_kept_no_objects_merged(foon111):
    folder = need_shared("foon", "foon-111")
    # the M-less block of 0083 holds no object that is not also in a unit
    assert foon111.n_objects == _independent_object_count(folder) == 3879
    # the course rule (one container, the relation word dropped) merges some of them
    course = read_foon(folder, identity="course", **QUIET)
    assert course.n_objects < foon111.n_objects
    water = [o for o in foon111.objects if o.label == "water" and ("from", "faucet") in o.relations]
    assert len({o.relations for o in water}) > 1           # from [faucet] alone, and with in [x] too


def test_subgraph_goal_marker_picks_the_goal(capsys):
    f = need_shared("foon", "foon-111", "0001-whipped_cream.txt")
    rc, out, err = run_cli(capsys, "retrieve", "--foon", f, "--goal", "whipped cream", "--method", "ilp",
                           "--semantics", "strict")
    assert rc == 0 and "status    optimal" in out, err
    assert "note: no kitchen given: the official default rule" in err


def test_beef_stroganoff_tree_file_keeps_both_thymes(capsys, tmp_path):
    d = need_shared("foon", "course-2021-10")
    tree = tmp_path / "stroganoff.txt"
    rc, out, err = run_cli(capsys, "retrieve", "--data", d, "--goal", "beef stroganoff", "--method", "ilp",
                           "-o", tree)
    assert rc == 0, err
    goal_lines = [l for l in tree.read_text().split("\n") if "pasta" in l and "mustard" in l and "thyme" in l]
    assert goal_lines and all(len(re.findall(r"(?:^|[{,])thyme(?=[,}])", l)) == 2 for l in goal_lines)
    # read back by the course rule, the file's last object is the FOON's goal object
    units = read_parsed(tree).units
    foon = read_foon(d / "FOON.txt", **QUIET)
    goal = [g for g in json.loads((d / "goal_nodes.json").read_text()) if g["label"] == "beef stroganoff"][0]
    assert sorted(goal["ingredients"]).count("thyme") == 2
    assert units[-1].outputs[0] in foon.object_id


def test_batch_over_foon_111_every_tree_runs_from_the_official_kitchen(capsys, tmp_path, foon111):
    out = tmp_path / "out"
    rc, table, err = run_cli(capsys, "retrieve", "--foon", need_shared("foon", "foon-111"), "--kitchen", "official",
                             "--all-goals", "--method", "ilp", "--semantics", "strict", "--out-dir", out,
                             "--tree-format", "official", "--quiet")
    assert rc == 1 and err == ""                       # 44 goals have no tree: exit 1, the summary says which
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary) == 111 and {r["status"] for r in summary} == {"optimal", "unreachable"}
    assert sum(r["tree"] is not None for r in summary) == 67
    assert (out / "summary.csv").read_text().splitlines()[0] == "goal,source,status,valid,n_units,reliability,tree"
    kitchen = foon111.official_kitchen()
    for row in summary:
        assert row["source"] and (row["tree"] is None or row["tree"] == row["source"])
        if row["tree"] is None:
            continue
        parsed = read_parsed(out / row["tree"])
        assert parsed.dialect == "official" and parsed.identity == "official"
        goal = next(g for g in foon111.goals if foon111.goal_files[g] == row["source"])
        rep = validate(parsed.units, kitchen, goal, "strict")
        assert rep.valid and len(parsed.units) == row["n_units"], row
        # the ILP's optimum is also what a fresh retrieval proves
    ctx = Context(foon111, kitchen, semantics="strict")
    first = next(r for r in summary if r["tree"])
    g = next(g for g in foon111.goals if foon111.goal_files[g] == first["source"])
    assert retrieve(ctx, foon111.object_id[g], "ilp").n_units == first["n_units"]
