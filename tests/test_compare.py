"""The cross-checker: every method and other programs' files, scored against the proven optimum."""
from __future__ import annotations

import csv
import json
import io

from conftest import need_shared, run_cli

from foon_opt.analysis.compare import compare, format_csv, format_table
from foon_opt.analysis.treefiles import tree_files


def test_peer_files_join_as_columns_and_are_scored_like_our_trees(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    paper = [g for g in goals if g.label in ("greek salad", "macaroni")]
    folder = need_shared("peer-outputs", "sandeep24599+Task-Tree-Retrival-for-Robotic-cooking")
    trees = tree_files(folder, goals[:5])
    assert set(trees) == {"output_IDDFS", "output_Heuristic1", "output_Heuristic2"}
    assert all(len(v) == 5 for v in trees.values())
    rows = compare(course10_ctx, paper, trees=trees)
    by = {(r.goal, r.method): r for r in rows}
    # The paper's own files score exactly as our re-implementation of its algorithms.
    for ours, theirs in (("iddfs", "output_IDDFS"), ("h1", "output_Heuristic1"), ("h2", "output_Heuristic2")):
        for g in ("greek salad", "macaroni"):
            a, b = by[g, ours], by[g, theirs]
            assert (a.units, a.valid_course, a.valid_strict, a.gap_units) == \
                   (b.units, b.valid_course, b.valid_strict, b.gap_units)
            assert abs(a.reliability - b.reliability) < 1e-15
    assert by["greek salad", "ilp:units"].units == 25 and by["greek salad", "ilp:units"].gap_units == 0
    assert by["greek salad", "output_Heuristic1"].gap_units == 10
    assert by["macaroni", "h1"].gap_units is None and "cycle" in by["macaroni", "h1"].why_not
    assert by["macaroni", "ilp:reliability"].gap_reliability == 1
    assert by["macaroni", "h2"].gap_reliability > 1
    # Table and CSV carry the same rows.
    parsed = list(csv.DictReader(io.StringIO(format_csv(rows))))
    assert len(parsed) == len(rows) and parsed[0]["method"] == "iddfs"
    assert "output_IDDFS" in format_table(rows)


def test_unreachable_goal_rows_say_so(course10, course10_ctx):
    _, _, goals, _, _ = course10
    rows = compare(course10_ctx, [g for g in goals if g.label == "whipped cream"], methods=("h1", "ilp:units"))
    h1, ilp = rows
    assert h1.status == "cannot_run" and not h1.valid_course and h1.gap_units is None
    assert ilp.status == "unreachable" and ilp.units is None and "no task tree exists" in ilp.why_not


def test_an_equally_reliable_tree_is_at_ratio_one_exactly(course10, course10_ctx):
    """Products of the same rates in another order differ in their last bits (onigiri's H2 tree
    read 0.9999999999999996, better than the proved optimum): such a ratio is 1."""
    _, _, goals, _, _ = course10
    rows = compare(course10_ctx, goals)
    ratios = [r.gap_reliability for r in rows if r.gap_reliability is not None]
    assert ratios and all(g == 1.0 or g > 1.0 + 1e-9 for g in ratios)
    onigiri = {r.method: r.gap_reliability for r in rows if r.goal == "onigiri"}
    assert onigiri["h2"] == onigiri["ilp:reliability"] == 1.0


def test_compare_command_with_peer_folders(capsys):
    from foon_opt.cli import main

    d = need_shared("foon", "course-2021-10")
    peers = need_shared("peer-outputs", "ryanstapf+FOONSearch")
    argv = ["compare", "--foon", str(d / "FOON.txt"), "--kitchen", str(d / "kitchen.json"),
            "--goals", str(d / "goal_nodes.json"), "--profile", str(d / "motion.txt"),
            "--utensils", str(d / "utensils.txt"), "--goal", "macaroni", "--trees", str(peers), "--csv"]
    assert main(argv) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    methods = [r["method"] for r in rows]
    assert methods[:6] == ["iddfs", "iddfs-full", "h1", "h2", "ilp:units", "ilp:reliability"]
    assert set(methods[6:]) == {"output_BFS", "output_Greedy_BFS_NumObjects", "output_Greedy_BFS_SuccessRate",
                                "output_Iter_Deep"}
    sr = next(r for r in rows if r["method"] == "output_Greedy_BFS_SuccessRate")
    assert sr["valid_course"] == "False" and "cycle" in sr["why_not"]
    assert main(argv[:-1] + ["--tree", f"mine={d}/nonexistent_{{goal}}.txt"]) == 2


def test_goals_that_share_a_label_get_rows_that_tell_them_apart(capsys):
    # foon-111 marks five omelettes and four garlic breads: each row names its recipe file
    from conftest import run_cli
    d = need_shared("foon", "foon-111")
    rc, out, err = run_cli(capsys, "-q", "compare", "--data", d, "--semantics", "strict", "--method", "h2", "--json")
    goals = [r["goal"] for r in json.loads(out)["rows"]]
    assert len(goals) == len(set(goals)) == 111
    assert "omelette [0063-plain_omelette_mahalo.txt]" in goals and "whipped cream" in goals


def test_a_goal_given_twice_keeps_its_label():
    from foon_opt import load
    rows = load("models").compare(["tea cup", "tea cup"], methods=["h1"])
    assert [r.goal for r in rows] == ["tea cup", "tea cup"]


def test_a_valid_tree_that_lists_units_again_carries_one_note(course10, course10_ctx):
    """sivaa-s's macaroni tree runs on course-2021-10 under both semantics but lists three units
    twice: its why_not is one note naming the three repeats (it was three notes, 2026-12-24)."""
    goal = next(g for g in course10[2] if g.label == "macaroni")
    tree = need_shared("peer-outputs", "sivaa-s+AI-Recipe_Detector", "solutionfile3.txt")
    row = compare(course10_ctx, [goal], methods=["h2"], trees={"sivaa": {"macaroni": tree}})[1]
    assert row.valid_course and row.valid_strict and row.units == 14
    assert row.why_not == ("the tree repeats 3 listings, and counts each: unit 3 (turn on) repeats unit 2, "
                           "unit 6 (fill) repeats unit 5, unit 13 (pour) repeats unit 12")
    # a tree that runs and lists nothing twice has no note; one that cannot run, its first problem
    rows = compare(course10_ctx, [goal], methods=["h2", "h1"])
    assert rows[0].why_not == "" and rows[0].valid_course and rows[0].valid_strict
    assert not rows[1].valid_course and rows[1].why_not.count("cycle") == 1


def test_a_trees_folder_of_run_folders_points_to_them(capsys):
    """sainikhil08's files sit in run1/ to run3/: the folder itself names no goal."""
    peers = need_shared("peer-outputs", "sainikhil08+AI_MonteCarloTreeSearch")
    rc, _, err = run_cli(capsys, "compare", "--data", need_shared("foon", "course-2021-10"), "--trees", peers)
    assert rc == 2 and "its subfolders run1, run2, run3 have such files: give each with --trees" in err


def test_a_strict_only_failure_counts_its_other_problems_and_the_table_cuts_at_a_word(capsys):
    """Greek salad's IDDFS tree runs under course only: its why_not names the first strict problem
    and how many more validate lists; the text table cuts a long why_not at a word, and says so."""
    d = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "compare", "--data", d, "--goal", "greek salad", "--method", "iddfs", "--csv")
    row = next(csv.DictReader(io.StringIO(out)))
    assert rc == 0 and row["valid_course"] == "True" and row["why_not"].startswith("strict: unit 1 (pour) needs")
    assert row["why_not"].endswith("more problems; foon-opt validate lists them)")
    rc, out, _ = run_cli(capsys, "compare", "--data", d, "--goal", "greek salad", "--method", "iddfs")
    line = next(x for x in out.splitlines() if x.startswith("greek salad"))
    assert line.endswith("validate lists them)") and "strict: unit 1 (pour)" in line
    assert "(why_not cut at" not in out   # every greek salad reason fits in 200 characters


def test_the_text_table_cuts_a_long_why_not_at_a_word_and_says_so():
    from dataclasses import replace

    from foon_opt.analysis.compare import WHY_WIDTH

    d = need_shared("foon", "course-2021-10")
    import foon_opt

    ws = foon_opt.load(d, warn=lambda m: None)
    row = ws.compare(["ice"], methods=["h2"])[0]
    long = replace(row, why_not="word " * 60)
    text = format_table([row, long])
    last = text.splitlines()[2]
    assert last.endswith("word…") and len(last.split("  ")[-1]) <= WHY_WIDTH
    assert text.endswith(f"(why_not cut at {WHY_WIDTH} characters: --csv and --json have it whole)")
    assert "cut at" not in format_table([row])


def test_compare_reads_a_folder_that_retrieve_all_goals_wrote(capsys, tmp_path):
    """retrieve --all-goals --out-dir names its files after recipe files or slugs (sweet_potato.txt),
    not labels: compare --trees reads the folder's summary.json, one row named after the folder."""
    d = need_shared("foon", "course-2021-10")
    out = tmp_path / "ours"
    rc, _, _ = run_cli(capsys, "retrieve", "--data", d, "--all-goals", "--method", "ilp", "--out-dir", out, "-q")
    assert rc == 1 and (out / "sweet_potato.txt").is_file()      # 1: two goals are proved unreachable
    rc, text, err = run_cli(capsys, "compare", "--data", d, "--goal", "sweet potato", "--goal", "macaroni",
                            "--method", "h2", "--trees", out, "--csv")
    assert rc == 2 and "meal" in err          # several --goal make a meal; one goal at a time
    rc, text, err = run_cli(capsys, "compare", "--data", d, "--method", "h2", "--trees", out, "--csv")
    rows = [r for r in csv.DictReader(io.StringIO(text)) if r["method"] == "ours"]
    assert rc == 0 and len(rows) == 23 and all(r["gap_units"] == "0" and r["valid_course"] == "True" for r in rows)
    assert "named after no goal" not in err      # the summaries are no trees


def test_a_summary_folder_named_after_a_method_is_its_own_row(capsys, tmp_path, monkeypatch):
    """retrieve --all-goals --method h1 --out-dir h1 names the folder after the method: its row is
    ``h1/`` beside the method's ``h1``, however the folder is given (it was refused, with advice to
    rename a file that does not exist)."""
    d = need_shared("foon", "course-2021-10")
    monkeypatch.chdir(tmp_path)
    run_cli(capsys, "retrieve", "--data", d, "--all-goals", "--method", "h1", "--out-dir", "h1", "-q")
    for given in ("h1", "h1/", "./h1"):
        rc, text, err = run_cli(capsys, "compare", "--data", d, "--goal", "macaroni", "--method", "h1",
                                "--trees", given, "--csv")
        rows = {r["method"]: r for r in csv.DictReader(io.StringIO(text))}
        assert rc == 0, err
        folder_row = rows[given.rstrip("/") + "/"]
        assert folder_row["status"] == "file" and folder_row["units"] == rows["h1"]["units"]


def test_a_summary_folder_falls_back_to_file_names_and_rows_take_the_names_given(tmp_path):
    """A summary.json that lists none of the chosen goals leaves the folder to its file names; a
    link names its row by the name given, not its target's."""
    from foon_opt.model import ObjectNode

    ice = ObjectNode.make("ice", ["frozen"])
    (tmp_path / "ours").mkdir()
    (tmp_path / "ours" / "summary.json").write_text(json.dumps([{"goal": "tea (hot)", "tree": "tea.txt"}]))
    (tmp_path / "ours" / "output_ice.txt").write_text("//\n")
    assert {k: {g: p.name for g, p in v.items()} for k, v in tree_files(tmp_path / "ours", [ice]).items()} == \
        {"output": {"ice": "output_ice.txt"}}
    (tmp_path / "ours" / "ice.txt").write_text("//\n")
    (tmp_path / "ours" / "summary.json").write_text(json.dumps([{"goal": "ice (frozen)", "tree": "ice.txt"}]))
    (tmp_path / "latest").symlink_to(tmp_path / "ours")
    assert list(tree_files(tmp_path / "latest", [ice])) == ["latest"]
