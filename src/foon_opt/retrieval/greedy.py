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
    """Breadth-first from the goal; each object not in the kitchen gets its lowest-score producer.

    Ties go to the first producer in FOON order. Each object is explored once, each unit
    taken once; the list of chosen units is reversed at the end, as in the paper.
    Returns ``(unit ids or None, stats, dead objects)``.
    """
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    queue = [goal]
    seen = {goal}
    tree: list[int] = []
    in_tree: set[int] = set()
    dead: list[int] = []
    head = 0
    while head < len(queue):
        o = queue[head]
        head += 1
        if avail[o]:
            continue
        cands = producers[o]
        if not cands:
            dead.append(o)
            continue
        best = cands[0]
        for u in cands[1:]:
            if score[u] < score[best]:
                best = u
        if best in in_tree:
            continue
        in_tree.add(best)
        tree.append(best)
        for n in needs[best]:
            if n not in seen:
                seen.add(n)
                queue.append(n)
    stats = {"expanded": head, "levels": None}
    if dead:
        return None, stats, sorted(set(dead))
    tree.reverse()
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
