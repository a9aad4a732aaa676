"""The FOON text dialects: course (no ids), official (ids, flags, times) and the paper's Fig. 3.

One tolerant line reader serves all three; the dialect is detected from the first record
(``O`` vs ``O12``, a flag field) or forced by the caller, and sets the default identity rule
(:mod:`foon_opt.model`): ``course`` for course files, ``official`` for official and Fig. 3
files. Every state line is kept as read (relation words, several relations, repeated
ingredients, the file's ids), so the writers give the objects back line for line. Known
quirks of the real files (a block without an M line, a unit without outputs, an unknown
flag) become warnings that carry ``file:line``; structural errors raise
:class:`~foon_opt.errors.ParseError`.

Speed: the file is cut into records by one regular expression, an ``O`` line with the ``S``
lines under it being one record; a record's text seen before (FOON files repeat most object
blocks: course-2021-10 has 11,625 blocks for 4,305 objects) gives back the object read the
first time, without splitting or checking its lines again. Only a block that read cleanly
(no warning) under the same id convention is re-used, so every check and warning is the one
a line-by-line reading gives.

``quirks=True`` reads an official file as the official FOON code's loader does
(FOON_API ``_loadFOON_txt``): a block without a motion or without outputs is not closed at its
``//`` and swallows the next block, and an output equal to an input is dropped.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError, ParseError
from ..model import FunctionalUnit, ObjectNode, StateLine
from .files import read_text, source_name
from .textlines import check_field, dialect_of, no_gc, split_record, state_line
from .textwrite import DEFAULT_IDENTITY, IDENTITY_LINE, IdTable, format_course, format_official

__all__ = ["DEFAULT_IDENTITY", "DIALECTS", "IdTable", "ParsedFoon", "format_course", "format_official",
           "parse_lines", "read_foon_text", "read_objects_text"]

DIALECTS = ("course", "official", "fig3")
#: One record per match: an ``O`` line with the ``S`` lines right under it, or any one line.
_RECORD = re.compile(r"O[^\n]*\n(?:S[^\n]*\n)*|[^\n]*\n")
_FLAGS = ("0", "1", "00", "01")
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
    #: The distinct objects of ``units`` under ``identity`` in order of first appearance, and the
    #: ids (into that list) of each unit's inputs and outputs; set by the text reader, so that
    #: :meth:`~foon_opt.foon.Foon.from_numbered` need not compare objects again.
    numbered: tuple[list[ObjectNode], list[tuple[int, ...]], list[tuple[int, ...]]] | None = None


class _Obj:
    """An object as read: its O line's fields and its state lines. ``shared``: the object of
    every block of the same text, never changed (a later S line changes a copy)."""

    __slots__ = ("label", "oid", "moving", "mark", "states", "shared", "n_lines", "built", "unit_fields")

    def __init__(self, label: str, oid: int | None = None, moving: bool = False, mark: str = "",
                 states: list[StateLine] | None = None):
        self.label, self.oid, self.moving, self.mark = label, oid, moving, mark
        self.states = [] if states is None else states
        self.shared = False
        self.n_lines = 0
        self.built: ObjectNode | None = None
        # (object, motion flag, goal mark, id in the reading), set when a unit first takes it
        self.unit_fields: tuple[ObjectNode, bool, str, int] | None = None

    def node(self, identity: str) -> ObjectNode:
        n = self.built
        if n is None or n.identity != identity:
            n = self.built = ObjectNode(self.label, self.states, identity, self.oid)
        return n

    def copy(self) -> "_Obj":
        return _Obj(self.label, self.oid, self.moving, self.mark, list(self.states))


class _Reader:
    """The state of one reading: the unit being read, the dialect, what was found so far."""

    def __init__(self, path: str, dialect: str, objects_only: bool, identity: str | None, quirks: bool):
        self.path, self.dialect, self.objects_only, self.identity, self.quirks = \
            path, dialect, objects_only, identity, quirks
        self.name = Path(path).name
        self.units: list[FunctionalUnit] = []
        self.goals: list[ObjectNode] = []
        self.header: list[str] = []
        self.warnings: list[str] = []
        self.inputs: list[_Obj] = []
        self.outputs: list[_Obj] = []
        self.loose: list[_Obj] = []          # objects_only mode
        self.motion: tuple[str, tuple[str, ...], int | None] | None = None
        self.cur: _Obj | None = None
        self.block_start: int | None = None  # line of the current block's first record
        self.no_motion: list[int] = []       # first lines of blocks skipped for lacking an M line
        self.seen_record = self.mixed = self.forced = self.first_id = self.open_block = False
        self.ident = identity
        self.ids: dict[ObjectNode, int] = {}
        self.distinct: list[ObjectNode] = []
        self.unit_inputs: list[tuple[int, ...]] = []
        self.unit_outputs: list[tuple[int, ...]] = []
        # a unit's flag and mark tuples repeat (all False, all ""): one shared copy of each
        self.same: dict[tuple, tuple] = {}

    # -- the records ------------------------------------------------------------------------------
    def feed(self, text: str) -> None:
        """Read every record of ``text``. A record's text read before without a warning is not
        read again: an object block gives back its object, a line its parsed value. (What read
        without a warning once does so again: the dialect, the id convention and the identity
        rule are fixed by the first record, and the mixed-ids warning is given once.)"""
        blocks: dict[str, _Obj] = {}
        seen: dict[str, tuple] = {}         # a line -> what record() made of it
        known = seen.get
        no = 1
        # finditer, not findall: a list of every record of a 1e6-unit file held 4e6 strings at once
        for m in _RECORD.finditer(text if text.endswith("\n") else text + "\n"):
            chunk = m.group()
            c = chunk[:1]
            if c == "O":
                obj = blocks.get(chunk)
                if obj is None:
                    lines = chunk.split("\n")
                    del lines[-1]
                    values = list(map(known, lines))
                    if None in values:
                        obj = self.block(lines, no, seen)
                        if obj is not None:
                            blocks[chunk] = obj
                        no += len(lines)
                        continue
                    head = values[0]
                    del values[0]
                    obj = blocks[chunk] = _Obj(head[0], head[1], head[2], head[3], values)
                    obj.shared, obj.n_lines = True, len(lines)
                if self.cur is not None:
                    self.flush_obj()
                self.cur = obj
                if self.block_start is None:
                    self.block_start = no
                self.open_block = True
                no += obj.n_lines
                continue
            if c == "/" and chunk.startswith("//"):
                self.open_block = False
                if self.objects_only:
                    self.flush_obj()
                else:
                    self.flush_unit(no)
                no += 1
                continue
            if c == "M" and self.motion is None:
                line = chunk[:-1]
                motion = known(line)
                if motion is not None:
                    if self.block_start is None:
                        self.block_start = no
                    self.open_block = True
                    self.flush_obj()
                    self.motion = motion
                else:
                    self.learn(seen, line, no)
                no += 1
                continue
            self.record(chunk[:-1], no)
            no += 1

    def block(self, lines: list[str], no: int, seen: dict[str, tuple]) -> "_Obj | None":
        """An object block with a line not read before: every line read on its own; the
        object, when it read without a warning."""
        before = len(self.warnings)
        for line in lines:
            value = seen.get(line)
            if value is None:
                self.learn(seen, line, no)
            elif line[0] == "S":
                if self.cur.shared:
                    self.cur = self.cur.copy()
                self.cur.states.append(value)
            else:
                self.flush_obj()
                self.cur = _Obj(*value)
                if self.block_start is None:
                    self.block_start = no
                self.open_block = True
            no += 1
        cur = self.cur
        if len(self.warnings) > before or cur is None or cur.shared:
            return None
        cur.shared, cur.n_lines = True, len(lines)
        return cur

    def learn(self, seen: dict[str, tuple], line: str, no: int) -> None:
        """Read ``line`` with every check; remember what it gave when it gave no warning."""
        before = len(self.warnings)
        value = self.record(line, no)
        if value is not None and len(self.warnings) == before:
            seen[line] = value

    def record(self, raw: str, no: int):
        """One line, read and checked on its own; what an O, S or M line gave (for :meth:`learn`)."""
        line = raw.rstrip()
        if not line.strip():
            return
        path = self.path
        if line.startswith("#"):
            if not self.seen_record:
                self.header.append(line)
                m = IDENTITY_LINE.match(line)
                if m and self.identity is None:      # written by foon_opt for objects of the other rule
                    self.ident = m.group(1)
            return
        if line.startswith("//"):
            self.open_block = False
            if self.objects_only:
                self.flush_obj()
            else:
                self.flush_unit(no)
            return
        if self.block_start is None:
            self.block_start = no
        self.open_block = True
        tag, tag_id, fields = split_record(line, path, no)
        if not self.seen_record:
            self.seen_record, self.forced, self.first_id = True, self.dialect != "auto", bool(tag_id)
            if not self.forced:
                self.dialect = dialect_of(tag_id, fields)
            self.ident = self.ident or DEFAULT_IDENTITY[self.dialect]
        dialect = self.dialect
        if self.forced and dialect == "official" and not tag_id:
            raise ParseError(path, no, f"expected an id after {tag} (official format, e.g. {tag}12)")
        if self.forced and dialect != "official" and tag_id:
            raise ParseError(path, no, f"unexpected id {tag}{tag_id} in the {dialect} format")
        if not self.forced and not self.mixed and bool(tag_id) != self.first_id:
            self.mixed = True
            self.warnings.append(f"{path}:{no}: mixes lines with and without ids")
        if tag == "O":
            return self.object_line(fields, tag_id, no)
        if tag == "S":
            if self.cur is None:
                raise ParseError(path, no, "S line before any O line; expected O<TAB>label first")
            if self.cur.shared:
                self.cur = self.cur.copy()
            state = state_line(fields, tag_id, path, no)
            self.cur.states.append(state)
            return state
        else:  # M
            if self.objects_only:
                raise ParseError(path, no, "unexpected M line: a kitchen or goal file holds only O/S lines")
            self.flush_obj()
            if self.motion is not None and not self.quirks:
                raise ParseError(path, no, "a second M line in one unit; expected // before it")
            if not fields or not fields[0]:
                raise ParseError(path, no, "expected M<TAB>motion")
            check_field(fields[0], "motion", "{}[]", path, no)
            self.motion = (fields[0].lower(), tuple(f for f in fields[1:] if f), int(tag_id) if tag_id else None)
            return self.motion

    def object_line(self, fields: list[str], tag_id: str, no: int) -> tuple:
        path = self.path
        self.flush_obj()
        if not fields or not fields[0]:
            raise ParseError(path, no, "expected O<TAB>label")
        check_field(fields[0], "label", "{}[]", path, no)
        cur = self.cur = _Obj(fields[0].lower(), int(tag_id) if tag_id else None)
        extra = fields[1:]
        if extra:
            flag = extra[0]
            if flag in _FLAGS:
                cur.moving = flag.endswith("1")
            elif flag == "!":
                cur.mark = "!"
            elif flag:
                self.warnings.append(f"{path}:{no}: motion flag {flag!r} is not 0 or 1; read as 0")
        if len(extra) > 1 and extra[1]:
            cur.mark = extra[1]
        return cur.label, cur.oid, cur.moving, cur.mark

    # -- objects and units ------------------------------------------------------------------------
    def flush_obj(self) -> None:
        cur = self.cur
        if cur is None:
            return
        (self.loose if self.objects_only else self.outputs if self.motion is not None else self.inputs).append(cur)
        if cur.mark:
            self.goals.append(cur.node(self.ident))
        self.cur = None

    def flush_unit(self, no: int) -> None:
        self.flush_obj()
        inputs, outputs, motion, path = self.inputs, self.outputs, self.motion, self.path
        start = self.block_start
        if self.quirks and (motion is None or not inputs or not outputs):
            if inputs or motion is not None:
                self.warnings.append(f"{path}:{start or no}: official loader quirk: this block has no "
                                     f"{'motion' if motion is None else 'inputs' if not inputs else 'outputs'}, "
                                     "so it is not closed here and takes in the next block")
            return
        if motion is not None:
            label, times, mid = motion
            if not outputs:
                self.warnings.append(f"{path}:{start}: unit '{label}' has no output objects")
            fields = self.unit_fields
            ins = [o.unit_fields or fields(o) for o in inputs]
            outs = [o.unit_fields or fields(o) for o in outputs]
            in_nodes, in_moving, in_marks, in_ids = zip(*ins) if ins else ((), (), (), ())
            out_nodes, out_moving, out_marks, out_ids = zip(*outs) if outs else ((), (), (), ())
            self.unit_inputs.append(tuple(dict.fromkeys(in_ids)))
            self.unit_outputs.append(tuple(dict.fromkeys(out_ids)))
            same = self.same.setdefault
            self.units.append(FunctionalUnit(in_nodes, label, out_nodes, same(in_moving, in_moving),
                                             same(out_moving, out_moving), times, self.name, mid,
                                             same(in_marks, in_marks), same(out_marks, out_marks)))
        elif inputs:
            self.no_motion.append(start or no)
            self.warnings.append(f"{path}:{start or no}: a unit without an M line (motion); "
                                 f"its {len(inputs)} object(s) were skipped")
        self.inputs, self.outputs, self.motion = [], [], None
        self.block_start = None

    def unit_fields(self, obj: _Obj) -> tuple[ObjectNode, bool, str, int]:
        """What a unit keeps of ``obj``: its object, motion flag, goal mark and id in this reading
        (objects are numbered in order of first use; the identity rule is fixed by then)."""
        node = obj.node(self.ident)
        n = self.ids.setdefault(node, len(self.ids))
        if n == len(self.distinct):
            self.distinct.append(node)
        obj.unit_fields = (node, obj.moving, obj.mark, n)
        return obj.unit_fields

    def result(self, last: int) -> ParsedFoon:
        """What was read, once every line is in (``last``: the number of lines)."""
        path = self.path
        if self.dialect == "auto":
            self.dialect = "course"
        self.ident = self.ident or DEFAULT_IDENTITY[self.dialect]
        if self.objects_only:
            self.flush_obj()
            if not self.loose:
                raise ParseError(path, None, "no objects found; expected O<TAB>label lines")
        else:
            if self.open_block and (self.inputs or self.cur is not None or self.motion is not None):
                self.warnings.append(f"{path}:{self.block_start}: the file ends inside a unit (no closing //); "
                                     "the unit was read as it stands")
            self.flush_unit(last + 1)
            if self.quirks and (self.inputs or self.motion is not None):
                self.warnings.append(f"{path}: official loader quirk: the last block was never closed and is dropped")
            if not self.units and self.no_motion:
                raise ParseError(path, self.no_motion[0], "no functional units found: the block starting here has "
                                                          "no M line (motion); expected O/S lines, an M line and // "
                                                          "for each unit")
            if not self.units:
                raise ParseError(path, None, "no functional units found; expected O/S lines, an M line and // "
                                             "for each unit")
        return ParsedFoon(path, self.dialect, self.units, self.goals, [o.node(self.ident) for o in self.loose],
                          self.header, self.warnings, self.ident,
                          (self.distinct, self.unit_inputs, self.unit_outputs))


def parse_lines(text: str, path: str, dialect: str = "auto", objects_only: bool = False,
                identity: str | None = None, quirks: bool = False) -> ParsedFoon:
    """Parse FOON text. ``objects_only`` reads a kitchen or goal file (O/S lines, no units).

    ``identity`` (``course`` or ``official``) overrides the dialect's default rule;
    ``quirks`` reads as the official loader does (see the module notes).

    >>> p = parse_lines("O\\tegg\\nS\\twhole\\nM\\tcrack\\nO\\tegg\\nS\\tcracked\\n//\\n", "f.txt")
    >>> p.dialect, [u.describe() for u in p.units]
    ('course', ['crack: egg (whole) -> egg (cracked)'])
    """
    if dialect not in ("auto", *DIALECTS):
        raise InputError(f"unknown dialect {dialect!r}")
    reader = _Reader(path, dialect, objects_only, identity, quirks)
    with no_gc():
        reader.feed(text)
        return reader.result(text.count("\n") + 1)


def read_foon_text(path: str | Path, dialect: str = "auto", identity: str | None = None,
                   quirks: bool = False) -> ParsedFoon:
    """Read one FOON text file in any of the three dialects."""
    return parse_lines(read_text(path, WHAT), source_name(path), dialect, identity=identity, quirks=quirks)


def read_objects_text(path: str | Path) -> list[ObjectNode]:
    """Read a list of objects as O/S lines (course-2021-09 ``kitchen.txt``, ``goal_nodes.txt``)."""
    parsed = parse_lines(read_text(path, "objects as O/S lines"), source_name(path), "auto", objects_only=True)
    return parsed.objects


