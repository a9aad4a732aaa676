"""Why no tree came back: a proof that none exists, with what blocks it, or the method's own failure.

The one wording every retriever and analysis uses, read off
:func:`foon_opt.planning.bounds.explain_unreachable`.
"""
from __future__ import annotations

from ..planning.bounds import explain_unreachable, forward_reachable
from ..planning.status import Status
from ..wording import counted
from .context import Context


def is_reachable(ctx: Context, goal: int) -> bool:
    """Can ``goal`` be made from the kitchen at all (the relaxed forward fixpoint)?"""
    return bool(forward_reachable(ctx.problem(goal))[0][goal])


def unreachable_message(ctx: Context, goal: int) -> tuple[list[int], str]:
    """Blocking object ids and one message for a goal proved unreachable: the objects no unit
    makes and the kitchen lacks, the objects that can only be made from each other, and the
    units that need their own output."""
    why = explain_unreachable(ctx.problem(goal))
    msg = "proved: no task tree exists (forward reachability from the kitchen)."
    if why.blockers:
        names = "; ".join(ctx.foon.objects[b].describe() for b in why.blockers[:10])
        more = f" and {len(why.blockers) - 10} more" if len(why.blockers) > 10 else ""
        # adding every one is enough; past a few, explain's fewest purchases is the useful answer
        msg += (f" Blocking objects (no unit makes them and the kitchen lacks them): {names}{more}. "
                + ("Add them to the kitchen." if not more else "foon-opt explain finds the fewest to buy."))
    if why.cycle_objects:
        n = len(why.cycle_objects)
        msg += (f" {counted(n, 'object')} on the way can only be made from "
                f"{'each other' if n > 1 else 'itself'} (cyclic support).")
    if why.self_loop_units:
        loops = ", ".join(f"{u + 1} ({ctx.foon.units[u].motion})" for u in why.self_loop_units[:5])
        msg += f" Units that need their own output: {loops}."
    return why.blockers, msg


def why_no_tree(ctx: Context, goal: int, dead: list[int], method: str) -> tuple[Status, list[int], str]:
    """After a search found no tree: a proof that none exists, or the method's own failure."""
    if not is_reachable(ctx, goal):
        blockers, msg = unreachable_message(ctx, goal)
        return Status.UNREACHABLE, blockers, msg
    names = "; ".join(ctx.foon.objects[b].describe() for b in dead[:10])
    return Status.NOT_FOUND, dead, (f"{method} found no tree, but one exists (the goal is reachable); "
                                    + (f"its choices ran into objects no unit makes: {names}. " if dead else "")
                                    + "Try --method ilp.")
