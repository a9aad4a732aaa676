r"""What the FOON text formats can hold: every name a writer puts in a text file must read back
the same, else the writer refuses before anything is written.

The text reader splits fields at TABs and lines at line ends, strips blanks around fields,
lower-cases labels and reads ``{a,b}`` as ingredients and ``[x]`` as a related object; so a
label with a control character, a TAB, surrounding blanks, capitals, a brace or a bracket
(an ingredient: a comma) cannot be written and read back. FOON JSON holds all of them.

>>> problem("egg\n#x", "label")
"holds the control character '\\n'"
>>> problem("under [cooking pan]", "state") is None          # as course-2021-10 spells it
True
"""
from __future__ import annotations

import re

from ..identity import INGREDIENTS, RELATION
from ..model import FunctionalUnit, ObjectNode
from .files import Unwritable

# What the text reader cannot give back: line breaks and other control characters (TAB splits
# fields), Unicode line and paragraph separators, and halves of surrogate pairs.
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\ud800-\udfff]")
_HEADER_CONTROL = re.compile("[\x00-\x08\x0a-\x1f\x7f-\x9f\u2028\u2029\ud800-\udfff]")
_BRACKETS = re.compile(r"[\[\]{}]")
_BRACES = re.compile(r"[{}]")


def problem(text: str, kind: str) -> str | None:
    """Why ``text`` cannot be written as a ``kind`` field of the text formats, or None.

    None means it reads back the same. Kinds: ``label`` (object labels, motions), ``related``
    (a related object: may be empty), ``state`` (a state word: balanced ``[..]`` as in
    course-2021-10's ``under [cooking pan]``), ``item`` (an ingredient), ``field`` (times,
    goal marks: any case).

    >>> problem("Egg", "label"), problem("egg,yolk", "item"), problem("egg", "label")
    ('has capitals, which the readers lower-case', "holds ',', which the text formats use to mark ingredient lists", None)
    """
    bad = _CONTROL.search(text)
    if bad is not None:
        return f"holds the control character {bad.group()!r}"
    if kind == "item":
        hit = re.search(r"[,{}\[\]]", text)
        if hit is not None:
            return f"holds {hit.group()!r}, which the text formats use to mark ingredient lists"
    elif not text:
        return None if kind == "related" else "is empty"      # "on []" occurs in foon-111
    elif text != text.strip():
        return "begins or ends with blanks, which the readers strip"
    elif kind in ("label", "related") and _BRACKETS.search(text):
        return f"holds {_BRACKETS.search(text).group()!r}, which the text formats use to mark relations and ingredients"
    elif kind == "state" and (_BRACES.search(text) or text.count("[") != text.count("]")):
        return "holds '{', '}' or an unbalanced '[', which the text formats use to mark relations and ingredients"
    if kind != "field" and text != text.lower():
        return "has capitals, which the readers lower-case"
    return None


class TextChecker:
    """Refuses, before anything is written, any object, motion or field the text formats cannot hold.

    :meth:`unit` raises :class:`~foon_opt.io.files.Unwritable` naming the unit and the object.
    Each distinct string is checked once (a set lookup after that), so checking costs little
    beside formatting.

    >>> from foon_opt.model import FunctionalUnit as U
    >>> bowl = ObjectNode.make("bowl", ingredients=["egg,yolk"])
    >>> TextChecker("course").unit(0, U((ObjectNode.make("egg"),), "crack", (bowl,)))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    foon_opt.io.files.Unwritable: cannot write unit 1 ('crack'), object 'bowl (contains egg,yolk)' in the course text format: the ingredient 'egg,yolk' holds ',', ...
    """

    def __init__(self, dialect: str):
        self.dialect = dialect
        self.good: dict[str, set[str]] = {k: set() for k in ("label", "state", "related", "item", "field")}

    def check(self, text: str, kind: str, what: str, i: int, u: FunctionalUnit, o: ObjectNode | None) -> None:
        why = problem(text, kind)
        if why is None:
            self.good[kind].add(text)
            return
        where = f"unit {i + 1} ({u.motion[:60]!r})"
        if o is not None:
            desc = o.describe()
            where += f", object {desc[:80] + '...' if len(desc) > 80 else desc!r}"
        raise Unwritable(f"cannot write {where} in the {self.dialect} text format: {what} {text[:80]!r} {why}; "
                         "nothing was written (FOON JSON holds any label: write --format foon-json or "
                         "--tree-format json)")

    def unit(self, i: int, u: FunctionalUnit) -> None:
        good = self.good
        labels, states, related, items, fields = (good[k] for k in ("label", "state", "related", "item", "field"))
        if u.motion not in labels:
            self.check(u.motion, "label", "its motion", i, u, None)
        for t in u.times or ():
            if t not in fields:
                self.check(t, "field", "the time", i, u, None)
        for m in (*u.input_marks, *u.output_marks):
            if m and m not in fields:
                self.check(m, "field", "a goal mark", i, u, None)
        for o in (*u.inputs, *u.outputs):
            if o.label not in labels:
                self.check(o.label, "label", "its label", i, u, o)
            for line in o.lines:
                if line.word not in states:
                    self.check(line.word, "state", "the state", i, u, o)
                if line.kind == RELATION:
                    if line.value not in related:
                        self.check(line.value, "related", "the related object", i, u, o)
                elif line.kind == INGREDIENTS:
                    for item in line.value:
                        if item not in items:
                            self.check(item, "item", "the ingredient", i, u, o)


def check_header(lines: list[str], dialect: str) -> None:
    r"""Header lines are written as they are: each must be one ``#`` line (a FOON_API JSON
    ``source`` with a line break would otherwise add lines to the file).

    >>> check_header(["# Source:\tx\n//"], "course")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    foon_opt.io.files.Unwritable: cannot write the header line ... the control character '\n'; nothing was written
    """
    for line in lines:
        bad = _HEADER_CONTROL.search(line)
        if not line.startswith("#") or bad is not None:
            why = f"holds the control character {bad.group()!r}" if bad else "does not start with '#'"
            raise Unwritable(f"cannot write the header line {line[:80]!r} in the {dialect} text format: it {why}; "
                             "nothing was written")
