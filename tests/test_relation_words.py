"""Relation and ingredient-list words read as written, in every view of an object.

1. an ingredient list on another word than ``contains`` (foon-111's ``S65<TAB>in<TAB>{packet}``)
   is shown on its word, and written back so;
2. the JSON ``container`` is the identity rule's container, the words in ``relations``;
3. a box of a picture (the ``--around`` kitchen box) shows an object's ingredients;
4. a hand-written FOON_API node keeps its ingredients on a bare ``contains`` state;
5. a one-object-a-line kitchen's ``{a,b,}`` is the FOON's ``S<TAB>contains<TAB>{a,b,}``.
"""
from __future__ import annotations

import json

from conftest import need_shared

from foon_opt.identity import INGREDIENTS, StateLine
from foon_opt.io.foonfile import read_foon
from foon_opt.io.jsonfmt import node_from_dict, parse_foon_json
from foon_opt.io.jsonwrite import format_foon_api_json
from foon_opt.io.kitchen import read_objects
from foon_opt.io.text import parse_lines
from foon_opt.io.textwrite import format_official
from foon_opt.model import FunctionalUnit, ObjectNode
from foon_opt.present.layout import Node, node_line
from foon_opt.present.panels import row_text
from foon_opt.present.render import object_detail, tree_graph

PASTEL = "0083-pastel-fried_savory_pastry.txt"


def _objects(foon) -> set[ObjectNode]:
    return {o for u in foon.units for o in (*u.inputs, *u.outputs)}


# -- 1. an ingredient list on its own word ---------------------------------------------------

def test_in_packet_reads_as_written_and_goes_back_so():
    path = need_shared("foon", "foon-111", PASTEL)
    assert path.read_text().splitlines()[178] == "S65\tin\t{packet}"        # line 179
    foon = read_foon(path, warn=lambda m: None)
    carrot = next(o for o in _objects(foon) if o.label == "carrot" and o.shown_ingredient_word == "in")
    assert carrot.describe() == "carrot (diced; in {packet})"
    assert object_detail(carrot) == ["diced", "in {packet}"]
    # the plain state "in" beside a "contains" list is another object under the official rule,
    # and reads differently
    other = ObjectNode("carrot", [StateLine("diced"), StateLine("in"), StateLine("contains", INGREDIENTS,
                                                                                ("packet",))], "official")
    assert other != carrot and other.describe() == "carrot (diced; in; contains packet)"
    written = format_official(list(foon.units)).splitlines()
    assert written.count("S65\tin\t{packet}") == 2 and "S65\tin\t{olive oil}" in written
    # under the course rule the word of a {..} line is not compared, and not shown
    assert carrot.with_identity("course").describe() == "carrot (diced; contains packet)"


# -- 2. the JSON container --------------------------------------------------------------------

def test_json_container_follows_the_identity_rule():
    lines = [StateLine("heated"), StateLine("on", "[", "stove")]
    pot = ObjectNode("pot", lines, "official")
    assert pot.to_dict() == {"label": "pot", "states": ["heated"], "ingredients": [], "container": None,
                             "relations": [["on", "stove"]]}
    # the course programs take any [x] for the container, and drop the word
    assert pot.with_identity("course").to_dict()["container"] == "stove"
    both = ObjectNode("water", [StateLine("in", "[", "bowl"), StateLine("from", "[", "faucet")], "official")
    assert both.to_dict()["container"] == "bowl"
    assert both.with_identity("course").to_dict()["container"] == "faucet"
    for o in (pot, both):        # and a kitchen file of these dicts reads back the same objects
        assert node_from_dict(o.to_dict()).with_identity("official") == o


def test_retrieve_json_says_the_rule(capsys):
    from conftest import run_cli
    path = need_shared("foon", "foon-111", PASTEL)
    rc, out, err = run_cli(capsys, "retrieve", "--foon", str(path), "--goal", "savory pastry", "--json")
    assert rc == 0, err
    data = json.loads(out)
    assert data["identity"] == "official"
    pots = [o for u in data["units"] for o in u["inputs"] if o["label"] == "pot" and o.get("relations")]
    assert pots and all(o["container"] is None and ["on", "stove"] in o["relations"] for o in pots)


# -- 3. a box of a picture --------------------------------------------------------------------

def test_a_box_row_shows_the_ingredients():
    dressing = ObjectNode.make("salad dressing", ["creamy"], ["mayonnaise", "sugar"], "salad bowl")
    node = Node("o1", "start", dressing.label, object_detail(dressing), dressing.describe(), dressing)
    assert node.detail == ["creamy; in [salad bowl]", "{mayonnaise, sugar}"]
    assert row_text(node) == "salad dressing · creamy; in [salad bowl]\n{mayonnaise, sugar}"
    kitchen = [dressing] + [ObjectNode.make(f"spice {i}", ["ground"]) for i in range(5)]
    salad = ObjectNode.make("salad", ["mixed"])
    g = tree_graph([FunctionalUnit(tuple(kitchen), "mix", (salad,))], goal=salad, layout="panels")
    (panel,) = g.panels()
    box = next(n for n in panel.nodes if n.kind == "kitchen")
    assert row_text(node) in [r for r, _ in box.rows]
    assert "{mayonnaise, sugar}" in node_line(box)


# -- 4. a hand-written FOON_API node --------------------------------------------------------

def _api(states: list[dict], ingredients: list[str]) -> str:
    node = {"object_id": 1, "object_label": "bowl", "object_states": states, "ingredients": ingredients,
            "object_in_motion": "0"}
    spoon = {"object_id": 2, "object_label": "spoon", "object_states": [], "ingredients": []}
    return json.dumps({"functional_units": [{"input_nodes": [node], "motion_node": {"motion_label": "stir"},
                                             "output_nodes": [spoon]}], "source": []})


def test_a_bare_contains_keeps_a_hand_written_ingredient_list():
    states = [{"state_label": "contains"}, {"state_label": "seasoned", "relative_object": "{salt}"}]
    (unit,) = parse_foon_json(_api(states, ["egg", "milk"]), "h.json").units
    (bowl,) = unit.inputs
    assert [(l.word, l.kind, l.value) for l in bowl.lines] == [("contains", "{", ("egg", "milk")),
                                                              ("seasoned", "{", ("salt",))]
    # and that object goes through the writer and back as it is
    (back,) = parse_foon_json(format_foon_api_json([unit]), "w.json").units
    assert back.inputs[0] == bowl and [l[:3] for l in back.inputs[0].lines] == [l[:3] for l in bowl.lines]
    # the writer's own form (the ingredients are the last {..} state's) keeps the contains bare
    (unit,) = parse_foon_json(_api(states, ["salt"]), "w.json").units
    assert [(l.word, l.kind) for l in unit.inputs[0].lines] == [("contains", ""), ("seasoned", "{")]


# -- 5. a kitchen's empty item ----------------------------------------------------------------

def test_a_kitchen_item_written_as_a_foon_object_is_that_object(tmp_path):
    text = "//\nO\tbowl\nS\tcontains\t{a,b,}\nM\tstir\nO\tbowl\nS\tmixed\n//\n"
    (made,) = parse_lines(text, "f.txt").units[0].inputs
    kitchen = tmp_path / "kitchen.txt"
    kitchen.write_text("bowl\t\t{a,b,}\nbowl\tcontains {a,b,}\n")
    first, second = read_objects(kitchen)
    assert first == made and second == made and first.describe() == "bowl (contains a, b, (empty))"
    assert read_objects(kitchen)[0] != ObjectNode.make("bowl", ingredients=["a", "b"])
