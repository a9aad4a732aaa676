"""The hard uniform generator: a random AND/OR graph with 1-4 producers per object."""
from __future__ import annotations

import numpy as np

from ...identity import StateLine
from ...model import ObjectNode
from .spec import MOTIONS, Spec, Synthetic, SyntheticArrays, check_size, csr


# ----------------------------------------------------------------------------- uniform
def uniform_spec(n_units, seed, n_kitchen=50, fan_in=(1, 5), producers=(1, 4), back=0.3,
                  kitchen_share=0.1, n_goals=25) -> Spec:
    n_units = check_size(n_units, seed)
    f_lo, f_hi = int(fan_in[0]), int(fan_in[1])
    p_lo, p_hi = int(producers[0]), int(producers[1])
    if not (1 <= f_lo <= f_hi and 1 <= p_lo <= p_hi):
        raise ValueError("fan_in and producers must be ranges (lo, hi) with 1 <= lo <= hi")
    if p_hi > len(MOTIONS):
        raise ValueError(f"at most {len(MOTIONS)} producers per object (one motion each)")
    if n_kitchen < 1:
        raise ValueError("n_kitchen must be at least 1")
    for name, v in (("back", back), ("kitchen_share", kitchen_share)):
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"{name} must be a probability in [0, 1], got {v!r}")
    rng = np.random.default_rng(seed)
    K = int(n_kitchen)
    # producers per made object, cut to exactly n_units units
    p = rng.integers(p_lo, p_hi + 1, n_units)
    cum = np.cumsum(p)
    M = int(np.searchsorted(cum, n_units, side="left")) + 1   # objects needed
    p = p[:M].copy()
    p[-1] -= int(cum[M - 1] - n_units)
    if p[-1] < 1:  # pragma: no cover - searchsorted guarantees p[-1] >= 1
        raise AssertionError("producer counts")
    obj = np.repeat(np.arange(M), p)                          # made object of each unit (local index)
    first = np.concatenate(([0], np.cumsum(p)[:-1]))
    rank = np.arange(n_units) - first[obj]
    safe_rank = np.floor(rng.random(M) * p).astype(np.int64)  # which producer uses earlier objects only
    safe = rank == safe_rank[obj]
    n_in = rng.integers(f_lo, f_hi + 1, n_units)
    own = K + obj
    u_kitchen = rng.integers(0, K, (n_units, f_hi))
    u_earlier = K + np.floor(rng.random((n_units, f_hi)) * obj[:, None]).astype(np.int64)  # in [K, own)
    u_any = K + np.floor(rng.random((n_units, f_hi)) * M).astype(np.int64)
    from_kitchen = (rng.random((n_units, f_hi)) < kitchen_share) | (obj[:, None] == 0)
    anywhere = (~safe[:, None]) & (rng.random((n_units, f_hi)) < back)
    cand = np.where(from_kitchen, u_kitchen, np.where(anywhere, u_any, u_earlier))
    cand = np.where(cand == own[:, None], own[:, None] - 1, cand)   # never its own output
    used = np.arange(f_hi)[None, :] < n_in[:, None]
    for a in range(1, f_hi):                                   # drop repeats inside a unit
        for b in range(a):
            used[:, a] &= ~(used[:, b] & (cand[:, b] == cand[:, a]))
    base = rng.integers(0, len(MOTIONS), M)
    motion = (base[obj] + rank) % len(MOTIONS)                # distinct motions: distinct units
    uu, ss = np.nonzero(used)
    in_ptr, in_obj = csr(n_units, uu, ss, cand[uu, ss])
    out_ptr = np.arange(n_units + 1, dtype=np.int64)
    out_obj = own.astype(np.int64)
    lo_goal = K + M // 2
    goals = np.unique(np.linspace(lo_goal, K + M - 1, min(n_goals, M - M // 2)).astype(np.int64))
    made, whole = (StateLine("made"),), (StateLine("whole"),)

    def nodes(ids: np.ndarray) -> list[ObjectNode]:
        return [ObjectNode(f"stock {i + 1}", whole) if i < K else ObjectNode(f"item {i - K + 1}", made)
                for i in ids.tolist()]

    src = (f"synthetic:uniform(n_units={n_units}, seed={seed}, n_kitchen={n_kitchen}, fan_in={fan_in}, "
           f"producers={producers}, back={back}, kitchen_share={kitchen_share})")
    return Spec(K + M, in_ptr, in_obj, out_ptr, out_obj, motion, MOTIONS, np.arange(K), goals, nodes, src)


def uniform(n_units: int, seed: int = 0, *, n_kitchen: int = 50, fan_in=(1, 5), producers=(1, 4),
            back: float = 0.3, kitchen_share: float = 0.1, n_goals: int = 25) -> Synthetic:
    """A hard random FOON: many producers per object, wide units, cycles everywhere.

    Parameters
    ----------
    n_units : int
        Number of functional units (exact).
    seed : int
        Seed of the :func:`numpy.random.default_rng` generator.
    n_kitchen : int
        Kitchen items ``stock 1 (whole)`` ...; made objects are ``item 1 (made)`` ...
    fan_in : (int, int)
        Inputs per unit, uniform in the range (repeats drawn are dropped, so a unit may
        have fewer, never fewer than one).
    producers : (int, int)
        Producers per made object, uniform in the range (the last object gets what is left
        of the unit budget); each producer of one object has a different motion.
    back : float
        Probability that a made-object input of a producer other than the "safe" one is drawn
        from all made objects (later ones too, closing cycles) instead of the earlier ones.
    kitchen_share : float
        Probability that an input is a kitchen item (else a made object); the producers of
        the first made object take kitchen items only.
    n_goals : int
        Number of goals, spread evenly over the upper half of the made objects.

    Returns
    -------
    Synthetic
        ``(foon, kitchen, goals)``; every made object is reachable (its safe producer uses
        only the kitchen and earlier objects).

    Examples
    --------
    >>> foon, kitchen, goals = uniform(300, seed=2)
    >>> foon.n_units, {len(p) for p in foon.producers if p} <= {1, 2, 3, 4}
    (300, True)
    >>> 1 <= min(map(len, foon.unit_inputs)) <= max(map(len, foon.unit_inputs)) <= 5
    True
    """
    return uniform_spec(n_units, seed, n_kitchen, fan_in, producers, back, kitchen_share, n_goals).foon()


def uniform_arrays(n_units: int, seed: int = 0, *, n_kitchen: int = 50, fan_in=(1, 5),
                   producers=(1, 4), back: float = 0.3, kitchen_share: float = 0.1,
                   n_goals: int = 25) -> SyntheticArrays:
    """:func:`uniform` as integer lists (ids are those of ``uniform(...).foon``).

    Examples
    --------
    >>> a = uniform_arrays(300, seed=2)
    >>> len(a.inputs), a.n_objects == uniform(300, seed=2).foon.n_objects
    (300, True)
    """
    return uniform_spec(n_units, seed, n_kitchen, fan_in, producers, back, kitchen_share, n_goals).arrays()


