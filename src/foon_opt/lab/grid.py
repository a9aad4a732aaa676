"""Experiment grids: run tasks on a pool, write results as they go, resume where they stopped.

A grid is a list of tasks (dicts with a unique ``key``) and a picklable function
``task -> row dict``. Finished rows go to a journal (``NAME.jsonl``, one complete JSON
line per task, fsynced), so a run that is stopped resumes where it stopped; after every
row the CSV table is rewritten atomically, so no reader ever sees a half-written file.
Executors: ``serial``, a local process pool (default) or Dask distributed
(``dask=True`` starts a LocalCluster, ``scheduler=ADDRESS`` joins an existing one).
"""
from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from ..io.files import write_atomic
from ..present.progress import Progress


def _load_journal(path: Path) -> dict[str, dict]:
    done: dict[str, dict] = {}
    if path.exists():
        data = path.read_bytes()
        if data and not data.endswith(b"\n"):
            # A line cut by a crash: drop it, so the next append starts on a fresh line.
            with open(path, "r+b") as f:
                f.truncate(data.rfind(b"\n") + 1)
        for line in path.read_text(encoding="utf-8").splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue          # a line cut by a crash: that task simply runs again
            done[row["key"]] = row
    return done


def rows_to_csv(rows: list[dict]) -> str:
    cols: list[str] = []
    for r in rows:
        cols += [c for c in r if c not in cols]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n", restval="")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def run_grid(tasks: Iterable[dict], fn: Callable[[dict], dict], out: str | Path, *, workers: int = 2,
             executor: str = "process", dask: bool = False, scheduler: str | None = None,
             order_by: Callable[[dict], object] | None = None) -> list[dict]:
    """Run ``fn`` over ``tasks`` (skipping those already in the journal) and return all rows.

    ``out`` is the CSV path; the journal sits beside it with the suffix ``.jsonl``. Rows
    come back in task order, whatever order they finished in, so serial and parallel
    runs write identical tables.
    """
    tasks = list(tasks)
    keys = [t["key"] for t in tasks]
    if len(set(keys)) != len(keys):
        raise ValueError("task keys must be unique")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    journal = out.with_suffix(".jsonl")
    done = _load_journal(journal)
    todo = [t for t in tasks if t["key"] not in done]
    progress = Progress(len(tasks), len(tasks) - len(todo), out.stem)

    def table() -> list[dict]:
        rows = [done[k] for k in keys if k in done]
        return sorted(rows, key=order_by) if order_by else rows

    def record(row: dict) -> None:
        done[row["key"]] = row
        with open(journal, "a", encoding="utf-8") as f:
            f.write(json.dumps(row, sort_keys=True) + "\n")
            f.flush()
            os.fsync(f.fileno())
        write_atomic(out, rows_to_csv(table()))
        progress.step(row["key"])

    if todo:
        if dask or scheduler:
            from dask.distributed import Client, LocalCluster
            from dask.distributed import as_completed as dask_completed

            cluster = None if scheduler else LocalCluster(n_workers=workers, threads_per_worker=1,
                                                          processes=True, dashboard_address=None)
            with Client(scheduler or cluster) as client:
                futures = client.map(fn, todo, pure=False)
                for fut in dask_completed(futures):
                    record(fut.result())
            if cluster is not None:
                cluster.close()
        elif executor == "serial" or workers <= 1:
            for t in todo:
                record(fn(t))
        else:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                for fut in as_completed([pool.submit(fn, t) for t in todo]):
                    record(fut.result())
    write_atomic(out, rows_to_csv(table()))
    return table()
