"""Algorithm 1 of the paper: iterative deepening depth-first search for a task tree.

Both searches are iterative (no recursion, so no recursion limit on long chains) and linear
in the size of the FOON: the paper's answer, the tree of the smallest depth bound that works,
is found without trying every bound from 1 (which is quadratic on an ``n``-unit chain).

References
----------
S. Bondalapati, "Task Tree Retrieval for Robotic Cooking", Algorithm 1.
R. E. Korf, "Depth-first iterative-deepening: an optimal admissible tree search",
Artificial Intelligence 27 (1985).
D. E. Knuth, "A generalization of Dijkstra's algorithm", Information Processing Letters 6 (1977).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

from .context import Context


class Pass(NamedTuple):
    """One depth-first pass of the paper's search at one bound."""

    post: list[int]       # the chosen units in post-order
    dead: list[int]       # objects reached with depth left that no unit makes and the kitchen lacks
    missed: bool          # an object not in the kitchen was reached with no depth left
    expanded: int
    deepest: int          # the largest depth (bound - depth left) at which an object not in the kitchen was reached

    @property
    def success(self) -> bool:
        return not self.dead and not self.missed


def first_producer_pass(avail: Sequence[bool], producers: Sequence[Sequence[int]],
                        needs: Sequence[Sequence[int]], goal: int, depth: int) -> Pass:
    """The paper's program at one depth bound: one producer per object (the first in FOON
    order), inputs explored depth first with a visited mark, and the bound cut at depth 0.

    >>> first_producer_pass([True, False], [[], [0]], [(0,)], 1, 1)
    Pass(post=[0], dead=[], missed=False, expanded=1, deepest=0)
    """
    visited: set[int] = set()
    in_tree: set[int] = set()
    post: list[int] = []
    dead: list[int] = []
    missed = False
    expanded = 0
    least = depth                  # the least depth left at which an object not in the kitchen was popped
    # Explicit stack of (object, remaining depth, unit or -1 when the unit is closed).
    stack: list[tuple[int, int, int]] = [(goal, depth, -1)]
    while stack:
        o, d, closing = stack.pop()
        if closing >= 0:
            post.append(closing)
            continue
        if not avail[o] and d < least:
            least = d
        if d == 0:
            missed = missed or not avail[o]
            continue
        if o in visited:
            continue
        visited.add(o)
        if avail[o]:
            continue
        expanded += 1
        cands = producers[o]
        if not cands:
            dead.append(o)
            continue
        u = cands[0]
        if u in in_tree:
            continue
        in_tree.add(u)
        stack.append((o, d, u))
        stack.extend((n, d - 1, -1) for n in reversed(needs[u]))
    return Pass(post, dead, missed, expanded, depth - least)


def iddfs(ctx: Context, goal: int, max_depth: int | None = None) -> tuple[list[int] | None, dict, list[int]]:
    """The paper's Algorithm 1, as its program runs it.

    For every object not in the kitchen the search selects one producing unit, the first
    in FOON order; inputs are explored depth first with a visited mark, and the answer is
    the tree of the smallest depth bound at which every object reached at depth 0 is in
    the kitchen. This is the rule that gives the paper's Fig. 5. The tree comes back in
    post-order (inputs' units before the unit that uses them).

    The paper's program tries the bounds 1, 2, 3, ... (quadratic on a long chain); this one
    makes one unbounded pass and reads the smallest bound off it (see the comment in the
    code), so ``stats["bounds_tried"]`` is 1. When the pass meets objects no unit makes, no
    bound succeeds; the dead objects named are all those the first-producer choices reach
    (the paper's loop names those of the first bound that meets one).

    Returns ``(unit ids or None, stats, dead objects)``.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> iddfs(ctx, goal)[0], iddfs(ctx, goal)[1]["depth"]
    ([0, 1], 2)
    """
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    if avail[goal]:
        return [], {"depth": 0, "expanded": 0, "bounds_tried": 0}, []
    # Why one pass is enough. (1) Success is monotone: at a bound d that succeeds, every object
    # not in the kitchen is popped with depth left (else `missed`), and an object popped with no
    # depth left is in the kitchen, so it pushes nothing whether it is cut or marked visited. At
    # d + 1 the pass therefore pops the same objects in the same order, each with one more level
    # left; the visited sets differ only by kitchen objects, which push nothing either way. So it
    # chooses the same units in the same post-order and succeeds too: success at d implies
    # success, with the same tree, at every bound >= d. (2) With n objects the pass at n + 1 never
    # cuts (every expanded object on a stack path is new), so it is the unbounded search; if it
    # fails (dead objects), every bound fails by (1). (3) If it succeeds, let k be the largest
    # depth at which it pops an object not in the kitchen. The pass at k + 1 pops the same
    # sequence (by the argument of (1): objects not in the kitchen keep depth left, kitchen
    # objects push nothing), so it succeeds; a pass at d <= k cannot succeed, since by (1) the
    # unbounded pass would then be its shifted copy and pop nothing outside the kitchen deeper
    # than d - 1 < k. So the smallest bound is k + 1 and its tree is the unbounded pass's tree.
    # tests/test_pathological.py checks this against the bound-by-bound loop with hypothesis.
    unbounded = ctx.foon.n_objects + 1
    p = first_producer_pass(avail, producers, needs, goal, unbounded)
    stats = {"depth": None, "expanded": p.expanded, "bounds_tried": 1}
    if not p.success:
        return None, stats, sorted(set(p.dead))
    depth = p.deepest + 1
    if max_depth is not None and depth > max_depth:
        return None, stats, []
    stats["depth"] = depth
    return p.post, stats, []


def backward_cone(goal: int, avail: Sequence[bool], producers: Sequence[Sequence[int]],
                  needs: Sequence[Sequence[int]]) -> list[int]:
    """The units that can matter for ``goal``: its producers, their needed inputs' producers,
    and so on (objects in the kitchen are not followed), in the order found.

    >>> backward_cone(2, [True, False, False], [[], [0], [1]], [(0,), (1,)])
    [1, 0]
    """
    seen_obj, seen_unit, order, stack = {goal}, set(), [], [goal]
    while stack:
        o = stack.pop()
        if avail[o]:
            continue
        for u in producers[o]:
            if u not in seen_unit:
                seen_unit.add(u)
                order.append(u)
                for n in needs[u]:
                    if n not in seen_obj:
                        seen_obj.add(n)
                        stack.append(n)
    return order


def depth_levels(avail: Sequence[bool], needs: Sequence[Sequence[int]], outputs: Sequence[Sequence[int]],
                 units: Sequence[int] | None = None) -> dict[int, int]:
    """The smallest depth bound at which each object can be made, using ``units`` (default all).

    An object in the kitchen has level 0; another has ``1 + min`` over its producers (that
    do not need it as an input) of the largest level of the producer's inputs; an object no
    bound makes has no entry. Computed as Knuth's generalisation of Dijkstra's algorithm
    with ``max`` as the combining function, in buckets by level: linear in the size of the
    units. Levels of the objects of a :func:`backward_cone` need only the cone's units.

    >>> depth_levels([True, False, False], [(0,), (1,)], [(1,), (2,)])
    {0: 0, 1: 1, 2: 2}
    """
    units = range(len(needs)) if units is None else units
    level: dict[int, int] = {}
    users: dict[int, list[int]] = {}
    waiting: dict[int, int] = {}
    buckets: list[list[int]] = [[]]
    ready: list[int] = []
    for u in units:
        ins = needs[u]
        distinct = ins if len(ins) < 2 else set(ins)      # one input (a chain's units): no set to build
        waiting[u] = len(distinct)
        if not distinct:
            ready.append(u)
        for o in distinct:
            if o in users:
                users[o].append(u)
            else:
                users[o] = [u]
            if avail[o] and o not in level:
                level[o] = 0
                buckets[0].append(o)

    settled: set[int] = set()
    at, fired = 0, ready         # the units whose inputs' largest level is `at`
    while at < len(buckets):
        for o in buckets[at]:
            if o in settled or level[o] != at:
                continue
            settled.add(o)
            for u in users.get(o, ()):
                left = waiting[u] - 1
                waiting[u] = left
                if left == 0:            # o is its last input to settle: its inputs' largest level is `at`
                    fired.append(u)
        at += 1
        for u in fired:              # their outputs are made at level `at` (never serving the unit itself)
            ins = needs[u]
            for o in outputs[u]:
                if level.get(o, at + 1) > at and o not in ins:
                    level[o] = at
                    if len(buckets) <= at:
                        buckets.append([])
                    buckets[at].append(o)
        fired = []
    return level


def iddfs_full(ctx: Context, goal: int, max_depth: int | None = None) -> tuple[list[int] | None, dict, list[int]]:
    """Iterative deepening that tries every producer in FOON order (with backtracking).

    At bound ``d`` an object is solved by the first unit, in FOON order, whose inputs are
    all solvable within ``d - 1``; the search returns the tree of the shallowest bound, so
    its depth is minimal, which the paper's first-producer program does not guarantee.
    Whether an object is solvable within ``r`` does not depend on the path and grows with
    ``r``, so the smallest such ``r`` of every object of the goal's backward cone
    (:func:`depth_levels`) answers every bound at once: the shallowest bound is the goal's
    level (``stats["bounds_tried"]`` is 1), and the tree is read off the levels exactly as the
    bound-by-bound search builds it.
    """
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    if avail[goal]:
        return [], {"depth": 0, "expanded": 0, "bounds_tried": 0}, []
    # A level exists exactly when forward reachability reaches the object (a unit never serves
    # its own output, but then that output was reached before it), so no separate check is
    # needed; only the goal's backward cone of units can matter.
    inf = float("inf")
    level = depth_levels(avail, needs, ctx.foon.unit_outputs, backward_cone(goal, avail, producers, needs))
    limit = max_depth or ctx.foon.n_objects + 1
    stats = {"depth": None, "expanded": sum(1 for o in level if not avail[o]), "bounds_tried": 1}
    if level.get(goal, inf) > limit:
        return None, stats, []
    depth = level[goal]
    stats["depth"] = depth

    def choose(o: int, r: int) -> int:
        """The first unit in FOON order that makes ``o`` from inputs solvable within ``r - 1``."""
        for u in producers[o]:
            ins = needs[u]
            if o not in ins and all(level.get(n, inf) < r for n in ins):
                return u
        raise RuntimeError(f"internal error: no producer of object {o} within depth {r - 1}")   # levels say one exists

    tree: list[int] = []
    in_tree: set[int] = set()
    done: set[int] = set()
    on_path: set[int] = set()
    # The post-order walk of the bound-by-bound search, with an explicit stack of (object,
    # remaining depth) to enter and (object, ~unit) to leave; a unit's inputs are pushed in
    # reverse, so each is entered after the ones before it are done, as the recursion does.
    # An object is entered once (no choice is cached): one already made elsewhere in the tree
    # is reused, unless it is an ancestor, which is entered again with less depth left.
    stack: list[tuple[int, int]] = [(goal, depth)]
    while stack:
        o, r = stack.pop()
        if r < 0:                                  # leaving o, made by unit ~r
            on_path.discard(o)
            done.add(o)
            u = ~r
            if u not in in_tree:
                in_tree.add(u)
                tree.append(u)
            continue
        if avail[o] or (o in done and o not in on_path):
            continue
        on_path.add(o)
        u = choose(o, r)
        stack.append((o, ~u))
        ins = needs[u]
        if len(ins) == 1:
            stack.append((ins[0], r - 1))
        else:
            stack += [(n, r - 1) for n in reversed(ins)]
    return tree, stats, []
