"""One result type for every retriever, and the step that validates it."""
from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field

from ..model import FunctionalUnit, ObjectNode
from ..planning.status import Status, judged
from ..semantics import Semantics
from ..timing import shown
from ..validate import ValidationReport, judge_tree
from ..wording import bulleted

__all__ = ["Result", "Status", "Validity", "finish", "result_text", "stood_in", "instead_text"]


class Validity(Mapping):
    """A tree's :class:`~foon_opt.validate.ValidationReport` per semantics (``"strict"``,
    ``"course"``), each judged the first time it is asked for."""

    def __init__(self, judge_under: Callable[[Semantics], ValidationReport]):
        self._judge = judge_under
        self._done: dict[Semantics, ValidationReport] = {}

    def __getitem__(self, key) -> ValidationReport:
        rep = self._done.get(key)          # a Semantics is also its own value's key (a str enum)
        if rep is None:
            s = key if key.__class__ is Semantics else Semantics.parse(key)
            rep = self._done.get(s)
            if rep is None:
                rep = self._done[s] = self._judge(s)
        return rep

    def __iter__(self) -> Iterator[str]:
        return iter(s.value for s in Semantics)

    def __len__(self) -> int:
        return len(Semantics)

    def __reduce__(self):                  # pickled as the judged reports
        return dict, (dict(self.items()),)

    def __repr__(self) -> str:
        return "{" + ", ".join(f"{s.value!r}: {'judged' if s in self._done else 'not judged yet'}"
                               for s in Semantics) + "}"


@dataclass(repr=False)
class Result:
    """What a retrieval returned: the status, the tree in an execution order and its scores.

    Without a tree (``status.has_tree`` false) ``n_units``, ``reliability`` and ``total_inputs``
    are None, as :meth:`to_dict` and the tables give them: 0 units and reliability 1 would
    read as the empty tree of a goal already in the kitchen.
    """

    method: str
    goal: ObjectNode
    status: Status
    unit_ids: list[int] = field(default_factory=list)   # ids in the FOON, execution order if one exists
    units: list[FunctionalUnit] = field(default_factory=list)
    reliability: float | None = 1.0        # None without a tree (a property below)
    total_inputs: int | None = 0
    seconds: float = 0.0
    semantics: Semantics = Semantics.COURSE
    validity: Mapping[str, ValidationReport] = field(default_factory=dict)
    stats: dict = field(default_factory=dict)
    blockers: list[ObjectNode] = field(default_factory=list)
    message: str = ""
    timings: dict = field(default_factory=dict)      # seconds per phase; kept out of stats so stats are deterministic

    @property
    def n_units(self) -> int | None:
        """Units in the tree; None without a tree."""
        return len(self.unit_ids) if self.status.has_tree else None

    @property
    def valid(self) -> bool:
        """Runs under the semantics the search used (the validator's verdict)."""
        rep = self.validity.get(self.semantics.value)
        return bool(rep and rep.valid)

    def __repr__(self) -> str:
        goal = self.goal.label if len(self.goal.label) <= 40 else self.goal.label[:37] + "..."
        tree = f", {self.n_units} units, reliability {self.reliability:.3g}" if self.status.has_tree else ""
        return f"<Result {self.method} {goal!r}: {self.status.value}{tree}>"

    def __str__(self) -> str:
        return result_text(self)

    def to_dict(self) -> dict:
        # no tree: no size or reliability (null), as the tables show "-" (the properties give None);
        # "identity": the rule the objects' "container" follows (ObjectNode.to_dict)
        return {
            "method": self.method, "goal": self.goal.to_dict(), "status": self.status.value,
            "semantics": self.semantics.value, "identity": self.goal.identity, "n_units": self.n_units,
            "reliability": self.reliability, "total_inputs": self.total_inputs,
            "seconds": self.seconds, "timings": self.timings, "unit_ids": self.unit_ids,
            "units": [{"motion": u.motion, "inputs": [o.to_dict() for o in u.inputs],
                       "outputs": [o.to_dict() for o in u.outputs]} for u in self.units],
            "validity": {k: v.to_dict() for k, v in self.validity.items()},
            "stats": self.stats, "blockers": [b.to_dict() for b in self.blockers], "message": self.message,
        }


def _tree_only(name: str) -> property:
    """A score that is None while the status has no tree; the value set is kept as it is (a
    status set later to one with a tree shows it)."""
    key = "_" + name

    def get(self):
        return getattr(self, key) if self.status.has_tree else None

    def put(self, value) -> None:
        setattr(self, key, value)

    return property(get, put, doc=f"The tree's {name.replace('_', ' ')}; None without a tree.")


# After the dataclass is made: __init__ assigns through the properties, fields() still lists them.
Result.reliability = _tree_only("reliability")
Result.total_inputs = _tree_only("total_inputs")


def finish(ctx, method: str, goal_id: int, status: Status, unit_ids: list[int], seconds: float,
           stats: dict | None = None, blockers: list[int] = (), message: str = "") -> Result:
    """Judge ``unit_ids`` by the validator (on the FOON's ids, under the context's semantics
    now and the other one when asked) and put them in an execution order.

    The retrievers hand their trees over in an execution order, so that the validator's plain
    pass in the tree's order is the whole simulation; the validator does not rely on it (it
    looks for an order itself when that pass stops), and the tree is reordered to what it found.
    """
    foon = ctx.foon
    unit_ids = list(unit_ids)
    semantics = ctx.semantics

    def judge_under(s: Semantics) -> ValidationReport:
        c = ctx if s is semantics else ctx.under(s)
        return judge_tree(unit_ids, foon.units, c.missing_needs, c.new_outputs, c.available_list, goal_id,
                          foon.objects.__getitem__, s, foon.no_ops)

    validity = Validity(judge_under)
    rep = validity[semantics]
    was, status = status, judged(status, rep.valid)
    if status is Status.CANNOT_RUN and was is not status:
        # the reason is the validator's (text: the valid lines; JSON and the API: validity)
        message += ("; " if message else "") + (f"the tree cannot run under {semantics.value} (the validator "
                                                 "says why): --method ilp finds one that runs, or proves that "
                                                 "none exists")
    units = list(map(foon.units.__getitem__, unit_ids))
    if not rep.file_order_ok and unit_ids:
        order = rep.order
        if order is None:
            order = validity[next(s for s in Semantics if s is not semantics)].order
        if order is not None and order != sorted(order):
            unit_ids = [unit_ids[i] for i in order]
            units = [units[i] for i in order]
    reliability = math.prod(map(ctx.rates.__getitem__, unit_ids)) if unit_ids else 1.0
    return Result(method, foon.objects[goal_id], status, unit_ids, units, reliability,
                  sum(map(ctx.input_counts.__getitem__, unit_ids)), seconds, semantics, validity,
                  {k: v for k, v in stats.items() if v is not None and v != ""} if stats else {},
                  list(map(foon.objects.__getitem__, blockers)) if blockers else [], message)


def stood_in(units: Sequence[FunctionalUnit], stand_ins: Mapping[ObjectNode, ObjectNode]) -> list[list[ObjectNode]]:
    """Per unit of a tree in execution order, its inputs a stand-in replaces: the keys of
    ``stand_ins`` (missing object -> what stands in) that no earlier unit made.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> oil, veg = O.make("olive oil", container="bottle"), O.make("vegetable oil", container="bottle")
    >>> pan = O.make("pan")
    >>> hot = O.make("pan", ingredients=["olive oil"])
    >>> stood_in([U((oil, pan), "pour", (hot, oil)), U((oil, hot), "pour", (hot,))], {oil: veg})
    [[ObjectNode('olive oil (in [bottle])')], []]
    """
    made: set[ObjectNode] = set()
    out = []
    for u in units:
        out.append([o for o in dict.fromkeys(u.inputs) if o in stand_ins and o not in made])
        made.update(u.outputs)
    return out


def instead_text(missing: ObjectNode, have: ObjectNode) -> str:
    """How a report names an input a stand-in replaces: the stand-in first, the FOON's object after."""
    return f"{have.describe()} (instead of {missing.describe()})"


def result_text(res: Result, recipe=None, stand_ins: Mapping[ObjectNode, ObjectNode] | None = None) -> str:
    """The report ``foon-opt retrieve`` prints (and ``print(result)`` shows); with ``recipe``
    (a :class:`~foon_opt.present.steps.Recipe`) the steps are sentences a person can follow.

    ``stand_ins`` (missing object -> the kitchen object standing in for it) names the stand-in
    in every unit that consumes one, so that no listed step asks for what the kitchen lacks."""
    lines = [f"method    {res.method} ({res.semantics.value} semantics)",
             f"goal      {res.goal.describe()}",
             f"status    {res.status.value}: {res.message}"]
    if res.status.has_tree:
        lines.append(f"units     {res.n_units}   reliability {res.reliability:.6g}   total inputs {res.total_inputs}"
                     + (f"   search {res.seconds * 1e3:.3f} ms" if shown() else ""))
        for name, rep in res.validity.items():
            lines.append(f"valid     {name:<7} " + ("yes" if rep.valid else f"NO: {rep.reason}"))
        lines.append("")
        if recipe is not None:
            lines += recipe.lines()
        elif not res.units:
            lines.append("  the goal is already in the kitchen: nothing to do")
        swapped = stood_in(res.units, stand_ins or {}) if recipe is None else ()
        for step, (u, here) in enumerate(zip(res.units, swapped), 1):
            ins = ", ".join(instead_text(o, stand_ins[o]) if o in here else o.describe() for o in u.inputs)
            outs = ", ".join(o.describe() for o in u.outputs)
            lines.append(f"  {step:>3}. {u.motion}: {ins} -> {outs}")
    elif res.blockers:
        lines += blocking_lines(res.blockers)
    stats = ", ".join(f"{k} {v:.6g}" if isinstance(v, float) else f"{k} {v}" for k, v in res.stats.items())
    if stats:
        lines.append(f"search    {stats}")
    return "\n".join(lines)


#: How many blocking objects a report names; the JSON result has them all.
BLOCKERS_SHOWN = 20


def blocking_lines(blockers: Sequence[ObjectNode]) -> list[str]:
    """A report's ``blocking objects:`` lines, the first :data:`BLOCKERS_SHOWN` of them."""
    if not blockers:
        return []
    return ["blocking objects:"] + bulleted([b.describe() for b in blockers], BLOCKERS_SHOWN,
                                            rest="--json lists them all; foon-opt explain finds the fewest to buy")
