"""The identity rules: when two objects read from files are the same object.

An object keeps its label and every state line in file order, each as a :class:`StateLine`
(``empty``; ``in [bowl]`` with the relation word kept; ``contains {a,b}`` with the items as
written, repetitions included), and the file's ids as annotations. Whether two objects are
the same is decided by an *identity rule*, stated here and nowhere else:

``course``
    the FOON course programs' rule (course-2021-10 and the peer programs): label, the sorted
    plain states, the sorted ingredients with their repetitions, and one container (the
    last ``[x]`` line; its relation word is dropped, as is the word of a ``{..}`` line).
``official``
    the official FOON code's level 3 (FOON_API ``Object.equals_lvl3``): label, the set of
    states, each state a (word, related object) pair so that ``in [bowl]``, ``on [plate]``
    and ``from [faucet]`` differ and one object may carry several, and the sorted
    ingredients with their repetitions.

Both compare ingredient items stripped of surrounding blanks (the course programs keep a
blank after a comma, but no file spells one ingredient list both ways); an empty item from
a trailing comma counts, as in both programs. Writers write the lines back as read.
Identity of a unit ignores the order of its inputs and outputs and the annotations (ids,
motion flags, times, goal marks, source file).
"""
from __future__ import annotations

from collections.abc import Iterable
from typing import NamedTuple

from .errors import InputError

__all__ = ["IDENTITIES", "PLAIN", "RELATION", "INGREDIENTS", "INGREDIENT_WORDS", "StateLine", "line_items",
           "identity_key", "identity_tail", "identity_tails", "RULE_DROPS"]

IDENTITIES = ("course", "official")
PLAIN, RELATION, INGREDIENTS = "", "[", "{"
#: state words that only mark an ingredient list (``contains {a,b}``); any other word carries one
#: too (``seasoned {salt}``, foon-111's ``in {packet}``) and the official rule keeps that word
INGREDIENT_WORDS = frozenset({"contains", "ingredients", "ingredient"})


class StateLine(NamedTuple):
    """One ``S`` line: ``word`` alone, ``word [value]`` (a related object) or ``word {items}``.

    ``value`` is the related object's label, or the tuple of ingredient items as written;
    ``sid`` is the file's state id (official format), an annotation only.
    """

    word: str
    kind: str = PLAIN
    value: str | tuple[str, ...] = ""
    sid: int | None = None


def line_items(line: StateLine) -> tuple[str, ...]:
    """The items of an ingredient line as the rules compare them: stripped, sorted.

    >>> line_items(StateLine("contains", INGREDIENTS, ("salt", " egg")))
    ('egg', 'salt')
    """
    return tuple(sorted(s.strip() for s in line.value))


def identity_key(identity: str, label: str, lines: tuple[StateLine, ...]) -> tuple:
    """The value two objects must share to be the same object under ``identity``.

    >>> a = (StateLine("in", "[", "bowl"), StateLine("from", "[", "faucet"))
    >>> b = (StateLine("from", "[", "faucet"),)
    >>> identity_key("course", "water", a) == identity_key("course", "water", b)   # the last [x] only
    True
    >>> identity_key("official", "water", a) == identity_key("official", "water", b)
    False
    >>> identity_key("official", "water", a)
    ('official', 'water', (('from', 'faucet'), ('in', 'bowl')), ())
    """
    return (identity, label) + identity_tail(identity, lines)


def identity_tail(identity: str, lines: tuple[StateLine, ...]) -> tuple:
    """What the state lines add to the identity key after the rule and the label: objects of
    different labels with the same lines share it (readers keep one per distinct lines).

    >>> identity_tail("course", (StateLine("empty"), StateLine("in", "[", "bowl")))
    (('empty',), (), 'bowl')
    """
    if identity == "course":
        return _course_tail(lines, None)
    if identity == "official":
        ingredients: tuple[str, ...] = ()
        pairs = set()
        for line in lines:
            pairs.add((line.word, line.value if line.kind == RELATION else ""))
            if line.kind == INGREDIENTS:
                ingredients = line_items(line)
        return (tuple(sorted(pairs)), ingredients)
    raise InputError(f"unknown identity {identity!r}; use 'course' or 'official'")


def _course_tail(lines: tuple[StateLine, ...], sorted_items: dict | None) -> tuple:
    """The course rule's tail (see :func:`identity_tail`); ``sorted_items``: the sorted items of
    each ingredient tuple met so far (a reader's groups share their ``{..}`` lines), or None."""
    states, ingredients, container = [], (), ""
    for word, kind, value, _ in lines:
        if kind == PLAIN:
            states.append(word)
        elif kind == RELATION:
            container = value
        else:
            ingredients = value
    if ingredients:
        items = None if sorted_items is None else sorted_items.get(ingredients)
        if items is None:
            items = tuple(sorted([s.strip() for s in ingredients]))
            if sorted_items is not None:
                sorted_items[ingredients] = items
        ingredients = items
    if len(states) > 1:
        states.sort()
    return (tuple(states), ingredients, container)


def identity_tails(identity: str, many: Iterable[tuple[StateLine, ...]],
                   sorted_items: dict | None = None) -> list[tuple]:
    """:func:`identity_tail` of each of ``many`` (a reader's distinct groups of state lines), at
    once: under the course rule each distinct ingredient list is sorted once (``sorted_items``:
    the sorted items of the lists met before, kept by the caller from one call to the next).

    >>> lines = (StateLine("contains", "{", ("b", "a")),)
    >>> identity_tails("course", [lines, lines + (StateLine("in", "[", "bowl"),)])
    [((), ('a', 'b'), ''), ((), ('a', 'b'), 'bowl')]
    """
    if identity != "course":
        return [identity_tail(identity, lines) for lines in many]
    if sorted_items is None:
        sorted_items = {}
    return [_course_tail(lines, sorted_items) for lines in many]


#: what each rule leaves out that the other compares (said when a rule asked for merges objects
#: that a file's own rule tells apart)
RULE_DROPS = {
    "course": "the course rule drops the word of an ingredient list (a {..} line) and of a relation, "
              "and keeps only the last [x]",
    "official": "the official rule counts a repeated state once",
}
