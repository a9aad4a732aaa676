"""The universal FOON: merged, de-duplicated units with integer ids, producers and consumers.

Load once, query many times: every retriever works on the integer ids here and never
scans lists of objects.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import cached_property
from itertools import count
from operator import attrgetter

from .model import FunctionalUnit, ObjectNode
from .wording import counted

_MOTION = attrgetter("motion")


def _unit_key(motion: str, i: tuple[int, ...], out: tuple[int, ...]) -> tuple:
    return (motion, i if len(i) < 2 else frozenset(i), out if len(out) < 2 else frozenset(out))


def _incidence(sides: list[tuple[int, ...]], n: int) -> list[tuple[int, ...]]:
    """For each of ``n`` objects, the units (in order) whose ``sides`` entry holds it. A list
    is made only for an object of two units or more (most objects have one producer)."""
    at: list = [None] * n
    for uid, side in enumerate(sides):
        for x in side:
            p = at[x]
            if p is None:
                at[x] = uid
            elif p.__class__ is int:
                at[x] = [p, uid]
            else:
                p.append(uid)
    return [() if p is None else (p,) if p.__class__ is int else tuple(p) for p in at]


def _duplicates(motions: list[str], ins: list[tuple[int, ...]], outs: list[tuple[int, ...]],
                producers: list[tuple[int, ...]]) -> set[int]:
    """The positions of the units whose motion and sets of input and output ids are an earlier
    unit's (the unit identity rule, on ids). Two such units give the same outputs, so each
    one's first output has another producer (or both have none): only those units are
    compared, by the hash of their keys (``first``: hash -> position, ``more``: the rare
    others of an equal hash)."""
    first: dict[int, int] = {}
    more: dict[int, list[int]] = {}
    dropped: set[int] = set()
    for p, (m, i, out) in enumerate(zip(motions, ins, outs)):
        if out and len(producers[out[0]]) == 1:
            continue                         # the only unit giving this object: no twin
        key = _unit_key(m, i, out)
        h = hash(key)
        k = first.get(h)
        if k is not None:
            if any(_unit_key(motions[j], ins[j], outs[j]) == key for j in (k, *more.get(h, ()))):
                dropped.add(p)
                continue
            more.setdefault(h, []).append(p)
        else:
            first[h] = p
    return dropped


def _marked(goals: Iterable[ObjectNode], goal_files: dict[ObjectNode, str] | None, identity: str) -> dict:
    """Each goal-marked object under ``identity`` (first mark first) -> the file that marks it."""
    marked: dict[ObjectNode, str] = {}
    for g in goals:
        g = g.with_identity(identity)
        marked.setdefault(g, (goal_files or {}).get(g, ""))
    return marked


#: The states of the official code's default kitchen (FOON_API ``_isBaseState``).
OFFICIAL_RAW_STATES = frozenset({"empty", "off", "off (ready)", "clean", "whole", "unpeeled", "clove"})


@dataclass(eq=False)
class Foon:
    """A universal FOON built from units in order; duplicate units are dropped.

    Object ids follow first appearance (inputs before outputs, unit by unit), unit ids
    follow FOON order, so that ties everywhere break by a stable index.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> cup, tea = O.make("cup", ["empty"]), O.make("cup", ingredients=["tea"])
    >>> f = Foon.from_units([U((cup,), "pour", (tea,)), U((cup,), "pour", (tea,))])
    >>> f.n_units, f.n_objects, f.producers[f.object_id[tea]]
    (1, 2, (0,))
    """

    units: list[FunctionalUnit]
    objects: list[ObjectNode]
    object_id: dict[ObjectNode, int]
    unit_inputs: list[tuple[int, ...]]
    unit_outputs: list[tuple[int, ...]]
    producers: list[tuple[int, ...]]
    consumers: list[tuple[int, ...]]
    duplicates_dropped: int = 0
    sources: list[str] = field(default_factory=list)
    identity: str = "course"
    dialects: tuple[str, ...] = ()
    goals: list[ObjectNode] = field(default_factory=list)        # goal-marked objects, first mark first
    goal_files: dict[ObjectNode, str] = field(default_factory=dict)  # the file that marks each goal
    source_urls: tuple[str, ...] = ()   # the files' "# Source:" URLs (a plain default: DeferredFoon has it)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_units(cls, units: Iterable[FunctionalUnit], sources: Iterable[str] = (), *,
                   identity: str | None = None, dialects: Iterable[str] = (),
                   goals: Iterable[ObjectNode] = (), goal_files: dict[ObjectNode, str] | None = None) -> "Foon":
        """Merge ``units`` in order (duplicates dropped) into one FOON whose objects all compare
        under ``identity`` (default: the first object's rule); objects under another rule are
        converted."""
        units = list(units)
        if identity is None:
            identity = next((o.identity for u in units for o in (*u.inputs, *u.outputs)), "course")
        units = [u.with_identity(identity) for u in units]
        # Objects get their ids first, then a unit is a duplicate when its motion and its sets of
        # input and output ids are a kept unit's (the unit identity rule, on ids: the key of
        # each object is compared once, when it gets its id). A duplicate's objects all
        # belong to the unit it repeats, so no object gets its id from a dropped unit.
        object_id: dict[ObjectNode, int] = {}
        number = object_id.setdefault
        ins: list[tuple[int, ...]] = []
        outs: list[tuple[int, ...]] = []
        for u in units:                         # inputs before outputs, unit by unit
            ins.append(tuple(dict.fromkeys([number(o, len(object_id)) for o in u.inputs])))
            outs.append(tuple(dict.fromkeys([number(o, len(object_id)) for o in u.outputs])))
        return cls._kept(units, object_id, ins, outs, sources, identity, dialects, goals, goal_files)

    @classmethod
    def _kept(cls, units, object_id, ins, outs, sources, identity, dialects, goals, goal_files) -> "Foon":
        """The FOON of ``units`` (with their input and output ids) without the duplicates
        (:func:`_duplicates`). When nothing is dropped, the lists are the FOON's as they are."""
        producers = _incidence(outs, len(object_id))
        dropped = _duplicates(list(map(_MOTION, units)), ins, outs, producers)
        if dropped:
            kept = [p for p in range(len(units)) if p not in dropped]
            units, ins, outs = [units[p] for p in kept], [ins[p] for p in kept], [outs[p] for p in kept]
            producers = _incidence(outs, len(object_id))
        return cls._assemble(units, object_id, ins, outs, producers, len(dropped), sources, identity, dialects,
                             goals, goal_files)

    @classmethod
    def from_numbered(cls, parts: Iterable[tuple[list[FunctionalUnit], list[ObjectNode] | dict[ObjectNode, int],
                                                 list[tuple[int, ...]], list[tuple[int, ...]]]],
                      sources: Iterable[str] = (), *,
                      identity: str, dialects: Iterable[str] = (), goals: Iterable[ObjectNode] = (),
                      goal_files: dict[ObjectNode, str] | None = None) -> "Foon":
        """:meth:`from_units` for units whose objects are numbered already: each part is (units,
        the distinct objects under ``identity`` in order of first use, each unit's input ids,
        each unit's output ids), as the text reader gives them. The same FOON as
        :meth:`from_units` of all the units, with each object compared once per part. The
        objects may come as a dict (object -> its id, in id order); a lone part's dict becomes
        the FOON's ``object_id`` (not copied: a million objects).

        >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
        >>> cup, tea = O.make("cup", ["empty"]), O.make("cup", ingredients=["tea"])
        >>> f = Foon.from_numbered([([U((cup,), "pour", (tea,))], [cup, tea], [(0,)], [(1,)])], identity="course")
        >>> f.unit_inputs, f.unit_outputs
        ([(0,)], [(1,)])
        """
        parts = list(parts)
        if len(parts) == 1 and isinstance(parts[0][1], dict):
            units, object_id, ins, outs = parts[0]
            return cls._kept(units, object_id, ins, outs, sources, identity, dialects, goals, goal_files)
        object_id: dict[ObjectNode, int] = {}
        all_units: list[FunctionalUnit] = []
        ins: list[tuple[int, ...]] = []
        outs: list[tuple[int, ...]] = []
        for units, objects, part_ins, part_outs in parts:
            if object_id:
                number = object_id.setdefault
                new = [number(o, len(object_id)) for o in objects]
                part_ins = [tuple(dict.fromkeys([new[j] for j in t])) for t in part_ins]
                part_outs = [tuple(dict.fromkeys([new[j] for j in t])) for t in part_outs]
            else:
                object_id = dict(zip(objects, range(len(objects))))
            all_units += units
            ins += part_ins
            outs += part_outs
        return cls._kept(all_units, object_id, ins, outs, sources, identity, dialects, goals, goal_files)

    @classmethod
    def from_ids(cls, motions: list[str], ins: list[tuple[int, ...]], outs: list[tuple[int, ...]], n_objects: int,
                 build: Callable[[list[int] | None], dict], sources: Iterable[str] = (), *, identity: str,
                 dialects: Iterable[str] = (), goals: Iterable[ObjectNode] = (),
                 goal_files: dict[ObjectNode, str] | None = None,
                 build_objects: Callable[[], dict] | None = None,
                 build_units: Callable[[list[int]], list[FunctionalUnit]] | None = None) -> Foon:
        """The FOON of units known by their motions and their input and output ids (``n_objects``
        objects, numbered in order of first use), whose objects and units are built on first
        use: ``build(kept)`` gives ``units`` (those at the positions ``kept``, or all for
        None), ``objects`` and ``object_id``; ``build_objects()``, when given, the objects alone
        (for a use that needs no units), and ``build_units(positions)`` a few units alone. The
        same FOON as :meth:`from_numbered` of those units, with the same duplicates dropped; the
        ids and the motion labels are ready at once.

        >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
        >>> cup, tea = O.make("cup", ["empty"]), O.make("cup", ingredients=["tea"])
        >>> u = U((cup,), "pour", (tea,))
        >>> f = Foon.from_ids(["pour", "pour"], [(0,), (0,)], [(1,), (1,)], 2, lambda kept: {
        ...     "units": [u], "objects": [cup, tea], "object_id": {cup: 0, tea: 1}}, identity="course")
        >>> f.duplicates_dropped, f.producers, f.units == [u]
        (1, [(), (0,)], True)
        """
        producers = _incidence(outs, n_objects)
        dropped = _duplicates(motions, ins, outs, producers)
        kept = None
        if dropped:
            kept = [p for p in range(len(motions)) if p not in dropped]
            ins, outs = [ins[p] for p in kept], [outs[p] for p in kept]
            producers = _incidence(outs, n_objects)
        marked = _marked(goals, goal_files, identity)
        return DeferredFoon.made(lambda: build(kept), identity, ins, outs, producers, _incidence(ins, n_objects),
                                 len(dropped), list(sources), tuple(sorted(set(dialects))), build_objects,
                                 None if build_units is None else
                                 lambda at: build_units(at if kept is None else [kept[p] for p in at]),
                                 goals=list(marked), goal_files=marked, motion_labels=list(dict.fromkeys(motions)))

    @classmethod
    def _assemble(cls, kept, object_id, ins, outs, producers, dropped, sources, identity, dialects, goals,
                  goal_files):
        marked = _marked(goals, goal_files, identity)
        n = len(object_id)
        return cls(kept, list(object_id), object_id, ins, outs, producers, _incidence(ins, n), dropped,
                   list(sources), identity, tuple(sorted(set(dialects))), list(marked), marked)

    @classmethod
    def merge(cls, foons: Iterable["Foon"], identity: str | None = None) -> "Foon":
        """Union of several FOONs (subgraphs) with duplicate units removed; goal marks kept."""
        foons = list(foons)
        files: dict[ObjectNode, str] = {}
        for f in foons:
            for g, name in f.goal_files.items():
                files.setdefault(g.with_identity(identity or foons[0].identity), name)
        merged = cls.from_units((u for f in foons for u in f.units), [s for f in foons for s in f.sources],
                                identity=identity or (foons[0].identity if foons else None),
                                dialects=[d for f in foons for d in f.dialects],
                                goals=[g for f in foons for g in f.goals], goal_files=files)
        merged.duplicates_dropped += sum(f.duplicates_dropped for f in foons)
        merged.source_urls = tuple(dict.fromkeys(u for f in foons for u in f.source_urls))
        return merged

    def __repr__(self) -> str:
        return (f"<Foon: {self.n_units} units, {self.n_objects} objects, {self.identity} identity, "
                f"{counted(len(self.sources), 'file')}>")

    # -- sizes and lookups --------------------------------------------------------------------
    @property
    def n_units(self) -> int:
        return len(self.unit_inputs)

    @property
    def n_objects(self) -> int:
        return len(self.producers)

    @cached_property
    def motion_labels(self) -> list[str]:
        """Distinct motion labels as written (``*`` kept), in first-use order."""
        return list(dict.fromkeys(map(_MOTION, self.units)))       # a few distinct labels, in order

    @cached_property
    def motions(self) -> list[str]:
        """Distinct motion names (``*`` stripped), in first-use order."""
        return list(dict.fromkeys(m.rstrip("*").strip() for m in self.motion_labels))

    @cached_property
    def by_label(self) -> dict[str, list[int]]:
        out: dict[str, list[int]] = {}
        for i, o in enumerate(self.objects):
            out.setdefault(o.label, []).append(i)
        return out

    def id_of(self, obj: ObjectNode) -> int | None:
        return self.object_id.get(obj)

    def unit_id(self, unit: FunctionalUnit) -> int | None:
        """The id of this FOON's unit that ``unit`` is, or None: the same motion and the same
        sets of input and output objects, compared under the FOON's identity (the rule that
        drops duplicate units, so at most one unit matches).

        >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
        >>> cup, tea = O.make("cup", ["empty"]), O.make("cup", ingredients=["tea"])
        >>> f = Foon.from_units([U((cup,), "pour", (tea,))])
        >>> f.unit_id(U((cup, cup), "pour", (tea,))), f.unit_id(U((cup,), "stir", (tea,)))
        (0, None)
        """
        ids, identity = self.object_id, self.identity
        ins = frozenset(ids.get(o.with_identity(identity), -1) for o in unit.inputs)
        outs = frozenset(ids.get(o.with_identity(identity), -1) for o in unit.outputs)
        if -1 in ins or -1 in outs:             # an object the FOON does not hold: no unit of it
            return None
        index = self.cached("unit_index", lambda: {
            (u.motion, frozenset(i), frozenset(o)): k
            for k, (u, i, o) in enumerate(zip(self.units, self.unit_inputs, self.unit_outputs))})
        return index.get((unit.motion, ins, outs))

    @cached_property
    def leaves(self) -> list[int]:
        """Objects that no unit produces."""
        return [i for i, p in enumerate(self.producers) if not p]

    @cached_property
    def no_ops(self) -> list[bool]:
        """Per unit: it gives back exactly its inputs (it changes nothing)."""
        return [set(i) == set(o) for i, o in zip(self.unit_inputs, self.unit_outputs)]

    @cached_property
    def self_loops(self) -> list[int]:
        """Units that take an object (not a bare tool) and give it back unchanged."""
        # only a unit whose input and output ids meet can give an object back (only those units
        # are looked at: a FOON whose units are built on first use builds just them)
        meet = [u for u, i, o in zip(count(), self.unit_inputs, self.unit_outputs)
                if o and (o[0] in i or len(o) > 1 and not set(i).isdisjoint(o))]
        return [u for u, unit in zip(meet, self.units_at(meet)) if unit.loop_objects]

    def units_at(self, positions: list[int]) -> list[FunctionalUnit]:
        """The units at these positions (a FOON built on first use builds only them)."""
        units = self.units
        return [units[p] for p in positions]

    def official_kitchen(self) -> frozenset[ObjectNode]:
        """The default kitchen of the official FOON code (FOON_API ``_findNodes_InputOnly``).

        Every object no unit outputs, plus every object some unit takes as input all of whose
        state lines (plain, ``contains {..}`` and relation lines alike) have a word in
        :data:`OFFICIAL_RAW_STATES`; an object with no state line passes (FORMATS.md, section 5).
        """
        raw: dict[int, bool] = {}      # by the lines tuple (readers share one among objects)
        kitchen = []
        for o, p, c in zip(self.objects, self.producers, self.consumers):
            if not p:
                kitchen.append(o)
            elif c:
                lines = o.lines
                v = raw.get(id(lines))
                if v is None:
                    v = raw[id(lines)] = all(l.word in OFFICIAL_RAW_STATES for l in lines)
                if v:
                    kitchen.append(o)
        return frozenset(kitchen)

    def cached(self, key, build):
        """A value derived from this FOON (compiled rules, planning arrays), built once."""
        value = self._cache.get(key)
        if value is None:
            value = self._cache[key] = build()
        return value


@dataclass(frozen=True)
class Later:
    """One of a :class:`DeferredFoon`'s lists of ids (``unit_inputs``, ``unit_outputs``,
    ``producers``, ``consumers``) made on first use by ``make()``; its length is known at once."""

    size: int
    make: Callable[[], list[tuple[int, ...]]]


_ID_LISTS = ("unit_inputs", "unit_outputs", "producers", "consumers")


class DeferredFoon(Foon):
    """A :class:`Foon` whose ids are there at once (or made on first use, each list given as a
    :class:`Later`) and whose objects, units (and goal marks) are built on first use: by
    ``build()``, which gives them as a dict of attributes (the text reader's and the cache's
    FOONs; the same values an eager build gives)."""

    @classmethod
    def made(cls, build: Callable[[], dict], identity, ins, outs, prod, cons, dropped, sources, dialects,
             objects_first: Callable[[], dict] | None = None,
             units_at: Callable[[list[int]], list[FunctionalUnit]] | None = None, **ready) -> DeferredFoon:
        """The FOON of these ids, its other attributes from ``build`` on first use (or ``ready``);
        ``objects_first`` gives ``objects`` and ``object_id`` alone, when they are asked for
        before the units (``build`` then keeps them); ``units_at(positions)`` a few units alone.
        Each of ``ins``, ``outs``, ``prod`` and ``cons`` is a list, or a :class:`Later`."""
        self = object.__new__(cls)          # not Foon.__init__: the objects and units come later
        self._later = {}
        for key, value in zip(_ID_LISTS, (ins, outs, prod, cons)):
            if isinstance(value, Later):
                self._later[key] = value
            else:
                setattr(self, key, value)
        self.duplicates_dropped, self.sources, self.identity, self.dialects = dropped, sources, identity, dialects
        self._cache, self._build, self._first, self._units_at = {}, build, objects_first, units_at
        for key, value in ready.items():
            setattr(self, key, value)
        return self

    def _built(self, name: str):
        first = self._first
        if first is not None and name in ("objects", "object_id"):
            # the objects without the units: a summary of a huge file needs no units
            self._first = None
            for key, value in first().items():
                setattr(self, key, value)
            return getattr(self, name)
        build = self._build
        if build is not None:
            built = build()                 # may refuse (a hand-changed cache entry): then nothing changes
            self._build = self._first = None
            # set on the instance, so that every later access is a plain attribute (what the
            # objects-first build set stays: the units hold those very objects)
            have = self.__dict__
            for key, value in built.items():
                if key not in have:
                    setattr(self, key, value)
        return getattr(self, name)

    def units_at(self, positions: list[int]) -> list[FunctionalUnit]:
        """The units at these positions; before the full build, only they are built."""
        if "units" in self.__dict__ or self._units_at is None or self._build is None:
            return super().units_at(positions)
        return self._units_at(positions)

    def _made_later(self, name: str) -> list[tuple[int, ...]]:
        value = self._later[name].make()
        del self._later[name]
        return value

    @property
    def n_units(self) -> int:
        later = self._later.get("unit_inputs")
        return len(self.unit_inputs) if later is None else later.size

    @property
    def n_objects(self) -> int:
        later = self._later.get("producers")
        return len(self.producers) if later is None else later.size

    # non-data descriptors: once built, the instance's own attributes answer
    unit_inputs = cached_property(lambda self: self._made_later("unit_inputs"))
    unit_outputs = cached_property(lambda self: self._made_later("unit_outputs"))
    producers = cached_property(lambda self: self._made_later("producers"))
    consumers = cached_property(lambda self: self._made_later("consumers"))
    units = cached_property(lambda self: self._built("units"))
    objects = cached_property(lambda self: self._built("objects"))
    object_id = cached_property(lambda self: self._built("object_id"))
    goals = cached_property(lambda self: self._built("goals"))
    goal_files = cached_property(lambda self: self._built("goal_files"))

    def __reduce__(self):
        return (Foon, (self.units, self.objects, self.object_id, self.unit_inputs, self.unit_outputs,
                       self.producers, self.consumers, self.duplicates_dropped, self.sources, self.identity,
                       self.dialects, self.goals, self.goal_files, self.source_urls))
