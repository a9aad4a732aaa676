"""Turning what the user names into objects of the FOON: a label (states, a goal file) into one
object, with the hints that say how to pick one when it names several. A pattern (a label with
the ingredients it must and must not have) is :mod:`foon_opt.goal_patterns`."""
from __future__ import annotations


from .datachecks import Hint, with_hints
from .errors import AmbiguousGoalError, UnknownGoalError, closest
from .foon import Foon
from .model import ObjectNode
from .wording import counted


def resolve_goal(foon: Foon, label: str, goals: list[ObjectNode] | None = None,
                 states: list[str] | None = None, container: str | None = None,
                 source: str | None = "the goal file", hint: Hint | None = None) -> ObjectNode:
    """The one goal object meant by ``label``.

    With ``goals`` (a goal_nodes file) the full object comes from there; otherwise (no file, or a
    label or states the file does not match) the label must identify one object of the FOON,
    possibly narrowed by states and container.
    Among several objects with the label, the one a subgraph marks as its goal is meant.

    Parameters
    ----------
    foon : Foon
    label : str
        Compared stripped and in lower case.
    goals : list of ObjectNode, optional
        The objects of a goal file (:func:`~foon_opt.io.kitchen.read_goals`).
    states, container : optional
        Narrow the objects with the label to those with every state and this container.
    source : str or None
        The goal file as messages name it when the user gave it; None when it came with a
        data folder (then an unknown label is not answered with "pick a label from" a file
        the user never named).
    hint : callable, optional
        How to write a goal file object's odd states (:func:`~foon_opt.datachecks.with_hints`),
        said when the FOON does not hold it.

    Returns
    -------
    ObjectNode
        An object of ``foon`` (under its identity rule).

    Raises
    ------
    UnknownGoalError
        No object matches (the message names the closest labels, or lists the objects that
        carry the label).
    AmbiguousGoalError
        Several objects match (the message lists them).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> foon = tiny_context()[0].foon
    >>> resolve_goal(foon, "Egg", states=["scrambled"]).describe()
    'egg (scrambled; in [bowl])'
    >>> resolve_goal(foon, "bowl")
    Traceback (most recent call last):
    ...
    foon_opt.errors.AmbiguousGoalError: goal label 'bowl' names 2 objects: they differ only in states one has on top of another's and their ingredients, which --state/--container cannot tell apart; pick one with --goals FILE holding it (its O and S lines as the FOON file has them, or a goal_nodes.json entry); retrieve and compare also pick by ingredients: --with ING, --without ING:
      bowl (empty)
      bowl (contains egg)
    """
    label = label.strip().lower()
    if goals is not None:
        try:
            goal = goal_from_file(goals, label, states, container, source)
        except UnknownGoalError:
            # the file names the dishes, it does not hide the rest of the FOON: a label it lacks
            # (tea on course-2021-10), or states it does not match (macaroni raw in a pot), is read
            # among the FOON's objects, as without a file
            goal = None
        if goal is not None:
            goal = goal.with_identity(foon.identity)
            if goal not in foon.object_id:
                same = labelled(foon, label)
                raise UnknownGoalError(goal.describe(), [] if same else foon.by_label,
                                       with_hints("The goal file names an object this FOON does not hold",
                                                  [goal], hint), objects=same,
                                       label=label)
            return goal
    ids = foon.by_label.get(label)
    if not ids:
        raise UnknownGoalError(label, foon.by_label, "" if close_labels(foon, label) else
                               no_close_hint(foon, goals, source))
    hits = narrow([foon.objects[i] for i in ids], states, container)
    if not hits:
        raise UnknownGoalError(label, [], "No object with that label has those states/container",
                               objects=labelled(foon, label))
    if len(hits) > 1:
        marked = [h for h in hits if h in foon.goal_files]
        if len(marked) == 1:            # a subgraph's goal marker says which one is meant
            return marked[0]
        made = [h for h in hits if foon.producers[foon.object_id[h]]]
        # list the made ones when that narrows to a choice; one made object alone would read
        # "names 1 object; pick one", so then every object of the label is listed
        shown = marked or (made if len(made) > 1 else hits)
        note = "" if goals is None else ("the goals file has none with these states/container"
                                         if any(g.label == label for g in goals) else "the goals file has none with it")
        # objects no unit makes are said, not listed, so that a narrowing that still matches one
        # of them is no surprise (a subgraph's goal marks are the dishes: the rest go unsaid)
        left = [] if marked else [h.describe() for h in hits if h not in shown]
        aside = ("no unit makes them: " + "; ".join(left[:3])
                 + (f" and {len(left) - 3} more" if len(left) > 3 else "")) if left else ""
        raise AmbiguousGoalError(label, [h.describe() for h in shown], goals_note=note, **separating(shown),
                                 sources=[foon.goal_files.get(h, "") for h in shown], aside=aside,
                                 n_left=len(left))
    return hits[0]


def separating(objs: list[ObjectNode]) -> dict:
    """What tells ``objs`` (objects of one label) apart, for :class:`~foon_opt.errors.AmbiguousGoalError`:
    ``narrowing``, the options among ``--state`` and ``--container`` that do, and ``differ``,
    what the objects they cannot tell apart differ in (so the hint never names an option that
    repeats the error).

    ``--state S`` keeps every object whose states include S, so states one object has on top of
    another's never pick out the other one: an option tells two objects apart only when each one's
    own value of it leaves the other out (see :func:`narrow`). When the options, alone or together,
    tell every pair apart, ``narrowing`` names them and ``differ`` is empty; when they tell only some
    pairs apart, ``narrowing`` names those that tell any pair apart and ``differ`` what the others
    differ in; when they tell none apart, ``narrowing`` is empty. Then ``by_ingredients`` says
    whether some of those differ in which ingredients they hold (a pattern, ``--with``, picks them).

    >>> a = ObjectNode.make("kofta", ["cooked"], ["lentil", "paprika"])
    >>> separating([a, ObjectNode.make("kofta", ["cooked"], ["lentil", "paprika", "paprika"])])
    {'narrowing': (), 'differ': 'how often an ingredient is listed', 'by_ingredients': False}
    >>> separating([a, ObjectNode.make("kofta", ["raw"], ["lentil"])])["narrowing"]
    ('--state',)
    >>> separating([a, ObjectNode.make("kofta", ["cooked", "fried"], ["lentil", "paprika"])])
    {'narrowing': (), 'differ': "states one has on top of another's", 'by_ingredients': False}
    """
    options = [("--state",), ("--container",)]
    narrowing = tuple(opt for (opt,) in options if _tells_apart(objs, (opt,)))
    both = ("--state", "--container")
    if narrowing or _tells_apart(objs, both):
        return {"narrowing": narrowing or both, "differ": ""}
    alike = [(o, p) for k, o in enumerate(objs) for p in objs[k + 1:] if not _apart(o, p, both)]
    narrowing = tuple(opt for (opt,) in options
                      if any(_apart(o, p, (opt,)) for k, o in enumerate(objs) for p in objs[k + 1:]))
    return {"narrowing": narrowing, "differ": _difference(alike),
            "by_ingredients": any(set(o.ingredients) != set(p.ingredients) for o, p in alike)}


def _one_way(o: ObjectNode, p: ObjectNode, opts: tuple[str, ...]) -> bool:
    """Does giving ``o``'s own states and container (those of ``opts``) leave ``p`` out?"""
    return (("--state" in opts and not set(o.named_states) <= set(p.named_states))
            or ("--container" in opts and o.container is not None and p.container != o.container))


def _apart(o: ObjectNode, p: ObjectNode, opts: tuple[str, ...]) -> bool:
    """Do ``opts`` tell ``o`` and ``p`` apart (each can be picked while the other is left out)?"""
    return _one_way(o, p, opts) and _one_way(p, o, opts)


def _tells_apart(objs: list[ObjectNode], opts: tuple[str, ...]) -> bool:
    return all(_apart(o, p, opts) for k, o in enumerate(objs) for p in objs[k + 1:])


def _difference(pairs: list[tuple[ObjectNode, ObjectNode]]) -> str:
    """What the pairs of objects that ``--state``/``--container`` cannot tell apart differ in."""
    differ = []
    if any(set(o.named_states) != set(p.named_states) for o, p in pairs):
        differ.append("states one has on top of another's")
    if any(o.container != p.container for o, p in pairs):
        differ.append("a container only one of them names")
    if any(o.ingredients != p.ingredients for o, p in pairs):
        same_set = all(set(o.ingredients) == set(p.ingredients) for o, p in pairs)
        differ.append("how often an ingredient is listed" if same_set else "their ingredients")
    if any(set(o.relations) != set(p.relations) for o, p in pairs):
        differ.append("their relations (on [x], from [x], ...)")
    return ", ".join(differ[:-1]) + (" and " if len(differ) > 1 else "") + differ[-1] if differ else ""


def goal_from_file(goals: list[ObjectNode], label: str, states: list[str] | None = None,
                   container: str | None = None, source: str | None = "the goal file") -> ObjectNode:
    """The one object of a goal file with this label (narrowed by states and container).

    Raises :class:`~foon_opt.errors.UnknownGoalError` or
    :class:`~foon_opt.errors.AmbiguousGoalError` as :func:`resolve_goal` does (``source`` as there).

    >>> goals = [ObjectNode.make("egg", ["scrambled"], container="bowl"), ObjectNode.make("tea cup")]
    >>> goal_from_file(goals, "egg").describe()
    'egg (scrambled; in [bowl])'
    """
    label = label.strip().lower()
    named = [g for g in goals if g.label == label]
    if not named:
        raise UnknownGoalError(label, [g.label for g in goals], f"Pick a label from {source}" if source else "")
    hits = narrow(named, states, container)
    if not hits:
        raise UnknownGoalError(label, [], "No goal with that label has those states/container",
                               objects=sorted(g.describe() for g in named))
    if len(hits) > 1:
        raise AmbiguousGoalError(label, [g.describe() for g in hits], in_goal_file=True, **separating(hits))
    return hits[0]


def labelled(foon: Foon, label: str) -> list[str]:
    """The objects of ``foon`` with this label, described and sorted (what an unknown goal lists)."""
    return sorted(foon.objects[i].describe() for i in foon.by_label.get(label, ()))


def no_close_hint(foon: Foon, goals: list[ObjectNode] | None, source: str | None) -> str:
    """What to do about a goal label no label of ``foon`` is close to: pick one of the goals
    file's labels (else of the goals the FOON's files mark), or find the labels in the FOON.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> foon = tiny_context()[0].foon
    >>> no_close_hint(foon, [ObjectNode.make("egg", ["scrambled"])], None)
    "No label is close to it; the label of the data's goals file: 'egg'"
    """
    named = list(dict.fromkeys(g.label for g in goals or foon.goal_files))
    if named:
        where = source or ("the data's goals file" if goals else "the goals the FOON's files mark")
        shown = ", ".join(map(repr, named[:10])) + (f" and {len(named) - 10} more" if len(named) > 10 else "")
        return f"No label is close to it; the {'label' if len(named) == 1 else 'labels'} of {where}: {shown}"
    return ("No label is close to it: check the spelling (a label is an object's name as the FOON file "
            "writes it), or give --goals FILE (a goal_nodes.json) to name the dishes")


def close_labels(foon: Foon, label: str, n: int = 5) -> list[str]:
    """The labels of ``foon`` closest to ``label`` (as :class:`~foon_opt.errors.UnknownGoalError` names them)."""
    return closest(label, foon.by_label, n)


def missing_goals(foon: Foon, goals: list[ObjectNode]) -> list[ObjectNode]:
    """The goals of a goal file that are not objects of ``foon`` (under its identity rule), in file order.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> foon = tiny_context()[0].foon
    >>> [g.describe() for g in missing_goals(foon, [ObjectNode.make("egg", ["scrambled"], container="bowl"),
    ...                                             ObjectNode.make("eggs")])]
    ['eggs']
    """
    return [g for g in goals if g.with_identity(foon.identity) not in foon.object_id]


def why_not_held(foon: Foon, goal: ObjectNode, n: int = 3) -> str:
    """Why a goal file's object is not one of ``foon``, for people: the objects that carry its
    label (the first ``n``), else the closest labels.

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> foon = tiny_context()[0].foon
    >>> why_not_held(foon, ObjectNode.make("eggs")), why_not_held(foon, ObjectNode.make("egg", ["fried"]))
    ("closest labels: 'egg'", "the FOON's 2 objects labelled 'egg': egg (raw); egg (scrambled; in [bowl])")
    """
    same = labelled(foon, goal.label)
    if same:
        return (f"the FOON's {counted(len(same), 'object')} labelled {goal.label!r}: " + "; ".join(same[:n])
                + (f"; ... and {len(same) - n} more" if len(same) > n else ""))
    close = close_labels(foon, goal.label)
    return f"closest labels: {', '.join(map(repr, close))}" if close else "no label of this FOON is close"


def goals_file_problem(foon: Foon, goals: list[ObjectNode], source: str, n: int = 20,
                       hint: Hint | None = None) -> str | None:
    """What is wrong with a goal file for this FOON, for people, or None when it holds every goal:
    each goal that is not an object of ``foon`` (the first ``n``) with :func:`why_not_held`, and
    ``hint`` on how to write its odd states (:func:`~foon_opt.datachecks.with_hints`).

    >>> from foon_opt.retrieval.examples import tiny_context
    >>> foon = tiny_context()[0].foon
    >>> print(goals_file_problem(foon, [ObjectNode.make("eggs")], "g.txt"))
    the one goal in g.txt is not an object of this FOON:
      eggs: closest labels: 'egg'
    """
    missing = missing_goals(foon, goals)
    if not missing:
        return None
    if len(goals) == 1:
        head = f"the one goal in {source} is not an object of this FOON:"
    elif len(missing) == len(goals):
        head = f"none of the {len(goals)} goals in {source} is an object of this FOON:"
    else:
        are = "is not an object" if len(missing) == 1 else "are not objects"
        head = f"{len(missing)} of the {len(goals)} goals in {source} {are} of this FOON:"
    lines = [head] + [with_hints(f"  {g.describe()}: {why_not_held(foon, g)}", [g.with_identity(foon.identity)], hint)
                      for g in missing[:n]]
    if len(missing) > n:
        lines.append(f"  ... and {len(missing) - n} more")
    return "\n".join(lines)


def narrow(objs: list[ObjectNode], states, container) -> list[ObjectNode]:
    """The objects that have every state in ``states`` (among their
    :attr:`~foon_opt.model.ObjectNode.named_states`: under the official rule the word of an
    ingredient list too, Fig. 3's ``sweetened tea {tea, sugar}``) and the container ``container``.

    A false ``states`` or ``container`` (None, empty) narrows nothing.

    >>> objs = [ObjectNode.make("egg", ["raw"]), ObjectNode.make("egg", ["scrambled"], container="bowl")]
    >>> [o.describe() for o in narrow(objs, ["raw"], None)], [o.describe() for o in narrow(objs, None, "Bowl")]
    (['egg (raw)'], ['egg (scrambled; in [bowl])'])
    """
    if states:
        want = {s.strip().lower() for s in states}
        objs = [o for o in objs if want <= set(o.named_states)]
    if container:
        objs = [o for o in objs if o.container == container.strip().lower()]
    return objs
