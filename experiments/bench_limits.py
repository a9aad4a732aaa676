"""Time-limit adherence of the ILP: does a query return within its limit, with its bound and gap?

Over seeded synthetic instances, ``uniform`` (the hard random AND/OR graph; 1e4 units by
default) and, for contrast, ``foon_like`` (shaped like the real FOONs, same size), several
seeds and goals each, every query runs ``retrieve(ctx, goal, "ilp", time_limit=T,
ilp_backend=B)`` for each limit T and each backend B (``auto``, ``milp``, ``ihs``). The wall time measured is the whole ``retrieve`` call (model building, bounds, LP,
MIP solves, the validator). Checks:

- the query returns within ``T x 1.1 + 0.3`` seconds (issue 10's bound);
- every ``time_limit`` result carries its best bound and gap (``stats["best_bound"]``,
  ``stats["gap"]``); a ``time_limit_no_tree`` result at least its bound.

The goal-independent part of each instance (the Context and its planning problem, built once per
FOON and shared by all its queries) is built before the timed queries and reported apart, and
one untimed query on a small instance warms the solvers up first. Queries run one at a time in
one process (``--workers`` is not offered on purpose: parallel queries would time each other).
The machine's load average is recorded with every query: on a shared machine wall times are
noisy, so re-run this on a quiet machine before trusting a violation.

    python experiments/bench_limits.py [--limits 0.5 2 5] [--units 10000] [--seeds 0 1 2] [--goals 4]
                                       [--variants uniform foon_like] [--ilp-backends auto milp ihs]
                                       [--objectives units reliability ...]
                                       [--out DIR] [--fresh]

Writes limits.csv (one row per query; resumable within one --out folder), limits.md, limits.png
and bench_limits.run.json.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from functools import lru_cache

from _common import (STATUS_COLOURS, add_out_argument, legend_outside, log, markdown_table, pick_goals, provenance,
                     pyplot, start)
from foon_opt import Context, Status, retrieve
from foon_opt.lab.grid import run_grid
from foon_opt.lab.synthetic import foon_like, random_profile, uniform

VARIANTS = {"uniform": uniform, "foon_like": foon_like}
BACKENDS = ["auto", "milp", "ihs", "reach"]
SLACK, GRACE = 1.1, 0.3
COLUMNS = ["variant", "ilp_backend", "objective", "units", "seed", "goal_index", "goal", "limit_s", "status", "tree_units", "best_bound", "gap",
           "has_bound", "wall_s", "ilp_s", "build_s", "compile_s", "solve_s", "allowed_s", "within", "load_1min"]
SUMMARY = ["variant", "ilp_backend", "objective", "limit_s", "queries", "statuses", "median_wall_s", "max_wall_s", "allowed_s", "over",
           "time_limit", "time_limit_without_bound", "max_load_1min"]


def allowed(limit: float) -> float:
    return limit * SLACK + GRACE


@lru_cache(maxsize=2)
def instance(variant: str, units: int, seed: int):
    """(context, goals, preparation seconds): generated and indexed once per process."""
    t0 = time.perf_counter()
    syn = VARIANTS[variant](units, seed)
    ctx = Context(syn.foon, syn.kitchen, random_profile(syn.foon, seed), "strict").prepare()
    ctx.problem(ctx.foon.object_id[syn.goals[0]])       # the goal-independent planning problem, once
    return ctx, syn.goals, time.perf_counter() - t0


@lru_cache(maxsize=1)
def warm_up() -> None:
    ctx, goals, _ = instance("uniform", 300, 99)
    retrieve(ctx, ctx.foon.object_id[goals[-1]], "ilp", time_limit=1.0)


def run_query(task: dict) -> dict:
    warm_up()
    ctx, goals, _ = instance(task["variant"], task["units"], task["seed"])
    goal = pick_goals(goals, task["goals"])[task["goal_index"]]
    gid = ctx.foon.object_id[goal]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    t0 = time.perf_counter()
    res = retrieve(ctx, gid, "ilp", time_limit=task["limit_s"], ilp_backend=task.get("ilp_backend", "auto"),
                   objective=task.get("objective", "units"))
    wall = time.perf_counter() - t0
    st = res.stats
    bound, gap = st.get("best_bound"), st.get("gap")
    needs = {Status.TIME_LIMIT: (bound, gap), Status.TIME_LIMIT_NO_TREE: (bound,)}.get(res.status, ())
    return {"variant": task["variant"], "ilp_backend": task.get("ilp_backend", "auto"),
            "objective": task.get("objective", "units"), "units": task["units"], "seed": task["seed"],
            "goal_index": task["goal_index"], "goal": goal.label, "limit_s": task["limit_s"],
            "status": res.status.value, "tree_units": res.n_units if res.status.has_tree else None,
            "best_bound": bound, "gap": gap, "has_bound": all(v is not None for v in needs),
            "wall_s": round(wall, 4), "ilp_s": round(res.seconds, 4),
            **{k: round(res.timings[k], 4) if res.timings.get(k) is not None else None
               for k in ("build_s", "compile_s", "solve_s")},
            "allowed_s": round(allowed(task["limit_s"]), 3), "within": wall <= allowed(task["limit_s"]),
            "load_1min": round(load, 2) if load is not None else None}


def summarise(rows: list[dict]) -> list[dict]:
    out = []
    for v, b, o in dict.fromkeys((r["variant"], r["ilp_backend"], r["objective"]) for r in rows):
        for limit in sorted({r["limit_s"] for r in rows if r["variant"] == v}):
            sub = [r for r in rows if (r["variant"], r["ilp_backend"], r["objective"], r["limit_s"]) == (v, b, o, limit)]
            walls = [r["wall_s"] for r in sub]
            counts: dict[str, int] = {}
            for r in sub:
                counts[r["status"]] = counts.get(r["status"], 0) + 1
            limited = [r for r in sub if r["status"] in ("time_limit", "time_limit_no_tree")]
            loads = [r["load_1min"] for r in sub if r["load_1min"] is not None]
            out.append({"variant": f"{v} {sub[0]['units']:,}", "ilp_backend": b, "objective": o, "limit_s": limit, "queries": len(sub),
                        "statuses": ", ".join(f"{k} {n}" for k, n in sorted(counts.items())),
                        "median_wall_s": round(statistics.median(walls), 3), "max_wall_s": round(max(walls), 3),
                        "allowed_s": round(allowed(limit), 3), "over": sum(not r["within"] for r in sub),
                        "time_limit": len(limited),
                        "time_limit_without_bound": sum(not r["has_bound"] for r in limited),
                        "max_load_1min": max(loads) if loads else None})
    return out


def plot(plt, rows, limits):
    from matplotlib.lines import Line2D
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    variants = list(dict.fromkeys(r["variant"] for r in rows))
    fig, axes = plt.subplots(1, len(variants), figsize=(6.2 * len(variants), 4.4), squeeze=False)
    statuses = sorted({r["status"] for r in rows})
    for ax, v in zip(axes[0], variants):
        sub = [r for r in rows if r["variant"] == v]
        for i, limit in enumerate(limits):
            here = sorted((r for r in sub if r["limit_s"] == limit), key=lambda r: BACKENDS.index(r["ilp_backend"]))
            for k, r in enumerate(here):
                x = i + (k - (len(here) - 1) / 2) * min(0.6 / max(len(here), 1), 0.04)
                ax.scatter([x], [r["wall_s"]], s=16, color=STATUS_COLOURS.get(r["status"], "k"),
                           marker="o" if r["has_bound"] else "X", zorder=3, linewidths=0)
            ax.plot([i - 0.35, i + 0.35], [limit] * 2, color="#777777", lw=0.9, ls="--")
            ax.plot([i - 0.35, i + 0.35], [allowed(limit)] * 2, color="k", lw=1.2)
            over = sum(not r["within"] for r in here)
            top = max([r["wall_s"] for r in here] + [allowed(limit)])
            ax.annotate(f"n={len(here)}\n{over} over", (i, top), textcoords="offset points", xytext=(0, 6),
                        ha="center", fontsize=7, color="#d62728" if over else "k")
        ax.set_xticks(range(len(limits)), [f"{x:g} s" for x in limits])
        ax.set_xlim(-0.6, len(limits) - 0.4)
        ax.set_yscale("log")
        ax.set_ylim(top=max(allowed(max(limits)), max(r["wall_s"] for r in sub)) * 2.5)
        ax.yaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda y, _: f"{y:g}"))
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("time limit")
        ax.set_ylabel("wall time of the whole retrieve call (s)")
        ax.set_title(f"{v}, {sub[0]['units']:,} units: does each query keep its limit?")
    handles = [Line2D([], [], marker="o", ls="", color=STATUS_COLOURS.get(s, "k"), ms=5) for s in statuses]
    labels = [f"status {s}" for s in statuses]
    handles += [Line2D([], [], marker="X", ls="", color="#555555", ms=6),
                Line2D([], [], color="#777777", ls="--", lw=0.9), Line2D([], [], color="k", lw=1.2)]
    labels += ["time limit result without bound/gap", "the limit", f"allowed: limit x {SLACK} + {GRACE} s"]
    legend_outside(fig, handles, labels, ncol=3)
    loads = [r["load_1min"] for r in rows if r["load_1min"] is not None]
    used = [b for b in BACKENDS if any(r["ilp_backend"] == b for r in rows)]
    title = ("ILP time limits: wall time of every query against its allowed time (one dot per query; "
             f"left to right within a limit: {', '.join(used)})")
    if loads:
        title += (f"\n1-minute load average during the queries {min(loads):.1f} to {max(loads):.1f} on "
                  f"{os.cpu_count()} CPUs: on a loaded machine wall times are noisy")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limits", nargs="+", type=float, default=[0.5, 2.0, 5.0], help="seconds (default 0.5 2 5)")
    ap.add_argument("--units", type=int, default=10_000, help="units per instance (default 10000)")
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    ap.add_argument("--goals", type=int, default=4, help="goals per instance, evenly spread (default 4)")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--objectives", nargs="+", default=["units"], help="--objective values (default units)")
    ap.add_argument("--ilp-backends", nargs="+", default=list(BACKENDS), choices=BACKENDS,
                    help="the --method ilp algorithms, each query run by each (default: all)")
    ap.add_argument("--fresh", action="store_true", help="ignore the journal in --out instead of resuming")
    add_out_argument(ap)
    args = ap.parse_args(argv)
    limits = sorted(set(args.limits))
    run = start("bench_limits", args, argv, needs_shared=False)     # synthetic data only
    prep = {}
    for v in args.variants:
        for s in args.seeds:
            prep[f"{v}/{args.units}/{s}"] = round(instance(v, args.units, s)[2], 3)
            log(f"{v} {args.units} seed {s}: prepared in {prep[f'{v}/{args.units}/{s}']} s")
    tasks = [{"variant": v, "units": args.units, "seed": s, "goals": args.goals, "goal_index": g, "limit_s": t,
              "ilp_backend": b, "objective": o}
             for v in args.variants for s in args.seeds for g in range(args.goals) for t in limits
             for b in args.ilp_backends for o in args.objectives]
    rows = run_grid(tasks, run_query, run.out / "limits.csv", columns=COLUMNS, executor="serial", fresh=args.fresh)
    run.output("limits.csv")
    table = summarise(rows)
    over = sum(t["over"] for t in table)
    unbounded = sum(t["time_limit_without_bound"] for t in table)
    md = ["# Time limits: does every ILP query keep its limit, with its bound and gap?", "", provenance(run), "",
          f"Instances: {', '.join(args.variants)} at {args.units:,} units, seeds {', '.join(map(str, args.seeds))}, "
          f"{args.goals} goals each (evenly spread over the instance's goals), strict semantics, objectives "
          f"{', '.join(args.objectives)}, "
          f"each query by every `--ilp-backend` of {', '.join(args.ilp_backends)}. "
          f"Wall time = the whole `retrieve` call; allowed = limit x {SLACK} + {GRACE} s. The goal-independent "
          "planning problem of each instance is built once before its queries (seconds: "
          + ", ".join(f"{k} {v}" for k, v in prep.items()) + "). Queries run one at a time; `max_load_1min` is "
          "the machine's 1-minute load average seen during them.", "",
          f"**{over} of {len(rows)} queries over the allowed time; {unbounded} time-limit results without a bound "
          "or gap.**", ""]
    md += markdown_table(table, SUMMARY)
    slow = sorted(rows, key=lambda r: r["wall_s"] - r["allowed_s"], reverse=True)[:5]
    md += ["", "Closest to (or over) the allowed time:", ""]
    md += markdown_table(slow, ["variant", "ilp_backend", "objective", "seed", "goal", "limit_s", "status", "wall_s", "allowed_s", "build_s",
                                "compile_s", "solve_s", "gap", "load_1min"])
    run.write("limits.md", "\n".join(md) + "\n")
    run.figure(plot(pyplot(), rows, limits), "limits.png")
    run.finish(queries=len(rows), over=over, time_limit_without_bound=unbounded, preparation_s=prep)
    print("\n".join(markdown_table(table, SUMMARY)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
