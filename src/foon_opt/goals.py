"""Turning what the user names (a label, states, a goal file) into one object of the FOON."""
from __future__ import annotations

from .errors import AmbiguousGoalError, UnknownGoalError
from .foon import Foon
from .model import ObjectNode


def resolve_goal(foon: Foon, label: str, goals: list[ObjectNode] | None = None,
                 states: list[str] | None = None, container: str | None = None) -> ObjectNode:
    """The one goal object meant by ``label``.

    With ``goals`` (a goal_nodes file) the full object comes from there; otherwise the
    label must identify one object of the FOON, possibly narrowed by states and container.
    Among several objects with the label, the one a subgraph marks as its goal is meant.
    """
    label = label.strip().lower()
    if goals is not None:
        goal = goal_from_file(goals, label, states, container).with_identity(foon.identity)
        if goal not in foon.object_id:
            raise UnknownGoalError(goal.describe(), [o.describe() for o in foon.objects if o.label == label]
                                   or foon.by_label, "The goal file names an object this FOON does not hold")
        return goal
    ids = foon.by_label.get(label)
    if not ids:
        raise UnknownGoalError(label, foon.by_label)
    hits = narrow([foon.objects[i] for i in ids], states, container)
    if not hits:
        raise UnknownGoalError(label, [foon.objects[i].describe() for i in ids],
                               "No object with that label has those states/container")
    if len(hits) > 1:
        marked = [h for h in hits if h in foon.goal_files]
        if len(marked) == 1:            # a subgraph's goal marker says which one is meant
            return marked[0]
        made = [h for h in hits if foon.producers[foon.object_id[h]]]
        raise AmbiguousGoalError(label, [h.describe() for h in (marked or made or hits)])
    return hits[0]


def goal_from_file(goals: list[ObjectNode], label: str, states: list[str] | None = None,
                   container: str | None = None) -> ObjectNode:
    """The one object of a goal file with this label (narrowed by states and container)."""
    label = label.strip().lower()
    named = [g for g in goals if g.label == label]
    if not named:
        raise UnknownGoalError(label, [g.label for g in goals], "Pick a label from the goal file")
    hits = narrow(named, states, container)
    if not hits:
        raise UnknownGoalError(label, [g.describe() for g in named],
                               "No goal with that label has those states/container")
    if len(hits) > 1:
        raise AmbiguousGoalError(label, [g.describe() for g in hits])
    return hits[0]


def narrow(objs: list[ObjectNode], states, container) -> list[ObjectNode]:
    """The objects that have every state in ``states`` and the container ``container``."""
    if states:
        want = {s.strip().lower() for s in states}
        objs = [o for o in objs if want <= set(o.states)]
    if container:
        objs = [o for o in objs if o.container == container.strip().lower()]
    return objs
