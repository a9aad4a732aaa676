"""The writers of the two FOON JSON layouts that :mod:`.jsonfmt` reads: the official FOON_API
object and the bare list of units (``json-subgraphs/``)."""
from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from pathlib import Path

from ..errors import InputError
from ..identity import INGREDIENT_WORDS, INGREDIENTS, RELATION
from ..model import FunctionalUnit, ObjectNode
from .files import Unwritable, write_atomic
from .text import IdTable
from .textwrite import EMPTY_TREE

LAYOUTS = ("foon_api", "list")


def _dumps(data: object) -> str:
    return json.dumps(data, indent=2, sort_keys=False, ensure_ascii=False) + "\n"


def format_foon_list_json(units: Iterable[FunctionalUnit]) -> str:
    """The bare-list layout of ``json-subgraphs/`` (no ids, flags or times)."""
    return _dumps([{"input_nodes": [o.to_dict() for o in u.inputs], "motion_node": u.motion,
                    "output_nodes": [o.to_dict() for o in u.outputs]} for u in units])


def _split_angle(times: Sequence[str]) -> list[str]:
    """Times as a start and an end: the angle form of an M line (``<0:22,0:24>``,
    ``<Assumed>``, course-2021-09) is one field that holds both.

    >>> _split_angle(("<0:22,0:24>",)), _split_angle(("<Assumed>",)), _split_angle(("1:15", "1:31"))
    (['0:22', '0:24'], ['Assumed', 'Assumed'], ['1:15', '1:31'])
    """
    if len(times) == 1 and times[0].startswith("<") and times[0].endswith(">"):
        parts = [t.strip() for t in times[0][1:-1].split(",")]
        return parts * 2 if len(parts) == 1 else parts
    return list(times)


def format_foon_api_json(units: Iterable[FunctionalUnit], source: Sequence[str] | str = ()) -> str:
    """The FOON_API layout: every state line as read, with the file's own object, state and
    motion ids where it gave them (others numbered by label from the next free id, as the
    official text writer does); missing times are written ``"Assumed"``."""
    units = list(units)
    oids, sids, mids = IdTable.reserved(units)

    def node(o: ObjectNode, moving: bool) -> dict:
        states, ingredients = [], []
        # "ingredients" holds the last list (the one the identity compares, as the official code
        # reads it); every other list is written on its own state, so that none is lost
        last = max((i for i, line in enumerate(o.lines) if line.kind == INGREDIENTS), default=-1)
        for i, line in enumerate(o.lines):
            st: dict = {"state_id": sids.get(line.word, line.sid), "state_label": line.word}
            if line.kind == RELATION:
                # The reader takes "{..}" for ingredients and strips one "[..]": wrap values it
                # would misread (an empty one, foon-111's "on []", or one starting with [ or {).
                value = line.value
                st["relative_object"] = f"[{value}]" if not value or value[0] in "[{" else value
            elif line.kind == INGREDIENTS:
                if i == last:
                    ingredients = list(line.value)
                if line.word not in INGREDIENT_WORDS or i != last:
                    if any("," in item for item in line.value):
                        raise Unwritable(f"cannot write object {o.describe()[:80]!r} as FOON JSON: an ingredient "
                                         f"of its state {line.word!r} holds ',', which the '{{a,b}}' form of "
                                         "that state cannot hold; nothing was written")
                    st["relative_object"] = "{" + ",".join(line.value) + "}"
            states.append(st)
        return {"object_id": oids.get(o.label, o.oid), "object_label": o.label, "object_states": states,
                "ingredients": ingredients, "object_in_motion": "1" if moving else "0",
                "has_portions": "False"}

    def flag(flags: tuple[bool, ...], i: int) -> bool:
        return bool(flags[i]) if i < len(flags) else False

    out = []
    for u in units:
        ins = [node(o, flag(u.input_moving, i)) for i, o in enumerate(u.inputs)]
        times = [t for t in _split_angle(u.times or ()) if t] + ["Assumed", "Assumed"]
        motion = {"motion_id": mids.get(u.motion_name, u.motion_id), "motion_label": u.motion,
                  "start_time": times[0], "end_time": times[1]}
        outs = [node(o, flag(u.output_moving, i)) for i, o in enumerate(u.outputs)]
        out.append({"input_nodes": ins, "motion_node": motion, "output_nodes": outs})
    sources = [source] if isinstance(source, str) else list(source)
    doc = {"functional_units": out, "source": sources}
    rule = next((o.identity for u in units for o in (*u.inputs, *u.outputs)), "official")
    if rule != "official":          # read back under the same rule (FOON_view ignores the key)
        doc["identity"] = rule
    if not out:                     # read back as the empty tree it is, not as a file of no units
        doc["tree"] = EMPTY_TREE
    return _dumps(doc)


def write_foon_json(units: Iterable[FunctionalUnit], path: str | Path, layout: str = "foon_api",
                    source: Sequence[str] | str = ()) -> None:
    """Write units atomically in the ``"foon_api"`` or the ``"list"`` layout."""
    if layout not in LAYOUTS:
        raise InputError(f"unknown JSON layout {layout!r}; expected one of {', '.join(LAYOUTS)}")
    text = format_foon_api_json(units, source) if layout == "foon_api" else format_foon_list_json(units)
    write_atomic(path, text)
