"""The unit side of the FOON text reader: line values, units, and the fast path for whole units.

:class:`UnitReader` holds what one reading found (units, goal marks, the numbering of the
distinct objects) and reads a unit's text at once when every line of it reads cleanly:
:meth:`UnitReader.fast_unit` cuts the text between two ``//`` lines at its one ``M`` line,
cuts each side at its ``O`` lines (a few ``str.find``/``str.split`` calls, no per-line
regular expression), and looks each object block up by its raw text. A block met before
gives back what a unit keeps of it (its object, motion flag and goal mark); a new block's
O line and its S lines (as one text) are looked up, each line read with every check the
first time it is met, and objects are numbered when a unit takes them. Anything unusual (a line that warns or fails, a comment, a blank line, a
unit without outputs, a second ``M``) makes ``fast_unit`` give up before it changed anything,
and :mod:`.text` reads that unit line by line, with the very warnings and errors a
line-by-line reading gives.

The caches are bounded (:data:`CACHE_LIMIT` entries, two generations): a huge file whose
blocks are all distinct keeps a bounded cache, and an evicted block read again gives back
the very object a unit took before (the same lines, label and id), found by the object ids.
"""
from __future__ import annotations

from ..errors import ParseError
from ..model import FunctionalUnit, ObjectNode, identity_tail
from .textlines import Block, check_field, split_record, state_line

__all__ = ["CACHE_LIMIT", "UnitReader"]

#: Entries of one generation of the line, block and S-lines caches; the older generation is
#: dropped when the newer one is full (memory stays bounded on files of millions of units:
#: the 1e6-unit FOON-shaped file has 1.24 million distinct blocks).
CACHE_LIMIT = 1 << 16
_FLAGS = ("0", "1", "00", "01")


class UnitReader:
    """What one reading found, and the reading of lines into values and of blocks into units."""

    def __init__(self, path: str, name: str):
        self.path, self.name = path, name
        self.units: list[FunctionalUnit] = []
        self.goals: list[ObjectNode] = []
        self.warnings: list[str] = []
        self.dialect = "auto"
        self.forced = self.first_id = self.mixed = False
        self.ident: str | None = None
        # the distinct objects numbered in order of first use; keys in id order
        self.ids: dict[ObjectNode, int] = {}
        self.distinct: list[ObjectNode] = []
        self.unit_inputs: list[tuple[int, ...]] = []
        self.unit_outputs: list[tuple[int, ...]] = []
        # a unit's flag and mark tuples, (in_moving, out_moving, in_marks, out_marks): one copy
        self.same: dict[tuple, tuple] = {}
        # a line -> its value, for lines that read without a warning (their value never
        # changes: the dialect, the id convention and the identity rule are fixed by the first
        # record, and the mixed-ids warning is given once); an O block's text (without its
        # first "O" and its last line end) -> what a unit keeps of it (see block_fields)
        self.seen: dict[str, tuple] = {}
        self.seen_old: dict[str, tuple] = {}
        self.blocks: dict[str, tuple] = {}
        self.blocks_old: dict[str, tuple] = {}
        # a block's S lines (their text) -> (the state lines, their identity tail)
        self.parts: dict[str, tuple] = {}
        self.parts_old: dict[str, tuple] = {}

    # -- one line -------------------------------------------------------------------------------
    def id_issue(self, tag: str, tag_id: str) -> str | None:
        """An error message when the line's id breaks the forced dialect, ``""`` when a
        line-by-line reading warns that ids are mixed, None when the id is fine."""
        if self.forced:
            if self.dialect == "official" and not tag_id:
                return f"expected an id after {tag} (official format, e.g. {tag}12)"
            if self.dialect != "official" and tag_id:
                return f"unexpected id {tag}{tag_id} in the {self.dialect} format"
        elif not self.mixed and bool(tag_id) != self.first_id:
            return ""
        return None

    def object_value(self, fields: list[str], tag_id: str, no: int) -> tuple[tuple, str | None]:
        """An O line's (label, id, motion flag, goal mark), and its warning or None."""
        path = self.path
        if not fields or not fields[0]:
            raise ParseError(path, no, "expected O<TAB>label")
        check_field(fields[0], "label", "{}[]", path, no)
        moving, mark, warning = False, "", None
        if len(fields) > 1:
            flag = fields[1]
            if flag in _FLAGS:
                moving = flag.endswith("1")
            elif flag == "!":
                mark = "!"
            elif flag:
                warning = f"{path}:{no}: motion flag {flag!r} is not 0 or 1; read as 0"
            if len(fields) > 2 and fields[2]:
                mark = fields[2]
        return (fields[0].lower(), int(tag_id) if tag_id else None, moving, mark), warning

    def motion_value(self, fields: list[str], tag_id: str, no: int) -> tuple:
        """An M line's (motion, the fields after it, motion id)."""
        if not fields or not fields[0]:
            raise ParseError(self.path, no, "expected M<TAB>motion")
        check_field(fields[0], "motion", "{}[]", self.path, no)
        return fields[0].lower(), tuple(f for f in fields[1:] if f), int(tag_id) if tag_id else None

    def clean(self, line: str) -> tuple | None:
        """The value of an O, S or M line read with every check, remembered; None when the
        line warns or fails (then :mod:`.text` reads its unit line by line and says so)."""
        try:
            tag, tag_id, fields = split_record(line.rstrip(), self.path, 0)
            if self.id_issue(tag, tag_id) is not None:
                return None
            if tag == "O":
                value, warning = self.object_value(fields, tag_id, 0)
                if warning is not None:
                    return None
            elif tag == "S":
                value = state_line(fields, tag_id, self.path, 0)
            else:
                value = self.motion_value(fields, tag_id, 0)
        except ParseError:
            return None
        self.remember(line, value)
        return value

    def remember(self, line: str, value: tuple) -> None:
        seen = self.seen
        if len(seen) >= CACHE_LIMIT:
            self.seen_old, seen = seen, {}
            self.seen = seen
        seen[line] = value

    def value(self, line: str) -> tuple | None:
        """The value of a clean line seen before (in either generation), or of a new line."""
        v = self.seen_old.get(line)
        if v is not None:
            self.remember(line, v)
            return v
        return self.clean(line)

    # -- one unit at once -----------------------------------------------------------------------
    def new_block(self, piece: str) -> tuple | None:
        """What a unit keeps of the O block whose text is ``piece`` (without its first ``O`` and
        its last line end), not in the newer cache; None when one of its lines is not clean."""
        fields = self.blocks_old.get(piece) or self.blocks.get(piece)     # (newer: if it turned over)
        if fields is None:
            head, _, part = piece.partition("\n")
            head = "O" + head
            v = self.seen.get(head) or self.value(head)
            lines = self.parts.get(part) or self.new_part(part)
            if v is None or lines is None:
                return None
            node = ObjectNode(v[0], lines[0], self.ident, v[1], lines[1])
            if self.blocks_old:
                # once the cache has dropped blocks, a block met again may be one a unit took:
                # give back that very object (not a copy: a million objects on a huge file)
                n = self.ids.get(node)
                if n is not None:
                    first = self.distinct[n]
                    if first.lines == node.lines and first.label == node.label and first.oid == node.oid:
                        node = first
            fields = (node, v[2], v[3])
        blocks = self.blocks
        if len(blocks) >= CACHE_LIMIT:
            self.blocks_old, blocks = blocks, {}
            self.blocks = blocks
        blocks[piece] = fields
        return fields

    def new_part(self, part: str) -> tuple | None:
        """The state lines of a block's S lines (``part``: their text) and their identity tail;
        None when one of them is not clean."""
        found = self.parts_old.get(part)
        if found is None:
            states = []
            if part:
                seen = self.seen.get
                for s in part.split("\n"):
                    st = (seen(s) or self.value(s)) if s[:1] == "S" else None
                    if st is None:
                        return None
                    states.append(st)
            lines = tuple(states)
            found = (lines, identity_tail(self.ident, lines))
        parts = self.parts
        if len(parts) >= CACHE_LIMIT:
            self.parts_old, parts = parts, {}
            self.parts = parts
        parts[part] = found
        return found

    def fast_unit(self, c: str) -> bool:
        """Read the unit text ``c`` (its lines each ending in a line end, no ``//`` line) at
        once; False, with nothing changed but the caches, when it must be read line by line."""
        k = c.find("\nM")
        if k < 0 or c[0] != "O":
            return False
        e = c.find("\n", k + 1)
        if e + 1 == len(c) or c[e + 1] != "O" or c.find("\nM", e) >= 0:
            return False
        line = c[k + 1:e]
        motion = self.seen.get(line) or self.value(line)
        if motion is None:
            return False
        get = self.blocks.get
        new = self.new_block
        pieces = c[1:k].split("\nO")
        ins = list(map(get, pieces))             # inputs: mostly met before
        if None in ins:
            ins = [f or new(p) for f, p in zip(ins, pieces)]
            if None in ins:
                return False
        outs = [get(p) or new(p) for p in c[e + 2:-1].split("\nO")]   # outputs: mostly new
        if None in outs:
            return False
        if self.unit(ins, outs, motion):
            self.goals += [node for node, _, mark in (*ins, *outs) if mark]
        return True

    def unit(self, ins: list[tuple], outs: list[tuple], motion: tuple) -> bool:
        """One unit of these objects (each with its motion flag and goal mark) and this M line's
        value; whether one of them has a goal mark. Objects are numbered here, in order of
        first use by a unit (the identity rule is fixed by then)."""
        in_nodes, in_moving, in_marks = zip(*ins) if ins else ((), (), ())
        out_nodes, out_moving, out_marks = zip(*outs) if outs else ((), (), ())
        ids = self.ids
        in_ids = tuple(map(ids.get, in_nodes))
        if None in in_ids:
            in_ids = self.number(in_nodes)
        elif len(in_ids) > 1:
            in_ids = tuple(dict.fromkeys(in_ids))
        if len(out_nodes) == 1:                   # outputs: mostly one new object
            node = out_nodes[0]
            n = ids.setdefault(node, len(ids))
            if n == len(self.distinct):
                self.distinct.append(node)
            out_ids = (n,)
        else:
            out_ids = self.number(out_nodes)
        self.unit_inputs.append(in_ids)
        self.unit_outputs.append(out_ids)
        # the flag and mark tuples repeat (all False, all ""): one shared copy of each four
        flags = (in_moving, out_moving, in_marks, out_marks)
        flags = self.same.setdefault(flags, flags)
        label, times, mid = motion
        self.units.append(FunctionalUnit(in_nodes, label, out_nodes, flags[0], flags[1], times, self.name, mid,
                                         flags[2], flags[3]))
        return any(in_marks) or any(out_marks)

    def number(self, nodes: tuple[ObjectNode, ...]) -> tuple[int, ...]:
        """The ids of ``nodes``, each once, the new ones numbered in order."""
        ids, distinct = self.ids, self.distinct
        out = []
        for node in nodes:
            n = ids.setdefault(node, len(ids))
            if n == len(distinct):
                distinct.append(node)
            out.append(n)
        return tuple(dict.fromkeys(out)) if len(out) > 1 else tuple(out)

    def block_fields(self, b: Block) -> tuple[ObjectNode, bool, str]:
        """What a unit keeps of a Block read line by line: its object, motion flag, goal mark."""
        if b.fields is None:
            b.fields = (b.node(self.ident), b.moving, b.mark)
        return b.fields
