"""The universal FOON: merged, de-duplicated units with integer ids and sparse incidence.

Load once, query many times: every retriever works on the integer arrays here and never
scans lists of objects.
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .model import FunctionalUnit, ObjectNode


@dataclass(eq=False)
class Foon:
    """A universal FOON built from units in order; duplicate units are dropped.

    Object ids follow first appearance (inputs before outputs, unit by unit), unit ids
    follow FOON order, so that ties everywhere break by a stable index.

    >>> from foon_opt.model import ObjectNode as O, FunctionalUnit as U
    >>> cup, tea = O.make("cup", ["empty"]), O.make("cup", ingredients=["tea"])
    >>> f = Foon.from_units([U((cup,), "pour", (tea,)), U((cup,), "pour", (tea,))])
    >>> f.n_units, f.n_objects, f.producers[f.object_id[tea]]
    (1, 2, (0,))
    """

    units: list[FunctionalUnit]
    objects: list[ObjectNode]
    object_id: dict[ObjectNode, int]
    unit_inputs: list[tuple[int, ...]]
    unit_outputs: list[tuple[int, ...]]
    producers: list[tuple[int, ...]]
    consumers: list[tuple[int, ...]]
    duplicates_dropped: int = 0
    sources: list[str] = field(default_factory=list)

    @classmethod
    def from_units(cls, units: Iterable[FunctionalUnit], sources: Iterable[str] = ()) -> "Foon":
        kept: list[FunctionalUnit] = []
        seen: set[FunctionalUnit] = set()
        dropped = 0
        for u in units:
            if u in seen:
                dropped += 1
                continue
            seen.add(u)
            kept.append(u)
        object_id: dict[ObjectNode, int] = {}
        ins: list[tuple[int, ...]] = []
        outs: list[tuple[int, ...]] = []
        for u in kept:
            ins.append(tuple(dict.fromkeys(object_id.setdefault(o, len(object_id)) for o in u.inputs)))
            outs.append(tuple(dict.fromkeys(object_id.setdefault(o, len(object_id)) for o in u.outputs)))
        prod: list[list[int]] = [[] for _ in object_id]
        cons: list[list[int]] = [[] for _ in object_id]
        for uid, (i, o) in enumerate(zip(ins, outs)):
            for x in o:
                prod[x].append(uid)
            for x in i:
                cons[x].append(uid)
        return cls(kept, list(object_id), object_id, ins, outs,
                   [tuple(p) for p in prod], [tuple(c) for c in cons], dropped, list(sources))

    @classmethod
    def merge(cls, foons: Iterable["Foon"]) -> "Foon":
        """Union of several FOONs (subgraphs) with duplicate units removed."""
        foons = list(foons)
        merged = cls.from_units((u for f in foons for u in f.units), [s for f in foons for s in f.sources])
        merged.duplicates_dropped += sum(f.duplicates_dropped for f in foons)
        return merged

    # -- sizes and lookups --------------------------------------------------------------------
    @property
    def n_units(self) -> int:
        return len(self.units)

    @property
    def n_objects(self) -> int:
        return len(self.objects)

    @cached_property
    def motions(self) -> list[str]:
        """Distinct motion names (``*`` stripped), in first-use order."""
        return list(dict.fromkeys(u.motion_name for u in self.units))

    @cached_property
    def by_label(self) -> dict[str, list[int]]:
        out: dict[str, list[int]] = {}
        for i, o in enumerate(self.objects):
            out.setdefault(o.label, []).append(i)
        return out

    def id_of(self, obj: ObjectNode) -> int | None:
        return self.object_id.get(obj)

    @cached_property
    def leaves(self) -> list[int]:
        """Objects that no unit produces."""
        return [i for i, p in enumerate(self.producers) if not p]

    @cached_property
    def self_loops(self) -> list[int]:
        """Units that take an object (not a bare tool) and give it back unchanged."""
        return [u for u, unit in enumerate(self.units) if unit.loop_objects]

    def official_kitchen(self) -> frozenset[ObjectNode]:
        """The default kitchen of the official FOON code.

        Every object no unit produces, plus every object some unit consumes whose states
        all lie in {empty, off, off (ready), clean, whole, unpeeled, clove} (FORMATS.md).
        """
        raw = {"empty", "off", "off (ready)", "clean", "whole", "unpeeled", "clove"}
        return frozenset(o for i, o in enumerate(self.objects)
                         if not self.producers[i] or (self.consumers[i] and set(o.states) <= raw))

    # -- matrices for the optimisation models -------------------------------------------------
    def _incidence(self, lists: list[tuple[int, ...]]):
        from scipy import sparse

        rows = np.fromiter((x for l in lists for x in l), dtype=np.int64)
        cols = np.repeat(np.arange(len(lists)), [len(l) for l in lists])
        return sparse.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(self.n_objects, len(lists)))

    @cached_property
    def input_matrix(self):
        """Sparse objects x units matrix, 1 where the object is an input of the unit."""
        return self._incidence(self.unit_inputs)

    @cached_property
    def output_matrix(self):
        """Sparse objects x units matrix, 1 where the object is an output of the unit."""
        return self._incidence(self.unit_outputs)

    def cycles(self, limit: int = 1000) -> dict:
        """Strongly connected components of the object graph (object -> unit -> object)."""
        import networkx as nx

        g = nx.DiGraph()
        g.add_nodes_from(range(self.n_objects))
        for u in range(self.n_units):
            for a in self.unit_inputs[u]:
                for b in self.unit_outputs[u]:
                    if a != b:
                        g.add_edge(a, b)
        sccs = sorted((c for c in nx.strongly_connected_components(g) if len(c) > 1), key=len, reverse=True)
        return {"components": len(sccs), "largest": len(sccs[0]) if sccs else 0,
                "objects_on_cycles": sum(len(c) for c in sccs)}
