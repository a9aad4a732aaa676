"""The one judge of "can this task tree run", on the simulator of :mod:`foon_opt.planning.plans`.

Every tree any retriever returns (:func:`judge`, on the FOON's integer ids) and every tree
file read from another program (:func:`validate`, on its objects) is simulated by the same
:func:`~foon_opt.planning.plans.run` under the same :class:`~foon_opt.semantics.Rules`
before it is reported as valid.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from enum import Enum

from .errors import closest
from .foon import Foon
from .io.textlines import no_gc
from .model import FunctionalUnit, ObjectNode
from .planning.graphs import find_cycle
from .planning.plans import run
from .semantics import Rules, Semantics


class IssueKind(str, Enum):
    """Why a tree cannot run (``NO_OP`` and ``REPEATED`` are remarks, not problems)."""

    MISSING = "missing"                     # neither in the kitchen nor made by another unit of the tree
    NEEDS_OWN_OUTPUT = "needs_own_output"   # only the unit itself makes what it needs
    CYCLE = "cycle"                         # units wait on each other
    GOAL_NOT_MADE = "goal_not_made"
    NO_OP = "no_op"                         # gives back exactly its inputs
    REPEATED = "repeated"                   # the tree lists the same unit again (it runs twice)
    NOT_IN_FOON = "not_in_foon"             # a unit the FOON judged against does not have

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True)
class Issue:
    """Why a tree cannot run (or a remark about it)."""

    kind: IssueKind
    message: str
    units: tuple[int, ...] = ()
    objects: tuple[ObjectNode, ...] = ()

    def to_dict(self) -> dict:
        return {"kind": self.kind.value, "message": self.message, "units": list(self.units),
                "objects": [o.to_dict() for o in self.objects]}


@dataclass
class ValidationReport:
    semantics: Semantics
    valid: bool
    n_units: int
    order: list[int] | None          # indices into the tree's units, an execution order
    file_order_ok: bool
    goal_made: bool
    problems: list[Issue] = field(default_factory=list)
    remarks: list[Issue] = field(default_factory=list)

    @property
    def reason(self) -> str:
        return self.problems[0].message if self.problems else ""

    def __repr__(self) -> str:
        return (f"<ValidationReport {self.semantics.value}: "
                + ("runs" if self.valid else f"cannot run: {self.reason[:100]}") + ">")

    def to_dict(self) -> dict:
        return {"semantics": self.semantics.value, "valid": self.valid, "n_units": self.n_units,
                "order": self.order, "file_order_ok": self.file_order_ok, "goal_made": self.goal_made,
                "problems": [p.to_dict() for p in self.problems],
                "remarks": [r.to_dict() for r in self.remarks]}


def judge(units: Sequence[FunctionalUnit], needs: Sequence[Sequence[int]], outputs: Sequence[Sequence[int]],
          initial: Sequence[bool], goal: int, obj: Callable[[int], ObjectNode],
          semantics: Semantics, no_op: Sequence[bool] | None = None) -> ValidationReport:
    """Simulate a tree given on object ids: ``needs[i]``/``outputs[i]`` are the ids unit ``i``
    of the tree needs and makes, ``initial[o]`` says object ``o`` is at hand, ``obj(o)`` is
    the object (for messages); ``no_op[i]``, when given, says unit ``i`` gives back exactly its
    inputs (else the units' objects are compared). Objects at hand may be left out of
    ``needs`` and ``outputs``: the verdict is the same. The report's unit numbers are
    positions in ``units``.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> a, b = O.make("a"), O.make("b", ["cut"])
    >>> rep = judge([U((a,), "cut", (b,))], [[0]], [[1]], [True, False], 1, [a, b].__getitem__, Semantics.STRICT)
    >>> rep.valid, rep.order, rep.file_order_ok
    (True, [0], True)
    """
    n = len(units)
    positions = range(n)
    # a unit gives back exactly its inputs only if its first output is one of them: that test
    # (one comparison) spares building two sets of objects for nearly every unit
    same = [u.outputs[0] in u.inputs and set(u.inputs) == set(u.outputs) if u.outputs else not u.inputs
            for u in units] if no_op is None else no_op
    remarks = [Issue(IssueKind.NO_OP, f"unit {i + 1} ({units[i].motion}) gives back exactly its inputs: it changes "
                     "nothing", (i,)) for i in positions if same[i]] if True in same else []
    # a file may list a unit twice (a peer's macaroni tree does): it is scored as written, and said
    listed = first_listings(units, outputs)
    for i in positions:
        j = listed[i]
        if j != i:
            remarks.append(Issue(IssueKind.REPEATED, f"unit {i + 1} ({units[i].motion}) repeats unit {j + 1}"
                                 + _REPEAT_TAIL, (j, i)))
    # The lowest position that can run goes first, so the file's own order runs exactly when
    # that order is 0, 1, ..., n-1 (by induction: unit i is then the lowest that can run). A
    # retriever's tree comes in an execution order: the plain pass in file order (no heap, no
    # waiting lists) then already is that run.
    order, made = run(initial, needs, outputs, positions, in_order=True)
    if len(order) < n:
        order, made = run(initial, needs, outputs, positions)
    goal_made = bool(initial[goal]) or goal in made
    file_ok = goal_made and order == list(positions)
    if goal_made and len(order) == n:         # every unit ran: nothing to explain
        return ValidationReport(semantics, True, n, order, file_ok, True, [], remarks)

    def ready(o: int) -> bool:
        return bool(initial[o]) or o in made

    done = set(order)
    pending = [i for i in positions if i not in done]
    problems: list[Issue] = []
    if pending:
        made_by: dict[int, list[int]] = {}
        for i in pending:
            for o in outputs[i]:
                made_by.setdefault(o, []).append(i)
        waits: dict[int, list[int]] = {}
        first_pending: dict[int, int] = {}
        for i in pending:
            # a listing of a unit again fails as its first pending listing does: it waits as that
            # one does, but its problems are said once, at the first (the remarks name the
            # repeats). Not the first listing: equal units may need other inputs (the official
            # identity compares a set of relation lines, a paired utensil reads the last [x]),
            # so that one may have run
            copy = first_pending.setdefault(listed[i], i) != i
            for o in dict.fromkeys(needs[i]):
                if ready(o):
                    continue
                makers = made_by.get(o, [])
                # a listing of the same unit again is no other maker: it waits as this one does
                others = [j for j in makers if listed[j] != listed[i]]
                if others:                  # (the common case on a long cycle: no message to write)
                    waits.setdefault(i, []).extend(others)
                    continue
                if copy:
                    continue
                what = f"unit {i + 1} ({units[i].motion}) needs {obj(o).describe()}, which "
                if not makers:
                    problems.append(Issue(IssueKind.MISSING, what + "is neither in the kitchen nor made by "
                                          "another unit of the tree", (i,), (obj(o),)))
                else:
                    # (a tool it takes and gives back, course-2021-09's knife, reads so too)
                    again = [str(j + 1) for j in makers if j != i]
                    as_ = f"unit {again[0]}" if len(again) == 1 else "units " + ", ".join(again)
                    problems.append(Issue(IssueKind.NEEDS_OWN_OUTPUT, what + "the kitchen lacks and only this unit "
                                          "makes" + (f" (the tree lists it again as {as_})"
                                                     if again else ""), (i,), (obj(o),)))
        # a cycle is its own reason, also beside a missing item or a unit that needs its own output
        cycle = find_cycle(waits)
        if cycle:
            names = " -> ".join(f"{c + 1} ({units[c].motion})" for c in cycle + cycle[:1])
            problems.append(Issue(IssueKind.CYCLE, "units wait on each other in a cycle (each needs an object "
                                  f"that the next one makes): {names}", tuple(cycle)))
    if not goal_made:
        problems.append(Issue(IssueKind.GOAL_NOT_MADE, f"the goal {obj(goal).describe()} is never made"
                              + (" (blocked by the problems above)" if problems else ""), (), (obj(goal),)))
    problems.sort(key=lambda p: (p.kind is IssueKind.GOAL_NOT_MADE, p.units[:1] or (n,)))
    valid = goal_made and not pending
    return ValidationReport(semantics, valid, n, order if valid else None, file_ok, goal_made, problems, remarks)


def first_listings(units: Sequence[FunctionalUnit], outputs: Sequence[Sequence[int]]) -> list[int]:
    """Per position of a tree, the first position that lists the same unit (itself when none
    does). Units are sorted into buckets by their motion and lowest output id (what equal units
    share), and compared as units only within a bucket of two or more: hashing a unit sorts its
    objects' keys, which on a 100k-unit chain had doubled the validator's time.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> a, b = O.make("a"), O.make("b", ["cut"])
    >>> cut, chop = U((a,), "cut", (b,)), U((a,), "chop", (b,))
    >>> first_listings([cut, chop, U((a,), "cut", (b,))], [[1], [1], [1]])
    [0, 1, 0]
    """
    listed = list(range(len(units)))
    keys = [(u.motion, min(out) if out else -1) for u, out in zip(units, outputs)]
    if len(set(keys)) == len(keys):         # the common case: no two units share a bucket
        return listed
    buckets: dict[tuple, int | dict[FunctionalUnit, int]] = {}
    for i, key in enumerate(keys):
        seen = buckets.setdefault(key, i)
        if seen == i:
            continue
        if not isinstance(seen, dict):
            seen = buckets[key] = {units[seen]: seen}
        listed[i] = seen.setdefault(units[i], i)
    return listed


def judge_tree(tree: Sequence[int], units: Sequence[FunctionalUnit], needs: Sequence[Sequence[int]],
               outputs: Sequence[Sequence[int]], initial: Sequence[bool], goal: int,
               obj: Callable[[int], ObjectNode], semantics: Semantics,
               no_op: Sequence[bool] | None = None) -> ValidationReport:
    """:func:`judge` for a tree given as unit ids ``tree`` into tables of a whole FOON: ``units``,
    ``needs``, ``outputs`` and ``no_op`` are indexed by the FOON's unit ids (no per-tree copies).
    The report's unit numbers are positions in ``tree``, as :func:`judge` gives them.

    The tree is simulated in its own order first; only when that does not run are the tree's
    rows copied out and handed to :func:`judge`, which looks for another order and explains.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> a, b, c = O.make("a"), O.make("b", ["cut"]), O.make("c", ["cooked"])
    >>> units = [U((b,), "cook", (c,)), U((a,), "cut", (b,))]
    >>> judge_tree([1, 0], units, [[1], [0]], [[2], [1]], [True, False, False], 2, [a, b, c].__getitem__,
    ...            Semantics.STRICT).order
    [0, 1]
    >>> judge_tree([0, 1], units, [[1], [0]], [[2], [1]], [True, False, False], 2, [a, b, c].__getitem__,
    ...            Semantics.STRICT).order
    [1, 0]
    """
    n = len(tree)
    # a repeated id runs again where it recurs, as judge() runs each position (and judge remarks on it)
    fired, made = run(initial, needs, outputs, tree, in_order=True, once=False)
    if len(fired) == n and (initial[goal] or goal in made) and len(set(tree)) == n:
        if no_op is not None and True not in map(no_op.__getitem__, tree):
            return ValidationReport(semantics, True, n, list(range(n)), True, True, [], [])
    return judge([units[u] for u in tree], [needs[u] for u in tree], [outputs[u] for u in tree], initial,
                 goal, obj, semantics, None if no_op is None else [no_op[u] for u in tree])


_REPEAT_TAIL = ": the tree lists it again, and counts each listing"


def repeats_note(remarks: Sequence[Issue]) -> str:
    """One note for the units that ``remarks`` (a report's) say the tree lists again; empty if none.

    >>> from foon_opt.model import FunctionalUnit as U, ObjectNode as O
    >>> a, b, c = O.make("a"), O.make("b", ["cut"]), O.make("c", ["cut"])
    >>> cut, chop = U((a,), "cut", (b,)), U((a,), "chop", (c,))
    >>> repeats_note(validate([cut, chop, cut], [a], c, Semantics.COURSE).remarks)
    'unit 3 (cut) repeats unit 1: the tree lists it again, and counts each listing'
    >>> repeats_note(validate([cut, chop, cut, chop], [a], c, Semantics.COURSE).remarks)
    'the tree repeats 2 listings, and counts each: unit 3 (cut) repeats unit 1, unit 4 (chop) repeats unit 2'
    """
    repeats = [r.message for r in remarks if r.kind is IssueKind.REPEATED]
    if len(repeats) < 2:
        return "".join(repeats)
    # each message is "unit I (motion) repeats unit J" and the tail this module gave it
    # (a count of listings, not of units: one unit may be listed three times)
    return (f"the tree repeats {len(repeats)} listings, and counts each: "
            + ", ".join(m.removesuffix(_REPEAT_TAIL) for m in repeats))


def _some(objects: Sequence[ObjectNode]) -> str:
    """The first object described, and how many more (a message names one, not a recipe)."""
    return objects[0].describe() + (f" and {len(objects) - 1} more" if len(objects) > 1 else "")


def _closest(foon: Foon, unit: FunctionalUnit) -> str:
    """How the FOON unit nearest to ``unit`` differs from it ("" when none shares an object):
    among the units that make one of its outputs (else take one of its inputs), the fewest
    objects and motion differing, ties to the lowest id. Only those few units are looked at."""
    ids, identity = foon.object_id, foon.identity
    ins = [o.with_identity(identity) for o in unit.inputs]
    outs = [o.with_identity(identity) for o in unit.outputs]
    near = sorted({k for o in outs if o in ids for k in foon.producers[ids[o]]}) or \
        sorted({k for o in ins if o in ids for k in foon.consumers[ids[o]]})
    if not near:
        return _strangers(foon, ins + outs)

    def cost(k: int) -> int:
        u = foon.units[k]
        return len(set(u.inputs) ^ set(ins)) + len(set(u.outputs) ^ set(outs)) + (u.motion != unit.motion)

    k = min(near, key=cost)             # min keeps the first (lowest id) of equal costs
    theirs = foon.units[k]
    said = [f"its motion is {theirs.motion!r}"] if theirs.motion != unit.motion else []
    for mine, them, verb in ((ins, theirs.inputs, "take"), (outs, theirs.outputs, "make")):
        have, want = set(mine), set(them)
        extra = [o for o in dict.fromkeys(them) if o not in have]
        lacks = [o for o in dict.fromkeys(mine) if o not in want]
        said += [f"it also {verb}s {_some(extra)}"] if extra else []
        said += [f"it does not {verb} {_some(lacks)}"] if lacks else []
    return f"; the closest is FOON unit #{k + 1} ({theirs.motion}): " + "; ".join(said)


def _strangers(foon: Foon, objects: list[ObjectNode]) -> str:
    """What to say of a unit no FOON unit is near (none makes its outputs or takes its inputs):
    its objects the FOON lacks, and the closest FOON label to the first whose label it lacks (a
    misspelt label, as sivaa-s's 'garlic press' for course-2021-10's 'garlic pres'); when it has
    every label, that the objects differ from the FOON's of the first label (no label to respell)."""
    lacking = [o for o in dict.fromkeys(objects) if o not in foon.object_id]
    said = "; no FOON unit makes its outputs or takes its inputs"
    if not lacking:
        return said
    said += f"; {_some(lacking)} {'is not an object' if len(lacking) == 1 else 'are not objects'} of the FOON"
    unknown = next((o.label for o in lacking if o.label not in foon.by_label), None)
    if unknown is None:
        first = lacking[0].label
        known = len(foon.by_label[first])
        return said + (f" (its {known} {first!r} objects differ in their states, relations or ingredients)"
                       if known > 1 else f" (its one {first!r} object differs in its states, relations or "
                                         "ingredients)")
    close = [c for c in closest(unknown, foon.by_label, n=2) if c != unknown]
    return said + (f" (the closest label to {unknown!r}: {close[0]!r})" if close else "")


def foreign_units(units: Sequence[FunctionalUnit], foon: Foon) -> list[Issue]:
    """A problem for each of ``units`` that is not a unit of ``foon`` (:meth:`Foon.unit_id`),
    with the closest FOON unit and how it differs: such a tree is no task tree of that FOON.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> a, b = O.make("a"), O.make("b", ["cut"])
    >>> [p.message for p in foreign_units([U((a,), "chop", (b,))], Foon.from_units([U((a,), "cut", (b,))]))]
    ["unit 1 (chop) is not a unit of the FOON (no unit has its motion, inputs and outputs); the closest is \
FOON unit #1 (cut): its motion is 'cut'"]
    """
    unit_id, first = foon.unit_id, {}
    # a unit listed again is said once, at its first listing (the remarks name the repeats)
    return [Issue(IssueKind.NOT_IN_FOON, f"unit {i + 1} ({u.motion}) is not a unit of the FOON (no unit has its "
                  "motion, inputs and outputs)" + _closest(foon, u), (i,))
            for i, u in enumerate(units) if first.setdefault(u, i) == i and unit_id(u) is None]


def validate(units: Sequence[FunctionalUnit], kitchen: Iterable[ObjectNode], goal: ObjectNode,
             semantics: Semantics | str = Semantics.STRICT,
             utensils: frozenset[str] = frozenset(), foon: Foon | None = None) -> ValidationReport:
    """Simulate ``units`` from ``kitchen`` and say whether they make ``goal``.

    Returns an execution order (the file's own order when it works), or every reason the
    tree cannot run: an input that is neither in the kitchen nor made by another unit, a
    cycle of units waiting on each other, a unit that waits on its own output, or a goal
    that is never made. A unit's own output never satisfies its own input. Objects are
    compared under the identity rule of the tree's objects. With ``foon`` (one that holds
    units: an empty FOON, none read, checks nothing), a unit that is not one of its units is
    a problem too (:func:`foreign_units`): the tree is then no task tree of that FOON, and
    not valid, whether or not it runs.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> k, q, g = O.make("k", ["raw"]), O.make("q", ["cut"]), O.make("g", ["done"])
    >>> validate([U((q,), "cook", (g,)), U((k,), "cut", (q,))], [k], g).order
    [1, 0]
    """
    rules = Rules(semantics, utensils)
    identity = next((o.identity for u in units for o in u.inputs), goal.identity)
    kitchen = {o.with_identity(identity) for o in kitchen}
    goal = goal.with_identity(identity)
    # The cycle collector is paused: the lists made here form no cycles, and on a large tree it
    # would walk every live object of the process several times (measured: 45 % of the time on a
    # 100k-unit chain). Objects are numbered by setdefault (one hash per occurrence).
    with no_gc():
        ids: dict[ObjectNode, int] = {}
        number = ids.setdefault
        every = rules.every_input_needed
        needs: list[list[int]] = []
        outputs: list[list[int]] = []
        need, out = needs.append, outputs.append
        for u in units:                     # each unit visited once (a cache miss on a shuffled tree)
            need([number(o, len(ids)) for o in (u.inputs if every else rules.needed_inputs(u))])
            out([number(o, len(ids)) for o in u.outputs])
        g = number(goal, len(ids))
        objects = list(ids)
        free = rules.is_free
        initial = list(map(free, objects))
        for o in kitchen:                   # the kitchen looked up in the tree, not each object in it
            i = ids.get(o)
            if i is not None:
                initial[i] = True
        # with every input needed, ids compare as the objects do: the no-op test on ints
        same = [outs[0] in ins and set(ins) == set(outs) if outs else not ins
                for ins, outs in zip(needs, outputs)] if every else None
        report = judge(units, needs, outputs, initial, g, objects.__getitem__, rules.semantics, same)
    foreign = foreign_units(units, foon) if foon is not None and foon.n_units else []
    if not foreign:
        return report
    # the simulation's own problems stay, after the units that make it no tree of this FOON
    return ValidationReport(report.semantics, False, report.n_units, None, False, report.goal_made,
                            foreign + report.problems, report.remarks)
