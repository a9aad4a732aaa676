"""Directed-graph helpers on integer ids, iterative (no recursion limit) and deterministic."""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components


def strong_components(n: int, tails: np.ndarray, heads: np.ndarray) -> np.ndarray:
    """The strongly connected component label of each of ``n`` nodes (edges ``tails -> heads``).

    >>> strong_components(3, np.array([0, 1]), np.array([1, 0])).tolist()
    [0, 0, 1]
    """
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    g = sp.csr_matrix((np.ones(len(tails)), (tails, heads)), shape=(n, n))
    return connected_components(g, directed=True, connection="strong")[1]


def find_cycle(successors: Mapping[int, Sequence[int]]) -> list[int]:
    """One cycle of a directed graph, as the nodes in order, or ``[]`` when there is none.

    Depth first from the smallest node, successors in the order given, with an explicit stack.

    >>> find_cycle({1: [2], 2: [3], 3: [1], 0: [1]})
    [1, 2, 3]
    >>> find_cycle({0: [1], 1: []})
    []
    """
    state: dict[int, int] = {}          # 1 on the current path, 2 finished
    for root in sorted(successors):
        if root in state:
            continue
        path: list[int] = [root]
        where = {root: 0}
        state[root] = 1
        stack = [iter(successors.get(root, ()))]
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                stack.pop()
                done = path.pop()
                where.pop(done)
                state[done] = 2
                continue
            s = state.get(nxt)
            if s == 1:
                return path[where[nxt]:]
            if s is None:
                state[nxt] = 1
                where[nxt] = len(path)
                path.append(nxt)
                stack.append(iter(successors.get(nxt, ())))
    return []
