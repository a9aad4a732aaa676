"""Speed to the floor (issue 12, items 1, 2, 3 and 5): loading, validation and start-up, each beside
its baseline in the same run, and the same measurements on the code before this work.

    python experiments/bench_speed.py [--repeat N] [--before REF] [--no-before] [--out DIR]

Sections, each measured by a child process (so that ours and the code before run the same
measuring code; one child per code, one after the other, within this run):

* ``load``: course-2021-10's FOON.txt read by ``read_foon`` (every check and warning) against a
  plain line-splitting parser run interleaved in the same process, written as the peer programs
  write theirs (one object per O line, one unit per block, no checks, no de-duplication, no ids);
  and a repeated load from the cache of read FOONs (keyed by the files' content), alone (its sizes
  ready; its objects and its lists of ids made on first use), with its four lists of ids made
  (``cached+ids``: what a parse returns ready, so the fair one against parsing), and with the
  first use of every object and unit.
  CPU time of the process (``time.process_time``), medians of ``--repeat`` interleaved rounds.
* ``validate``: ``retrieve()`` (search, validation on the FOON's ids, the result) against the bare
  search function, greek salad and ice, h2/h1/iddfs, medians of wall time; and the course
  programs' style of the same search (the baseline of ``bench_retrieval.py``: linear kitchen
  scans over dicts) as a stand-in for the peer programs, which are not here.
* ``startup``: whole processes, ``foon-opt --help`` (and which heavy modules it imported) and
  ``foon-opt retrieve --method h2`` on course-2021-10 (cache warm, and ``--no-cache``), CPU of the
  child processes, medians.
* ``optima``: every course goal by ilp (units, status), h1, h2 and iddfs (unit ids), and both
  semantics' verdicts, which must be the same for both codes (exit 1 otherwise).

``--before REF`` (default ``main``): the code before, checked out at that commit in a temporary git
worktree (removed afterwards) and run with ``PYTHONPATH`` at its ``src``; ``--no-before`` skips it.
Writes speed.csv, speed.md and bench_speed.run.json into ``--out`` (default: a new folder under
experiments/runs/; the committed results only with ``--out experiments/results``).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
COLUMNS = ["section", "case", "code", "median_ms", "baseline", "baseline_ms", "ratio", "runs", "note"]
HEAVY = ("numpy", "scipy", "cvxpy", "highspy", "clarabel", "networkx", "matplotlib")
GOALS = ("greek salad", "ice")


# ----------------------------------------------------------------------------- the plain parser
class _PlainObject:
    """The peers' object: label, states, ingredients, container, motion flag (a plain class)."""

    def __init__(self, label):
        self.label, self.states, self.ingredients, self.container, self.moving = label, [], [], None, "0"


class _PlainUnit:
    """The peers' unit: input objects, output objects, motion, id."""

    def __init__(self):
        self.inputs, self.outputs, self.motion, self.id = [], [], None, None


def plain_parse(path) -> list:
    """The peer programs' reading of a FOON text file: split each line on TAB, one object per
    O line, one unit per ``//`` block; no checks, no de-duplication, no ids."""
    units = []
    unit, obj, is_input = _PlainUnit(), None, True
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("//"):
                if obj is not None:
                    unit.outputs.append(obj)
                    obj = None
                if unit.motion is not None:
                    units.append(unit)
                    unit = _PlainUnit()
                is_input = True
                continue
            parts = line.split("\t")
            if len(parts) < 2:
                continue
            word = parts[1].lower().rstrip()
            tag = line[0]
            if tag == "O":
                if obj is not None:
                    (unit.inputs if is_input else unit.outputs).append(obj)
                obj = _PlainObject(word)
                if len(parts) > 2:
                    obj.moving = parts[2].rstrip()
            elif tag == "S":
                if len(parts) > 2:
                    rel = parts[2].rstrip()
                    if rel.startswith("{"):
                        obj.ingredients = rel[1:-1].split(",")
                    elif rel.startswith("["):
                        obj.container = rel[1:-1]
                else:
                    obj.states.append(word)
            elif tag == "M":
                unit.inputs.append(obj)
                obj, is_input = None, False
                unit.motion = word
    return units


# ----------------------------------------------------------------------------- the child
def _medians(fns: dict, rounds: int, clock) -> dict:
    times = {k: [] for k in fns}
    for _ in range(rounds):
        for k, fn in fns.items():
            t0 = clock()
            fn()
            times[k].append(clock() - t0)
    return {k: statistics.median(v) * 1e3 for k, v in times.items()}


def _ids(foon) -> tuple:
    """The FOON's four lists of ids (a cached FOON may make them on first use)."""
    return foon.unit_inputs, foon.unit_outputs, foon.producers, foon.consumers


def child(repeat: int, shared: Path) -> dict:
    """Every in-process measurement, on whichever foon_opt ``PYTHONPATH`` gives."""
    import inspect

    import foon_opt
    from foon_opt.io.foonfile import read_foon
    from foon_opt.retrieval import RETRIEVERS
    from foon_opt.retrieval.greedy import heuristic1, heuristic2
    from foon_opt.retrieval.iddfs import iddfs

    sys.path.insert(0, str(HERE))
    from bench_retrieval import baseline, course_style

    course = shared / "foon" / "course-2021-10"
    foon_txt = course / "FOON.txt"
    quiet = lambda m: None  # noqa: E731
    out: dict = {"code": str(Path(foon_opt.__file__).resolve().parent)}
    has_cache = "cache" in inspect.signature(read_foon).parameters
    import numpy  # noqa: F401  (both codes' loads run with numpy imported, as in every real use)

    fns = {"plain": lambda: plain_parse(foon_txt), "parse": lambda: read_foon(foon_txt, warn=quiet)}
    if has_cache:
        read_foon(foon_txt, warn=quiet, cache=True)            # the entry the repeated loads read
        fns["cached"] = lambda: read_foon(foon_txt, warn=quiet, cache=True)
        fns["cached+ids"] = lambda: _ids(read_foon(foon_txt, warn=quiet, cache=True))
        fns["cached+use"] = lambda: read_foon(foon_txt, warn=quiet, cache=True).units
    out["load"] = _medians(fns, repeat, time.process_time)
    load = {"warn": quiet, "semantics": "course"}
    ws_fns = {"workspace": lambda: foon_opt.load(course, **load, **({"cache": False} if has_cache else {}))}
    if has_cache:
        ws_fns["workspace cached"] = lambda: foon_opt.load(course, **load)
    out["workspace"] = _medians(ws_fns, max(repeat // 3, 1), time.process_time)

    ws = foon_opt.load(course, **load)
    ctx = ws.context().prepare()
    data = course_style(ctx)
    bare = {"h2": heuristic2, "h1": heuristic1, "iddfs": iddfs}
    rows = []
    n = repeat * 20
    for label in GOALS:
        g = ws.goal_id(label)
        for m, fn in bare.items():
            res = RETRIEVERS[m](ctx, g)
            t = _medians({"bare": lambda: fn(ctx, g), "retrieve": lambda: RETRIEVERS[m](ctx, g),
                          "course style": lambda: baseline(ctx, g, m, data)}, n, time.perf_counter)
            rows.append({"goal": label, "method": m, "units": res.n_units if res.status.has_tree else None,
                         "valid": res.validity[ctx.semantics.value].valid, **t})
    out["validate"] = rows

    optima = {}
    for g in ws.all_goals():
        gid = ws.goal_id(g)
        row = {}
        for m in ("iddfs", "h1", "h2", "ilp"):
            r = ws.retrieve(gid, m)
            # no tree: None (the code before 2026-12-24 gave 0), so the two runs compare equal
            course = r.validity["course"].valid
            # a tree that cannot run was 'feasible' before 2026-12-24 (it is 'cannot_run' now)
            status = "cannot_run" if r.status.value == "feasible" and not course else r.status.value
            row[m] = {"status": status, "units": r.n_units if r.status.has_tree else None, "ids": sorted(r.unit_ids) if m != "ilp" else None,
                      "course": course, "strict": r.validity["strict"].valid}
        optima[g.label] = row
    out["optima"] = optima
    return out


# ----------------------------------------------------------------------------- the parent
def run_child(pythonpath: Path | None, repeat: int, env_extra: dict) -> dict:
    from foon_opt.defaults import shared_dir
    env = dict(os.environ, FOON_SHARED=str(shared_dir()), **env_extra)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath) + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--child", "--repeat", str(repeat)],
                         capture_output=True, text=True, env=env, timeout=3600)
    if out.returncode != 0:
        raise RuntimeError(f"child failed ({pythonpath}):\n{out.stderr[-3000:]}")
    return json.loads(out.stdout)


def process_cpu(argv: list[str], env: dict, repeat: int) -> tuple[float, float, str]:
    """Median CPU (user + system) and wall milliseconds of a whole process, and its stderr."""
    cpu, wall = [], []
    err = ""
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        p = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=600)
        wall.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        err = p.stderr
        if p.returncode not in (0, 1):
            raise RuntimeError(f"{argv} exited {p.returncode}: {p.stderr[-2000:]}")
    return statistics.median(cpu) * 1e3, statistics.median(wall) * 1e3, err


PROBE = ("import json, sys\nfrom foon_opt.cli import main\ntry:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
         "print(json.dumps(sorted(m for m in %r if m in sys.modules)), file=sys.stderr)\n" % (HEAVY,))


def startup(pythonpath: Path | None, course: Path, repeat: int, cache_dir: str) -> dict:
    env = dict(os.environ, FOON_OPT_CACHE_DIR=cache_dir)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath) + os.pathsep + env.get("PYTHONPATH", "")
    py = [sys.executable, "-c", PROBE]
    out = {}
    cpu, wall, err = process_cpu([*py, "--help"], env, repeat)
    out["help"] = {"cpu_ms": cpu, "wall_ms": wall, "heavy": json.loads(err.strip().splitlines()[-1])}
    query = ["retrieve", "--data", str(course), "--goal", "greek salad", "--method", "h2", "-q"]
    process_cpu([*py, *query], env, 1)                                   # the cache entry, if any
    cpu, wall, err = process_cpu([*py, *query], env, repeat)
    out["retrieve h2"] = {"cpu_ms": cpu, "wall_ms": wall, "heavy": json.loads(err.strip().splitlines()[-1])}
    return out


def worktree(ref: str) -> tuple[Path, str]:
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", ref], capture_output=True, text=True,
                            check=True).stdout.strip()
    where = Path(tempfile.mkdtemp(prefix="foon_opt-before-")) / "tree"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(where), commit], check=True,
                   capture_output=True)
    return where, commit


def remove_worktree(where: Path) -> None:
    subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(where)], capture_output=True)
    shutil.rmtree(where.parent, ignore_errors=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15, help="rounds of the load measurements (15); the searches "
                    "run 20x as often, the processes a third as often")
    ap.add_argument("--before", default="main", help="the code before (a git ref; default main)")
    ap.add_argument("--no-before", action="store_true", help="measure only this code")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    sys.path.insert(0, str(HERE))
    from _common import add_out_argument
    add_out_argument(ap)
    args = ap.parse_args(argv)
    from foon_opt.defaults import shared_dir
    if args.child:
        print(json.dumps(child(args.repeat, shared_dir())))
        return 0

    from _common import log, markdown_table, provenance, start, shared
    from foon_opt.lab.grid import rows_to_csv

    run = start("bench_speed", args, argv)
    course = shared("course-2021-10")
    run.read(course / "FOON.txt", course / "kitchen.json", course / "goal_nodes.json", course / "motion.txt",
             course / "utensils.txt")
    cache_dir = tempfile.mkdtemp(prefix="foon_opt-bench-cache-")
    codes = {"after": None}
    before_commit = None
    tree = None
    if not args.no_before:
        tree, before_commit = worktree(args.before)
        codes["before"] = tree / "src"
    results = {}
    try:
        for name, path in codes.items():
            log(f"{name}: in-process measurements")
            results[name] = run_child(path, args.repeat, {"FOON_OPT_CACHE_DIR": cache_dir})
            log(f"{name}: whole processes")
            results[name]["startup"] = startup(path, course, max(args.repeat // 3, 1), cache_dir)
    finally:
        if tree is not None:
            remove_worktree(tree)
        shutil.rmtree(cache_dir, ignore_errors=True)

    rows = []
    for name, r in results.items():
        ld = r["load"]
        rows.append({"section": "load", "case": "read_foon course-2021-10 (parse)", "code": name,
                     "median_ms": ld["parse"], "baseline": "plain line parser", "baseline_ms": ld["plain"],
                     "ratio": ld["parse"] / ld["plain"], "runs": args.repeat, "note": "CPU ms"})
        for k in ("cached", "cached+ids", "cached+use"):
            if k in ld:
                rows.append({"section": "load", "case": f"read_foon course-2021-10 ({k})", "code": name,
                             "median_ms": ld[k], "baseline": "parse (same run)", "baseline_ms": ld["parse"],
                             "ratio": ld[k] / ld["parse"], "runs": args.repeat,
                             "note": {"cached": "the load alone (what a use needs is made on first use)",
                                      "cached+ids": "and the four lists of ids made",
                                      "cached+use": "every object and unit built"}[k]})
        for k, v in r["workspace"].items():
            rows.append({"section": "load", "case": f"foon_opt.load course-2021-10 ({k})", "code": name,
                         "median_ms": v, "runs": max(args.repeat // 3, 1), "note": "CPU ms; kitchen, goals, profile too"})
        for v in r["validate"]:
            case = f"{v['goal']} {v['method']} ({v['units']} units)"
            rows.append({"section": "validate", "case": case, "code": name, "median_ms": v["retrieve"],
                         "baseline": "bare search", "baseline_ms": v["bare"], "ratio": v["retrieve"] / v["bare"],
                         "runs": args.repeat * 20, "note": f"valid {v['valid']}"})
            rows.append({"section": "validate", "case": case, "code": name, "median_ms": v["retrieve"],
                         "baseline": "course-style search", "baseline_ms": v["course style"],
                         "ratio": v["retrieve"] / v["course style"], "runs": args.repeat * 20,
                         "note": "stand-in for the peer programs"})
        for k, v in r["startup"].items():
            rows.append({"section": "startup", "case": f"foon-opt {k}", "code": name, "median_ms": v["cpu_ms"],
                         "runs": max(args.repeat // 3, 1),
                         "note": f"CPU ms (wall {v['wall_ms']:.0f}); heavy modules: {', '.join(v['heavy']) or 'none'}"})
    mismatch = []
    if "before" in results:
        a, b = results["after"]["optima"], results["before"]["optima"]
        mismatch = [f"{g}/{m}" for g in a for m in a[g] if a[g][m] != b.get(g, {}).get(m)]
    invalid = [f"{g}/{m}" for g, row in results["after"]["optima"].items() for m, v in row.items()
               if v["status"] in ("optimal", "feasible") and not v["course"]]

    def r3(x):
        return None if x is None else round(x, 4)

    for row in rows:
        for k in ("median_ms", "baseline_ms", "ratio"):
            row[k] = r3(row.get(k))
    run.write("speed.csv", rows_to_csv(rows, COLUMNS))

    def get(section, case, code, field="median_ms", baseline=None):
        for row in rows:
            if row["section"] == section and row["case"] == case and row["code"] == code and \
                    (baseline is None or row["baseline"] == baseline):
                return row[field]
        return None

    md = ["# Speed to the floor: loading, validation, start-up (issue 12, items 1, 2, 3, 5)", "", provenance(run), "",
          f"The code before: {'not measured (--no-before)' if before_commit is None else f'`{args.before}` at {before_commit[:12]}'}, "
          "run by the same measuring code in its own child process of this run; ratios compare measurements "
          "of one process. Load times are CPU time, searches wall time, processes the children's CPU.", ""]
    summary = []
    for name in results:
        ld = results[name]["load"]
        gs = next(v for v in results[name]["validate"] if v["goal"] == "greek salad" and v["method"] == "h2")
        ice = [v for v in results[name]["validate"] if v["goal"] == "ice"]
        st = results[name]["startup"]
        summary.append({"code": name, "parse_ms": r3(ld["parse"]), "plain_ms": r3(ld["plain"]),
                        "parse_vs_plain": r3(ld["parse"] / ld["plain"]),
                        "cached_ms": r3(ld.get("cached")), "parse_vs_cached": r3(ld["parse"] / ld["cached"]) if "cached" in ld else None,
                        "cached_ids_ms": r3(ld.get("cached+ids")),
                        "parse_vs_cached_ids": r3(ld["parse"] / ld["cached+ids"]) if "cached+ids" in ld else None,
                        "cached_use_ms": r3(ld.get("cached+use")),
                        "gs_h2_retrieve_us": r3(gs["retrieve"] * 1e3), "gs_h2_bare_us": r3(gs["bare"] * 1e3),
                        "gs_h2_ratio": r3(gs["retrieve"] / gs["bare"]),
                        "ice_retrieve_us": r3(min(v["retrieve"] for v in ice) * 1e3),
                        "ice_course_style_us": r3(min(v["course style"] for v in ice) * 1e3),
                        "help_cpu_ms": r3(st["help"]["cpu_ms"]), "help_heavy": ", ".join(st["help"]["heavy"]) or "none",
                        "h2_process_cpu_ms": r3(st["retrieve h2"]["cpu_ms"])})
    cols = list(summary[0])
    md += ["## Before and after (what this work bought)", ""] + markdown_table(summary, cols) + [""]
    md += ["Targets: parse_vs_plain <= 1.0; parse_vs_cached_ids >= 5 (the cached load with its four lists of ids "
           "made, the state a parse returns; `cached_ms` is the load alone, `cached_use_ms` adds building every "
           "object and unit); gs_h2_ratio <= 3; ice's retrieve() faster than the fastest peer's "
           "search (the peers are not here: `ice_course_style_us` is the course programs' style of the same "
           "search, the closest stand-in); `--help` imports no heavy module.", ""]
    md += ["## Every measurement", ""] + markdown_table(rows, COLUMNS) + [""]
    md += ["## Optima and verdicts", "",
           "The 25 course goals by iddfs, h1, h2 (unit ids) and ilp (status, units), both semantics' verdicts: "
           + ("not compared (no before)" if "before" not in results else
              "the same for both codes" if not mismatch else f"DIFFERENT: {', '.join(mismatch)}")
           + f"; trees the course semantics rejects: {', '.join(invalid) or 'none'}.", ""]
    run.write("speed.md", "\n".join(md))
    run.finish(summary=summary, optima_mismatch=mismatch, before=before_commit)
    print(json.dumps(summary, indent=1))
    return 1 if mismatch else 0


if __name__ == "__main__":
    sys.exit(main())
