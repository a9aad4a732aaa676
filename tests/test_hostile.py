"""Hostile labels through every reader and writer: a round trip or a clean refusal, never a
broken or injected output.

The corpus holds control characters, CR, NUL, braces, brackets, quotes, DOT and HTML
injections, a lone surrogate and a 10,000-character label, in every role a label can take
(object label, state, ingredient, related object, motion, time). Each is written into FOON
JSON (both layouts) and, where a text file can hold it, FOON text; every reader either
refuses the file (a ParseError naming it) or reads it, and then every writer either refuses
(an OutputError naming the object, before anything is written) or writes text that reads
back as the same labels. DOT and SVG are render.py's (tested there).
"""
from __future__ import annotations

import json

import networkx as nx
import pytest

from foon_opt import Context, Foon, retrieve
from foon_opt.analysis.treefiles import pattern_files
from foon_opt.errors import FoonError, InputError, OutputError, ParseError
from foon_opt.export import export_texts, format_graphml, format_pddl, plan_with_pyperplan
from foon_opt.export import pddl as pddl_module
from foon_opt.io.foonfile import format_tree, read_foon, read_parsed
from foon_opt.io.jsonfmt import parse_foon_json
from foon_opt.io.jsonwrite import format_foon_list_json
from foon_opt.io.kitchen import read_objects
from foon_opt.io.text import parse_lines
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode as O
from foon_opt.profile import Profile

HOSTILE = {
    "newline": "egg\n#x", "cr": "egg\rO\tspoon", "crlf": "egg\r\n//", "tab": "egg\twhite", "nul": "egg\x00",
    "esc": "egg\x1b[31m", "ff": "egg\x0cpage", "vt": "egg\x0b", "del": "egg\x7f", "nel": "egg\x85",
    "line-sep": "egg\u2028x", "braces": "{egg}", "open-brace": "egg{", "brackets": "[egg]", "close-bracket": "egg]",
    "comma": "egg,milk", "dquote": 'egg "large"', "squote": "egg's", "dot": '"; rankdir=LR; x="',
    "html": "<script>alert(1)</script>", "amp": "a & b &amp;", "cdata": "]]>", "semicolon": "egg ; (:action x",
    "lead-blank": " egg", "trail-blank": "egg ", "upper": "Egg", "unicode": "crème brûlée 🧑\u200d🍳",
    "long": "e" * 10_000, "traversal": "../../../../etc/passwd", "surrogate": "egg\ud800",
}
ROLES = ("label", "state", "ingredient", "container", "motion", "time")


def shape(units):
    """What a round trip must keep: motions, times, and every object's label and lines."""
    def obj(o):
        return o.label, tuple((l.word, l.kind, l.value) for l in o.lines)
    return [(u.motion, tuple(t for t in (u.times or ()) if t not in ("Assumed",)), tuple(map(obj, u.inputs)),
             tuple(map(obj, u.outputs))) for u in units]


def api_json(role: str, text: str) -> str:
    """A FOON_API JSON file with ``text`` in ``role``; written with \\u escapes, as a hostile
    producer could."""
    state = {"state_id": 1, "state_label": text if role == "state" else "whole"}
    if role == "container":
        state = {"state_id": 2, "state_label": "in", "relative_object": text}
    node = {"object_id": 1, "object_label": text if role == "label" else "egg", "object_states": [state],
            "ingredients": [text] if role == "ingredient" else [], "object_in_motion": "0"}
    if role == "ingredient":
        node["object_states"].append({"state_id": 3, "state_label": "contains"})
    out = {"object_id": 2, "object_label": "bowl", "object_states": [{"state_id": 4, "state_label": "full"}],
           "ingredients": [], "object_in_motion": "0"}
    motion = {"motion_id": 1, "motion_label": text if role == "motion" else "crack",
              "start_time": text if role == "time" else "0:01", "end_time": "0:02"}
    return json.dumps({"functional_units": [{"input_nodes": [node], "motion_node": motion,
                                             "output_nodes": [out]}], "source": ["test"]})


def list_json(role: str, text: str) -> str:
    node = {"label": text if role == "label" else "egg", "states": [text] if role == "state" else ["whole"],
            "ingredients": [text] if role == "ingredient" else [], "container": text if role == "container" else None}
    unit = {"input_nodes": [node], "motion_node": text if role == "motion" else "crack",
            "output_nodes": [{"label": "bowl", "states": ["full"], "ingredients": [], "container": None}]}
    return json.dumps([unit])


def check_writers(units, name: str) -> list[str]:
    """Every writer: a refusal naming the object, or a round trip. Returns the refused formats."""
    refused = []
    want = shape(units)
    for fmt in ("course", "official", "json"):
        try:
            text = format_tree(units, fmt)
        except OutputError as e:
            assert "cannot write unit" in str(e) and "nothing was written" in str(e), str(e)
            refused.append(fmt)
            continue
        back = parse_foon_json(text, "back.json") if fmt == "json" else parse_lines(text, "back.txt")
        if fmt == "course":           # the course format has no times
            assert [s[:1] + s[2:] for s in shape(back.units)] == [s[:1] + s[2:] for s in want], (name, fmt)
        else:
            assert shape(back.units) == want, (name, fmt)
        assert back.units == units
    def parts(us):        # what the bare-list layout keeps: no ids, times or relation words
        return [(u.motion, [o.to_dict() for o in u.inputs], [o.to_dict() for o in u.outputs]) for u in us]
    assert parts(parse_foon_json(format_foon_list_json(units), "list.json").units) == parts(units), name
    foon = Foon.from_units(units)
    try:
        g = nx.parse_graphml(format_graphml(foon))
    except OutputError as e:
        assert "as GraphML" in str(e) and "nothing was written" in str(e)
        refused.append("graphml")
    else:
        labels = {d["label"] for _, d in g.nodes(data=True)}
        assert labels == {o.label for o in foon.objects} | {u.motion for u in foon.units}, name
    check_pddl(foon, name)
    return refused


def check_pddl(foon, name: str) -> None:
    """PDDL never fails and no label reaches it outside a comment; comments are printable ASCII."""
    ctx = Context(foon, frozenset([foon.objects[0]]), Profile({}, {}, 1.0), "strict")
    goal = foon.unit_outputs[0][0]
    for text in format_pddl(ctx, goal):
        assert text.isascii(), name
        for line in text.split("\n"):
            assert all(c == "\t" or " " <= c <= "~" for c in line), (name, line)
            code = line.split(";", 1)[0]
            assert set(code) <= set("abcdefghijklmnopqrstuvwxyz0123456789()-: "), (name, code)


@pytest.mark.parametrize("role", ROLES)
@pytest.mark.parametrize("name", list(HOSTILE))
def test_hostile_json_round_trips_or_is_refused(tmp_path, name, role):
    text = HOSTILE[name]
    for layout, content in (("api", api_json(role, text)), ("list", list_json(role, text))):
        if layout == "list" and role == "time":
            continue
        path = tmp_path / f"{layout}.json"
        path.write_text(content, encoding="ascii")
        try:
            parsed = read_parsed(path)
        except ParseError as e:
            assert str(e).startswith(f"{path}:1: a lone surrogate") and name == "surrogate", str(e)
            continue
        assert name != "surrogate", "a lone surrogate must be refused on read"
        refused = check_writers(parsed.units, f"{name}/{role}/{layout}")
        # JSON holds any label the readers accept: the FOON_API writer never refuses.
        assert "json" not in refused


@pytest.mark.parametrize("name", [n for n, t in HOSTILE.items() if "\n" not in t and "\r" not in t])
def test_hostile_text_files_round_trip_or_are_refused(tmp_path, name):
    text = HOSTILE[name]
    path = tmp_path / "foon.txt"
    try:
        path.write_text(f"//\nO\t{text}\nS\twhole\nM\tcrack\nO\tbowl\nS\tcontains\t{{{text}}}\n//\n", encoding="utf-8")
    except UnicodeEncodeError:
        assert name == "surrogate"          # no UTF-8 file can hold one: the text readers never see it
        return
    try:
        units = read_parsed(path).units
    except ParseError as e:
        assert str(e).startswith(str(path)) and any(w in str(e) for w in (
            "binary", "control character", "unbalanced", "unclosed", "expected a TAB before it")), str(e)
        return
    check_writers(units, name)


@pytest.mark.parametrize("name", list(HOSTILE))
def test_hostile_kitchen_and_goal_files_are_read_or_refused(tmp_path, name):
    text = HOSTILE[name]
    item = {"label": text, "states": [text], "ingredients": [text], "container": text}
    path = tmp_path / "kitchen.json"
    path.write_text(json.dumps(["pot", item, text]), encoding="ascii")
    try:
        objs = read_objects(path)
    except ParseError as e:
        assert name == "surrogate" and str(e).startswith(f"{path}:1: a lone surrogate"), str(e)
        return
    assert objs[1].label == text.strip().lower() and objs[2].label == text.strip().lower()
    if "\t" not in text and "\n" not in text and "\r" not in text and name != "nul":
        path = tmp_path / "kitchen.txt"             # the same label as a line of a plain kitchen list
        path.write_text(f"pot\n{text}\n", encoding="utf-8")
        try:
            assert read_objects(path)[1].label == text.strip().lower()
        except ParseError as e:
            assert str(e).startswith(f"{path}:2: ") and ("control character" in str(e) or "TAB" in str(e)), str(e)


def test_a_newline_in_a_json_label_never_becomes_a_line_of_text(tmp_path):
    path = tmp_path / "f.json"
    path.write_text(list_json("label", "egg\n#x"), encoding="utf-8")
    units = read_parsed(path).units
    with pytest.raises(OutputError, match=r"its label 'egg\\n#x' holds the control character '\\n'"):
        format_tree(units, "course")
    with pytest.raises(OutputError, match="object 'egg"):
        format_tree(units, "official")


def test_cli_refusal_names_the_file_and_writes_nothing(capsys, tmp_path):
    from conftest import run_cli
    src = tmp_path / "f.json"
    src.write_text(list_json("label", "egg\x1b[31m"), encoding="utf-8")
    out = tmp_path / "out.txt"
    rc, _, err = run_cli(capsys, "export", "--format", "official", "--foon", src, "--kitchen", "official", "-o", out)
    last = err.strip().splitlines()[-1]
    assert rc == 2 and last.startswith(f"error: {out}: cannot write unit 1") and "\\x1b" in last
    assert not out.exists()
    rc, stdout, err = run_cli(capsys, "export", "--format", "graphml", "--foon", src, "--kitchen", "official")
    last = err.strip().splitlines()[-1]
    assert rc == 2 and last.startswith("error: standard output: cannot write node") and stdout == ""


def test_lone_surrogates_are_refused_on_read_by_every_json_reader(tmp_path):
    f = tmp_path / "foon.json"
    f.write_text(list_json("label", "egg\ud800"), encoding="ascii")
    k = tmp_path / "kitchen.json"
    k.write_text('[\n  {"label": "egg"},\n  {"label": "\\udc00x"}\n]\n', encoding="ascii")
    for reader, path, line in ((read_foon, f, 1), (read_objects, k, 3)):
        with pytest.raises(ParseError) as e:
            reader(path)
        assert e.value.path == str(path) and e.value.line == line and "lone surrogate" in str(e.value)
    # a pair is one character, and reads fine
    k.write_text('["\\ud83e\\uddd1 cook"]', encoding="ascii")
    assert read_objects(k)[0].label == "\U0001f9d1 cook"


# -- PDDL injection ------------------------------------------------------------------------------

# The reproduction: a motion label that ends its comment and rewrites its own action.
INJECTION = ("stir\r    :parameters ()\r    :precondition (and (have-o1))\r    :effect (and (have-o2)))\r"
             "  (:action dummy ;")


def _injected_foon(tmp_path):
    """Unit 1 makes the goal (object 2) from flour (0), which the kitchen lacks, in the oven (1)."""
    unit = {"input_nodes": [{"label": "flour", "states": ["raw"]}, {"label": "oven", "states": ["hot"]}],
            "motion_node": INJECTION, "output_nodes": [{"label": "cake", "states": ["baked"]}]}
    path = tmp_path / "evil.json"
    path.write_text(json.dumps([unit]), encoding="utf-8")
    foon = read_foon(path)
    ctx = Context(foon, frozenset([O.make("oven", ["hot"])]), Profile({}, {}, 1.0), "strict")
    goal = foon.object_id[O.make("cake", ["baked"])]
    assert goal == 2 and foon.object_id[O.make("oven", ["hot"])] == 1 and "\r" in foon.units[0].motion
    return ctx, goal


def test_pddl_of_an_unreachable_goal_has_no_plan_even_with_an_injected_label(tmp_path, monkeypatch):
    pytest.importorskip("pyperplan")
    ctx, goal = _injected_foon(tmp_path)
    assert retrieve(ctx, goal, "ilp").status.value == "unreachable"
    domain, problem = format_pddl(ctx, goal)
    assert "\r" not in domain and "(:action dummy" not in domain.replace("\\r  (:action dummy", "")
    assert plan_with_pyperplan(domain, problem) is None
    # The attack is real: with the old comment writer (only \n removed) pyperplan plans it in one step.
    monkeypatch.setattr(pddl_module, "_comment", lambda text: text.replace("\n", " "))
    old_domain, old_problem = format_pddl(ctx, goal)
    assert plan_with_pyperplan(old_domain, old_problem) == [0]


def test_export_pddl_of_hostile_labels_keeps_one_action_per_unit(tmp_path):
    pytest.importorskip("pyperplan")
    from pyperplan import planner
    units = [U((O.make(HOSTILE[n][:200] if n != "surrogate" else "x", ["raw"]),), HOSTILE["semicolon"] + n,
               (O.make("dish", [n]),)) for n in HOSTILE]
    foon = Foon.from_units(units)
    ctx = Context(foon, frozenset(u.inputs[0] for u in units), Profile({}, {}, 1.0), "strict")
    texts = export_texts("pddl", foon, None, ctx, foon.object_id[units[0].outputs[0]])
    dom, prob = tmp_path / "d.pddl", tmp_path / "p.pddl"
    dom.write_text(texts["domain"]), prob.write_text(texts["problem"])
    parsed = planner._parse(str(dom), str(prob))
    assert len(parsed.domain.actions) == len(units)


# -- {goal} patterns cannot leave their folder -------------------------------------------------

def test_goal_patterns_never_substitute_a_label_that_leaves_the_folder(tmp_path):
    (tmp_path / "trees").mkdir()
    (tmp_path / "trees" / "macaroni.txt").write_text("x")
    (tmp_path / "secret.txt").write_text("x")
    goals = [O.make(label) for label in ("macaroni", "../secret", "..", ".hidden", "a\\b", "nul\x00", "/etc/passwd")]
    name, found = pattern_files(f"peer={tmp_path}/trees/{{goal}}.txt", goals)
    assert name == "peer" and found == {"macaroni": tmp_path / "trees" / "macaroni.txt"}
    with pytest.raises(InputError, match="no such file"):
        pattern_files(f"a={tmp_path}/x{{0}}.txt", goals)          # str.format is never used: no IndexError


def test_refusals_are_foon_errors_so_the_cli_reports_them():
    units = [U((O("egg\x00", [], "course"),), "crack", (O.make("bowl"),))]
    with pytest.raises(FoonError):
        format_tree(units, "official")
