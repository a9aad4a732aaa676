"""The unit side of the FOON text reader: what a reading found, and the units read many at once.

:class:`UnitReader` holds what one reading found, as the numbers of
:class:`~.texttables.ReadTables` (blocks, object instances, units; objects and units are
built on first use), and reads runs of units at once while they read cleanly:
:meth:`UnitReader.run` takes a window of the text (at most 64 KB: what a window makes stays in
the processor's caches while it is read), cuts it into units at each ``//`` line followed by
an O line (one ``str.split``), each unit at its ``M`` line and the O line after it and each
side at its ``O`` lines, and looks every object block of the window up by its raw text, each
step one pass in C over all the window's units or blocks (no Python loop over its lines or
units); what a window's units hold is kept as one list of block numbers and the size of each
side (not two tuples a unit). The blocks met for the first time are read together: their
first lines are looked up by the text after the ``O`` (most are known), their distinct new
lines are checked at once (:meth:`~.textvalues.LineValues.line_values`), then their distinct
S-line groups (their identity tails at once: :func:`~foon_opt.model.identity_tails`), then
each new block is numbered, in order of first use. The first unit with anything unusual (a line
that warns or fails, a comment, a blank line, a ``//`` line inside it, a unit without outputs,
a second ``M``) ends the run before it changed anything but the caches (a clean line's value
never changes within a reading), and :mod:`.text` reads that unit line by line, with the very
warnings and errors a line-by-line reading gives.

The window grows while the units read cleanly and starts small again after a unit read line
by line, so that a file with many such units is not cut again and again. The caches are
bounded (:data:`CACHE_LIMIT` entries, two generations, turned over between windows): a huge
file whose blocks are all distinct keeps a bounded cache, and an evicted block read again
takes the very object instance a unit took before (the same lines, label and id), found by
its key.
"""
from __future__ import annotations

from bisect import bisect_right
from itertools import accumulate, chain, compress, count, filterfalse, repeat
from operator import is_, itemgetter, lt

from ..identity import identity_tail, identity_tails
from ..model import ObjectNode
from .textlines import Block
from .texttables import ReadTables
from .textvalues import LineValues

__all__ = ["CACHE_LIMIT", "UnitReader"]

#: Entries of one generation of the line, block, M-line and S-lines caches; the older generation is
#: dropped when the newer one is full at the start of a window (memory stays bounded on files
#: of millions of units: the 1e6-unit FOON-shaped file has 1.24 million distinct blocks).
CACHE_LIMIT = 1 << 16
#: The first and the largest window of text read at once (characters).
WINDOW, MAX_WINDOW = 1 << 13, 1 << 16
_FIRST, _SECOND, _THIRD, _FOURTH = itemgetter(0), itemgetter(1), itemgetter(2), itemgetter(3)


def _misses(keys, cur: dict, old: dict) -> list:
    """The ``keys`` in neither cache generation; those in the older one are copied to the newer."""
    miss = list(filterfalse(cur.__contains__, keys))
    if miss and old:
        get, still = old.get, []
        for k in miss:
            v = get(k)
            if v is None:
                still.append(k)
            else:
                cur[k] = v
        miss = still
    return miss


def _each_once(objects: tuple[int, ...], sizes: list[int]) -> list[tuple]:
    """Each side's object ids (``objects``: all of them in a row, ``sizes``: how many each side
    holds), each once (a side rarely holds one twice: one test for all)."""
    at = [0, *accumulate(sizes)]
    sides = list(map(objects.__getitem__, map(slice, at[:-1], at[1:])))     # tuples: smaller than lists
    once = list(map(len, map(set, sides)))
    if sum(once) < len(objects):            # (the few sides at fault alone)
        for i in compress(count(), map(lt, once, sizes)):
            sides[i] = tuple(dict.fromkeys(sides[i]))
    return sides


class UnitReader(LineValues):
    """What one reading found, and the reading of blocks into units."""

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
        self.keys: dict[tuple[str, tuple], int] = {}     # (label, identity tail) -> object id
        self.marked: set[int] = set()          # blocks with a goal mark (read at once)
        self.window = WINDOW
        # a line -> its value, for lines that read without a warning (their value never
        # changes: the dialect, the id convention and the identity rule are fixed by the first
        # record, and the mixed-ids warning is given once); an O block's text (without its
        # first "O" and its last line end) -> its block number
        self.seen: dict[str, tuple] = {}
        self.seen_old: dict[str, tuple] = {}
        self.blocks: dict[str, int] = {}
        self.blocks_old: dict[str, int] = {}
        # an M line's text after its "M" -> the line's value; an O line's text after its "O" ->
        # the line's value (a block's first line: looked up without making the line again)
        self.acts: dict[str, tuple] = {}
        self.acts_old: dict[str, tuple] = {}
        self.heads: dict[str, tuple] = {}
        self.heads_old: dict[str, tuple] = {}
        # a block's S lines (their text) -> (the state lines, their identity tail)
        self.parts: dict[str, tuple] = {}
        self.parts_old: dict[str, tuple] = {}
        self.sorted_items: dict[tuple, tuple] = {}      # (identity_tails': dropped with a generation of parts)

    # -- the caches -----------------------------------------------------------------------------
    def remember(self, line: str, value: tuple) -> None:
        """Keep a clean line's value (a line read line by line)."""
        seen = self.seen
        if len(seen) >= CACHE_LIMIT:
            self.seen_old, seen = seen, {}
            self.seen = seen
        seen[line] = value

    def turn_over(self) -> None:
        """Start a new generation of each full cache (between windows)."""
        if len(self.seen) >= CACHE_LIMIT:
            self.seen_old, self.seen = self.seen, {}
        if len(self.blocks) >= CACHE_LIMIT:
            self.blocks_old, self.blocks = self.blocks, {}
        if len(self.parts) >= CACHE_LIMIT:
            self.parts_old, self.parts, self.sorted_items = self.parts, {}, {}
        if len(self.acts) >= CACHE_LIMIT:
            self.acts_old, self.acts = self.acts, {}
        if len(self.heads) >= CACHE_LIMIT:
            self.heads_old, self.heads = self.heads, {}

    def learn_lines(self, lines) -> bool:
        """The values of the distinct ``lines`` in the newer line cache (the clean ones); whether
        every one of them is clean."""
        miss = _misses(lines, self.seen, self.seen_old)
        if not miss:
            return True
        seen, values = self.seen, self.line_values(miss)
        if None not in values:
            seen.update(zip(miss, values))
            return True
        for line, v in zip(miss, values):
            if v is not None:
                seen[line] = v
        return False

    def keep_tagged(self, texts: list[str], lines: list[str], cache: dict) -> None:
        """Keep the values of the clean ``lines`` (learnt; each a tag and one of ``texts``) in
        ``cache``, by their ``texts``."""
        seen = self.seen
        for a, line in zip(texts, lines):
            v = seen.get(line)
            if v is not None:
                cache[a] = v

    def learn_blocks(self, heads: list[str], parts: list[str]) -> None:
        """The values of new blocks' O lines (``heads``, each without its "O") and S-line groups
        (``parts``, each their text) in the O-line and S-lines caches; a group with a line that
        is not clean (or not an S line) is left out."""
        miss = _misses(dict.fromkeys(parts), self.parts, self.parts_old)
        ident, store = self.ident, self.parts
        if "" in miss:
            store[""] = ((), identity_tail(ident, ()))
        groups = [q for q in miss if q]
        joined = "\n".join(groups)
        # S lines only: every line starts with "S" (one test of all the groups, then of each one)
        if joined and (joined[0] != "S" or joined.count("\nS") != joined.count("\n")):
            groups = [q for q in groups if q[0] == "S" and q.count("\nS") == q.count("\n")]
            joined = "\n".join(groups)
        heads = _misses(dict.fromkeys(heads), self.heads, self.heads_old)
        lines = ["O" + h for h in heads]
        split = list(map(str.split, groups, repeat("\n")))         # each group's lines (cut once)
        clean = self.learn_lines(dict.fromkeys(chain(lines, chain.from_iterable(split))))
        self.keep_tagged(heads, lines, self.heads)
        values = list(map(tuple, map(map, repeat(self.seen.get), split)))
        if not clean and any(map(tuple.__contains__, values, repeat(None))):     # (a line not clean)
            kept = [(q, v) for q, v in zip(groups, values) if None not in v]
            groups, values = [q for q, _ in kept], [v for _, v in kept]
        store.update(zip(groups, zip(values, identity_tails(ident, values, self.sorted_items))))

    # -- units at once ----------------------------------------------------------------------------
    def run(self, text: str, pos: int) -> int:
        """Read the units of ``text`` from ``pos`` (the start of a unit: after a ``//`` line) at
        once, window by window, as long as each one reads cleanly; the position of the first
        unit that must be read line by line (one that does not start with an O line, the text's
        last unit without its ``//`` line, anything :meth:`units` refuses), or the text's end."""
        n = len(text)
        while pos < n:
            if text[pos] != "O":
                return pos
            end = text.rfind("\n//\n", pos, pos + self.window)
            if end < 0:
                if pos + self.window >= n:
                    return pos
                self.window *= 2                  # a unit longer than the window
                continue
            self.turn_over()
            # each unit without its first "O"; a "//" line followed by anything but an O line
            # stays inside a unit, which then is read line by line
            units = text[pos + 1:end].split("\n//\nO")
            done = self.units(units, text.count("\n//", pos, end) == len(units) - 1)
            if done < len(units):
                self.window = WINDOW
                return pos + sum(map(len, units[:done])) + 5 * done
            self.window = min(self.window * 2, MAX_WINDOW)
            pos = end + 4
        return pos

    def units(self, units: list[str], cut_clean: bool) -> int:
        """Read ``units`` (texts between ``//`` lines, each without its first "O") at once, in
        order, up to the first that must be read line by line; how many were read
        (``cut_clean``: no unit holds a ``//`` line).

        A unit reads at once when it has no ``//`` line, has an M line and an O line right
        after it, its M line is clean, and every block of it is clean (its O line and its S
        lines only: :meth:`learn_blocks`; a block with a second M line, a comment or a blank
        line is not). The new blocks of the units read are numbered in order of
        first use (inputs before outputs, unit by unit), as a line-by-line reading numbers them."""
        cut = list(map(str.partition, units, repeat("\nM")))
        rest = list(map(str.partition, map(_THIRD, cut), repeat("\nO")))     # the M line's end, an O line
        tails = list(map(_FIRST, rest))
        done = len(units)
        # (each test one pass in C; the unit at fault is looked for only when one fails; a
        # second M line is inside an output block, which then is not clean)
        if not (cut_clean and all(map(_SECOND, cut)) and all(map(_SECOND, rest))
                and not any(map(str.__contains__, tails, repeat("\n")))):
            done = [not c[1] or not r[1] or "\n" in r[0] or "\n//" in u
                    for u, c, r in zip(units, cut, rest)].index(True)
        motions = list(map(self.acts.get, tails[:done]))
        if None in motions:
            motions = self.new_motions(tails[:done], motions)
            if None in motions:
                done = motions.index(None)
                del motions[done:]
        sides: list = [None] * (2 * done)       # each unit's inputs, then its outputs
        sides[::2] = map(str.split, map(_FIRST, cut[:done]), repeat("\nO"))
        sides[1::2] = map(str.split, map(_THIRD, rest[:done]), repeat("\nO"))
        flat = list(chain.from_iterable(sides))  # every block of the window, in order
        new = _misses(dict.fromkeys(flat), self.blocks, self.blocks_old)
        if new:
            made = self.new_blocks(new, sides)
            if made < done:
                done = made
                del motions[done:], sides[2 * done:]
                del flat[sum(map(len, sides)):]
        blocks = list(map(self.blocks.__getitem__, flat))
        t = self.t
        sizes = list(map(len, sides))
        each = _each_once(tuple(map(t.blk_obj.__getitem__, blocks)), sizes)
        t.unit_inputs += each[::2]
        t.unit_outputs += each[1::2]
        t.motions += motions
        t.u_blocks += blocks
        t.u_sizes += sizes
        marked = self.marked
        if marked:
            t.ident = self.ident
            self.goals += [t.node(t.blk_node[b]) for b in blocks if b in marked]
        return done

    def new_motions(self, tails: list[str], motions: list) -> list:
        """The values of the M lines whose texts after the "M" are ``tails`` (``motions``: those
        found in the M-line cache, None elsewhere); None for a line that is not clean."""
        acts = self.acts
        miss = _misses(dict.fromkeys(compress(tails, map(is_, motions, repeat(None)))), acts, self.acts_old)
        lines = ["M" + a for a in miss]
        self.learn_lines(dict.fromkeys(lines))
        self.keep_tagged(miss, lines, acts)
        return list(map(acts.get, tails))

    def new_blocks(self, new: list[str], sides: list[list[str]]) -> int:
        """Number the blocks ``new`` (texts, in order of first use in ``sides``: each unit's
        inputs, then its outputs) and keep them in the block cache; how many units of ``sides``
        may be read at once: all of them, or those before the first unit with a block that is
        not clean (whose new blocks, and the later ones, are left unmade)."""
        cut = list(map(str.partition, new, repeat("\n")))
        heads, parts = list(map(_FIRST, cut)), list(map(_THIRD, cut))
        self.learn_blocks(heads, parts)
        values = list(map(self.heads.get, heads))
        lines = list(map(self.parts.get, parts))
        units = len(sides) // 2
        if None in values or None in lines:
            first = min(values.index(None) if None in values else len(new),
                        lines.index(None) if None in lines else len(new))
            flat = list(chain.from_iterable(sides))
            where = flat.index(new[first])          # its first use: in which unit?
            ends = list(accumulate(map(len, sides)))
            units = bisect_right(ends, where) // 2
            before = set(flat[:ends[2 * units - 1]] if units else ())
            made = 0                                # the new blocks first used before that unit
            while made < first and new[made] in before:
                made += 1
            new, values, lines = new[:made], values[:made], lines[:made]
        self.blocks.update(zip(new, self.number(values, lines)))
        return units

    def number(self, values: list[tuple], lines: list[tuple]) -> range:
        """New blocks of these O line values and state lines (with their identity tail), their
        objects numbered (a new id for a new identity key); their numbers. A block whose object
        has the same lines, label and id as the object's first block takes that very node (no
        second instance of an object)."""
        t = self.t
        nodes, obj_node, blk_obj = t.nodes, t.obj_node, t.blk_obj
        first = len(blk_obj)
        number = self.keys.setdefault
        n = len(self.keys)
        ids: list[int] = []
        own: list[tuple[int, int]] = []     # (block, node): a block whose object's first node is not its own
        add_id, add_first, add = ids.append, obj_node.append, nodes.append
        for (label, oid, _, _), (states, tail) in zip(values, lines):
            x = number((label, tail), n)    # (a key's tuple hash is not kept: one look-up)
            if x == n:                      # a new object: its first block
                n += 1
                add_first(len(nodes))
                add((label, states, oid, tail))
            else:
                f = nodes[obj_node[x]]
                if f[2] != oid or (f[1] is not states and f[1] != states):
                    own.append((len(ids), len(nodes)))     # (this block's place in ids)
                    add((label, states, oid, tail))
            add_id(x)
        # each block's node: its object's first node, but for the blocks of their own node
        made = list(map(obj_node.__getitem__, ids))
        for i, node in own:
            made[i] = node
        t.blk_node += made
        blk_obj += ids
        t.blk_moving += map(_THIRD, values)
        marks = list(map(_FOURTH, values))
        t.blk_mark += marks
        if any(marks):
            self.marked.update(compress(count(first), marks))
        return range(first, len(blk_obj))

    def line_unit(self, inputs: list[Block], outputs: list[Block], motion: tuple) -> None:
        """A unit read line by line: its objects as new blocks (each numbered, inputs first)."""
        t = self.t
        t.ident = ident = self.ident
        number = self.number
        sides = []
        for side in (inputs, outputs):
            bs = []
            for blk in side:
                lines = tuple(blk.states)
                at = len(t.nodes)
                b, = number([(blk.label, blk.oid, blk.moving, blk.mark)], [(lines, identity_tail(ident, lines))])
                node = t.blk_node[b]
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
        t.u_blocks += ins
        t.u_blocks += outs
        t.u_sizes += (len(ins), len(outs))
