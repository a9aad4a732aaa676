"""Everything a query needs, compiled once: the FOON under a semantics, the kitchen, rates."""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..foon import Foon
from ..io.profile import Profile, uniform_profile
from ..model import ObjectNode
from ..semantics import Compiled, Semantics, compile_semantics


@dataclass(eq=False)
class Context:
    """A FOON, a kitchen, a robot profile and a semantics, indexed for repeated queries."""

    foon: Foon
    kitchen: frozenset[ObjectNode]
    profile: Profile = field(default_factory=uniform_profile)
    semantics: Semantics = Semantics.COURSE
    utensils: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        self.semantics = Semantics.parse(self.semantics)
        self.kitchen = frozenset(o.with_identity(self.foon.identity) for o in self.kitchen)

    @cached_property
    def compiled(self) -> Compiled:
        return compile_semantics(self.foon, self.semantics, self.utensils)

    @property
    def needs(self) -> tuple[tuple[int, ...], ...]:
        return self.compiled.needs

    @cached_property
    def available(self) -> np.ndarray:
        """Bool per object: in the kitchen, or free under the semantics."""
        return self.compiled.available(self.foon, self.kitchen)

    @cached_property
    def available_list(self) -> list[bool]:
        return self.available.tolist()

    @cached_property
    def rates(self) -> list[float]:
        return [self.profile.rate(u) for u in self.foon.units]

    @cached_property
    def neg_rates(self) -> list[float]:
        return [-r for r in self.rates]

    @cached_property
    def h2_counts(self) -> list[int]:
        """The paper's Heuristic 2 count: inputs plus ingredients beyond the first of each input."""
        return [len(u.inputs) + sum(max(len(o.ingredients) - 1, 0) for o in u.inputs) for u in self.foon.units]

    @cached_property
    def input_counts(self) -> list[int]:
        return [len(u.inputs) for u in self.foon.units]

    def prepare(self) -> "Context":
        """Compute the cached indexes now, so that timings measure the search alone."""
        self.available_list, self.neg_rates, self.h2_counts, self.input_counts  # noqa: B018
        return self

    def with_semantics(self, semantics: Semantics | str) -> "Context":
        return Context(self.foon, self.kitchen, self.profile, Semantics.parse(semantics), self.utensils)
