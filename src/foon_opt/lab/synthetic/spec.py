"""What both synthetic generators share: the result types, the integer spec, vocabularies."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

from ...foon import Foon
from ...model import FunctionalUnit, ObjectNode
from ...profile import Profile

#: Motion names of the synthetic units (real FOON motions); ``wash`` is added by :func:`foon_like`.
MOTIONS = ("pick-and-place", "pour", "chop", "slice", "dice", "mix", "stir", "beat", "whisk",
           "fry", "boil", "simmer", "bake", "grill", "season", "sprinkle", "spread", "knead",
           "peel", "grate", "squeeze", "blend", "scoop", "cook", "heat", "toast", "cut", "mash",
           "fold", "strain")
INGREDIENTS = ("egg", "flour", "milk", "butter", "sugar", "salt", "pepper", "onion", "garlic",
                "tomato", "potato", "carrot", "celery", "rice", "pasta", "cheese", "cream",
                "olive oil", "vinegar", "lemon", "lime", "basil", "parsley", "chicken", "beef",
                "pork", "fish", "shrimp", "bread", "lettuce", "cucumber", "bell pepper",
                "mushroom", "spinach", "yogurt", "honey", "cinnamon", "vanilla extract",
                "chocolate", "water")
CONTAINERS = ("bowl", "pot", "pan", "plate", "cup", "cutting board", "baking sheet", "mixing bowl",
               "saucepan", "blender", "glass", "tray")
TOOLS = ("knife", "spoon", "spatula", "whisk", "ladle", "tongs", "peeler", "grater", "fork",
          "sponge")
EXOTIC = ("saffron", "truffle", "yuzu", "sumac", "galangal", "epazote", "verjuice", "fenugreek")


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
class Spec:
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
        ins, outs = split_ids(new_id[self.in_obj], self.in_ptr), split_ids(new_id[self.out_obj], self.out_ptr)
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


def split_ids(flat: np.ndarray, ptr: np.ndarray) -> list[list[int]]:
    vals, p = flat.tolist(), ptr.tolist()
    return [vals[p[u]:p[u + 1]] for u in range(len(p) - 1)]


def labels(vocab: tuple[str, ...], n: int) -> list[str]:
    """``n`` distinct labels: the vocabulary, then ``"egg 2"``, ``"flour 2"``, ..."""
    k = len(vocab)
    return [vocab[i % k] if i < k else f"{vocab[i % k]} {i // k + 1}" for i in range(n)]


def csr(n_units: int, unit: np.ndarray, slot: np.ndarray, obj: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CSR (ptr, objects) from (unit, slot, object) triples, ordered by unit then slot."""
    order = np.lexsort((slot, unit))
    ptr = np.zeros(n_units + 1, dtype=np.int64)
    np.cumsum(np.bincount(unit, minlength=n_units), out=ptr[1:])
    return ptr, obj[order].astype(np.int64)


def check_size(n_units: int, seed) -> int:
    n = int(n_units)
    if n < 1 or n != n_units:
        raise ValueError(f"n_units must be a positive integer, got {n_units!r}")
    if seed is None:
        raise ValueError("give a seed: synthetic FOONs are reproducible by construction")
    return n


# ----------------------------------------------------------------------------- rates
def random_profile(foon: Foon, seed: int = 0, low: float = 0.5, high: float = 1.0) -> Profile:
    """A robot profile with one success rate per motion of ``foon``, uniform in ``[low, high]``.

    Rates are drawn in :attr:`Foon.motions` order, so the same FOON and seed give the same
    profile.

    Examples
    --------
    >>> from foon_opt.lab.synthetic import foon_like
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
