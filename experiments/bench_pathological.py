"""Pathological but valid FOONs: long chains, long cycles, FOON-shaped graphs (issue 14).

Every retriever and the validator (the tree in forward, reverse and shuffled file order) on
generated chains of 1e3, 1e4 and 1e5 units, on the same chains with a fork in the middle, on
cycles of the same sizes and on FOON-shaped
graphs (:func:`foon_opt.lab.synthetic.foon_like`); medians of ``--repeat`` runs, each as a
ratio to ``retrieve --method h2`` measured in the same run (the target: within 10x on the
100k-unit chain). Then the official writer (``export --format official``) on FOON-shaped
graphs of 12.5k to 50k units, in microseconds per unit (linear: flat). ``--million`` also runs
``foon-opt info`` and ``retrieve --method ilp`` on a 1e6-unit FOON-shaped file in a child
process, with its peak memory (targets 20 s and 1.5 GB, 30 s).

    python experiments/bench_pathological.py [--sizes 1000 10000 100000] [--repeat 3] [--out DIR]

Writes pathological.csv, pathological.md and bench_pathological.run.json to ``--out`` (default: a
new folder under experiments/runs/; experiments/results only when asked).
"""
from __future__ import annotations

import argparse
import csv
import io
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import add_out_argument, provenance, start
from foon_opt import Context, Foon, retrieve
from foon_opt.io.foonfile import format_tree
from foon_opt.lab.synthetic import foon_like
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode as O
from foon_opt.planning.limits import Limits
from foon_opt.profile import Profile
from foon_opt.validate import validate

METHODS = ["h2", "iddfs", "iddfs-full", "h1", "ilp"]
ORDERS = ["forward", "reverse", "shuffled"]
COLUMNS = ["case", "units", "method", "status", "tree_units", "median_s", "ratio_to_h2", "runs"]


def chain(n: int):
    """dough s0 (in the kitchen) -> knead -> dough s1 -> ... -> dough sn, the goal."""
    objs = [O.make("dough", [f"s{i}"]) for i in range(n + 1)]
    return [U((objs[i],), "knead", (objs[i + 1],)) for i in range(n)], frozenset(objs[:1]), objs[n]


def forked_chain(n: int):
    """The chain with a second way around two of its middle units (fold, then roll): the half
    after the fork has sole makers that never fire forward (the hitting-set backend was
    quadratic there, and HiGHS took 82 s at 10,000 units)."""
    units, kitchen, goal = chain(n)
    objs = [u.inputs[0] for u in units] + [goal]
    k = n // 2
    folded = O.make("dough", ["folded"])
    return units + [U((objs[k],), "fold", (folded,)), U((folded,), "roll", (objs[k + 2],))], kitchen, goal


def ring(n: int):
    """n units in a cycle with no way in, and one unit from the cycle to the goal: unreachable,
    though the paper's visited mark takes the cycle for a tree."""
    objs = [O.make("sauce", [f"s{i}"]) for i in range(n)]
    units = [U((objs[i],), "stir", (objs[(i + 1) % n],)) for i in range(n)]
    goal = O.make("dish", ["done"])
    return units + [U((objs[0],), "plate", (goal,))], frozenset([O.make("salt", ["dry"])]), goal


def median(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def bench_case(name: str, units, kitchen, goals, repeat: int, ilp_limit: float) -> list[dict]:
    """Every method on each goal (times summed over goals), then the validator on h2's tree."""
    foon = Foon.from_units(units)
    ctx = Context(foon, kitchen, Profile({}, {}, 1.0), "strict").prepare()
    gids = [foon.object_id[g] for g in goals]
    rows, base = [], None
    trees = {}
    for m in METHODS:
        total, statuses, sizes = 0.0, set(), 0
        for gid in gids:
            kw = {"limits": Limits(ilp_limit, None)} if m == "ilp" else {}
            reps = 1 if m == "ilp" and len(units) > 20_000 else repeat
            t, res = median(lambda: retrieve(ctx, gid, m, **kw), reps)
            total += t
            statuses.add(res.status.value)
            sizes += res.n_units or 0      # None without a tree
            if m == "h2":
                trees[gid] = res
        base = total if m == "h2" else base
        rows.append({"case": name, "units": len(units), "method": m, "status": "/".join(sorted(statuses)),
                     "tree_units": sizes, "median_s": total, "ratio_to_h2": total / base, "runs": reps})
    for order in ORDERS:
        total, verdicts = 0.0, set()
        for gid in gids:
            res = trees[gid]
            tree = list(res.units) if res.units else list(units)      # no h2 tree: judge the whole FOON
            if order == "reverse":
                tree.reverse()
            elif order == "shuffled":
                random.Random(14).shuffle(tree)
            t, rep = median(lambda: validate(tree, kitchen, foon.objects[gid], "strict"), repeat)
            total += t
            verdicts.add("runs" if rep.valid else (rep.problems[0].kind if rep.problems else "no"))
        rows.append({"case": name, "units": len(units), "method": f"validate ({order})",
                     "status": "/".join(sorted(verdicts)), "tree_units": "", "median_s": total,
                     "ratio_to_h2": total / base, "runs": repeat})
    return rows


def bench_writer(sizes: list[int], repeat: int) -> list[dict]:
    rows = []
    for n in sizes:
        units = foon_like(n, seed=1).foon.units
        t, text = median(lambda: format_tree(units, "official"), repeat)
        rows.append({"case": "official writer (foon_like)", "units": n, "method": "export --format official",
                     "status": f"{len(text) / 1e6:.1f} MB", "tree_units": "", "median_s": t,
                     "ratio_to_h2": "", "runs": repeat, "us_per_unit": t / n * 1e6})
    return rows


def bench_million(out: Path) -> list[dict]:
    """``foon-opt info`` and ``retrieve --method ilp`` on a 1e6-unit FOON-shaped file, each in
    a child process (wall time and peak memory of the child)."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="foon-1e6-") as tmp:
        syn = foon_like(1_000_000, seed=1)
        path = Path(tmp) / "foon.txt"
        path.write_text(format_tree(syn.foon.units, "course"), encoding="utf-8")
        kitchen, goals = Path(tmp) / "kitchen.json", Path(tmp) / "goals.json"
        import json
        kitchen.write_text(json.dumps([o.to_dict() for o in syn.kitchen]), encoding="utf-8")
        goals.write_text(json.dumps([syn.goals[0].to_dict()]), encoding="utf-8")
        for what, argv in (("info", ["info", str(path)]),
                           ("retrieve --method ilp", ["retrieve", "--foon", str(path), "--kitchen", str(kitchen),
                                                      "--goals", str(goals), "--goal", syn.goals[0].label,
                                                      "--method", "ilp", "--time-limit", "300", "--quiet"])):
            t0 = time.perf_counter()
            proc = subprocess.run([sys.executable, "-c", MEASURED, *argv], capture_output=True, text=True)
            wall = time.perf_counter() - t0
            peak = proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "?"
            rows.append({"case": "foon_like 1e6 (child process)", "units": 1_000_000, "method": what,
                         "status": f"exit {proc.returncode}, peak {peak}", "tree_units": "", "median_s": wall,
                         "ratio_to_h2": "", "runs": 1})
    return rows


# The child's own peak: VmHWM of /proc/self/status. Not ru_maxrss: Linux carries it over
# fork and exec, so a child of this process (which holds the 1e6-unit FOON it generated)
# would report the parent's peak (2.49 GB for both commands, whatever they used).
MEASURED = """
import resource, sys
from foon_opt.cli import main
def peak():
    try:
        for line in open("/proc/self/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
try:
    code = main(sys.argv[1:])
finally:
    print(f"{peak():.0f} MB", file=sys.stderr)
sys.exit(code)
"""


def markdown(rows: list[dict], args, run) -> str:
    out = ["# Pathological FOONs: chains, cycles, FOON-shaped graphs", "",
           f"{provenance(run)}", "", f"Medians of {args.repeat} runs (the ILP on cases over 20k units: one run, "
           f"time limit {args.ilp_limit:g} s); `retrieve` includes validating the tree, as the CLI does. "
           "Ratios are to `retrieve --method h2` on the same case in the same run (target: within 10x "
           "on the 100k-unit chain). Written by experiments/bench_pathological.py.", ""]
    cases = list(dict.fromkeys((r["case"], r["units"]) for r in rows if r["ratio_to_h2"] != ""))
    methods = list(dict.fromkeys(r["method"] for r in rows if r["ratio_to_h2"] != ""))
    if cases:
        out += ["| case | units | " + " | ".join(methods) + " |", "|---|---:|" + "---:|" * len(methods)]
    for case, n in cases:
        cells = []
        for m in methods:
            r = next((r for r in rows if (r["case"], r["units"], r["method"]) == (case, n, m)), None)
            if r is None:
                cells.append("")
            elif m == "h2":
                cells.append(f"{r['median_s']:.3g} s")
            else:
                flag = " **over 10x**" if r["ratio_to_h2"] > 10 else ""
                cells.append(f"{r['ratio_to_h2']:.2g}x ({r['median_s']:.3g} s){flag}")
        out.append(f"| {case} | {n:,} | " + " | ".join(cells) + " |")
    if cases:
        out += ["", "Status per case (h2's tree is what the validator judges):", "",
                "| case | units | method | status | tree units |", "|---|---:|---|---|---:|"]
        out += [f"| {r['case']} | {r['units']:,} | {r['method']} | {r['status']} | {r['tree_units']} |"
                for r in rows if r["ratio_to_h2"] != ""]
    writer = [r for r in rows if r["method"] == "export --format official"]
    if writer:
        out += ["", "The official writer (linear time: the time per unit stays flat):", "",
                "| units | median s | µs per unit | text |", "|---:|---:|---:|---|"]
        out += [f"| {r['units']:,} | {r['median_s']:.3g} | {r['us_per_unit']:.1f} | {r['status']} |" for r in writer]
    million = [r for r in rows if r["units"] == 1_000_000]
    if million:
        out += ["", "A 1e6-unit FOON-shaped file, one child process each (targets: info 20 s and 1.5 GB, "
                "ilp 30 s):", "", "| command | wall s | outcome |", "|---|---:|---|"]
        out += [f"| {r['method']} | {r['median_s']:.1f} | {r['status']} |" for r in million]
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[1_000, 10_000, 100_000])
    ap.add_argument("--writer-sizes", type=int, nargs="*", default=[12_500, 25_000, 50_000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--ilp-limit", type=float, default=120.0, help="seconds for the ILP per goal")
    ap.add_argument("--million", action="store_true", help="also the 1e6-unit FOON-shaped file (minutes)")
    add_out_argument(ap)
    args = ap.parse_args(argv)
    run = start("bench_pathological", args, argv, needs_shared=False)     # synthetic data only
    out = run.out
    from foon_opt.retrieval.examples import tiny_context
    retrieve(*tiny_context(), "ilp")           # warm up: the solver's first call compiles and imports
    rows: list[dict] = []
    for n in args.sizes:
        for name, make in (("chain", chain), ("forked chain", forked_chain), ("cycle", ring)):
            units, kitchen, goal = make(n)
            rows += bench_case(name, units, kitchen, [goal], args.repeat, args.ilp_limit)
            print(f"{name} {n}: done", file=sys.stderr)
        syn = foon_like(n, seed=1)
        rows += bench_case("foon_like (5 goals)", syn.foon.units, frozenset(syn.kitchen), syn.goals[:5],
                           args.repeat, args.ilp_limit)
        print(f"foon_like {n}: done", file=sys.stderr)
    rows += bench_writer(args.writer_sizes, args.repeat)
    if args.million:
        rows += bench_million(out)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=[*COLUMNS, "us_per_unit"], lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
    run.write("pathological.csv", buf.getvalue())
    run.write("pathological.md", markdown(rows, args, run))
    over = [f"{r['case']} {r['units']} {r['method']}" for r in rows
            if r["units"] == 100_000 and r["case"] in ("chain", "forked chain") and r["ratio_to_h2"] != "" and r["ratio_to_h2"] > 10]
    run.finish(chain_100k_over_10x=over)
    return 0


if __name__ == "__main__":
    sys.exit(main())
