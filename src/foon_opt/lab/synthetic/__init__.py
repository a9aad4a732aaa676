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
from .shaped import foon_like, foon_like_arrays
from .spec import MOTIONS, Synthetic, SyntheticArrays, random_profile
from .uniform import uniform, uniform_arrays

__all__ = ["Synthetic", "SyntheticArrays", "foon_like", "foon_like_arrays", "uniform",
           "uniform_arrays", "random_profile", "MOTIONS"]
