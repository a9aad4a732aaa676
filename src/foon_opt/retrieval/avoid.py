"""What the whole tree must avoid: ingredients (an allergy is about the whole kitchen) and motions
(a robot that cannot do them).

A unit is *forbidden* when its motion is avoided, or when one of its inputs or outputs is
labelled with an avoided ingredient or has it among its ingredients. Avoided kitchen items are
simply never used: every unit that would use one is forbidden. Every method sees the same
restriction: the ILP through :class:`~foon_opt.retrieval.extend.Extension` (only the allowed
units enter the problem), the heuristics through :func:`restricted_view` (a FOON of the allowed
units whose objects map back to the full FOON by identity).
"""
from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..foon import Foon
from ..goal_patterns import GoalPattern, names
from ..model import FunctionalUnit
from .context import Context

__all__ = ["Avoidance", "View", "restricted_view"]


@dataclass(frozen=True)
class Avoidance:
    """Ingredients and motions no unit of the tree may touch.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> a = Avoidance(ingredients={"black pepper"}, motions={"slice"})
    >>> bowl = O.make("bowl", ingredients=["salt", "black pepper"])
    >>> a.why(U((O.make("salt"),), "pour", (bowl,))), a.why(U((O.make("tomato"),), "slice*", ()))
    ('black pepper', 'motion slice')
    """

    ingredients: frozenset[str] = frozenset()
    motions: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        object.__setattr__(self, "ingredients", frozenset(names(self.ingredients, "ingredients")))
        object.__setattr__(self, "motions", frozenset(names(self.motions, "motions")))

    @classmethod
    def of(cls, pattern: GoalPattern | None = None, motions: Iterable[str] = (),
           ingredients: Iterable[str] = ()) -> "Avoidance":
        """A pattern's ``without`` and ``avoid_motions``, plus any further motions and ingredients."""
        p_ing = pattern.without if pattern is not None else ()
        p_mot = pattern.avoid_motions if pattern is not None else ()
        return cls((*p_ing, *names(ingredients, "ingredients")), (*p_mot, *names(motions, "motions")))

    def __bool__(self) -> bool:
        return bool(self.ingredients or self.motions)

    def items(self) -> list[tuple[str, str]]:
        """Every avoided thing as (kind, name), kind ``ingredient`` or ``motion``, sorted."""
        return ([("ingredient", i) for i in sorted(self.ingredients)]
                + [("motion", m) for m in sorted(self.motions)])

    def only(self, kind: str, name: str) -> "Avoidance":
        """The avoidance of this one item."""
        return Avoidance({name} if kind == "ingredient" else (), {name} if kind == "motion" else ())

    def without_item(self, kind: str, name: str) -> "Avoidance":
        """The avoidance with this one item lifted."""
        return Avoidance(self.ingredients - ({name} if kind == "ingredient" else set()),
                         self.motions - ({name} if kind == "motion" else set()))

    def describe(self) -> str:
        parts = []
        if self.ingredients:
            parts.append("units that use or make " + ", ".join(sorted(self.ingredients))
                         + " (or anything containing it)")
        if self.motions:
            parts.append(("the motion " if len(self.motions) == 1 else "the motions ") + ", ".join(sorted(self.motions)))
        return "; ".join(parts) or "nothing"

    def why(self, unit: FunctionalUnit) -> str | None:
        """Why ``unit`` is forbidden (``motion slice`` or the ingredient's name), or None.

        The motion is compared as written and without the ``*`` of folded additions, so
        avoiding ``pour`` also avoids ``pour*``."""
        if self.motions and (motion_names(unit) & self.motions):
            return f"motion {unit.motion_name.lower()}"
        if self.ingredients:
            for o in (*unit.inputs, *unit.outputs):
                if o.label in self.ingredients:
                    return o.label
                hit = next((i for i in o.ingredients if i.strip().lower() in self.ingredients), None)
                if hit is not None:
                    return hit.strip().lower()
        return None

    def forbidden(self, foon: Foon) -> np.ndarray:
        """``bool[n_units]``: the units this avoidance forbids (cached on the FOON)."""
        def build() -> np.ndarray:
            mask = np.fromiter((self.why(u) is not None for u in foon.units), dtype=bool, count=foon.n_units)
            mask.setflags(write=False)
            return mask
        return foon.cached(("avoid", self), build) if self else np.zeros(foon.n_units, dtype=bool)

    def allowed(self, foon: Foon) -> np.ndarray:
        """``bool[n_units]``: the units this avoidance leaves."""
        return ~self.forbidden(foon)


@dataclass(frozen=True, eq=False)
class View:
    """A FOON of the allowed units only, as a :class:`Context` the heuristics run on.

    ``units[i]`` is the full FOON's id of the view's unit ``i`` (FOON order is kept, so the
    heuristics' tie-breaks are those of the full FOON); objects map back by identity.
    """

    ctx: Context
    units: np.ndarray
    full: Context

    def object_id(self, full_id: int) -> int | None:
        """The view's id of an object of the full FOON (None: no allowed unit touches it)."""
        return self.ctx.foon.object_id.get(self.full.foon.objects[full_id])

    def full_object(self, view_id: int) -> int:
        return self.full.foon.object_id[self.ctx.foon.objects[view_id]]

    def full_units(self, view_ids) -> list[int]:
        return [int(self.units[u]) for u in view_ids]


def motion_names(unit: FunctionalUnit) -> set[str]:
    """The names an avoided motion matches: as written, and without the ``*`` of folded additions."""
    return {unit.motion.strip().lower(), unit.motion_name.lower()}


def check_motions(avoid: Avoidance, foon: Foon, where: str = "") -> None:
    """Every motion ``avoid`` names is a motion of ``foon``: a typo would forbid nothing and
    answer another question. Raises :class:`~foon_opt.errors.InputError` with the closest motions,
    the message led by ``where`` (which pattern named the motion).
    The command line and the workspace check what a user gave (``--avoid-motion``, a pattern's
    ``avoid_motions``); the retrievers let a pattern avoid a motion a FOON does not have (it
    forbids nothing there).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> check_motions(Avoidance(motions={"crak"}), tiny_context()[0].foon)
    Traceback (most recent call last):
    ...
    foon_opt.errors.InputError: motion 'crak' to avoid: no unit of this FOON has it; closest: 'crack'
    """
    if not avoid.motions:
        return
    known = set().union(*map(motion_names, foon.units))
    unknown = sorted(avoid.motions - known)
    if unknown:
        close = difflib.get_close_matches(unknown[0], sorted(known), n=3)
        raise InputError(f"{where}motion {unknown[0]!r} to avoid: no unit of this FOON has it"
                         + (f"; closest: {', '.join(map(repr, close))}" if close else ""))


def restricted_view(ctx: Context, avoid: Avoidance) -> View:
    """The context restricted to the units ``avoid`` allows (built once per context and avoidance).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> ctx, goal = tiny_context()
    >>> v = restricted_view(ctx, Avoidance(motions={"crack"}))
    >>> v.ctx.foon.n_units, v.units.tolist()
    (2, [1, 2])
    """
    def build() -> View:
        ids = np.flatnonzero(avoid.allowed(ctx.foon))
        foon = Foon.from_units([ctx.foon.units[u] for u in ids], identity=ctx.foon.identity)
        sub = Context(foon, ctx.kitchen, ctx.profile, ctx.semantics, ctx.utensils)
        return View(sub, ids, ctx)
    if not avoid:
        return View(ctx, np.arange(ctx.foon.n_units), ctx)
    return ctx.cached(("view", avoid), build)
