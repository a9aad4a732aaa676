"""Algorithm 1 of the paper: iterative deepening depth-first search for a task tree.

References
----------
S. Bondalapati, "Task Tree Retrieval for Robotic Cooking", Algorithm 1.
R. E. Korf, "Depth-first iterative-deepening: an optimal admissible tree search",
Artificial Intelligence 27 (1985).
"""
from __future__ import annotations

from .context import Context
from .unreachable import is_reachable


def iddfs(ctx: Context, goal: int, max_depth: int | None = None) -> tuple[list[int] | None, dict, list[int]]:
    """The paper's Algorithm 1, as its program runs it.

    For every object not in the kitchen the search selects one producing unit, the first
    in FOON order; inputs are explored depth first with a visited mark, and the depth
    bound grows from 1 until every object reached at depth 0 is in the kitchen. This is
    the rule that gives the paper's Fig. 5. The tree comes back in post-order (inputs'
    units before the unit that uses them).

    Returns ``(unit ids or None, stats, dead objects)``; dead objects are inputs on the
    chosen path that no unit makes and the kitchen lacks.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> iddfs(ctx, goal)[0]
    [0, 1]
    """
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    if avail[goal]:
        return [], {"depth": 0, "expanded": 0, "iterations": 0}, []
    limit = max_depth or ctx.foon.n_objects + 1
    expanded = 0
    for depth in range(1, limit + 1):
        visited: set[int] = set()
        in_tree: set[int] = set()
        post: list[int] = []
        dead: list[int] = []
        missed = False
        # Explicit stack of (object, remaining depth, unit or -1 when the unit is closed).
        stack: list[tuple[int, int, int]] = [(goal, depth, -1)]
        while stack:
            o, d, closing = stack.pop()
            if closing >= 0:
                post.append(closing)
                continue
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
        stats = {"depth": depth, "expanded": expanded, "iterations": depth}
        if dead:
            return None, stats, sorted(set(dead))
        if not missed:
            return post, stats, []
    return None, {"depth": limit, "expanded": expanded, "iterations": limit}, []


def iddfs_full(ctx: Context, goal: int, max_depth: int | None = None) -> tuple[list[int] | None, dict, list[int]]:
    """Iterative deepening that tries every producer in FOON order (with backtracking).

    At bound ``d`` an object is solved by the first unit, in FOON order, whose inputs are
    all solvable within ``d - 1``; the search returns the tree of the shallowest bound, so
    its depth is minimal, which the paper's first-producer program does not guarantee.
    Solvability of (object, remaining depth) does not depend on the path, so it is kept
    in a table across iterations (a transposition table), which makes each iteration linear.
    """
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    if avail[goal]:
        return [], {"depth": 0, "expanded": 0, "iterations": 0}, []
    if not is_reachable(ctx, goal):   # no bound would ever succeed
        return None, {"depth": 0, "expanded": 0, "iterations": 0}, []
    # (object, depth) -> unit; CUT when it failed because the bound cut it, DEAD when it fails at any bound.
    CUT, DEAD = -1, -2
    table: dict[tuple[int, int], int] = {}
    expanded = 0
    truncated = False

    def solve(o: int, r: int) -> bool:
        nonlocal expanded, truncated
        if avail[o]:
            return True
        if r == 0:
            truncated = True
            return False
        key = (o, r)
        hit = table.get(key)
        if hit is not None:
            truncated = truncated or hit == CUT
            return hit >= 0
        expanded += 1
        outer, truncated = truncated, False
        table[key] = DEAD
        for u in producers[o]:
            if o in needs[u]:
                continue   # a unit's own output never satisfies its own input
            if all(solve(n, r - 1) for n in needs[u]):
                table[key] = u
                break
        else:
            table[key] = CUT if truncated else DEAD
        truncated = outer or truncated
        return table[key] >= 0

    limit = max_depth or ctx.foon.n_objects + 1
    depth = 0
    for depth in range(1, limit + 1):
        truncated = False
        if solve(goal, depth):
            break
        if not truncated:
            return None, {"depth": depth, "expanded": expanded, "iterations": depth}, []
    else:
        return None, {"depth": limit, "expanded": expanded, "iterations": limit}, []

    tree: list[int] = []
    in_tree: set[int] = set()
    done: set[int] = set()
    on_path: set[int] = set()

    def extract(o: int, r: int) -> None:
        # Reuse an object already made elsewhere in the tree, unless it is an ancestor.
        if avail[o] or (o in done and o not in on_path):
            return
        u = table[(o, r)]
        on_path.add(o)
        for n in needs[u]:
            extract(n, r - 1)
        on_path.discard(o)
        done.add(o)
        if u not in in_tree:
            in_tree.add(u)
            tree.append(u)

    extract(goal, depth)
    return tree, {"depth": depth, "expanded": expanded, "iterations": depth}, []
