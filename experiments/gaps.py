"""Optimality gaps of the heuristics: every course-2021-10 goal and every foon-111 goal.

For each goal, the ILP proves the fewest units and the highest reliability; each heuristic
(IDDFS, IDDFS-full, H1, H2) is scored against both, counting only trees the validator accepts.
Data sets: course-2021-10 (25 goals, course semantics, as the paper); foon-111 (111 goal-marked
objects, official identity, the official default kitchen, strict semantics, course-2021-10's
motion rates) in both readings: the faithful one (2,212 units, kitchen 815) and the official
loader's (``quirks=True``: 2,211 units, kitchen 813).

    python experiments/gaps.py [--out DIR] [--workers 2] [--dask | --scheduler ADDRESS] [--fresh]

Runs as a grid (resumable within one --out folder; results written as they go): gaps.csv
(one row per goal), gaps.md (the summary), gaps.png, gaps.run.json.
"""
from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from _common import (COLOURS, COURSE, FOON111, FOON111_QUIRKS, METHOD_NAMES, add_grid_arguments, add_out_argument,
                     dataset, goals_of, legend_outside, markdown, markdown_table, provenance, pyplot, start)
from foon_opt import Status
from foon_opt.analysis.compare import reliability_ratio
from foon_opt.lab.grid import run_grid

HEURISTICS = ("iddfs", "iddfs-full", "h1", "h2")
DATASETS = (COURSE, FOON111, FOON111_QUIRKS)
COLUMNS = (["dataset", "index", "goal", "source", "semantics", "ilp_status", "opt_units", "opt_reliability"]
           + [f"{m}_{c}" for m in HEURISTICS for c in ("status", "units", "valid", "gap_units", "rel_ratio")])
SUMMARY = ["dataset", "method", "goals", "reachable", "valid_trees", "optimal_trees", "longer_trees",
           "invalid_trees", "no_tree", "mean_extra_units", "median_extra_units", "max_extra_units",
           "median_rel_ratio", "max_rel_ratio"]


def run_task(task: dict) -> dict:
    ws = dataset(task["dataset"])
    goal = goals_of(ws)[task["index"]]
    fewest = ws.retrieve(goal, "ilp", objective="units")
    safest = ws.retrieve(goal, "ilp", objective="reliability")
    source = ws.foon.goal_files.get(goal)
    row = {"dataset": task["dataset"], "index": task["index"], "goal": goal.label,
           "source": Path(source).name if source else None, "semantics": ws.semantics.value,
           "ilp_status": fewest.status.value,
           "opt_units": fewest.n_units if fewest.status is Status.OPTIMAL else None,
           "opt_reliability": safest.reliability if safest.status is Status.OPTIMAL else None}
    for m in HEURISTICS:
        res = ws.retrieve(goal, m)
        ok = res.status.has_tree and res.valid
        row[f"{m}_status"] = res.status.value
        row[f"{m}_units"] = res.n_units if res.status.has_tree else None
        row[f"{m}_valid"] = ok
        row[f"{m}_gap_units"] = (res.n_units - row["opt_units"]) if ok and row["opt_units"] is not None else None
        row[f"{m}_rel_ratio"] = reliability_ratio(row["opt_reliability"], res.reliability) if ok else None
    return row


def summary(rows: list[dict]) -> list[dict]:
    out = []
    for ds in DATASETS:
        sub = [r for r in rows if r["dataset"] == ds]
        if not sub:
            continue
        reach = [r for r in sub if r["opt_units"] is not None]
        for m in HEURISTICS:
            valid = [r for r in reach if r[f"{m}_valid"]]
            gaps = [r[f"{m}_gap_units"] for r in valid]
            ratios = [r[f"{m}_rel_ratio"] for r in valid]
            out.append({"dataset": ds, "method": m, "goals": len(sub), "reachable": len(reach),
                        "valid_trees": len(valid), "optimal_trees": sum(g == 0 for g in gaps),
                        "longer_trees": sum(g > 0 for g in gaps),
                        "invalid_trees": sum(r[f"{m}_units"] is not None and not r[f"{m}_valid"] for r in reach),
                        "no_tree": sum(r[f"{m}_units"] is None for r in reach),
                        "mean_extra_units": round(statistics.mean(gaps), 2) if gaps else None,
                        "median_extra_units": statistics.median(gaps) if gaps else None,
                        "max_extra_units": max(gaps) if gaps else None,
                        "median_rel_ratio": round(statistics.median(ratios), 4) if ratios else None,
                        "max_rel_ratio": round(max(ratios), 4) if ratios else None})
    return out


def facts(names) -> list[dict]:
    out = []
    for ds in names:
        ws = dataset(ds)
        out.append({"dataset": ds, "units": ws.foon.n_units, "objects": ws.foon.n_objects,
                    "kitchen": len(ws.kitchen), "identity": ws.foon.identity, "semantics": ws.semantics.value,
                    "goals": len(goals_of(ws))})
    return out


def plot(plt, rows, table):
    from matplotlib.ticker import MaxNLocator

    names = [d for d in DATASETS if any(r["dataset"] == d for r in rows)]
    fig, axes = plt.subplots(2, len(names), figsize=(4.6 * len(names), 7.4), squeeze=False)
    for col, ds in enumerate(names):
        sub = [r for r in rows if r["dataset"] == ds]
        summ = {s["method"]: s for s in table if s["dataset"] == ds}
        ax = axes[0][col]
        for i, m in enumerate(HEURISTICS):
            gaps = [r[f"{m}_gap_units"] for r in sub if r[f"{m}_gap_units"] is not None]
            counts: dict[int, int] = {}
            for g in gaps:
                counts[g] = counts.get(g, 0) + 1
            # one dot per goal, stacked sideways where several goals share a gap
            xs, ys = [], []
            for g, c in counts.items():
                for k in range(c):
                    xs.append(i + (k - (c - 1) / 2) * min(0.6 / max(c, 1), 0.05))
                    ys.append(g)
            ax.scatter(xs, ys, s=9, color=COLOURS[m], alpha=0.8, linewidths=0)
            if gaps:
                ax.plot([i - 0.3, i + 0.3], [statistics.mean(gaps)] * 2, color="k", lw=1.2)
            s = summ[m]
            ax.annotate(f"n={s['valid_trees']}\nof {s['reachable']}", (i, 1.0), xycoords=("data", "axes fraction"),
                        ha="center", va="bottom", fontsize=7)
        ax.set_xticks(range(len(HEURISTICS)), [METHOD_NAMES[m] for m in HEURISTICS])
        ax.set_xlim(-0.6, len(HEURISTICS) - 0.4)
        ax.set_ylabel("extra units over the proved fewest")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))        # units and goals are counted
        ax.set_title(f"{ds} ({sub[0]['semantics']} semantics)\nHow much longer than the optimum? "
                     "(valid trees only)", pad=26)
        ax = axes[1][col]
        parts = (("optimal_trees", "optimal", 1.0), ("longer_trees", "runs, longer", 0.55),
                 ("invalid_trees", "cannot run (left out above)", 0.0), ("no_tree", "no tree", None))
        for i, m in enumerate(HEURISTICS):
            bottom = 0
            for key, _, alpha in parts:
                v = summ[m][key]
                if not v:
                    continue
                if alpha is None:
                    ax.bar(i, v, 0.6, bottom=bottom, color="white", edgecolor="#999999", hatch="..")
                elif alpha == 0.0:
                    ax.bar(i, v, 0.6, bottom=bottom, color="white", edgecolor=COLOURS[m], hatch="xx")
                else:
                    ax.bar(i, v, 0.6, bottom=bottom, color=COLOURS[m], alpha=alpha, edgecolor="white")
                ax.text(i, bottom + v / 2, str(v), ha="center", va="center", fontsize=7,
                        bbox=dict(facecolor="white", edgecolor="none", pad=0.8, alpha=0.85 if alpha != 1.0 else 0))
                bottom += v
        reach = summ[HEURISTICS[0]]["reachable"]
        ax.set_xticks(range(len(HEURISTICS)), [METHOD_NAMES[m] for m in HEURISTICS])
        ax.set_ylabel(f"reachable goals ({reach} of {summ[HEURISTICS[0]]['goals']})")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title("What does each heuristic return?")
    from matplotlib.patches import Patch
    handles = [Patch(color="#555555"), Patch(color="#555555", alpha=0.55),
               Patch(facecolor="white", edgecolor="#555555", hatch="xx"),
               Patch(facecolor="white", edgecolor="#999999", hatch=".."),
               plt.Line2D([], [], color="k", lw=1.2), plt.Line2D([], [], marker="o", ls="", color="#555555", ms=4)]
    labels = ["optimal tree (bottom: solid)", "valid, longer than optimal (light)",
              "tree that cannot run (hatched)", "no tree returned", "mean extra units", "one goal"]
    # one data set is a narrow figure: the legend and the title wrap instead of widening it
    wide = len(names) > 1
    legend_outside(fig, handles, labels, ncol=6 if wide else 2, y=0.0)
    fig.suptitle("Optimality gaps of the paper's heuristics against the ILP's proved optimum"
                 + (" " if wide else "\n") + "(bar colour = method)", y=1.0)
    fig.tight_layout(rect=(0, 0.03 if wide else 0.0, 1, 0.98 if wide else 1.0))
    return fig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--datasets", nargs="+", default=list(DATASETS), choices=DATASETS)
    ap.add_argument("--max-goals", type=int, help="only the first N goals of each data set (trial runs)")
    add_out_argument(ap)
    add_grid_arguments(ap)
    args = ap.parse_args(argv)
    run = start("gaps", args, argv)
    for ds in args.datasets:
        run.data(dataset(ds))
    tasks = [{"dataset": ds, "index": i} for ds in args.datasets
             for i in range(len(goals_of(dataset(ds))))[: args.max_goals]]
    rows = run_grid(tasks, run_task, run.out / "gaps.csv", columns=COLUMNS, workers=args.workers,
                    dask=args.dask, scheduler=args.scheduler, fresh=args.fresh)
    run.output("gaps.csv")
    table = summary(rows)
    fact_rows = facts(args.datasets)
    for f in fact_rows:
        f["reachable_goals"] = sum(r["opt_units"] is not None for r in rows if r["dataset"] == f["dataset"])
    md = ["# Optimality gaps of the heuristics (valid trees only)", "", provenance(run), "",
          "Every goal's fewest units and highest reliability are proved by the ILP; a heuristic's tree counts "
          "only when the validator accepts it under the data set's semantics. `extra units` = units - fewest; "
          "`rel_ratio` = best reliability / the tree's (1 = most reliable). foon-111 uses course-2021-10's "
          "motion rates (motions it lacks get its lowest rate).", "", "## Data sets", ""]
    md += markdown_table(fact_rows, ["dataset", "units", "objects", "kitchen", "identity", "semantics", "goals",
                                     "reachable_goals"])
    md += ["", "## Gaps", ""] + markdown_table(table, SUMMARY) + [""]
    run.write("gaps.md", "\n".join(md) + "\n")
    run.figure(plot(pyplot(), rows, table), "gaps.png")
    run.finish(datasets={f["dataset"]: {k: f[k] for k in ("units", "kitchen", "goals", "reachable_goals")}
                         for f in fact_rows})
    print(markdown(table, SUMMARY, "summary"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
