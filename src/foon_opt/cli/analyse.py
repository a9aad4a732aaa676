"""``compare`` (every method and other programs' trees against the proven optimum), ``explain``
(what to buy) and ``pareto`` (fewest units against highest reliability)."""
from __future__ import annotations

import shlex
import sys
from pathlib import Path

from ..errors import InputError
from ..wording import counted
from .asked import asks_variants, chosen_variants, prices
from .common import EXIT_NO_TREE, FIX_GOALS, Console, add_data, add_limits, add_variants, chosen_goals, dump
from .common import cli_words, exit_code, load, warn_uniform

EXAMPLES = {
    "compare": "example: foon-opt compare --data ../shared/foon/course-2021-10 "
               "--trees ../shared/peer-outputs/ryanstapf+FOONSearch --csv\n"
               "         foon-opt compare --goal 'whipped cream' --method h1 --method ilp:reliability\n"
               "         foon-opt compare --data ../shared/foon/course-2021-10 --goal 'shrimp mango salad' "
               "--goal vinaigrette\n"
               "         foon-opt compare --data ../shared/foon/course-2021-10 --goal 'salad bowl' --with avocado "
               "--without 'black pepper'",
    "explain": "example: foon-opt explain --data models --kitchen kitchen-bare.json --goal macaroni\n"
               "         foon-opt explain --data models --kitchen kitchen-bare.json --goal macaroni "
               "--substitutes substitutes-course.txt",
    "pareto": "example: foon-opt pareto --goal 'whipped cream'\n"
              "         foon-opt pareto --data ../shared/foon/course-2021-10 --goal macaroni --human "
              "human-costs-course.txt",
}


def add_parsers(sub, fmt) -> None:
    p = sub.add_parser("compare", help="every method (and other programs' tree files) against the proven optimum",
                       epilog=EXAMPLES["compare"], formatter_class=fmt)
    add_data(p, goal="many")
    p.add_argument("--method", action="append", metavar="M",
                   help="methods to compare (repeatable; ilp:OBJECTIVE for the ILP); default: all")
    p.add_argument("--tree", action="append", default=[], metavar="NAME=PATH",
                   help="a tree file to score as a column; PATH may contain {goal} (repeatable)")
    p.add_argument("--trees", action="append", default=[], metavar="DIR",
                   help="a folder of tree files named PREFIX<goal label>.txt; each prefix becomes a column")
    add_limits(p)
    add_variants(p)
    p.add_argument("--csv", action="store_true", help="CSV on stdout")
    p.set_defaults(run=cmd_compare)

    for name, helptext, run in (("explain", "why a goal is out of reach, and what to buy", cmd_explain),
                                ("pareto", "the front of fewest units against highest reliability", cmd_pareto)):
        p = sub.add_parser(name, help=helptext, epilog=EXAMPLES[name], formatter_class=fmt)
        add_data(p)
        add_limits(p)
        if name == "explain":
            p.add_argument("--prices", metavar="FILE",
                           help="object<TAB>price lines (label or full description); default 1 each")
            p.add_argument("--buyable", default="leaves", choices=["leaves", "unproduced"],
                           help="leaves: objects no unit makes; unproduced: also objects only self-loop units make")
            p.add_argument("--substitutes", metavar="FILE", help="object<TAB>substitute<TAB>penalty lines: also the "
                           "best tree when kitchen objects may stand in for missing ones")
        else:
            p.add_argument("--human", metavar="FILE", dest="human_costs", help="the front of human cost against "
                           "reliability instead, with this human-cost table (motion<TAB>cost[<TAB>rate])")
        p.set_defaults(run=run)


def cmd_compare(args, console: Console) -> int:
    from ..analysis.compare import DEFAULT_METHODS, UNREADABLE, compare, format_csv, format_table

    if asks_variants(args):
        return cmd_compare_variants(args, console)
    if args.all_of or len(getattr(args, "goal_list", None) or []) > 1:
        return cmd_compare_meal(args, console)
    ws = load(args, console)
    if args.goal or args.all_goals:
        chosen = [ws.foon.objects[g] for g in chosen_goals(args, ws)]
    else:
        # compare reads the whole goals file unasked: it compares what it can and names the rest,
        # unless nothing is left (--all-goals asks for every goal, and refuses a file with a gap)
        chosen, problem = ws.all_goals(), ws.goals_problem()
        if problem and chosen:
            console.note(f"warning: {problem}\ncompared the other {counted(len(chosen), 'goal')}; fix the goals "
                         "file to compare them all")
        elif problem:
            raise InputError(f"{problem}\n{FIX_GOALS}")
        if not chosen:
            raise InputError("compare needs --goal LABEL, --goals FILE or a FOON that marks its goals")
    methods = tuple(args.method or DEFAULT_METHODS)
    warn_uniform(args, ws, console, methods)
    trees = _tree_columns(args, chosen, ws.all_goals(), methods, console)
    rows = compare(ws.context(), chosen, methods, trees, args.time_limit)
    code = _emit_rows(args, rows, lambda: format_csv(rows), lambda: format_table(rows))
    # Every other row was made, but a file given to score was not: 1, as for a goal without a tree.
    return EXIT_NO_TREE if code == 0 and any(r.status == UNREADABLE for r in rows) else code


def _tree_columns(args, chosen, known_goals, methods, console: Console) -> dict[str, dict[str, Path]]:
    """The tree files of ``--tree`` and ``--trees`` by row name; a ``--tree`` name given twice or
    equal to a method's row is refused, a ``--trees`` prefix that clashes gets its folder's name."""
    from ..analysis.treefiles import check_tree_names, pattern_files, tree_files, unmatched_files

    check_tree_names([spec.partition("=")[0] for spec in args.tree], methods)
    trees: dict[str, dict[str, Path]] = {}
    for spec in args.tree:
        name, files = pattern_files(spec, chosen)
        trees[name] = files
    for folder in args.trees:
        if not Path(folder).is_dir():
            raise InputError(f"--trees {folder}: not a folder")
        found = tree_files(folder, chosen)
        if not found:
            subs = sorted(p.name for p in Path(folder).iterdir() if p.is_dir() and tree_files(p, chosen))
            raise InputError(f"--trees {folder}: no file named after a goal label (PREFIX<goal>.txt)"
                             + (f"; its subfolders {', '.join(subs)} have such files: give each with --trees"
                                if subs else "; give a file of another name with --tree NAME=FILE"))
        for name, files in found.items():
            if name in trees or name in methods:
                name = _clash_free(folder, name, [*trees, *methods])
            trees[name] = files
        # files named after a goal not chosen (--goal) are expected; the others may be typos
        left = unmatched_files(folder, [*chosen, *known_goals])
        if left:
            shown = ", ".join(left[:10]) + (f" and {len(left) - 10} more" if len(left) > 10 else "")
            console.note(f"note: --trees {folder}: {counted(len(left), 'file')} named after no goal, not compared "
                         f"(files are named PREFIX<goal label>.txt): {shown}")
    return trees


def _clash_free(folder: str, name: str, taken: list[str]) -> str:
    """The row name of a folder's tree files whose own name is taken (a method's row, an earlier
    tree): ``FOLDER/PREFIX`` (the folder's name), or ``FOLDER/`` for a summary folder's one row
    (the folder as given), and the folder's whole path where that is taken too."""
    own = name == Path(folder).absolute().name
    whole = str(Path(folder).absolute())
    for base in (str(folder) if own else Path(folder).name, whole):
        candidate = f"{base.rstrip('/')}/" if own else f"{base.rstrip('/')}/{name}"
        if candidate not in taken:
            return candidate
    raise InputError(f"--trees {folder}: its row {name!r} is already taken; give its files with --tree NAME=PATH")


def _emit_rows(args, rows, csv_text, table_text) -> int:
    """A compare table on stdout: ``--json``, ``--csv`` or the text table (built only when asked)."""
    if args.json:
        dump({"semantics": args.semantics, "rows": [r.to_dict() for r in rows]})
    elif args.csv:
        sys.stdout.write(csv_text())
    else:
        print(table_text())
    return 0


def cmd_compare_meal(args, console: Console) -> int:
    """``compare --goal A --goal B`` (or ``--all-of``): every method's tree for the whole meal."""
    from ..analysis.compare import format_csv
    from ..analysis.meals import DEFAULT_MEAL_METHODS, MEAL_COLUMNS, compare_meal, format_meal
    from .asked import meal_goals

    if args.tree or args.trees:
        labels = getattr(args, "goal_list", None) or []
        one = (f"foon-opt compare --goal {shlex.quote(labels[0])} --tree ..., then --goal {shlex.quote(labels[1])}"
               if len(labels) > 1 else "--all-goals instead of --all-of: a row for each goal")
        raise InputError("--tree/--trees score files for single goals; they do not combine with a meal. Compare the "
                         f"goals one by one ({one}), or drop --tree/--trees to compare the methods on the meal")
    ws = load(args, console)
    methods = tuple(args.method or DEFAULT_MEAL_METHODS)
    warn_uniform(args, ws, console, methods)
    rows = compare_meal(ws.context(), meal_goals(args, ws), methods, args.time_limit)
    return _emit_rows(args, rows, lambda: format_csv(rows, MEAL_COLUMNS), lambda: format_meal(rows))


def cmd_compare_variants(args, console: Console) -> int:
    """``compare`` with a pattern: every method on every matching object, side by side."""
    from ..analysis.compare import DEFAULT_METHODS, VARIANT_COLUMNS, compare_variants, format_csv, format_variants

    if args.tree or args.trees:
        raise InputError("--tree/--trees score files for plain goals; they do not combine with a pattern")
    ws = load(args, console)
    methods = tuple(args.method or DEFAULT_METHODS)
    warn_uniform(args, ws, console, methods)
    tables = [compare_variants(ws.context(), what, avoid, methods, args.time_limit)
              for what, avoid in chosen_variants(args, ws)]
    rows = [r for t in tables for r in t]
    return _emit_rows(args, rows, lambda: format_csv(rows, VARIANT_COLUMNS),
                      lambda: "\n\n".join(format_variants(t) for t in tables))


def cmd_pareto(args, console: Console) -> int:
    from .retrieve import print_alternatives

    ws = load(args, console)
    if ws.profile.uniform:
        console.note("note: every success rate is 1 (no profile): the front is one point")
    (gid,) = chosen_goals(args, ws)
    if args.human_costs:
        return print_human_front(args, ws.context(), gid)
    return print_alternatives(args, ws.context(), gid, console)


def print_human_front(args, ctx, gid: int) -> int:
    """``pareto --human FILE``: human cost against reliability, each point proved."""
    from ..analysis.assignment import assignment_text, human_pareto
    from .asked import human_costs
    from .common import limits
    from .retrieve import front_table

    points = human_pareto(ctx, gid, human_costs(args, ctx), limits=limits(args))
    title = "Pareto front: human cost against reliability (tree and assignment chosen together)"
    if args.json:
        dump({"title": title, "results": [r.to_dict() for r in points]})
    else:
        print(front_table(title, [("human cost", 10), ("reliability", 12), ("units", 5), ("human steps", 11)],
                          [(f"{r.human_cost:g}", f"{r.reliability:.4g}", r.n_units, r.human_steps, r.status.value)
                           for r in points]) + "\n")
        print("\n\n".join(f"#{i} " + assignment_text(r) for i, r in enumerate(points, 1)))
    return exit_code(points[0].status) if points else 1


def cmd_explain(args, console: Console) -> int:
    from ..analysis import shopping_list
    from ..present.report import blocker_lines, result_text
    from .common import limits

    ws = load(args, console)
    (gid,) = chosen_goals(args, ws)
    goal = ws.foon.objects[gid]
    shop = shopping_list(ws.context(), gid, prices(args, ws.foon), buyable=args.buyable, limits=limits(args))
    shop.message = cli_words(shop.message, "explain")
    sub = None
    if args.substitutes:
        from ..analysis.substitutes import read_substitutes, retrieve_with_substitutes

        from .common import data_file

        sub = retrieve_with_substitutes(ws.context(), gid, read_substitutes(data_file(args, args.substitutes)),
                                        limits=limits(args))
    code = exit_code(shop.status) if sub is None else min(exit_code(shop.status), exit_code(sub.status))
    if args.json:
        dump(dict(shop.to_dict(), **({"substitutes": sub.to_dict()} if sub is not None else {})))
        return code
    print(f"goal      {goal.describe()}")
    print(f"status    {shop.status.value}: {shop.message}")
    if shop.reachable_without_purchases:
        print("nothing to buy: the goal is reachable from the kitchen")
    for o in shop.purchases:
        print(f"  buy: {o.describe()}")
    for line in blocker_lines(shop, ws.foon):
        print(line)
    if shop.tree is not None and shop.tree.units:
        print("\nthe tree that then works:")
        print(result_text(shop.tree))
    if sub is not None:
        from ..analysis.substitutes import substitute_text

        print("\nor with substitutes instead of buying (fewest units plus the penalties):")
        print(substitute_text(sub))
    return code
