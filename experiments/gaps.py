"""Optimality gaps of the heuristics: every course-2021-10 goal and every foon-111 goal.

For each goal, the ILP proves the fewest units and the highest reliability; each heuristic
(IDDFS, IDDFS-full, H1, H2) is scored against both, counting only trees the validator accepts.

    python experiments/gaps.py [--workers 2] [--dask | --scheduler ADDRESS] [--fresh]

Runs as a grid (resumable; results written as they go): results/gaps.csv, gaps.md, gaps.png.
"""
from __future__ import annotations

import argparse
import sys

from _common import RESULTS, course, foon111, markdown, save_figure, write  # noqa: E402
from foon_opt import Status, retrieve  # noqa: E402
from foon_opt.grid import run_grid  # noqa: E402

HEURISTICS = ("iddfs", "iddfs-full", "h1", "h2")
DATASETS = {"course-2021-10": lambda: course("course"), "foon-111": lambda: foon111("strict")}


def run_task(task: dict) -> dict:
    ctx, goals = DATASETS[task["dataset"]]()
    goal = goals[task["index"]]
    gid = ctx.foon.object_id[goal]
    fewest = retrieve(ctx, gid, "ilp", objective="units")
    safest = retrieve(ctx, gid, "ilp", objective="reliability")
    row = {"key": task["key"], "dataset": task["dataset"], "goal": goal.label, "semantics": ctx.semantics.value,
           "ilp_status": fewest.status.value,
           "opt_units": fewest.n_units if fewest.status is Status.OPTIMAL else None,
           "opt_reliability": safest.reliability if safest.status is Status.OPTIMAL else None}
    for m in HEURISTICS:
        res = retrieve(ctx, gid, m)
        ok = res.valid and res.status.has_tree
        row[f"{m}_units"] = res.n_units if res.status.has_tree else None
        row[f"{m}_valid"] = ok
        row[f"{m}_gap_units"] = (res.n_units - row["opt_units"]) if ok and row["opt_units"] is not None else None
        row[f"{m}_gap_rel"] = (row["opt_reliability"] / res.reliability
                               if ok and row["opt_reliability"] is not None else None)
    return row


def summary(rows: list[dict]) -> list[dict]:
    out = []
    for ds in DATASETS:
        sub = [r for r in rows if r["dataset"] == ds]
        solvable = [r for r in sub if r["opt_units"] is not None]
        for m in HEURISTICS:
            valid = [r for r in solvable if r[f"{m}_valid"]]
            gaps = [r[f"{m}_gap_units"] for r in valid]
            out.append({"dataset": ds, "method": m, "goals": len(sub), "solvable": len(solvable),
                        "valid_trees": len(valid), "optimal_trees": sum(g == 0 for g in gaps),
                        "mean_gap_units": round(sum(gaps) / len(gaps), 3) if gaps else None,
                        "max_gap_units": max(gaps) if gaps else None,
                        "median_rel_ratio": sorted(r[f"{m}_gap_rel"] for r in valid)[len(valid) // 2] if valid else None})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dask", action="store_true", help="run on a Dask LocalCluster")
    ap.add_argument("--scheduler", help="run on an existing Dask scheduler at ADDRESS")
    ap.add_argument("--fresh", action="store_true", help="ignore earlier results instead of resuming")
    args = ap.parse_args(argv)
    out = RESULTS / "gaps.csv"
    if args.fresh:
        out.with_suffix(".jsonl").unlink(missing_ok=True)
    tasks = [{"key": f"{ds}/{i}", "dataset": ds, "index": i}
             for ds, load in DATASETS.items() for i in range(len(load()[1]))]
    rows = run_grid(tasks, run_task, out, workers=args.workers, dask=args.dask, scheduler=args.scheduler)
    table = summary(rows)
    cols = list(table[0])
    write("gaps.md", markdown(table, cols, "Optimality gaps of the heuristics (valid trees only)"))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, ds in zip(axes, DATASETS):
        data = [[r[f"{m}_gap_units"] for r in rows if r["dataset"] == ds and r[f"{m}_gap_units"] is not None]
                for m in HEURISTICS]
        ax.boxplot(data, tick_labels=HEURISTICS)
        ax.set_title(f"{ds}: extra units over the proven optimum")
        ax.set_ylabel("units - fewest units")
    save_figure(fig, "gaps.png")
    print(markdown(table, cols, "summary"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
