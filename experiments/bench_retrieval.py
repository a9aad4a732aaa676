"""Speed of the paper's retrievers on course-2021-10: median per goal after one load.

Each method runs on the 25 goals, ``--repeat`` times each; the median search time is reported,
beside a baseline run in the same process: the same algorithms written as the course programs
write them (the kitchen checked by a linear scan of its list, visited lists instead of sets),
so the ratio shows what integer ids and hash sets buy.

    python experiments/bench_retrieval.py [--repeat 200]

Writes experiments/results/retrieval.csv and retrieval.md.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from foon_opt import Context, read_foon, read_goals, read_kitchen, read_profile, read_utensils, retrieve
from foon_opt.defaults import shared_dir
from foon_opt.io.files import write_atomic

METHODS = ["iddfs", "iddfs-full", "h1", "h2"]


def baseline(ctx: Context, goal: int, method: str) -> int:
    """The course programs' style: linear kitchen scans and list membership."""
    foon = ctx.foon
    kitchen = [o.to_dict() for o in ctx.kitchen]

    def in_kitchen(o) -> bool:
        if ctx.compiled.free[o]:
            return True
        obj = foon.objects[o]
        for item in kitchen:
            if (item["label"] == obj.label and sorted(item["states"]) == list(obj.states)
                    and sorted(item["ingredients"]) == list(obj.ingredients) and item["container"] == obj.container):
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
    ap.add_argument("--repeat", type=int, default=200)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results"))
    args = ap.parse_args(argv)
    d = shared_dir() / "foon" / "course-2021-10"
    t0 = time.perf_counter()
    foon = read_foon(d / "FOON.txt", warn=lambda m: None)
    load = time.perf_counter() - t0
    ctx = Context(foon, frozenset(read_kitchen(d / "kitchen.json")), read_profile(d / "motion.txt"), "course",
                  read_utensils(d / "utensils.txt")).prepare()
    goals = read_goals(d / "goal_nodes.json")
    rows = []
    for n, g in enumerate(goals, 1):
        gid = foon.object_id[g]
        for m in METHODS:
            res = retrieve(ctx, gid, m)
            ours = statistics.median(retrieve(ctx, gid, m).seconds for _ in range(args.repeat))
            base = None
            if m != "iddfs-full" and res.status.has_tree:
                base = median_seconds(lambda: baseline(ctx, gid, m), max(args.repeat // 10, 5))
            rows.append({"goal": g.label, "method": m, "status": res.status.value, "units": res.n_units,
                         "valid_course": res.validity["course"].valid, "valid_strict": res.validity["strict"].valid,
                         "median_ms": round(ours * 1e3, 4),
                         "baseline_ms": round(base * 1e3, 4) if base else "",
                         "speedup": round(base / ours, 1) if base else ""})
        print(f"[{n}/{len(goals)}] {g.label}", file=sys.stderr)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    header = list(rows[0])
    lines = [",".join(header)] + [",".join(str(r[h]) for h in header) for r in rows]
    write_atomic(out / "retrieval.csv", "\n".join(lines) + "\n")
    md = [f"# Retrieval speed on course-2021-10 (median of {args.repeat} runs after one load; load {load:.3f} s)",
          "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(str(r[h]) for h in header) + " |" for r in rows]
    write_atomic(out / "retrieval.md", "\n".join(md) + "\n")
    gs = {r["method"]: r["median_ms"] for r in rows if r["goal"] == "greek salad"}
    print("greek salad median ms:", gs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
