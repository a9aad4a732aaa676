"""The foon-opt command line: parsing arguments and printing, nothing else.

Results go to stdout, logs and warnings to stderr. Exit status: 0 success (a tree that
runs / a tree returned), 1 no tree (or the tree cannot run), 2 bad input, 3 time limit
with no tree.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .errors import FoonError

EXAMPLES = {
    "info": "example: foon-opt info ../shared/foon/course-2021-10/FOON.txt --json",
    "validate": "example: foon-opt validate tree.txt --kitchen kitchen.json --goal macaroni --goals goal_nodes.json "
                "--utensils utensils.txt --semantics course",
    "compare": "example: foon-opt compare --foon $S/FOON.txt --kitchen $S/kitchen.json --goals $S/goal_nodes.json "
               "--profile $S/motion.txt --utensils $S/utensils.txt --trees ../shared/peer-outputs/ryanstapf+FOONSearch",
    "retrieve": "example: foon-opt retrieve --goal macaroni --method ilp --objective reliability -o macaroni.txt",
}


def _add_world(p: argparse.ArgumentParser, foon: bool = True, goal_required: bool = True) -> None:
    if foon:
        p.add_argument("--foon", nargs="+", metavar="FILE", help="FOON file(s) or folder(s) of subgraphs "
                       "(default: the embedded models/foon.txt)")
        p.add_argument("--format", default="auto", choices=["auto", "course", "official", "fig3", "json"],
                       help="force the FOON format (default: detect)")
    p.add_argument("--kitchen", metavar="FILE", help="objects on hand (default: models/kitchen.json)")
    p.add_argument("--goal", required=goal_required, metavar="LABEL",
                   help="the goal object's label" + ("" if goal_required else " (default: every goal of --goals)"))
    p.add_argument("--goals", metavar="FILE", help="goal_nodes.json/.txt giving the full goal object for the label")
    p.add_argument("--state", action="append", metavar="STATE", help="narrow the goal by a state (repeatable)")
    p.add_argument("--container", metavar="LABEL", help="narrow the goal by its container")
    p.add_argument("--utensils", metavar="FILE", help="utensils.txt for the course semantics (default: models/)")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")


def build_parser() -> argparse.ArgumentParser:
    from .retrieval import RETRIEVERS

    ap = argparse.ArgumentParser(prog="foon-opt", description="Task-tree retrieval from FOON knowledge graphs.")
    sub = ap.add_subparsers(dest="command", required=True)

    p = sub.add_parser("info", help="what a FOON holds", epilog=EXAMPLES["info"])
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--format", default="auto", choices=["auto", "course", "official", "fig3", "json"])
    p.add_argument("--json", action="store_true")

    p = sub.add_parser("validate", help="can this task tree run?", epilog=EXAMPLES["validate"])
    p.add_argument("tree", metavar="TREE", help="a task-tree file (course text format, or any FOON format)")
    _add_world(p, foon=False)
    p.add_argument("--semantics", default="strict", choices=["strict", "course"])

    p = sub.add_parser("retrieve", help="retrieve a task tree for a goal", epilog=EXAMPLES["retrieve"])
    _add_world(p)
    p.add_argument("--profile", metavar="FILE", help="motion success rates (default: models/profile.txt)")
    p.add_argument("--semantics", default="course", choices=["course", "strict"])
    p.add_argument("--method", default="iddfs", choices=list(RETRIEVERS))
    p.add_argument("--h2-count", default="paper", choices=["paper", "inputs"],
                   help="Heuristic 2 counting rule (default: the paper's, inputs plus extra ingredients)")
    p.add_argument("--objective", default="units", choices=["units", "reliability", "inputs", "cost",
                                                             "units-reliability", "reliability-units"],
                   help="what --method ilp minimises (a-b: a first, then b among the a-optimal trees)")
    p.add_argument("--costs", metavar="FILE", help="motion<TAB>cost table for --objective cost")
    p.add_argument("--time-limit", type=float, metavar="S", help="solver time limit in seconds (ilp)")
    p.add_argument("--mip-gap", type=float, metavar="G", help="relative gap at which the solver may stop (ilp)")
    p.add_argument("-o", "--output", metavar="TREE", help="write the tree in the course text format")
    p = sub.add_parser("compare", help="every method (and other programs' tree files) against the proven optimum",
                       epilog=EXAMPLES["compare"])
    _add_world(p, goal_required=False)
    p.add_argument("--profile", metavar="FILE", help="motion success rates (default: models/profile.txt)")
    p.add_argument("--semantics", default="course", choices=["course", "strict"])
    p.add_argument("--method", action="append", metavar="M",
                   help="methods to compare (repeatable; ilp:OBJECTIVE for the ILP); default: all")
    p.add_argument("--tree", action="append", default=[], metavar="NAME=PATH",
                   help="a tree file to score as a column; PATH may contain {goal} (repeatable)")
    p.add_argument("--trees", action="append", default=[], metavar="DIR",
                   help="a folder of tree files named PREFIX<goal label>.txt; each prefix becomes a column")
    p.add_argument("--time-limit", type=float, metavar="S", help="ILP time limit per solve")
    p.add_argument("--csv", action="store_true", help="CSV on stdout")
    return ap


# -- shared loading ------------------------------------------------------------------------------

def _load_world(args, need_foon: bool = True):
    from .defaults import default_paths
    from .io.foonfile import read_foon
    from .io.kitchen import read_goals, read_kitchen
    from .io.profile import read_profile, read_utensils

    d = default_paths()
    embedded = not getattr(args, "foon", None)
    foon = read_foon(d["foon"] if embedded else args.foon, getattr(args, "format", "auto")) if need_foon else None
    kitchen = frozenset(read_kitchen(args.kitchen or d["kitchen"]))
    goals = read_goals(args.goals) if args.goals else (read_goals(d["goals"]) if embedded and need_foon else None)
    utensils = read_utensils(args.utensils) if args.utensils else (read_utensils(d["utensils"]) if embedded else frozenset())
    profile = None
    if hasattr(args, "profile"):
        profile = read_profile(args.profile or d["profile"]) if (args.profile or embedded) else None
    return foon, kitchen, goals, utensils, profile


def _dump(obj) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, sort_keys=False) + "\n")


# -- commands --------------------------------------------------------------------------------------

def cmd_info(args) -> int:
    from .io.foonfile import read_foon

    foon = read_foon(args.files, args.format)
    cyc = foon.cycles()
    info = {"files": len(foon.sources), "dialects": foon.dialects, "units": foon.n_units,
            "duplicates_dropped": foon.duplicates_dropped, "objects": foon.n_objects,
            "motions": len(foon.motions), "motion_labels": len({u.motion for u in foon.units}),
            "leaves": len(foon.leaves), "self_loop_units": len(foon.self_loops),
            "cycle_components": cyc["components"], "largest_cycle_component": cyc["largest"],
            "goal_marked_objects": len(foon.goals)}
    if args.json:
        _dump(info)
    else:
        width = max(map(len, info))
        for k, v in info.items():
            print(f"{k.replace('_', ' '):<{width}}  {v if not isinstance(v, list) else ', '.join(v)}")
    return 0


def cmd_validate(args) -> int:
    from .foon import Foon
    from .goals import resolve_goal
    from .io.foonfile import read_parsed
    from .semantics import Semantics
    from .validate import validate

    _, kitchen, goals, utensils, _ = _load_world(args, need_foon=False)
    units = read_parsed(args.tree).units
    universe = Foon.from_units(units)
    goal = resolve_goal(universe, args.goal, goals, args.state, args.container) if goals is None else None
    if goal is None:
        goal = _goal_from_file(goals, args)
    reports = {s: validate(units, kitchen, goal, s, utensils) for s in Semantics}
    main = reports[Semantics.parse(args.semantics)]
    if args.json:
        _dump({"tree": args.tree, "goal": goal.to_dict(), "semantics": main.semantics.value,
               "valid": main.valid, "reports": {s.value: r.to_dict() for s, r in reports.items()}})
        return 0 if main.valid else 1
    print(f"tree      {args.tree} ({len(units)} units)")
    print(f"goal      {goal.describe()}")
    for s, r in reports.items():
        mark = "*" if r is main else " "
        verdict = "CAN RUN" if r.valid else "CANNOT RUN"
        extra = (" (file order works)" if r.file_order_ok else " (needs reordering)") if r.valid else f": {r.reason}"
        print(f"{mark}{s.value:<8} {verdict}{extra}")
        for p in r.problems[1:6]:
            print(f"          also: {p.message}")
    if main.valid:
        print("\nexecution order (" + main.semantics.value + "):")
        for step, i in enumerate(main.order, 1):
            print(f"  {step:>3}. unit {i + 1}: {units[i].describe()}")
    for rem in main.remarks:
        print(f"note: {rem.message}")
    return 0 if main.valid else 1


def _goal_from_file(goals, args):
    from .errors import AmbiguousGoalError, UnknownGoalError
    from .goals import _narrow

    label = args.goal.strip().lower()
    hits = _narrow([g for g in goals if g.label == label], args.state, args.container)
    if not hits:
        raise UnknownGoalError(label, [g.label for g in goals], "Pick a label from the goal file")
    if len(hits) > 1:
        raise AmbiguousGoalError(label, [g.describe() for g in hits])
    return hits[0]


def format_result(res) -> str:
    lines = [f"method    {res.method} ({res.semantics.value} semantics)",
             f"goal      {res.goal.describe()}",
             f"status    {res.status.value}: {res.message}"]
    if res.status.has_tree:
        lines.append(f"units     {res.n_units}   reliability {res.reliability:.6g}   total inputs {res.total_inputs}"
                     f"   search {res.seconds * 1e3:.3f} ms")
        for name, rep in res.validity.items():
            lines.append(f"valid     {name:<7} " + ("yes" if rep.valid else f"NO: {rep.reason}"))
        lines.append("")
        if not res.units:
            lines.append("  the goal is already in the kitchen: nothing to do")
        for step, u in enumerate(res.units, 1):
            ins = ", ".join(o.describe() for o in u.inputs)
            outs = ", ".join(o.describe() for o in u.outputs)
            lines.append(f"  {step:>3}. {u.motion}: {ins} -> {outs}")
    elif res.blockers:
        lines.append("blocking objects:")
        lines += [f"  - {b.describe()}" for b in res.blockers]
    stats = ", ".join(f"{k} {v}" for k, v in res.stats.items() if v is not None)
    if stats:
        lines.append(f"search    {stats}")
    return "\n".join(lines)


def cmd_retrieve(args) -> int:
    from .goals import resolve_goal
    from .io.text import write_text
    from .retrieval import retrieve
    from .retrieval.context import Context
    from .retrieval.result import Status

    foon, kitchen, goals, utensils, profile = _load_world(args)
    goal = resolve_goal(foon, args.goal, goals, args.state, args.container)
    ctx = Context(foon, kitchen, profile, args.semantics, utensils)
    options = {"count": args.h2_count} if args.method == "h2" else {}
    if args.method == "ilp":
        from .io.profile import read_costs
        options = {"objective": args.objective, "time_limit": args.time_limit, "mip_gap": args.mip_gap,
                   "costs": read_costs(args.costs) if args.costs else None}
    res = retrieve(ctx, foon.object_id[goal], args.method, **options)
    if args.output and res.status.has_tree:
        write_text(res.units, args.output)
        print(f"wrote {len(res.units)} units to {args.output}", file=sys.stderr)
    elif args.output:
        print(f"no tree, so {args.output} was not written", file=sys.stderr)
    if args.json:
        _dump(res.to_dict())
    else:
        print(format_result(res))
    if res.status.has_tree:
        return 0
    return 3 if res.status is Status.TIME_LIMIT_NO_TREE else 1


def cmd_compare(args) -> int:
    from pathlib import Path

    from .analysis.compare import DEFAULT_METHODS, compare, format_csv, format_table, tree_files
    from .errors import FoonError
    from .goals import resolve_goal
    from .retrieval.context import Context

    foon, kitchen, goals, utensils, profile = _load_world(args)
    if args.goal:
        chosen = [resolve_goal(foon, args.goal, goals, args.state, args.container)]
    elif goals is not None:
        chosen = [g for g in goals if g in foon.object_id]
        missing = [g.describe() for g in goals if g not in foon.object_id]
        if missing:
            print(f"warning: {len(missing)} goals are not objects of this FOON: {'; '.join(missing[:5])}",
                  file=sys.stderr)
    else:
        raise FoonError("compare needs --goal LABEL or --goals FILE")
    trees: dict[str, dict[str, Path]] = {}
    for spec in args.tree:
        name, sep, pattern = spec.partition("=")
        if not sep or not name or not pattern:
            raise FoonError(f"--tree expects NAME=PATH, got {spec!r}")
        trees[name] = {g.label: Path(pattern.format(goal=g.label)) for g in chosen
                       if Path(pattern.format(goal=g.label)).is_file()}
        if not trees[name]:
            raise FoonError(f"--tree {spec}: no such file for any goal (use {{goal}} in PATH for several goals)")
    for folder in args.trees:
        if not Path(folder).is_dir():
            raise FoonError(f"--trees {folder}: not a folder")
        found = tree_files(folder, chosen)
        if not found:
            raise FoonError(f"--trees {folder}: no file named after a goal label (PREFIX<goal>.txt)")
        for name, files in found.items():
            trees[name if name not in trees else f"{Path(folder).name}/{name}"] = files
    ctx = Context(foon, kitchen, profile, args.semantics, utensils)
    rows = compare(ctx, chosen, tuple(args.method or DEFAULT_METHODS), trees, args.time_limit)
    if args.json:
        _dump({"semantics": args.semantics, "rows": [r.to_dict() for r in rows]})
    elif args.csv:
        sys.stdout.write(format_csv(rows))
    else:
        print(format_table(rows))
    return 0


COMMANDS = {"compare": cmd_compare, "info": cmd_info, "validate": cmd_validate, "retrieve": cmd_retrieve}


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except BrokenPipeError:
        # The reader went away (``| head``): not an error; keep Python from complaining at exit.
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (FoonError, ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
