"""Hard instances: the hitting-set backend (ihs), the first-achiever MIP (milp), the reachability IP (reach), auto, and Fast Downward.

    python experiments/bench_hard.py [--out DIR] [--repeat N] [--time-limit S] [--sections ...] [--quick] [--no-fd]

Every query runs through ``retrieve(ctx, goal, "ilp", ilp_backend=B)`` (so every tree is validated),
fewest units; times are the retriever's own seconds (problem, bounds, solves; not validation),
medians over ``--repeat`` passes after one warm-up where a query takes well under a second, one run
under ``--time-limit`` (default 60 s) on the synthetic FOONs. Sections:

* ``beef``: course-2021-10's beef stroganoff, the one course goal the MIP needs HiGHS for
  (target: proved optimal in at most 30 ms);
* ``course``: the 25 course-2021-10 goals (course semantics);
* ``foon111``: foon-111 merged, the official default kitchen, its 111 goal-marked objects;
* ``uniform1e4`` / ``uniform1e5``: ``foon_opt.lab.synthetic.uniform`` at 1e4 / 1e5 units, seed 0,
  strict semantics, its first 5 goals (targets: at 1e4 all 5 proved optimal within 60 s each;
  at 1e5 a proved bound with a gap of at most 10 % within 60 s).

Fast Downward (the ``up-fast-downward`` wheel, ``pip install -e '.[bench]'``) runs A* with LM-cut and
simple stubborn sets on the PDDL of :func:`foon_opt.export.pddl.format_pddl` for the pruned task
(:func:`~foon_opt.export.pddl.relevant_unit_ids`), under the same time limit; its plan length must
equal our fewest-units optimum wherever both are proved. Without the wheel it is skipped, with a note.

Writes ``hard.csv`` (one row per query and method) and ``hard.md`` to ``--out`` (default: a new folder
``experiments/runs/hard-<time>``; never ``experiments/results`` unless given). Exit 1 when a check
fails (an optimum differs between methods, an invalid tree, an FD plan length that differs).
"""
from __future__ import annotations

import argparse
import csv
import io
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import add_out_argument, fd_script, provenance, start, table

import foon_opt
from foon_opt import Context, retrieve
from foon_opt.defaults import shared_dir
from foon_opt.export.pddl import format_pddl, relevant_unit_ids
from foon_opt.lab.synthetic import uniform
from foon_opt.planning.backends import AUTO_IHS_MAX_UNITS, AUTO_REACH_MAX_UNITS

METHODS = ("milp", "ihs", "reach", "auto")
SECTIONS = ("beef", "course", "foon111", "uniform1e4", "uniform1e5")
FD_SEARCH = "astar(lmcut(), pruning=stubborn_sets_simple())"
FIELDS = ["section", "goal", "label", "method", "status", "units", "objective", "bound", "gap", "proof",
          "backend", "lmcut", "landmarks", "relevant_units", "median_ms", "runs", "fd_search_ms", "valid", "check"]
CHECKS: list[str] = []


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def med(xs):
    return statistics.median(xs) if xs else float("nan")


# -- Fast Downward ---------------------------------------------------------------------------------
def run_fd(script: Path, ctx, goal: int, time_limit: float) -> dict:
    """FD on the pruned task: status, plan length, search and whole-process seconds."""
    domain, problem = format_pddl(ctx, goal, relevant_unit_ids(ctx, goal))
    with tempfile.TemporaryDirectory(prefix="foon-fd-") as tmp:
        d, p, plan = Path(tmp, "domain.pddl"), Path(tmp, "problem.pddl"), Path(tmp, "plan")
        d.write_text(domain, encoding="utf-8")
        p.write_text(problem, encoding="utf-8")
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, str(script), "--overall-time-limit", f"{max(1, int(time_limit))}s",
                            "--plan-file", str(plan), str(d), str(p), "--search", FD_SEARCH],
                           capture_output=True, text=True, cwd=tmp)
        wall = time.perf_counter() - t0
        out = r.stdout
    length = re.search(r"Plan length: (\d+) step", out)
    search = re.search(r"Search time: ([\d.]+)s", out)
    expanded = re.search(r"Expanded (\d+) state", out)
    # Fast Downward's exit codes (driver/returncodes.py): 10/11/12 unsolvable (translator, search,
    # incomplete search), 20/22 out of memory, 21 translator out of time, 23 search out of time
    status = {0: "optimal", 10: "unsolvable", 11: "unsolvable", 12: "unsolvable", 20: "out_of_memory",
              21: "time_limit (translate)", 22: "out_of_memory", 23: "time_limit"}.get(r.returncode,
                                                                                      f"exit {r.returncode}")
    return {"status": status, "units": int(length.group(1)) if length else None,
            "search_s": float(search.group(1)) if search else None, "total_s": wall,
            "expanded": int(expanded.group(1)) if expanded else None}


# -- instances --------------------------------------------------------------------------------------
def instances(section: str, quick: bool):
    """(context, [(goal id, label)]) of a section."""
    if section in ("beef", "course"):
        ws = foon_opt.load(shared_dir() / "foon" / "course-2021-10", warn=lambda m: None)
        goals = [(ws.foon.object_id[g], g.label) for g in ws.all_goals()]
        if section == "beef":
            goals = [g for g in goals if g[1] == "beef stroganoff"]
        return ws.context().prepare(), goals
    if section == "foon111":
        ws = foon_opt.load(shared_dir() / "foon" / "foon-111", warn=lambda m: None)
        goals = [(ws.foon.object_id[g], g.label) for g in ws.all_goals()]
        return ws.context().prepare(), goals[:20] if quick else goals
    n = {"uniform1e4": 10_000, "uniform1e5": 100_000}[section]
    syn = uniform(n // 10 if quick else n, seed=0)
    ctx = Context(syn.foon, syn.kitchen, semantics="strict").prepare()
    return ctx, [(ctx.foon.object_id[g], g.label) for g in syn.goals[:5]]


def solve(ctx, goal: int, method: str, time_limit: float):
    t0 = time.perf_counter()
    res = retrieve(ctx, goal, "ilp", ilp_backend=method, time_limit=time_limit)
    return res, time.perf_counter() - t0


def row_of(section, goal, label, method, res, times, fd=None) -> dict:
    st = res.stats
    return {"section": section, "goal": goal, "label": label, "method": method, "status": res.status.value,
            "units": res.n_units if res.status.has_tree else None, "objective": st.get("objective_value"),
            "bound": st.get("best_bound"), "gap": st.get("gap"), "proof": st.get("proof"),
            "backend": st.get("ilp_backend"), "lmcut": st.get("lmcut_bound"),
            "landmarks": st.get("n_constraints") if st.get("ilp_backend") in ("ihs", "reach") else None,
            "relevant_units": st.get("units_in_model"), "median_ms": round(med(times) * 1e3, 3), "runs": len(times),
            "fd_search_ms": None if fd is None or fd["search_s"] is None else round(fd["search_s"] * 1e3, 3),
            "valid": res.valid if res.status.has_tree else "", "check": ""}


def run_section(section: str, args, fd: Path | None) -> tuple[list[dict], list[dict]]:
    t0 = time.perf_counter()
    ctx, goals = instances(section, args.quick)
    log(f"{section}: {len(goals)} goals, loaded in {time.perf_counter() - t0:.1f} s")
    hard = section.startswith("uniform")
    repeat = 1 if hard else (args.repeat if section == "beef" else max(1, args.repeat // 3))
    rows, fd_rows = [], []
    for gid, label in goals:
        by_method = {}
        for method in METHODS:
            if not hard:
                solve(ctx, gid, method, args.time_limit)             # warm-up: imports, caches
            times, res = [], None
            for _ in range(repeat):
                res, _wall = solve(ctx, gid, method, args.time_limit)
                times.append(res.seconds)
            by_method[method] = row_of(section, gid, label, method, res, times)
            if res.status.has_tree and not res.valid:
                CHECKS.append(f"{section} {label} {method}: the tree does not run")
                by_method[method]["check"] = "invalid tree"
        f = None
        if fd is not None:
            runs = [run_fd(fd, ctx, gid, args.time_limit) for _ in range(repeat if section == "beef" else 1)]
            f = runs[-1]
            f["total_s"] = med([r["total_s"] for r in runs])
            if f["search_s"] is not None:
                f["search_s"] = med([r["search_s"] for r in runs if r["search_s"] is not None])
            fd_rows.append({"section": section, "goal": gid, "label": label, **f})
        proved = {m: r for m, r in by_method.items() if r["status"] == "optimal"}
        values = {r["units"] for r in proved.values()}
        if len(values) > 1:
            CHECKS.append(f"{section} {label}: optima differ {values}")
        if f is not None and f["status"] == "optimal" and values and f["units"] not in values:
            CHECKS.append(f"{section} {label}: Fast Downward's plan has {f['units']} units, ours {values}")
            by_method["milp"]["check"] = "FD length differs"
        for r in by_method.values():
            r["fd_search_ms"] = None if f is None or f["search_s"] is None else round(f["search_s"] * 1e3, 3)
        rows += by_method.values()
        log(f"  {label}: " + ", ".join(f"{m} {r['status']} {r['units']} {r['median_ms']:.1f} ms"
                                        + (f" gap {r['gap']:.3g}" if r['gap'] else "") for m, r in by_method.items())
            + (f"; FD {f['status']} {f['units']} search {f['search_s']} s, total {f['total_s']:.2f} s" if f else ""))
    return rows, fd_rows


# -- tables -----------------------------------------------------------------------------------------
def summary(rows: list[dict], fd_rows: list[dict]) -> list[dict]:
    out = []
    for section in dict.fromkeys(r["section"] for r in rows):
        mine = [r for r in rows if r["section"] == section]
        base = {r["goal"]: r["median_ms"] for r in mine if r["method"] == "milp"}
        for method in METHODS:
            rs = [r for r in mine if r["method"] == method]
            gaps = [r["gap"] for r in rs if r["gap"] is not None]
            ratios = [r["median_ms"] / base[r["goal"]] for r in rs if base.get(r["goal"])]
            out.append({"section": section, "method": method, "goals": len(rs),
                        "optimal": sum(r["status"] == "optimal" for r in rs),
                        "unreachable": sum(r["status"] == "unreachable" for r in rs),
                        "time_limit": sum(r["status"].startswith("time_limit") for r in rs),
                        "median_ms": med([r["median_ms"] for r in rs]), "total_s": sum(r["median_ms"] for r in rs) / 1e3,
                        "max_gap": max(gaps) if gaps else None,
                        "ratio_vs_milp": med(ratios) if ratios else None})
        fr = [f for f in fd_rows if f["section"] == section]
        if fr:
            out.append({"section": section, "method": "fast-downward", "goals": len(fr),
                        "optimal": sum(f["status"] == "optimal" for f in fr),
                        "unreachable": sum(f["status"] == "unsolvable" for f in fr),
                        "time_limit": sum(f["status"].startswith("time_limit") for f in fr),
                        "median_ms": med([f["total_s"] * 1e3 for f in fr]),
                        "total_s": sum(f["total_s"] for f in fr),
                        "search_median_ms": med([f["search_s"] * 1e3 for f in fr if f["search_s"] is not None])})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_out_argument(ap)
    ap.add_argument("--repeat", type=int, default=9, help="timed passes of the fast queries (beef; others /3)")
    ap.add_argument("--time-limit", type=float, default=60.0, help="seconds per query (every method)")
    ap.add_argument("--sections", nargs="+", default=list(SECTIONS), choices=SECTIONS)
    ap.add_argument("--quick", action="store_true", help="small synthetic sizes, 20 foon-111 goals: a smoke run")
    ap.add_argument("--no-fd", action="store_true", help="skip Fast Downward")
    args = ap.parse_args(argv)
    run = start("bench_hard", args, argv)
    fd = None if args.no_fd else fd_script()
    fd_note = ("Fast Downward skipped (--no-fd)" if args.no_fd else
               "Fast Downward not installed (pip install -e '.[bench]'): its rows are skipped" if fd is None else
               f"Fast Downward: {FD_SEARCH}, from {fd}")
    log(fd_note)
    load0 = os.getloadavg()
    rows, fd_rows = [], []
    for section in args.sections:
        r, f = run_section(section, args, fd)
        rows += r
        fd_rows += f
    load1 = os.getloadavg()
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=FIELDS)
    w.writeheader()
    w.writerows(rows)
    run.write("hard.csv", buf.getvalue())
    summ = summary(rows, fd_rows)
    md = ["# Hard instances: ihs, milp, reach, auto and Fast Downward (fewest units)", "",
          provenance(run), "",
          f"Load average {load0[0]:.1f} at the start and "
          f"{load1[0]:.1f} at the end (the machine is shared); time limit {args.time_limit:g} s per query; "
          f"times are the retriever's own seconds, medians; `auto` = ihs up to {AUTO_IHS_MAX_UNITS:,} and above "
          f"{AUTO_REACH_MAX_UNITS:,} relevant units, reach in between; `landmarks`: the "
          f"hitting sets' landmarks (ihs), the landmarks that cyclic answers added to the IP (reach).", "", fd_note, "",
          "## Summary per section", "",
          table(summ, ["section", "method", "goals", "optimal", "unreachable", "time_limit", "median_ms",
                       "total_s", "max_gap", "ratio_vs_milp", "search_median_ms"]), ""]
    detail = [r for r in rows if r["section"] in ("beef",) or r["section"].startswith("uniform")]
    md += ["## Beef stroganoff and the synthetic queries", "",
           table(detail, ["section", "label", "method", "status", "units", "bound", "gap", "proof", "backend",
                          "lmcut", "landmarks", "relevant_units", "median_ms", "fd_search_ms"]), ""]
    if fd_rows:
        md += ["## Fast Downward per query (beef and synthetic)", "",
               table([f for f in fd_rows if f["section"] == "beef" or f["section"].startswith("uniform")],
                     ["section", "label", "status", "units", "search_s", "total_s", "expanded"]), ""]
    md += ["## Checks", "", "\n".join(f"- FAILED: {c}" for c in CHECKS) or "all passed: every tree validated, "
           "the same optimum from every method that proved one, Fast Downward's plan lengths equal ours", ""]
    run.write("hard.md", "\n".join(md))
    run.finish(checks_failed=CHECKS, summary=summ)
    print(table(summ, ["section", "method", "goals", "optimal", "time_limit", "median_ms", "max_gap",
                       "ratio_vs_milp"]))
    for c in CHECKS:
        print(f"check failed: {c}", file=sys.stderr)
    return 1 if CHECKS else 0


if __name__ == "__main__":
    sys.exit(main())
