"""The two FOON JSON layouts: the bare list of units and the official FOON_API JSON.

* ``"json"`` -- ``json-subgraphs/*.json``: a bare list of units ``{"input_nodes": [node],
  "motion_node": "label", "output_nodes": [node]}`` with node = ``{"label", "states",
  "ingredients", "container"}``; no ids, flags or times.
* ``"foon_api_json"`` -- the FOON_API layout ``{"functional_units": [...], "source": [url]}``
  whose nodes carry ``object_id``, ``object_label``, ``object_states`` (``state_id``,
  ``state_label`` and an optional ``relative_object``), ``ingredients`` and
  ``object_in_motion``, and whose motion is ``{"motion_id", "motion_label", "start_time",
  "end_time"}``.

The layout is detected from the top-level value (a list or an object). Relations follow the
text reader: a state with a relative object sets the container (the last one wins) and its
relation word is dropped; a ``contains``/``ingredients`` state marks the ``ingredients`` list
and is dropped; any other state is kept. In the FOON_API layout a ``contains`` state without
a relative object is the bare ``S<TAB>contains`` of foon-111 when ``ingredients`` is ``[]``
(``contains {}`` is written ``[""]``). Labels, states and motions are lower-cased.
Structural mistakes raise :class:`~foon_opt.errors.ParseError` naming the unit and the field.
Messages count units, nodes and states from 1 (``unit 9`` is the ninth unit of the file), as
every other message of foon_opt counts units. The writers of both layouts are in :mod:`.jsonwrite`.
"""
from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from ..errors import ParseError
from ..identity import IDENTITIES, INGREDIENT_WORDS, INGREDIENTS, PLAIN, RELATION, StateLine
from ..model import FunctionalUnit, ObjectNode
from .files import parse_json, read_text, source_name
from .text import ParsedFoon
from .textwrite import marks_empty_tree

WHAT = ('FOON JSON: a list of units {"input_nodes", "motion_node", "output_nodes"} or '
        'the FOON_API object {"functional_units": [...], "source": [...]}')
_FLAGS = {"0": False, "1": True, "00": False, "01": True, "false": False, "true": True}


class ShapeError(ValueError):
    """A wrongly shaped JSON value; the caller adds the file name (and the line or unit)."""


def _describe(value: object) -> str:
    """A short description of a JSON value for messages (never walks a nested value)."""
    if isinstance(value, list):
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}" if value else "[]"
    if isinstance(value, dict):
        keys = ", ".join(repr(k) for k in list(value)[:4]) + (", ..." if len(value) > 4 else "")
        return f"an object with keys {keys}" if value else "{}"
    text = repr(value) if isinstance(value, str) else json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


NODE_KEYS = ("label", "states", "ingredients", "container", "relations", "ingredient_state")
UNIT_KEYS = ("input_nodes", "motion_node", "output_nodes")
API_NODE_KEYS = ("object_id", "object_label", "object_states", "ingredients", "object_in_motion", "has_portions")
API_STATE_KEYS = ("state_id", "state_label", "relative_object")
API_MOTION_KEYS = ("motion_id", "motion_label", "start_time", "end_time")


def unknown_key(d: dict, known: Sequence[str]) -> str | None:
    """The first key of ``d`` that is not ``known``, with a guess at the one meant; None when
    every key is known.

    >>> unknown_key({"label": "onion", "state": ["whole"]}, NODE_KEYS)
    "'state' (did you mean 'states'?)"
    """
    import difflib

    for key in d:
        if key not in known:
            close = difflib.get_close_matches(str(key), known, n=1, cutoff=0.6)
            return f"{key!r}" + (f" (did you mean {close[0]!r}?)" if close else "")
    return None


def _string(container: dict, key: str, where: str, required: bool = True) -> str | None:
    value = container.get(key)
    if value is None and not required:
        return None
    if key not in container:
        raise ShapeError(f"{where}expected {key!r} (a string), got nothing")
    if not isinstance(value, str):
        raise ShapeError(f"{where}expected {key!r} to be a string, got {_describe(value)}")
    return value


def _strings(container: dict, key: str, where: str) -> list[str]:
    value = container.get(key)
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(s, str) for s in value):
        raise ShapeError(f"{where}expected {key!r} to be a list of strings, got {_describe(value)}")
    return [s.lower() for s in value]


def _ingredient_list(node: dict, where: str) -> list[str]:
    """FOON_API ``ingredients``: strings, or ingredient objects with an ``object_label``."""
    value = node.get("ingredients")
    if value is None:
        return []
    if not isinstance(value, list):
        raise ShapeError(f"{where}expected 'ingredients' to be a list, got {_describe(value)}")
    out = []
    for item in value:
        if isinstance(item, dict) and isinstance(item.get("object_label"), str):
            item = item["object_label"]
        if not isinstance(item, str):
            raise ShapeError(f"{where}expected 'ingredients' to hold strings, got {_describe(item)}")
        out.append(item.lower())
    return out


def node_from_dict(node: dict, where: str = "") -> ObjectNode:
    """An object written as ``{"label", "states", "ingredients", "container"}`` (kitchen.json,
    goal_nodes.json, json-subgraphs), with the optional ``relations`` (a list of
    ``[word, object]``) and ``ingredient_state`` that :meth:`ObjectNode.to_dict` writes.
    Raises :class:`ShapeError` naming the field."""
    if not isinstance(node, dict) or "label" not in node:
        raise ShapeError(f"{where}expected an object {{\"label\": ..., \"states\": [...], "
                         f"\"ingredients\": [...], \"container\": ...}}, got {_describe(node)}")
    if not isinstance(node["label"], str):
        raise ShapeError(f"{where}expected 'label' to be a string, got {_describe(node['label'])}")
    odd = unknown_key(node, NODE_KEYS)
    if odd is not None:      # a typo ("state") would otherwise drop a field silently
        raise ShapeError(f"{where}unknown key {odd}; expected the keys {', '.join(NODE_KEYS[:4])} "
                         f"(and optionally {', '.join(NODE_KEYS[4:])})")
    label = node["label"]
    if not label.strip():
        raise ShapeError(f"{where}expected 'label' to name the object, got an empty string")
    states = _strings(node, "states", where)
    ingredients = _strings(node, "ingredients", where)
    container = _string(node, "container", where, required=False)
    rels = node.get("relations")
    if rels is None:
        rels = []
    if not isinstance(rels, list) or not all(
            isinstance(r, list) and len(r) == 2 and all(isinstance(x, str) for x in r) for r in rels):
        raise ShapeError(f"{where}expected 'relations' to be a list of [word, object] pairs, got {_describe(rels)}")
    word = _string(node, "ingredient_state", where, required=False) or "contains"
    relations = [(w.lower(), t.lower()) for w, t in rels]
    if container and container.strip() and not any(t == container.lower() for _, t in relations):
        relations.append(("in", container.lower()))
    # laid out as the one-object-a-line reader lays out its object (not make(), which drops
    # parts): an item "" is the empty item of an S line's {a,b,}, and counts as it does there
    return ObjectNode.laid_out(label.lower(), [s for s in states if s.strip()], ingredients, relations,
                               ingredient_word=word.lower())


def _api_node(node: dict, where: str, odd: list[str]) -> tuple[ObjectNode, bool | None]:
    """A FOON_API node as the lines of an official text object: every state in order, a
    relative object as ``word [x]``, the ingredients on the ``contains`` state (or on the
    state whose relative object is ``{..}``), the object's id kept."""
    _note_unknown(node, API_NODE_KEYS, where, odd)
    label = _string(node, "object_label", where).strip()
    if not label:
        raise ShapeError(f"{where}expected 'object_label' to name the object, got an empty string")
    raw_states = node.get("object_states")
    if raw_states is None:
        raw_states = []
    if not isinstance(raw_states, list):
        raise ShapeError(f"{where}expected 'object_states' to be a list, got {_describe(raw_states)}")
    ingredients = tuple(_ingredient_list(node, where))
    lines: list[StateLine] = []
    placed = False
    bare: list[int] = []        # the "contains" states without a relative object
    for j, st in enumerate(raw_states):
        at = f"{where}state {j + 1}: "
        if isinstance(st, str):          # tolerated: a bare state label
            st = {"state_label": st}
        if not isinstance(st, dict):
            raise ShapeError(f"{at}expected a state {{\"state_label\": ...}}, got {_describe(st)}")
        _note_unknown(st, API_STATE_KEYS, at, odd)
        word = _string(st, "state_label", at).strip().lower()
        if not word:
            raise ShapeError(f"{at}expected 'state_label' to name a state, got an empty string")
        rel = _string(st, "relative_object", at, required=False)
        rel = rel.strip() if rel else ""
        sid = st.get("state_id") if isinstance(st.get("state_id"), int) else None
        if rel.startswith("{") and rel.endswith("}"):
            lines.append(StateLine(word, INGREDIENTS, tuple(s.lower() for s in rel[1:-1].split(",")), sid))
            placed = True
        elif word in INGREDIENT_WORDS and not rel:
            lines.append(StateLine(word, INGREDIENTS, ingredients, sid))
            bare.append(len(lines) - 1)
            placed = True
        elif rel:
            if rel.startswith("[") and rel.endswith("]"):
                rel = rel[1:-1].strip()
            lines.append(StateLine(word, RELATION, rel.lower(), sid))
        else:
            lines.append(StateLine(word, PLAIN, "", sid))
    _bare_contains(lines, bare, ingredients)
    if ingredients and not placed:
        # The official JSON writer puts a {..} state's items in "ingredients" without saying which
        # state carried them (Fig. 3's "unsweetened tea {tea, sugar}"): the last plain state
        # takes them (which one does not change the identity), else a "contains" line.
        plain = [i for i, l in enumerate(lines) if l.kind == PLAIN]
        if plain:
            w = lines[plain[-1]]
            lines[plain[-1]] = StateLine(w.word, INGREDIENTS, ingredients, w.sid)
        else:
            lines.append(StateLine("contains", INGREDIENTS, ingredients))
    oid = node.get("object_id") if isinstance(node.get("object_id"), int) else None
    obj = ObjectNode(label.lower(), lines, "official", oid)
    moving = node.get("object_in_motion")
    flag: bool | None
    if moving is None:
        flag = None
    elif isinstance(moving, bool):
        flag = moving
    elif isinstance(moving, int):
        flag = bool(moving)
    else:
        flag = _FLAGS.get(str(moving).strip().lower())
    return obj, flag


def _bare_contains(lines: list[StateLine], at: list[int], ingredients: tuple[str, ...]) -> None:
    """Give back the bare ``contains`` lines (no ``{..}``, foon-111's ``S23<TAB>contains``) among the
    ``contains`` states without a relative object, at the indices ``at``. The writer puts only
    the last ingredient list in ``ingredients`` (every other list on a ``{..}`` state), and
    writes ``contains {}`` as ``[""]``: so every such state but the last is bare, and the last
    one too when ``ingredients`` is ``[]`` or is the list of a ``{..}`` state after it (the last
    such state: the writer's form). A hand-written node whose ``ingredients`` differ from that
    state's list means them for the ``contains`` state: they stay there, not dropped."""
    if not at:
        return
    last = at[-1]
    after = [l.value for l in lines[last + 1:] if l.kind == INGREDIENTS]
    written = bool(after) and tuple(s.strip() for s in after[-1]) == tuple(s.strip() for s in ingredients)
    for i in at if not ingredients or written else at[:-1]:
        w = lines[i]
        lines[i] = StateLine(w.word, PLAIN, "", w.sid)


def _note_unknown(d: dict, known: Sequence[str], where: str, odd: list[str]) -> None:
    """The FOON_API layout may carry fields foon_opt does not use: a warning, not an error."""
    key = unknown_key(d, known)
    if key is not None:
        odd.append(f"{where}unknown key {key} ignored")


def _motion(unit: dict, where: str, odd: list[str]) -> tuple[str, tuple[str, ...] | None, int | None]:
    if "motion_node" not in unit or unit["motion_node"] is None:
        raise ShapeError(f"{where}expected 'motion_node' (every unit needs a motion)")
    m = unit["motion_node"]
    mid = None
    if isinstance(m, str):
        label, times = m, None
    elif isinstance(m, dict):
        _note_unknown(m, API_MOTION_KEYS, f"{where}motion_node: ", odd)
        mid = m.get("motion_id") if isinstance(m.get("motion_id"), int) else None
        label = _string(m, "motion_label", f"{where}motion_node: ")
        times = tuple(str(m[k]).strip() for k in ("start_time", "end_time")
                      if m.get(k) is not None and str(m[k]).strip())
    else:
        raise ShapeError(f"{where}expected 'motion_node' to be a motion label or "
                          f"{{\"motion_label\": ...}}, got {_describe(m)}")
    if not label.strip():
        raise ShapeError(f"{where}expected 'motion_node' to name a motion, got an empty label")
    return label.strip().lower(), times or None, mid


def _unit(unit: object, i: int, name: str, warnings: list[str], path: str) -> FunctionalUnit:
    """The ``i``-th unit of the file (counted from 1)."""
    where = f"unit {i}: "
    if not isinstance(unit, dict):
        raise ShapeError(f"{where}expected a unit {{\"input_nodes\", \"motion_node\", "
                          f"\"output_nodes\"}}, got {_describe(unit)}")
    odd_key = unknown_key(unit, UNIT_KEYS)
    if odd_key is not None:
        raise ShapeError(f"{where}unknown key {odd_key}; expected the keys {', '.join(UNIT_KEYS)}")
    odd: list[str] = []
    motion, times, mid = _motion(unit, where, odd)
    sides: list[tuple[tuple[ObjectNode, ...], tuple[bool, ...]]] = []
    for side in ("input_nodes", "output_nodes"):
        nodes = unit.get(side)
        if not isinstance(nodes, list):
            got = "nothing" if side not in unit else _describe(nodes)
            raise ShapeError(f"{where}expected {side!r} (a list of objects), got {got}")
        objs, flags = [], []
        for j, node in enumerate(nodes):
            at = f"{where}{side[:-6]} node {j + 1}: "
            if not isinstance(node, dict):
                raise ShapeError(f"{at}expected an object node, got {_describe(node)}")
            if "object_label" in node or "object_states" in node:
                obj, flag = _api_node(node, at, odd)
                if flag is None and node.get("object_in_motion") is not None:
                    warnings.append(f"{path}: {at}motion flag {node['object_in_motion']!r} "
                                    "is not 0 or 1; read as 0")
            else:
                if "label" not in node:
                    raise ShapeError(f"{at}expected 'label' (or 'object_label'), a string; "
                                      f"got keys {sorted(node)}")
                obj, flag = node_from_dict(node, at), None
            objs.append(obj)
            flags.append(bool(flag))
        sides.append((tuple(objs), tuple(flags)))
    (ins, in_flags), (outs, out_flags) = sides
    warnings.extend(f"{path}: {w}" for w in odd)
    if not outs:
        warnings.append(f"{path}: unit {i} ('{motion}') has no output objects")
    return FunctionalUnit(ins, motion, outs, in_flags, out_flags, times, name, mid)


def parse_foon_json(text: str, path: str, identity: str | None = None) -> ParsedFoon:
    """Parse the text of a FOON JSON file in either layout (``path`` names it in errors).

    Objects are compared under ``identity``; by default ``course`` for the bare list (the
    json-subgraphs revision keeps one container) and ``official`` for the FOON_API layout."""
    data = parse_json(text, path, WHAT)
    header: list[str] = []
    # a file of no units is a mistake unless it says it is an empty tree, as the writer marks one;
    # the mark alone is such a tree (README: '"tree": "empty"' is enough)
    marked = isinstance(data, dict) and marks_empty_tree(data.get("tree"))
    if isinstance(data, list):
        dialect, raw_units = "json", data
        first = data[0] if data else None
        if isinstance(first, dict) and "label" in first and "input_nodes" not in first \
                and "motion_node" not in first:
            raise ParseError(path, None, "a list of objects (like kitchen.json or goal_nodes.json), "
                                         f"not of units; expected {WHAT}")
    elif isinstance(data, dict):
        dialect, raw_units = "foon_api_json", data.get("functional_units", [] if marked else None)
        if not isinstance(raw_units, list):
            got = "nothing" if "functional_units" not in data else _describe(raw_units)
            raise ParseError(path, None, f"expected 'functional_units' (a list of units), got {got}; "
                                         f"expected {WHAT}")
        sources = data.get("source", [])
        if isinstance(sources, str):
            sources = [sources]
        if not isinstance(sources, list) or not all(isinstance(s, str) for s in sources):
            raise ParseError(path, None, f"expected 'source' to be a list of strings, got {_describe(sources)}")
        header = [f"# Source:\t{s}" for s in sources]
        if identity is None and data.get("identity") in IDENTITIES:
            identity = data["identity"]
    else:
        raise ParseError(path, 1, f"the top-level JSON value is {type(data).__name__} {_describe(data)}; "
                                  f"expected {WHAT}")
    warnings: list[str] = []
    name = Path(path).name
    units = []
    for i, raw in enumerate(raw_units, 1):
        try:
            units.append(_unit(raw, i, name, warnings, path))
        except ShapeError as e:
            raise ParseError(path, None, str(e)) from None
    if not units and not marked:
        # only the object layout holds the mark: a list is told the whole object to write
        mark = '"tree": "empty"' if isinstance(data, dict) else '{"functional_units": [], "tree": "empty"}'
        raise ParseError(path, None, f"no functional units found; expected {WHAT} (a tree of no units, the goal "
                                     f"at hand, says so with {mark})")
    native = (data.get("identity") if isinstance(data, dict) and data.get("identity") in IDENTITIES
              else "course" if dialect == "json" else "official")
    identity = identity or native
    units = [u.with_identity(identity) for u in units]
    return ParsedFoon(path, dialect, units, header=header, warnings=warnings, identity=identity,
                      native=None if native == identity else native)


def read_foon_json(path: str | Path, identity: str | None = None) -> ParsedFoon:
    """Read a FOON JSON file; ``dialect`` is ``"json"`` (bare list) or ``"foon_api_json"``."""
    return parse_foon_json(read_text(path, WHAT), source_name(path), identity)
