"""The unit side of the FOON text reader: line values, and the units read at once.

:class:`UnitReader` holds what one reading found, as the numbers of
:class:`~.texttables.ReadTables` (blocks, object instances, units; objects and units are
built on first use), and reads units at once while each one reads cleanly:
:meth:`UnitReader.run` cuts a unit's text between two ``//`` lines at its one ``M`` line,
cuts each side at its ``O`` lines (a few ``str.find``/``str.split`` calls, no per-line
regular expression), and looks each object block up by its raw text. A block met before
gives back its number; a new block's O line and its S lines (as one text) are looked up,
each line read with every check the first time it is met (the commonest lines by
:meth:`UnitReader.simple`, which no check can fail), and its object is numbered at once,
in order of first use. Anything unusual (a line that warns or fails, a comment, a blank
line, a unit without outputs, a second ``M``) stops the run before that unit changed
anything (the blocks and objects it made are forgotten), and :mod:`.text` reads that unit
line by line, with the very warnings and errors a line-by-line reading gives.

The caches are bounded (:data:`CACHE_LIMIT` entries, two generations): a huge file whose
blocks are all distinct keeps a bounded cache, and an evicted block read again takes the
very object instance a unit took before (the same lines, label and id), found by its key.
"""
from __future__ import annotations

import re

from ..errors import ParseError
from ..model import INGREDIENTS, PLAIN, RELATION, ObjectNode, StateLine, identity_tail
from .textlines import Block, check_field, split_record, state_line
from .texttables import ReadTables

__all__ = ["CACHE_LIMIT", "UnitReader"]

#: Entries of one generation of the line, block and S-lines caches; the older generation is
#: dropped when the newer one is full (memory stays bounded on files of millions of units:
#: the 1e6-unit FOON-shaped file has 1.24 million distinct blocks).
CACHE_LIMIT = 1 << 16
_FLAGS = ("0", "1", "00", "01")
_SIMPLE_TAGS = ("O", "S", "M")
_BRACKET = re.compile(r"[{}\[\]]").search
# a state line made as the tuple it is (a NamedTuple's own __new__ costs twice as much)
_line = tuple.__new__


class UnitReader:
    """What one reading found, and the reading of lines into values and of blocks into units."""

    def __init__(self, path: str, name: str):
        self.path, self.name = path, name
        self.goals: list[ObjectNode] = []
        self.warnings: list[str] = []
        self.dialect = "auto"
        self.forced = self.first_id = self.mixed = False
        self.ident: str | None = None
        # what was read, as the tables of :class:`~.texttables.ReadTables` (see there); objects
        # are numbered by their identity keys (without the rule: one rule per reading)
        self.t = ReadTables(name)
        self.keys: dict[tuple, int] = {}
        # the blocks made by the unit being read at once (their texts), and the sizes of the
        # tables before it: what is forgotten when that unit is read line by line after all
        self.made: list[str] = []
        self.sizes: tuple[int, int, int] = (0, 0, 0)
        self.marked: set[int] = set()          # blocks with a goal mark (read at once)
        # a line -> its value, for lines that read without a warning (their value never
        # changes: the dialect, the id convention and the identity rule are fixed by the first
        # record, and the mixed-ids warning is given once); an O block's text (without its
        # first "O" and its last line end) -> its block number
        self.seen: dict[str, tuple] = {}
        self.seen_old: dict[str, tuple] = {}
        self.blocks: dict[str, int] = {}
        self.blocks_old: dict[str, int] = {}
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

    def simple(self, line: str) -> tuple | None:
        """The value of the commonest lines, read without the general code: ``O``, ``S`` or
        ``M`` without an id, one word without blanks around it nor any bracket, and for an S
        line a ``[x]`` or ``{a,b}`` field; None for any other line. Such a line passes every
        check :meth:`clean` makes (none of them can fail on it) and gets the same value."""
        f = line.split("\t")
        tag = f[0]
        n = len(f)
        if n > 3 or tag not in _SIMPLE_TAGS:
            return None
        w = f[1]
        if not w or w.strip() != w or _BRACKET(w) is not None or self.id_issue(tag, "") is not None:
            return None
        if n == 2:
            if tag == "S":
                return _line(StateLine, (w.lower(), PLAIN, "", None))
            return (w.lower(), None, False, "") if tag == "O" else (w.lower(), (), None)
        rel = f[2]
        if tag != "S" or len(rel) < 2 or rel.strip() != rel:
            return None
        if rel[0] == "[" and rel[-1] == "]":
            return _line(StateLine, (w.lower(), RELATION, rel[1:-1].strip().lower(), None))
        if rel[0] == "{" and rel[-1] == "}":
            return _line(StateLine, (w.lower(), INGREDIENTS, tuple([x.lower() for x in rel[1:-1].split(",")]), None))
        return None

    def clean(self, line: str) -> tuple | None:
        """The value of an O, S or M line read with every check, remembered; None when the
        line warns or fails (then :mod:`.text` reads its unit line by line and says so)."""
        value = self.simple(line)
        if value is not None:
            self.remember(line, value)
            return value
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
    def new_block(self, piece: str) -> int | None:
        """The number of the O block whose text is ``piece`` (without its first ``O`` and its
        last line end), made when not in the newer cache; None when one of its lines is not
        clean. Its object is numbered at once (a unit's new blocks are made in order, inputs
        before outputs); :meth:`forget` undoes that when the unit is read line by line."""
        b = self.blocks_old.get(piece) or self.blocks.get(piece)     # (newer: if it turned over)
        if b is None:
            head, _, part = piece.partition("\n")
            head = "O" + head
            v = self.seen.get(head) or self.value(head)
            lines = self.parts.get(part) or self.new_part(part)
            if v is None or lines is None:
                return None
            made = self.made
            if not made:
                t = self.t
                self.sizes = (len(self.keys), len(t.nodes), len(t.blk))
            made.append(piece)
            b = self.block(v, lines, True)
        blocks = self.blocks
        if len(blocks) >= CACHE_LIMIT:
            self.blocks_old, blocks = blocks, {}
            self.blocks = blocks
        blocks[piece] = b
        return b

    def block(self, v: tuple, lines: tuple, marks: bool) -> int:
        """A new block of the O line value ``v`` and the state lines ``lines`` (with their
        identity tail), its object numbered (a new id for a new identity key). A block whose
        object has the same lines, label and id as the object's first block takes that very
        node (no second instance of an object). ``marks``: the unit says the goal marks."""
        t = self.t
        lines, tail = lines
        label, oid = v[0], v[1]
        keys, nodes = self.keys, t.nodes
        n = len(keys)
        x = keys.setdefault((label,) + tail, n)
        if x == n:
            node = len(nodes)
            nodes.append((label, lines, oid, tail))
            t.obj_node.append(node)
        else:
            node = t.obj_node[x]
            f = nodes[node]
            if f[2] != oid or (f[1] is not lines and f[1] != lines):
                node = len(nodes)
                nodes.append((label, lines, oid, tail))
        b = len(t.blk)
        t.blk.append((node, v[2], v[3]))
        t.blk_obj.append(x)
        if marks and v[3]:
            self.marked.add(b)
        return b

    def forget(self) -> bool:
        """Forget the blocks (and the objects) the unit being read at once made: it is read
        line by line after all. False."""
        made = self.made
        if made:
            for piece in made:
                self.blocks.pop(piece, None)
                self.blocks_old.pop(piece, None)
            made.clear()
            keys, t = self.keys, self.t
            n_keys, n_nodes, n_blk = self.sizes
            while len(keys) > n_keys:
                keys.popitem()                   # the newest keys: this unit's
            if self.marked:
                self.marked.difference_update(range(n_blk, len(t.blk)))
            del t.obj_node[n_keys:], t.nodes[n_nodes:], t.blk[n_blk:], t.blk_obj[n_blk:]
        return False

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

    def run(self, text: str, pos: int) -> int:
        """Read the units of ``text`` from ``pos`` (the start of a unit: after a ``//`` line)
        at once, as long as each one reads cleanly (``//`` lines of empty units are passed);
        the position of the first unit that must be read line by line, or the text's end.

        A unit reads at once when its text starts with an O line, has one M line, and an O
        line right after it, and every block of it is clean (:meth:`new_block`); anything else
        (a line that warns or fails, a comment, a blank line, no outputs, the text's last unit
        without its ``//``) stops the run before that unit changed anything but the caches.
        The locals are taken again after every miss: a full cache turns over to a new dict."""
        find, startswith = text.find, text.startswith
        n = len(text)
        t = self.t
        obj = t.blk_obj.__getitem__
        add_in, add_out, add_motion = t.unit_inputs.append, t.unit_outputs.append, t.motions.append
        add_u_in, add_u_out = t.u_in.append, t.u_out.append
        made, marked = self.made, self.marked
        seen, get = self.seen.get, self.blocks.get
        while pos < n:
            if startswith("//", pos):                 # an empty unit
                pos = find("\n", pos) + 1
                continue
            end = find("\n//", pos) + 1                # the unit's text: pos..end (its last line end)
            k = find("\nM", pos, end)
            if not end or k < 0 or text[pos] != "O":
                return pos
            e = find("\n", k + 1)
            if e + 1 == end or text[e + 1] != "O" or find("\nM", e, end) >= 0:
                return pos
            motion = seen(text[k + 1:e])
            if motion is None:
                motion = self.value(text[k + 1:e])
                seen, get = self.seen.get, self.blocks.get
                if motion is None:
                    return pos
            pieces = text[pos + 1:k].split("\nO")
            ins = list(map(get, pieces))               # inputs: mostly met before (block numbers are > 0)
            if None in ins:
                ins = self.with_new(ins, pieces)
                seen, get = self.seen.get, self.blocks.get
                if ins is None:
                    return pos
            pieces = text[e + 2:end - 1].split("\nO")
            outs = list(map(get, pieces))              # outputs: mostly new
            if None in outs:
                outs = self.with_new(outs, pieces)
                seen, get = self.seen.get, self.blocks.get
                if outs is None:
                    return pos
            if made:
                made.clear()
            i = tuple(map(obj, ins))
            o = tuple(map(obj, outs))
            # each object once (a set is the cheaper test: a side rarely holds one twice)
            add_in(i if len(i) < 2 or len(set(i)) == len(i) else tuple(dict.fromkeys(i)))
            add_out(o if len(o) < 2 or len(set(o)) == len(o) else tuple(dict.fromkeys(o)))
            add_motion(motion)
            add_u_in(ins)
            add_u_out(outs)
            if marked:
                t.ident = self.ident
                self.goals += [t.node(t.blk[b][0]) for b in (*ins, *outs) if b in marked]
            pos = find("\n", end) + 1
        return pos

    def with_new(self, found: list, pieces: list[str]) -> list[int] | None:
        """``found`` (the cache's block numbers for the texts ``pieces``, None where it had
        none) with the missing blocks made; None, with what this unit made forgotten, when
        one of them is not clean."""
        new = self.new_block
        found = [b or new(p) for b, p in zip(found, pieces)]
        if None in found:
            self.forget()
            return None
        return found

    def line_unit(self, inputs: list[Block], outputs: list[Block], motion: tuple) -> None:
        """A unit read line by line: its objects as new blocks (each numbered, inputs first)."""
        t = self.t
        t.ident = ident = self.ident
        block = self.block
        sides = []
        for side in (inputs, outputs):
            bs = []
            for blk in side:
                lines = tuple(blk.states)
                at = len(t.nodes)
                b = block((blk.label, blk.oid, blk.moving, blk.mark), (lines, identity_tail(ident, lines)), False)
                node = t.blk[b][0]
                if blk.built is not None and node >= at:      # the goal mark's object is the unit's
                    t.built[node] = blk.built
                bs.append(b)
            sides.append(bs)
        ins, outs = sides
        i = tuple(map(t.blk_obj.__getitem__, ins))
        o = tuple(map(t.blk_obj.__getitem__, outs))
        t.unit_inputs.append(tuple(dict.fromkeys(i)) if len(i) > 1 else i)
        t.unit_outputs.append(tuple(dict.fromkeys(o)) if len(o) > 1 else o)
        t.motions.append(motion)
        t.u_in.append(ins)
        t.u_out.append(outs)
