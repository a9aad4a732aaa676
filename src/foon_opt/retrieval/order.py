"""A tree's steps in an order a cook would follow: an object moves on only when nothing else needs it.

Made objects stay at hand (the semantics are delete-free), so any order that runs is valid,
and the retrievers hand over whichever came out of their search. Read as a recipe, some of
those orders are wrong: foon-111's whipped cream turned the mixer off (``mixer (on)`` to
``mixer (off)``) one step before the mixing, which needs it on. :func:`recipe_order` keeps
the tree's order where it is fine, and otherwise lets a unit that moves an input on (one of
its outputs has the input's label, the input itself is not among them) wait until the other
units that take that input have run. The validator then judges the new order, as it judges
every tree.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..foon import Foon

__all__ = ["recipe_order", "RECIPE_ORDER_MAX_UNITS"]

#: Trees up to this size are reordered (the schedule rescans the pending units at each step).
RECIPE_ORDER_MAX_UNITS = 400


def _moved_on(foon: "Foon", u: int) -> set[int]:
    """The inputs of unit ``u`` that it turns into another object of the same label."""
    outs = foon.unit_outputs[u]
    labels = {foon.objects[o].label for o in outs}
    return {o for o in foon.unit_inputs[u] if o not in outs and foon.objects[o].label in labels}


def recipe_order(foon: "Foon", tree: Sequence[int], needs: Sequence[Sequence[int]], initial: Sequence[bool]
                 ) -> list[int] | None:
    """Positions of ``tree`` (unit ids in an execution order) in a recipe's order, or None to keep it.

    Parameters
    ----------
    foon : Foon
    tree : sequence of int
        Unit ids, in an order that runs.
    needs : sequence of sequences of int
        Per unit id of the FOON, the inputs it waits for (the validator's rows).
    initial : sequence of bool
        Per object id, at hand before anything runs.

    Returns
    -------
    list of int or None
        None when the order is already one (no unit moves on an object a later unit takes),
        when the tree repeats a unit or is larger than :data:`RECIPE_ORDER_MAX_UNITS`.
        Otherwise the lowest position that can run and moves on nothing another pending unit
        takes goes first (the lowest that can run when every one does).

    Examples
    --------
    >>> from foon_opt.foon import Foon
    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> on, off, bowl, cream = O.make("mixer", ["on"]), O.make("mixer", ["off"]), O.make("bowl"), O.make("cream")
    >>> foon = Foon.from_units([U((on,), "turn off", (off,)), U((on, bowl), "mix", (cream,))])
    >>> ready = [True, False, True, False]          # mixer on and bowl at hand
    >>> recipe_order(foon, [0, 1], [[], []], ready)  # turn off waits for the mixing
    [1, 0]
    >>> recipe_order(foon, [1, 0], [[], []], ready) is None
    True
    """
    n = len(tree)
    if n < 2 or n > RECIPE_ORDER_MAX_UNITS or len(set(tree)) < n:
        return None
    moved = [_moved_on(foon, u) for u in tree]
    later: set[int] = set()
    clash = False
    for i in range(n - 1, -1, -1):            # does a unit move on what a later one takes?
        if moved[i] & later:
            clash = True
            break
        later.update(foon.unit_inputs[tree[i]])
    if not clash:
        return None
    takers: dict[int, int] = {}
    for u in tree:
        for o in set(foon.unit_inputs[u]):
            takers[o] = takers.get(o, 0) + 1
    made: set[int] = set()
    left = list(range(n))
    order: list[int] = []
    while left:
        ready = [i for i in left if all(initial[o] or o in made for o in needs[tree[i]])]
        if not ready:
            return None                       # the tree does not run: the validator says why
        own = lambda i, o: o in foon.unit_inputs[tree[i]]  # noqa: E731 - a unit does not wait for itself
        pick = next((i for i in ready if not any(takers[o] - own(i, o) for o in moved[i])), ready[0])
        order.append(pick)
        left.remove(pick)
        made.update(foon.unit_outputs[tree[pick]])
        for o in set(foon.unit_inputs[tree[pick]]):
            takers[o] -= 1
    return order
