"""The FOON text dialects: course (no ids), official (ids, flags, times) and the paper's Fig. 3.

One tolerant line reader serves all three; the dialect is detected from the first record
(``O`` vs ``O12``, a flag field) or forced by the caller, and sets the default identity rule
(:mod:`foon_opt.model`): ``course`` for course files, ``official`` for official and Fig. 3
files. Every state line is kept as read (relation words, several relations, repeated
ingredients, the file's ids), so the writers give the objects back line for line. Known
quirks of the real files (a block without an M line, a unit without outputs, an unknown
flag) become warnings that carry ``file:line``; structural errors raise
:class:`~foon_opt.errors.ParseError`.

Speed: the text is cut at its ``//`` lines, and runs of units whose every line reads cleanly
are read at once (:mod:`.textunits`: a window of units cut by ``str.split`` and
``str.partition``, each step one pass in C over the window, each object block looked up by its
raw text; FOON files repeat most blocks: course-2021-10 has 11,625 blocks
for 4,361 distinct block texts and 2,126 distinct lines). Every line is read with every check
the first time it is met; a unit with anything unusual (a warning, an error, a comment, a blank
line, no outputs) is read line by line, so every check and warning is the one a line-by-line
reading gives (``by_line=True`` forces that reading; the tests hold both to the same result).
Line numbers are counted only where a unit is read line by line. What was read is kept as
numbers (:mod:`.texttables`): the FOON's ids are ready at once, its
:class:`~foon_opt.model.ObjectNode` and :class:`~foon_opt.model.FunctionalUnit` values are
made on first use (:class:`ReadFoon`, :meth:`~foon_opt.foon.Foon.from_ids`).

``quirks=True`` reads an official file as the official FOON code's loader does
(FOON_API ``_loadFOON_txt``): a block without a motion or without outputs is not closed at its
``//`` and swallows the next block, and an output equal to an input is dropped.
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from ..errors import InputError, ParseError
from ..model import FunctionalUnit, ObjectNode
from ..wording import counted
from .files import read_text, source_name
from .textlines import Block, dialect_of, no_gc, split_record, state_line
from .texttables import ReadTables
from .textunits import UnitReader
from .textwrite import (DEFAULT_IDENTITY, EMPTY_TREE_HINT, IDENTITY_LINE, IdTable, format_course, format_official,
                        marks_empty_tree)

__all__ = ["DEFAULT_IDENTITY", "DIALECTS", "IdTable", "ParsedFoon", "ReadFoon", "format_course", "format_official",
           "parse_lines", "read_foon_text", "read_objects_text"]

DIALECTS = ("course", "official", "fig3")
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
    #: The distinct objects of ``units`` under ``identity`` in order of first appearance (a dict:
    #: object -> its id, in id order), and the ids of each unit's inputs and outputs; set by the
    #: text reader, so that :meth:`~foon_opt.foon.Foon.from_numbered` need not compare objects again.
    numbered: tuple[dict[ObjectNode, int], list[tuple[int, ...]], list[tuple[int, ...]]] | None = None
    #: The file's own rule (its dialect's, or its ``# Identity:`` line's), which ``identity``
    #: overrides when the caller asked for another; None: ``identity`` is the file's own.
    native: str | None = None

    def instances(self) -> Iterable[tuple[str, tuple]]:
        """(label, state lines) of every object instance read (several may be one object)."""
        return ((o.label, o.lines) for u in self.units for o in (*u.inputs, *u.outputs))


class ReadFoon(ParsedFoon):
    """What the text reader read: ``units`` and ``numbered`` are made on first use from the
    reading's :class:`~.texttables.ReadTables` (``tables``), which
    :meth:`~foon_opt.foon.Foon.from_ids` takes as they are."""

    def __init__(self, path: str, dialect: str, tables: ReadTables, goals: list[ObjectNode], header: list[str],
                 warnings: list[str], identity: str, native: str | None = None):
        self.path, self.dialect, self.tables, self.goals, self.objects = path, dialect, tables, goals, []
        self.header, self.warnings, self.identity, self.native = header, warnings, identity, native

    def instances(self) -> Iterable[tuple[str, tuple]]:
        """(label, state lines) of every distinct object instance read (without making the units)."""
        return ((label, lines) for label, lines, _, _ in self.tables.nodes)

    units = cached_property(lambda self: self.tables.units())
    numbered = cached_property(lambda self: self.tables.numbered())

# (said where a FOON is given as a kitchen or goal file: without it each line becomes a label)
NOT_OBJECTS = ("this is a FOON file of units, not a list of objects; read a FOON with --data or --foon, and give "
               "a kitchen or goal file of objects only: O/S lines (like course-2021-09/kitchen.txt), a JSON list "
               "(like kitchen.json) or one label a line")


class _Reader(UnitReader):
    """The state of one reading: the unit being read line by line, what was found so far."""

    def __init__(self, path: str, dialect: str, objects_only: bool, identity: str | None, quirks: bool):
        super().__init__(path, Path(path).name)
        self.dialect, self.objects_only, self.identity, self.quirks = dialect, objects_only, identity, quirks
        self.header: list[str] = []
        self.inputs: list[Block] = []
        self.outputs: list[Block] = []
        self.loose: list[Block] = []         # objects_only mode
        self.motion: tuple[str, tuple[str, ...], int | None] | None = None
        self.cur: Block | None = None
        self.block_start: int | None = None  # line of the current block's first record
        self.no_motion: list[int] = []       # first lines of blocks skipped for lacking an M line
        self.seen_record = self.open_block = self.by_line = False
        self.ident = identity
        self.header_ident: str | None = None

    # -- the text ---------------------------------------------------------------------------------
    def feed(self, text: str) -> None:
        """Read ``text``: cut at its ``//`` lines, the units read at once while they can be
        (:meth:`~foon_opt.io.textunits.UnitReader.run`), each other one line by line. Line
        numbers are counted only where a unit is read line by line."""
        if not text.endswith("\n"):
            text += "\n"
        fast = not (self.objects_only or self.by_line)
        quirks = self.quirks
        n = len(text)
        pos, at, at_no = 0, 0, 1            # at: a position whose line number (at_no) is known
        find = text.find
        while pos < n:
            # (with quirks, a block left open at its // takes in the next: read that one by line)
            if fast and self.seen_record and \
                    (not quirks or not self.inputs and self.motion is None and self.cur is None):
                pos = self.run(text, pos)
                if pos >= n:
                    break
            if text.startswith("//", pos):
                sep = pos
            else:
                sep = find("\n//", pos) + 1 or n
            if sep > pos:
                at_no += text.count("\n", at, pos)
                at = pos
                self.lines(text[pos:sep], at_no)
            if sep == n:
                break
            pos = find("\n", sep) + 1
            at_no += text.count("\n", at, sep)
            at = sep
            self.separator(at_no)

    def lines(self, chunk: str, no: int) -> None:
        """Read ``chunk`` line by line; a line read cleanly before gives its value again."""
        seen = self.seen.get
        lines = chunk.split("\n")
        del lines[-1]
        for line in lines:
            value = seen(line)
            c = line[:1]
            if value is None:
                value = self.seen_old.get(line)
            if value is not None and c == "S" and self.cur is not None:
                if self.cur.shared:
                    self.cur = self.cur.copy()
                self.cur.states.append(value)
            elif value is not None and c == "O":
                self.flush_obj()
                self.cur = Block(*value)
                self.start(no)
            elif value is not None and c == "M" and self.motion is None and not self.objects_only:
                self.start(no)
                self.flush_obj()
                self.motion = value
            else:
                before = len(self.warnings)
                value = self.record(line, no)
                if value is not None and len(self.warnings) == before:
                    self.remember(line, value)
            no += 1

    def start(self, no: int) -> None:
        if self.block_start is None:
            self.block_start = no
        self.open_block = True

    def separator(self, no: int) -> None:
        """A ``//`` line."""
        self.open_block = False
        if self.objects_only:
            self.flush_obj()
        else:
            self.flush_unit(no)

    def record(self, raw: str, no: int):
        """One line, read and checked on its own; what an O, S or M line gave (to remember)."""
        line = raw.rstrip()
        if not line.strip():
            return
        path = self.path
        if line.startswith("#"):
            if not self.seen_record:
                self.header.append(line)
                m = IDENTITY_LINE.match(line)
                if m:                                # written by foon_opt for objects of the other rule
                    self.header_ident = m.group(1)
                    if self.identity is None:
                        self.ident = m.group(1)
            return
        if line.startswith("//"):
            self.separator(no)
            return
        self.start(no)
        tag, tag_id, fields = split_record(line, path, no)
        if not self.seen_record:
            self.seen_record, self.forced, self.first_id = True, self.dialect != "auto", bool(tag_id)
            if not self.forced:
                self.dialect = dialect_of(tag_id, fields)
            self.ident = self.ident or DEFAULT_IDENTITY[self.dialect]
        issue = self.id_issue(tag, tag_id)
        if issue:
            raise ParseError(path, no, issue)
        if issue is not None:
            self.mixed = True
            self.warnings.append(f"{path}:{no}: mixes lines with and without ids")
        if tag == "O":
            self.flush_obj()
            value, warning = self.object_value(fields, tag_id, no)
            if warning is not None:
                self.warnings.append(warning)
            self.cur = Block(*value)
            return value
        if tag == "S":
            if self.cur is None:
                raise ParseError(path, no, "S line before any O line; expected O<TAB>label first")
            if self.cur.shared:
                self.cur = self.cur.copy()
            state = state_line(fields, tag_id, path, no)
            self.cur.states.append(state)
            return state
        if self.objects_only:
            raise ParseError(path, no, f"an M line (a motion): {NOT_OBJECTS}")
        self.flush_obj()
        if self.motion is not None and not self.quirks:
            raise ParseError(path, no, "a second M line in one unit; expected // before it")
        self.motion, warning = self.motion_value(fields, tag_id, no)
        if warning is not None:
            self.warnings.append(warning)
        return self.motion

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
            if not outputs:
                self.warnings.append(f"{path}:{start}: unit '{motion[0]}' has no output objects")
            self.line_unit(inputs, outputs, motion)
        elif inputs:
            self.no_motion.append(start or no)
            self.warnings.append(f"{path}:{start or no}: a unit without an M line (motion); "
                                 f"its {counted(len(inputs), 'object')} {'was' if len(inputs) == 1 else 'were'} "
                                 "skipped")
        self.inputs, self.outputs, self.motion = [], [], None
        self.block_start = None

    def result(self, text: str) -> ParsedFoon:
        """What was read, once every line of ``text`` is in."""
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
            # (the line after the last one, counted only for a unit still open: its warnings)
            pending = self.inputs or self.cur is not None or self.motion is not None
            self.flush_unit(text.count("\n") + 2 if pending else 0)
            if self.quirks and (self.inputs or self.motion is not None):
                self.warnings.append(f"{path}: official loader quirk: the last block was never closed and is dropped")
            if not self.t.motions and self.no_motion:
                raise ParseError(path, self.no_motion[0], "no functional units found: the block starting here has "
                                                          "no M line (motion); expected O/S lines, an M line and // "
                                                          "for each unit")
            # a file of no units is a mistake, unless it says it is an empty tree (as we write one)
            if not self.t.motions and not any(map(marks_empty_tree, self.header)):
                raise ParseError(path, None, "no functional units found; expected O/S lines, an M line and // "
                                             f"for each unit ({EMPTY_TREE_HINT})")
        if self.objects_only:
            return ParsedFoon(path, self.dialect, [], self.goals, [o.node(self.ident) for o in self.loose],
                              self.header, self.warnings, self.ident)
        self.t.ident = self.ident
        native = self.header_ident or DEFAULT_IDENTITY[self.dialect]
        return ReadFoon(path, self.dialect, self.t, self.goals, self.header, self.warnings, self.ident,
                        None if native == self.ident else native)


def parse_lines(text: str, path: str, dialect: str = "auto", objects_only: bool = False,
                identity: str | None = None, quirks: bool = False, *, by_line: bool = False) -> ParsedFoon:
    """Parse FOON text. ``objects_only`` reads a kitchen or goal file (O/S lines, no units).

    ``identity`` (``course`` or ``official``) overrides the dialect's default rule;
    ``quirks`` reads as the official loader does (see the module notes). ``by_line`` reads
    every unit line by line (the same result, slower: the reference the tests hold the
    whole-unit reading to).

    >>> p = parse_lines("O\\tegg\\nS\\twhole\\nM\\tcrack\\nO\\tegg\\nS\\tcracked\\n//\\n", "f.txt")
    >>> p.dialect, [u.describe() for u in p.units]
    ('course', ['crack: egg (whole) -> egg (cracked)'])
    """
    if dialect not in ("auto", *DIALECTS):
        raise InputError(f"unknown dialect {dialect!r}")
    reader = _Reader(path, dialect, objects_only, identity, quirks)
    reader.by_line = by_line
    with no_gc():
        reader.feed(text)
        return reader.result(text)


def read_foon_text(path: str | Path, dialect: str = "auto", identity: str | None = None,
                   quirks: bool = False) -> ParsedFoon:
    """Read one FOON text file in any of the three dialects."""
    return parse_lines(read_text(path, WHAT), source_name(path), dialect, identity=identity, quirks=quirks)


def read_objects_text(path: str | Path) -> list[ObjectNode]:
    """Read a list of objects as O/S lines (course-2021-09 ``kitchen.txt``, ``goal_nodes.txt``)."""
    parsed = parse_lines(read_text(path, "objects as O/S lines"), source_name(path), "auto", objects_only=True)
    return parsed.objects


