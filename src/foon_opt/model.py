"""Object nodes and functional units: frozen values that keep what their file said.

An object keeps its label and every state line in file order, each as a
:class:`~foon_opt.identity.StateLine`, and the file's ids as annotations. Whether two objects
are the same is decided by an identity rule (:mod:`foon_opt.identity`, the one place that
states the rules). Writers write the lines back as read. Identity of a unit ignores the order
of its inputs and outputs and the annotations (ids, motion flags, times, goal marks, source file).
"""
from __future__ import annotations

import re
from collections.abc import Iterable
from .identity import (INGREDIENT_WORDS, INGREDIENTS, PLAIN, RELATION, StateLine, identity_key,
                       identity_tail, line_items)

_LOOKS_BRACKETED = re.compile(r"[{}\[\]]").search


def merged_objects(identity: str, native: str, instances: Iterable[tuple[str, tuple[StateLine, ...]]]
                   ) -> list[list["ObjectNode"]]:
    """The objects (label and state lines) that ``identity`` compares as one although ``native``
    tells them apart: a list of groups, each of its objects under ``native`` in the order first met,
    the groups in the order first met.

    >>> cups = [("tea cup", (StateLine(w, INGREDIENTS, ("tea", "sugar")),))
    ...         for w in ("unsweetened tea", "sweetened tea")]
    >>> [[o.describe() for o in g] for g in merged_objects("course", "official", cups)]
    [['tea cup (unsweetened tea {sugar, tea})', 'tea cup (sweetened tea {sugar, tea})']]
    >>> merged_objects("official", "official", cups)
    []
    """
    groups: dict[tuple, dict[tuple, tuple]] = {}
    if identity != native:
        for label, lines in instances:
            groups.setdefault(identity_key(identity, label, lines), {}).setdefault(
                identity_key(native, label, lines), (label, lines))
    return [[ObjectNode(label, lines, native) for label, lines in g.values()] for g in groups.values() if len(g) > 1]


class _NodeSlots:
    """The layout of an :class:`ObjectNode`."""

    __slots__ = ("label", "lines", "identity", "oid", "key", "_hash")


class _OpenNode(_NodeSlots):
    """An ObjectNode being filled in: the same layout without the guard against assignment.

    Plain slot assignment is a third of the time of the slots' own setters and a quarter of
    ``object.__setattr__`` (readers build a million objects for a large FOON); once filled
    in, the node becomes an :class:`ObjectNode` (``__class__`` set: same layout)."""

    __slots__ = ()


_new = object.__new__


class ObjectNode(_NodeSlots):
    """An object in a state, as its file wrote it, compared under one identity rule.

    Build one with :meth:`make` (label, states, ingredients, container) or from the lines
    of a file (the readers do, passing the lines' :func:`identity_tail` when they have it).
    Equal objects hash equal; the hash is computed once.

    >>> ObjectNode.make("tea cup", ingredients=["tea", "sugar"]) == ObjectNode.make(
    ...     "tea cup", ingredients=["sugar", "tea"])
    True
    >>> ObjectNode.make("bowl", ["mixed"], ["egg", "milk"], "fridge").describe()
    'bowl (mixed; contains egg, milk; in [fridge])'
    """

    __slots__ = ()

    def __new__(cls, label: str, lines: Iterable[StateLine] = (), identity: str = "course",
                oid: int | None = None, tail: tuple | None = None):
        lines = tuple(lines)
        # tail: identity_tail(identity, lines), when the caller has it (readers: once per lines)
        key = (identity, label) + (identity_tail(identity, lines) if tail is None else tail)
        node = _new(_OpenNode)
        node.label = label
        node.lines = lines
        node.identity = identity
        node.oid = oid
        node.key = key
        node._hash = hash(key)
        node.__class__ = cls
        return node

    def __setattr__(self, name, value):
        raise AttributeError("ObjectNode is immutable")

    def __delattr__(self, name):
        raise AttributeError("ObjectNode is immutable")

    def __reduce__(self):
        return ObjectNode, (self.label, self.lines, self.identity, self.oid)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ObjectNode) and self.key == other.key

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        text = self.describe()
        return f"ObjectNode({text if len(text) <= 150 else text[:147] + '...'!r})"

    @classmethod
    def make(cls, label: str, states: Iterable[str] = (), ingredients: Iterable[str] = (),
             container: str | None = None, *, relations: Iterable[tuple[str, str]] = (),
             identity: str = "course", ingredient_word: str = "contains") -> "ObjectNode":
        """An object from its parts, laid out as the course files write them: the states,
        then ``contains {..}``, then the relations and ``in [container]``. Blanks around each
        part are stripped and empty parts dropped; repetitions are kept."""
        items = [s for s in ingredients if s and s.strip()]
        rels = [(w, t) for w, t in relations if t and t.strip()]
        if container and container.strip():
            rels.append(("in", container))
        return cls.laid_out(label, [s for s in states if s and s.strip()], items, rels,
                            identity=identity, ingredient_word=ingredient_word)

    @classmethod
    def laid_out(cls, label: str, states: Iterable[str] = (), ingredients: Iterable[str] = (),
                 relations: Iterable[tuple[str, str]] = (), *, identity: str = "course",
                 ingredient_word: str = "contains") -> "ObjectNode":
        """An object from its parts as a file gave them, laid out as the course files write
        them: the states, then ``ingredient_word {..}`` when there is an item, then the
        relations. Blanks around each part are stripped, nothing is dropped: an empty item (of
        ``{a,b,}``, or ``{}`` read as one empty item) counts under both identity rules, as it
        does on an S line, so the kitchen readers (JSON and one object a line) keep it too, and
        an object read back from :meth:`to_dict` equals the one written.

        >>> ObjectNode.laid_out("bowl", ingredients=["sugar", ""]).describe()
        'bowl (contains sugar, (empty))'
        """
        lines = [StateLine(s.strip()) for s in states]
        items = tuple(s.strip() for s in ingredients)
        if items:
            lines.append(StateLine(ingredient_word, INGREDIENTS, items))
        lines += [StateLine(w.strip(), RELATION, t.strip()) for w, t in relations]
        return cls(label.strip(), lines, identity)

    def with_identity(self, identity: str) -> "ObjectNode":
        """The same lines compared under another identity rule."""
        return self if identity == self.identity else ObjectNode(self.label, self.lines, identity, self.oid)

    # -- what the lines say ----------------------------------------------------------------------
    @property
    def states(self) -> tuple[str, ...]:
        """Plain states (no relation, no ingredient list), sorted, each once."""
        return tuple(sorted({l.word for l in self.lines if l.kind == PLAIN}))

    @property
    def ingredients(self) -> tuple[str, ...]:
        """Items of the (last) ingredient list, sorted, repetitions kept, empty items left out."""
        found: tuple[str, ...] = ()
        for line in self.lines:
            if line.kind == INGREDIENTS:
                found = tuple(s for s in line_items(line) if s)
        return found

    @property
    def ingredient_word(self) -> str | None:
        """The state word of the ingredient list (``contains``; Fig. 3's ``unsweetened tea``)."""
        return next((l.word for l in reversed(self.lines) if l.kind == INGREDIENTS), None)

    @property
    def shown_ingredient_word(self) -> str | None:
        """The word of the ingredient list when the identity rule tells it from ``contains``, so
        that it is shown with the list (``in {packet}``, Fig. 3's ``unsweetened tea {sugar, tea}``),
        else None: the official rule keeps the word, the course rule drops it.

        >>> line = StateLine("in", INGREDIENTS, ("packet",))
        >>> ObjectNode("carrot", [line], "official").shown_ingredient_word
        'in'
        >>> ObjectNode("carrot", [line], "course").shown_ingredient_word is None
        True
        """
        word = self.ingredient_word
        return word if self.identity == "official" and word is not None and word not in INGREDIENT_WORDS else None

    @property
    def named_states(self) -> tuple[str, ...]:
        """The states the identity rule compares by their word, and so a user can name
        (``--state``), sorted, each once: the plain states, and under the official rule the word
        of every ingredient list but ``contains`` (Fig. 3's ``sweetened tea {tea, sugar}``,
        foon-111's ``covered {saran wrap}``); the course rule drops those words.

        >>> line = StateLine("sweetened tea", INGREDIENTS, ("tea", "sugar"))
        >>> ObjectNode("tea cup", [StateLine("hot"), line], "official").named_states
        ('hot', 'sweetened tea')
        >>> ObjectNode("tea cup", [StateLine("hot"), line], "course").named_states
        ('hot',)
        """
        if self.identity != "official":
            return self.states
        return tuple(sorted({l.word for l in self.lines if l.kind == PLAIN
                             or (l.kind == INGREDIENTS and l.word not in INGREDIENT_WORDS)}))

    @property
    def relations(self) -> tuple[tuple[str, str], ...]:
        """(relation word, related object) of every ``[x]`` line, in file order."""
        return tuple((l.word, l.value) for l in self.lines if l.kind == RELATION)

    @property
    def container(self) -> str | None:
        """The related object of the last ``[x]`` line (the course programs' container)."""
        return next((l.value for l in reversed(self.lines) if l.kind == RELATION), None)

    @property
    def is_bare(self) -> bool:
        """No state line at all: a tool like ``knife``."""
        return not self.lines

    @property
    def sort_key(self) -> tuple:
        """A total order of objects (the identity key: comparable, distinct for distinct objects)."""
        return self.key

    def describe(self) -> str:
        """One line for people: ``bowl (mixed; contains egg, milk; in [fridge])``; it shows what
        the identity rule compares, so distinct objects read differently."""
        # a plain state that looks like a relation or a list ("under [cooking pan]" in the course
        # files) is quoted, so that it does not read as the relation ``under [cooking pan]``
        word = self.shown_ingredient_word
        # the words the rule compares: under the official rule an earlier list's word too
        # (foon-111's "covered {saran wrap}" before "contains {..}"), which is then shown as a state
        parts = [f'"{s}"' if _LOOKS_BRACKETED(s) else s for s in self.named_states if s != word]
        items = self.ingredients
        # an empty item (a trailing comma: "{a,b,}") counts under both rules, so it is shown
        empty = next((sum(not s.strip() for s in l.value) for l in reversed(self.lines) if l.kind == INGREDIENTS), 0)
        shown = ", ".join(items + ("(empty)",) * empty)
        if word is not None:
            # the list on its own word, as written ("in {packet}"): not the plain state "in"
            # beside a "contains" list, which is another object under this rule
            parts.append(f"{word} {{{shown}}}")
        elif items or empty:
            parts.append("contains " + shown)
        parts += [f"{w} [{t}]" for w, t in self.compared_relations]
        return f"{self.label} ({'; '.join(parts)})" if parts else self.label

    @property
    def compared_relations(self) -> list[tuple[str, str]]:
        """The relations the identity rule compares, with their own words: the course rule keeps
        the last (one container), the official one the set, sorted."""
        return list(self.relations[-1:]) if self.identity == "course" else sorted(set(self.relations))

    __str__ = describe

    def to_dict(self) -> dict:
        """``label``, ``states``, ``ingredients``, ``container`` (states and ingredients as the
        lines give them, repetitions kept, an empty item of a trailing comma as ``""``: it counts
        under both rules, and the JSON readers keep it, so the object reads back equal); ``relations``
        (every ``[word, object]`` in file order) too when the object has a relation other than one
        ``in [x]``, and ``ingredient_state`` when its list is not on ``contains`` (kitchen files
        read both back). ``container`` is what the identity rule takes for one: under the course
        rule the last related object whatever its word, under the official rule the last ``in [x]``.

        >>> on = ObjectNode.make("pan", relations=[("on", "stove")])
        >>> on.to_dict()["container"], on.with_identity("official").to_dict()["container"]
        ('stove', None)
        >>> on.with_identity("official").to_dict()["relations"]
        [['on', 'stove']]
        """
        items: list[str] = []
        word = None
        for line in self.lines:
            if line.kind == INGREDIENTS:
                items, word = [s.strip() for s in line.value], line.word
        rel = self.relations
        # the container as the identity rule reads it: the course programs take any [x] (the
        # last) and drop its word; the official rule keeps words, so only an "in [x]" is one
        container = self.container if self.identity == "course" else next(
            (t for w, t in reversed(rel) if w == "in"), None)
        d = {"label": self.label, "states": [l.word for l in self.lines if l.kind == PLAIN],
             "ingredients": items, "container": container}
        if len(rel) > 1 or (rel and rel[0][0] != "in"):
            d["relations"] = [list(r) for r in rel]
        if word is not None and word not in INGREDIENT_WORDS:
            d["ingredient_state"] = word
        return d


_UNIT_FIELDS = ("inputs", "motion", "outputs", "input_moving", "output_moving", "times", "source", "motion_id",
                "input_marks", "output_marks")


class _UnitSlots:
    """The layout of a :class:`FunctionalUnit`."""

    __slots__ = _UNIT_FIELDS


class _OpenUnit(_UnitSlots):
    """A FunctionalUnit being filled in (as :class:`_OpenNode` for objects)."""

    __slots__ = ()


class FunctionalUnit(_UnitSlots):
    """Input objects -> motion -> output objects; an immutable value.

    Annotations that are not identity, kept so that writers give back what was read:
    ``input_moving``/``output_moving`` (the 0/1 motion flags), ``times`` (the fields after
    the motion label: start and end times, and any further fields), ``source`` (file name),
    ``motion_id`` (the file's motion id), ``input_marks``/``output_marks`` (an O line's goal
    field, ``""`` when there is none).

    >>> egg = ObjectNode.make("egg", ["whole"])
    >>> FunctionalUnit((egg,), "crack", (ObjectNode.make("egg", ["cracked"]),)).describe()
    'crack: egg (whole) -> egg (cracked)'
    """

    __slots__ = ()
    inputs: tuple[ObjectNode, ...]
    motion: str
    outputs: tuple[ObjectNode, ...]
    input_moving: tuple[bool, ...]
    output_moving: tuple[bool, ...]
    times: tuple[str, ...] | None
    source: str | None
    motion_id: int | None
    input_marks: tuple[str, ...]
    output_marks: tuple[str, ...]

    def __new__(cls, inputs: tuple[ObjectNode, ...], motion: str, outputs: tuple[ObjectNode, ...],
                input_moving: tuple[bool, ...] = (), output_moving: tuple[bool, ...] = (),
                times: tuple[str, ...] | None = None, source: str | None = None, motion_id: int | None = None,
                input_marks: tuple[str, ...] = (), output_marks: tuple[str, ...] = ()):
        u = _new(_OpenUnit)
        u.inputs = inputs
        u.motion = motion
        u.outputs = outputs
        u.input_moving = input_moving
        u.output_moving = output_moving
        u.times = times
        u.source = source
        u.motion_id = motion_id
        u.input_marks = input_marks
        u.output_marks = output_marks
        u.__class__ = cls
        return u

    def __setattr__(self, name, value):
        raise AttributeError("FunctionalUnit is immutable")

    def __delattr__(self, name):
        raise AttributeError("FunctionalUnit is immutable")

    def __reduce__(self):
        return FunctionalUnit, tuple(getattr(self, name) for name in _UNIT_FIELDS)

    @property
    def key(self) -> tuple:
        return (self.motion, tuple(sorted({o.key for o in self.inputs})),
                tuple(sorted({o.key for o in self.outputs})))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FunctionalUnit) and self.key == other.key

    def __hash__(self) -> int:
        return hash(self.key)

    def __repr__(self) -> str:
        return f"FunctionalUnit({self.motion!r}: {len(self.inputs)} inputs -> {len(self.outputs)} outputs)"

    @property
    def motion_name(self) -> str:
        """The motion without the ``*`` that marks folded additions (``pour*`` -> ``pour``)."""
        return self.motion.rstrip("*").strip()

    @property
    def loop_objects(self) -> tuple[ObjectNode, ...]:
        """Objects (other than bare tools) that the unit takes and gives back unchanged."""
        outs = set(self.outputs)
        return tuple(o for o in self.inputs if o in outs and not o.is_bare)

    def with_identity(self, identity: str) -> "FunctionalUnit":
        """The unit with every object compared under ``identity``."""
        if all(o.identity == identity for o in (*self.inputs, *self.outputs)):
            return self
        return FunctionalUnit(tuple(o.with_identity(identity) for o in self.inputs), self.motion,
                              tuple(o.with_identity(identity) for o in self.outputs), self.input_moving,
                              self.output_moving, self.times, self.source, self.motion_id,
                              self.input_marks, self.output_marks)

    def describe(self) -> str:
        ins = ", ".join(o.describe() for o in self.inputs)
        outs = ", ".join(o.describe() for o in self.outputs)
        return f"{self.motion}: {ins} -> {outs}"

