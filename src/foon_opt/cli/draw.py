"""``render`` (a tree, or one object's neighbourhood, as a picture) and ``export`` (the FOON or
a tree for other tools)."""
from __future__ import annotations

import sys
from pathlib import Path

from ..errors import InputError
from ..io.files import make_folder
from ..planning.status import Status
from ..present.layout import LAYOUTS, RANKDIRS
from ..wording import WHY_WIDTH, counted, cut
from .asked import retrieve_one, step_rates
from .common import (
    EXIT_NO_GRAPHVIZ,
    EXIT_NO_TREE,
    EXIT_OK,
    Console,
    add_beyond,
    add_data,
    add_method,
    chosen_goals,
    dump,
    exit_code,
    label,
    load,
    method_options,
    positive_int,
    worst_exit,
)

EXAMPLES = {
    "render": "example:  foon-opt render --goal 'tea cup' --method ilp -o tea.svg\n"
              "          foon-opt render --tree greek.txt --data ../shared/foon/course-2021-10 --goal 'greek salad' -o greek.png\n"
              "          foon-opt render --around 'mixing bowl' --levels 1 -o bowl.svg\n"
              "          foon-opt render --data ../shared/foon/course-2021-10 --all-goals --method h2 -o pictures/\n"
              "          foon-opt render --data ../shared/foon/course-2021-10 --goal macaroni --method ilp "
              "--human-costs human-costs-course.txt --max-human 2 -o macaroni.svg\n"
              "Without -o the DOT text goes to stdout. Exit 4: Graphviz (the graphviz package or the 'dot'\n"
              "program) is missing, so the DOT text was written beside the requested file instead.",
    "export": "example:  foon-opt export --format official -o foon.txt\n"
              "          foon-opt export --format graphml --data ../shared/foon/course-2021-10 -o course.graphml\n"
              "          foon-opt export --format pddl --goal 'whipped cream' --prune -o pddl/\n"
              "          foon-opt export --format foon-json --goal macaroni --method ilp -o macaroni.json\n"
              "Without --method the whole FOON is exported (--prune: only the units relevant to --goal);\n"
              "with --method, the retrieved tree (--all-goals: one file per goal into the folder -o names).\n"
              "pddl writes domain.pddl and problem.pddl into a folder, or FILE and FILE-problem.pddl;\n"
              "without -o everything goes to stdout.",
}


#: :data:`foon_opt.export.FORMATS`, spelled here so that building the parser imports no exporter
#: (networkx, numpy); a test keeps the two equal.
EXPORT_FORMATS = ("official", "foon-json", "graphml", "pddl", "dot")


def add_parsers(sub, fmt) -> None:
    FORMATS = EXPORT_FORMATS
    p = sub.add_parser("render", help="draw a task tree (or one object's neighbourhood) with Graphviz",
                       epilog=EXAMPLES["render"], formatter_class=fmt)
    add_data(p, goal="many")
    add_method(p)
    p.add_argument("--tree", metavar="FILE", help="draw this task-tree file instead of retrieving one")
    p.add_argument("--around", type=label, metavar="LABEL", help="draw the producers and consumers of the objects with this "
                   "label in the FOON (narrow with --state/--container)")
    p.add_argument("--levels", type=positive_int, default=1, metavar="N",
                   help="how many unit levels around --around (1)")
    p.add_argument("--max-units", type=positive_int, default=12, metavar="N",
                   help="at most N units around --around (12: about a screen); what is left out is said in the "
                        "picture and on stderr")
    p.add_argument("--rankdir", choices=RANKDIRS,
                   help="layout direction (default: TB for trees, LR for --around, whose parts are drawn "
                        "TB as panels when the LR picture is wider than 1600 px)")
    p.add_argument("--layout", choices=LAYOUTS, default="auto",
                   help="trees: 'panels' frames each sub-dish and packs the frames in rows that fit a 1600 px "
                        "screen; 'plain' draws one graph; 'auto' (default) uses panels when the plain picture would be "
                        "wider than 1600 px; --around: the same for its connected parts")
    p.add_argument("-o", "--output", metavar="FILE", help="out.svg, out.png, out.pdf or out.dot (default: DOT on "
                   "stdout); with --all-goals a folder")
    add_beyond(p, substitutes=False)
    p.set_defaults(run=cmd_render)

    p = sub.add_parser("export", help="write the FOON or a retrieved tree as official text, FOON JSON, GraphML, "
                       "PDDL or DOT", epilog=EXAMPLES["export"], formatter_class=fmt)
    p.add_argument("--format", dest="to", required=True, choices=FORMATS, help="what to write")
    add_data(p, goal="many", format_flag="--foon-format")
    add_method(p, default=None)
    p.add_argument("--prune", action="store_true", help="whole FOON: keep only the units relevant to --goal "
                   "(reachable from the kitchen and on the way to the goal, as the ILP keeps them)")
    p.add_argument("-o", "--output", metavar="FILE|DIR", help="a file, or a folder (default: stdout)")
    add_beyond(p, substitutes=False)
    p.set_defaults(run=cmd_export)


def _picture(graph, path, console: Console) -> tuple[int, dict]:
    """Write ``graph`` where ``path`` says (DOT on stdout without it); the exit status and a report."""
    from ..present.picture import write_picture

    dot = graph.to_dot(measure=True)          # panels sized by Graphviz itself when it is installed
    if not path:
        sys.stdout.write(dot)
        return EXIT_OK, {}
    outcome = write_picture(dot, path)
    c = graph.counts()
    if not outcome.complete:                  # exit 4: said even under -q
        console.error(outcome.message)
    tools = f", {counted(c['tools'], 'tool use')}" if c["tools"] else ""
    console.note(f"wrote {outcome.path} ({counted(c['motions'], 'motion')}, {counted(c['objects'], 'object')}{tools})")
    report = {"written": str(outcome.path), "format": outcome.format, "complete": outcome.complete,
              "message": outcome.message, "counts": c}
    return (EXIT_OK if outcome.complete else EXIT_NO_GRAPHVIZ), report


def _result_graph(res, ctx, args):
    from ..present.render import result_graph

    rates, who = step_rates(res, ctx)
    if who is None and ctx.profile.all_one:
        rates = None            # the robot does every step at rate 1: no rate is drawn
    return result_graph(res, ctx, rankdir=args.rankdir or "TB", layout=args.layout, rates=rates, notes=who)


def cmd_render(args, console: Console) -> int:
    from ..present.picture import output_format

    if args.tree and args.around:
        raise InputError("give only one of --tree FILE and --around LABEL")
    if args.all_goals:
        return _render_all(args, console)
    if args.output:
        output_format(args.output)                    # a bad suffix stops before any work
    if args.tree:
        return _render_tree(args, console)
    if args.around:
        return _render_around(args, console)
    if not args.goal:
        raise InputError("render needs --goal LABEL (retrieve and draw), --tree FILE, --around LABEL or --all-goals")
    from ..present.report import result_text

    ws = load(args, console)
    (gid,) = chosen_goals(args, ws)
    res = retrieve_one(args, ws.context(), gid)
    if not res.status.has_tree:
        console.note(result_text(res))
        return exit_code(res.status)
    _warn_if_cannot_run(res, console)
    code, report = _picture(_result_graph(res, ws.context(), args), args.output, console)
    if args.json and args.output:
        dump({"method": res.method, "status": res.status.value, "units": res.n_units,
              "reliability": res.reliability, **report})
    return code or exit_code(res.status)       # a tree that cannot run is drawn, and exits 1


def _render_all(args, console: Console) -> int:
    from ..present.picture import write_picture
    from ..retrieval import retrieve
    from .retrieve import tree_names

    if not args.output or Path(args.output).suffix:
        raise InputError("render --all-goals draws one picture per goal: give -o FOLDER/ (a folder name)")
    ws = load(args, console)
    goals = chosen_goals(args, ws)
    out = make_folder(args.output, "-o")
    statuses, failed = [], []
    for gid, name in zip(goals, tree_names(ws.foon, goals, ".svg")):
        res = retrieve(ws.context(), gid, args.method, **method_options(args))
        statuses.append(res.status)
        failed += _failure(name, res, "drawn")
        if res.status.has_tree:
            outcome = write_picture(_result_graph(res, ws.context(), args).to_dot(measure=True), out / name)
            if not outcome.complete:
                console.error(outcome.message)
                return EXIT_NO_GRAPHVIZ
    console.note(f"wrote {counted(sum(s.has_tree for s in statuses), 'picture')} to {out}")
    _say_failures(failed)       # (render --all-goals writes no JSON report)
    return worst_exit(statuses)


def _warn_if_cannot_run(res, console: Console) -> None:
    """A tree that cannot run is drawn or exported all the same (exit 1): say why."""
    if not res.valid:
        _warn_cannot_run(res.semantics.value, res.validity[res.semantics.value].reason, console)


def _warn_cannot_run(semantics: str, reason: str, console: Console) -> None:
    console.note(f"warning: the tree cannot run under {semantics}: {reason}")


def _failure(name: str, res, done: str = "written") -> list[dict]:
    """A goal of a batch (``--all-goals``) that makes it exit non-zero, with its status and why
    (the exit code alone names no goal): ``[]`` for one whose tree runs."""
    if exit_code(res.status) == EXIT_OK:
        return []
    if res.status is Status.CANNOT_RUN:
        why = f"{res.validity[res.semantics.value].reason} ({done} all the same)"
    else:
        why = res.message     # the proof, with what blocks the goal (the text line cuts it)
    return [{"file": name, "goal": res.goal.describe(), "status": res.status.value, "why": why}]


def _say_failures(failed: list[dict]) -> None:
    """The goals without a tree that runs, on stdout: they are the batch's result (exit 1)."""
    for f in failed:
        print(f"{f['file']}  {f['status']}: {cut(f['why'], WHY_WIDTH)}")


def _render_tree(args, console: Console) -> int:
    from ..io.foonfile import read_parsed
    from ..present.render import available_objects, tree_graph
    from .inspect import tree_goal
    from ..semantics import Rules
    from ..validate import validate

    ws = load(args, console, need_foon=False)
    tree = read_parsed(args.tree)
    units = tree.units
    # the goal as validate names it: --goal (the tree's mark first), else the one object the file marks
    goal = tree_goal(args, ws, tree) if args.goal or len(set(tree.goals)) == 1 else None
    note, rep = "", None
    if goal is None:
        marks = len(set(tree.goals))
        console.note(f"note: no goal (the tree file marks {'none' if not marks else marks}): the tree is drawn "
                     "without being judged; give --goal LABEL to check that it runs")
    else:
        rep = validate(units, ws.kitchen, goal, args.semantics, ws.utensils, ws.foon)
        if rep.valid:
            units = [units[i] for i in rep.order]
            rep = None
        else:
            note = "drawn in file order"
            _warn_cannot_run(args.semantics, rep.reason, console)
    rates = None if ws.profile.all_one else [ws.profile.rate(u) for u in units]
    title = f"{Path(args.tree).name}: {counted(len(units), 'unit')}" + (f" ({note})" if note else "")
    g = tree_graph(units, goal=goal, rates=rates, title=title, rankdir=args.rankdir or "TB",
                   available=available_objects(units, ws.kitchen, args.semantics, ws.utensils), report=rep,
                   layout=args.layout, rules=Rules(args.semantics, ws.utensils))
    runs = note == ""
    code, rep = _picture(g, args.output, console)
    if args.json and args.output:
        dump({"tree": args.tree, "units": len(units), **rep})
    return code or (EXIT_OK if runs else EXIT_NO_TREE)      # drawn, and exits 1 as validate does


def _render_around(args, console: Console) -> int:
    from ..errors import UnknownGoalError
    from ..goals import narrow
    from ..present.around import neighbourhood_graph

    ws = load(args, console, need_kitchen=False)
    foon = ws.foon
    label = args.around.strip().lower()
    ids = foon.by_label.get(label)
    if not ids:
        raise UnknownGoalError(label, foon.by_label)
    objs = narrow([foon.objects[i] for i in ids], args.state, args.container)
    if not objs:
        raise UnknownGoalError(label, [foon.objects[i].describe() for i in ids],
                               "No object with that label has those states/container")
    rates = None if ws.profile.all_one else [ws.profile.rate(u) for u in foon.units]
    g, hood = neighbourhood_graph(foon, [foon.object_id[o] for o in objs], args.levels, rates,
                                  args.max_units, args.rankdir, args.layout)
    if hood.truncated:
        console.note(f"warning: drew {counted(len(hood.unit_ids), 'unit')}; {hood.summary(foon)}")
    code, rep = _picture(g, args.output, console)
    if args.json and args.output:
        dump({"around": label, "centres": len(hood.centres), "units": len(hood.unit_ids),
              "left_out": hood.truncated, **rep})
    return code


def cmd_export(args, console: Console) -> int:
    from ..export import export_texts, relevant_unit_ids, write_export
    from ..present.report import result_text
    from ..retrieval import retrieve

    if args.json and not args.output:
        raise InputError("--json reports the files written: give -o FILE or DIR too")
    if args.method and not (args.goal or args.all_goals):
        raise InputError("--method retrieves a tree: give --goal LABEL (or --all-goals) too")
    if args.prune and (not args.goal or args.method):
        raise InputError("--prune keeps the units of the whole FOON relevant to --goal: give --goal, not --method")
    if args.all_goals and (not args.method or not args.output):
        raise InputError("export --all-goals writes one tree per goal: give --method M and -o FOLDER/")
    # a tree, a goal's relevant part and PDDL's :init start from the kitchen; converting the whole
    # FOON to another format does not, so it needs none
    ws = load(args, console, need_kitchen=bool(args.method or args.prune or args.all_goals or args.to == "pddl"))
    foon, ctx = ws.foon, ws.context()
    if ws.files.kitchen is None and args.to in ("graphml", "dot"):
        # no kitchen is not an empty one: say nothing about what is on hand rather than "nothing"
        ctx = None
        console.note(f"note: no kitchen given, which a whole-FOON export does not need: the {args.to} export "
                     "says nothing about which objects are on hand" + (
                         " (nor success rates, nor which inputs a unit needs)" if args.to == "graphml" else ""))
    if args.all_goals:
        from .retrieve import tree_names

        goals, statuses, written, failed = chosen_goals(args, ws), [], [], []
        out = make_folder(args.output, "-o")
        for gid, name in zip(goals, tree_names(foon, goals, "")):
            res = retrieve(ctx, gid, args.method, **method_options(args))
            statuses.append(res.status)
            failed += _failure(name, res)
            if res.status.has_tree:
                texts = export_texts(args.to, foon, res.unit_ids, ctx, gid, [ctx.rates[u] for u in res.unit_ids],
                                     tree=True)
                # pddl: a folder per goal (domain.pddl, problem.pddl); else NAME.suffix in the folder
                target = f"{out / name}/" if args.to == "pddl" else out
                written += write_export(texts, args.to, target, name)
        console.note(f"wrote {counted(len(written), 'file')} to {out}")
        if args.json:
            dump({"format": args.to, "written": [str(w) for w in written], "failed": failed})
        else:
            _say_failures(failed)
        return worst_exit(statuses)
    goal = ws.goal_id(args.goal, args.state, args.container) if args.goal else None
    unit_ids = None
    what = f"the whole FOON ({counted(foon.n_units, 'unit')})"
    who, code = None, EXIT_OK
    if args.method:
        res = retrieve_one(args, ctx, goal)
        code = exit_code(res.status)     # a tree that cannot run is exported, and exits 1
        if not res.status.has_tree:
            console.note(result_text(res))
            return exit_code(res.status)
        _warn_if_cannot_run(res, console)
        unit_ids = res.unit_ids
        what = f"the {res.method} tree ({counted(res.n_units, 'unit')}, {res.status.value})"
        rates, who = step_rates(res, ctx)
    elif args.prune:
        unit_ids = relevant_unit_ids(ctx, goal)
        what = f"the {counted(len(unit_ids), 'unit')} relevant to the goal"
    if who is None:
        rates = [ws.context().rates[u] for u in (unit_ids if unit_ids is not None else range(foon.n_units))]
    texts = export_texts(args.to, foon, unit_ids, ctx, goal, rates, who, tree=bool(args.method))
    if not args.output:
        for part, text in texts.items():
            if part:
                sys.stdout.write(f";;; {part}.pddl\n")
            sys.stdout.write(text)
        return code
    written = write_export(texts, args.to, args.output, "tree" if args.method else "foon")
    if args.json:
        dump({"format": args.to, "what": what, "units": foon.n_units if unit_ids is None else len(unit_ids),
              "written": [str(w) for w in written]})
    else:
        console.note(f"wrote {what} as {args.to}: " + ", ".join(map(str, written)))
    return code
