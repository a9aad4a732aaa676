"""Experiment grids: resume, atomic tables, and the same results on a pool and on Dask."""
from __future__ import annotations

import json

import pytest

from foon_opt.lab.grid import run_grid


def square(task: dict) -> dict:
    return {"key": task["key"], "x": task["x"], "y": task["x"] ** 2}


def tasks(n=6):
    return [{"key": f"t{i}", "x": i} for i in range(n)]


def test_serial_and_process_pool_agree(tmp_path):
    a = run_grid(tasks(), square, tmp_path / "a.csv", executor="serial")
    b = run_grid(tasks(), square, tmp_path / "b.csv", workers=2)
    assert a == b and [r["y"] for r in a] == [0, 1, 4, 9, 16, 25]
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()


def test_resume_skips_done_tasks_and_survives_a_cut_line(tmp_path):
    out = tmp_path / "r.csv"
    run_grid(tasks(3), square, out, executor="serial")
    journal = out.with_suffix(".jsonl")
    with open(journal, "a") as f:
        f.write('{"key": "t3", "x": 3, "y"')          # a crash in mid-line
    calls = []

    def counting(t):
        calls.append(t["key"])
        return square(t)

    rows = run_grid(tasks(5), counting, out, executor="serial")
    assert calls == ["t3", "t4"] and len(rows) == 5
    assert out.read_text().splitlines()[0] == "key,x,y" and len(out.read_text().splitlines()) == 6
    assert not list(tmp_path.glob(".*.tmp"))             # nothing half-written left behind
    assert all(json.loads(l)["key"] for l in journal.read_text().splitlines()[-2:])


def test_dask_local_cluster_equals_serial(tmp_path):
    pytest.importorskip("distributed")
    serial = run_grid(tasks(8), square, tmp_path / "s.csv", executor="serial")
    dask = run_grid(tasks(8), square, tmp_path / "d.csv", dask=True, workers=2)
    assert dask == serial
    assert (tmp_path / "s.csv").read_text() == (tmp_path / "d.csv").read_text()


def test_duplicate_keys_refused(tmp_path):
    with pytest.raises(ValueError):
        run_grid([{"key": "a"}, {"key": "a"}], square, tmp_path / "x.csv")


def solve_embedded_goal(task: dict) -> dict:
    """A real experiment task: every method on one goal of the embedded models."""
    from foon_opt import (
        Context,
        read_foon,
        read_goals,
        read_kitchen,
        read_profile,
        read_utensils,
        retrieve,
    )
    from foon_opt.defaults import default_paths

    d = default_paths()
    foon = read_foon(d["foon"], warn=lambda m: None)
    ctx = Context(foon, frozenset(read_kitchen(d["kitchen"])), read_profile(d["profile"]), "course",
                  read_utensils(d["utensils"]))
    goal = read_goals(d["goals"])[task["index"]]
    row = {"key": task["key"], "goal": goal.label}
    for m in ("iddfs", "h1", "h2", "ilp"):
        r = retrieve(ctx, foon.object_id[goal], m)
        row[m] = f"{r.status.value}:{r.n_units}:{r.reliability:.6f}:{r.valid}"
    return row


def test_experiment_grid_on_two_dask_workers_equals_serial(tmp_path):
    pytest.importorskip("distributed")
    grid = [{"key": f"g{i}", "index": i} for i in range(5)]
    serial = run_grid(grid, solve_embedded_goal, tmp_path / "s.csv", executor="serial")
    dask = run_grid(grid, solve_embedded_goal, tmp_path / "d.csv", dask=True, workers=2)
    assert dask == serial and all(r["ilp"].startswith("optimal") for r in serial)
