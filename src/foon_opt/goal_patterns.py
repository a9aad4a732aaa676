"""Goal patterns: a dish given by its label and the ingredients it must and must not have
(``--with``, ``--without``, ``--avoid-motion``, ``--patterns FILE``, :class:`GoalPattern` in the API),
and the one rule that reads a list of names given to the API or a pattern file."""
from __future__ import annotations

import difflib
from dataclasses import dataclass

from .errors import InputError
from .foon import Foon
from .goals import close_labels, narrow
from .model import ObjectNode

__all__ = ["GoalPattern", "words", "names"]


def words(items, name: str) -> tuple[str, ...]:
    """States, methods, ingredients or motions as given: a tuple of strings. A string is one of
    them (not its letters), None none; anything else not strings is an
    :class:`~foon_opt.errors.InputError` naming ``name``.

    >>> words("black pepper", "without"), words(None, "with_")
    (('black pepper',), ())
    >>> words(5, "with_")
    Traceback (most recent call last):
    ...
    foon_opt.errors.InputError: with_: expected a string or a list of strings, got int
    """
    if items is None:
        return ()
    if isinstance(items, str):
        return (items,)
    if isinstance(items, bytes) or not hasattr(items, "__iter__"):
        raise InputError(f"{name}: expected a string or a list of strings, got {type(items).__name__}")
    out = tuple(items)
    bad = next((x for x in out if not isinstance(x, str)), None)
    if bad is not None:
        raise InputError(f"{name}: expected strings, got an item of type {type(bad).__name__}")
    return out


def names(items, name: str) -> tuple[str, ...]:
    """Ingredient or motion names as compared: :func:`words`, each stripped and in lower case,
    once, in order (a blank one dropped).

    >>> names([" Salt", "salt", "", "Black Pepper"], "with_")
    ('salt', 'black pepper')
    """
    return tuple(dict.fromkeys(w.strip().lower() for w in words(items, name) if w.strip()))


@dataclass(frozen=True)
class GoalPattern:
    """Every object labelled ``label`` whose ingredients include all of ``with_`` and none of
    ``without`` (narrowed by ``states`` and ``container`` as a plain goal is).

    ``without`` also says what the whole tree must avoid, and ``avoid_motions`` which motions
    the robot cannot do (see :mod:`foon_opt.retrieval.avoid`). Names are compared stripped and
    in lower case. An ingredient both wanted and unwanted, or a label that is itself unwanted,
    is a contradiction and raises :class:`~foon_opt.errors.InputError`.

    The JSON form (a patterns file is a list of these; only ``label`` is required)::

        {"label": "salad bowl", "with": ["avocado", "salt"], "without": ["black pepper"],
         "avoid_motions": ["slice"], "states": [], "container": null}

    >>> p = GoalPattern("Salad Bowl", with_=["avocado", " salt"], without="black pepper")
    >>> p.describe()
    'salad bowl with avocado, salt; without black pepper'
    >>> p.accepts(ObjectNode.make("salad bowl", ingredients=["salt", "avocado", "basil"]))
    True
    """

    label: str
    with_: tuple[str, ...] = ()
    without: tuple[str, ...] = ()
    avoid_motions: tuple[str, ...] = ()
    states: tuple[str, ...] = ()
    container: str | None = None

    def __post_init__(self) -> None:
        label = self.label.strip().lower() if isinstance(self.label, str) else ""
        if not label:
            raise InputError("a goal pattern needs a label (the dish's object label, e.g. 'salad bowl')")
        if self.container is not None and not isinstance(self.container, str):
            raise InputError(f"container: expected a string or None, got {type(self.container).__name__}")
        for key, value in (("label", label), *((k, names(getattr(self, k), k)) for k in
                                                 ("with_", "without", "avoid_motions", "states")),
                           ("container", (self.container or "").strip().lower() or None)):
            object.__setattr__(self, key, value)
        both = [w for w in self.with_ if w in self.without]
        if both:
            raise InputError(f"contradictory pattern for {label!r}: {', '.join(map(repr, both))} is both wanted "
                             "(--with) and avoided (--without); drop one of the two")
        if label in self.without:
            raise InputError(f"contradictory pattern: the dish {label!r} is itself avoided (--without {label!r}); "
                             "every unit that makes it would be forbidden")

    @classmethod
    def from_dict(cls, d: dict, where: str = "") -> "GoalPattern":
        """A pattern from its JSON form (see the class docstring); unknown keys are refused."""
        keys = {"label": "label", "with": "with_", "without": "without", "avoid_motions": "avoid_motions",
                "states": "states", "container": "container"}
        if not isinstance(d, dict) or not isinstance(d.get("label"), str):
            raise InputError(f"{where}expected a pattern {{\"label\": ..., \"with\": [...], \"without\": [...]}}, "
                             f"got {str(d)[:60]!r}")
        unknown = sorted(set(d) - set(keys))
        if unknown:
            raise InputError(f"{where}unknown key(s) {', '.join(map(repr, unknown))} in a goal pattern; "
                             f"use {', '.join(map(repr, keys))}")
        for k in ("with", "without", "avoid_motions", "states"):
            v = d.get(k)
            if v is not None and not (isinstance(v, list) and all(isinstance(x, str) for x in v)):
                raise InputError(f"{where}expected {k!r} to be a list of strings, got {str(v)[:60]!r}")
        if d.get("container") is not None and not isinstance(d["container"], str):
            raise InputError(f"{where}expected 'container' to be a string or null, got {d['container']!r}")
        return cls(**{keys[k]: (tuple(v) if isinstance(v, list) else v) for k, v in d.items() if v is not None})

    def to_dict(self) -> dict:
        """The JSON form (:meth:`from_dict` reads it back)."""
        return {"label": self.label, "with": list(self.with_), "without": list(self.without),
                "avoid_motions": list(self.avoid_motions), "states": list(self.states), "container": self.container}

    def describe(self) -> str:
        """One line for people: ``salad bowl with avocado; without black pepper; avoiding slice``."""
        parts = [self.label + (f" ({'; '.join(self.states)})" if self.states else "")
                 + (f" in [{self.container}]" if self.container else "")
                 + (f" with {', '.join(self.with_)}" if self.with_ else "")]
        if self.without:
            parts.append("without " + ", ".join(self.without))
        if self.avoid_motions:
            parts.append("avoiding " + ", ".join(self.avoid_motions))
        return "; ".join(parts)

    def accepts(self, obj: ObjectNode) -> bool:
        """Does ``obj`` match: the label, every wanted ingredient, no unwanted one, the states
        and container asked for?"""
        if obj.label != self.label or not narrow([obj], self.states, self.container):
            return False
        have = {i.strip().lower() for i in obj.ingredients}
        return all(w in have for w in self.with_) and not any(w in have for w in self.without)

    def matches(self, foon: Foon) -> list[int]:
        """Ids of the matching objects of ``foon``, in FOON order (the order ties break by)."""
        return [i for i in foon.by_label.get(self.label, ()) if self.accepts(foon.objects[i])]

    def closest(self, foon: Foon, n: int = 5) -> str:
        """Why nothing matches, for people: the closest labels when none carries this one,
        else the objects of the label nearest to the pattern, each with what it lacks or has
        too much, and the wanted ingredients no object of the label contains at all."""
        ids = foon.by_label.get(self.label)
        if not ids:
            close = close_labels(foon, self.label, n)
            return (f"no object is labelled {self.label!r}"
                    + (f"; closest labels: {', '.join(map(repr, close))}" if close else ""))
        objs = [foon.objects[i] for i in ids]
        near = []
        for rank, o in enumerate(objs):
            have = {i.strip().lower() for i in o.ingredients}
            lacks = [w for w in self.with_ if w not in have]
            extra = [w for w in self.without if w in have]
            off = 0 if narrow([o], self.states, self.container) else 1
            near.append((len(lacks) + len(extra) + off, rank, o, lacks, extra, off))
        near.sort(key=lambda t: t[:2])
        lines = [f"no {self.label!r} matches {self.describe()!r}; the closest of its {len(objs)} objects:"]
        for _, _, o, lacks, extra, off in near[:n]:
            why = ([f"lacks {', '.join(lacks)}"] if lacks else []) + ([f"has {', '.join(extra)}"] if extra else [])
            why += ["other states/container"] if off else []
            lines.append(f"  - {o.describe()}: {'; '.join(why)}")
        known = {i.strip().lower() for o in objs for i in o.ingredients}
        absent = [w for w in self.with_ if w not in known]
        for w in absent:
            close = difflib.get_close_matches(w, sorted(known), n=3, cutoff=0.6)
            lines.append(f"  no {self.label!r} contains {w!r} at all"
                         + (f" (closest ingredients: {', '.join(close)})" if close else ""))
        return "\n".join(lines)
