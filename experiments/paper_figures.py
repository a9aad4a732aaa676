"""The paper's Fig. 5 (tree sizes) and Fig. 6 (times) beside ours, with the ILP and validity.

    python experiments/paper_figures.py [--repeat 100]

Writes results/paper_figures.{csv,md} and results/paper_fig5.png, results/paper_fig6.png.
"""
from __future__ import annotations

import argparse
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from _common import course, markdown, save_figure, write  # noqa: E402
from foon_opt import retrieve  # noqa: E402
from foon_opt.grid import rows_to_csv  # noqa: E402

PAPER_SIZES = {"greek salad": (28, 35, 31), "ice": (1, 1, 1), "macaroni": (7, 7, 8),
               "sweet potato": (3, 3, 3), "whipped cream": (10, 10, 15)}
PAPER_MS = {"greek salad": (8.075, 7.864, 7.998), "ice": (1.001, 1.002, 0.999),
            "macaroni": (1.912, 2.999, 2.009), "sweet potato": (0.0, 1.050, 0.0),
            "whipped cream": (2.003, 2.999, 4.043)}
METHODS = ("iddfs", "h1", "h2")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=100)
    args = ap.parse_args(argv)
    ctx, goals = course()
    rows = []
    for n, goal in enumerate([g for g in goals if g.label in PAPER_SIZES], 1):
        gid = ctx.foon.object_id[goal]
        ilp = retrieve(ctx, gid, "ilp")
        ilp_ms = statistics.median(retrieve(ctx, gid, "ilp").seconds for _ in range(5)) * 1e3
        for i, m in enumerate(METHODS):
            res = retrieve(ctx, gid, m)
            ms = statistics.median(retrieve(ctx, gid, m).seconds for _ in range(args.repeat)) * 1e3
            rows.append({"goal": goal.label, "method": m, "paper_units": PAPER_SIZES[goal.label][i],
                         "our_units": res.n_units, "match": res.n_units == PAPER_SIZES[goal.label][i],
                         "runs_course": res.validity["course"].valid, "runs_strict": res.validity["strict"].valid,
                         "paper_ms": PAPER_MS[goal.label][i], "our_ms": round(ms, 4),
                         "ilp_units": ilp.n_units if ilp.status.has_tree else None, "ilp_status": ilp.status.value,
                         "ilp_ms": round(ilp_ms, 3)})
        print(f"[{n}/5] {goal.label}", file=sys.stderr)
    cols = list(rows[0])
    write("paper_figures.csv", rows_to_csv(rows))
    write("paper_figures.md", markdown(rows, cols, "Fig. 5 and Fig. 6 of the paper beside foon_opt (course-2021-10)"))

    labels = list(PAPER_SIZES)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    width = 0.13
    for ax, key, title in ((axes[0], "paper_units", "paper (Fig. 5)"), (axes[1], "our_units", "foon_opt")):
        for i, m in enumerate(METHODS):
            vals = [next(r[key] for r in rows if r["goal"] == g and r["method"] == m) for g in labels]
            xs = [x + (i - 1.5) * width for x in range(len(labels))]
            ax.bar(xs, vals, width, label=m)
            if key == "our_units":   # mark trees the validator rejects under the course semantics
                for x, g, v in zip(xs, labels, vals):
                    if not next(r["runs_course"] for r in rows if r["goal"] == g and r["method"] == m):
                        ax.text(x, v + 0.4, "x", ha="center", color="red", fontsize=11, fontweight="bold")
        if key == "our_units":
            ilp = [next((r["ilp_units"] or 0) for r in rows if r["goal"] == g) for g in labels]
            ax.bar([x + 1.5 * width for x in range(len(labels))], ilp, width, label="ilp (proven fewest)", hatch="//")
            for x, g in enumerate(labels):
                if next(r["ilp_status"] for r in rows if r["goal"] == g) == "unreachable":
                    ax.text(x + 1.5 * width, 0.5, "proved\nunreachable", ha="center", fontsize=7, rotation=90)
            title += " (red x: the tree cannot run)"
        ax.set_xticks(range(len(labels)), labels, rotation=20)
        ax.set_ylabel("functional units")
        ax.set_title(title)
        ax.legend(fontsize=8)
    save_figure(fig, "paper_fig5.png")
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, m in enumerate(METHODS):
        ax.plot(labels, [next(r["paper_ms"] or 1e-3 for r in rows if r["goal"] == g and r["method"] == m) for g in labels],
                "o--", label=f"paper {m}")
        ax.plot(labels, [next(r["our_ms"] for r in rows if r["goal"] == g and r["method"] == m) for g in labels],
                "s-", label=f"foon_opt {m}")
    ax.set_yscale("log")
    ax.set_ylabel("ms per tree (median)")
    ax.set_title("Fig. 6: retrieval time (paper's 0 ms plotted at 0.001)")
    ax.legend(fontsize=7, ncol=2)
    save_figure(fig, "paper_fig6.png")
    print(markdown(rows, ["goal", "method", "paper_units", "our_units", "runs_course", "runs_strict", "our_ms",
                          "ilp_units"], "summary"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
