"""Reader defects found by a fresh-eyes tester: relations in the one-object-a-line layout,
brackets of S lines, JSON field and unit messages, and a bare ``contains`` through FOON JSON."""
from __future__ import annotations

import json

import pytest
from conftest import need_shared

from foon_opt.datachecks import kitchen_mismatches
from foon_opt.errors import ParseError
from foon_opt.foon import Foon
from foon_opt.identity import StateLine
from foon_opt.io.foonfile import read_foon, read_parsed
from foon_opt.io.jsonfmt import parse_foon_json, read_foon_json
from foon_opt.io.jsonwrite import format_foon_api_json
from foon_opt.io.kitchen import read_objects
from foon_opt.io.text import parse_lines
from foon_opt.io.textvalues import LineValues
from foon_opt.model import FunctionalUnit, ObjectNode


def _objects(tmp_path, text: str, name: str = "kitchen.tsv") -> list[ObjectNode]:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return read_objects(path)


def _lines(o: ObjectNode) -> list[tuple]:
    return sorted((l.word, l.kind, l.value) for l in o.lines)


# -- 1. a relation in the one-object-a-line layout ------------------------------------------

@pytest.mark.parametrize("row", ["cooking pan\tempty\t\ton [stove]", "cooking pan\tempty,on [stove]"])
def test_a_relation_state_reads_as_the_o_s_lines_read_it(tmp_path, row):
    plain, = _objects(tmp_path, row + "\n")
    os_form, = _objects(tmp_path, "O\tcooking pan\nS\tempty\nS\ton\t[stove]\n", "kitchen.txt")
    as_json, = _objects(tmp_path, json.dumps([{"label": "cooking pan", "states": ["empty"],
                                                "relations": [["on", "stove"]]}]), "kitchen.json")
    assert _lines(plain) == _lines(os_form) == _lines(as_json) == [("empty", "", ""), ("on", "[", "stove")]
    for rule in ("course", "official"):
        assert plain.with_identity(rule) == os_form.with_identity(rule) == as_json.with_identity(rule)


def test_the_rows_name_objects_of_foon_111(tmp_path):
    foon = read_foon(need_shared("foon", "foon-111"), warn=lambda m: None)
    pan, omelette = _objects(tmp_path, "cooking pan\tempty\t\ton [stove]\n"
                                       "omelette\tcooked\t{black pepper,salt}\ton [plate]\n")
    assert pan.with_identity(foon.identity) in foon.object_id
    assert omelette.with_identity(foon.identity) in foon.object_id


@pytest.mark.parametrize("row,phrase", [
    ("pan\tempty,[stove]", "the state '[stove]' has no state word before its '['"),
    ("pan\tstove]", "the state 'stove]' has a stray ']'"),
    ("pan\ton [stove", "unclosed '[' in '[stove'"),
    ("pan\ton [stove]]", "stray ']' after '[stove]'"),
    ("pan\ton [stove] hot", "unexpected field 'hot' after '[stove]'"),
    ("pan\t\t{a,b}}", "stray '}' after '{a,b}'"),
    ("pan\thot\t{a}\tseasoned {b}", "a second ingredient list 'seasoned {b}'"),
    # a field the layout does not hold was read as one more state (then "a typo? other states?")
    ("bread\tsliced\tjunk", "a second states field 'junk'; this layout is one object a line, "
                             "label<TAB>states<TAB>{ingredients}<TAB>[container]"),
    ("bread\tsliced\t{a}\t[b]\textra", "5 fields (the fifth: 'extra'); this layout is one object a line"),
    ("bread\t[b]\textra", "states 'extra' after the container [..] field"),
    ("bread\tsliced\t[a]\t[b]", "a second container [..] field '[b]'"),
])
def test_a_row_that_cannot_be_read_faithfully_stops_at_its_line(tmp_path, row, phrase):
    with pytest.raises(ParseError) as e:
        _objects(tmp_path, "egg\traw\n" + row + "\n")
    assert e.value.line == 2 and phrase in str(e.value), str(e.value)


def test_a_list_on_another_state_and_commas_inside_brackets(tmp_path):
    o, = _objects(tmp_path, "pan\tseasoned {salt,pepper},hot\n")
    assert _lines(o) == [("hot", "", ""), ("seasoned", "{", ("salt", "pepper"))]


def test_an_item_and_its_closest_object_never_read_the_same():
    # a plain state that looks like a relation (JSON "states": ["on [stove]"], or course-2021-10's
    # "under [cooking pan]") is another object than the relation: its description says so
    rel = ObjectNode("cooking pan", [StateLine("empty"), StateLine("on", "[", "stove")])
    plain = ObjectNode("cooking pan", [StateLine("empty"), StateLine("on [stove]")])
    # and an empty item of a trailing comma counts
    full = ObjectNode("bowl", [StateLine("contains", "{", ("a", "b"))])
    comma = ObjectNode("bowl", [StateLine("contains", "{", ("a", "b", ""))])
    for made, item in ((rel, plain), (full, comma)):
        assert made != item and made.describe() != item.describe()
        foon = Foon.from_units([FunctionalUnit((ObjectNode.make(made.label),), "make", (made,))])
        warns, _ = kitchen_mismatches(foon, [item], "k.json")
        assert f"{item.describe()!r} (closest: {made.describe()!r})" in warns[0], warns[0]
    assert plain.describe() == 'cooking pan (empty; "on [stove]")'
    assert comma.describe() == "bowl (contains a, b, (empty))"


# -- 2. brackets of S lines ----------------------------------------------------------------

@pytest.mark.parametrize("field,phrase", [
    ("{heavy cream}}", "stray '}' after '{heavy cream}' in '{heavy cream}}'"),
    ("{heavy cream} extra", "unexpected field 'extra' after '{heavy cream}' (separated from it by a space"),
    ("{heavy cream}\textra", "unexpected field 'extra' after '{heavy cream}'; an S line is"),
    ("{heavy [cream}", "'[' inside '{heavy [cream}'"),
    ("[bowl]]", "stray ']' after '[bowl]'"),
    ("{heavy cream", "unclosed '{' in '{heavy cream'"),
])
def test_a_broken_bracket_field_is_an_error_at_its_line(field, phrase):
    text = f"//\nO1\tcarton\t0\nS23\tcontains\t{field}\nM1\tpour\tAssumed\tAssumed\nO1\tcarton\t0\nS1\tempty\n//\n"
    with pytest.raises(ParseError) as e:
        parse_lines(text, "f.txt")
    assert e.value.line == 3 and phrase in str(e.value), str(e.value)


@pytest.mark.parametrize("line", ["S\tcontains\t{heavy cream}}", "S\tin\t[bowl]]", "S\tin\t[b[owl]"])
def test_the_fast_path_leaves_a_broken_field_to_the_checks(line):
    values = LineValues()
    values.path, values.dialect, values.forced, values.first_id, values.mixed = "f.txt", "course", False, False, True
    assert values.line_values([line]) == [None] == [values.check(line)]


# -- 3. and 4. JSON messages ---------------------------------------------------------------

def test_a_label_that_is_not_a_string_is_named():
    node = {"label": 5, "states": [], "ingredients": [], "container": None}
    text = json.dumps([{"input_nodes": [node], "motion_node": "pour", "output_nodes": [node]}])
    with pytest.raises(ParseError) as e:
        parse_foon_json(text, "x.json")
    assert str(e.value) == "x.json: unit 1: input node 1: expected 'label' to be a string, got 5"


def test_json_units_count_from_1():
    p = read_foon_json(need_shared("foon", "json-subgraphs", "0018-barbecue-style_country_ribs.json"))
    empty = [i + 1 for i, u in enumerate(p.units) if not u.outputs]
    assert empty == [9]
    assert p.warnings == [f"{p.path}: unit 9 ('pick-and-place') has no output objects"]


# -- 5. a bare "contains" through FOON_API JSON ----------------------------------------------

def test_bare_contains_stays_bare_through_foon_api_json():
    parsed = read_parsed(need_shared("foon", "foon-111", "0082-homemade_cheese_pizza.txt"), warn=lambda m: None)
    bare = [o for u in parsed.units for o in u.inputs + u.outputs
            if any(l.word == "contains" and l.kind == "" for l in o.lines)]
    assert bare, "0082 has a bare 'S23<TAB>contains'"
    back = parse_foon_json(format_foon_api_json(parsed.units), "x.json")
    assert [[_lines(o) for o in u.inputs + u.outputs] for u in back.units] == \
        [[_lines(o) for o in u.inputs + u.outputs] for u in parsed.units]


@pytest.mark.parametrize("lines", [
    [StateLine("contains")],                                            # bare
    [StateLine("contains", "{", ("",))],                                # contains {}
    [StateLine("contains"), StateLine("contains", "{", ("a",))],        # bare, then a list
    [StateLine("contains", "{", ("a",)), StateLine("seasoned", "{", ("b",))],
    [StateLine("contains"), StateLine("seasoned", "{", ("b",))],
])
def test_contains_lines_survive_foon_api_json(lines):
    o = ObjectNode("pot", lines, "official")
    back = parse_foon_json(format_foon_api_json([FunctionalUnit((o,), "stir", (o,))]), "x.json")
    assert _lines(back.units[0].inputs[0]) == _lines(o)


# -- a JSON state that reads like a relation or a list: the warning says how to write it -------

@pytest.mark.parametrize("state,made,field", [
    ("on [plate]", StateLine("on", "[", "plate"), '"relations": [["on", "plate"]]'),
    ("in [plate]", StateLine("in", "[", "plate"), '"container": "plate"'),
    ("seasoned {salt,pepper}", StateLine("seasoned", "{", ("salt", "pepper")),
     '"ingredients": ["salt", "pepper"], "container": null, "ingredient_state": "seasoned"'),
])
def test_a_json_state_like_a_relation_or_a_list_gets_its_json_form(tmp_path, state, made, field):
    from foon_opt.goals import goals_file_problem
    from foon_opt.io.jsonfmt import node_from_dict
    from foon_opt.io.kitchen import json_state_hint

    toast = ObjectNode("toast", [StateLine("toasted"), made], "official")
    foon = Foon.from_units([FunctionalUnit((ObjectNode.make("toast"),), "toast", (toast,))], identity="official")
    path = tmp_path / "k.json"
    path.write_text(json.dumps([{"label": "toast", "states": ["toasted", state]}]))
    item, = read_objects(path)
    warns, _ = kitchen_mismatches(foon, [item], "k.json", hint=json_state_hint)
    assert f"correct it in the kitchen file; in JSON the state {state!r} is read as a plain state" in warns[0]
    assert 'write a relation in "relations"' in warns[0] and field in warns[0], warns[0]
    example = json.loads(warns[0].split("e.g. ", 1)[1])
    assert node_from_dict(example).with_identity("official") == toast          # the rewritten item is the object
    problem = goals_file_problem(foon, [item], "g.json", hint=json_state_hint)
    assert "e.g. " in problem and node_from_dict(json.loads(problem.split("e.g. ", 1)[1])).with_identity(
        "official") == toast
    # an O/S text kitchen writes the state as the FOON file does: it reads as the object, no hint
    text = tmp_path / "k.txt"
    text.write_text(f"O\ttoast\nS\ttoasted\nS\t{state.replace(' ', chr(9), 1)}\n")
    (same,) = read_objects(text)
    assert json_state_hint(same) is None and kitchen_mismatches(foon, [same], "k.txt", hint=json_state_hint) == ([], [])
