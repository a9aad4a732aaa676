"""Experiment grids: run tasks on a pool, write results as they go, resume where they stopped.

A grid is a list of tasks (JSON-able dicts of every option that changes a row) and a
picklable function ``task -> row dict``. The resume key of a task is derived from the whole
task (:func:`task_key`), never written by hand, so a run with any other option (another time
limit, another number of goals) never picks up the rows of an earlier one.

Finished rows go to a journal (``NAME.jsonl``: one complete JSON line per task, fsynced), so
a run that is stopped resumes where it stopped; a damaged line (cut by a crash, not JSON, or
JSON of another shape) is skipped with a warning naming the line, and that task runs again.
After every row the CSV table is rewritten atomically, with the columns the caller declared,
in that order, so no reader ever sees a half-written file and a resumed table reads like a
fresh one. Executors: ``serial``, a local process pool (default) or Dask distributed
(``dask=True`` starts a LocalCluster, ``scheduler=ADDRESS`` joins an existing one).

>>> import tempfile, pathlib
>>> def square(t): return {"x": t["x"], "y": t["x"] ** 2}
>>> out = pathlib.Path(tempfile.mkdtemp()) / "sq.csv"
>>> [r["y"] for r in run_grid([{"x": 2}, {"x": 3}], square, out, columns=["x", "y"], executor="serial",
...                               quiet=True)]
[4, 9]
>>> out.read_text().splitlines()
['x,y', '2,4', '3,9']
"""
from __future__ import annotations

import csv
import functools
import io
import json
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from ..io.files import write_atomic
from ..present.progress import Progress

__all__ = ["load_journal", "rows_to_csv", "run_grid", "task_key"]


def _plain(value):
    """numpy scalars and arrays as plain JSON values (rows often carry them)."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} {value!r} is not a JSON value; give tasks and rows plain "
                    "numbers, strings, booleans, lists and dicts")


def task_key(task: Mapping) -> str:
    """The resume key of a task: its canonical JSON (keys sorted), so every option in the task
    is part of the key.

    >>> task_key({"size": 1000, "goals": 5}) == task_key({"goals": 5, "size": 1000})
    True
    >>> task_key({"size": 1000, "goals": 5}) == task_key({"size": 1000, "goals": 3})
    False
    """
    return json.dumps(dict(task), sort_keys=True, separators=(",", ":"), default=_plain)


def _label(task: Mapping) -> str:
    return task.get("label") or "/".join(str(v) for v in task.values())


def _warn_stderr(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)


def load_journal(path: str | Path, columns: Sequence[str] | None = None,
                 warn: Callable[[str], None] = _warn_stderr) -> dict[str, dict]:
    """The rows of a journal by task key. A line cut by a crash at the end is truncated away
    (so the next append starts on a fresh line); any line that is not a JSON object
    ``{"key": str, "row": {...}}`` (or whose row has columns outside ``columns``) is skipped
    with a warning naming its line, and its task runs again."""
    path = Path(path)
    done: dict[str, dict] = {}
    if not path.exists():
        return done
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        last = data.count(b"\n") + 1
        warn(f"{path}:{last}: last line cut off (a crash while writing); that task runs again")
        with open(path, "r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)
        data = data[: data.rfind(b"\n") + 1]
    allowed = None if columns is None else set(columns)
    for no, line in enumerate(data.decode("utf-8", errors="replace").splitlines(), 1):
        if not line.strip():
            continue
        try:
            entry = json.loads(line)
        except json.JSONDecodeError as e:
            warn(f"{path}:{no}: damaged journal line skipped (not JSON: {e.msg}); that task runs again")
            continue
        if not (isinstance(entry, dict) and isinstance(entry.get("key"), str) and isinstance(entry.get("row"), dict)):
            warn(f"{path}:{no}: damaged journal line skipped (expected {{\"key\": text, \"row\": {{...}}}}, got "
                 f"{line[:60]!r}); that task runs again")
            continue
        extra = sorted(set(entry["row"]) - allowed) if allowed is not None else []
        if extra:
            warn(f"{path}:{no}: journal row skipped (columns {', '.join(extra)} are not this grid's); "
                 "that task runs again")
            continue
        done[entry["key"]] = entry["row"]
    return done


def rows_to_csv(rows: Iterable[Mapping], columns: Sequence[str]) -> str:
    """CSV text with exactly ``columns``, in that order (a missing value is an empty cell;
    a column not declared is an error, so a table never changes shape by accident)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(columns), lineterminator="\n", restval="", extrasaction="raise")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def _keyed(fn: Callable[[dict], dict], key: str, task: dict) -> tuple[str, dict]:
    return key, fn(task)


def run_grid(tasks: Iterable[Mapping], fn: Callable[[dict], dict], out: str | Path, *, columns: Sequence[str],
             workers: int = 2, executor: str = "process", dask: bool = False, scheduler: str | None = None,
             order_by: Callable[[dict], object] | None = None, fresh: bool = False,
             warn: Callable[[str], None] = _warn_stderr, quiet: bool = False) -> list[dict]:
    """Run ``fn`` over ``tasks`` (skipping those already in the journal) and return all rows.

    Parameters
    ----------
    tasks : iterable of dict
        Every option that changes a row (the resume key is :func:`task_key` of the task).
    fn : callable
        ``task -> row``; picklable for the process pool and Dask.
    out : path
        The CSV; the journal sits beside it with the suffix ``.jsonl``.
    columns : sequence of str
        The CSV's columns, in order; a row with another key is refused.
    fresh : bool
        Forget the journal and run every task again.

    Returns
    -------
    list of dict
        The rows in task order (or sorted by ``order_by``), whatever order they finished in,
        so serial and parallel runs write identical tables.
    """
    tasks = [dict(t) for t in tasks]
    columns = list(columns)
    if len(set(columns)) != len(columns):
        raise ValueError(f"columns repeat a name: {columns}")
    keys = [task_key(t) for t in tasks]
    if len(set(keys)) != len(keys):
        raise ValueError("two tasks are identical; every task must differ in at least one option")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    journal = out.with_suffix(".jsonl")
    if fresh:
        journal.unlink(missing_ok=True)
    done = load_journal(journal, columns, warn)
    todo = [(k, t) for k, t in zip(keys, tasks) if k not in done]
    labels = dict(zip(keys, map(_label, tasks)))
    progress = Progress(len(tasks), len(tasks) - len(todo), out.stem, quiet=quiet)

    def table() -> list[dict]:
        rows = [done[k] for k in keys if k in done]
        return sorted(rows, key=order_by) if order_by else rows

    def record(key: str, row: dict) -> None:
        extra = sorted(set(row) - set(columns))
        if extra:
            raise ValueError(f"row of task {labels[key]} has columns {extra} that the grid does not declare")
        line = json.dumps({"key": key, "row": row}, sort_keys=True, default=_plain)
        done[key] = json.loads(line)["row"]   # the row exactly as a resumed run will read it
        with open(journal, "a", encoding="utf-8") as f:
            f.write(line + "\n")
            f.flush()
            os.fsync(f.fileno())
        write_atomic(out, rows_to_csv(table(), columns))
        progress.step(labels[key])

    if todo:
        call = functools.partial(_keyed, fn)
        if dask or scheduler:
            from dask.distributed import Client, LocalCluster
            from dask.distributed import as_completed as dask_completed

            cluster = None if scheduler else LocalCluster(n_workers=workers, threads_per_worker=1,
                                                          processes=True, dashboard_address=None)
            with Client(scheduler or cluster) as client:
                futures = client.map(call, [k for k, _ in todo], [t for _, t in todo], pure=False)
                for fut in dask_completed(futures):
                    record(*fut.result())
            if cluster is not None:
                cluster.close()
        elif executor == "serial" or workers <= 1:
            for k, t in todo:
                record(*call(k, t))
        else:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                for fut in as_completed([pool.submit(call, k, t) for k, t in todo]):
                    record(*fut.result())
    write_atomic(out, rows_to_csv(table(), columns))
    return table()
