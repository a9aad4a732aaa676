"""What the FOON text reader read, as numbers: its objects and units are built on first use.

The reader (:mod:`.textunits`) checks every line as it reads, and keeps each distinct object
block once, as a number: :class:`ReadTables` holds the blocks (object node, motion flag,
goal mark), the distinct object instances (label, state lines, id, identity tail), each
object id's first instance, and each unit as its M line's value and its blocks; with the
units' input and output ids, a :class:`~foon_opt.foon.Foon` is ready at once, and the
:class:`~foon_opt.model.ObjectNode` and :class:`~foon_opt.model.FunctionalUnit` values are
made only when asked for (the same values, and the same sharing of one instance among the
units that hold an object, as building them while reading).
"""
from __future__ import annotations

from itertools import accumulate

from ..model import FunctionalUnit, ObjectNode
from .textlines import no_gc

__all__ = ["ReadTables"]


class ReadTables:
    """The numbers of one reading (filled in by :class:`~.textunits.UnitReader`).

    ``blk_node``, ``blk_moving``, ``blk_mark``: each block's node, motion flag and goal mark,
    from number 1 (0 is unused, so that every block number is true); ``blk_obj``: each block's
    object id. ``nodes``: each distinct
    object instance as (label, state lines, file id, identity tail); ``obj_node``: each object
    id's first node (the FOON's object). ``motions``: each unit's M line value (label, the
    fields after it, motion id); ``u_blocks``: the blocks of every unit in a row (its inputs,
    then its outputs, unit by unit), ``u_sizes``: how many blocks each side holds (two numbers a
    unit: one list of numbers, not two tuples a unit); ``unit_inputs``/``unit_outputs``:
    its object ids, each once. ``built``: nodes made before the end (goal marks).
    """

    def __init__(self, name: str):
        self.name = name
        self.ident = "course"
        self.blk_node: list[int] = [-1]
        self.blk_moving: list[bool] = [False]
        self.blk_mark: list[str] = [""]
        self.blk_obj: list[int] = [-1]
        self.nodes: list[tuple] = []
        self.obj_node: list[int] = []
        self.built: dict[int, ObjectNode] = {}
        self.motions: list[tuple] = []
        self.u_blocks: list[int] = []
        self.u_sizes: list[int] = []
        self.unit_inputs: list[tuple[int, ...]] = []
        self.unit_outputs: list[tuple[int, ...]] = []
        self.made: list[ObjectNode] | None = None
        self.released = False

    def node(self, n: int) -> ObjectNode:
        """The object instance of node ``n`` (made once)."""
        if self.made is not None:
            return self.made[n]
        o = self.built.get(n)
        if o is None:
            label, lines, oid, tail = self.nodes[n]
            o = self.built[n] = ObjectNode(label, lines, self.ident, oid, tail)
        return o

    def all_nodes(self) -> list[ObjectNode]:
        """Every object instance, by node number."""
        made = self.made
        if made is None:
            built, ident = self.built.get, self.ident
            made = self.made = [built(n) or ObjectNode(label, lines, ident, oid, tail)
                                for n, (label, lines, oid, tail) in enumerate(self.nodes)]
            self.built = {}
        return made

    def objects(self) -> list[ObjectNode]:
        """The distinct objects in id order (each one's first instance)."""
        nodes = self.all_nodes()
        return [nodes[n] for n in self.obj_node]

    def units(self, kept: list[int] | None = None, release: bool = False) -> list[FunctionalUnit]:
        """The units (those at the positions ``kept``, or all); a unit's four flag and mark
        tuples repeat (all False, all ""): one shared copy of each four. ``release`` lets go of
        what the units are made from as they are made, so that the new objects take its memory
        (on the 1e6-unit FOON-shaped file the tables are as large as the FOON's objects and
        units; holding both was 0.5 GB more at the peak); the tables then serve no other build."""
        if self.released:
            raise RuntimeError("internal error: the read tables were let go by an earlier build")
        nodes = self.all_nodes()
        if kept is not None and 8 * len(kept) < len(self.motions):     # a few units: their blocks only
            blk_node, blk_moving, blk_mark = self.blk_node, self.blk_moving, self.blk_mark

            def field(b: int) -> tuple:
                return nodes[blk_node[b]], blk_moving[b], blk_mark[b]
        else:
            fields = [None, *zip(map(nodes.__getitem__, self.blk_node[1:]), self.blk_moving[1:], self.blk_mark[1:])]
            field = fields.__getitem__
        if release:
            self.released = True
            self.nodes = self.blk_node = self.blk_moving = self.blk_mark = self.blk_obj = None
        same: dict[tuple, tuple] = {}
        name, motions, blocks = self.name, self.motions, self.u_blocks
        at = [0, *accumulate(self.u_sizes)]     # where each side's blocks start in u_blocks
        if release:
            self.u_blocks = self.u_sizes = None
        empty = ((), (), ())
        units = []
        for p in range(len(motions)) if kept is None else kept:
            a, b, c = at[2 * p], at[2 * p + 1], at[2 * p + 2]
            in_nodes, in_moving, in_marks = zip(*map(field, blocks[a:b])) if b > a else empty
            out_nodes, out_moving, out_marks = zip(*map(field, blocks[b:c])) if c > b else empty
            flags = (in_moving, out_moving, in_marks, out_marks)
            flags = same.setdefault(flags, flags)
            label, times, mid = motions[p]
            units.append(FunctionalUnit(in_nodes, label, out_nodes, flags[0], flags[1], times, name, mid,
                                        flags[2], flags[3]))
            if release:
                motions[p] = None
        return units

    def numbered(self) -> tuple[dict[ObjectNode, int], list[tuple[int, ...]], list[tuple[int, ...]]]:
        """The distinct objects (object -> id, in id order) and each unit's input and output ids."""
        objects = self.objects()
        return dict(zip(objects, range(len(objects)))), self.unit_inputs, self.unit_outputs

    def some_units(self, positions: list[int]) -> list[FunctionalUnit]:
        """The units at ``positions`` alone (the tables stay for the full build)."""
        with no_gc():
            return self.units(positions)

    def build_objects(self) -> dict:
        """The objects and their ids alone (the units later, by :meth:`build`, hold these)."""
        with no_gc():
            object_id, _, _ = self.numbered()
            return {"objects": list(object_id), "object_id": object_id}

    def build(self, kept: list[int] | None) -> dict:
        """The units at ``kept`` (all for None), the objects and their ids, as a
        :meth:`~foon_opt.foon.Foon.from_ids` builder gives them."""
        # many new objects and no cycles (see no_gc): on the 1e6-unit file 11.5 s -> 4.3 s
        with no_gc():
            object_id, _, _ = self.numbered()
            return {"units": self.units(kept, release=True), "objects": list(object_id), "object_id": object_id}
