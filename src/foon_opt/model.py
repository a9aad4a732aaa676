"""Object nodes and functional units: small frozen values with FOON's identity rules.

Identity of an object ignores the order of its states and ingredients and ignores the
0/1 motion flag; identity of a unit ignores the order of its inputs and outputs and the
annotations (times, flags, source file).
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field


def _clean(items: Iterable[str]) -> tuple[str, ...]:
    return tuple(sorted({s.strip() for s in items if s and s.strip()}))


@dataclass(frozen=True, slots=True)
class ObjectNode:
    """An object in a state: label, states, ingredients and the container it is in.

    >>> ObjectNode.make("tea cup", ingredients=["tea", "sugar"]) == ObjectNode.make(
    ...     "tea cup", ingredients=["sugar", "tea"])
    True
    """

    label: str
    states: tuple[str, ...] = ()
    ingredients: tuple[str, ...] = ()
    container: str | None = None

    @classmethod
    def make(cls, label: str, states: Iterable[str] = (), ingredients: Iterable[str] = (),
             container: str | None = None) -> "ObjectNode":
        """Build a node in canonical form (sorted, stripped, empty items dropped)."""
        container = container.strip() if container and container.strip() else None
        return cls(label.strip(), _clean(states), _clean(ingredients), container)

    @property
    def is_bare(self) -> bool:
        """No state, ingredient or container: a tool like ``knife``."""
        return not (self.states or self.ingredients or self.container)

    @property
    def sort_key(self) -> tuple:
        """A total order (``None`` container first) for stable sorting."""
        return (self.label, self.states, self.ingredients, self.container or "")

    def describe(self) -> str:
        """One line for people: ``bowl (mixed; contains egg, milk; in [fridge])``."""
        parts = list(self.states)
        if self.ingredients:
            parts.append("contains " + ", ".join(self.ingredients))
        if self.container:
            parts.append(f"in [{self.container}]")
        return f"{self.label} ({'; '.join(parts)})" if parts else self.label

    def to_dict(self) -> dict:
        return {"label": self.label, "states": list(self.states),
                "ingredients": list(self.ingredients), "container": self.container}


@dataclass(frozen=True, slots=True, eq=False)
class FunctionalUnit:
    """Input objects -> motion -> output objects.

    ``input_moving``/``output_moving`` keep the 0/1 motion flags, ``times`` the start and
    end annotations and ``source`` the file the unit came from; none of them is identity.
    """

    inputs: tuple[ObjectNode, ...]
    motion: str
    outputs: tuple[ObjectNode, ...]
    input_moving: tuple[bool, ...] = field(default=())
    output_moving: tuple[bool, ...] = field(default=())
    times: tuple[str, str] | None = None
    source: str | None = None

    @property
    def key(self) -> tuple:
        by = ObjectNode.sort_key.fget
        return (self.motion, tuple(sorted(set(self.inputs), key=by)), tuple(sorted(set(self.outputs), key=by)))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FunctionalUnit) and self.key == other.key

    def __hash__(self) -> int:
        return hash(self.key)

    @property
    def motion_name(self) -> str:
        """The motion without the ``*`` that marks folded additions (``pour*`` -> ``pour``)."""
        return self.motion.rstrip("*").strip()

    @property
    def loop_objects(self) -> tuple[ObjectNode, ...]:
        """Objects (other than bare tools) that the unit takes and gives back unchanged."""
        outs = set(self.outputs)
        return tuple(o for o in self.inputs if o in outs and not o.is_bare)

    def describe(self) -> str:
        ins = ", ".join(o.describe() for o in self.inputs)
        outs = ", ".join(o.describe() for o in self.outputs)
        return f"{self.motion}: {ins} -> {outs}"
