"""``foon-opt demo``: the guided run on the embedded models/, in-process and as a real process
(whose stdout must stay one clean JSON document with --json: no HiGHS banner), and --help of
every subcommand this module's issue added."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import run_cli as run

from foon_opt import RETRIEVERS
from foon_opt.present.demo import DISHES, run_demo

ROOT = Path(__file__).resolve().parents[1]




def graphviz_ready() -> bool:
    import shutil
    try:
        import graphviz  # noqa: F401
    except ImportError:
        return False
    return shutil.which("dot") is not None


def test_run_demo_compares_every_method(tmp_path):
    report = run_demo(tmp_path, "dot")
    assert [d.name for d in report.dishes] == [name for name, _ in DISHES]
    assert report.foon_units == 39 and report.semantics == "course"
    for dish in report.dishes:
        assert [r.method for r in dish.runs] == list(RETRIEVERS) + ["ilp reliability"]
        for run_ in dish.runs:
            row = run_.row
            assert row["status"] in ("optimal", "feasible") and row["valid_strict"] and row["valid_course"]
        ilp = next(r for r in dish.runs if r.method == "ilp")
        assert ilp.row["status"] == "optimal"
        assert all(r.row["units"] >= ilp.row["units"] for r in dish.runs)   # nothing beats the proven optimum
    tea, cream = report.dishes
    assert tea.best.row["units"] == 9 and abs(tea.best.row["reliability"] - 0.2125) < 1e-3
    assert tea.best.row["status"] == "optimal"               # ties go to a proved tree
    # whipped cream: route B (electric mixer) is the most reliable, route A (by hand) the shortest
    assert cream.best.row["units"] == 5 and abs(cream.best.row["reliability"] - 0.4906) < 1e-3
    assert min(r.row["units"] for r in cream.runs) == 3
    for dish in report.dishes:
        assert dish.picture.complete and dish.picture.path.parent == tmp_path
        dot = dish.picture.path.read_text()
        assert dot.startswith("digraph foon {") and dot.count('fillcolor="#ef9a9a"') == dish.best.row["units"]
        assert len(dish.recipe.steps) == dish.best.row["units"]
    d = report.to_dict()
    assert json.loads(json.dumps(d))["dishes"][1]["best"] == cream.best.method


def test_cli_demo_prints_the_table_and_draws(capsys, tmp_path):
    rc, out, err = run(capsys, "demo", "--out", tmp_path)
    assert rc == (0 if graphviz_ready() else 4)
    assert out.count("method           units reliability  strict course status") == 2
    for method in RETRIEVERS:
        assert f"\n  {method} " in out
    assert "== sweetened tea" in out and "== whipped cream" in out
    assert "  ilp reliability      5      0.4906  yes    yes    optimal" in out
    assert "    5. blend heavy cream and sugar in mixing bowl with hand mixer; success 0.90" in out
    if graphviz_ready():
        for name in ("sweetened-tea.svg", "whipped-cream.svg"):
            svg = tmp_path / name
            assert f"picture: {svg}" in out
            ET.parse(svg)                                    # well-formed SVG
    else:
        assert "was not drawn" in out and (tmp_path / "sweetened-tea.dot").is_file()


def test_cli_demo_without_dot_says_so_and_writes_dot(capsys, tmp_path, monkeypatch):
    pytest.importorskip("graphviz")
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))
    rc, out, err = run(capsys, "demo", "--out", tmp_path / "d", "--picture", "png")
    # the whole tour is printed; exit 4 as for render (README: 4 Graphviz is missing)
    assert rc == 4 and out.count("'dot' program was not found") == 2 and "next: foon-opt retrieve" in out
    assert sorted(p.name for p in (tmp_path / "d").iterdir()) == ["sweetened-tea.dot", "whipped-cream.dot"]
    for quiet in ([], ["-q"]):                 # the error is said on stderr, under -q too
        rc, out, err = run(capsys, "demo", "--out", tmp_path / "d", "--picture", "png", "--json", *quiet)
        assert rc == 4 and json.loads(out)["dishes"][0]["picture_complete"] is False
        assert err.startswith("error: Graphviz's 'dot' program was not found") and "1 more picture" in err


def test_cli_demo_with_dot_pictures_needs_no_graphviz(capsys, tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path / "nothing-here"))
    rc, out, err = run(capsys, "demo", "--out", tmp_path / "d", "--picture", "dot", "-q")
    assert rc == 0 and err == ""


def test_cli_demo_default_folder_is_the_same_temporary_one(capsys, monkeypatch, tmp_path):
    import getpass
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))      # the system's temporary folder, for this test
    rc, out, err = run(capsys, "demo", "--picture", "dot", "--json")
    folder = Path(json.loads(out)["out_dir"])
    assert rc == 0 and folder == tmp_path / f"foon-opt-demo-{getpass.getuser()}"
    assert sorted(f.suffix for f in folder.iterdir()) == [".dot", ".dot"]
    # a second run reuses it: the same output, byte for byte, and no second folder
    assert run(capsys, "demo", "--picture", "dot", "--json")[1] == out and list(tmp_path.iterdir()) == [folder]


@pytest.mark.parametrize("argv", [
    ["demo", "--json", "--picture", "dot", "--out", "{tmp}"],
    ["retrieve", "--goal", "whipped cream", "--method", "ilp", "--objective", "reliability", "--steps", "--json"],
    ["render", "--goal", "tea cup", "--method", "ilp", "--json", "-o", "{tmp}/tea.dot"],
    ["export", "--format", "pddl", "--goal", "tea cup", "--method", "ilp", "--json", "-o", "{tmp}/"],
])
def test_json_stdout_is_clean_in_a_real_process(tmp_path, argv):
    """HiGHS prints a banner on its first solve in a process; stdout must still be one JSON document."""
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    p = subprocess.run([sys.executable, "-m", "foon_opt.cli", *argv], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300, env={**os.environ})
    assert p.returncode == 0, p.stderr
    json.loads(p.stdout)
    assert "Running HiGHS" not in p.stdout


@pytest.mark.parametrize("command", ["render", "export", "demo"])
def test_new_subcommands_have_help_with_an_example(capsys, command):
    rc, out, err = run(capsys, command, "--help")
    assert rc == 0 and err == "" and out.startswith(f"usage: foon-opt {command}")
    assert "example:" in out and f"foon-opt {command}" in out.split("example:", 1)[1]


def test_top_level_help_lists_the_new_subcommands(capsys):
    rc, out, _ = run(capsys, "--help")
    assert rc == 0 and all(c in out for c in ("render", "export", "demo"))


def test_retrieve_help_mentions_steps(capsys):
    rc, out, _ = run(capsys, "retrieve", "--help")
    assert rc == 0 and "--steps" in out and "--steps" in out.split("example:", 1)[1]


@pytest.mark.parametrize("command", [
    ["retrieve", "--goal", "beef stroganoff", "--method", "ilp", "--steps", "--json"],
    ["render", "--goal", "beef stroganoff", "--method", "ilp", "--json", "-o", "{tmp}/beef.dot"],
    ["export", "--format", "graphml", "--goal", "beef stroganoff", "--method", "ilp", "--json", "-o", "{tmp}/"],
])
def test_json_stdout_is_clean_when_highs_solves(tmp_path, command):
    """beef stroganoff on course-2021-10 goes to HiGHS, whose banner must land on stderr."""
    from conftest import need_shared

    d = need_shared("foon", "course-2021-10")
    world = ["--foon", d / "FOON.txt", "--kitchen", d / "kitchen.json", "--goals", d / "goal_nodes.json",
             "--profile", d / "motion.txt", "--utensils", d / "utensils.txt"]
    argv = [a.replace("{tmp}", str(tmp_path)) for a in command] + [str(w) for w in world]
    p = subprocess.run([sys.executable, "-m", "foon_opt.cli", *argv], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert "Running HiGHS" not in p.stdout
    if command[0] == "retrieve":
        assert out["stats"]["solver"] == "HiGHS" and len(out["recipe"]["steps"]) == out["n_units"]
