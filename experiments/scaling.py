"""Scaling on synthetic FOONs, 1e3 to 1e6 units: load, prune and solve times, gap at a time limit.

Two seeded variants (``foon_opt.synthetic``): ``foon_like`` (shaped like real FOON: most objects
have one producer, container states cycle) and ``uniform`` (hard: fan-in 1-5, 1-4 producers per
object). Each grid task is one (variant, size, seed) instance: generate it, index it, and solve
``--goals`` goals for fewest units under ``--time-limit`` seconds each.

    python experiments/scaling.py [--sizes 1e3 1e4 1e5 1e6] [--time-limit 10] [--workers 2] [--dask]

Results (written as they go, resumable): results/scaling.csv, scaling.md, scaling.png.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

from _common import RESULTS, markdown, save_figure, write  # noqa: E402
from foon_opt import Context, Status, retrieve  # noqa: E402
from foon_opt.grid import run_grid  # noqa: E402
from foon_opt.retrieval.explain import forward_reachable  # noqa: E402
from foon_opt.synthetic import foon_like, random_profile, uniform  # noqa: E402

VARIANTS = {"foon_like": foon_like, "uniform": uniform}


def run_task(task: dict) -> dict:
    t0 = time.perf_counter()
    syn = VARIANTS[task["variant"]](task["size"], task["seed"])
    t_gen = time.perf_counter() - t0
    t0 = time.perf_counter()
    ctx = Context(syn.foon, syn.kitchen, random_profile(syn.foon, task["seed"]), "strict").prepare()
    t_index = time.perf_counter() - t0
    t0 = time.perf_counter()
    forward_reachable(ctx)
    t_reach = time.perf_counter() - t0
    results = [retrieve(ctx, ctx.foon.object_id[g], "ilp", time_limit=task["time_limit"])
               for g in syn.goals[: task["goals"]]]
    solve = [r.seconds for r in results]
    gaps = [r.stats.get("gap") for r in results if r.status is Status.TIME_LIMIT and r.stats.get("gap") is not None]
    return {"key": task["key"], "variant": task["variant"], "units": task["size"], "seed": task["seed"],
            "objects": ctx.foon.n_objects, "generate_s": round(t_gen, 3), "index_s": round(t_index, 3),
            "reach_s": round(t_reach, 3), "goals": len(results),
            "optimal": sum(r.status is Status.OPTIMAL for r in results),
            "time_limit": sum(r.status in (Status.TIME_LIMIT, Status.TIME_LIMIT_NO_TREE) for r in results),
            "unreachable": sum(r.status is Status.UNREACHABLE for r in results),
            "all_valid": all(r.valid for r in results if r.status.has_tree),
            "relevant_units_median": statistics.median(r.stats.get("units_in_model") or 0 for r in results),
            "solve_median_s": round(statistics.median(solve), 4), "solve_max_s": round(max(solve), 4),
            "max_gap": round(max(gaps), 4) if gaps else None}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", type=float, default=[1e3, 1e4, 1e5, 1e6])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--goals", type=int, default=5)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dask", action="store_true")
    ap.add_argument("--scheduler")
    ap.add_argument("--fresh", action="store_true")
    args = ap.parse_args(argv)
    out = RESULTS / "scaling.csv"
    if args.fresh:
        out.with_suffix(".jsonl").unlink(missing_ok=True)
    tasks = [{"key": f"{v}/{int(n)}/{s}", "variant": v, "size": int(n), "seed": s, "goals": args.goals,
              "time_limit": args.time_limit}
             for v in args.variants for n in args.sizes for s in range(args.seeds)]
    # Largest first, so the long tasks do not start last on a 2-core machine.
    tasks.sort(key=lambda t: -t["size"])
    rows = run_grid(tasks, run_task, out, workers=args.workers, dask=args.dask, scheduler=args.scheduler,
                    order_by=lambda r: (r["variant"], r["units"], r["seed"]))
    cols = ["variant", "units", "seed", "objects", "generate_s", "index_s", "reach_s", "goals", "optimal",
            "time_limit", "unreachable", "all_valid", "relevant_units_median", "solve_median_s", "solve_max_s",
            "max_gap"]
    write("scaling.md", markdown(rows, cols, f"Scaling on synthetic FOONs (fewest units, strict, "
                                             f"time limit {args.time_limit:g} s per goal)"))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for v in args.variants:
        sub = [r for r in rows if r["variant"] == v]
        for col, style in (("generate_s", ":"), ("index_s", "--"), ("reach_s", "-."), ("solve_median_s", "-")):
            ax.plot([r["units"] for r in sub], [max(r[col], 1e-4) for r in sub], style, marker="o",
                    label=f"{v}: {col[:-2]}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("units in the FOON")
    ax.set_ylabel("seconds")
    ax.legend(fontsize=7)
    save_figure(fig, "scaling.png")
    print(markdown(rows, cols, "summary"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
