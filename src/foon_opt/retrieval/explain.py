"""Why no tree came back: a proof of unreachability with the blocking objects, or not."""
from __future__ import annotations

import numpy as np

from .context import Context
from .result import Status


def forward_reachable(ctx: Context) -> np.ndarray:
    """Objects reachable from the kitchen by the relaxed fixpoint over all units."""
    from .bounds import forward_reachable as reach
    from .ilp import planning_problem

    return reach(planning_problem(ctx, 0))[0]


def blocking_objects(ctx: Context, goal: int) -> list[int]:
    """Unreachable objects with no producer that some producer path to the goal needs."""
    from .bounds import blocking_objects as blockers
    from .ilp import planning_problem

    return blockers(planning_problem(ctx, goal))


def why_unreachable(ctx: Context, goal: int, dead: list[int], method: str) -> tuple[Status, list[int], str]:
    reached = forward_reachable(ctx)
    if not reached[goal]:
        blockers = blocking_objects(ctx, goal)
        names = "; ".join(ctx.foon.objects[b].describe() for b in blockers[:10])
        msg = ("proved unreachable (forward reachability from the kitchen): no tree exists. "
               + (f"Blocking objects (no unit makes them and the kitchen lacks them): {names}. "
                  "Add them to the kitchen." if blockers else
                  "Every producer path to the goal runs through a cycle or a self-loop unit."))
        return Status.UNREACHABLE, blockers, msg
    names = "; ".join(ctx.foon.objects[b].describe() for b in dead[:10])
    return Status.NOT_FOUND, dead, (f"{method} found no tree, but one exists (the goal is reachable); "
                                    + (f"its choices ran into objects no unit makes: {names}. " if dead else "")
                                    + "Try --method ilp.")
