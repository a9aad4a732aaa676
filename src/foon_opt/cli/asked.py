"""What the options ask beyond one plain goal: a human sharing the steps (``--human-costs``), a
meal (several ``--goal``, ``--all-of``), recipe variants (``--with``, ``--without``,
``--avoid-motion``, ``--patterns``): each read and checked once, for every subcommand."""
from __future__ import annotations

from ..errors import InputError
from .common import data_file, every_goal, limits, method_options


def asks_human(args) -> bool:
    """Is a human option given? (``--max-human``/``--min-reliability`` need ``--human-costs``.)"""
    given = getattr(args, "max_human", None) is not None or getattr(args, "min_reliability", None) is not None
    if given and not getattr(args, "human_costs", None):
        raise InputError("--max-human and --min-reliability need --human-costs FILE (motion<TAB>cost lines)")
    return bool(getattr(args, "human_costs", None))


def retrieve_one(args, ctx, gid: int):
    """One goal's tree as the options ask: by ``--method``, or with ``--human-costs`` the tree and who
    does each step chosen together (an :class:`~foon_opt.analysis.assignment.AssignedResult`)."""
    if not asks_human(args):
        from ..retrieval import retrieve
        return retrieve(ctx, gid, args.method, **method_options(args))
    from ..analysis.assignment import assign

    if args.method != "ilp":
        raise InputError("choosing the tree and who does each step is an exact model: use --method ilp")
    return assign(ctx, gid, human_costs(args, ctx), max_human=args.max_human,
                  min_reliability=args.min_reliability, limits=limits(args))


def human_costs(args, ctx):
    """``--human-costs FILE``, read; a motion of it that the FOON lacks gets a warning (its cost
    would apply to nothing, and the default line's cost take its place)."""
    from ..analysis.assignment import HumanCosts
    from ..io.files import reader_warning

    table = HumanCosts.read(data_file(args, args.human_costs))
    for motion, close in table.unknown_motions(u.motion_name for u in ctx.foon.units):
        reader_warning(unused_line(table.source, "motion", motion, close))
    return table


def prices(args, foon) -> dict[str, float] | None:
    """``--prices FILE`` (object<TAB>price lines), read; an object the FOON lacks gets a warning
    as a human-cost table's unknown motion does (its price would apply to nothing)."""
    from ..goals import close_labels
    from ..io.files import reader_warning, source_name
    from ..io.profile import read_costs

    if not args.prices:
        return None
    table = read_costs(args.prices, "object", "price")
    known = set(foon.by_label) | {o.describe() for o in foon.objects}
    for name in sorted(set(table) - known - {"*"}):
        reader_warning(unused_line(source_name(args.prices), "object", name, close_labels(foon, name, 3)))
    return table


def unused_line(source: str, kind: str, name: str, close: list[str]) -> str:
    """The warning for a table line naming a ``kind`` (motion, object) the FOON lacks.

    >>> unused_line("p.txt", "object", "caviar", [])
    "p.txt: object 'caviar' is not an object of this FOON; its line applies to nothing"
    """
    return (f"{source}: {kind} {name!r} is not a{'n' if kind[0] in 'aeiou' else ''} {kind} of this FOON"
            + (f" (closest: {', '.join(map(repr, close))})" if close else "") + "; its line applies to nothing")


def step_rates(res, ctx) -> tuple[list[float], list[str] | None]:
    """The success rate of whoever does each step, and who (None when the robot does them all)."""
    shared = getattr(res, "assignment", None)
    if shared:
        return [res.rates[u] for u in res.unit_ids], [shared.get(u, "robot") for u in res.unit_ids]
    return [ctx.rates[u] for u in res.unit_ids], None


def meal_goals(args, ws) -> list[int] | None:
    """The goal ids of a meal (``--goal`` repeated, or ``--goals FILE --all-of``); None for one goal."""
    labels = getattr(args, "goal_list", None) or []
    if getattr(args, "all_of", False):
        if labels:
            raise InputError("give either several --goal LABEL or --all-of (every goal of --goals), not both")
        return every_goal(ws, "--all-of")
    if len(labels) < 2:
        return None
    if getattr(args, "state", None) or getattr(args, "container", None):
        raise InputError("--state and --container narrow one goal; a meal's goals come from --goals FILE")
    return [ws.goal_id(label) for label in labels]


def asks_variants(args) -> bool:
    """Is a pattern option given? (Refused with the options that take many goals or trees.)"""
    if not any(getattr(args, k, None) for k in ("with_", "without", "avoid_motions", "patterns")):
        return False
    if getattr(args, "all_goals", False) or getattr(args, "out_dir", None) or getattr(args, "k", None):
        raise InputError("--with, --without, --avoid-motion and --patterns take one --goal (or a --patterns file); "
                         "they do not combine with --all-goals, --out-dir or --k")
    return True


def chosen_variants(args, ws) -> list | None:
    """The pattern queries the options name, as (pattern or goal id, Avoidance) pairs; None when
    no pattern option is given (a plain goal). ``--avoid-motion`` alone keeps the goal as named
    (one object) and only restricts the tree."""
    from ..goal_patterns import GoalPattern
    from ..io.patterns import read_patterns

    if not asks_variants(args):
        return None
    with_, without = args.with_, args.without
    motions, file = args.avoid_motions or [], args.patterns
    avoid = ws.avoidance(motions)
    if file:
        if with_ or without or args.state or args.container:
            raise InputError("give the pattern either in --patterns FILE or with --with/--without/--state/"
                             "--container, not both (a pattern's states and container go in the file)")
        patterns = read_patterns(file)
        if args.goal:
            label = args.goal.strip().lower()
            picked = [p for p in patterns if p.label == label]
            if not picked:
                raise InputError(f"--patterns {file} has no pattern for {args.goal!r}; its labels: "
                                 + ", ".join(dict.fromkeys(p.label for p in patterns)))
            patterns = picked
        return [(ws.checked_pattern(p, str(file)), avoid) for p in patterns]
    if not args.goal:
        args.parser.error("give --goal LABEL with --with/--without/--avoid-motion")
    if with_ or without:
        return [(GoalPattern(args.goal, tuple(with_ or ()), tuple(without or ()), (), tuple(args.state or ()),
                             args.container), avoid)]
    return [(ws.goal_id(args.goal, args.state, args.container), avoid)]
