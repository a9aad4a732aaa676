"""Speed of the paper's retrievers on course-2021-10: median per goal after one load.

Each method runs on the 25 goals, ``--repeat`` times each; the median search time is reported,
beside a baseline run in the same process: the same algorithms written as the course programs
write them (the kitchen checked by a linear scan of its list of dicts, visited lists instead of
sets), so the ratio shows what integer ids and hash sets buy. The baseline's tree size is
checked against ours (column ``baseline_units``).

    python experiments/bench_retrieval.py [--repeat 200] [--out DIR]

Writes retrieval.csv, retrieval.md and bench_retrieval.run.json into ``--out`` (default: a new folder under
experiments/runs/).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

from _common import COURSE, add_out_argument, dataset, log, markdown_table, provenance, start
from foon_opt.lab.grid import rows_to_csv

METHODS = ["iddfs", "iddfs-full", "h1", "h2"]
COLUMNS = ["goal", "method", "status", "units", "valid_course", "valid_strict", "median_ms", "runs",
           "baseline_units", "baseline_ms", "baseline_runs", "speedup"]


def course_style(ctx) -> dict:
    """The data as the course programs hold it: every object and kitchen item as a dict of
    fields (built once, outside the timed calls)."""
    return {"kitchen": [o.to_dict() for o in ctx.kitchen], "objects": [o.to_dict() for o in ctx.foon.objects]}


def baseline(ctx, goal: int, method: str, data: dict) -> int:
    """The course programs' style: linear kitchen scans over dicts and list membership."""
    foon = ctx.foon
    kitchen, objects = data["kitchen"], data["objects"]
    free = ctx.compiled.free

    def in_kitchen(o) -> bool:
        if free[o]:
            return True
        obj = objects[o]
        for item in kitchen:
            if (item["label"] == obj["label"] and sorted(item["states"]) == sorted(obj["states"])
                    and sorted(item["ingredients"]) == sorted(obj["ingredients"])
                    and item["container"] == obj["container"]):
                return True
        return False

    if method in ("h1", "h2"):
        score = ctx.neg_rates if method == "h1" else ctx.h2_counts
        queue, searched, tree = [goal], [], []
        while queue:
            o = queue.pop(0)
            if o in searched:
                continue
            searched.append(o)
            if not in_kitchen(o):
                cands = foon.producers[o]
                best = min(cands, key=lambda u: (score[u], cands.index(u)))
                if best in tree:
                    continue
                tree.append(best)
                queue.extend(n for n in ctx.needs[best] if n not in queue)
        return len(tree)
    depth = 1
    while True:
        fl, visited, tree = [], [], []

        def rec(o, d):
            if d == 0:
                fl.append(in_kitchen(o))
                return
            if o in visited:
                return
            visited.append(o)
            if in_kitchen(o):
                return
            u = foon.producers[o][0]
            if u in tree:
                return
            tree.append(u)
            for n in ctx.needs[u]:
                rec(n, d - 1)
        rec(goal, depth)
        if all(fl):
            return len(tree)
        depth += 1


def median_seconds(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200, help="timed runs per goal and method (default 200; "
                    "the slow baseline runs a tenth as often, at least 5)")
    add_out_argument(ap)
    args = ap.parse_args(argv)
    run = start("bench_retrieval", args, argv)
    dataset.cache_clear()
    t0 = time.perf_counter()
    ws = run.data(dataset(COURSE))
    load = time.perf_counter() - t0
    ctx = ws.context().prepare()
    goals = ws.all_goals()
    data = course_style(ctx)
    rows = []
    base_runs = max(args.repeat // 10, 5)
    for n, g in enumerate(goals, 1):
        gid = ws.goal_id(g)
        for m in METHODS:
            res = ws.retrieve(gid, m)
            ours = statistics.median(ws.retrieve(gid, m).seconds for _ in range(args.repeat))
            base = b_units = None
            if m != "iddfs-full" and res.status.has_tree:
                b_units = baseline(ctx, gid, m, data)
                base = median_seconds(lambda: baseline(ctx, gid, m, data), base_runs)
            rows.append({"goal": g.label, "method": m, "status": res.status.value, "units": res.n_units,
                         "valid_course": res.validity["course"].valid, "valid_strict": res.validity["strict"].valid,
                         "median_ms": round(ours * 1e3, 4), "runs": args.repeat, "baseline_units": b_units,
                         "baseline_ms": round(base * 1e3, 4) if base else None,
                         "baseline_runs": base_runs if base else None,
                         "speedup": round(base / ours, 1) if base else None})
        log(f"[{n}/{len(goals)}] {g.label}")
    mismatch = [f"{r['goal']}/{r['method']}" for r in rows
                if r["baseline_units"] is not None and r["baseline_units"] != r["units"]]
    run.write("retrieval.csv", rows_to_csv(rows, COLUMNS))
    speed = {m: statistics.median(r["speedup"] for r in rows if r["method"] == m and r["speedup"])
             for m in ("iddfs", "h1", "h2")}
    total = {m: sum(r["median_ms"] for r in rows if r["method"] == m) for m in METHODS}
    md = [f"# Retrieval speed on course-2021-10 (median of {args.repeat} runs after one load; load {load:.3f} s)",
          "", provenance(run), "",
          f"Totals over the {len(goals)} goals (sum of per-goal medians): "
          + ", ".join(f"{m} {total[m]:.3f} ms" for m in METHODS) + ". Median speed-up over the course-style "
          "baseline: " + ", ".join(f"{m} {speed[m]:.0f}x" for m in speed) + ". Baseline tree sizes equal ours: "
          + ("all" if not mismatch else f"NO ({', '.join(mismatch)})") + ".", ""]
    md += markdown_table(rows, COLUMNS)
    run.write("retrieval.md", "\n".join(md) + "\n")
    run.finish(total_ms=total, median_speedup=speed, baseline_mismatch=mismatch, load_s=round(load, 3))
    print("totals ms:", {m: round(v, 3) for m, v in total.items()}, "median speed-up:", speed)
    return 1 if mismatch else 0


if __name__ == "__main__":
    sys.exit(main())
