"""The FOON-shaped generator: recipes of chains and trees over one shared kitchen pool."""
from __future__ import annotations

import numpy as np

from ...identity import RELATION, StateLine
from ...model import ObjectNode
from .spec import (
    CONTAINERS,
    EXOTIC,
    INGREDIENTS,
    MOTIONS,
    TOOLS,
    Spec,
    Synthetic,
    SyntheticArrays,
    check_size,
    csr,
    labels,
)


# ----------------------------------------------------------------------------- foon_like
def foon_like_spec(n_units, seed, n_kitchen=300, recipe=(3, 40), share=0.02, alt=0.1,
                    branch=0.15) -> Spec:
    n_units = check_size(n_units, seed)
    lo, hi = (int(recipe), int(recipe)) if np.isscalar(recipe) else (int(recipe[0]), int(recipe[1]))
    if not 1 <= lo <= hi:
        raise ValueError(f"recipe lengths must satisfy 1 <= lo <= hi, got {recipe!r}")
    if n_kitchen < 3:
        raise ValueError("n_kitchen must be at least 3 (ingredients, containers, tools)")
    for name, v in (("share", share), ("alt", alt), ("branch", branch)):
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"{name} must be a probability in [0, 1], got {v!r}")
    rng = np.random.default_rng(seed)
    n_cont = max(1, n_kitchen // 10)
    n_tool = max(1, min(len(TOOLS), n_kitchen // 30))
    n_ing = n_kitchen - n_cont - n_tool
    n_exo = max(1, n_kitchen // 30)
    n_wash = min(n_cont, n_units // 20)
    target = n_units - n_wash                      # main steps + alternative units
    # id ranges of the internal numbering
    o_cont, o_tool, o_exo = n_ing, n_ing + n_cont, n_ing + n_cont + n_tool
    o_dirty = o_exo + n_exo
    o_step = o_dirty + n_cont

    # ---- recipes and steps: lay out enough steps, then cut at exactly `target` units
    S0 = target
    n_rec0 = S0 // lo + 1
    lengths = rng.integers(lo, hi + 1, n_rec0)
    rec = np.repeat(np.arange(n_rec0), lengths)[:S0]
    rec_start = np.concatenate(([0], np.cumsum(lengths)[:-1]))
    j = np.arange(S0) - rec_start[rec]
    start = (j == 0) | ((rng.random(S0) < branch) & (j >= 1))
    has_alt = (rng.random(S0) < 0.6 * alt) & ~start
    cum = np.cumsum(1 + has_alt)
    S = int(np.searchsorted(cum, target, side="right"))
    if cum[S - 1] < target:                        # one unit short: one more step, no alternative
        has_alt[S] = False
        S += 1
    rec, j, start, has_alt = rec[:S], j[:S], start[:S], has_alt[:S]
    n_rec = int(rec[-1]) + 1
    rec_end = np.minimum(rec_start[:n_rec] + lengths[:n_rec] - 1, S - 1)
    steps = np.arange(S)
    end = rec_end[rec]
    o_by = o_step + S

    # ---- per-step draws (fixed order: determinism)
    cont_draw = rng.integers(0, n_cont, S)
    n_ing_s = np.where(start, rng.integers(1, 3, S), rng.choice(3, S, p=[0.2, 0.5, 0.3]))
    ing = rng.integers(0, n_ing, (S, 2))
    use_tool = rng.random(S) < 0.3
    tool = rng.integers(0, n_tool, S)
    far_p = rng.random(S)
    far_u = rng.random(S)
    back_p = rng.random(S)
    back_d = rng.integers(2, 4, S)
    dirty_p = rng.random(S)
    by_p = rng.random(S)
    motion = rng.integers(0, len(MOTIONS), S)
    merge_u = rng.random(S)
    alt_skip = rng.random(S)
    alt_ing = rng.integers(0, n_ing, (S, 2))
    alt_n = rng.integers(1, 3, S)
    alt_exo = rng.random(S) < 0.3
    alt_exo_id = rng.integers(0, n_exo, S)
    alt_mot = rng.integers(1, len(MOTIONS), S)

    branch_of = np.maximum.accumulate(np.where(start, steps, 0))
    cont = cont_draw[branch_of]                    # each branch works in one container
    # branch ends: the step before a branch start of the same recipe; merged into a later step
    e = np.flatnonzero(start[1:] & (j[1:] >= 1))
    m_lo, m_hi = e + 2, end[e]
    merge_to = np.where(m_lo <= m_hi, m_lo + np.floor(merge_u[e] * (m_hi - m_lo + 1)).astype(np.int64), e + 1)
    far = (far_p < share) & (rec_start[rec] > 0)
    far_from = np.floor(far_u * rec_start[rec]).astype(np.int64)
    back = (back_p < 0.6 * alt) & (j >= 3) & ~start
    dirty = dirty_p < 0.1
    by = by_p < 0.3
    by_id = o_by + np.cumsum(by) - 1
    n_by = int(by.sum())

    # ---- main units: (step, slot, object) triples
    tri_u, tri_s, tri_o = [], [], []

    def put(u, slot, o):
        tri_u.append(np.asarray(u, dtype=np.int64))
        tri_s.append(np.full(np.size(u), slot, dtype=np.int64))
        tri_o.append(np.asarray(o, dtype=np.int64))

    chain = ~start
    put(steps[chain], 0, o_step + steps[chain] - 1)                  # the dish so far
    put(steps[start], 0, o_cont + cont[start])                       # an empty container
    put(merge_to, 1, o_step + e)                                     # a finished branch
    put(steps[far], 2, o_step + far_from[far])                       # from an earlier recipe
    put(steps[n_ing_s >= 1], 3, ing[n_ing_s >= 1, 0])
    two = (n_ing_s >= 2) & (ing[:, 1] != ing[:, 0])
    put(steps[two], 4, ing[two, 1])
    put(steps[use_tool], 5, o_tool + tool[use_tool])
    main_in = [np.concatenate(x) for x in (tri_u, tri_s, tri_o)]
    tri_u, tri_s, tri_o = [], [], []
    put(steps, 0, o_step + steps)
    put(steps[back], 1, o_step + steps[back] - back_d[back])
    put(steps[dirty], 2, o_dirty + cont[dirty])
    put(steps[by], 3, by_id[by])
    main_out = [np.concatenate(x) for x in (tri_u, tri_s, tri_o)]

    # ---- alternative producers of a step's dish (another motion; maybe a step shorter)
    a = np.flatnonzero(has_alt)
    skip = (alt_skip[a] < 0.5) & (j[a] >= 2) & ~start[np.maximum(a - 1, 0)]
    tri_u, tri_s, tri_o = [], [], []
    ar = np.arange(a.size)
    put(ar, 0, o_step + a - 1 - skip)
    put(ar, 3, alt_ing[a, 0])
    two = (alt_n[a] >= 2) & (alt_ing[a, 1] != alt_ing[a, 0])
    put(ar[two], 4, alt_ing[a[two], 1])
    put(ar[alt_exo[a]], 6, o_exo + alt_exo_id[a[alt_exo[a]]])
    alt_in = [np.concatenate(x) for x in (tri_u, tri_s, tri_o)]
    alt_out = [ar, np.zeros(a.size, dtype=np.int64), o_step + a]
    alt_motion = (motion[a] + alt_mot[a]) % len(MOTIONS)

    # ---- FOON order: each recipe's steps, then its alternatives; the wash units last
    key = np.concatenate([rec * 2, rec[a] * 2 + 1])
    order = np.lexsort((np.concatenate([steps, a]), key))
    uid = np.empty(order.size, dtype=np.int64)
    uid[order] = np.arange(order.size)
    uid_main, uid_alt = uid[:S], uid[S:]
    w = np.arange(n_wash)
    n_total = order.size + n_wash
    wash_uid = order.size + w
    U_in = np.concatenate([uid_main[main_in[0]], uid_alt[alt_in[0]], wash_uid, wash_uid])
    S_in = np.concatenate([main_in[1], alt_in[1], np.zeros(n_wash, np.int64), np.ones(n_wash, np.int64)])
    O_in = np.concatenate([main_in[2], alt_in[2], o_dirty + w, np.full(n_wash, o_tool + n_tool - 1)])
    U_out = np.concatenate([uid_main[main_out[0]], uid_alt[alt_out[0]], wash_uid])
    S_out = np.concatenate([main_out[1], alt_out[1], np.zeros(n_wash, np.int64)])
    O_out = np.concatenate([main_out[2], alt_out[2], o_cont + w])
    in_ptr, in_obj = csr(n_total, U_in, S_in, O_in)
    out_ptr, out_obj = csr(n_total, U_out, S_out, O_out)
    motions = MOTIONS + ("wash",)
    mot = np.empty(n_total, dtype=np.int64)
    mot[uid_main], mot[uid_alt], mot[wash_uid] = motion, alt_motion, len(MOTIONS)
    goals = o_step + rec_end

    # ---- labels
    ing_l, cont_l, tool_l = labels(INGREDIENTS, n_ing), labels(CONTAINERS, n_cont), labels(TOOLS, n_tool)
    exo_l = labels(EXOTIC, n_exo)
    whole, empty, dirty_s = (StateLine("whole"),), (StateLine("empty"),), (StateLine("dirty"),)
    step_state = [StateLine(f"step {k + 1}") for k in range(int(j.max()) + 1)]
    left_state = [(StateLine("leftover"), StateLine(f"step {k + 1}")) for k in range(int(j.max()) + 1)]
    inside = [StateLine("in", RELATION, c) for c in cont_l]
    dish: dict[int, str] = {}
    by_step = np.flatnonzero(by)
    rec_l, j_l, cont_s = rec.tolist(), j.tolist(), cont.tolist()

    def dish_label(r: int) -> str:
        s = dish.get(r)
        if s is None:
            s = dish[r] = f"dish {r + 1}"
        return s

    def nodes(ids: np.ndarray) -> list[ObjectNode]:
        out = []
        for i in ids.tolist():
            if i >= o_by:
                s = int(by_step[i - o_by])
                out.append(ObjectNode(dish_label(rec_l[s]), left_state[j_l[s]]))
            elif i >= o_step:
                s = i - o_step
                out.append(ObjectNode(dish_label(rec_l[s]), (step_state[j_l[s]], inside[cont_s[s]])))
            elif i >= o_dirty:
                out.append(ObjectNode(cont_l[i - o_dirty], dirty_s))
            elif i >= o_exo:
                out.append(ObjectNode(exo_l[i - o_exo], whole))
            elif i >= o_tool:
                out.append(ObjectNode(tool_l[i - o_tool]))
            elif i >= o_cont:
                out.append(ObjectNode(cont_l[i - o_cont], empty))
            else:
                out.append(ObjectNode(ing_l[i], whole))
        return out

    kitchen = np.arange(o_exo)
    src = (f"synthetic:foon_like(n_units={n_units}, seed={seed}, n_kitchen={n_kitchen}, recipe={recipe}, "
           f"share={share}, alt={alt}, branch={branch})")
    return Spec(o_by + n_by, in_ptr, in_obj, out_ptr, out_obj, mot, motions, kitchen, goals, nodes, src)


def foon_like(n_units: int, seed: int = 0, *, n_kitchen: int = 300, recipe=(3, 40), share: float = 0.02,
              alt: float = 0.1, branch: float = 0.15) -> Synthetic:
    """A FOON shaped like the real ones, with ``n_units`` distinct units.

    Parameters
    ----------
    n_units : int
        Number of functional units (exact).
    seed : int
        Seed of the :func:`numpy.random.default_rng` generator; the same arguments give
        identical units in identical order.
    n_kitchen : int
        Size of the shared kitchen pool: ~10 % containers (``bowl (empty)``), up to 10 bare
        tools (``knife``), the rest ingredients (``egg (whole)``).  ``n_kitchen // 30``
        exotic ingredients (``saffron (whole)``) exist but are not in the kitchen.
    recipe : int or (int, int)
        Recipe length in steps: fixed, or uniform in ``[lo, hi]`` (default 3-40).  The last
        recipe is cut where the unit budget ends.
    share : float
        Probability that a step also takes an intermediate of an earlier recipe.
    alt : float
        About this fraction of the intermediates gets a second producer: half by an
        alternative unit (another motion and ingredients, sometimes skipping a step,
        sometimes needing an exotic ingredient, i.e. unusable), half by a later step that
        also gives the state of two or three steps before back (a cycle).
    branch : float
        Probability that a step starts a new branch of its recipe (in a fresh container);
        the branch is merged into a later step, which makes the recipe a tree.

    Returns
    -------
    Synthetic
        ``(foon, kitchen, goals)``; goals are the last state of each recipe (``dish 7
        (step 12; in [pot])``), all reachable from the kitchen under both semantics.

    Notes
    -----
    Unit order: each recipe's steps, then its alternative units; ``n_kitchen // 10``
    ``wash`` units (``bowl (dirty)`` -> ``bowl (empty)``) come last.  About 1e5 units take
    ~2 s, 1e6 ~25 s and ~1.4 GB, almost all of it in the Python objects of the FOON; the
    integer form (:func:`foon_like_arrays`) takes ~4 s and ~0.7 GB at 1e6.

    Examples
    --------
    >>> foon, kitchen, goals = foon_like(500, seed=7)
    >>> foon.n_units, goals[0].describe()
    (500, 'dish 1 (step 38; in [plate 2])')
    >>> import collections
    >>> n = collections.Counter(len(p) for p in foon.producers)
    >>> n[1] > 4 * (n[2] + n[3])
    True
    """
    return foon_like_spec(n_units, seed, n_kitchen, recipe, share, alt, branch).foon()


def foon_like_arrays(n_units: int, seed: int = 0, *, n_kitchen: int = 300, recipe=(3, 40),
                     share: float = 0.02, alt: float = 0.1, branch: float = 0.15) -> SyntheticArrays:
    """:func:`foon_like` as integer lists, without building any Python object per node.

    Same parameters; the ids are those of ``foon_like(...).foon`` (first appearance,
    inputs before outputs, unit by unit).

    Returns
    -------
    SyntheticArrays
        ``(inputs, outputs, n_objects, kitchen, goals)``, ready for
        :meth:`PlanningProblem.from_lists <foon_opt.planning.problem.PlanningProblem.from_lists>`.

    Examples
    --------
    >>> ins, outs, n, kitchen, goals = foon_like_arrays(500, seed=7)
    >>> f = foon_like(500, seed=7).foon
    >>> ins == [list(i) for i in f.unit_inputs], n == f.n_objects
    (True, True)
    """
    return foon_like_spec(n_units, seed, n_kitchen, recipe, share, alt, branch).arrays()


