"""What a user of the command line pays per call: whole processes, start-up included (issue 12 item 3).

    python experiments/bench_startup.py [--out DIR] [--repeat 3] [--goals N] [--no-fd]

On the course-2021-10 goals, each command runs as its own process, ``--repeat`` times after one
warm-up call (which also fills the load cache, as a user's second call finds it), and the median
wall and CPU seconds (user + system of the child) are kept per goal:

* ``help``: ``foon-opt --help`` (once, not per goal);
* ``h2``: ``foon-opt retrieve --data S --goal G --method h2 -q``;
* ``ilp``: the same with ``--method ilp --json`` (its tree size is checked against Fast Downward);
* ``fd``: ``foon-opt export --format pddl --prune --goal G`` and then Fast Downward's A* with LM-cut on
  that PDDL (the ``up-fast-downward`` wheel, ``pip install -e '.[bench]'``; skipped with a note when
  absent), the two processes summed.

Targets: the median over goals of ilp / h2 at most 1.3, and ilp faster than export + Fast Downward.
Writes startup.csv, startup.md and bench_startup.run.json into ``--out`` (default: a new folder under
experiments/runs/).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import COURSE, add_out_argument, dataset, fd_script, log, markdown_table, provenance, shared, start

FD_SEARCH = "astar(lmcut(), pruning=stubborn_sets_simple())"


def timed(argv: list[str], cwd: str) -> tuple[float, float, subprocess.CompletedProcess]:
    """Wall and CPU seconds (user + system of the child) of one process."""
    before = os.times()
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, cwd=cwd)
    wall = time.perf_counter() - t0
    after = os.times()
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    return wall, cpu, proc


def median_of(fn, repeat: int) -> tuple[float, float, object]:
    fn()                                                     # warm-up: the cache, the page cache
    runs = [fn() for _ in range(repeat)]
    return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs), runs[-1][2]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_out_argument(ap)
    ap.add_argument("--repeat", type=int, default=3, help="runs per command and goal after one warm-up (3)")
    ap.add_argument("--goals", type=int, default=25, help="the first N course goals (25)")
    ap.add_argument("--no-fd", action="store_true", help="leave Fast Downward out")
    args = ap.parse_args(argv)
    run = start("bench_startup", args, argv)
    ws = run.data(dataset(COURSE))
    data = str(shared(COURSE))
    exe = str(Path(sys.executable).with_name("foon-opt"))
    fd = None if args.no_fd else fd_script()
    tmp = tempfile.mkdtemp(prefix="foon-startup-")
    help_wall, help_cpu, _ = median_of(lambda: timed([exe, "--help"], tmp), args.repeat)
    rows = []
    for goal in [g.label for g in ws.all_goals()][: args.goals]:
        base = [exe, "retrieve", "--data", data, "--goal", goal, "-q"]
        h2_wall, h2_cpu, _ = median_of(lambda: timed(base + ["--method", "h2"], tmp), args.repeat)
        ilp_wall, ilp_cpu, proc = median_of(lambda: timed(base + ["--method", "ilp", "--json"], tmp), args.repeat)
        try:
            res = json.loads(proc.stdout)
            status, units = res.get("status"), res.get("n_units")
        except ValueError:
            status, units = f"exit {proc.returncode}", None
        row = {"goal": goal, "status": status, "units": units, "h2_wall_s": h2_wall, "h2_cpu_s": h2_cpu,
               "ilp_wall_s": ilp_wall, "ilp_cpu_s": ilp_cpu, "ilp_over_h2": ilp_wall / h2_wall}
        if fd is not None and status == "optimal":
            pddl = Path(tmp, re.sub(r"\W+", "-", goal))

            def export_and_plan(pddl=pddl, goal=goal):
                w1, c1, p1 = timed([exe, "export", "--format", "pddl", "--prune", "--data", data, "--goal", goal,
                                    "-o", f"{pddl}/", "-q"], tmp)
                w2, c2, p2 = timed([sys.executable, str(fd), "--plan-file", str(pddl / "plan"),
                                    str(pddl / "domain.pddl"), str(pddl / "problem.pddl"), "--search", FD_SEARCH],
                                   tmp)
                return w1 + w2, c1 + c2, (p1, p2)

            fd_wall, fd_cpu, (p1, p2) = median_of(export_and_plan, args.repeat)
            length = re.search(r"Plan length: (\d+) step", p2.stdout)
            fd_units = int(length.group(1)) if length else None
            row.update(fd_wall_s=fd_wall, fd_cpu_s=fd_cpu, fd_units=fd_units, ilp_over_fd=ilp_wall / fd_wall,
                       fd_check="same optimum" if fd_units == units else f"FD {fd_units} != ours {units}")
        rows.append(row)
        log(f"{goal}: h2 {h2_wall:.2f} s, ilp {ilp_wall:.2f} s" + (f", fd {row['fd_wall_s']:.2f} s" if "fd_wall_s" in row
                                                                     else ""))
    ratios = [r["ilp_over_h2"] for r in rows]
    fd_rows = [r for r in rows if "fd_wall_s" in r]
    summary = {"goals": len(rows), "help_wall_s": round(help_wall, 3), "help_cpu_s": round(help_cpu, 3),
               "median_h2_wall_s": round(statistics.median(r["h2_wall_s"] for r in rows), 3),
               "median_ilp_wall_s": round(statistics.median(r["ilp_wall_s"] for r in rows), 3),
               "median_ilp_over_h2": round(statistics.median(ratios), 3),
               "median_fd_wall_s": round(statistics.median(r["fd_wall_s"] for r in fd_rows), 3) if fd_rows else None,
               "median_ilp_over_fd": round(statistics.median(r["ilp_over_fd"] for r in fd_rows), 3) if fd_rows else None,
               "fd_checks_failed": [r["goal"] for r in fd_rows if r["fd_check"] != "same optimum"],
               "fast_downward": str(fd) if fd else "absent (pip install -e '.[bench]')"}
    cols = ["goal", "status", "units", "h2_wall_s", "ilp_wall_s", "ilp_over_h2", "h2_cpu_s", "ilp_cpu_s",
            "fd_wall_s", "fd_cpu_s", "ilp_over_fd", "fd_units", "fd_check"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)
    run.write("startup.csv", buf.getvalue())
    met = lambda ok: "met" if ok else "NOT met"            # noqa: E731
    lines = ["# Start-up: whole processes on the course-2021-10 goals", "", provenance(run), "",
             f"Medians of {args.repeat} runs per command and goal after one warm-up (load cache filled); "
             "wall seconds unless marked cpu (user + system of the child).", "",
             f"- `foon-opt --help`: {help_wall:.3f} s wall, {help_cpu:.3f} s cpu.",
             f"- median over {len(rows)} goals: h2 {summary['median_h2_wall_s']} s, ilp {summary['median_ilp_wall_s']} s; "
             f"ilp / h2 = {summary['median_ilp_over_h2']} (target <= 1.3: {met(summary['median_ilp_over_h2'] <= 1.3)}).",
             (f"- export --prune + Fast Downward: median {summary['median_fd_wall_s']} s; ilp / (export + FD) = "
              f"{summary['median_ilp_over_fd']} (target < 1: {met(summary['median_ilp_over_fd'] < 1)}); plan lengths "
              f"equal to our optima: {len(fd_rows) - len(summary['fd_checks_failed'])} of {len(fd_rows)}."
              if fd_rows else f"- Fast Downward: {summary['fast_downward']}."), ""]
    lines += markdown_table(rows, cols)
    run.write("startup.md", "\n".join(lines) + "\n")
    run.finish(**summary)
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
