"""Experiment grids: resume keys derived from the task, declared columns, damaged journals,
atomic tables, and the same results serially, on a pool and on Dask."""
from __future__ import annotations

import json

import pytest

from foon_opt.lab.grid import load_journal, rows_to_csv, run_grid, task_key

COLS = ["x", "p", "y"]


def square(task: dict) -> dict:
    return {"x": task["x"], "p": task.get("p", 2), "y": task["x"] ** task.get("p", 2)}


def tasks(n=6, **extra):
    return [{"x": i, **extra} for i in range(n)]


def counting(calls):
    def fn(t):
        calls.append(t["x"])
        return square(t)
    return fn


def test_serial_and_process_pool_agree(tmp_path):
    a = run_grid(tasks(), square, tmp_path / "a.csv", columns=COLS, executor="serial", quiet=True)
    b = run_grid(tasks(), square, tmp_path / "b.csv", columns=COLS, workers=2, quiet=True)
    assert a == b and [r["y"] for r in a] == [0, 1, 4, 9, 16, 25]
    assert (tmp_path / "a.csv").read_text() == (tmp_path / "b.csv").read_text()


def test_key_is_the_whole_task_in_any_order():
    assert task_key({"a": 1, "b": [1, 2]}) == task_key({"b": [1, 2], "a": 1})
    assert task_key({"a": 1, "b": [1, 2]}) != task_key({"a": 1, "b": [1, 3]})
    assert task_key({"a": 1}) != task_key({"a": 1, "time_limit": None})   # an added option is a new task
    with pytest.raises(TypeError, match="not a JSON value"):
        task_key({"a": object()})


def test_an_option_that_changes_a_row_is_not_resumed_from_another_run(tmp_path):
    out = tmp_path / "r.csv"
    run_grid(tasks(3, p=2), square, out, columns=COLS, executor="serial", quiet=True)
    calls = []
    rows = run_grid(tasks(3, p=3), counting(calls), out, columns=COLS, executor="serial", quiet=True)
    assert calls == [0, 1, 2]                                  # p changed: every row is measured again
    assert [r["y"] for r in rows] == [0, 1, 8]                 # and the old rows are not in the table
    assert out.read_text().splitlines() == ["x,p,y", "0,3,0", "1,3,1", "2,3,8"]
    calls.clear()
    run_grid(tasks(3, p=2), counting(calls), out, columns=COLS, executor="serial", quiet=True)
    assert calls == []                                         # both runs' rows are in the journal


def test_resume_skips_done_tasks_and_survives_a_cut_line(tmp_path):
    out = tmp_path / "r.csv"
    run_grid(tasks(3), square, out, columns=COLS, executor="serial", quiet=True)
    journal = out.with_suffix(".jsonl")
    with open(journal, "a") as f:
        f.write('{"key": "{\\"x\\":3}", "row": {"x"')          # a crash in mid-line
    calls, warnings = [], []
    rows = run_grid(tasks(5), counting(calls), out, columns=COLS, executor="serial", warn=warnings.append,
                    quiet=True)
    assert calls == [3, 4] and len(rows) == 5
    assert len(warnings) == 1 and f"{journal}:4:" in warnings[0] and "cut off" in warnings[0]
    assert out.read_text().splitlines()[0] == "x,p,y" and len(out.read_text().splitlines()) == 6
    assert not list(tmp_path.glob(".*.tmp"))                   # nothing half-written left behind
    assert all(json.loads(line)["row"] for line in journal.read_text().splitlines())


@pytest.mark.parametrize("bad, why", [
    ("not json at all", "not JSON"),
    ("[1, 2, 3]", "expected"),
    ('{"key": 3, "row": {}}', "expected"),
    ('{"key": "k"}', "expected"),
    ('{"key": "k", "row": [1]}', "expected"),
    ('"just a string"', "expected"),
])
def test_a_damaged_line_is_skipped_with_its_line_number_and_resuming_goes_on(tmp_path, bad, why):
    out = tmp_path / "r.csv"
    run_grid(tasks(3), square, out, columns=COLS, executor="serial", quiet=True)
    journal = out.with_suffix(".jsonl")
    lines = journal.read_text().splitlines()
    journal.write_text("\n".join([lines[0], bad, lines[2]]) + "\n")   # line 2 (task x=1) damaged
    calls, warnings = [], []
    rows = run_grid(tasks(4), counting(calls), out, columns=COLS, executor="serial", warn=warnings.append,
                    quiet=True)
    assert calls == [1, 3]                                     # the damaged task and the new one
    assert [r["y"] for r in rows] == [0, 1, 4, 9]
    assert len(warnings) == 1 and f"{journal}:2:" in warnings[0] and why in warnings[0]
    assert "runs again" in warnings[0]


def test_a_journal_row_with_columns_of_another_version_runs_again(tmp_path):
    out = tmp_path / "r.csv"
    journal = out.with_suffix(".jsonl")
    journal.write_text(json.dumps({"key": task_key({"x": 0}), "row": {"x": 0, "old": 1}}) + "\n")
    calls, warnings = [], []
    run_grid(tasks(1), counting(calls), out, columns=COLS, executor="serial", warn=warnings.append, quiet=True)
    assert calls == [0] and "old" in warnings[0] and ":1:" in warnings[0]


def test_columns_are_declared_and_keep_their_order_after_a_resume(tmp_path):
    out = tmp_path / "r.csv"
    cols = ["y", "x", "p", "note"]                            # not the order the rows build their keys in
    run_grid(tasks(2), square, out, columns=cols, executor="serial", quiet=True)
    first = out.read_text().splitlines()
    run_grid(tasks(4), square, out, columns=cols, executor="serial", quiet=True)
    after = out.read_text().splitlines()
    assert first[0] == after[0] == "y,x,p,note" and after[:3] == first
    assert after[3] == "4,2,2,"                                # a declared column a row lacks is empty
    with pytest.raises(ValueError, match="does not declare"):
        run_grid(tasks(1), square, tmp_path / "s.csv", columns=["x", "y"], executor="serial", quiet=True)
    with pytest.raises(ValueError):
        rows_to_csv([{"x": 1, "z": 2}], ["x"])


def test_fresh_forgets_the_journal(tmp_path):
    out = tmp_path / "r.csv"
    run_grid(tasks(2), square, out, columns=COLS, executor="serial", quiet=True)
    calls = []
    run_grid(tasks(2), counting(calls), out, columns=COLS, executor="serial", fresh=True, quiet=True)
    assert calls == [0, 1] and len(load_journal(out.with_suffix(".jsonl"))) == 2


def test_dask_local_cluster_equals_serial(tmp_path):
    pytest.importorskip("distributed")
    serial = run_grid(tasks(8), square, tmp_path / "s.csv", columns=COLS, executor="serial", quiet=True)
    dask = run_grid(tasks(8), square, tmp_path / "d.csv", columns=COLS, dask=True, workers=2, quiet=True)
    assert dask == serial
    assert (tmp_path / "s.csv").read_text() == (tmp_path / "d.csv").read_text()


def test_identical_tasks_refused(tmp_path):
    with pytest.raises(ValueError, match="identical"):
        run_grid([{"a": 1}, {"a": 1}], square, tmp_path / "x.csv", columns=COLS)


def solve_embedded_goal(task: dict) -> dict:
    """A real experiment task: every method on one goal of the embedded models."""
    import foon_opt

    ws = foon_opt.load("models", warn=lambda m: None)
    goal = ws.all_goals()[task["index"]]
    row = {"goal": goal.label}
    for m in ("iddfs", "h1", "h2", "ilp"):
        r = ws.retrieve(goal, m)
        row[m] = f"{r.status.value}:{r.n_units}:{r.reliability:.6f}:{r.valid}"
    return row


def test_experiment_grid_on_two_dask_workers_equals_serial(tmp_path):
    pytest.importorskip("distributed")
    grid = [{"index": i} for i in range(5)]
    cols = ["goal", "iddfs", "h1", "h2", "ilp"]
    serial = run_grid(grid, solve_embedded_goal, tmp_path / "s.csv", columns=cols, executor="serial", quiet=True)
    dask = run_grid(grid, solve_embedded_goal, tmp_path / "d.csv", columns=cols, dask=True, workers=2, quiet=True)
    assert dask == serial and all(r["ilp"].startswith("optimal") for r in serial)
