"""Scaling on synthetic FOONs, 1e3 to 1e5 units (1e6 on request): preparation and query times, gap at a time limit.

Two seeded variants (``foon_opt.lab.synthetic``): ``foon_like`` (shaped like real FOON: most
objects have one producer, container states cycle) and ``uniform`` (hard: fan-in 1-5, 1-4
producers per object). Each grid task is one (variant, size, seed) instance: generate it,
index it (Context, the goal-independent planning problem), forward reachability, and solve
``--goals`` goals (evenly spread over the instance's goals) for fewest units under
``--time-limit`` seconds each; a query's time is the wall time of the whole ``retrieve`` call.

    python experiments/scaling.py [--sizes 1e3 1e4 1e5] [--time-limit 10] [--goals 5] [--seeds 1]
                                  [--out DIR] [--workers 1] [--dask]

``--sizes 1e3 1e4 1e5 1e6`` adds the 1e6 rows (minutes per instance; the uniform 1e6
instance needs several GB). Results (written as they go, resumable within one --out folder;
the resume key is the whole task, every option above included): scaling.csv, scaling.md,
scaling.png, scaling.run.json.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

from _common import (STATUS_COLOURS, add_grid_arguments, add_out_argument, markdown, pick_goals, provenance, pyplot,
                     start)
from foon_opt import Context, Status, retrieve
from foon_opt.lab.grid import run_grid
from foon_opt.lab.synthetic import foon_like, random_profile, uniform
from foon_opt.planning.bounds import forward_reachable

VARIANTS = {"foon_like": foon_like, "uniform": uniform}
VARIANT_COLOURS = {"foon_like": "#1f77b4", "uniform": "#d62728"}
COLUMNS = ["variant", "units", "seed", "goals", "time_limit_s", "objective", "objects", "generate_s", "index_s",
           "problem_s", "reach_s", "optimal", "time_limit", "time_limit_no_tree", "unreachable", "other",
           "all_valid", "time_limit_with_bound", "relevant_units_median", "query_median_s", "query_max_s",
           "query_times_s", "max_gap"]


def run_task(task: dict) -> dict:
    t0 = time.perf_counter()
    syn = VARIANTS[task["variant"]](task["units"], task["seed"])
    t_gen = time.perf_counter() - t0
    t0 = time.perf_counter()
    ctx = Context(syn.foon, syn.kitchen, random_profile(syn.foon, task["seed"]), "strict").prepare()
    t_index = time.perf_counter() - t0
    goals = pick_goals(syn.goals, task["goals"])
    t0 = time.perf_counter()
    problem = ctx.problem(ctx.foon.object_id[goals[0]])
    t_problem = time.perf_counter() - t0
    t0 = time.perf_counter()
    forward_reachable(problem)
    t_reach = time.perf_counter() - t0
    results, walls = [], []
    for g in goals:
        t0 = time.perf_counter()
        results.append(retrieve(ctx, ctx.foon.object_id[g], "ilp", objective=task["objective"],
                                time_limit=task["time_limit_s"]))
        walls.append(time.perf_counter() - t0)
    st = [r.status for r in results]
    limited = [r for r in results if r.status is Status.TIME_LIMIT]
    gaps = [r.stats["gap"] for r in limited if r.stats.get("gap") is not None]
    known = (Status.OPTIMAL, Status.TIME_LIMIT, Status.TIME_LIMIT_NO_TREE, Status.UNREACHABLE)
    return {"variant": task["variant"], "units": task["units"], "seed": task["seed"], "goals": len(results),
            "time_limit_s": task["time_limit_s"], "objective": task["objective"], "objects": ctx.foon.n_objects,
            "generate_s": round(t_gen, 3), "index_s": round(t_index, 3), "problem_s": round(t_problem, 3),
            "reach_s": round(t_reach, 4), "optimal": st.count(Status.OPTIMAL),
            "time_limit": st.count(Status.TIME_LIMIT),
            "time_limit_no_tree": st.count(Status.TIME_LIMIT_NO_TREE), "unreachable": st.count(Status.UNREACHABLE),
            "other": sum(s not in known for s in st),
            "all_valid": all(r.valid for r in results if r.status.has_tree),
            "time_limit_with_bound": sum(r.stats.get("best_bound") is not None and r.stats.get("gap") is not None
                                         for r in limited),
            "relevant_units_median": statistics.median(r.stats.get("units_in_model") or 0 for r in results),
            "query_median_s": round(statistics.median(walls), 4), "query_max_s": round(max(walls), 4),
            "query_times_s": " ".join(f"{w:.3f}" for w in walls),
            "max_gap": round(max(gaps), 4) if gaps else None}


def plot(plt, rows, variants, limit):
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.3))
    phases = (("generate_s", "generate", ":", "s"), ("index_s", "Context (index)", "--", "^"),
              ("problem_s", "planning problem", "-.", "D"), ("reach_s", "forward reachability", "-", "o"))
    for ax, v in zip(axes[:2], ("foon_like", "uniform")):
        sub = sorted((r for r in rows if r["variant"] == v), key=lambda r: r["units"])
        if not sub:
            ax.text(0.5, 0.5, f"{v}: not run (--variants)", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        for col, name, style, marker in phases:
            xs = sorted({r["units"] for r in sub})
            ys = [statistics.median(max(r[col], 1e-4) for r in sub if r["units"] == x) for x in xs]
            ax.plot(xs, ys, style, marker=marker, color=VARIANT_COLOURS[v], label=name, ms=4)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("units in the FOON")
        ax.set_ylabel("seconds (once per instance)")
        ax.set_title(f"{v}: preparing an instance")
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), ncol=2, frameon=False)
    ax = axes[2]
    for v in variants:
        sub = sorted((r for r in rows if r["variant"] == v), key=lambda r: r["units"])
        xs = sorted({r["units"] for r in sub})
        med = [statistics.median(r["query_median_s"] for r in sub if r["units"] == x) for x in xs]
        mx = [max(r["query_max_s"] for r in sub if r["units"] == x) for x in xs]
        ax.plot(xs, med, "-o", color=VARIANT_COLOURS[v], ms=4, label=f"{v}: median query")
        ax.plot(xs, mx, ":", marker="v", color=VARIANT_COLOURS[v], ms=4, label=f"{v}: slowest query")
        for x in xs:
            here = [r for r in sub if r["units"] == x]
            n = sum(r["goals"] for r in here)
            hits = sum(r["time_limit"] + r["time_limit_no_tree"] for r in here)
            y = max(r["query_max_s"] for r in here)
            if hits:
                ax.scatter([x], [y], s=110, facecolors="none", edgecolors=STATUS_COLOURS["time_limit"], lw=1.5,
                           zorder=5)
            ax.annotate(f"{hits}/{n} hit\nthe limit" if hits else f"{n}/{n} proved", (x, y), textcoords="offset points",
                        xytext=(0, 9), ha="center", fontsize=6.5, color=VARIANT_COLOURS[v])
    ax.axhline(limit, color="k", lw=0.8, ls="--")
    ax.annotate(f"time limit {limit:g} s", (0.98, limit), xycoords=("axes fraction", "data"), xytext=(0, -10),
                textcoords="offset points", fontsize=7, ha="right")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(top=limit * 10)               # room for the labels above the slowest queries
    ax.margins(x=0.12)
    ax.set_xlabel("units in the FOON")
    ax.set_ylabel("seconds per query (whole retrieve call)")
    ax.set_title("How long does a fewest-units query take?")
    ax.scatter([], [], s=80, facecolors="none", edgecolors=STATUS_COLOURS["time_limit"], label="time-limit hits")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), ncol=2, frameon=False)
    fig.suptitle("Scaling on synthetic FOONs (strict semantics; one instance per size and seed)", y=1.02)
    fig.tight_layout()
    return fig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", type=float, default=[1e3, 1e4, 1e5],
                    help="units per instance (default 1e3 1e4 1e5; add 1e6 for the largest, slow)")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--seeds", type=int, default=1, help="instances per size (seeds 0..N-1)")
    ap.add_argument("--goals", type=int, default=5, help="goals queried per instance")
    ap.add_argument("--time-limit", type=float, default=10.0, help="seconds per query")
    ap.add_argument("--objective", default="units", choices=["units", "reliability"])
    add_out_argument(ap)
    add_grid_arguments(ap, workers=1)
    args = ap.parse_args(argv)
    run = start("scaling", args, argv, needs_shared=False)     # synthetic data only
    tasks = [{"variant": v, "units": int(n), "seed": s, "goals": args.goals, "time_limit_s": args.time_limit,
              "objective": args.objective}
             for v in args.variants for n in args.sizes for s in range(args.seeds)]
    tasks.sort(key=lambda t: -t["units"])    # largest first: the long tasks do not start last
    rows = run_grid(tasks, run_task, run.out / "scaling.csv", columns=COLUMNS, workers=args.workers,
                    dask=args.dask, scheduler=args.scheduler, fresh=args.fresh,
                    order_by=lambda r: (r["variant"], r["units"], r["seed"]))
    run.output("scaling.csv")
    cols = [c for c in COLUMNS if c not in ("time_limit_s", "objective", "query_times_s")]
    notes = [provenance(run), "",
             f"Objective `{args.objective}`, strict semantics, random rates per motion; {args.goals} goals per "
             f"instance, time limit {args.time_limit:g} s per query (the whole `retrieve` call: problem, bounds, "
             f"model, solves). {args.workers} worker process(es). Query times per goal are in scaling.csv "
             "(`query_times_s`). `time_limit_with_bound`: time-limit results that carry a best bound and a gap."]
    run.write("scaling.md", markdown(rows, cols, "Scaling on synthetic FOONs", notes))
    run.figure(plot(pyplot(), rows, args.variants, args.time_limit), "scaling.png")
    run.finish(instances=len(rows))
    print(markdown(rows, cols, "summary"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
