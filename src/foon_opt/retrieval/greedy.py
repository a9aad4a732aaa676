"""Algorithms 2 and 3 of the paper: one level-wise search, two rules for choosing a unit.

References
----------
S. Bondalapati, "Task Tree Retrieval for Robotic Cooking", Algorithms 2 and 3.
"""
from __future__ import annotations

from collections.abc import Sequence

from ..errors import InputError
from .context import Context


def level_search(ctx: Context, goal: int, score: Sequence[float]) -> tuple[list[int] | None, dict, list[int]]:
    """From the goal, each object not in the kitchen gets its lowest-score producer.

    Ties go to the first producer in FOON order. Each object is explored once, each unit
    taken once. Returns ``(unit ids or None, stats, dead objects)``; the units come in
    post-order (a unit after the units that make its inputs), an execution order whenever
    the chosen units do not wait on each other in a cycle.

    The paper explores level by level and reverses the list of chosen units; the choice of
    an object's producer does not depend on when the object is reached, so the units chosen
    (and the objects explored, and the dead ones) are the same in any order of exploration.
    Depth first gives the post-order for free, where the reversed level order is often no
    execution order (a unit reached late may need an object whose producer was reached
    early) and the validator would have to look for one.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> level_search(ctx, goal, ctx.input_counts)[0]
    [0, 1]
    """
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    # An explicit stack of objects; ~u (a negative number) closes unit u once its inputs are done.
    stack = [goal]
    explored: set[int] = set()
    tree: list[int] = []
    in_tree: set[int] = set()
    dead: list[int] = []
    pop, push, explore, close = stack.pop, stack.append, explored.add, tree.append
    while stack:
        o = pop()
        if o < 0:
            close(~o)
            continue
        if o in explored:
            continue
        explore(o)
        if avail[o]:
            continue
        cands = producers[o]
        if not cands:
            dead.append(o)
            continue
        best = cands[0]
        if len(cands) > 1:
            low = score[best]
            for u in cands[1:]:
                if score[u] < low:
                    best, low = u, score[u]
        if best in in_tree:
            continue
        in_tree.add(best)
        push(~best)
        for n in reversed(needs[best]):            # the first input's units come first
            if n not in explored:
                if avail[n]:
                    explore(n)                     # at hand: nothing to wait for
                else:
                    push(n)
    stats = {"expanded": len(explored), "levels": None}
    if dead:
        return None, stats, sorted(set(dead))
    return tree, stats, []


def heuristic1(ctx: Context, goal: int) -> tuple[list[int] | None, dict, list[int]]:
    """Heuristic 1: the producer with the highest success rate (robot profile).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> heuristic1(ctx, goal)[0]
    [0, 1]
    """
    return level_search(ctx, goal, ctx.neg_rates)


def heuristic2(ctx: Context, goal: int, count: str = "paper") -> tuple[list[int] | None, dict, list[int]]:
    """Heuristic 2: the producer with the fewest inputs.

    ``count="paper"`` counts, as the paper's program does, each input node plus the
    ingredients of an input beyond its first (``bowl contains {a, b, c}`` counts 3); this
    is the rule that reproduces Fig. 5. ``count="inputs"`` counts input nodes only.
    """
    if count not in ("paper", "inputs"):
        raise InputError(f"unknown count rule {count!r}; use 'paper' or 'inputs'")
    return level_search(ctx, goal, ctx.h2_counts if count == "paper" else ctx.input_counts)
