"""``retrieve``: one goal (a report, ``-o`` a tree file, ``--steps`` a recipe, ``--k`` the best
trees), or every goal in one process (``--all-goals --out-dir DIR``)."""
from __future__ import annotations

import re
from pathlib import Path

from ..errors import InputError
from ..planning.status import Status
from ..wording import counted
from .asked import asks_human, asks_variants, chosen_variants
from .common import (
    TREE_FORMATS,
    Console,
    add_beyond,
    add_data,
    add_method,
    add_variants,
    check_tree_output,
    chosen_goals,
    cli_words,
    dump,
    exit_code,
    load,
    method_options,
    positive_int,
    tree_format,
    tree_goals,
    variant_options,
    warn_uniform,
    worst_exit,
)

EXAMPLE = ("example: foon-opt retrieve --goal macaroni --method ilp --objective reliability -o macaroni.txt\n"
           "         foon-opt retrieve --goal 'whipped cream' --method h1 --steps\n"
           "         foon-opt retrieve --data ../shared/foon/course-2021-10 --goal 'greek salad' --method ilp "
           "-o greek.txt\n"
           "         foon-opt retrieve --data ../shared/foon/foon-111 --all-goals --method ilp --semantics strict "
           "--out-dir out --tree-format official")
SUMMARY_COLUMNS = ("goal", "source", "status", "valid", "n_units", "reliability", "seconds", "tree")
BEYOND_EXAMPLE = ("\n         foon-opt retrieve --data ../shared/foon/course-2021-10 --goal 'shrimp mango salad' "
                  "--goal vinaigrette --method ilp"
                  "\n         foon-opt retrieve --data ../shared/foon/course-2021-10 --goal macaroni --method ilp "
                  "--human-costs human-costs-course.txt --max-human 1 --steps"
                  "\n         foon-opt retrieve --data ../shared/foon/course-2021-10 --goal vinaigrette --method ilp "
                  "--substitutes substitutes-course.txt")
VARIANT_EXAMPLE = ("\n         foon-opt retrieve --data ../shared/foon/course-2021-10 --goal 'salad bowl' --with avocado "
                   "--with salt --without 'black pepper' --method ilp")


def add_parsers(sub, fmt) -> None:
    p = sub.add_parser("retrieve", help="retrieve a task tree for a goal (or for every goal)", epilog=EXAMPLE + VARIANT_EXAMPLE + BEYOND_EXAMPLE,
                       formatter_class=fmt)
    add_data(p, goal="many")
    add_method(p)
    add_variants(p)
    add_beyond(p)
    g = p.add_argument_group("output")
    g.add_argument("-o", "--output", metavar="TREE", help="write the tree to this file")
    g.add_argument("--tree-format", choices=TREE_FORMATS,
                   help="the tree file's format (default: the FOON's own: official for official FOONs)")
    g.add_argument("--out-dir", metavar="DIR", help="with --all-goals: one tree file per goal, summary.json "
                   "and summary.csv in DIR")
    g.add_argument("--steps", action="store_true",
                   help="print the tree as a numbered recipe (kitchen items first, one sentence a step)")
    g.add_argument("--k", type=positive_int, metavar="N",
                   help="the N best distinct trees for --objective (ilp; no-good cuts)")
    p.set_defaults(run=cmd_retrieve)


def cmd_retrieve(args, console: Console) -> int:
    check_tree_output(args)          # a -o that could not be read back stops before any work
    beyond = [name for name, on in (("a meal", bool(args.all_of or len(getattr(args, "goal_list", None) or []) > 1)),
                                    ("--human-costs", asks_human(args)), ("--substitutes", bool(args.substitutes)))
              if on]
    if len(beyond) > 1 or (beyond and (asks_variants(args) or args.all_goals or args.out_dir or args.k)):
        if len(beyond) > 1:
            raise InputError(f"{' and '.join(beyond)} cannot be combined; ask one question at a time")
        raise InputError(f"{beyond[0]} does not combine with a pattern (--with, --without, --avoid-motion, "
                         "--patterns), --all-goals, --out-dir or --k; ask one question at a time")
    if beyond:
        from .beyond import cmd_assign, cmd_meal, cmd_substitutes
        return {"a meal": cmd_meal, "--human-costs": cmd_assign, "--substitutes": cmd_substitutes}[beyond[0]](
            args, console)
    if asks_variants(args):
        return cmd_variants(args, console)
    if args.all_goals or args.out_dir:
        return cmd_batch(args, console)
    from ..io.files import write_atomic
    from ..io.foonfile import format_tree
    from ..present.report import result_text, shopping_line
    from ..retrieval import retrieve

    ws = load(args, console)
    warn_uniform(args, ws, console)
    if args.method != "ilp" and (args.time_limit or args.mip_gap is not None):
        console.note(f"note: --time-limit and --mip-gap apply to --method ilp; {args.method} runs to its end")
    if args.method != "ilp" and args.ilp_backend != "auto":
        console.note(f"note: --ilp-backend applies to --method ilp; {args.method} has no backend to choose")
    if args.method != "ilp" and (args.objective != "units" or args.costs):
        console.note(f"note: --objective and --costs apply to --method ilp (and rank a pattern's matches); "
                     f"{args.method} follows its own rule")
    (gid,) = chosen_goals(args, ws)
    ctx = ws.context()
    if args.k:
        return print_alternatives(args, ctx, gid, console)
    res = retrieve(ctx, gid, args.method, **method_options(args))
    recipe = None
    if args.steps and res.status.has_tree:
        from ..present.steps import result_recipe
        recipe = result_recipe(res, ctx)
    if args.output and res.status.has_tree:
        write_atomic(args.output, format_tree(res.units, tree_format(args, ws.foon), tree_goals(res)))
        console.note(f"wrote {counted(len(res.units), 'unit')} to {args.output}")
    elif args.output:
        console.note(f"no tree, so {args.output} was not written")
    shopping = None
    if res.status.value == "unreachable":
        from ..analysis import shopping_list
        shopping = shopping_list(ctx, gid)
        shopping.message = cli_words(shopping.message, "retrieve")
    if args.json:
        d = res.to_dict()
        if shopping is not None:
            d["shopping_list"] = shopping.to_dict()
        if recipe is not None:
            d["recipe"] = recipe.to_dict()
        dump(d)
    else:
        print(result_text(res, recipe))
        if shopping is not None:
            print(shopping_line(shopping))
    return exit_code(res.status)


def cmd_variants(args, console: Console) -> int:
    """A pattern (or a goal with motions to avoid): the best tree over every match, the variants
    considered, and why none can be made when none can."""
    from ..io.files import write_atomic
    from ..io.foonfile import format_tree
    from ..retrieval.variants import retrieve_variants, variant_text

    ws = load(args, console)
    warn_uniform(args, ws, console)
    queries = chosen_variants(args, ws)
    if args.output and len(queries) > 1:
        raise InputError(f"-o writes one tree, but the patterns file has {len(queries)} patterns; pick one with --goal")
    if args.method == "ilp" and args.ilp_backend in ("ihs", "reach"):
        console.note(f"note: --ilp-backend {args.ilp_backend} does not apply to a pattern or an avoidance: the "
                     "model over every match is an extended problem, which the first-achiever MIP (milp) solves")
    ctx, options = ws.context(), variant_options(args)
    results = [retrieve_variants(ctx, what, args.method, avoid=avoid, **options) for what, avoid in queries]
    recipes = [None] * len(results)
    if args.steps:
        from ..present.steps import result_recipe
        recipes = [result_recipe(r, ctx) if r.status.has_tree else None for r in results]
    if args.output and results[0].status.has_tree:
        write_atomic(args.output, format_tree(results[0].units, tree_format(args, ws.foon), tree_goals(results[0])))
        console.note(f"wrote {counted(len(results[0].units), 'unit')} to {args.output}")
    elif args.output:
        console.note(f"no tree, so {args.output} was not written")
    if args.json:
        dicts = [dict(r.to_dict(), **({"recipe": rec.to_dict()} if rec else {})) for r, rec in zip(results, recipes)]
        dump(dicts[0] if len(dicts) == 1 else dicts)
    else:
        print("\n\n".join(variant_text(r, rec) for r, rec in zip(results, recipes)))
    return worst_exit(r.status for r in results)


def print_alternatives(args, ctx, gid: int, console: Console) -> int:
    """``retrieve --k`` and ``pareto``: a numbered list of proved trees."""
    from ..analysis import k_best, pareto
    from ..present.report import alternatives_text
    from .common import limits

    if args.command == "pareto":
        results = pareto(ctx, gid, limits=limits(args))
        title = "Pareto front: fewest units against highest reliability"
    else:
        if args.method != "ilp":
            raise InputError("--k needs --method ilp")
        from ..io.profile import read_costs
        results = k_best(ctx, gid, args.k, args.objective, limits=limits(args),
                         costs=read_costs(args.costs) if args.costs else None)
        title = f"the {args.k} best distinct trees for '{args.objective}'"
        title += shortfall(results, args.k)
    if getattr(args, "output", None):
        write_numbered(args, ctx.foon, results, console)
    if args.json:
        dump({"title": title, "results": [r.to_dict() for r in results]})
    elif args.command == "pareto":          # the front at a glance first, as pareto --human prints it
        table = front_table(title, [("units", 5), ("reliability", 12)],
                            [(r.n_units, f"{r.reliability:.4g}", r.status.value) if r.status.has_tree else
                             ("-", "-", r.status.value) for r in results])
        print(alternatives_text(table, results))
    else:
        print(alternatives_text(title, results))
    return exit_code(results[0].status) if results else 1


def front_table(title: str, columns: list[tuple[str, int]], rows) -> str:
    """``title``, then one numbered line per point: ``columns`` (name, width) right-aligned, then
    the status (each row: the columns' values, then the status).

    >>> print(front_table("front", [("units", 5)], [(3, "optimal")]))
    front
      # units  status
      1     3  optimal
    """
    lines = [title, f"{'#':>3} " + " ".join(f"{name:>{w}}" for name, w in columns) + "  status"]
    lines += [f"{i:>3} " + " ".join(f"{v:>{w}}" for v, (_, w) in zip(row, columns)) + f"  {row[-1]}"
              for i, row in enumerate(rows, 1)]
    return "\n".join(lines)


def shortfall(results, k: int) -> str:
    """Why ``--k`` lists fewer than ``k`` trees ('' when it lists them all).

    >>> from types import SimpleNamespace as Listed
    >>> shortfall([Listed(status=Status.OPTIMAL), Listed(status=Status.TIME_LIMIT)], 3)
    ' (the time limit ended the list after 2)'
    >>> shortfall([Listed(status=Status.OPTIMAL)], 3)
    ' (only 1 exists: no other minimal tree makes the goal)'
    """
    trees = sum(r.status.has_tree for r in results)
    if len(results) >= k or not results:
        return ""
    last = results[-1].status
    if last is Status.UNREACHABLE:
        return " (none: the goal is unreachable)"
    if all(r.status is Status.OPTIMAL for r in results):
        # k_best stopped on the solver's infeasibility proof: no other minimal tree exists
        return f" (only {trees} {'exists' if trees == 1 else 'exist'}: no other minimal tree makes the goal)"
    if last in (Status.TIME_LIMIT, Status.TIME_LIMIT_NO_TREE):
        return f" (the time limit ended the list after {trees})"
    return f" ({last.value} ended the list after {trees})"


def write_numbered(args, foon, results, console: Console) -> None:
    """``--k N -o FILE``: each tree to FILE with its rank before the suffix (``mac-1.txt``, ...)."""
    from ..io.files import write_atomic
    from ..io.foonfile import format_tree

    out, fmt = Path(args.output), tree_format(args, foon)
    trees = [r for r in results if r.status.has_tree]
    for rank, r in enumerate(trees, 1):
        path = out.with_name(f"{out.stem}-{rank}{out.suffix}")
        write_atomic(path, format_tree(r.units, fmt, tree_goals(r)))
        console.note(f"wrote tree {rank} ({counted(len(r.units), 'unit')}) to {path}")
    if not trees:
        console.note(f"no tree, so {out} was not written")


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")[:80] or "goal"


def tree_names(foon, goals: list[int], suffix: str) -> list[str]:
    """A file name per goal: the goal's source file (``0001-whipped_cream.txt``), else a slug
    of its label; names never leave the output folder and never repeat."""
    names, seen = [], set()
    for g in goals:
        obj = foon.objects[g]
        source = foon.goal_files.get(obj)
        stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(source).stem).strip("._") if source else ""
        stem = stem or _slug(obj.label)
        name, n = stem + suffix, 2
        while name in seen:
            name, n = f"{stem}-{n}{suffix}", n + 1
        seen.add(name)
        names.append(name)
    return names


def cmd_batch(args, console: Console) -> int:
    """Every goal in one process: a tree file per goal, ``summary.json`` and ``summary.csv``."""
    import csv
    import io
    import json

    from ..io.files import make_folder, write_atomic
    from ..io.foonfile import format_tree
    from ..present.progress import Progress
    from ..present.report import batch_text
    from ..retrieval import retrieve
    from ..timing import visible, without_times

    if not (args.all_goals and args.out_dir):
        raise InputError("a batch needs --all-goals and --out-dir DIR together")
    if args.output or args.k or args.steps:
        raise InputError("-o, --k and --steps are for one goal; a batch writes its trees to --out-dir")
    ws = load(args, console)
    warn_uniform(args, ws, console)
    goals = chosen_goals(args, ws)
    out = make_folder(args.out_dir, "--out-dir")     # only now: a bad goal or file leaves no folder behind
    fmt = tree_format(args, ws.foon)
    names = tree_names(ws.foon, goals, ".json" if fmt == "json" else ".txt")
    ctx, options = ws.context(), method_options(args)
    progress = Progress(len(goals), label="retrieve", quiet=console.quiet or len(goals) < 5)
    rows, statuses = [], []
    for gid, name in zip(goals, names):
        res = retrieve(ctx, gid, args.method, **options)
        statuses.append(res.status)
        if res.status.has_tree:
            write_atomic(out / name, format_tree(res.units, fmt, tree_goals(res)))
        goal, tree = ws.foon.objects[gid], res.status.has_tree
        rows.append({"goal": goal.describe(), "source": ws.foon.goal_files.get(goal) or None,
                     "status": res.status.value, "valid": res.valid if tree else None,
                     "n_units": res.n_units if tree else None, "reliability": res.reliability if tree else None,
                     "seconds": round(res.seconds, 6), "tree": name if tree else None})
        progress.step(name)
    write_atomic(out / "summary.json", json.dumps(without_times(rows), indent=2) + "\n")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=visible(SUMMARY_COLUMNS), lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    w.writerows({k: ("" if v is None else v) for k, v in r.items()} for r in rows)
    write_atomic(out / "summary.csv", buf.getvalue())
    made = sum(s.has_tree for s in statuses)
    console.note(f"wrote {counted(made, 'tree file')} ({fmt}), summary.json and summary.csv to {out}")
    if args.json:
        dump(rows)
    else:
        print(batch_text(rows))
    return worst_exit(statuses)
