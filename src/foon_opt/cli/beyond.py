"""Beyond the paper: ``retrieve`` of a meal (``--goal A --goal B``, ``--all-of``), with a human
(``--human-costs``, ``--max-human``, ``--min-reliability``) or with substitutes
(``--substitutes``), and ``menu`` (which dishes, and the best M within a unit budget)."""
from __future__ import annotations

from ..errors import InputError
from ..wording import counted
from .asked import human_costs, meal_goals
from .common import (
    Console,
    add_data,
    add_limits,
    data_file,
    dump,
    every_goal,
    exit_code,
    limits,
    load,
    positive_int,
    warn_uniform,
)

MENU_EXAMPLE = ("example: foon-opt menu --data ../shared/foon/course-2021-10 --dishes 3\n"
                "         foon-opt menu --data ../shared/foon/course-2021-10 --max-units 40\n"
                "The dishes are the goals of --goals (a data folder's goal_nodes.json). 'Best': the dishes whose\n"
                "joint tree (one tree for all of them, shared units paid once) is cheapest for --objective,\n"
                "within --max-units FOON units; without --dishes, the most dishes that fit.")


def add_parsers(sub, fmt) -> None:
    from ..retrieval.names import OBJECTIVES

    p = sub.add_parser("menu", help="which dishes a kitchen can make, and the best M of them within a unit budget",
                       epilog=MENU_EXAMPLE, formatter_class=fmt)
    add_data(p, goal="none")
    p.add_argument("--dishes", type=positive_int, metavar="M", help="how many dishes to choose")
    p.add_argument("--max-units", type=int, metavar="B", help="at most B FOON units in the joint tree")
    p.add_argument("--objective", default="units", choices=OBJECTIVES, help="what the joint tree minimises (units)")
    p.add_argument("--costs", metavar="FILE", help="motion<TAB>cost table for --objective cost")
    p.add_argument("--steps", action="store_true", help="print the chosen dishes' tree as a recipe")
    add_limits(p)
    p.set_defaults(run=cmd_menu)


def _costs(args):
    from ..io.profile import read_costs

    return read_costs(args.costs) if getattr(args, "costs", None) else None


def _ilp_only(args, what: str) -> None:
    if args.method != "ilp":
        raise InputError(f"{what} is an exact model: use --method ilp")


def _write_tree(args, console: Console, ws, res, header: str = "") -> None:
    from ..io.files import write_atomic
    from ..io.foonfile import format_tree
    from .common import tree_format, tree_goals

    if not args.output:
        return
    if not res.status.has_tree:
        console.note(f"no tree, so {args.output} was not written")
        return
    fmt = tree_format(args, ws.foon)
    text = format_tree(res.units, fmt, tree_goals(res))
    write_atomic(args.output, (header if fmt != "json" else "") + text)
    console.note(f"wrote {counted(len(res.units), 'unit')} to {args.output}")


def _print(args, res, text, recipe) -> int:
    if args.json:
        d = res.to_dict()
        if recipe is not None:
            d["recipe"] = recipe.to_dict()
        dump(d)
    else:
        print(text)
    return exit_code(res.status)


def _recipe(args, res, ctx):
    if not (args.steps and res.status.has_tree):
        return None
    from ..present.steps import result_recipe
    return result_recipe(res, ctx)


def cmd_meal(args, console: Console) -> int:
    """``retrieve --goal A --goal B ...`` (or ``--all-of``): one tree that makes every goal."""
    from ..retrieval.meal import meal_text, retrieve_meal
    from .common import method_options

    ws = load(args, console)
    warn_uniform(args, ws, console)
    goals = meal_goals(args, ws)
    options = method_options(args)
    if args.method == "ilp":
        options.update(objective=args.objective, costs=_costs(args))
    ctx = ws.context()
    res = retrieve_meal(ctx, goals, args.method, **options)
    _write_tree(args, console, ws, res)
    recipe = _recipe(args, res, ctx)
    return _print(args, res, meal_text(res, recipe), recipe)


def cmd_assign(args, console: Console) -> int:
    """``retrieve --human-costs FILE [--max-human H] [--min-reliability R]``."""
    from ..analysis.assignment import assign, assignment_text
    from ..export import who_header
    from .common import chosen_goals

    _ilp_only(args, "choosing the tree and who does each step")
    ws = load(args, console)
    if ws.profile.uniform:
        console.note("note: every robot success rate is 1 (no profile), so a human step never adds reliability")
    (gid,) = chosen_goals(args, ws)
    ctx = ws.context()
    res = assign(ctx, gid, human_costs(args, ctx), max_human=args.max_human,
                 min_reliability=args.min_reliability, limits=limits(args))
    _write_tree(args, console, ws, res, who_header([res.who(u) for u in res.unit_ids], res.units))
    recipe = _recipe(args, res, ctx)
    return _print(args, res, assignment_text(res, recipe), recipe)


def cmd_substitutes(args, console: Console) -> int:
    """``retrieve --substitutes FILE``: kitchen objects may stand in for missing ones."""
    from ..analysis.substitutes import read_substitutes, retrieve_with_substitutes, substitute_text
    from .common import chosen_goals

    _ilp_only(args, "retrieval with substitutes")
    ws = load(args, console)
    (gid,) = chosen_goals(args, ws)
    ctx = ws.context()
    res = retrieve_with_substitutes(ctx, gid, read_substitutes(data_file(args, args.substitutes)),
                                    objective=args.objective,
                                    costs=_costs(args), limits=limits(args))
    _write_tree(args, console, ws, res)
    recipe = _recipe(args, res, ctx)
    return _print(args, res, substitute_text(res, recipe), recipe)


def cmd_menu(args, console: Console) -> int:
    from ..analysis.menu import menu, menu_text

    if args.dishes is None and args.max_units is None:
        args.parser.error("give --dishes M, --max-units B, or both")
    if args.max_units is not None and args.max_units < 0:
        args.parser.error("--max-units must be at least 0")
    ws = load(args, console)
    goals = every_goal(ws, "menu", empty="menu: no dishes: give --goals FILE (or a data folder with goal_nodes.json)",
                       fix="fix the goals file: each dish an object of this FOON")
    ctx = ws.context()
    res = menu(ctx, goals, args.dishes, args.max_units, objective=args.objective, costs=_costs(args),
               limits=limits(args))
    if args.json:
        dump(res.to_dict())
    else:
        print(menu_text(res))
        if args.steps and res.tree is not None:
            from ..present.steps import result_recipe
            print("\n" + result_recipe(res.tree, ctx).text().rstrip())
    return exit_code(res.status)
