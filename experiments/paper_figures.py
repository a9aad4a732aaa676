"""The paper's Fig. 5 (tree sizes) and Fig. 6 (times) beside ours, with the ILP and validity.

    python experiments/paper_figures.py [--repeat 100] [--out DIR]

On course-2021-10 (course semantics, as the paper), the paper's 5 goals: every method's tree
size and whether the tree runs (course and strict semantics), the median search time over
``--repeat`` runs, and the ILP's proved fewest units. Writes paper_figures.csv, .md,
paper_fig5.png, paper_fig6.png and paper_figures.run.json into ``--out`` (default: a new folder under
experiments/runs/).
"""
from __future__ import annotations

import argparse
import statistics
import sys

from _common import COLOURS, COURSE, METHOD_NAMES, add_out_argument, dataset, log, markdown, provenance, pyplot, start
from foon_opt.lab.grid import rows_to_csv

PAPER_SIZES = {"greek salad": (28, 35, 31), "ice": (1, 1, 1), "macaroni": (7, 7, 8),
               "sweet potato": (3, 3, 3), "whipped cream": (10, 10, 15)}
PAPER_MS = {"greek salad": (8.075, 7.864, 7.998), "ice": (1.001, 1.002, 0.999),
            "macaroni": (1.912, 2.999, 2.009), "sweet potato": (0.0, 1.050, 0.0),
            "whipped cream": (2.003, 2.999, 4.043)}
METHODS = ("iddfs", "h1", "h2")
COLUMNS = ["goal", "method", "paper_units", "our_units", "match", "runs_course", "runs_strict", "paper_ms",
           "our_ms", "our_runs", "ilp_status", "ilp_units", "ilp_ms", "ilp_runs"]


def measure(repeat: int) -> list[dict]:
    ws = dataset(COURSE)
    ilp_runs = max(repeat // 20, 5)
    rows = []
    for n, label in enumerate(PAPER_SIZES, 1):
        goal = ws.goal(label)
        ilp = ws.retrieve(goal, "ilp")
        ilp_ms = statistics.median(ws.retrieve(goal, "ilp").seconds for _ in range(ilp_runs)) * 1e3
        for i, m in enumerate(METHODS):
            res = ws.retrieve(goal, m)
            ms = statistics.median(ws.retrieve(goal, m).seconds for _ in range(repeat)) * 1e3
            rows.append({"goal": label, "method": m, "paper_units": PAPER_SIZES[label][i],
                         "our_units": res.n_units, "match": res.n_units == PAPER_SIZES[label][i],
                         "runs_course": res.validity["course"].valid, "runs_strict": res.validity["strict"].valid,
                         "paper_ms": PAPER_MS[label][i], "our_ms": round(ms, 4), "our_runs": repeat,
                         "ilp_status": ilp.status.value, "ilp_units": ilp.n_units if ilp.status.has_tree else None,
                         "ilp_ms": round(ilp_ms, 3), "ilp_runs": ilp_runs})
        log(f"[{n}/{len(PAPER_SIZES)}] {label}")
    return rows


def get(rows, goal, method, key):
    return next(r[key] for r in rows if r["goal"] == goal and r["method"] == method)


def fig5(plt, rows):
    """Tree sizes per goal: ours filled, the paper's as hollow outlines, the ILP's proved fewest."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    goals = list(PAPER_SIZES)
    fig, ax = plt.subplots(figsize=(9, 4.2))
    width = 0.2
    for i, m in enumerate(METHODS + ("ilp",)):
        xs = [x + (i - 1.5) * width for x in range(len(goals))]
        for x, g in zip(xs, goals):
            if m == "ilp":
                units, status = get(rows, g, "iddfs", "ilp_units"), get(rows, g, "iddfs", "ilp_status")
                if units is None:
                    ax.text(x, 0.4, f"ILP: {status}\n(proved, no tree)", ha="center", va="bottom", fontsize=7,
                            rotation=90, color=COLOURS["ilp"])
                    continue
                ax.bar(x, units, width, color=COLOURS[m])
                continue
            ours, paper = get(rows, g, m, "our_units"), get(rows, g, m, "paper_units")
            runs = get(rows, g, m, "runs_course")
            ax.bar(x, ours, width, color=COLOURS[m], hatch=None if runs else "xx", edgecolor="white" if runs else "k",
                   linewidth=0.5)
            ax.bar(x, paper, width, fill=False, edgecolor="k", linewidth=1.2, linestyle="--")
            if not runs:
                ax.text(x, ours + 0.6, "✗", ha="center", color="#d62728", fontsize=11, fontweight="bold")
    ax.set_xticks(range(len(goals)), goals)
    ax.set_xlim(-0.6, len(goals) - 0.35)
    ax.set_ylabel("functional units in the tree")
    matched = sum(r["match"] for r in rows)
    ax.set_title(f"Fig. 5 reproduced: tree size per goal, {matched} of {len(rows)} paper sizes matched\n"
                 "(course-2021-10, course semantics)")
    handles = [Patch(color=COLOURS[m]) for m in METHODS + ("ilp",)]
    labels = [f"{METHOD_NAMES[m]} (ours)" for m in METHODS] + ["ILP: proved fewest units"]
    handles += [Patch(fill=False, edgecolor="k", linestyle="--", linewidth=1.2),
                Patch(facecolor="#bbbbbb", hatch="xx", edgecolor="k"),
                Line2D([], [], marker="$✗$", color="#d62728", linestyle="", markersize=9)]
    labels += ["paper's Fig. 5 (dashed outline)", "✗ hatched: the tree cannot run\n(validator, course semantics)"]
    fig.legend(handles[:-1], labels, loc="upper left", bbox_to_anchor=(1.0, 0.9), frameon=False)
    strict_only = [f"{r['goal']} {METHOD_NAMES[r['method']]}" for r in rows if r["runs_course"] and not r["runs_strict"]]
    if strict_only:
        fig.text(0.01, -0.03, "Run under course semantics only, not strict: " + ", ".join(strict_only) + ".",
                 fontsize=7, ha="left")
    fig.tight_layout()
    return fig


def fig6(plt, rows, repeat):
    """Search time per goal and method: the paper's as reported, ours as the median."""
    from matplotlib.patches import Patch

    goals = list(PAPER_SIZES)
    fig, ax = plt.subplots(figsize=(9, 4.2))
    width = 0.13
    floor = 1e-3
    for i, m in enumerate(METHODS):
        for j, (key, filled) in enumerate((("paper_ms", False), ("our_ms", True))):
            off = (2 * i + j - 2.5) * width
            for x, g in enumerate(goals):
                v = get(rows, g, m, key)
                if not filled and v == 0:
                    ax.annotate("reported\nas 0", (x + off, floor * 1.15), ha="center", va="bottom", fontsize=6,
                                color=COLOURS[m], rotation=90)
                    continue
                ax.bar(x + off, v - floor, width, bottom=floor, color=COLOURS[m] if filled else "none",
                       edgecolor=COLOURS[m], linewidth=1.3, linestyle="-" if filled else "--")
    ax.set_yscale("log")
    ax.set_ylim(floor, 30)
    ax.set_xticks(range(len(goals)), goals)
    ax.set_ylabel("milliseconds per tree (log scale)")
    ax.set_title("Fig. 6 beside ours: search time per goal (course-2021-10)")
    handles, labels = [], []
    for m in METHODS:
        handles += [Patch(facecolor="none", edgecolor=COLOURS[m], linestyle="--", linewidth=1.3),
                    Patch(color=COLOURS[m])]
        labels += [f"{METHOD_NAMES[m]}: paper (as reported)", f"{METHOD_NAMES[m]}: ours (median of {repeat})"]
    fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.0, 0.9), frameon=False)
    fig.text(0.01, -0.02, "The paper's clock ticks in about 1 ms steps; its 0 ms values are written "
             "'reported as 0', not drawn. Ours: search time only (Result.seconds), after one load.",
             fontsize=7, ha="left")
    fig.tight_layout()
    return fig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=100, help="timed runs per goal and method (default 100; the "
                    "ILP, slower, runs repeat/20 times, at least 5)")
    add_out_argument(ap)
    args = ap.parse_args(argv)
    run = start("paper_figures", args, argv)
    run.data(dataset(COURSE))
    rows = measure(args.repeat)
    run.write("paper_figures.csv", rows_to_csv(rows, COLUMNS))
    notes = [provenance(run), "",
             "course-2021-10, course semantics. `our_ms`: median search time of `our_runs` runs (Result.seconds); "
             "`paper_ms`: Fig. 6 as printed. `runs_course` / `runs_strict`: the validator's verdict on our tree. "
             "`ilp_units`: the proved fewest units (`ilp_status`)."]
    run.write("paper_figures.md", markdown(rows, COLUMNS, "Fig. 5 and Fig. 6 of the paper beside foon_opt", notes))
    plt = pyplot()
    run.figure(fig5(plt, rows), "paper_fig5.png")
    run.figure(fig6(plt, rows, args.repeat), "paper_fig6.png")
    matched = sum(r["match"] for r in rows)
    run.finish(fig5_matched=f"{matched}/{len(rows)}",
               our_ms={f"{r['goal']}/{r['method']}": r["our_ms"] for r in rows})
    print(markdown(rows, ["goal", "method", "paper_units", "our_units", "runs_course", "runs_strict", "paper_ms",
                          "our_ms", "ilp_units"], "summary"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
