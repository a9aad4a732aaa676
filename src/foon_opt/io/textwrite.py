"""Writers of the FOON text formats: the course layout and the official format with ids.

Each writes every object's state lines as they were read, so that reading the file back
gives the same units; :class:`IdTable` gives the official writer its ids.
"""
from __future__ import annotations

import re

from ..identity import INGREDIENTS, RELATION, StateLine
from ..model import FunctionalUnit, ObjectNode
from .writable import TextChecker, check_header

#: The identity rule each text dialect implies when the file does not say.
DEFAULT_IDENTITY = {"course": "course", "official": "official", "fig3": "official"}
#: ``# Identity:<TAB>rule``: written when the objects compare under another rule than the dialect's.
IDENTITY_LINE = re.compile(r"^# Identity:\t(course|official)\s*$")
SOURCE_LINE = re.compile(r"^#\s*Source:\s*(\S.*?)\s*$")


def header_sources(header) -> list[str]:
    """The sources (video URLs) that a file's ``# Source:<TAB>url`` header lines name, as the
    official loader reads them (FOON_API JSON's ``source`` list reads as such lines).

    >>> header_sources(["# Source:\\thttp://a.mp4\\r", "# Date created:\\t01.01.2020"])
    ['http://a.mp4']
    """
    return [m.group(1) for m in map(SOURCE_LINE.match, header) if m]


#: What a tree file of no units says it is (the goal is at hand): without it such a file would
#: read as one that holds no units by mistake. The text formats write it as :data:`EMPTY_TREE_LINE`,
#: the JSON layout as its ``"tree"`` field; a reader takes a file of no units only with it.
EMPTY_TREE = "empty: no unit is needed, the goal is at hand"
EMPTY_TREE_LINE = f"# Tree:\t{EMPTY_TREE}"
#: What a reader takes as the mark: the word ``empty`` first, whatever follows (a hand-written
#: ``# Tree:<TAB>empty`` is enough).
_EMPTY_MARK = re.compile(r"empty\b", re.IGNORECASE)
#: The hint of a "no units" error: how to say that a tree of no units is meant.
EMPTY_TREE_HINT = "a tree of no units (the goal at hand) says so on a line '# Tree:<TAB>empty'"


def marks_empty_tree(value) -> bool:
    """Whether a header line (``# Tree:<TAB>...``) or a JSON ``"tree"`` value marks an empty tree.

    >>> marks_empty_tree(EMPTY_TREE_LINE), marks_empty_tree("# Tree:\tempty"), marks_empty_tree("empty")
    (True, True, True)
    >>> marks_empty_tree("# Tree:\tfull"), marks_empty_tree(None), marks_empty_tree("# emptiness")
    (False, False, False)
    """
    if not isinstance(value, str):
        return False
    if value.startswith("#"):               # a header line: only the Tree line marks
        if not value.startswith("# Tree:"):
            return False
        value = value[len("# Tree:"):]
    return bool(_EMPTY_MARK.match(value.strip()))


def _state_text(line: StateLine) -> str:
    if line.kind == RELATION:
        return f"{line.word}\t[{line.value}]"
    if line.kind == INGREDIENTS:
        return f"{line.word}\t{{{','.join(line.value)}}}"
    return line.word


def _header(units: list[FunctionalUnit], header: list[str] | None, dialect: str) -> list[str]:
    """``header``, plus ``# Identity:<TAB>rule`` when the objects compare under another rule
    than the dialect's own, so that reading the file back gives the same objects (the course
    and official programs skip ``#`` lines), and :data:`EMPTY_TREE_LINE` when there are no units."""
    lines = [l for l in (header or []) if not IDENTITY_LINE.match(l) and not marks_empty_tree(l)]
    check_header(lines, dialect)
    rule = next((o.identity for u in units for o in (*u.inputs, *u.outputs)), None)
    if rule is not None and rule != DEFAULT_IDENTITY[dialect]:
        lines.append(f"# Identity:\t{rule}")
    if not units:                   # so that the file reads back as the empty tree it is
        lines.append(EMPTY_TREE_LINE)
    return lines


def format_course(units: list[FunctionalUnit], header: list[str] | None = None) -> str:
    """The course text format, laid out as the course programs write task trees: every
    object's state lines as they were read."""
    out = _header(units, header, "course") + ["//"]
    checker = TextChecker("course")

    def obj(o: ObjectNode) -> None:
        out.append(f"O\t{o.label}")
        out.extend(f"S\t{_state_text(s)}" for s in o.lines)

    for i, u in enumerate(units):
        checker.unit(i, u)
        for o in u.inputs:
            obj(o)
        out.append(f"M\t{u.motion}")
        for o in u.outputs:
            obj(o)
        out.append("//")
    return "\n".join(out) + "\n"


class IdTable:
    """Ids for the writers with ids: the file's own where the object, state or motion has one,
    else the id already given to that label, else the next free number (linear time)."""

    def __init__(self) -> None:
        self.by_label: dict[str, int] = {}
        self.used: set[int] = set()
        self.next = 0

    def get(self, label: str, own: int | None) -> int:
        if own is not None:
            self.by_label.setdefault(label, own)
            self.used.add(own)
            return own
        found = self.by_label.get(label)
        if found is None:
            while self.next in self.used:
                self.next += 1
            found = self.by_label[label] = self.next
            self.used.add(found)
        return found

    @classmethod
    def reserved(cls, units: list[FunctionalUnit]) -> tuple["IdTable", "IdTable", "IdTable"]:
        """Object, state and motion tables holding every id the units carry, so that new
        numbers never collide with the file's own."""
        oids, sids, mids = cls(), cls(), cls()
        for u in units:
            for o in (*u.inputs, *u.outputs):
                if o.oid is not None:
                    oids.get(o.label, o.oid)
                for s in o.lines:
                    if s.sid is not None:
                        sids.get(s.word, s.sid)
            if u.motion_id is not None:
                mids.get(u.motion_name, u.motion_id)
        return oids, sids, mids


def format_official(units: list[FunctionalUnit], header: list[str] | None = None) -> str:
    """The official format with ids: each object's, state's and motion's own id where the file
    gave one (the official code compares ids), flags, goal marks and times as read."""
    oids, sids, mids = IdTable.reserved(units)
    out = _header(units, header, "official") + ["//"]
    checker = TextChecker("official")

    def obj(o: ObjectNode, moving: bool, mark: str) -> None:
        out.append(f"O{oids.get(o.label, o.oid)}\t{o.label}\t{int(moving)}" + (f"\t{mark}" if mark else ""))
        out.extend(f"S{sids.get(s.word, s.sid)}\t{_state_text(s)}" for s in o.lines)

    def at(values: tuple, i: int, default):
        return values[i] if i < len(values) else default

    for k, u in enumerate(units):
        checker.unit(k, u)
        for i, o in enumerate(u.inputs):
            obj(o, at(u.input_moving, i, False), at(u.input_marks, i, ""))
        times = "\t".join(u.times) if u.times else "Assumed\tAssumed"
        out.append(f"M{mids.get(u.motion_name, u.motion_id)}\t{u.motion}\t{times}")
        for i, o in enumerate(u.outputs):
            obj(o, at(u.output_moving, i, False), at(u.output_marks, i, ""))
        out.append("//")
    return "\n".join(out) + "\n"
