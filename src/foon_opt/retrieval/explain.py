"""Why no tree came back: a proof of unreachability with what blocks it, or not."""
from __future__ import annotations

import numpy as np

from .context import Context
from .result import Status


def forward_reachable(ctx: Context) -> np.ndarray:
    """Objects reachable from the kitchen by the relaxed fixpoint over all units."""
    from .bounds import forward_reachable as reach
    from .ilp import planning_problem

    return reach(planning_problem(ctx, 0))[0]


def unreachable_message(ctx: Context, goal: int) -> tuple[list[int], str]:
    """Blocking object ids and one message for a goal proved unreachable.

    The one wording every retriever uses: the objects no unit makes and the kitchen lacks,
    the objects that can only be made from each other, and the units that need their own
    output (from :func:`~foon_opt.retrieval.bounds.explain_unreachable`).
    """
    from .bounds import explain_unreachable
    from .ilp import planning_problem

    why = explain_unreachable(planning_problem(ctx, goal))
    msg = "proved: no task tree exists (forward reachability from the kitchen)."
    if why.blockers:
        names = "; ".join(ctx.foon.objects[b].describe() for b in why.blockers[:10])
        msg += f" Blocking objects (no unit makes them and the kitchen lacks them): {names}. Add them to the kitchen."
    if why.cycle_objects:
        msg += f" {len(why.cycle_objects)} objects on the way can only be made from each other (cyclic support)."
    if why.self_loop_units:
        loops = ", ".join(f"{u + 1} ({ctx.foon.units[u].motion})" for u in why.self_loop_units[:5])
        msg += f" Units that need their own output: {loops}."
    return why.blockers, msg


def why_unreachable(ctx: Context, goal: int, dead: list[int], method: str) -> tuple[Status, list[int], str]:
    """After a search found no tree: a proof that none exists, or the method's own failure."""
    if not forward_reachable(ctx)[goal]:
        blockers, msg = unreachable_message(ctx, goal)
        return Status.UNREACHABLE, blockers, msg
    names = "; ".join(ctx.foon.objects[b].describe() for b in dead[:10])
    return Status.NOT_FOUND, dead, (f"{method} found no tree, but one exists (the goal is reachable); "
                                    + (f"its choices ran into objects no unit makes: {names}. " if dead else "")
                                    + "Try --method ilp.")
