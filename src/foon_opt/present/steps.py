"""A task tree as a numbered recipe a person can follow.

Each functional unit becomes one sentence, derived from the unit itself: the motion verb,
the object it moves (an input whose container changes, or ingredients that pass from one
container to another), ``from X`` (where it was) and ``into Y``/``onto Y`` (where it ends
up), the tools it uses; when nothing moves, the first input that is not a utensil. A unit
that gives no handle falls back to ``motion: inputs -> outputs``.

A step that consumes an object a kitchen object stands in for (``retrieve --substitutes``)
names the stand-in: ``vegetable oil (instead of olive oil)`` where the sentence names the
words the two differ in, else a closing ``using X instead of Y``.

>>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
>>> cup, pot = O.make("measuring cup", ingredients=["water"]), O.make("pot", ["empty"])
>>> phrase(U((cup, pot), "pour", (O.make("pot", ingredients=["water"]), O.make("measuring cup", ["empty"]))))
'pour water from measuring cup into pot'
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from ..identity import INGREDIENTS, RELATION
from ..model import FunctionalUnit, ObjectNode
from ..retrieval.order import recipe_order
from ..retrieval.result import stood_in
from ..semantics import Rules, Semantics
from ..validate import validate
from ..wording import counted

# Destinations one puts things *onto* rather than *into* (matched on the label's last word).
_SURFACES = {"board", "plate", "saucer", "stove", "table", "counter", "countertop", "tray", "sheet", "rack",
             "burner", "griddle", "surface", "grill", "platter", "tortilla", "bread", "toast", "slice", "lid",
             "paper", "foil", "wrap", "mat", "skewer", "bun", "cracker", "stand"}


def _onto(label: str) -> bool:
    return label.split()[-1] in _SURFACES if label else False


def _join(words: Sequence[str]) -> str:
    words = list(dict.fromkeys(words))
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def _counterpart(o: ObjectNode, outputs: Sequence[ObjectNode]) -> ObjectNode | None:
    """The output that is ``o`` after the unit: same label, preferably same container."""
    same = [p for p in outputs if p.label == o.label]
    if not same:
        return None
    return next((p for p in same if p.container == o.container), same[0])


def _moves(unit: FunctionalUnit, utensils: frozenset[str] = frozenset()) -> list[tuple[str, str | None, str | None]]:
    """(what, from, to) for everything the unit carries from one place to another."""
    ins, outs = unit.inputs, unit.outputs
    before = set(ins)
    moves: list[tuple[str, str | None, str | None]] = []
    # 1. an input object whose container changes (a new output with its label elsewhere)
    for o in ins:
        if o.is_bare:
            continue
        for p in outs:
            if p.label == o.label and p.container != o.container and p not in before \
                    and not any(q.label == o.label and q.container == p.container for q in ins):
                moves.append((o.label, o.container, p.container))
                break
    if moves:
        return sorted(moves, key=lambda m: m[0] in utensils)      # food before utensils, else stable
    # ingredients each container loses and gains
    lost: list[tuple[str, str]] = []
    gained: dict[str, list[str]] = {}
    for o in ins:
        after = _counterpart(o, outs)
        if after is None:
            continue
        lost += [(x, o.label) for x in o.ingredients if x not in after.ingredients]
        new = [x for x in after.ingredients if x not in o.ingredients]
        if new:
            gained[o.label] = new
    # 2. an input object that ends up as an ingredient of a container (sprinkle salt, pour egg mixture)
    for o in ins:
        if o.is_bare or o.label in gained:
            continue
        for d, new in gained.items():
            if d == o.container:
                continue
            if o.label in new:
                moves.append((o.label, o.container, d))
            elif _counterpart(o, outs) is None and set(o.ingredients) & set(new):
                moves.append((o.label, o.container, d))     # used up, its contents poured into d
            else:
                continue
            break
    if moves:
        return sorted(moves, key=lambda m: m[0] not in gained.get(m[2], ()))   # named ingredients first
    # 3. ingredients that leave one container and arrive in another
    dests = [d for d in gained if any(src != d for _, src in lost)]
    if lost and dests:
        return [(x, src, dests[0]) for x, src in lost if src != dests[0]]
    return []


def _things(what: list[str], where: str | None) -> str:
    """``a``, ``a and b``, or ``the contents of X`` for long lists."""
    if len(what) > 3 and where:
        return f"the contents of {where}"
    return _join(what)


def _changed_words(missing: ObjectNode, have: ObjectNode) -> list[tuple[str, str]]:
    """(word, stand-in's word) for the label, container and ingredients the two objects differ
    in; empty unless they differ in those words alone (same states: a swapped word, as a label
    rule makes, not a different object)."""
    if len(missing.lines) != len(have.lines):
        return []
    pairs = [(missing.label, have.label)]
    for a, b in zip(missing.lines, have.lines):
        if a.kind != b.kind or a.word != b.word:
            return []
        if a.kind == RELATION:
            pairs.append((a.value, b.value))
        elif a.kind == INGREDIENTS:
            if len(a.value) != len(b.value):
                return []
            pairs += [(x.strip(), y.strip()) for x, y in zip(a.value, b.value)]
        elif a != b:
            return []
    return [(x, y) for x, y in pairs if x != y]


class _Names:
    """How one step names things: a word a stand-in changes is said as ``new (instead of old)``."""

    def __init__(self, unit: FunctionalUnit, stand_ins: Sequence[tuple[ObjectNode, ObjectNode]]):
        self.pairs = list(stand_ins)
        replaced = {m for m, _ in self.pairs}
        # A word that also names an input the kitchen really has (not one stood in for, nor the
        # container holding it) is about that input: renaming it would misname the real thing.
        holders = {(m.container, m.label) for m in replaced}
        real = {o.label for o in unit.inputs if o not in replaced
                and not (len(o.ingredients) == 1 and (o.label, o.ingredients[0]) in holders)}
        self.words: dict[str, str] = {}
        self.of: list[list[str]] = []
        for missing, have in self.pairs:
            mine = []
            for old, new in _changed_words(missing, have):
                if old in real or self.words.get(old, new) != new:
                    continue
                self.words[old] = new
                mine.append(old)
            self.of.append(mine)

    def label(self, word: str | None) -> str | None:
        """The word that applies (the stand-in's), for choosing ``into`` or ``onto``."""
        return self.words.get(word, word) if word else word

    def say(self, word: str | None) -> str | None:
        if not word or word not in self.words:
            return word
        return f"{self.words[word]} (instead of {word})"

    def finish(self, text: str) -> str:
        """``text``, with a closing ``using X instead of Y`` for every stand-in it does not name."""
        unnamed = [f"{h.describe()} instead of {m.describe()}" for (m, h), mine in zip(self.pairs, self.of)
                   if not any(f"(instead of {w})" in text for w in mine)]
        return text + (f", using {_join(unnamed)}" if unnamed else "")


def phrase(unit: FunctionalUnit, utensils: frozenset[str] = frozenset(),
           stand_ins: Sequence[tuple[ObjectNode, ObjectNode]] = ()) -> str:
    """One imperative sentence for a unit (without the success rate).

    ``stand_ins`` are (input of the unit, the kitchen object standing in for it): the sentence
    names the stand-in instead.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> oil, pan = O.make("olive oil", container="bottle"), O.make("pan", ["empty"])
    >>> pour = U((oil, pan), "pour", (O.make("olive oil", container="pan"), O.make("pan", ingredients=["olive oil"])))
    >>> phrase(pour, stand_ins=[(oil, O.make("vegetable oil", container="bottle"))])
    'pour vegetable oil (instead of olive oil) from bottle into pan'
    >>> phrase(pour, stand_ins=[(oil, O.make("olive oil", ["liquid"], container="jar"))])
    'pour olive oil from bottle into pan, using olive oil (liquid; in [jar]) instead of olive oil (in [bottle])'
    """
    names = _Names(unit, stand_ins)
    return names.finish(_sentence(unit, utensils, names))


def _sentence(unit: FunctionalUnit, utensils: frozenset[str], names: _Names) -> str:
    say = names.say
    verb = unit.motion_name
    moves = _moves(unit, utensils)
    if moves:
        src, dst = moves[0][1], moves[0][2]
        what = list(dict.fromkeys(m[0] for m in moves if (m[1], m[2]) == (src, dst)))
        text = f"{verb} {_things([say(w) for w in what], say(src))}"
        if src:
            text += f" from {say(src)}"
        if dst:
            text += f" {'onto' if _onto(names.label(dst)) else 'into'} {say(dst)}"
        named = set(what) | {src, dst}
    else:
        unchanged = set(unit.inputs) & set(unit.outputs)
        subject = next((o for o in unit.inputs if not o.is_bare and o.label not in utensils), None)
        if subject is not None:
            group = [o.label for o in unit.inputs if not o.is_bare and o.label not in utensils
                     and o.container == subject.container]
            what, where = (group, subject.container) if subject.container else ([subject.label], None)
        else:
            subject = next((o for o in unit.inputs if not o.is_bare and o not in unchanged), None)
            if subject is None:
                return unit.describe()
            what, where = (list(subject.ingredients), subject.label) if subject.ingredients else ([subject.label], None)
        text = f"{verb} {_things([say(w) for w in dict.fromkeys(what)], say(where))}"
        if where and not text.endswith(say(where)):
            text += f" {'on' if _onto(names.label(where)) else 'in'} {say(where)}"
        named = {subject.label, subject.container, *what}
    tools = [o.label for o in unit.inputs
             if (o.is_bare or (o.label in utensils and not o.ingredients)) and o.label not in named]
    if tools:
        text += f" with {_join([say(t) for t in tools])}"
    return text


@dataclass
class Recipe:
    """A tree as steps: what to take from the kitchen, then one sentence per unit."""

    goal: ObjectNode | None
    semantics: Semantics
    kitchen_items: list[ObjectNode] = field(default_factory=list)   # needed, taken from the kitchen
    tools: list[ObjectNode] = field(default_factory=list)            # free under the course semantics
    missing: list[ObjectNode] = field(default_factory=list)          # needed, neither at hand nor made before
    steps: list[tuple[str, float | None]] = field(default_factory=list)
    reliability: float | None = None
    who: list[str] = field(default_factory=list)                     # per step: robot or human (when shared)
    unit_ids: list[int] = field(default_factory=list)                # per step: its FOON unit id (a retrieval's)
    stand_ins: dict[ObjectNode, ObjectNode] = field(default_factory=dict)   # missing object -> kitchen item for it
    replaced: list[list[ObjectNode]] = field(default_factory=list)   # per step: the inputs a stand-in replaces
    title: str = ""                                                  # instead of "To make <goal>" (a meal)

    def __repr__(self) -> str:
        goal = self.goal.label if self.goal is not None else "a tree"
        return (f"<Recipe for {goal[:60]!r}: {counted(len(self.steps), 'step')}, "
                f"{counted(len(self.kitchen_items), 'kitchen item')}>")

    def lines(self) -> list[str]:
        out = []
        if self.title or self.goal is not None:
            what = self.title or self.goal.describe()
            out.append(f"To make {what} ({counted(len(self.steps), 'step')}, {self.semantics.value} semantics)")
        if self.who:
            n = sum(w == "human" for w in self.who)
            out.append(f"Shared work: {counted(n, 'step')} by the human, {len(self.who) - n} by the robot")
        out.append("From the kitchen:" if self.kitchen_items else "From the kitchen: nothing")
        out += [f"  - {self.stand_ins[o].describe()} (standing in for {o.describe()})" if o in self.stand_ins
                else f"  - {o.describe()}" for o in self.kitchen_items]
        if self.tools:
            out.append("Tools taken as at hand (no state given): " + ", ".join(o.label for o in self.tools))
        if self.missing:
            out.append("MISSING (neither in the kitchen nor made by an earlier step):")
            out += [f"  - {o.describe()}" for o in self.missing]
        out.append("Steps:")
        if not self.steps:
            out.append("  nothing to do: the goal is already in the kitchen")
        width = len(str(len(self.steps)))
        for i, (text, rate) in enumerate(self.steps, 1):
            who = f"[{self.who[i - 1]}] " if self.who else ""
            out.append(f"  {i:>{width}}. {who}{text}" + (f"; success {rate:.2f}" if rate is not None else ""))
        if self.reliability is not None and self.steps:
            out.append(f"All steps succeed with probability {self.reliability:.3g}.")
        return out

    def text(self) -> str:
        return "\n".join(self.lines()) + "\n"

    def to_dict(self) -> dict:
        return {"goal": self.goal.to_dict() if self.goal else None, "semantics": self.semantics.value,
                "kitchen": [o.to_dict() for o in self.kitchen_items], "tools": [o.to_dict() for o in self.tools],
                "missing": [o.to_dict() for o in self.missing],
                "steps": [{"step": i, "text": t, "success": r, **({"who": self.who[i - 1]} if self.who else {}),
                           **({"unit_id": self.unit_ids[i - 1]} if self.unit_ids else {}),
                           **({"stand_ins": [{"uses": self.stand_ins[o].to_dict(), "for": o.to_dict()}
                                             for o in self.replaced[i - 1]]}
                              if self.replaced and self.replaced[i - 1] else {})}
                          for i, (t, r) in enumerate(self.steps, 1)],
                "stand_ins": [{"uses": k.to_dict(), "for": o.to_dict()} for o, k in self.stand_ins.items()],
                "reliability": self.reliability, **({"title": self.title} if self.title else {})}


def recipe(units: Sequence[FunctionalUnit], kitchen: Iterable[ObjectNode], goal: ObjectNode | None = None,
           semantics: Semantics | str = Semantics.COURSE, utensils: frozenset[str] = frozenset(),
           rates: Sequence[float] | None = None, stand_ins: Mapping[ObjectNode, ObjectNode] | None = None) -> Recipe:
    """The recipe of ``units`` taken in the given order (put them in an execution order first).

    ``rates`` gives each unit's success rate (same order); without it no rates are shown.
    ``stand_ins`` (missing object -> the kitchen object standing in for it; the missing objects
    belong to ``kitchen``) lists the stand-in among the kitchen items and names it in each step
    that consumes the missing object.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> egg, bowl = O.make("egg", ["raw"]), O.make("bowl", ["empty"])
    >>> r = recipe([U((egg, bowl), "crack", (O.make("bowl", ingredients=["egg"]),))], {egg, bowl}, rates=[0.3])
    >>> r.steps, [o.label for o in r.kitchen_items]
    ([('crack egg into bowl', 0.3)], ['egg', 'bowl'])
    """
    rules = Rules(semantics, utensils)
    semantics = rules.semantics
    kitchen = set(kitchen)
    made: set[ObjectNode] = set()
    seen: set[ObjectNode] = set()
    rec = Recipe(goal, semantics, stand_ins=dict(stand_ins or {}))
    if rec.stand_ins:
        rec.replaced = stood_in(units, rec.stand_ins)
    for i, u in enumerate(units):
        for o in rules.needed_inputs(u):
            if o in made or o in seen:
                continue
            seen.add(o)
            if o in kitchen:
                rec.kitchen_items.append(o)
            elif rules.is_free(o):
                rec.tools.append(o)
            else:
                rec.missing.append(o)
        made.update(u.outputs)
        here = [(o, rec.stand_ins[o]) for o in rec.replaced[i]] if rec.replaced else ()
        rec.steps.append((phrase(u, utensils, here), rates[i] if rates is not None else None))
    if rates is not None:
        p = 1.0
        for r in rates:
            p *= r
        rec.reliability = p
    return rec


def steps_order(res, ctx, kitchen) -> tuple[list[int], list[FunctionalUnit]]:
    """The result's unit ids and units in a cook's order (:func:`~foon_opt.retrieval.order.recipe_order`),
    when the validator runs them in that order from ``kitchen``; else as the result has them.

    A retrieval keeps the order its search gave (a recipe's order costs a second validation,
    more than judging the tree did); only a recipe, which a person follows, pays for it.
    """
    at_hand = ctx.available_list
    extra = [ctx.foon.object_id[o] for o in kitchen if o in ctx.foon.object_id and not at_hand[ctx.foon.object_id[o]]]
    if extra:                                 # a stand-in's missing object counts as on hand
        at_hand = list(at_hand)
        for o in extra:
            at_hand[o] = True
    steps = recipe_order(ctx.foon, res.unit_ids, ctx.missing_needs, at_hand)
    if steps is not None:
        units = [res.units[i] for i in steps]
        if validate(units, kitchen, res.goal, ctx.semantics, ctx.utensils).file_order_ok:
            return [res.unit_ids[i] for i in steps], units
    return list(res.unit_ids), list(res.units)


def result_recipe(res, ctx) -> Recipe:
    """The recipe of a retrieval :class:`~foon_opt.retrieval.result.Result` (its units are in execution order).

    A result whose steps are shared (an ``assignment``, see :mod:`foon_opt.analysis.assignment`)
    says who does each step, with that one's success rate; one with stand-ins (``used``
    substitutions) lists the kitchen object that stands in and names it in the steps; a meal
    (``goals``) names every dish."""
    used = getattr(res, "used", None) or []
    kitchen = set(ctx.kitchen) | {s.missing for s in used}
    ids, units = steps_order(res, ctx, kitchen)
    assignment = getattr(res, "assignment", None)
    if assignment:
        rates = [res.rates[u] for u in ids]
    else:
        rates = [ctx.rates[u] for u in ids]
    rec = recipe(units, kitchen, res.goal, ctx.semantics, ctx.utensils, rates,
                 {s.missing: s.have for s in used})
    rec.unit_ids = ids                        # the recipe's order may differ from the result's
    if assignment:
        rec.who = [assignment.get(u, "robot") for u in ids]
    goals = getattr(res, "goals", None) or []
    if len(goals) > 1:
        rec.title = _join([g.label for g in goals])
    return rec
