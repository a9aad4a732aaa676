"""The FOON text dialects: course (no ids), official (ids, flags, times) and the paper's Fig. 3.

One tolerant line reader serves all three; the dialect is detected from the first record
(``O`` vs ``O12``, a flag field) or forced by the caller, and sets the default identity rule
(:mod:`foon_opt.model`): ``course`` for course files, ``official`` for official and Fig. 3
files. Every state line is kept as read (relation words, several relations, repeated
ingredients, the file's ids), so the writers give the objects back line for line. Known
quirks of the real files (a block without an M line, a unit without outputs, an unknown
flag) become warnings that carry ``file:line``; structural errors raise
:class:`~foon_opt.errors.ParseError`.

``quirks=True`` reads an official file as the official FOON code's loader does
(FOON_API ``_loadFOON_txt``): a block without a motion or without outputs is not closed at its
``//`` and swallows the next block, and an output equal to an input is dropped.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError, ParseError
from ..model import INGREDIENTS, PLAIN, RELATION, FunctionalUnit, ObjectNode, StateLine
from .files import read_text, source_name
from .writable import TextChecker, check_header

DIALECTS = ("course", "official", "fig3")
DEFAULT_IDENTITY = {"course": "course", "official": "official", "fig3": "official"}
_TAG = re.compile(r"^([OSM])(\d*)$")
_IDENTITY_LINE = re.compile(r"^# Identity:\t(course|official)\s*$")
WHAT = "a FOON text file (O/S/M lines and // separators)"


@dataclass
class ParsedFoon:
    """What a FOON file holds, before merging into a :class:`~foon_opt.foon.Foon`."""

    path: str
    dialect: str
    units: list[FunctionalUnit]
    goals: list[ObjectNode] = field(default_factory=list)
    objects: list[ObjectNode] = field(default_factory=list)
    header: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    identity: str = "course"


@dataclass
class _Obj:
    label: str
    line: int
    oid: int | None = None
    moving: bool = False
    mark: str = ""
    states: list[StateLine] = field(default_factory=list)

    def node(self, identity: str) -> ObjectNode:
        return ObjectNode(self.label, self.states, identity, self.oid)


def _split_record(raw: str, path: str, no: int) -> tuple[str, str, list[str]]:
    fields = raw.split("\t")
    head = fields[0].strip()
    m = _TAG.match(head)
    if not m and _TAG.match(head.split(" ")[0]):
        raise ParseError(path, no, f"fields must be separated by TAB, got {raw[:40]!r}")
    if not m:
        raise ParseError(path, no, f"expected a line starting with O, S, M, // or #, got {raw[:40]!r}")
    return m.group(1), m.group(2), [f.strip() for f in fields[1:]]


def _check_brackets(text: str, path: str, no: int) -> None:
    for o, c in ("{}", "[]"):
        if text.count(o) != text.count(c):
            raise ParseError(path, no, f"unbalanced '{o}' in {text!r}; expected {o}...{c} closed on the same line")


def _check_field(text: str, what: str, marks: str, path: str, no: int) -> None:
    """A label, motion or state word holds no ``{..}`` (nor, but for state words, ``[..]``):
    those mark their own TAB-separated field, so one here means a lost TAB."""
    _check_brackets(text, path, no)
    hit = next((c for c in text if c in marks), None)
    if hit is not None:
        raise ParseError(path, no, f"{hit!r} in the {what} {text[:60]!r}: ingredients {{a,b}} and related objects "
                                   "[x] go in their own field after a TAB; expected a TAB before it")


def _state_line(fields: list[str], sid: str, path: str, no: int) -> StateLine:
    if not fields or not fields[0]:
        raise ParseError(path, no, "expected S<TAB>state")
    word = fields[0].lower()
    _check_field(word, "state", "{}", path, no)      # "under [cooking pan]" occurs in course-2021-10
    sid_ = int(sid) if sid else None
    rel = next((f for f in fields[1:] if f), None)
    if rel is None:
        return StateLine(word, PLAIN, "", sid_)
    if rel.startswith("{"):
        if not rel.endswith("}"):
            raise ParseError(path, no, f"unclosed '{{' in {rel!r}; expected {{a,b,...}}")
        return StateLine(word, INGREDIENTS, tuple(s.lower() for s in rel[1:-1].split(",")), sid_)
    if rel.startswith("["):
        if not rel.endswith("]"):
            raise ParseError(path, no, f"unclosed '[' in {rel!r}; expected [label]")
        return StateLine(word, RELATION, rel[1:-1].strip().lower(), sid_)
    raise ParseError(path, no, f"expected {{ingredients}} or [related object] after the state, got {rel!r}")


def _dialect_of(tag_id: str, fields: list[str]) -> str:
    if tag_id:
        return "official"
    return "fig3" if len(fields) > 1 and fields[1] in ("0", "1", "00", "01") else "course"


def parse_lines(text: str, path: str, dialect: str = "auto", objects_only: bool = False,
                identity: str | None = None, quirks: bool = False) -> ParsedFoon:
    """Parse FOON text. ``objects_only`` reads a kitchen or goal file (O/S lines, no units).

    ``identity`` (``course`` or ``official``) overrides the dialect's default rule;
    ``quirks`` reads as the official loader does (see the module notes).
    """
    if dialect not in ("auto", *DIALECTS):
        raise InputError(f"unknown dialect {dialect!r}")
    units: list[FunctionalUnit] = []
    goals: list[ObjectNode] = []
    header: list[str] = []
    warnings: list[str] = []
    inputs: list[_Obj] = []
    outputs: list[_Obj] = []
    loose: list[_Obj] = []          # objects_only mode
    motion: tuple[str, tuple[str, ...], int | None] | None = None
    cur: _Obj | None = None
    block_start: int | None = None  # line of the current block's first record
    no_motion: list[int] = []       # first lines of blocks skipped for lacking an M line
    seen_record = mixed = forced = first_id = open_block = False
    ident = identity

    def flush_obj() -> None:
        nonlocal cur
        if cur is None:
            return
        (loose if objects_only else outputs if motion else inputs).append(cur)
        if cur.mark:
            goals.append(cur.node(ident))
        cur = None

    def flush_unit(no: int) -> None:
        nonlocal inputs, outputs, motion, block_start
        flush_obj()
        if quirks and (motion is None or not inputs or not outputs):
            if inputs or motion is not None:
                warnings.append(f"{path}:{block_start or no}: official loader quirk: this block has no "
                                f"{'motion' if motion is None else 'inputs' if not inputs else 'outputs'}, "
                                "so it is not closed here and takes in the next block")
            return
        if motion is not None:
            label, times, mid = motion
            outs = outputs
            if not outs:
                warnings.append(f"{path}:{block_start}: unit '{label}' has no output objects")
            units.append(FunctionalUnit(
                tuple(o.node(ident) for o in inputs), label, tuple(o.node(ident) for o in outs),
                tuple(o.moving for o in inputs), tuple(o.moving for o in outs),
                times, Path(path).name, mid, tuple(o.mark for o in inputs), tuple(o.mark for o in outs)))
        elif inputs:
            no_motion.append(block_start or no)
            warnings.append(f"{path}:{block_start or no}: a unit without an M line (motion); "
                            f"its {len(inputs)} object(s) were skipped")
        inputs, outputs, motion = [], [], None
        block_start = None

    no = 0
    for no, raw in enumerate(text.split("\n"), 1):
        line = raw.rstrip()
        if not line.strip():
            continue
        if line.startswith("#"):
            if not seen_record:
                header.append(line)
                m = _IDENTITY_LINE.match(line)
                if m and identity is None:      # written by foon_opt for objects of the other rule
                    ident = m.group(1)
            continue
        if line.startswith("//"):
            open_block = False
            if objects_only:
                flush_obj()
            else:
                flush_unit(no)
            continue
        if block_start is None:
            block_start = no
        open_block = True
        tag, tag_id, fields = _split_record(line, path, no)
        if not seen_record:
            seen_record, forced, first_id = True, dialect != "auto", bool(tag_id)
            if not forced:
                dialect = _dialect_of(tag_id, fields)
            ident = ident or DEFAULT_IDENTITY[dialect]
        if forced and dialect == "official" and not tag_id:
            raise ParseError(path, no, f"expected an id after {tag} (official format, e.g. {tag}12)")
        if forced and dialect != "official" and tag_id:
            raise ParseError(path, no, f"unexpected id {tag}{tag_id} in the {dialect} format")
        if not forced and not mixed and bool(tag_id) != first_id:
            mixed = True
            warnings.append(f"{path}:{no}: mixes lines with and without ids")
        if tag == "O":
            flush_obj()
            if not fields or not fields[0]:
                raise ParseError(path, no, "expected O<TAB>label")
            _check_field(fields[0], "label", "{}[]", path, no)
            cur = _Obj(fields[0].lower(), no, int(tag_id) if tag_id else None)
            extra = fields[1:]
            if extra:
                flag = extra[0]
                if flag in ("0", "1", "00", "01"):
                    cur.moving = flag.endswith("1")
                elif flag == "!":
                    cur.mark = "!"
                elif flag:
                    warnings.append(f"{path}:{no}: motion flag {flag!r} is not 0 or 1; read as 0")
            if len(extra) > 1 and extra[1]:
                cur.mark = extra[1]
        elif tag == "S":
            if cur is None:
                raise ParseError(path, no, "S line before any O line; expected O<TAB>label first")
            cur.states.append(_state_line(fields, tag_id, path, no))
        else:  # M
            if objects_only:
                raise ParseError(path, no, "unexpected M line: a kitchen or goal file holds only O/S lines")
            flush_obj()
            if motion is not None and not quirks:
                raise ParseError(path, no, "a second M line in one unit; expected // before it")
            if not fields or not fields[0]:
                raise ParseError(path, no, "expected M<TAB>motion")
            _check_field(fields[0], "motion", "{}[]", path, no)
            motion = (fields[0].lower(), tuple(f for f in fields[1:] if f), int(tag_id) if tag_id else None)
    if dialect == "auto":
        dialect = "course"
    ident = ident or DEFAULT_IDENTITY[dialect]
    if objects_only:
        flush_obj()
        if not loose:
            raise ParseError(path, None, "no objects found; expected O<TAB>label lines")
    else:
        if open_block and (inputs or cur is not None or motion is not None):
            warnings.append(f"{path}:{block_start}: the file ends inside a unit (no closing //); "
                            "the unit was read as it stands")
        flush_unit(no + 1)
        if quirks and (inputs or motion is not None):
            warnings.append(f"{path}: official loader quirk: the last block was never closed and is dropped")
        if not units and no_motion:
            raise ParseError(path, no_motion[0], "no functional units found: the block starting here has no "
                                                 "M line (motion); expected O/S lines, an M line and // for "
                                                 "each unit")
        if not units:
            raise ParseError(path, None, "no functional units found; expected O/S lines, an M line and // "
                                         "for each unit")
    return ParsedFoon(path, dialect, units, goals, [o.node(ident) for o in loose], header, warnings, ident)


def read_foon_text(path: str | Path, dialect: str = "auto", identity: str | None = None,
                   quirks: bool = False) -> ParsedFoon:
    """Read one FOON text file in any of the three dialects."""
    return parse_lines(read_text(path, WHAT), source_name(path), dialect, identity=identity, quirks=quirks)


def read_objects_text(path: str | Path) -> list[ObjectNode]:
    """Read a list of objects as O/S lines (course-2021-09 ``kitchen.txt``, ``goal_nodes.txt``)."""
    parsed = parse_lines(read_text(path, "objects as O/S lines"), source_name(path), "auto", objects_only=True)
    return parsed.objects


# -- writers -------------------------------------------------------------------------------

def _state_text(line: StateLine) -> str:
    if line.kind == RELATION:
        return f"{line.word}\t[{line.value}]"
    if line.kind == INGREDIENTS:
        return f"{line.word}\t{{{','.join(line.value)}}}"
    return line.word


def _header(units: list[FunctionalUnit], header: list[str] | None, dialect: str) -> list[str]:
    """``header``, plus ``# Identity:<TAB>rule`` when the objects compare under another rule
    than the dialect's own, so that reading the file back gives the same objects (the course
    and official programs skip ``#`` lines)."""
    lines = [l for l in (header or []) if not _IDENTITY_LINE.match(l)]
    check_header(lines, dialect)
    rule = next((o.identity for u in units for o in (*u.inputs, *u.outputs)), None)
    if rule is not None and rule != DEFAULT_IDENTITY[dialect]:
        lines.append(f"# Identity:\t{rule}")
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
