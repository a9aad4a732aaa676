"""Which inputs a unit really needs, and what is available without the kitchen: one rule set.

Two semantics, always named in every report:

``strict``
    every input object must be in the kitchen or made by an earlier unit.
``course``
    the conventions of the FOON course programs that produced the paper's numbers:
    an object with no state line (``knife``) counts as available, and an input
    ``U contains {x}`` with ``U`` a utensil is satisfied when the same unit also takes
    ``x in [U]`` (the pair describes one physical situation twice).

:class:`Rules` (a semantics and the utensil list) is the one place these conventions are
written; the object-level validator, the planners' compiled problems, recipes and
pictures all ask it.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

from .errors import InputError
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
            raise InputError(f"unknown semantics {value!r}; use 'strict' or 'course'") from None

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class Rules:
    """A semantics and the utensil labels its course convention needs.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> bowl, salt = O.make("bowl", ingredients=["salt"]), O.make("salt", container="bowl")
    >>> unit = U((bowl, salt), "pour", (O.make("pot", ingredients=["salt"]),))
    >>> Rules("course", frozenset({"bowl"})).needed_positions(unit), Rules("strict").needed_positions(unit)
    ([1], [0, 1])
    """

    semantics: Semantics = Semantics.STRICT
    utensils: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        object.__setattr__(self, "semantics", Semantics.parse(self.semantics))
        object.__setattr__(self, "utensils", frozenset(self.utensils))

    def __repr__(self) -> str:
        return f"Rules({self.semantics.value!r}, {len(self.utensils)} utensils)"

    def is_free(self, obj: ObjectNode) -> bool:
        """Available without being in the kitchen (a bare tool, under ``course``)."""
        return self.semantics is Semantics.COURSE and obj.is_bare

    def _paired_utensil(self, obj: ObjectNode, inputs: tuple[ObjectNode, ...]) -> bool:
        if obj.label not in self.utensils or len(obj.ingredients) != 1:
            return False
        return any(o.label == obj.ingredients[0] and o.container == obj.label for o in inputs)

    @property
    def every_input_needed(self) -> bool:
        """Every input of every unit must be available (strict semantics, or no utensils to pair)."""
        return self.semantics is Semantics.STRICT or not self.utensils

    def needed_positions(self, unit: FunctionalUnit) -> list[int]:
        """Positions of the inputs that must be available for ``unit`` to run."""
        if self.every_input_needed:
            return list(range(len(unit.inputs)))
        return [i for i, o in enumerate(unit.inputs) if not self._paired_utensil(o, unit.inputs)]

    def needed_inputs(self, unit: FunctionalUnit) -> list[ObjectNode]:
        return [unit.inputs[i] for i in self.needed_positions(unit)]

    def compile(self, foon: "Foon") -> "Compiled":
        """The FOON under these rules (cached on the FOON): needed input ids per unit, and
        the objects free of charge."""
        return foon.cached(("rules", self), lambda: _compile(foon, self))


@dataclass(frozen=True)
class Compiled:
    """A FOON under one :class:`Rules`: required input ids per unit, objects free of charge."""

    rules: Rules
    needs: tuple[tuple[int, ...], ...]
    free: tuple[bool, ...]

    def available(self, foon: "Foon", kitchen) -> list[bool]:
        """Per object: in the kitchen or free."""
        avail = list(self.free)
        for o in kitchen:
            i = foon.object_id.get(o)
            if i is not None:
                avail[i] = True
        return avail


def _compile(foon: "Foon", rules: Rules) -> Compiled:
    if rules.every_input_needed:
        # every input is needed: the ids the FOON gave each unit's inputs (distinct, in order),
        # without looking up a million objects again
        needs = tuple(foon.unit_inputs)
    else:
        needs = []
        for unit in foon.units:
            ids = [foon.object_id[unit.inputs[i]] for i in rules.needed_positions(unit)]
            needs.append(tuple(dict.fromkeys(ids)))
        needs = tuple(needs)
    if rules.semantics is Semantics.STRICT:
        return Compiled(rules, needs, (False,) * foon.n_objects)
    return Compiled(rules, needs, tuple(rules.is_free(o) for o in foon.objects))
