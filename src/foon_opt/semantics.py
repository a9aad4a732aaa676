"""Which inputs a unit really needs, and what is available without the kitchen.

Two semantics, always named in every report:

``strict``
    every input object must be in the kitchen or made by an earlier unit.
``course``
    the conventions of the FOON course programs that produced the paper's numbers:
    an object with no state, ingredients or container (``knife``) counts as available,
    and an input ``U contains {x}`` with ``U`` a utensil is satisfied when the same unit
    also takes ``x in [U]`` (the pair describes one physical situation twice).
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from .model import FunctionalUnit, ObjectNode

if TYPE_CHECKING:
    from .foon import Foon


class Semantics(str, Enum):
    STRICT = "strict"
    COURSE = "course"

    @classmethod
    def parse(cls, value: "str | Semantics") -> "Semantics":
        try:
            return cls(value)
        except ValueError:
            raise ValueError(f"unknown semantics {value!r}; use 'strict' or 'course'") from None


def is_free(obj: ObjectNode, semantics: Semantics) -> bool:
    """Available without being in the kitchen."""
    return semantics is Semantics.COURSE and obj.is_bare


def _paired_utensil(obj: ObjectNode, inputs: tuple[ObjectNode, ...], utensils: frozenset[str]) -> bool:
    if obj.label not in utensils or len(obj.ingredients) != 1:
        return False
    return any(o.label == obj.ingredients[0] and o.container == obj.label for o in inputs)


def needed_positions(unit: FunctionalUnit, semantics: Semantics, utensils: frozenset[str]) -> list[int]:
    """Positions of the inputs that must be available for ``unit`` to run."""
    if semantics is Semantics.STRICT:
        return list(range(len(unit.inputs)))
    return [i for i, o in enumerate(unit.inputs) if not _paired_utensil(o, unit.inputs, utensils)]


def needed_inputs(unit: FunctionalUnit, semantics: Semantics, utensils: frozenset[str]) -> list[ObjectNode]:
    return [unit.inputs[i] for i in needed_positions(unit, semantics, utensils)]


@dataclass(frozen=True)
class Compiled:
    """A FOON under one semantics: required input ids per unit, objects free of charge."""

    semantics: Semantics
    needs: tuple[tuple[int, ...], ...]
    free: np.ndarray          # bool per object

    def available(self, foon: "Foon", kitchen: "set[ObjectNode] | frozenset[ObjectNode]") -> np.ndarray:
        """Bool per object: in the kitchen or free."""
        avail = self.free.copy()
        ids = [foon.object_id[o] for o in kitchen if o in foon.object_id]
        avail[ids] = True
        return avail


def compile_semantics(foon: "Foon", semantics: Semantics | str, utensils: frozenset[str] = frozenset()) -> Compiled:
    """Compile (and cache on the FOON) the needs of every unit under ``semantics``."""
    semantics = Semantics.parse(semantics)
    cache = foon.__dict__.setdefault("_semantics_cache", {})
    key = (semantics, utensils)
    if key not in cache:
        needs = []
        for unit in foon.units:
            ids = [foon.object_id[unit.inputs[i]] for i in needed_positions(unit, semantics, utensils)]
            needs.append(tuple(dict.fromkeys(ids)))
        free = np.array([is_free(o, semantics) for o in foon.objects], dtype=bool)
        cache[key] = Compiled(semantics, tuple(needs), free)
    return cache[key]
