"""Everything a query needs, compiled once: the FOON under a semantics, the kitchen, rates."""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from itertools import filterfalse, repeat

from ..foon import Foon
from ..model import ObjectNode
from ..planning.problem import PlanningProblem
from ..profile import Profile, uniform_profile
from ..semantics import Compiled, Rules, Semantics


@dataclass(eq=False)
class Context:
    """A FOON, a kitchen, a robot profile and a semantics, indexed for repeated queries.

    The kitchen's objects are compared under the FOON's identity rule (converted on the way
    in); without a profile every success rate is 1.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> tiny_context()[0]
    <Context: 3 units, 2 kitchen objects, course semantics, uniform profile>
    """

    foon: Foon
    kitchen: frozenset[ObjectNode]
    profile: Profile | None = None
    semantics: Semantics = Semantics.COURSE
    utensils: frozenset[str] = frozenset()
    _siblings: dict = field(default_factory=dict, repr=False, init=False, compare=False)

    def __post_init__(self) -> None:
        self.semantics = Semantics.parse(self.semantics)
        self.profile = self.profile if self.profile is not None else uniform_profile()
        self.utensils = frozenset(self.utensils)
        self.kitchen = frozenset(o.with_identity(self.foon.identity) for o in self.kitchen)

    def __repr__(self) -> str:
        prof = "uniform profile" if self.profile.uniform else f"profile {self.profile.source}"
        return (f"<Context: {self.foon.n_units} units, {len(self.kitchen)} kitchen objects, "
                f"{self.semantics.value} semantics, {prof}>")

    @cached_property
    def rules(self) -> Rules:
        return Rules(self.semantics, self.utensils)

    @cached_property
    def compiled(self) -> Compiled:
        return self.rules.compile(self.foon)

    @property
    def needs(self) -> tuple[tuple[int, ...], ...]:
        """Per unit, the ids of the inputs it needs under the semantics."""
        return self.compiled.needs

    @cached_property
    def available_list(self) -> list[bool]:
        """Per object: in the kitchen, or free under the semantics."""
        return self.compiled.available(self.foon, self.kitchen)

    @cached_property
    def missing_needs(self) -> Sequence[tuple[int, ...]]:
        """Per unit, the inputs it needs that are not at hand (what the validator waits for);
        each made when asked for (a tree's units, not a million)."""
        return Without(self.needs, self.available_list)

    @cached_property
    def new_outputs(self) -> Sequence[tuple[int, ...]]:
        """Per unit, the outputs that were not at hand already (made when asked for)."""
        return Without(self.foon.unit_outputs, self.available_list)

    @cached_property
    def available(self):
        """:attr:`available_list` as a numpy bool array."""
        import numpy as np

        return np.array(self.available_list, dtype=bool)

    @cached_property
    def rates(self) -> list[float]:
        units = self.foon.units
        if self.profile.uniform and units:    # one rate for every unit: ask for the first one's
            return [self.profile.rate(units[0])] * len(units)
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

    def problem(self, goal: int) -> PlanningProblem:
        """The query for ``goal`` as a planning problem on integer ids; what does not depend
        on the goal (matrices, forward reachability) is built once per context."""
        base = self.cached("problem", lambda: PlanningProblem.from_lists(
            self.foon.n_objects, self.needs, self.foon.unit_outputs,
            [i for i, a in enumerate(self.available_list) if a], goal))
        return base if base.goal == goal else base.with_goal(goal)

    def cached(self, key, build):
        """A value derived from this context (an extended planning problem, say), built once."""
        value = self._siblings.get(key)
        if value is None:
            value = self._siblings[key] = build()
        return value

    def prepare(self, *, heuristics: bool = True) -> "Context":
        """Compute the cached indexes now, so that timings measure the search alone; without
        ``heuristics``, only what judging and reporting a tree needs (the ILP's case: the
        heuristics' per-unit counts are whole-FOON passes it never reads, and the rows of
        :attr:`missing_needs` and :attr:`new_outputs` are made for the tree's units only)."""
        if heuristics:
            self.neg_rates, self.h2_counts  # noqa: B018
            # the searches judge trees of any size: every row made now, outside their timings,
            # and read as plain tuples (as before the rows were made lazily)
            if isinstance(self.missing_needs, Without):
                self.missing_needs = self.missing_needs.every_row()
            if isinstance(self.new_outputs, Without):
                self.new_outputs = self.new_outputs.every_row()
        self.available_list, self.input_counts, self.rates  # noqa: B018
        self.missing_needs, self.new_outputs, self.foon.no_ops  # noqa: B018
        self.foon.producers  # noqa: B018  (a cached FOON makes its id lists on first use; the searches read this one)
        return self

    def under(self, semantics: Semantics | str) -> "Context":
        """The same FOON, kitchen and profile under another semantics (built once)."""
        semantics = Semantics.parse(semantics)
        if semantics is self.semantics:
            return self
        return self.cached(semantics, lambda: Context(self.foon, self.kitchen, self.profile, semantics,
                                                      self.utensils))

    with_semantics = under


class Without(Sequence):
    """``rows`` (tuples of object ids) without the objects ``avail`` marks, row by row when
    asked for (judging a tree reads its own units' rows, and making every row of a
    million-unit FOON took a second per semantics), or all at once by :meth:`every_row`.

    >>> w = Without(((0, 1), (2,)), [True, False, False])
    >>> w[0], list(w), len(w), w.every_row()
    ((1,), [(1,), (2,)], 2, ((1,), (2,)))
    """

    __slots__ = ("_rows", "_have")

    def __init__(self, rows: Sequence[tuple[int, ...]], avail: list[bool]):
        self._rows, self._have = rows, avail.__getitem__

    def every_row(self) -> tuple[tuple[int, ...], ...]:
        """Every row as one tuple, made in a loop that runs in C."""
        return tuple(map(tuple, map(filterfalse, repeat(self._have), self._rows)))

    def __len__(self) -> int:
        return len(self._rows)

    def __getitem__(self, u):
        if isinstance(u, slice):
            return tuple(self[i] for i in range(*u.indices(len(self))))
        return tuple(filterfalse(self._have, self._rows[u]))
