"""Seeded synthetic FOONs for tests and benchmarks: real :class:`~foon_opt.foon.Foon` objects.

Two generators, both vectorised with a :class:`numpy.random.Generator` and deterministic for
a seed (the same arguments give the same units, in the same order, with the same objects):

:func:`foon_like`
    shaped like the real FOONs (course-2021-10, foon-111): recipes are chains and trees of
    3-40 units that share one pool of kitchen items (ingredients, containers, tools); most
    objects have exactly one producer; about ``alt`` of the intermediates get a second one
    (an alternative unit, sometimes shorter, sometimes needing an ingredient the kitchen
    lacks, or a later unit that gives an earlier state back: a cycle); containers cycle
    through ``empty -> ... -> dirty -> wash -> empty``; a few units take an intermediate of
    an earlier recipe.  Every goal (the last state of each recipe) is reachable.
:func:`uniform`
    a hard random AND/OR graph: every made object has 1-4 producers, every unit 1-5 inputs
    drawn from the kitchen and other objects; one producer of each object uses only earlier
    objects (so every object is reachable), the others may close cycles.

Each returns a :class:`Synthetic` ``(foon, kitchen, goals)``: the FOON built by
:meth:`Foon.from_units` from :class:`~foon_opt.model.ObjectNode` and
:class:`~foon_opt.model.FunctionalUnit` values, so every retriever, the validator and the
writers work on it.  :func:`foon_like_arrays` and :func:`uniform_arrays` give the same
instances as plain integer lists (:class:`SyntheticArrays`) whose object ids are exactly the
ids of the FOON (:attr:`Foon.object_id`), for the solver-level code and its tests.

All objects carry a state or a container except the tools (``knife``), which are bare and so
free under ``course`` semantics; every tool is in the kitchen too, so ``strict`` and
``course`` agree on what can be made.

Examples
--------
>>> from foon_opt.lab.synthetic import foon_like
>>> foon, kitchen, goals = foon_like(200, seed=1)
>>> foon.n_units, len(goals) > 3, all(g in foon.object_id for g in goals)
(200, True, True)
>>> foon_like(200, seed=1).foon.units == foon.units
True
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

from ..foon import Foon
from ..model import RELATION, FunctionalUnit, ObjectNode, StateLine
from ..profile import Profile

__all__ = ["Synthetic", "SyntheticArrays", "foon_like", "foon_like_arrays", "uniform",
           "uniform_arrays", "random_profile", "MOTIONS"]

#: Motion names of the synthetic units (real FOON motions); ``wash`` is added by :func:`foon_like`.
MOTIONS = ("pick-and-place", "pour", "chop", "slice", "dice", "mix", "stir", "beat", "whisk",
           "fry", "boil", "simmer", "bake", "grill", "season", "sprinkle", "spread", "knead",
           "peel", "grate", "squeeze", "blend", "scoop", "cook", "heat", "toast", "cut", "mash",
           "fold", "strain")
_INGREDIENTS = ("egg", "flour", "milk", "butter", "sugar", "salt", "pepper", "onion", "garlic",
                "tomato", "potato", "carrot", "celery", "rice", "pasta", "cheese", "cream",
                "olive oil", "vinegar", "lemon", "lime", "basil", "parsley", "chicken", "beef",
                "pork", "fish", "shrimp", "bread", "lettuce", "cucumber", "bell pepper",
                "mushroom", "spinach", "yogurt", "honey", "cinnamon", "vanilla extract",
                "chocolate", "water")
_CONTAINERS = ("bowl", "pot", "pan", "plate", "cup", "cutting board", "baking sheet", "mixing bowl",
               "saucepan", "blender", "glass", "tray")
_TOOLS = ("knife", "spoon", "spatula", "whisk", "ladle", "tongs", "peeler", "grater", "fork",
          "sponge")
_EXOTIC = ("saffron", "truffle", "yuzu", "sumac", "galangal", "epazote", "verjuice", "fenugreek")


class Synthetic(NamedTuple):
    """A synthetic instance: the FOON, the kitchen and the goal objects.

    Attributes
    ----------
    foon : Foon
        Built with :meth:`Foon.from_units`; no unit is a duplicate, so ``foon.n_units``
        is the number asked for.
    kitchen : frozenset of ObjectNode
        The kitchen pool (a few items may appear in no unit).
    goals : list of ObjectNode
        Reachable goal objects, in FOON order.
    """

    foon: Foon
    kitchen: frozenset
    goals: list


class SyntheticArrays(NamedTuple):
    """The same instance as integer lists; ids are the FOON's object ids.

    Attributes
    ----------
    inputs, outputs : list of list of int
        Per unit (FOON order), its input / output object ids in the unit's own order.
    n_objects : int
        Number of objects appearing in some unit.
    kitchen : list of int
        Ids of the kitchen items that appear in some unit (sorted).
    goals : numpy.ndarray
        Goal object ids.
    """

    inputs: list
    outputs: list
    n_objects: int
    kitchen: list
    goals: np.ndarray


# ----------------------------------------------------------------------------- internals
@dataclass
class _Spec:
    """An instance over internal object ids, units in final FOON order (CSR)."""

    n_objects: int
    in_ptr: np.ndarray
    in_obj: np.ndarray
    out_ptr: np.ndarray
    out_obj: np.ndarray
    motion: np.ndarray            # index into motions, per unit
    motions: tuple[str, ...]
    kitchen: np.ndarray           # internal ids
    goals: np.ndarray             # internal ids
    nodes: Callable[[np.ndarray], list[ObjectNode]]
    source: str

    def renumber(self) -> tuple[np.ndarray, np.ndarray]:
        """``(order, new_id)``: internal ids by first appearance (inputs before outputs,
        unit by unit, as :meth:`Foon.from_units` numbers them), and the inverse map (-1: absent)."""
        n_in, n_out = np.diff(self.in_ptr), np.diff(self.out_ptr)
        pos_in = np.arange(self.in_obj.size) + np.repeat(self.out_ptr[:-1], n_in)
        pos_out = np.arange(self.out_obj.size) + np.repeat(self.in_ptr[1:], n_out)
        flat = np.empty(self.in_obj.size + self.out_obj.size, dtype=np.int64)
        flat[pos_in] = self.in_obj
        flat[pos_out] = self.out_obj
        uniq, first = np.unique(flat, return_index=True)
        order = uniq[np.argsort(first, kind="stable")]
        new_id = np.full(self.n_objects, -1, dtype=np.int64)
        new_id[order] = np.arange(order.size)
        return order, new_id

    def arrays(self) -> SyntheticArrays:
        order, new_id = self.renumber()
        ins, outs = _split(new_id[self.in_obj], self.in_ptr), _split(new_id[self.out_obj], self.out_ptr)
        kit = np.sort(new_id[self.kitchen])
        return SyntheticArrays(ins, outs, int(order.size), kit[kit >= 0].tolist(), new_id[self.goals])

    def foon(self) -> Synthetic:
        order, _ = self.renumber()
        nodes = self.nodes(order)
        node_of = dict(zip(order.tolist(), nodes))
        # tuples of nodes per unit, by slicing one flat list (no per-object lookups twice)
        flat_in = [node_of[i] for i in self.in_obj.tolist()]
        flat_out = [node_of[i] for i in self.out_obj.tolist()]
        ip, op = self.in_ptr.tolist(), self.out_ptr.tolist()
        names = [self.motions[m] for m in self.motion.tolist()]
        units = [FunctionalUnit(tuple(flat_in[ip[u]:ip[u + 1]]), names[u], tuple(flat_out[op[u]:op[u + 1]]))
                 for u in range(len(names))]
        del flat_in, flat_out
        foon = Foon.from_units(units, [self.source])
        if foon.n_units != len(units) or foon.n_objects != len(nodes):  # pragma: no cover - a generator bug
            raise AssertionError("synthetic units are not distinct or object ids drifted")
        kitchen = frozenset(self.nodes(self.kitchen))
        goals = [node_of[g] for g in self.goals.tolist()]
        return Synthetic(foon, kitchen, goals)


def _split(flat: np.ndarray, ptr: np.ndarray) -> list[list[int]]:
    vals, p = flat.tolist(), ptr.tolist()
    return [vals[p[u]:p[u + 1]] for u in range(len(p) - 1)]


def _names(vocab: tuple[str, ...], n: int) -> list[str]:
    """``n`` distinct labels: the vocabulary, then ``"egg 2"``, ``"flour 2"``, ..."""
    k = len(vocab)
    return [vocab[i % k] if i < k else f"{vocab[i % k]} {i // k + 1}" for i in range(n)]


def _csr(n_units: int, unit: np.ndarray, slot: np.ndarray, obj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CSR (ptr, objects) from (unit, slot, object) triples, ordered by unit then slot."""
    order = np.lexsort((slot, unit))
    ptr = np.zeros(n_units + 1, dtype=np.int64)
    np.cumsum(np.bincount(unit, minlength=n_units), out=ptr[1:])
    return ptr, obj[order].astype(np.int64)


def _check(n_units: int, seed) -> int:
    n = int(n_units)
    if n < 1 or n != n_units:
        raise ValueError(f"n_units must be a positive integer, got {n_units!r}")
    if seed is None:
        raise ValueError("give a seed: synthetic FOONs are reproducible by construction")
    return n


# ----------------------------------------------------------------------------- foon_like
def _foon_like_spec(n_units, seed, n_kitchen=300, recipe=(3, 40), share=0.02, alt=0.1,
                    branch=0.15) -> _Spec:
    n_units = _check(n_units, seed)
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
    n_tool = max(1, min(len(_TOOLS), n_kitchen // 30))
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
    in_ptr, in_obj = _csr(n_total, U_in, S_in, O_in)
    out_ptr, out_obj = _csr(n_total, U_out, S_out, O_out)
    motions = MOTIONS + ("wash",)
    mot = np.empty(n_total, dtype=np.int64)
    mot[uid_main], mot[uid_alt], mot[wash_uid] = motion, alt_motion, len(MOTIONS)
    goals = o_step + rec_end

    # ---- labels
    ing_l, cont_l, tool_l = _names(_INGREDIENTS, n_ing), _names(_CONTAINERS, n_cont), _names(_TOOLS, n_tool)
    exo_l = _names(_EXOTIC, n_exo)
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
    return _Spec(o_by + n_by, in_ptr, in_obj, out_ptr, out_obj, mot, motions, kitchen, goals, nodes, src)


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
    return _foon_like_spec(n_units, seed, n_kitchen, recipe, share, alt, branch).foon()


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
    return _foon_like_spec(n_units, seed, n_kitchen, recipe, share, alt, branch).arrays()


# ----------------------------------------------------------------------------- uniform
def _uniform_spec(n_units, seed, n_kitchen=50, fan_in=(1, 5), producers=(1, 4), back=0.3,
                  kitchen_share=0.1, n_goals=25) -> _Spec:
    n_units = _check(n_units, seed)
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
    in_ptr, in_obj = _csr(n_units, uu, ss, cand[uu, ss])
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
    return _Spec(K + M, in_ptr, in_obj, out_ptr, out_obj, motion, MOTIONS, np.arange(K), goals, nodes, src)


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
    return _uniform_spec(n_units, seed, n_kitchen, fan_in, producers, back, kitchen_share, n_goals).foon()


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
    return _uniform_spec(n_units, seed, n_kitchen, fan_in, producers, back, kitchen_share, n_goals).arrays()


# ----------------------------------------------------------------------------- rates
def random_profile(foon: Foon, seed: int = 0, low: float = 0.5, high: float = 1.0) -> Profile:
    """A robot profile with one success rate per motion of ``foon``, uniform in ``[low, high]``.

    Rates are drawn in :attr:`Foon.motions` order, so the same FOON and seed give the same
    profile.

    Examples
    --------
    >>> f = foon_like(100, seed=0).foon
    >>> p = random_profile(f, seed=3)
    >>> sorted(p.rates) == sorted(f.motions), all(0.5 <= r <= 1.0 for r in p.rates.values())
    (True, True)
    """
    if not 0.0 < low <= high <= 1.0:
        raise ValueError("rates need 0 < low <= high <= 1")
    rng = np.random.default_rng(seed)
    rates = rng.uniform(low, high, len(foon.motions))
    return Profile({m: float(r) for m, r in zip(foon.motions, rates)}, {}, None, f"<random seed={seed}>")
