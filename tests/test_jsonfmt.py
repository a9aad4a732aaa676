"""The FOON JSON layouts: the json-subgraphs bare list and the official FOON_API JSON."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import need_shared as _shared
from hypothesis import given, settings
from hypothesis import strategies as st

from foon_opt.errors import ParseError
from foon_opt.io.jsonfmt import parse_foon_json, read_foon_json
from foon_opt.io.jsonwrite import format_foon_api_json, format_foon_list_json, write_foon_json
from foon_opt.identity import StateLine
from foon_opt.io.kitchen import read_objects
from foon_opt.io.text import ParsedFoon, parse_lines, read_foon_text
from foon_opt.model import FunctionalUnit, ObjectNode

# Counted from the 111 files of json-subgraphs/ (2022 revision): 2,487 units in all, of which
# 2,376 are distinct across files (a few units recur in several recipes; 5 recur inside a file).
SUBGRAPH_FILES = 111
SUBGRAPH_UNITS = 2487
SUBGRAPH_DISTINCT_UNITS = 2376
COURSE_UNITS = 2376


@pytest.fixture(scope="module")
def subgraphs() -> list[ParsedFoon]:
    folder = _shared("foon", "json-subgraphs")
    return [read_foon_json(f) for f in sorted(folder.glob("*.json"))]


def _same_units(a: list[FunctionalUnit], b: list[FunctionalUnit]) -> None:
    """Equal lists, and also the same objects in the same order and the same flags."""
    assert a == b
    for u, v in zip(a, b):
        assert (u.motion, u.inputs, u.outputs) == (v.motion, v.inputs, v.outputs)


# -- the json-subgraphs files ---------------------------------------------------------------

def test_every_subgraph_file_parses(subgraphs):
    total = sum(len(p.units) for p in subgraphs)
    distinct = len({u for p in subgraphs for u in p.units})
    print(f"json-subgraphs: {len(subgraphs)} files, {total} units, {distinct} distinct")
    assert len(subgraphs) == SUBGRAPH_FILES
    assert total == SUBGRAPH_UNITS
    assert distinct == SUBGRAPH_DISTINCT_UNITS
    for p in subgraphs:
        assert p.dialect == "json"
        assert p.units, p.path
        assert all(u.source == Path(p.path).name and u.times is None for u in p.units)
        assert all(len(u.input_moving) == len(u.inputs) and not any(u.input_moving) for u in p.units)


def test_subgraph_reads_nodes_as_written():
    p = read_foon_json(_shared("foon", "json-subgraphs", "0001-whipped_cream.json"))
    first = p.units[0]
    assert first.motion == "turn on"
    assert first.inputs[0] == ObjectNode.make("mixer", ["off (ready)"], container="mixing bowl")
    assert first.outputs == (ObjectNode.make("mixer", ["on"], container="mixing bowl"),)
    carton = p.units[1].inputs[0]
    assert carton == ObjectNode.make("carton", ingredients=["heavy cream"])


def test_the_one_unit_without_outputs_is_a_warning(subgraphs):
    warned = [w for p in subgraphs for w in p.warnings]
    assert len(warned) == 1 and "0018-" in warned[0] and "no output objects" in warned[0]


@pytest.mark.parametrize("layout", ["foon_api", "list"])
def test_subgraphs_round_trip(subgraphs, layout, tmp_path):
    for p in subgraphs:
        out = tmp_path / f"{layout}-{Path(p.path).name}"
        write_foon_json(p.units, out, layout=layout)
        back = read_foon_json(out)
        assert back.dialect == ("foon_api_json" if layout == "foon_api" else "json")
        _same_units(back.units, p.units)
    assert not list(tmp_path.glob(".*.tmp")), "atomic write left a temporary file"


# -- the course FOON through FOON_API JSON -----------------------------------------------------

def test_course_foon_round_trip(tmp_path):
    course = read_foon_text(_shared("foon", "course-2021-10", "FOON.txt"))
    assert len(course.units) == COURSE_UNITS
    out = tmp_path / "FOON.json"
    write_foon_json(course.units, out, source=["https://example.org/foon"])
    back = read_foon_json(out)
    assert back.dialect == "foon_api_json"
    assert len(back.units) == COURSE_UNITS
    _same_units(back.units, course.units)
    assert back.header == ["# Source:\thttps://example.org/foon"]
    # and once more: the text is a fixed point of read -> write
    assert format_foon_api_json(back.units, ["https://example.org/foon"]) == out.read_text("utf-8")


# -- a hand-written FOON_API file ------------------------------------------------------------

HAND = {
    "functional_units": [{
        "input_nodes": [
            {"object_id": 7, "object_label": "Bowl",
             "object_states": [{"state_id": 3, "state_label": "contains"},
                               {"state_id": 9, "state_label": "on", "relative_object": "table"},
                               {"state_id": 4, "state_label": "in", "relative_object": "Fridge"}],
             "ingredients": ["Egg", "milk", "egg"], "object_in_motion": "0", "has_portions": "False"},
            {"object_id": 2, "object_label": "whisk", "object_states": [{"state_id": 1, "state_label": "clean"}],
             "ingredients": [], "object_in_motion": "1", "has_portions": "False"},
            {"object_id": 5, "object_label": "tea cup",
             "object_states": [{"state_id": 8, "state_label": "unsweetened tea"}],
             "ingredients": ["tea", "sugar"], "object_in_motion": "0", "has_portions": "False"},
        ],
        "motion_node": {"motion_id": 4, "motion_label": "Mix*", "start_time": "0:01", "end_time": "0:09"},
        "output_nodes": [
            {"object_id": 7, "object_label": "bowl",
             "object_states": [{"state_id": 10, "state_label": "mixed"},
                               {"state_id": 4, "state_label": "in", "relative_object": "[fridge]"},
                               {"state_id": 3, "state_label": "ingredients"}],
             "ingredients": ["milk", "egg"], "object_in_motion": 0, "has_portions": "False"},
        ],
    }],
    "source": ["https://example.org/recipe"],
}


def test_hand_written_foon_api_json(tmp_path):
    f = tmp_path / "hand.json"
    f.write_text(json.dumps(HAND), encoding="utf-8")
    p = read_foon_json(f)
    assert p.dialect == "foon_api_json"
    assert p.header == ["# Source:\thttps://example.org/recipe"]
    assert p.warnings == []
    (u,) = p.units
    assert u.motion == "mix*" and u.motion_name == "mix"
    assert u.times == ("0:01", "0:09")
    assert u.input_moving == (False, True, False) and u.output_moving == (False,)
    assert u.source == "hand.json"
    bowl, whisk, cup = u.inputs
    # official identity: every relation with its word, repeated ingredients kept, ids kept
    assert p.identity == "official" and bowl.oid == 7 and [l.sid for l in bowl.lines] == [3, 9, 4]
    assert bowl == ObjectNode.make("bowl", ingredients=["egg", "egg", "milk"],
                                   relations=[("on", "table"), ("in", "fridge")], identity="official")
    assert whisk == ObjectNode.make("whisk", ["clean"], identity="official")
    # ingredients with no state saying it holds them (Fig. 3 style): the plain state takes them
    assert cup == ObjectNode.make("tea cup", ingredients=["sugar", "tea"], ingredient_word="unsweetened tea",
                                  identity="official")
    assert u.outputs == (ObjectNode.make("bowl", ["mixed"], ["egg", "milk"], relations=[("in", "fridge")],
                                         ingredient_word="ingredients", identity="official"),)


def test_writer_ids_and_layout():
    bowl = ObjectNode.make("bowl", ["mixed"], ["egg", "milk"], "fridge")
    egg = ObjectNode.make("egg", ["whole"])
    units = [FunctionalUnit((egg, bowl), "pour", (bowl,), (True, False), (False,), ("1:00", "1:05")),
             FunctionalUnit((bowl,), "pour*", (ObjectNode.make("egg", ["cracked"]),))]
    text = format_foon_api_json(units, source="https://example.org")
    assert text == format_foon_api_json(units, source=["https://example.org"])  # deterministic
    data = json.loads(text)
    # course objects: the file says so, and reads back under the same rule
    assert list(data) == ["functional_units", "source", "identity"] and data["source"] == ["https://example.org"]
    assert data["identity"] == "course"
    u0, u1 = data["functional_units"]
    e, b = u0["input_nodes"]
    assert (e["object_id"], b["object_id"], u1["output_nodes"][0]["object_id"]) == (0, 1, 0)
    assert e["object_in_motion"] == "1" and b["object_in_motion"] == "0"
    assert e["object_states"] == [{"state_id": 0, "state_label": "whole"}]
    assert b["object_states"] == [{"state_id": 1, "state_label": "mixed"},
                                  {"state_id": 2, "state_label": "contains"},
                                  {"state_id": 3, "state_label": "in", "relative_object": "fridge"}]
    assert b["ingredients"] == ["egg", "milk"]
    assert u1["output_nodes"][0]["object_states"] == [{"state_id": 4, "state_label": "cracked"}]
    assert u0["motion_node"] == {"motion_id": 0, "motion_label": "pour", "start_time": "1:00", "end_time": "1:05"}
    assert u1["motion_node"] == {"motion_id": 0, "motion_label": "pour*",
                                 "start_time": "Assumed", "end_time": "Assumed"}
    assert text.startswith('{\n  "functional_units": [\n')  # indent=2
    listed = json.loads(format_foon_list_json(units))
    assert listed[0] == {"input_nodes": [egg.to_dict(), bowl.to_dict()], "motion_node": "pour",
                         "output_nodes": [bowl.to_dict()]}
    back = parse_foon_json(text, "w.json").units
    assert back == units and back[0].times == ("1:00", "1:05") and back[0].input_moving == (True, False)


def test_unknown_layout_is_refused(tmp_path):
    with pytest.raises(ValueError, match="layout"):
        write_foon_json([], tmp_path / "x.json", layout="yaml")


_label = st.text(alphabet="abcdefgh -", min_size=1, max_size=8).map(str.strip).filter(bool)
_state = _label.filter(lambda s: s not in {"contains", "ingredients", "ingredient"})
_node = st.builds(ObjectNode.make, _label, st.lists(_state, max_size=3), st.lists(_label, max_size=3),
                  st.none() | _label)
_unit = st.builds(FunctionalUnit, st.lists(_node, max_size=4).map(tuple), _label.map(lambda m: m + "*") | _label,
                  st.lists(_node, max_size=3).map(tuple))


@settings(max_examples=60, deadline=None)
@given(st.lists(_unit, min_size=1, max_size=5))
def test_random_units_round_trip(units):
    for text in (format_foon_api_json(units), format_foon_list_json(units)):
        _same_units(parse_foon_json(text, "h.json").units, units)


# -- malformed input ------------------------------------------------------------------------

_NODE = {"label": "egg", "states": [], "ingredients": [], "container": None}
_API_NODE = {"object_id": 0, "object_label": "egg", "object_states": [], "ingredients": [],
             "object_in_motion": "0"}
_MOTION = {"motion_id": 0, "motion_label": "crack", "start_time": "Assumed", "end_time": "Assumed"}

MALFORMED = {
    "invalid JSON": ('[{"input_nodes": [],\n "motion_node": "pour",\n ]', "invalid JSON"),
    "a number": ("42", "top-level JSON value is int"),
    "a string": ('"pour"', "top-level JSON value is str"),
    "unit without motion_node": (json.dumps([{"input_nodes": [_NODE], "motion_node": "crack", "output_nodes": []},
                                             {"input_nodes": [_NODE], "output_nodes": [_NODE]}]),
                                 "unit 2: expected 'motion_node'"),
    "null motion": (json.dumps([{"input_nodes": [], "motion_node": None, "output_nodes": []}]),
                    "unit 1: expected 'motion_node'"),
    "empty motion": (json.dumps([{"input_nodes": [], "motion_node": " ", "output_nodes": []}]),
                     "unit 1: expected 'motion_node' to name a motion"),
    "node without label": (json.dumps([{"input_nodes": [_NODE, {"states": ["raw"]}], "motion_node": "crack",
                                        "output_nodes": [_NODE]}]), "unit 1: input node 2: expected 'label'"),
    "label not a string": (json.dumps([{"input_nodes": [], "motion_node": "crack",
                                        "output_nodes": [{"label": 3}]}]),
                           "unit 1: output node 1: expected 'label' to be a string, got 3"),
    "states not a list": (json.dumps([{"input_nodes": [dict(_NODE, states="raw")], "motion_node": "crack",
                                       "output_nodes": []}]), "expected 'states' to be a list of strings"),
    "missing output_nodes": (json.dumps([{"input_nodes": [_NODE], "motion_node": "crack"}]),
                             "unit 1: expected 'output_nodes'"),
    "unit not an object": (json.dumps([["egg"]]), "unit 1: expected a unit"),
    "empty list": ("[]", "no functional units"),
    "a list of objects": (json.dumps([_NODE]), "list of objects"),
    "no functional_units": (json.dumps({"units": []}), "expected 'functional_units'"),
    "api node without object_label": (
        json.dumps({"functional_units": [{"input_nodes": [dict(_API_NODE, object_label=None)],
                                          "motion_node": _MOTION, "output_nodes": []}]}),
        "unit 1: input node 1: expected 'object_label' to be a string, got null"),
    "api motion without label": (
        json.dumps({"functional_units": [{"input_nodes": [_API_NODE], "motion_node": {"motion_id": 1},
                                          "output_nodes": [_API_NODE]}]}),
        "unit 1: motion_node: expected 'motion_label' (a string), got nothing"),
    "api state without label": (
        json.dumps({"functional_units": [{"input_nodes": [dict(_API_NODE, object_states=[{"state_id": 1}])],
                                          "motion_node": _MOTION, "output_nodes": []}]}),
        "unit 1: input node 1: state 1: expected 'state_label' (a string), got nothing"),
}


@pytest.mark.parametrize("name", list(MALFORMED))
def test_malformed_json_raises_parse_error(name, tmp_path):
    text, fragment = MALFORMED[name]
    f = tmp_path / "bad-input.json"
    f.write_text(text, encoding="utf-8")
    with pytest.raises(ParseError) as info:
        read_foon_json(f)
    assert "bad-input.json" in str(info.value)
    assert fragment in str(info.value), str(info.value)


def test_invalid_json_carries_the_line(tmp_path):
    f = tmp_path / "broken.json"
    f.write_text(MALFORMED["invalid JSON"][0], encoding="utf-8")
    with pytest.raises(ParseError) as info:
        read_foon_json(f)
    assert info.value.line == 3 and str(info.value).startswith(f"{f}:3: invalid JSON (")
    assert "expected" in info.value.message


@pytest.mark.parametrize("content", [None, "", b"\x00\x01"])
def test_missing_empty_and_binary_files(content, tmp_path):
    f = tmp_path / "odd.json"
    if isinstance(content, str):
        f.write_text(content)
    elif content is not None:
        f.write_bytes(content)
    with pytest.raises(ParseError, match="odd.json"):
        read_foon_json(f)


def test_every_ingredient_list_and_angle_times_survive_foon_json():
    """foon-111's croquette has `contains {potato,meat mix}` and `floured {flour}`; course-2021-09
    writes times as `<0:22,0:24>`. Both once came back changed from FOON JSON."""
    from foon_opt.io.text import parse_lines

    text = ("//\nO1\tcroquette\t0\nS23\tcontains\t{potato,meat mix}\nS47\tfloured\t{flour}\n"
            "M101\tsprinkle\t<0:22,0:24>\nO1\tcroquette\t0\nS23\tcontains\t{potato,meat mix}\nS12\tfried\n//\n"
            "O1\tcroquette\t0\nS12\tfried\nM61\tpick-and-place\t<Assumed>\nO1\tcroquette\t0\nS12\tfried\nS2\ton\t[plate]\n//\n")
    units = parse_lines(text, "x.txt").units
    doc = json.loads(format_foon_api_json(units))
    back = parse_foon_json(json.dumps(doc), "x.json").units
    assert [[o.lines for o in u.inputs + u.outputs] for u in back] == \
           [[o.lines for o in u.inputs + u.outputs] for u in units]
    assert [(m["motion_node"]["start_time"], m["motion_node"]["end_time"]) for m in doc["functional_units"]] == \
           [("0:22", "0:24"), ("Assumed", "Assumed")]
    first = doc["functional_units"][0]["input_nodes"][0]
    assert first["ingredients"] == ["flour"]     # the list the identity compares, as the official code reads it
    assert {"state_id": 23, "state_label": "contains", "relative_object": "{potato,meat mix}"} in first["object_states"]


# -- an empty item of {a,b,} through JSON ------------------------------------------------------

TRAILING = ("//\nO1\tsugar\t0\nS1\tgranulated\nO2\tbowl\t1\nS2\tempty\nM1\tpour\t<Assumed>\n"
            "O2\tbowl\t0\t!\nS3\tcontains\t{sugar,cinnamon,}\n//\n")


def test_an_empty_item_is_kept_by_every_json_that_carries_ingredients(tmp_path):
    bowl = parse_lines(TRAILING, "f.txt").units[0].outputs[0]
    assert bowl.describe() == "bowl (contains cinnamon, sugar, (empty))"
    written = bowl.to_dict()
    assert written["ingredients"] == ["sugar", "cinnamon", ""]        # not the ["sugar", "cinnamon"] of another object
    kitchen = tmp_path / "k.json"
    kitchen.write_text(json.dumps([written, {"label": "bowl", "ingredients": ["sugar", "cinnamon"]}]))
    comma, full = read_objects(kitchen)
    assert comma.with_identity(bowl.identity) == bowl and full.with_identity(bowl.identity) != bowl
    units = parse_lines(TRAILING, "f.txt").units
    for text in (format_foon_list_json(units), format_foon_api_json(units)):
        assert parse_foon_json(text, "t.json", identity=bowl.identity).units[0].outputs[0] == bowl
    # "{}" is one empty item, as an S line reads it: [""], not the [] of an object with no list
    empty = ObjectNode("bowl", [StateLine("contains", "{", ("",))])
    assert empty.to_dict()["ingredients"] == [""] and ObjectNode("bowl").to_dict()["ingredients"] == []
