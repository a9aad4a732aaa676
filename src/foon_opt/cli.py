"""The foon-opt command line: parsing arguments and printing, nothing else.

Results go to stdout, logs and warnings to stderr. Exit status: 0 success (a tree that
runs / a tree returned), 1 no tree (or the tree cannot run), 2 bad input, 3 time limit
with no tree, 4 (render) a picture was asked for but Graphviz is missing: DOT written instead.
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
    "explain": "example: foon-opt explain --goal macaroni --kitchen models/kitchen-bare.json",
    "pareto": "example: foon-opt pareto --goal 'whipped cream'",
    "retrieve": "example: foon-opt retrieve --goal macaroni --method ilp --objective reliability -o macaroni.txt\n"
                "         foon-opt retrieve --goal 'whipped cream' --method h1 --steps",
    "render": "example:  foon-opt render --goal 'tea cup' --method ilp -o tea.svg\n"
              "          foon-opt render --tree greek.txt --goals $S/goal_nodes.json --goal 'greek salad' -o greek.png\n"
              "          foon-opt render --around 'mixing bowl' --levels 1 -o bowl.svg\n"
              "Without -o the DOT text goes to stdout. Exit 4: Graphviz (the graphviz package or the 'dot'\n"
              "program) is missing, so the DOT text was written beside the requested file instead.",
    "export": "example:  foon-opt export --format official -o foon.txt\n"
              "          foon-opt export --format graphml --foon $S/FOON.txt -o course.graphml\n"
              "          foon-opt export --format pddl --goal 'whipped cream' --prune -o pddl/\n"
              "          foon-opt export --format foon-json --goal macaroni --method ilp -o macaroni.json\n"
              "Without --method the whole FOON is exported (--prune: only the units relevant to --goal);\n"
              "with --method, the retrieved tree. pddl writes domain.pddl and problem.pddl into a folder,\n"
              "or FILE and FILE-problem.pddl; without -o everything goes to stdout.",
    "demo": "example: foon-opt demo            (pictures in a new temporary folder)\n"
            "         foon-opt demo --out demo/ --picture png",
}


def _add_world(p: argparse.ArgumentParser, foon: bool = True, goal_required: bool = True,
               format_flag: str = "--format") -> None:
    if foon:
        p.add_argument("--foon", nargs="+", metavar="FILE", help="FOON file(s) or folder(s) of subgraphs "
                       "(default: the embedded models/foon.txt)")
        p.add_argument(format_flag, dest="format", default="auto", choices=["auto", "course", "official", "fig3",
                                                                          "json"],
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

    def retrieval_options(p: argparse.ArgumentParser, method_default: str | None = "iddfs") -> None:
        p.add_argument("--profile", metavar="FILE", help="motion success rates (default: models/profile.txt)")
        p.add_argument("--semantics", default="course", choices=["course", "strict"])
        p.add_argument("--method", default=method_default, choices=list(RETRIEVERS),
                       help=f"the retriever (default: {method_default})" if method_default else
                       "retrieve a tree with this method and export it (default: export the whole FOON)")
        p.add_argument("--h2-count", default="paper", choices=["paper", "inputs"],
                       help="Heuristic 2 counting rule (default: the paper's, inputs plus extra ingredients)")
        p.add_argument("--objective", default="units", choices=["units", "reliability", "inputs", "cost",
                                                                 "units-reliability", "reliability-units"],
                       help="what --method ilp minimises (a-b: a first, then b among the a-optimal trees)")
        p.add_argument("--costs", metavar="FILE", help="motion<TAB>cost table for --objective cost")
        p.add_argument("--time-limit", type=float, metavar="S", help="solver time limit in seconds (ilp)")
        p.add_argument("--mip-gap", type=float, metavar="G", help="relative gap at which the solver may stop (ilp)")

    fmt = argparse.RawDescriptionHelpFormatter
    p = sub.add_parser("retrieve", help="retrieve a task tree for a goal", epilog=EXAMPLES["retrieve"],
                       formatter_class=fmt)
    _add_world(p)
    retrieval_options(p)
    p.add_argument("-o", "--output", metavar="TREE", help="write the tree in the course text format")
    p.add_argument("--steps", action="store_true",
                   help="print the tree as a numbered recipe (kitchen items first, one sentence a step)")
    p.add_argument("--k", type=int, metavar="N", help="the N best distinct trees for --objective (ilp; no-good cuts)")

    p = sub.add_parser("render", help="draw a task tree (or one object's neighbourhood) with Graphviz",
                       epilog=EXAMPLES["render"], formatter_class=fmt)
    _add_world(p, goal_required=False)
    retrieval_options(p)
    p.add_argument("--tree", metavar="FILE", help="draw this task-tree file instead of retrieving one")
    p.add_argument("--around", metavar="LABEL", help="draw the producers and consumers of the objects with this "
                   "label in the FOON (narrow with --state/--container)")
    p.add_argument("--levels", type=int, default=1, metavar="N", help="how many unit levels around --around (1)")
    p.add_argument("--max-units", type=int, default=60, metavar="N", help="at most N units around --around (60)")
    p.add_argument("--rankdir", choices=["TB", "LR", "BT", "RL"],
                   help="layout direction (default: TB for trees, LR for --around)")
    p.add_argument("-o", "--output", metavar="FILE", help="out.svg, out.png, out.pdf or out.dot (default: DOT on stdout)")

    p = sub.add_parser("export", help="write the FOON or a retrieved tree as official text, FOON JSON, GraphML, "
                       "PDDL or DOT", epilog=EXAMPLES["export"], formatter_class=fmt)
    p.add_argument("--format", dest="to", required=True, choices=["official", "foon-json", "graphml", "pddl", "dot"],
                   help="what to write")
    _add_world(p, goal_required=False, format_flag="--foon-format")
    retrieval_options(p, method_default=None)
    p.add_argument("--prune", action="store_true", help="whole FOON: keep only the units relevant to --goal "
                   "(reachable from the kitchen and on the way to the goal, as the ILP keeps them)")
    p.add_argument("-o", "--output", metavar="FILE|DIR", help="a file, or a folder (default: stdout)")

    p = sub.add_parser("demo", help="a guided run on the embedded models: two dishes, every method, pictures",
                       epilog=EXAMPLES["demo"], formatter_class=fmt)
    p.add_argument("--out", metavar="DIR", help="folder for the pictures (default: a new temporary folder)")
    p.add_argument("--picture", default="svg", choices=["svg", "png", "pdf", "dot"], help="picture format (svg)")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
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

    for name, helptext in (("explain", "why a goal is out of reach, and what to buy"),
                           ("pareto", "the front of fewest units against highest reliability")):
        p = sub.add_parser(name, help=helptext, epilog=EXAMPLES[name])
        _add_world(p)
        p.add_argument("--profile", metavar="FILE", help="motion success rates (default: models/profile.txt)")
        p.add_argument("--semantics", default="course", choices=["course", "strict"])
        p.add_argument("--time-limit", type=float, metavar="S", help="solver time limit in seconds")
        if name == "explain":
            p.add_argument("--prices", metavar="FILE",
                           help="object<TAB>price lines (label or full description); default 1 each")
            p.add_argument("--buyable", default="leaves", choices=["leaves", "unproduced"],
                           help="leaves: objects no unit makes; unproduced: also objects only self-loop units make")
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
    info = {"files": len(foon.sources), "dialects": list(foon.dialects), "units": foon.n_units,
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
    from .io.foonfile import read_parsed
    from .semantics import Semantics
    from .validate import validate

    _, kitchen, goals, utensils, _ = _load_world(args, need_foon=False)
    units = read_parsed(args.tree).units
    goal = _tree_goal(units, goals, args)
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


def format_result(res, recipe=None) -> str:
    """The retrieval report; with ``recipe`` (a :class:`~foon_opt.steps.Recipe`) the steps
    are sentences a person can follow instead of unit descriptions."""
    lines = [f"method    {res.method} ({res.semantics.value} semantics)",
             f"goal      {res.goal.describe()}",
             f"status    {res.status.value}: {res.message}"]
    if res.status.has_tree:
        lines.append(f"units     {res.n_units}   reliability {res.reliability:.6g}   total inputs {res.total_inputs}"
                     f"   search {res.seconds * 1e3:.3f} ms")
        for name, rep in res.validity.items():
            lines.append(f"valid     {name:<7} " + ("yes" if rep.valid else f"NO: {rep.reason}"))
        lines.append("")
        if recipe is not None:
            lines += recipe.lines()
        elif not res.units:
            lines.append("  the goal is already in the kitchen: nothing to do")
        for step, u in enumerate(res.units if recipe is None else (), 1):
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
    if args.k:
        return _print_alternatives(args, ctx, foon.object_id[goal])
    res = retrieve(ctx, foon.object_id[goal], args.method, **options)
    recipe = None
    if args.steps and res.status.has_tree:
        from .steps import result_recipe
        recipe = result_recipe(res, ctx)
    if args.output and res.status.has_tree:
        write_text(res.units, args.output)
        print(f"wrote {len(res.units)} units to {args.output}", file=sys.stderr)
    elif args.output:
        print(f"no tree, so {args.output} was not written", file=sys.stderr)
    shopping = None
    if res.status is Status.UNREACHABLE:
        from .analysis import shopping_list
        shopping = shopping_list(ctx, foon.object_id[goal])
    if args.json:
        d = res.to_dict()
        if shopping is not None:
            d["shopping_list"] = shopping.to_dict()
        if recipe is not None:
            d["recipe"] = recipe.to_dict()
        _dump(d)
    else:
        print(format_result(res, recipe))
        if shopping is not None:
            print(_shopping_line(shopping))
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


def _shopping_line(shop) -> str:
    if shop.status.has_tree and shop.purchases:
        items = "; ".join(o.describe() for o in shop.purchases)
        return f"to make it reachable, buy: {items} (then {len(shop.units)} units; see foon-opt explain)"
    return f"buying cannot help: {shop.message}"


def _print_alternatives(args, ctx, gid: int) -> int:
    from .analysis import k_best, pareto

    if args.command == "pareto":
        results = pareto(ctx, gid, time_limit=args.time_limit)
        title = "Pareto front: fewest units against highest reliability"
    else:
        if args.method != "ilp":
            raise ValueError("--k needs --method ilp")
        results = k_best(ctx, gid, args.k, args.objective, time_limit=args.time_limit)
        title = f"the {args.k} best distinct trees for '{args.objective}'"
    if args.json:
        _dump({"title": title, "results": [r.to_dict() for r in results]})
    else:
        print(title)
        for i, r in enumerate(results, 1):
            print(f"\n#{i} " + format_result(r))
    return 0 if results and results[0].status.has_tree else (3 if results and results[0].status.value ==
                                                              "time_limit_no_tree" else 1)


def cmd_pareto(args) -> int:
    from .goals import resolve_goal
    from .retrieval.context import Context

    foon, kitchen, goals, utensils, profile = _load_world(args)
    goal = resolve_goal(foon, args.goal, goals, args.state, args.container)
    return _print_alternatives(args, Context(foon, kitchen, profile, args.semantics, utensils), foon.object_id[goal])


def cmd_explain(args) -> int:
    from .analysis import shopping_list
    from .goals import resolve_goal
    from .io.profile import read_costs
    from .retrieval.context import Context

    foon, kitchen, goals, utensils, profile = _load_world(args)
    goal = resolve_goal(foon, args.goal, goals, args.state, args.container)
    ctx = Context(foon, kitchen, profile, args.semantics, utensils)
    prices = read_costs(args.prices) if args.prices else None
    shop = shopping_list(ctx, foon.object_id[goal], prices, args.time_limit, buyable=args.buyable)
    if args.json:
        _dump(shop.to_dict())
    else:
        print(f"goal      {goal.describe()}")
        print(f"status    {shop.status.value}: {shop.message}")
        if shop.reachable_without_purchases:
            print("nothing to buy: the goal is reachable from the kitchen")
        for o in shop.purchases:
            print(f"  buy: {o.describe()}")
        if shop.missing:
            print("objects no unit makes and the kitchen lacks:")
            print("\n".join(f"  - {o.describe()}" for o in shop.missing[:20]))
        if shop.self_loop_units:
            print("units that need their own output: " + ", ".join(
                f"{u + 1} ({foon.units[u].motion})" for u in shop.self_loop_units[:10]))
        if shop.cycle_objects:
            print(f"{len(shop.cycle_objects)} objects can only be made from each other (cyclic support), e.g.:")
            print("\n".join(f"  - {o.describe()}" for o in shop.cycle_objects[:5]))
        if shop.tree is not None and shop.tree.units:
            print("\nthe tree that then works:")
            print(format_result(shop.tree))
    return 0 if shop.status.has_tree else (3 if shop.status.value == "time_limit_no_tree" else 1)


# -- render, export, demo ------------------------------------------------------------------------

def _context(args):
    """Load the world of ``args`` and compile a retrieval context: (foon, ctx, goals)."""
    from .retrieval.context import Context

    foon, kitchen, goals, utensils, profile = _load_world(args)
    return foon, Context(foon, kitchen, profile, args.semantics, utensils), goals


def _retrieve(args, ctx, goals):
    """Run ``args.method`` for ``args.goal`` with the retrieve options: the Result."""
    from .goals import resolve_goal
    from .retrieval import retrieve

    goal = resolve_goal(ctx.foon, args.goal, goals, args.state, args.container)
    options = {"count": args.h2_count} if args.method == "h2" else {}
    if args.method == "ilp":
        from .io.profile import read_costs
        options = {"objective": args.objective, "time_limit": args.time_limit, "mip_gap": args.mip_gap,
                   "costs": read_costs(args.costs) if args.costs else None}
    return retrieve(ctx, ctx.foon.object_id[goal], args.method, **options)


def _no_tree_status(res) -> int:
    from .retrieval.result import Status

    return 3 if res.status is Status.TIME_LIMIT_NO_TREE else 1


def _tree_goal(units, goals, args):
    """The goal a tree file is meant to make: from --goals, or the label among the tree's objects."""
    from .foon import Foon
    from .goals import goal_from_file, resolve_goal

    if goals is not None:
        return goal_from_file(goals, args.goal, args.state, args.container)
    return resolve_goal(Foon.from_units(units), args.goal, None, args.state, args.container)


def _picture(graph, args, extra: dict) -> int:
    """Write ``graph`` where ``-o`` says (DOT on stdout without it); report; exit status."""
    from .render import write_picture

    dot = graph.to_dot()
    if not args.output:
        sys.stdout.write(dot)
        return 0
    outcome = write_picture(dot, args.output)
    c = graph.counts()
    if outcome.message:
        print(f"warning: {outcome.message}", file=sys.stderr)
    if args.json:
        _dump({**extra, "written": str(outcome.path), "format": outcome.format, "complete": outcome.complete,
               "message": outcome.message, "counts": c})
    else:
        print(f"wrote {outcome.path} ({c['motions']} motions, {c['objects']} objects, {c['tools']} tool uses)",
              file=sys.stderr)
    return 0 if outcome.complete else 4


def cmd_render(args) -> int:
    from .render import available_objects, neighbourhood_graph, output_format, tree_graph

    if args.tree and args.around:
        raise FoonError("give only one of --tree FILE and --around LABEL")
    if args.output:
        output_format(args.output)                    # a bad suffix stops before any work
    if args.tree:
        from .io.foonfile import read_parsed
        from .io.profile import read_profile
        from .validate import validate

        _, kitchen, goals, utensils, _ = _load_world(args, need_foon=False)
        units = read_parsed(args.tree).units
        goal = _tree_goal(units, goals, args) if args.goal else None
        note = ""
        if goal is not None:
            rep = validate(units, kitchen, goal, args.semantics, utensils)
            if rep.valid:
                units = [units[i] for i in rep.order]
            else:
                note = f"cannot run under {args.semantics}: {rep.reason}; drawn in file order"
                print(f"warning: the tree {note}", file=sys.stderr)
        profile = read_profile(args.profile) if args.profile else None
        rates = [profile.rate(u) for u in units] if profile else None
        title = f"{Path(args.tree).name}: {len(units)} units" + (f" ({note})" if note else "")
        g = tree_graph(units, goal=goal, rates=rates, title=title, rankdir=args.rankdir or "TB",
                       available=available_objects(units, kitchen, args.semantics))
        return _picture(g, args, {"tree": args.tree, "units": len(units)})
    if args.around:
        from .errors import UnknownGoalError
        from .goals import narrow

        foon, kitchen, goals, utensils, profile = _load_world(args)
        label = args.around.strip().lower()
        ids = foon.by_label.get(label)
        if not ids:
            raise UnknownGoalError(label, foon.by_label)
        objs = narrow([foon.objects[i] for i in ids], args.state, args.container)
        if not objs:
            raise UnknownGoalError(label, [foon.objects[i].describe() for i in ids],
                                   "No object with that label has those states/container")
        rates = [profile.rate(u) for u in foon.units] if profile else None
        g, hood = neighbourhood_graph(foon, [foon.object_id[o] for o in objs], args.levels, rates,
                                      args.max_units, args.rankdir or "LR")
        if hood.truncated:
            print(f"warning: {hood.truncated} more units are within {args.levels} level(s); drew the first "
                  f"{len(hood.unit_ids)} (raise --max-units)", file=sys.stderr)
        return _picture(g, args, {"around": label, "centres": len(hood.centres), "units": len(hood.unit_ids),
                                  "left_out": hood.truncated})
    if not args.goal:
        raise FoonError("render needs --goal LABEL (retrieve and draw), --tree FILE or --around LABEL")
    foon, ctx, goals = _context(args)
    res = _retrieve(args, ctx, goals)
    if not res.status.has_tree:
        print(format_result(res), file=sys.stderr)
        return _no_tree_status(res)
    runs = ", ".join(f"{k} {'yes' if v.valid else 'no'}" for k, v in res.validity.items())
    title = (f"{res.goal.label}: {res.method}, {res.n_units} units, reliability {res.reliability:.3g} "
             f"({res.semantics.value} semantics; runs under {runs})")
    g = tree_graph(res.units, goal=res.goal, rates=[ctx.rates[u] for u in res.unit_ids], title=title,
                   rankdir=args.rankdir or "TB", available=available_objects(res.units, ctx.kitchen, ctx.semantics))
    return _picture(g, args, {"method": res.method, "status": res.status.value, "units": res.n_units,
                              "reliability": res.reliability})


def cmd_export(args) -> int:
    from .goals import resolve_goal
    from .io.export import export_texts, relevant_unit_ids, write_export

    if args.json and not args.output:
        raise FoonError("--json reports the files written: give -o FILE or DIR too")
    if args.method and not args.goal:
        raise FoonError("--method retrieves a tree: give --goal LABEL too")
    if args.prune and (not args.goal or args.method):
        raise FoonError("--prune keeps the units of the whole FOON relevant to --goal: give --goal, not --method")
    foon, ctx, goals = _context(args)
    goal = foon.object_id[resolve_goal(foon, args.goal, goals, args.state, args.container)] if args.goal else None
    unit_ids = None
    what = f"the whole FOON ({foon.n_units} units)"
    if args.method:
        res = _retrieve(args, ctx, goals)
        if not res.status.has_tree:
            print(format_result(res), file=sys.stderr)
            return _no_tree_status(res)
        unit_ids = res.unit_ids
        what = f"the {res.method} tree ({res.n_units} units, {res.status.value})"
    elif args.prune:
        unit_ids = relevant_unit_ids(ctx, goal)
        what = f"the {len(unit_ids)} units relevant to the goal"
    rates = [ctx.rates[u] for u in (unit_ids if unit_ids is not None else range(foon.n_units))]
    texts = export_texts(args.to, foon, unit_ids, ctx, goal, rates)
    if not args.output:
        for part, text in texts.items():
            if part:
                sys.stdout.write(f";;; {part}.pddl\n")
            sys.stdout.write(text)
        return 0
    written = write_export(texts, args.to, args.output, "tree" if args.method else "foon")
    if args.json:
        _dump({"format": args.to, "what": what, "units": foon.n_units if unit_ids is None else len(unit_ids),
               "written": [str(w) for w in written]})
    else:
        print(f"wrote {what} as {args.to}: " + ", ".join(map(str, written)), file=sys.stderr)
    return 0


def cmd_demo(args) -> int:
    import tempfile

    from .demo import BEST_RULE, run_demo

    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="foon-opt-demo-"))
    out.mkdir(parents=True, exist_ok=True)
    report = run_demo(out, args.picture)
    if args.json:
        _dump(report.to_dict())
        return 0
    yes = {True: "yes", False: "no"}
    print(f"foon-opt demo: the embedded models/ FOON ({report.foon_units} units), a kitchen of "
          f"{report.kitchen_objects} objects, {report.semantics} semantics")
    for dish in report.dishes:
        print(f"\n== {dish.name}: {dish.goal.describe()}")
        print(f"  {'method':<16} {'units':>5} {'reliability':>11}  {'strict':<6} {'course':<6} status")
        for run in dish.runs:
            r = run.row
            units = "-" if r["units"] is None else str(r["units"])
            rel = "-" if r["reliability"] is None else f"{r['reliability']:.4f}"
            print(f"  {r['method']:<16} {units:>5} {rel:>11}  {yes[r['valid_strict']]:<6} "
                  f"{yes[r['valid_course']]:<6} {r['status']}")
        if dish.best is None:
            print("  no method found a tree")
            continue
        print(f"  best ({BEST_RULE}): {dish.best.method}")
        for line in dish.recipe.lines()[1:]:
            print("  " + line)
        pic = dish.picture
        print(f"  picture: {pic.path}" if pic.complete else f"  picture: {pic.message}")
    print("\nnext: foon-opt retrieve --goal 'whipped cream' --method ilp --objective reliability --steps")
    return 0


COMMANDS = {"compare": cmd_compare, "explain": cmd_explain, "pareto": cmd_pareto, "info": cmd_info, "validate": cmd_validate,
            "retrieve": cmd_retrieve, "render": cmd_render, "export": cmd_export, "demo": cmd_demo}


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
