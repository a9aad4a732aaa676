"""Kitchens and goals: JSON lists of objects, O/S text files, plain lists, or a label."""
from __future__ import annotations

import json
import re
from pathlib import Path

from ..errors import ParseError
from ..identity import INGREDIENTS, RELATION, StateLine
from ..identity import PLAIN as PLAIN_LINE
from ..model import ObjectNode
from .files import parse_json, read_text, source_name
from .jsonfmt import ShapeError, node_from_dict
from .text import NOT_OBJECTS, parse_lines
from .textlines import related_value

_SPACED = re.compile(r" {2,}|\s*[{\[]|^[OS]\d* ")
_RECORD = re.compile(r"[OSM]\d*\t")
OBJECTS = "a list of objects (JSON like kitchen.json, O/S lines like kitchen.txt, or one label a line)"
PLAIN = "one object a line, label<TAB>states<TAB>{ingredients}<TAB>[container]"
_BRACKETS = ("write a relation as word [object] (e.g. on [stove]), the ingredients as {a,b} and the container "
             "as [x] in their own fields after a TAB")


def _object_from_json(item, path: str, line: int | None) -> ObjectNode:
    if isinstance(item, str):
        if not item.strip():
            raise ParseError(path, line, "an empty label; expected an object or a label")
        return ObjectNode.make(item.lower())
    try:
        return node_from_dict(item)
    except ShapeError as e:
        raise ParseError(path, line, str(e)) from None


def _item_lines(text: str) -> list[int]:
    """1-based line of each item of a top-level JSON list (the json module keeps no positions)."""
    dec, lines = json.JSONDecoder(), []
    i = text.index("[") + 1
    while True:
        while i < len(text) and text[i] in " \t\r\n,":
            i += 1
        if i >= len(text) or text[i] == "]":
            return lines
        lines.append(text.count("\n", 0, i) + 1)
        _, i = dec.raw_decode(text, i)


def _json_objects(text: str, path: str) -> list[ObjectNode]:
    data = parse_json(text, path, OBJECTS)
    top_list = isinstance(data, list)
    if isinstance(data, dict) and "functional_units" in data or \
            isinstance(data, list) and data and isinstance(data[0], dict) and "motion_node" in data[0]:
        raise ParseError(path, 1, f"FOON JSON (functional units): {NOT_OBJECTS}")
    if isinstance(data, dict):
        data = data.get("objects", data.get("kitchen", data.get("goals")))
        if data is None:
            raise ParseError(path, 1, "a JSON object without an 'objects', 'kitchen' or 'goals' list; "
                                      f"expected {OBJECTS}")
    if not isinstance(data, list):
        kind = {str: "string", int: "number", float: "number", bool: "boolean", dict: "object"}.get(
            type(data), "null")
        raise ParseError(path, 1, f"a JSON {kind}, not a list; expected {OBJECTS}")
    out = []
    for i, item in enumerate(data):
        try:
            out.append(_object_from_json(item, path, None))
        except ParseError as e:
            line = None
            if top_list:
                try:
                    line = _item_lines(text)[i]
                except (ValueError, IndexError, RecursionError):
                    line = None
            # (counted from 1, as units are)
            raise ParseError(path, line, f"item {i + 1}: {e.message}") from None
    return out


def _plain_objects(text: str, path: str) -> list[ObjectNode]:
    """``label`` or ``label<TAB>state, state<TAB>{ingredients}<TAB>[container]`` per line; a
    state may be ``word [x]`` (a relation) or ``word {a,b}`` (its ingredient list)."""
    out = []
    for no, raw in enumerate(text.split("\n"), 1):
        line = raw.strip()
        if not line or line.startswith("#") or line.startswith("//"):
            continue
        _refuse_other_format(raw, path, no)
        label, *rest = [f.strip() for f in line.split("\t")]
        if _SPACED.search(label):
            # real labels never hold "  ", "{" or "[": an editor turned the TABs into spaces
            raise ParseError(path, no, f"fields must be separated by TAB, got {line[:60]!r} (spaces where TABs "
                                       "belong?); expected label<TAB>states<TAB>{ingredients}<TAB>[container]")
        _fields_held(rest, path, no)
        states: list[str] = []
        relations: list[StateLine] = []
        container = None
        ingredients: tuple[str, ...] = ()
        word = "contains"
        for f in rest:
            if f.startswith("{"):
                _one_list(ingredients, f, path, no)
                ingredients = related_value("contains", f, None, path, no).value
            elif f.startswith("["):
                container = related_value("in", f, None, path, no).value
            elif f:
                for state in _split_states(f):
                    st = _state(state, path, no)
                    if st.kind == INGREDIENTS:
                        _one_list(ingredients, state, path, no)
                        ingredients, word = st.value, st.word
                    elif st.kind == RELATION:
                        relations.append(st)
                    else:
                        states.append(st.word)
        # the parts as an S line's bracketed field gives them (related_value: the one rule), laid
        # out by laid_out(), as the JSON reader does; not make(), which would drop an empty item of
        # "{a,b,}" (an S line keeps it) and a relation to nothing (foon-111's "on []")
        rels = [(r.word, r.value) for r in relations]
        if container and container.strip():
            rels.append(("in", container))
        out.append(ObjectNode.laid_out(label.lower(), states, ingredients, rels, ingredient_word=word))
    if not out:
        raise ParseError(path, None, f"no objects found; expected {OBJECTS}")
    return out


def _fields_held(rest: list[str], path: str, no: int) -> None:
    """The fields after the label are those the layout holds: at most three; the plain states in
    one of them, before the ``{..}`` and ``[..]`` fields; one ``{..}`` and one ``[..]`` field (a
    relation ``on [stove]`` may stand in any field). Another field would be read as something it
    is not (``junk`` a state), so it stops at its line."""
    what = f"{len(rest) + 1} fields (the fifth: {rest[3][:60]!r})" if len(rest) > 3 else None
    seen: list[str] = []
    for f in filter(None, rest if what is None else ()):
        kind = ("ingredients {..}" if f[0] == "{" else "container [..]" if f[0] == "[" else
                "states" if any(not re.search(r"[{\[]", st) for st in _split_states(f)) else "")
        if kind and kind in seen:
            what = f"a second {kind} field {f[:60]!r}"
        elif kind == "states" and seen:
            what = f"states {f[:60]!r} after the {seen[0]} field"
        if what:
            break
        seen += [kind] if kind else []
    if what:
        raise ParseError(path, no, f"{what}; this layout is {PLAIN}: at most four fields, the states "
                                   "comma-separated in the second (sliced, toasted); write the object as O/S "
                                   "lines for more")


def _one_list(before: tuple[str, ...], field: str, path: str, no: int) -> None:
    """An object of this layout holds one ingredient list (a second would be dropped)."""
    if before:
        raise ParseError(path, no, f"a second ingredient list {field[:60]!r}; an object of this layout holds "
                                   "one (write the object as O/S lines to give it several)")


def _split_states(field: str) -> list[str]:
    """The comma-separated states of a states field; a comma inside ``{..}`` or ``[..]`` is
    the bracket's (``seasoned {salt,pepper}`` is one state)."""
    out, depth, start = [], 0, 0
    for i, c in enumerate(field):
        if c in "{[":
            depth += 1
        elif c in "}]":
            depth -= 1
        elif c == "," and depth == 0:
            out.append(field[start:i])
            start = i + 1
    out.append(field[start:])
    return [s.strip() for s in out if s.strip()]


def _state(text: str, path: str, no: int) -> StateLine:
    """One state of a states field: ``word``, or ``word [x]`` / ``word {a,b}`` read by the rule
    of an S line's bracketed field (``on [stove]`` is the relation, as ``S<TAB>on<TAB>[stove]``)."""
    at = min((i for i in (text.find("["), text.find("{"), text.find("]"), text.find("}")) if i >= 0), default=-1)
    if at < 0:
        return StateLine(text.lower())
    word = text[:at].strip()
    if not word or text[at] in "]}":
        what = f"a stray {text[at]!r}" if text[at] in "]}" else f"no state word before its {text[at]!r}"
        raise ParseError(path, no, f"the state {text[:60]!r} has {what}; {_BRACKETS}")
    return related_value(word.lower(), text[at:], None, path, no)


def _refuse_other_format(raw: str, path: str, no: int) -> None:
    """Stop on a line of another format in a one-object-a-line file, which would otherwise be
    read as a label that names nothing (and every goal then looks out of reach)."""
    head = raw.lstrip()
    if _RECORD.match(head):
        if head[0] == "M":
            raise ParseError(path, no, f"an M line (a motion): {NOT_OBJECTS}")
        raise ParseError(path, no, f"an {head[0]} line among lines of the one-object-a-line layout; write the "
                                   f"whole file as O/S lines or as {PLAIN}")
    if re.search(r",\S", head.split("\t", 1)[0]):
        # a comma with no space after it is a CSV's (or its header row's): a label written for
        # people ("salt, kosher") has a space there, and no label of the real data has a comma
        raise ParseError(path, no, f"comma-separated fields {head.rstrip()[:60]!r} (a CSV file?); CSV is not "
                                   f"read: write {PLAIN}, or a JSON list like kitchen.json")


def looks_json(text: str, path: str | Path) -> bool:
    """Whether :func:`read_objects` reads ``text`` (of ``path``) as a JSON list of objects."""
    return text.lstrip()[:1] in "[{" or Path(path).suffix.lower() == ".json"


def json_state_hint(item: ObjectNode) -> str | None:
    """How to write in JSON a plain state of ``item`` that reads like a relation (``on [plate]``)
    or a list (``seasoned {salt}``), with the item rewritten; None when it has none. Only JSON
    makes such a state: the other layouts read ``on [x]`` as the relation (or refuse the line),
    so the hint serves every kitchen and goals file without a second reading of it (standard
    input cannot be read twice). The states are read by the rule of the one-object-a-line layout
    (:func:`_state`: an S line's bracketed field), so the example is the object that layout reads
    from them. An empty ingredient item (``""``, an S line's ``{a,b,}``) is named too: it is kept,
    so ``"ingredients": [""]`` is not "no ingredients".

    >>> print(json_state_hint(ObjectNode.laid_out("egg", ["whole"], [""], [])))
    the ingredient list holds an empty item (""), which is kept; drop it for no ingredients

    >>> print(json_state_hint(ObjectNode.make("toast", ["toasted", "on [plate]"])))
    in JSON the state 'on [plate]' is read as a plain state of that name; write a relation in "relations" ([word, object] pairs; "in [x]" may be "container": "x") and a list in "ingredients" ("ingredient_state" names its word when it is not contains), e.g. {"label": "toast", "states": ["toasted"], "ingredients": [], "container": "plate", "relations": [["on", "plate"]]}
    """
    odd, states, rels = [], [], list(item.relations)
    word = item.ingredient_word or "contains"
    items = next((list(l.value) for l in reversed(item.lines) if l.kind == INGREDIENTS), [])
    for line in item.lines:
        if line.kind != PLAIN_LINE:
            continue
        try:
            st = _state(line.word, "", 0) if re.search(r"[{\[]", line.word) else line
        except ParseError:          # a broken bracket: no rewrite to offer
            st = line
        if st.kind == PLAIN_LINE:
            states.append(st.word)
            continue
        odd.append(line.word)
        if st.kind == RELATION:
            rels.append((st.word, st.value))
        else:
            items, word = list(st.value), st.word
    empty = ('the ingredient list holds an empty item (""), which is kept; drop it for no ingredients'
             if "" in items else "")
    if not odd:
        return empty or None
    fixed = ObjectNode.laid_out(item.label, states, items, rels, identity=item.identity, ingredient_word=word)
    many = len(odd) > 1
    return (f"in JSON the state{'s' if many else ''} {', '.join(map(repr, odd))} "
            f"{'are read as plain states of those names' if many else 'is read as a plain state of that name'}; "
            'write a relation in "relations" ([word, object] pairs; "in [x]" may be "container": "x") and a list '
            'in "ingredients" ("ingredient_state" names its word when it is not contains), e.g. '
            + json.dumps(fixed.to_dict(), ensure_ascii=False) + (f"; {empty}" if empty else ""))


def read_objects(path: str | Path) -> list[ObjectNode]:
    """Read a kitchen or a goal list in any supported layout (detected from the content).

    The layouts: a JSON list of objects (``kitchen.json``, ``goal_nodes.json``; a label alone
    is an object without states), O/S lines (``kitchen.txt``), or one object a line
    (``label<TAB>states<TAB>{ingredients}<TAB>[container]``). ``read_kitchen`` and
    ``read_goals`` are this function. In the last layout a state ``word [x]`` (``on [stove]``)
    is the relation, as the S line ``S<TAB>on<TAB>[stove]`` is (the same rule reads both), and
    ``word {a,b}`` an ingredient list on ``word``; a comma inside brackets is the bracket's.

    Raises
    ------
    ParseError
        Naming the file and the line of the first mistake.

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "kitchen.txt"
    >>> _ = f.write_text("egg\\traw\\nbowl\\t\\t{egg, milk}\\n")
    >>> [o.describe() for o in read_objects(f)]
    ['egg (raw)', 'bowl (contains egg, milk)']
    >>> _ = f.write_text("cooking pan\\tempty,on [stove]\\n")
    >>> read_objects(f)[0].relations
    (('on', 'stove'),)
    """
    text = read_text(path, OBJECTS)
    p = source_name(path)
    if looks_json(text, p):
        return _json_objects(text, p)
    # (a "//" between objects, as in a FOON, is skipped like the course programs' readers skip it)
    first = next((l for l in text.split("\n") if l.strip() and not l.lstrip().startswith(("#", "//"))), None)
    if first is None:
        raise ParseError(p, None, f"only comments, no objects; expected {OBJECTS}")
    if re.match(r"[OS]\d*\s", first.lstrip()):      # O/S lines (with spaces for TABs: parse_lines says so)
        return parse_lines(text, p, objects_only=True).objects
    return _plain_objects(text, p)


read_kitchen = read_objects
read_goals = read_objects
