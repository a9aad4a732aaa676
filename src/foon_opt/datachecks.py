"""Do a data set's parts fit together? Kitchen items and profile motions the FOON does not match.

Both mistakes are silent otherwise: a kitchen item that matches no FOON object is never
used, and a motion the profile does not list gets its fallback rate. The checks return the
messages; :func:`foon_opt.workspace.load_files` sends them on (warnings to its ``warn``,
notes to the workspace's notes).

On the real data (``../shared/foon``) nothing is flagged: course-2021-10's kitchen has one
item whose label the FOON lacks and that is close to no label (``ranch dressing``, a note),
course-2021-09's kitchen matches its FOON item for item, foon-111's official kitchen is made
from the FOON, and course-2021-10's ``motion.txt`` lists all 129 motions of its FOON.
"""
from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable

from .foon import Foon
from .model import ObjectNode
from .profile import Profile
from .wording import counted

#: How alike an unknown label must be to a FOON label to count as its typo: ``kettel`` and
#: ``kettle`` score 0.83, ``onoin`` and ``onion`` 0.8, while other things that share a word
#: score lower (``ranch dressing`` and ``salad dressing`` 0.71, ``buttermilk`` and ``butter`` 0.75).
TYPO_CUTOFF = 0.8


def _closest_object(foon: Foon, item: ObjectNode, labels: list[str]) -> str:
    """The FOON object of ``labels`` that reads most like ``item``."""
    seen = sorted({foon.objects[i].describe() for label in labels for i in foon.by_label[label]})
    return difflib.get_close_matches(item.describe(), seen, n=1, cutoff=0.0)[0]


#: how to write an item's odd states in its file's layout (the reader's, one layer up:
#: :func:`foon_opt.io.kitchen.json_state_hint`), or None when it has none
Hint = Callable[[ObjectNode], "str | None"]


def with_hints(message: str, items: Iterable[ObjectNode], hint: Hint | None) -> str:
    """``message`` and, after it, the ``hint`` of each of ``items`` that has one."""
    said = [h for h in map(hint, items) if h] if hint is not None else []
    return message + "".join(f"; {h}" for h in dict.fromkeys(said))


def kitchen_mismatches(foon: Foon, kitchen: Iterable[ObjectNode], source: str,
                       shown: int = 5, hint: Hint | None = None) -> tuple[list[str], list[str]]:
    """Warnings and notes for the kitchen items that match no object of ``foon``; ``hint`` says how
    to write a shown item's odd states (a relation written as a plain state ``on [plate]``).

    An item whose label the FOON has, or nearly has (:data:`TYPO_CUTOFF`), is a likely typo
    (``onion (choped)``): a warning naming the closest FOON object of each. An item whose
    label is far from every FOON label is only something this FOON never uses: a note with
    the closest labels. Each message names the first ``shown`` items (sorted) and the count.

    >>> from foon_opt.model import FunctionalUnit
    >>> o = ObjectNode.make
    >>> f = Foon.from_units([FunctionalUnit((o("onion", ["whole"]),), "chop", (o("onion", ["chopped"]),))])
    >>> kitchen = [o("onion", ["choped"]), o("onoin", ["whole"]), o("onion", ["whole"]), o("truffle")]
    >>> warns, notes = kitchen_mismatches(f, kitchen, "k.json")
    >>> print(warns[0])
    k.json: 2 of 4 kitchen items match no object of this FOON, though it has their labels or close ones (a typo? other states?), so they cannot be used: 'onion (choped)' (closest: 'onion (chopped)'), 'onoin (whole)' (closest: 'onion (whole)'); correct them in the kitchen file
    >>> notes
    ["kitchen: 1 of 4 items name no object of this FOON and cannot be used: 'truffle'"]
    """
    items = list(kitchen)
    if not foon.n_units or not items:
        return [], []
    labels = foon.by_label
    as_foon = (o.with_identity(foon.identity) for o in items)
    unmatched = sorted((o for o in as_foon if o not in foon.object_id), key=lambda o: o.describe())
    known = sorted(labels) if unmatched else []
    typos: list[tuple[ObjectNode, list[str]]] = []
    unknown: list[ObjectNode] = []
    for o in unmatched:
        near = [o.label] if o.label in labels else difflib.get_close_matches(o.label, known, n=2, cutoff=TYPO_CUTOFF)
        if near:
            typos.append((o, near))
        else:
            unknown.append(o)

    def listed(named: list[str], hits: list) -> str:
        return ", ".join(named) + (f", and {len(hits) - shown} more" if len(hits) > shown else "")

    warns, notes = [], []
    if typos:
        named = [f"{o.describe()!r} (closest: {_closest_object(foon, o, near)!r})" for o, near in typos[:shown]]
        one = len(typos) == 1
        warns.append(with_hints(
            f"{source}: {len(typos)} of {counted(len(items), 'kitchen item')} "
            f"{'matches' if one else 'match'} no object of this FOON, though it has "
            f"{'its label or a close one' if one else 'their labels or close ones'} (a typo? other states?), "
            f"so {'it' if one else 'they'} cannot be used: {listed(named, typos)}; "
            f"correct {'it' if one else 'them'} in the kitchen file", (o for o, _ in typos[:shown]), hint))
    if unknown:
        named = []
        for o in unknown[:shown]:
            close = difflib.get_close_matches(o.label, known, n=2, cutoff=0.6)
            named.append(repr(o.describe()) + (f" (closest: {', '.join(map(repr, close))})" if close else ""))
        notes.append(f"kitchen: {len(unknown)} of {counted(len(items), 'item')} name no object of this FOON and "
                     f"cannot be used: {listed(named, unknown)}")
    return warns, notes


def unrated_motions(foon: Foon, profile: Profile, shown: int = 5) -> str | None:
    """A warning naming the motions of ``foon`` that ``profile`` gives no rate of their own
    (sorted, the first ``shown``), and the rate their units get instead; None when there
    are none, or when the profile is uniform (no rates at all: nothing to miss).

    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> f = Foon.from_units([U((O.make("egg"),), "crack", (O.make("egg", ["cracked"]),)),
    ...                      U((O.make("egg", ["cracked"]),), "whisk", (O.make("egg", ["beaten"]),))])
    >>> print(unrated_motions(f, Profile({"crack": 0.9, "pour": 0.6}, source="motion.txt")))
    motion.txt: no rate for 1 motion of this FOON ('whisk'), so its units get the lowest rate given, 0.6; add a 'motion<TAB>rate' line for it to the profile
    >>> unrated_motions(f, Profile({"crack": 0.9, "whisk": 0.8})) is None
    True

    A rated motion that the FOON lacks and that reads like a missing one is named beside it:

    >>> print(unrated_motions(f, Profile({"crack": 0.9, "wisk": 0.6}, source="motion.txt")))
    motion.txt: no rate for 1 motion of this FOON ('whisk': the profile's 'wisk'?), so its units get the lowest rate given, 0.6; add a 'motion<TAB>rate' line for it to the profile
    """
    if profile.uniform:
        return None
    missing = profile.missing(foon.motions)
    if not missing:
        return None
    one = len(missing) == 1
    more = len(missing) - shown
    # a profile line for a motion this FOON lacks applies to nothing: likely the typo of a missing one
    spare = sorted(set(profile.rates) - set(foon.motions))

    def named(motion: str) -> str:
        near = difflib.get_close_matches(motion, spare, n=1, cutoff=TYPO_CUTOFF)
        return repr(motion) + (f": the profile's {near[0]!r}?" if near else "")

    names = ", ".join(map(named, missing[:shown])) + (f", and {more} more" if more > 0 else "")
    if profile.default is not None:
        rate = f"the profile's default rate ('*'), {profile.fallback:g}"
    elif profile.rates:
        rate = f"the lowest rate given, {profile.fallback:g}"
    else:
        rate = f"rate {profile.fallback:g} (the profile gives no motion a rate of its own)"
    return (f"{profile.source}: no rate for {counted(len(missing), 'motion')} of this FOON ({names}), so "
            f"{'its' if one else 'their'} units get {rate}; add a 'motion<TAB>rate' line for "
            f"{'it' if one else 'each'} to the profile")
