"""The format of a cache entry (:mod:`.cache`): a JSON header and one block of integer arrays
(int32 when every number fits, else int64).

No pickle: nothing in an entry is ever executed. :func:`dump_foon` writes a FOON as an entry,
:func:`load_foon` checks every shape, offset and id of an entry and rebuilds the same
:class:`~foon_opt.foon.Foon` (its lists of ids, objects and units made on first use); a CRC-32
of the block catches a damaged file (a checksum, not a guard against a hand-made entry: only
this user can write one, and its every id is checked anyway), and anything that does not check
out is a ``ValueError``.
"""
from __future__ import annotations

import json
import zlib
from collections.abc import Sequence

from ..foon import DeferredFoon, Foon, Later
from ..identity import StateLine
from ..model import FunctionalUnit, ObjectNode
from .textlines import no_gc

__all__ = ["CACHE_VERSION", "dump_foon", "load_foon", "rows_of"]

#: Bumped whenever the layout of an entry changes (entries of another version are not read).
CACHE_VERSION = 3          # 3: the files' source URLs


# -- the entry: a Foon as numpy arrays and JSON -------------------------------------------------

_MAGIC = b"FOONOPT-CACHE\n"
#: The integer arrays of an entry, in order (each a run of the one int64 block after the JSON).
_ARRAYS = ("line_word", "line_kind", "line_value", "line_sid", "ing_ptr", "ing_idx",
           "node_label", "node_oid", "node_obj", "node_ptr", "node_line", "objects",
           "u_motion", "u_source", "u_mid", "u_times", "in_ptr", "in_node", "in_moving", "in_mark",
           "out_ptr", "out_node", "out_moving", "out_mark", "t_ptr", "t_idx", "goals", "gf_obj", "gf_name")
_KINDS = ("", "[", "{")


def dump_foon(foon: Foon, warnings: Sequence[str]) -> bytes | None:
    """The FOON as one entry: a JSON header (the strings, the annotations, the warnings) and
    its integer tables as one little-endian int32 (or int64) array (None when it cannot be stored exactly).

    Every distinct object instance (the objects a unit holds keep their own lines and ids,
    which may differ from the FOON's first-seen object of the same identity) and every
    distinct state line is stored once; units refer to them by number. ``-1`` stands for None.
    """
    import numpy as np

    ident = foon.identity
    strings: dict[str, int] = {}
    lines: dict[StateLine, int] = {}
    nodes: dict[int, int] = {}
    a: dict[str, list[int]] = {k: [] for k in _ARRAYS}
    a["ing_ptr"].append(0)
    a["node_ptr"].append(0)
    for k in ("in_ptr", "out_ptr", "t_ptr"):
        a[k].append(0)

    def s(x: str) -> int:
        i = strings.get(x)
        if i is None:
            i = strings[x] = len(strings)
        return i

    def node(o: ObjectNode) -> int:
        i = nodes.get(id(o))
        if i is None:
            if o.identity != ident or (o.oid is not None and o.oid < 0):
                raise ValueError("not storable")
            for ln in o.lines:
                j = lines.get(ln)
                if j is None:
                    j = lines[ln] = len(a["line_word"])
                    a["line_word"].append(s(ln.word))
                    a["line_kind"].append(_KINDS.index(ln.kind))
                    if ln.kind == "{":
                        a["line_value"].append(len(a["ing_ptr"]) - 1)
                        a["ing_idx"].extend(s(x) for x in ln.value)
                        a["ing_ptr"].append(len(a["ing_idx"]))
                    else:
                        a["line_value"].append(s(ln.value))
                    if ln.sid is not None and ln.sid < 0:
                        raise ValueError("not storable")
                    a["line_sid"].append(-1 if ln.sid is None else ln.sid)
                a["node_line"].append(j)
            a["node_ptr"].append(len(a["node_line"]))
            i = nodes[id(o)] = len(a["node_label"])
            a["node_label"].append(s(o.label))
            a["node_oid"].append(-1 if o.oid is None else o.oid)
            a["node_obj"].append(foon.object_id[o])
        return i

    try:
        a["objects"] = [node(o) for o in foon.objects]
        for u in foon.units:
            a["u_motion"].append(s(u.motion))
            a["u_source"].append(-1 if u.source is None else s(u.source))
            if u.motion_id is not None and u.motion_id < 0:
                raise ValueError("not storable")
            a["u_mid"].append(-1 if u.motion_id is None else u.motion_id)
            a["u_times"].append(u.times is not None)
            a["t_idx"].extend(s(t) for t in u.times or ())
            a["t_ptr"].append(len(a["t_idx"]))
            for side, objs, moving, marks in (("in", u.inputs, u.input_moving, u.input_marks),
                                              ("out", u.outputs, u.output_moving, u.output_marks)):
                if len(moving) != len(objs) or len(marks) != len(objs):
                    raise ValueError("not storable")
                a[f"{side}_node"].extend(node(o) for o in objs)
                a[f"{side}_moving"].extend(map(int, moving))
                a[f"{side}_mark"].extend(map(s, marks))
                a[f"{side}_ptr"].append(len(a[f"{side}_node"]))
        a["goals"] = [foon.object_id[g] for g in foon.goals]
        for g, name in foon.goal_files.items():
            a["gf_obj"].append(foon.object_id[g])
            a["gf_name"].append(s(name))
    except (ValueError, KeyError):
        return None
    spans, at = {}, 0
    for k in _ARRAYS:
        spans[k] = [at, len(a[k])]
        at += len(a[k])
    flat = np.array([x for k in _ARRAYS for x in a[k]], dtype="<i8")
    # int32 when every number fits (ids from the file may not): half the bytes to read and hash
    dtype = "<i4" if flat.size == 0 or (int(flat.min()) >= -(1 << 31) and int(flat.max()) < 1 << 31) else "<i8"
    blob = flat.astype(dtype).tobytes()
    head = json.dumps({"version": CACHE_VERSION, "identity": ident, "strings": list(strings), "spans": spans,
                       "dtype": dtype,
                       "dropped": foon.duplicates_dropped, "sources": list(foon.sources),
                       "source_urls": list(foon.source_urls),
                       "dialects": list(foon.dialects), "warnings": list(warnings),
                       "blob_crc32": zlib.crc32(blob)}, separators=(",", ":")).encode()
    pad = -(len(_MAGIC) + 16 + len(head)) % 8
    return _MAGIC + f"{len(head):016d}".encode() + head + b" " * pad + blob


class _Bad(Exception):
    """An entry that is not what :func:`dump_foon` writes."""


def _check(ok, what: str) -> None:
    if not ok:
        raise _Bad(what)


def load_foon(data: bytes) -> tuple[Foon, list[str]]:
    """The FOON and the warnings of an entry :func:`dump_foon` wrote; :class:`ValueError` for
    anything else. Every table is checked (sizes, id ranges, offsets, the block's CRC-32)
    before it is used; the FOON's ids are ready, its objects and units are built on first use."""
    try:
        return _decode(data)
    except (_Bad, ValueError, TypeError, KeyError, IndexError, AttributeError, RecursionError,
            OverflowError, UnicodeDecodeError) as e:
        raise ValueError(f"not a foon_opt cache entry ({type(e).__name__}: {str(e)[:80]})") from None


def _decode(data: bytes) -> tuple[Foon, list[str]]:
    import numpy as np

    m = len(_MAGIC)
    _check(data[:m] == _MAGIC, "no magic")
    n = int(data[m:m + 16])
    _check(0 < n < len(data), "bad header size")
    head = json.loads(data[m + 16:m + 16 + n].decode("ascii"))
    _check(type(head) is dict and head.get("version") == CACHE_VERSION, "wrong version")
    start = m + 16 + n + (-(m + 16 + n) % 8)
    blob = memoryview(data)[start:]        # no copy
    _check(zlib.crc32(blob) == head["blob_crc32"], "damaged")
    ident, strings, spans = head["identity"], head["strings"], head["spans"]
    _check(ident in ("course", "official") and type(strings) is list and set(map(type, strings)) <= {str},
           "bad header")
    _check(type(spans) is dict and set(spans) == set(_ARRAYS), "bad spans")
    _check(head["dtype"] in ("<i4", "<i8"), "bad dtype")
    # a view, not a copy (int32 entries stay int32: the one product that could overflow,
    # unit * n_objects in _side_ids, is taken in int64)
    flat = np.frombuffer(blob, dtype=head["dtype"])
    arr = {}
    for k in _ARRAYS:
        at, size = spans[k]
        _check(type(at) is int and type(size) is int and 0 <= at and 0 <= size and at + size <= flat.size, k)
        arr[k] = flat[at:at + size]
    ns, nl, nn = len(strings), arr["line_word"].size, arr["node_label"].size
    no, nu = arr["objects"].size, arr["u_motion"].size

    def within(names, hi, lo=0):
        for k in names:
            x = arr[k]
            _check(x.size == 0 or (int(x.min()) >= lo and int(x.max()) < hi), k)

    def ptr(k, size, target):
        x = arr[k]
        _check(x.size == size + 1 and x[0] == 0 and x[-1] == target and bool(np.all(np.diff(x) >= 0)), k)

    for k, size in (("line_kind", nl), ("line_value", nl), ("line_sid", nl), ("node_oid", nn), ("node_obj", nn),
                    ("u_source", nu), ("u_mid", nu), ("u_times", nu)):
        _check(arr[k].size == size, k)
    within(("line_word", "ing_idx", "node_label", "in_mark", "out_mark", "t_idx", "gf_name"), ns)
    within(("u_motion",), ns)
    within(("u_source",), ns, -1)
    within(("line_kind",), 3)
    within(("u_times", "in_moving", "out_moving"), 2)
    within(("node_line",), nl)
    within(("objects", "in_node", "out_node"), nn)
    within(("node_obj", "goals", "gf_obj"), no)
    within(("line_sid", "node_oid", "u_mid"), 1 << 62, -1)
    ptr("ing_ptr", int((arr["line_kind"] == 2).sum()), arr["ing_idx"].size)
    ptr("node_ptr", nn, arr["node_line"].size)
    for side in ("in", "out"):
        ptr(f"{side}_ptr", nu, arr[f"{side}_node"].size)
        _check(arr[f"{side}_moving"].size == arr[f"{side}_node"].size == arr[f"{side}_mark"].size, side)
    ptr("t_ptr", nu, arr["t_idx"].size)
    _check(arr["gf_obj"].size == arr["gf_name"].size, "goal files")
    plain = arr["line_kind"] != 2
    within_plain = arr["line_value"][plain]
    _check(within_plain.size == 0 or (int(within_plain.min()) >= 0 and int(within_plain.max()) < ns), "line values")
    ing_rows = arr["line_value"][~plain]
    _check(bool(np.array_equal(ing_rows, np.arange(ing_rows.size))), "ingredient rows")
    objects = arr["objects"]
    _check(bool(np.array_equal(arr["node_obj"][objects], np.arange(no))), "objects")
    dropped, sources, dialects, warnings = head["dropped"], head["sources"], head["dialects"], head["warnings"]
    urls = head["source_urls"]
    _check(type(dropped) is int and type(urls) is list and all(type(x) is str for x in (*sources, *urls, *dialects,
                                                                                   *warnings)),
           "annotations")
    # the FOON's integer structure, from the units' own objects (node -> object id), in numpy;
    # its lists of tuples are made on first use (most uses need two of the four, or none)
    sides = {}

    def side(name: str):
        got = sides.get(name)
        if got is None:
            got = sides[name] = _side_ids(np, arr["node_obj"][arr[f"{name}_node"]], arr[f"{name}_ptr"], nu, no)
        return got

    def rows(name: str) -> list[tuple[int, ...]]:
        with no_gc():                       # many new objects, no cycles (see no_gc)
            ids, _, at = side(name)
            return rows_of(ids, at)

    def by_object(name: str) -> list[tuple[int, ...]]:
        with no_gc():
            ids, unit, _ = side(name)
            return _by_object(np, ids, unit, no)

    def build() -> dict:
        with no_gc():
            return _materialise(ident, strings, {k: v.tolist() for k, v in arr.items()})

    foon = DeferredFoon.made(build, ident, Later(nu, lambda: rows("in")), Later(nu, lambda: rows("out")),
                             Later(no, lambda: by_object("out")), Later(no, lambda: by_object("in")),
                             dropped, list(sources), tuple(dialects))
    foon.source_urls = tuple(urls)
    return foon, list(warnings)


def _side_ids(np, ids, ptr, nu: int, no: int):
    """The object ids of each unit on one side, each once in order of first place: the kept
    ids, their units and each unit's offset into them (flat arrays)."""
    unit = np.repeat(np.arange(nu, dtype=np.int64), np.diff(ptr))
    _, first = np.unique(unit * no + ids, return_index=True)
    if first.size != ids.size:             # a unit holds an object twice on this side
        keep = np.zeros(ids.size, dtype=bool)
        keep[first] = True
        ids, unit = ids[keep], unit[keep]
        ptr = np.concatenate(([0], np.cumsum(np.bincount(unit, minlength=nu))))
    return ids, unit, ptr


def _by_object(np, ids, unit, no: int) -> list[tuple[int, ...]]:
    """For each object id, the units (in increasing order) that hold it on the side given."""
    order = np.argsort(ids, kind="stable")  # stable: the units of one object stay in order
    return rows_of(unit[order], np.searchsorted(ids[order], np.arange(no + 1)))


def rows_of(flat, ptr) -> list[tuple[int, ...]]:
    """The rows ``flat[ptr[i]:ptr[i + 1]]`` as tuples of ints, made by C loops, not one
    Python step per row (10 to 25% faster on course-2021-10's lists; making the tuples is
    most of the cost either way): the rows grouped by length (a FOON's rows have a few
    lengths), each group's tuples zipped from its columns, then put back in order.

    >>> import numpy as np
    >>> rows_of(np.array([5, 6, 7]), np.array([0, 2, 2, 3]))
    [(5, 6), (), (7,)]
    """
    import numpy as np

    lengths = np.diff(ptr)
    n = lengths.size
    if n == 0:
        return []
    order = np.argsort(lengths.astype(np.uint16) if int(lengths.max()) < 1 << 16 else lengths, kind="stable")
    by_length, starts = lengths[order], ptr[:-1][order]
    cuts = [0, *(np.flatnonzero(by_length[1:] != by_length[:-1]) + 1).tolist(), n]
    grouped: list[tuple[int, ...]] = []
    for a, b in zip(cuts, cuts[1:]):
        width = int(by_length[a])
        if width == 0:
            grouped += [()] * (b - a)
        else:                                # column j of the group: the j-th item of each row
            grouped += zip(*flat[starts[a:b] + np.arange(width)[:, None]].tolist())
    at = np.empty(n, dtype=np.intp)
    at[order] = np.arange(n)
    return list(map(grouped.__getitem__, at.tolist()))


def _materialise(ident: str, strings: list[str], a: dict[str, list[int]]) -> dict:
    """The objects, units and goal marks of a cached FOON. Objects are built by the one
    constructor (their identity keys computed, not read); an object a unit holds with other
    lines than the FOON's object of its id must still be equal to it, else the entry is
    refused (:class:`~foon_opt.errors.InputError`: the cache was changed by hand)."""
    from ..errors import InputError

    ing_ptr, ing_idx = a["ing_ptr"], a["ing_idx"]
    line_objs = []
    for w, k, v, sid in zip(a["line_word"], a["line_kind"], a["line_value"], a["line_sid"]):
        kind = _KINDS[k]
        value = tuple(strings[i] for i in ing_idx[ing_ptr[v]:ing_ptr[v + 1]]) if k == 2 else strings[v]
        line_objs.append(StateLine(strings[w], kind, value, None if sid < 0 else sid))
    node_ptr, node_line = a["node_ptr"], a["node_line"]
    labels, oids = a["node_label"], a["node_oid"]
    node_obj, objects_idx = a["node_obj"], a["objects"]
    nodes: list[ObjectNode | None] = [None] * len(labels)

    def build(i: int) -> ObjectNode:
        return ObjectNode(strings[labels[i]], [line_objs[j] for j in node_line[node_ptr[i]:node_ptr[i + 1]]], ident,
                          None if oids[i] < 0 else oids[i])

    objects = []
    for i in objects_idx:
        nodes[i] = o = build(i)
        objects.append(o)
    object_id = dict(zip(objects, range(len(objects))))
    if len(object_id) != len(objects):
        raise InputError("a foon_opt cache entry repeats an object (changed by hand?); run again with "
                         "FOON_OPT_CACHE=0, or delete the cache folder")
    for i in range(len(nodes)):
        if nodes[i] is None:
            nodes[i] = o = build(i)
            if o != objects[node_obj[i]]:
                raise InputError("a foon_opt cache entry gives a unit an object of another id (changed by "
                                 "hand?); run again with FOON_OPT_CACHE=0, or delete the cache folder")
    units = []
    in_ptr, in_node, in_mv, in_mk = a["in_ptr"], a["in_node"], a["in_moving"], a["in_mark"]
    out_ptr, out_node, out_mv, out_mk = a["out_ptr"], a["out_node"], a["out_moving"], a["out_mark"]
    t_ptr, t_idx = a["t_ptr"], a["t_idx"]
    for u, (motion, source, mid, has_times) in enumerate(zip(a["u_motion"], a["u_source"], a["u_mid"], a["u_times"])):
        i0, i1, o0, o1 = in_ptr[u], in_ptr[u + 1], out_ptr[u], out_ptr[u + 1]
        units.append(FunctionalUnit(
            tuple([nodes[j] for j in in_node[i0:i1]]), strings[motion], tuple([nodes[j] for j in out_node[o0:o1]]),
            tuple([x == 1 for x in in_mv[i0:i1]]), tuple([x == 1 for x in out_mv[o0:o1]]),
            tuple([strings[j] for j in t_idx[t_ptr[u]:t_ptr[u + 1]]]) if has_times else None,
            None if source < 0 else strings[source], None if mid < 0 else mid,
            tuple([strings[j] for j in in_mk[i0:i1]]), tuple([strings[j] for j in out_mk[o0:o1]])))
    goals = [objects[i] for i in a["goals"]]
    goal_files = {objects[i]: strings[n] for i, n in zip(a["gf_obj"], a["gf_name"])}
    return {"objects": objects, "object_id": object_id, "units": units, "goals": goals, "goal_files": goal_files}
