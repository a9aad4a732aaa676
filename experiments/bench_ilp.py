"""Speed and proofs of the ILP retriever: course-2021-10, foon-111 and synthetic FOONs up to 1e5 units.

    python experiments/bench_ilp.py [--repeat N] [--quick] [--out DIR]

Sections (every timed query runs once as a warm-up, then ``--repeat`` times; medians reported):

1. course-2021-10 (FOON.txt, kitchen.json, motion.txt, utensils.txt; course semantics), its 25
   goals, objectives ``units`` and ``reliability``: status (must be optimal or unreachable),
   tree size, proof, build / compile / solve seconds (``Result.timings``), the retriever's own
   seconds and the wall time of ``retrieve`` (with validation); the same for IDDFS, H1 and H2 in
   the same process, and the ratios. Target: all 25 goals in < 0.5 s.
2. foon-111 merged, official identity, the official default kitchen, the 111 goal-marked
   objects, objective ``units``: the faithful reading (2,212 units, kitchen 815) under strict and
   course semantics, and the official loader's reading (``quirks=True``: 2,211 units, kitchen
   813) under strict semantics; every goal optimal or unreachable. Target: < 5 s per reading.
3. synthetic ``foon_like`` at 1e3, 1e4, 1e5 units (strict semantics, random rates): generation,
   Context and planning-problem build, forward reachability, per-goal pruning and solve
   (``units`` and ``reliability``); the 1e5 queries must be optimal in < 1 s each.
4. synthetic ``uniform`` at 1e3, 1e4 units with a time limit (one run each): status and gap.

``--quick``: 2 repeats, foon_like up to 1e4, uniform at 1e3 only (3 goals, 5 s).

Writes ilp.csv (one row per query), ilp_instances.csv (one row per instance), ilp.md and
bench_ilp.run.json into ``--out`` (default: a new folder under experiments/runs/); progress on stderr, a
short summary on stdout. Exit 1 when a status
check fails (a goal neither optimal nor unreachable, an invalid tree, an ILP tree larger than a
valid heuristic tree); time targets are reported, not enforced.
"""
from __future__ import annotations

import argparse
import math
import statistics
import sys
import time

import numpy as np

from _common import COURSE, FOON111, FOON111_QUIRKS, add_out_argument, dataset, provenance, start
from foon_opt import Context, Status, retrieve
from foon_opt.lab.grid import rows_to_csv
from foon_opt.lab.synthetic import foon_like, random_profile, uniform
from foon_opt.planning.bounds import forward_reachable
from foon_opt.profile import uniform_profile

HEURISTICS = ("iddfs", "h1", "h2")
FIELDS = ["section", "instance", "semantics", "objective", "goal", "status", "units", "reliability", "proof",
          "units_in_model", "n_vars", "build_ms", "compile_ms", "solve_ms", "ilp_ms", "wall_ms", "best_bound",
          "gap", "time_limit_s", "iddfs_units", "h1_units", "h2_units", "iddfs_full_units", "iddfs_ms", "h1_ms",
          "h2_ms", "wall_over_iddfs", "wall_over_h1", "wall_over_h2", "check"]
INSTANCE_FIELDS = ["section", "instance", "n_units", "n_objects", "goals_total", "goals_queried", "semantics",
                   "load_s", "context_s", "problem_s", "reachable_units", "reachable_objects",
                   "relevant_units_median", "relevant_units_max", "optimal", "unreachable", "other",
                   "total_s", "query_median_ms", "query_max_ms", "target", "target_met"]

CHECKS: list[str] = []          # failed status checks


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def med(xs) -> float:
    return statistics.median(xs) if xs else float("nan")


def ms(x) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x * 1e3:.2f}"


def fmt(x, nd=4) -> str:
    if x is None or x == "":
        return ""
    if isinstance(x, float):
        return "" if math.isnan(x) else f"{x:.{nd}g}"
    return str(x)


def tree(res) -> str:
    """Heuristic tree size, with ``!`` when the validator says it cannot run."""
    if not res.status.has_tree:
        return res.status.value
    return f"{res.n_units}" if res.valid else f"{res.n_units}!"


class Timed:
    """Warm-up, then ``repeat`` passes over ``keys``; each pass times every ``fn(key)``."""

    def __init__(self, keys, fn, repeat: int, label: str):
        self.last, self.wall, self.passes = {}, {k: [] for k in keys}, []
        self.own = {k: [] for k in keys}
        self.timings = {k: {"build_s": [], "compile_s": [], "solve_s": []} for k in keys}
        for k in keys:                                   # warm-up: imports, caches, solver start-up
            self.last[k] = fn(k)
        for r in range(repeat):
            t_pass = time.perf_counter()
            for k in keys:
                t0 = time.perf_counter()
                res = fn(k)
                self.wall[k].append(time.perf_counter() - t0)
                self.own[k].append(res.seconds)
                for name, v in res.timings.items():
                    self.timings[k].setdefault(name, []).append(v)
                self.last[k] = res
            self.passes.append(time.perf_counter() - t_pass)
            log(f"  {label}: pass {r + 1}/{repeat} {self.passes[-1]:.3f} s")

    def median(self, k, what="wall"):
        return med(self.wall[k] if what == "wall" else self.own[k])

    def timing(self, k, name):
        return med(self.timings[k].get(name, []))


def ilp_row(section, instance, semantics, objective, goal, res, wall, own, build, compile_, solve, **extra):
    st = res.stats
    row = {"section": section, "instance": instance, "semantics": semantics, "objective": objective,
           "goal": goal, "status": res.status.value, "units": res.n_units if res.status.has_tree else "",
           "reliability": fmt(res.reliability, 6) if res.status.has_tree else "", "proof": st.get("proof", ""),
           "units_in_model": st.get("units_in_model", ""), "n_vars": st.get("n_vars", ""),
           "build_ms": ms(build), "compile_ms": ms(compile_), "solve_ms": ms(solve), "ilp_ms": ms(own),
           "wall_ms": ms(wall), "best_bound": fmt(st.get("best_bound")), "gap": fmt(st.get("gap")), "check": "ok"}
    row.update(extra)
    ok = res.status in (Status.OPTIMAL, Status.UNREACHABLE) if not extra.get("time_limit_s") else True
    if res.status.has_tree and not res.valid:
        ok = False
    if not ok:
        row["check"] = "FAILED"
        CHECKS.append(f"{section} {instance} {semantics} {objective} {goal}: {res.status.value} valid={res.valid}")
    return row


def heuristic_columns(ctx, gid, res_ilp, timed=None, key=None, wall=None, where=""):
    """Heuristic tree sizes (and medians / ratios when timed); checks ILP <= every valid tree."""
    out = {}
    for m in HEURISTICS + ("iddfs-full",):
        h = timed[m].last[key] if timed and m in timed else retrieve(ctx, gid, m)
        out[f"{m.replace('-', '_')}_units"] = tree(h)
        if res_ilp.status is Status.OPTIMAL and h.valid and h.n_units < res_ilp.n_units:
            CHECKS.append(f"{where}: ILP {res_ilp.n_units} units > valid {m} tree {h.n_units}")
        if timed and m in timed:
            hm = timed[m].median(key)
            out[f"{m}_ms"] = ms(hm)
            out[f"wall_over_{m}"] = f"{wall / hm:.1f}" if hm > 0 else ""
    return out


def write_results(run, rows, inst, md_lines) -> None:
    run.write("ilp.csv", rows_to_csv(rows, FIELDS))
    run.write("ilp_instances.csv", rows_to_csv(inst, INSTANCE_FIELDS))
    run.write("ilp.md", "\n".join(md_lines) + "\n")


def table(header, rows) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + \
           ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


# --------------------------------------------------------------------------------------- sections
def course_section(repeat, rows, inst, md, summary, run):
    log("course-2021-10: loading")
    t0 = time.perf_counter()
    ws = run.data(dataset(COURSE))
    foon = ws.foon
    load = time.perf_counter() - t0
    goals = ws.all_goals()
    gids = [foon.object_id[g] for g in goals]
    t0 = time.perf_counter()
    ctx = ws.context().prepare()
    ctx.problem(gids[0])
    ctx_s = time.perf_counter() - t0
    timed = {}
    for obj in ("units", "reliability"):
        timed[obj] = Timed(gids, lambda g, o=obj: retrieve(ctx, g, "ilp", objective=o), repeat, f"course ilp {obj}")
    for m in HEURISTICS:
        timed[m] = Timed(gids, lambda g, m=m: retrieve(ctx, g, m), repeat, f"course {m}")
    per_obj = {}
    for obj in ("units", "reliability"):
        t = timed[obj]
        sub = []
        for g, gid in zip(goals, gids):
            res = t.last[gid]
            wall = t.median(gid)
            extra = heuristic_columns(ctx, gid, res, timed, gid, wall, f"course {g.label}") if obj == "units" else {}
            row = ilp_row("course-2021-10", "FOON.txt", "course", obj, g.label, res, wall, t.median(gid, "own"),
                          t.timing(gid, "build_s"), t.timing(gid, "compile_s"), t.timing(gid, "solve_s"), **extra)
            rows.append(row)
            sub.append(row)
        per_obj[obj] = sub
        total = med(t.passes)
        walls = [t.median(g) for g in gids]
        statuses = [t.last[g].status for g in gids]
        inst.append({"section": "course-2021-10", "instance": f"FOON.txt ilp {obj}", "n_units": foon.n_units,
                     "n_objects": foon.n_objects, "goals_total": len(goals), "goals_queried": len(goals),
                     "semantics": "course", "load_s": f"{load:.3f}", "context_s": f"{ctx_s:.3f}",
                     "optimal": sum(s is Status.OPTIMAL for s in statuses),
                     "unreachable": sum(s is Status.UNREACHABLE for s in statuses),
                     "other": sum(s not in (Status.OPTIMAL, Status.UNREACHABLE) for s in statuses),
                     "total_s": f"{total:.3f}", "query_median_ms": ms(med(walls)), "query_max_ms": ms(max(walls)),
                     "target": "25 goals < 0.5 s", "target_met": total < 0.5})
    heur_total = {m: med(timed[m].passes) for m in HEURISTICS}
    ilp_total = {o: med(timed[o].passes) for o in ("units", "reliability")}
    md += ["## course-2021-10: 25 goals, course semantics",
           "",
           f"{foon.n_units} units, {foon.n_objects} objects; load {load:.3f} s, Context + planning problem "
           f"{ctx_s:.3f} s (once). Medians of {repeat} runs after one warm-up. `wall` is the whole `retrieve` "
           "call (with the validator under both semantics); `ilp` is the retriever's own time "
           "(`Result.seconds`: problem + pruning + bounds + model + solver); build/compile/solve are "
           "`Result.timings`. A heuristic size marked `!` is a tree the validator rejects.",
           "",
           "**Totals over the 25 goals** (median of the per-pass totals):",
           ""]
    md += table(["method", "total s (25 goals)", "ILP / method"],
                [["ILP units", f"{ilp_total['units']:.3f}", ""],
                 ["ILP reliability", f"{ilp_total['reliability']:.3f}", ""]] +
                [[m.upper(), f"{heur_total[m]:.4f}", f"{ilp_total['units'] / heur_total[m]:.0f}x"]
                 for m in HEURISTICS])
    md += ["", f"Target < 0.5 s for 25 goals: ILP units {'met' if ilp_total['units'] < 0.5 else 'NOT met'} "
           f"({ilp_total['units']:.3f} s), reliability {'met' if ilp_total['reliability'] < 0.5 else 'NOT met'} "
           f"({ilp_total['reliability']:.3f} s).", "", "### Fewest units", ""]
    md += table(["goal", "status", "units", "IDDFS", "H1", "H2", "IDDFS-full", "proof", "model units",
                 "build ms", "compile ms", "solve ms", "ilp ms", "wall ms", "IDDFS ms", "H1 ms", "H2 ms",
                 "wall/IDDFS", "wall/H1", "wall/H2"],
                [[r["goal"], r["status"], r["units"], r["iddfs_units"], r["h1_units"], r["h2_units"],
                  r["iddfs_full_units"], r["proof"], r["units_in_model"], r["build_ms"], r["compile_ms"],
                  r["solve_ms"], r["ilp_ms"], r["wall_ms"], r["iddfs_ms"], r["h1_ms"], r["h2_ms"],
                  r["wall_over_iddfs"], r["wall_over_h1"], r["wall_over_h2"]] for r in per_obj["units"]])
    md += ["", "### Most reliable (product of success rates, motion.txt)", ""]
    md += table(["goal", "status", "units", "reliability", "proof", "model units", "build ms", "compile ms",
                 "solve ms", "ilp ms", "wall ms"],
                [[r["goal"], r["status"], r["units"], r["reliability"], r["proof"], r["units_in_model"],
                  r["build_ms"], r["compile_ms"], r["solve_ms"], r["ilp_ms"], r["wall_ms"]]
                 for r in per_obj["reliability"]])
    md.append("")
    summary.append(f"course-2021-10: 25 goals ILP units {ilp_total['units']:.3f} s, reliability "
                   f"{ilp_total['reliability']:.3f} s (target < 0.5 s); IDDFS {heur_total['iddfs']:.4f} s, "
                   f"H1 {heur_total['h1']:.4f} s, H2 {heur_total['h2']:.4f} s")


def foon111_section(repeat, rows, inst, md, summary, run):
    table_rows = []
    for reading, sem in ((FOON111, "strict"), (FOON111, "course"), (FOON111_QUIRKS, "strict")):
        log(f"{reading}: loading")
        t0 = time.perf_counter()
        ws = run.data(dataset(reading))
        load = time.perf_counter() - t0
        foon = ws.foon
        goals = ws.all_goals()
        gids = [foon.object_id[g] for g in goals]
        t0 = time.perf_counter()
        ctx = ws.context(sem).prepare()
        ctx.problem(gids[0])
        ctx_s = time.perf_counter() - t0
        keys = list(range(len(gids)))          # goals may repeat an object: key by position
        t = Timed(keys, lambda i: retrieve(ctx, gids[i], "ilp"), repeat, f"{reading} {sem}")
        statuses = [t.last[i].status for i in keys]
        walls = [t.median(i) for i in keys]
        for i in keys:
            res = t.last[i]
            rows.append(ilp_row(reading, "merged", sem, "units", goals[i].describe(), res, walls[i],
                                t.median(i, "own"), t.timing(i, "build_s"), t.timing(i, "compile_s"),
                                t.timing(i, "solve_s")))
        total = med(t.passes)
        n_opt = sum(s is Status.OPTIMAL for s in statuses)
        n_unr = sum(s is Status.UNREACHABLE for s in statuses)
        sizes = [t.last[i].n_units for i in keys if t.last[i].status is Status.OPTIMAL]
        proofs = {}
        for i in keys:
            p = t.last[i].stats.get("proof") or t.last[i].status.value
            proofs[p] = proofs.get(p, 0) + 1
        inst.append({"section": reading, "instance": "merged ilp units", "n_units": foon.n_units,
                     "n_objects": foon.n_objects, "goals_total": len(goals), "goals_queried": len(goals),
                     "semantics": sem, "load_s": f"{load:.3f}", "context_s": f"{ctx_s:.3f}", "optimal": n_opt,
                     "unreachable": n_unr, "other": len(keys) - n_opt - n_unr, "total_s": f"{total:.3f}",
                     "query_median_ms": ms(med(walls)), "query_max_ms": ms(max(walls)),
                     "target": "111 goals < 5 s", "target_met": total < 5})
        table_rows.append([reading, f"{foon.n_units:,}", len(ws.kitchen), sem, len(keys), n_opt, n_unr,
                           len(keys) - n_opt - n_unr, f"{med(sizes):.0f} / {max(sizes)}" if sizes else "",
                           ", ".join(f"{k}: {v}" for k, v in sorted(proofs.items())),
                           f"{ctx_s:.3f}", ms(med(walls)), ms(max(walls)), f"{total:.3f}",
                           "met" if total < 5 else "NOT met"])
        summary.append(f"{reading} {sem}: {n_opt} optimal, {n_unr} unreachable of {len(keys)}; total {total:.3f} s "
                       "(target < 5 s)")
    md += ["## foon-111 merged: 111 goal-marked objects, official identity and default kitchen",
           "",
           "Both readings of the files: the faithful one and the official loader's (`quirks=True`, whose "
           "output-less unit in 0018 swallows the next unit). Kitchen: the official default rule "
           "(`kitchen=\"official\"`). Objective `units`; no utensil list (course semantics = bare objects "
           f"free). Medians of {repeat} runs after one warm-up; the per-goal rows are in ilp.csv.", ""]
    md += table(["reading", "units", "kitchen", "semantics", "goals", "optimal", "unreachable", "other",
                 "tree units median / max", "proofs", "context + problem s", "query median ms", "query max ms",
                 "total s", "target < 5 s"], table_rows)
    md.append("")


def synthetic_section(sizes, repeat, rows, inst, md, summary, seed=1, n_goals=10):
    table_rows, goal_rows = [], []
    for n in sizes:
        log(f"foon_like {n}: generating")
        t0 = time.perf_counter()
        foon, kitchen, goals = foon_like(n, seed)
        gen_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        ctx = Context(foon, kitchen, random_profile(foon, seed), "strict").prepare()
        ctx_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        reached, usable = forward_reachable(ctx.problem(foon.object_id[goals[0]]))
        prob_s = time.perf_counter() - t0
        pick = np.unique(np.linspace(0, len(goals) - 1, min(n_goals, len(goals))).astype(int)).tolist()
        gids = [foon.object_id[goals[i]] for i in pick]
        timed = {obj: Timed(gids, lambda g, o=obj: retrieve(ctx, g, "ilp", objective=o), repeat,
                            f"foon_like {n} ilp {obj}") for obj in ("units", "reliability")}
        log(f"foon_like {n}: heuristics")
        for obj in ("units", "reliability"):
            t = timed[obj]
            for gid in gids:
                res = t.last[gid]
                extra = heuristic_columns(ctx, gid, res, where=f"foon_like {n} {foon.objects[gid].describe()}") \
                    if obj == "units" else {}
                row = ilp_row("foon_like", f"n={n} seed={seed}", "strict", obj, foon.objects[gid].describe(), res,
                              t.median(gid), t.median(gid, "own"), t.timing(gid, "build_s"),
                              t.timing(gid, "compile_s"), t.timing(gid, "solve_s"), **extra)
                rows.append(row)
                if obj == "units":
                    goal_rows.append([n, row["goal"], row["status"], row["units"], row["iddfs_units"], row["h1_units"],
                                      row["h2_units"], row["iddfs_full_units"], row["proof"], row["units_in_model"],
                                      row["build_ms"], row["compile_ms"], row["solve_ms"], row["wall_ms"]])
        for obj in ("units", "reliability"):
            t = timed[obj]
            walls = [t.median(g) for g in gids]
            statuses = [t.last[g].status for g in gids]
            rel = [t.last[g].stats.get("units_in_model", 0) for g in gids]
            n_opt = sum(s is Status.OPTIMAL for s in statuses)
            target = n == max(sizes) == 100_000
            met = max(walls) < 1 and n_opt == len(gids)
            inst.append({"section": "foon_like", "instance": f"n={n} seed={seed} ilp {obj}", "n_units": foon.n_units,
                         "n_objects": foon.n_objects, "goals_total": len(goals), "goals_queried": len(gids),
                         "semantics": "strict", "load_s": f"{gen_s:.3f}", "context_s": f"{ctx_s:.3f}",
                         "problem_s": f"{prob_s:.3f}", "reachable_units": int(usable.sum()),
                         "reachable_objects": int(reached.sum()), "relevant_units_median": f"{med(rel):.0f}",
                         "relevant_units_max": max(rel), "optimal": n_opt,
                         "unreachable": sum(s is Status.UNREACHABLE for s in statuses),
                         "other": len(gids) - n_opt, "total_s": f"{med(t.passes):.3f}",
                         "query_median_ms": ms(med(walls)), "query_max_ms": ms(max(walls)),
                         "target": "optimal, < 1 s per query" if target else "",
                         "target_met": met if target else ""})
            table_rows.append([f"{n:,}", obj, f"{foon.n_objects:,}", f"{len(goals):,}", f"{gen_s:.2f}",
                               f"{ctx_s:.2f}", f"{prob_s:.3f}", f"{int(usable.sum()):,} / {int(reached.sum()):,}",
                               f"{med(rel):.0f} / {max(rel)}", f"{n_opt}/{len(gids)}", ms(med(walls)),
                               ms(max(walls)), ("met" if met else "NOT met") if target else ""])
            if n == 100_000:
                summary.append(f"foon_like 1e5 ({obj}): {n_opt}/{len(gids)} optimal, max query "
                               f"{max(walls) * 1e3:.1f} ms (target < 1 s), generation {gen_s:.2f} s")
    md += ["## Synthetic `foon_like` (seeded, strict semantics, random rates per motion)",
           "",
           f"`foon_like(n, seed={seed})`; Context = `Context(...).prepare()` (semantics compiled, rates); problem = "
           "the goal-independent `PlanningProblem` + forward reachability (built once, shared by all queries). "
           f"{n_goals} goals evenly spaced over the recipe list; query times are medians of {repeat} runs "
           "after one warm-up (wall time of `retrieve`, with validation).", ""]
    md += table(["units", "objective", "objects", "goals", "generate s", "Context s", "problem + reach s",
                 "reachable units / objects", "relevant units median / max", "optimal", "query median ms",
                 "query max ms", "1e5 target (< 1 s, optimal)"], table_rows)
    md += ["", "Per goal (objective `units`; heuristic sizes with `!` cannot run):", ""]
    md += table(["units", "goal", "status", "ILP", "IDDFS", "H1", "H2", "IDDFS-full", "proof", "model units",
                 "build ms", "compile ms", "solve ms", "wall ms"], goal_rows)
    md.append("")


def uniform_section(plan, rows, inst, md, summary, seed=1):
    table_rows = []
    for n, n_goals, limit in plan:
        log(f"uniform {n}: generating")
        t0 = time.perf_counter()
        foon, kitchen, goals = uniform(n, seed)
        gen_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        ctx = Context(foon, kitchen, uniform_profile(), "strict").prepare()
        reached, usable = forward_reachable(ctx.problem(foon.object_id[goals[0]]))
        ctx_s = time.perf_counter() - t0
        pick = np.unique(np.linspace(0, len(goals) - 1, min(n_goals, len(goals))).astype(int)).tolist()
        statuses, walls = [], []
        for i in pick:
            g = goals[i]
            gid = foon.object_id[g]
            log(f"uniform {n}: {g.describe()} (time limit {limit} s)")
            t0 = time.perf_counter()
            res = retrieve(ctx, gid, "ilp", time_limit=limit)
            wall = time.perf_counter() - t0
            tm = res.timings
            extra = heuristic_columns(ctx, gid, res, where=f"uniform {n} {g.describe()}")
            row = ilp_row("uniform", f"n={n} seed={seed}", "strict", "units", g.describe(), res, wall, res.seconds,
                          tm.get("build_s"), tm.get("compile_s"), tm.get("solve_s"), time_limit_s=limit, **extra)
            rows.append(row)
            statuses.append(res.status)
            walls.append(wall)
            st = res.stats
            table_rows.append([f"{n:,}", g.describe(), limit, res.status.value, row["units"],
                               fmt(st.get("best_bound")), fmt(st.get("gap"), 3), fmt(st.get("heuristic_value")),
                               row["iddfs_units"], row["h1_units"], row["h2_units"], row["iddfs_full_units"],
                               st.get("units_in_model", ""), st.get("n_vars", ""), row["build_ms"],
                               row["compile_ms"], row["solve_ms"], ms(wall)])
        n_opt = sum(s is Status.OPTIMAL for s in statuses)
        inst.append({"section": "uniform", "instance": f"n={n} seed={seed} ilp units, time limit {limit} s",
                     "n_units": foon.n_units, "n_objects": foon.n_objects, "goals_total": len(goals),
                     "goals_queried": len(pick), "semantics": "strict", "load_s": f"{gen_s:.3f}",
                     "problem_s": f"{ctx_s:.3f}", "reachable_units": int(usable.sum()),
                     "reachable_objects": int(reached.sum()), "optimal": n_opt,
                     "unreachable": sum(s is Status.UNREACHABLE for s in statuses), "other": len(pick) - n_opt,
                     "total_s": f"{sum(walls):.3f}", "query_median_ms": ms(med(walls)),
                     "query_max_ms": ms(max(walls))})
        summary.append(f"uniform {n}: {n_opt}/{len(pick)} optimal within {limit} s "
                       f"({', '.join(s.value for s in statuses)})")
    md += ["## Synthetic `uniform` (hard: 1-5 inputs per unit, 1-4 producers per object), with a time limit",
           "",
           f"`uniform(n, seed={seed})`, strict semantics, objective `units`, one run per goal (time-limited "
           "runs are not repeated). `bound` is the solver's proved lower bound, `gap` = (units - bound) / units, "
           "`Knuth` the cheapest-tree upper bound the MIP starts from. The time limit covers the whole query, "
           "model building included.", ""]
    md += table(["units", "goal", "limit s", "status", "ILP", "bound", "gap", "Knuth", "IDDFS", "H1", "H2",
                 "IDDFS-full", "model units", "vars", "build ms", "compile ms", "solve ms", "wall ms"], table_rows)
    md.append("")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="timed runs per query after one warm-up (default 7)")
    ap.add_argument("--repeat-foon111", type=int, default=3,
                    help="timed runs per foon-111 query (default 3: its queries solve MIPs of seconds)")
    ap.add_argument("--quick", action="store_true", help="2 repeats, foon_like <= 1e4, uniform 1e3 only")
    add_out_argument(ap)
    args = ap.parse_args(argv)
    repeat = 2 if args.quick and args.repeat == 7 else max(1, args.repeat)
    run = start("bench_ilp", args, argv)
    dataset.cache_clear()                    # load times measured here, not in an earlier call
    CHECKS.clear()
    rows, inst, summary = [], [], []
    md = [f"# ILP retriever: speed and proofs ({'quick' if args.quick else 'full'} run, repeat {repeat})", "",
          provenance(run), ""]
    t_all = time.perf_counter()
    foon_like_sizes = [1000, 10_000] if args.quick else [1000, 10_000, 100_000]
    uniform_plan = [(1000, 3, 5.0)] if args.quick else [(1000, 5, 10.0), (10_000, 3, 30.0)]
    sections = [lambda: course_section(repeat, rows, inst, md, summary, run),
                lambda: foon111_section(min(repeat, max(1, args.repeat_foon111)), rows, inst, md, summary, run),
                lambda: synthetic_section(foon_like_sizes, repeat, rows, inst, md, summary),
                lambda: uniform_section(uniform_plan, rows, inst, md, summary)]
    for section in sections:
        section()
        write_results(run, rows, inst, md)     # after each section: a crash keeps what was measured
    md += ["## Checks", "", f"Status checks failed: {len(CHECKS)}" + ("" if not CHECKS else ":"), ""]
    md += [f"- {c}" for c in CHECKS]
    md += ["", f"Whole benchmark: {time.perf_counter() - t_all:.1f} s."]
    write_results(run, rows, inst, md)
    run.finish(summary=summary, checks_failed=list(CHECKS),
               synthetic={"foon_like": {"sizes": foon_like_sizes, "seed": 1},
                          "uniform": [{"units": n, "goals": g, "time_limit": t, "seed": 1}
                                      for n, g, t in uniform_plan]})
    print("\n".join(summary))
    print(f"status checks failed: {len(CHECKS)}" + "".join(f"\n  {c}" for c in CHECKS))
    return 1 if CHECKS else 0


if __name__ == "__main__":
    sys.exit(main())
