"""Why no tree came back: a proof of unreachability with the blocking objects, or not."""
from __future__ import annotations

import numpy as np

from .context import Context
from .result import Status


def forward_reachable(ctx: Context) -> np.ndarray:
    """Objects reachable from the kitchen by the relaxed fixpoint over all units (cached)."""
    cache = ctx.__dict__.setdefault("_reach", None)
    if cache is not None:
        return cache
    needs, outs = ctx.needs, ctx.foon.unit_outputs
    reached = ctx.available.copy()
    missing = [len(n) for n in needs]
    waiting: list[list[int]] = [[] for _ in range(ctx.foon.n_objects)]
    queue = []
    for u, n in enumerate(needs):
        for o in n:
            waiting[o].append(u)
    fired = [False] * len(needs)
    for u, n in enumerate(needs):
        missing[u] = sum(1 for o in n if not reached[o])
        if missing[u] == 0:
            queue.append(u)
    while queue:
        u = queue.pop()
        if fired[u]:
            continue
        fired[u] = True
        for o in outs[u]:
            if not reached[o]:
                reached[o] = True
                for v in waiting[o]:
                    missing[v] -= 1
                    if missing[v] == 0:
                        queue.append(v)
    ctx.__dict__["_reach"] = reached
    return reached


def blocking_objects(ctx: Context, goal: int) -> list[int]:
    """Unreachable objects with no producer that some producer path to the goal needs."""
    reached = forward_reachable(ctx)
    seen = {goal}
    stack = [goal]
    out = []
    while stack:
        o = stack.pop()
        if reached[o]:
            continue
        prods = ctx.foon.producers[o]
        if not prods:
            out.append(o)
        for u in prods:
            for n in ctx.needs[u]:
                if n not in seen:
                    seen.add(n)
                    stack.append(n)
    return sorted(out)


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
