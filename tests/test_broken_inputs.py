"""Broken inputs: every user mistake raises a foon_opt error that names the file, the line
(``file:line:``) where there is one, and says what was expected instead.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from conftest import need_shared

from foon_opt import (
    read_foon,
    read_goals,
    read_kitchen,
    read_profile,
    read_utensils,
    resolve_goal,
)
from foon_opt.defaults import default_paths
from foon_opt.errors import AmbiguousGoalError, FoonError, ParseError, UnknownGoalError
from foon_opt.io.foonfile import read_parsed
from foon_opt.io.text import parse_lines
from foon_opt.model import ObjectNode

T = "\t"
QUIET = {"warn": lambda m: None}

# One well-formed unit (6 lines, the last one a // separator).
UNIT = f"O{T}pot\nS{T}empty\nM{T}boil\nO{T}pot\nS{T}hot\n//\n"


def _write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    return path


def _check(err: FoonError, path: Path, line: int | None, phrase: str) -> str:
    """The message names the file, the line (or no line), and says what was expected."""
    msg = str(err)
    if line is None:
        assert msg.startswith(f"{path}: "), msg
        assert not re.match(re.escape(str(path)) + r":\d", msg), msg
    else:
        assert msg.startswith(f"{path}:{line}: "), msg
        assert err.line == line
    assert err.path == str(path)
    assert phrase in msg, msg
    assert "Traceback" not in msg
    return msg


# -- FOON text files -----------------------------------------------------------------------------

FOON_CASES = [
    # id, file content, line of the error (None: the whole file), phrase of the message
    ("s-before-o", f"S{T}hot\nO{T}pot\nM{T}boil\nO{T}pot\n//\n", 1, "S line before any O line; expected O<TAB>label"),
    ("s-before-o-after-sep", UNIT + f"S{T}hot\n", 7, "S line before any O line"),
    ("only-block-without-m", f"O{T}pot\nS{T}empty\nO{T}water\n//\n", 1, "has no M line (motion)"),
    ("only-block-without-m-after-header", f"# recipe\n\n//\nO{T}pot\nS{T}empty\n//\n", 4, "no functional units found"),
    ("second-m", f"O{T}pot\nM{T}boil\nO{T}pot\nM{T}heat\nO{T}pan\n//\n", 4, "a second M line in one unit; expected //"),
    ("unclosed-brace", f"O{T}pot\nS{T}contains{T}{{water,salt\nM{T}boil\nO{T}pot\n//\n", 2, "unclosed '{' in '{water,salt'; expected {a,b,...}"),
    ("unclosed-bracket", f"O{T}pot\nS{T}in{T}[stove\nM{T}boil\nO{T}pot\n//\n", 2, "unclosed '[' in '[stove'; expected [label]"),
    ("brace-on-state", f"O{T}pot\nS{T}contains {{water\nM{T}boil\nO{T}pot\n//\n", 2,
     "expected {...} closed on the same line"),
    ("bracket-on-label", f"O{T}pot [stove\nM{T}boil\nO{T}pot\n//\n", 1, "unbalanced '['"),
    ("o-without-label", UNIT + f"O\nS{T}hot\n", 7, "expected O<TAB>label"),
    ("o-with-empty-label", UNIT + f"O{T}\nS{T}hot\n", 7, "expected O<TAB>label"),
    ("s-without-state", f"O{T}pot\nS{T}\nM{T}boil\nO{T}pot\n//\n", 2, "expected S<TAB>state"),
    ("m-without-motion", f"O{T}pot\nM{T}\nO{T}pot\n//\n", 2, "expected M<TAB>motion"),
    ("unknown-tag", f"O{T}pot\nX{T}what\nM{T}boil\nO{T}pot\n//\n", 2, "expected a line starting with O, S, M, // or #"),
    ("lowercase-tag", UNIT + UNIT + f"o{T}pan\n", 13, "expected a line starting with O, S, M"),
    ("spaces-not-tabs", "O pot\nS hot\nM boil\nO pot\n//\n", 1, "fields must be separated by TAB"),
    ("spaces-on-m-line", f"O{T}pot\nM boil\nO{T}pot\n//\n", 2, "fields must be separated by TAB"),
    ("spaces-before-a-tag", f"O{T}pot\n  S{T}hot\nM{T}boil\nO{T}pot\n//\n", 2, "starts with spaces before its S tag"),
    ("tab-before-a-tag", f"{T}O{T}pot\nM{T}boil\nO{T}pot\n//\n", 1, "expected a line starting with O, S, M"),
    ("bad-relation", f"O{T}pot\nS{T}in{T}stove\nM{T}boil\nO{T}pot\n//\n", 2, "expected {ingredients} or [related object]"),
    ("empty-file", "", None, "empty file; expected a FOON text file"),
    ("whitespace-only", "  \n\t\n   \r\n", None, "empty file; expected a FOON text file"),
    ("comments-only", "# a header\n# nothing else\n", None, "no functional units found; expected O/S lines, an M line"),
    ("separators-only", "//\n//\n", None, "no functional units found"),
    ("binary-nul", b"O\tpot\x00\x00\x01\nM\tboil\n", None, "binary file (NUL bytes)"),
    ("latin-1", "O\tpot\nS\tcaf\xe9 au lait\nM\tboil\n".encode("latin-1"), 2, "not UTF-8 text"),
    ("latin-1-late", (UNIT * 3 + "O\tcr\xe8me\n").encode("latin-1"), 19, "not UTF-8 text"),
]


@pytest.mark.parametrize("content,line,phrase", [c[1:] for c in FOON_CASES], ids=[c[0] for c in FOON_CASES])
def test_broken_foon_text(tmp_path, content, line, phrase):
    path = _write(tmp_path, "broken.txt", content)
    with pytest.raises(ParseError) as ei:
        read_foon(path, **QUIET)
    _check(ei.value, path, line, phrase)


def test_one_block_without_m_is_a_warning_and_the_others_are_read(tmp_path):
    # Lines 1-6: a unit; 7-9: a block without an M line; 10-15: another unit.
    path = _write(tmp_path, "partial.txt", UNIT + f"O{T}pan\nS{T}cold\n//\n" + UNIT.replace("boil", "heat"))
    warnings: list[str] = []
    foon = read_foon(path, warn=warnings.append)
    assert foon.n_units == 2
    assert sorted(u.motion for u in foon.units) == ["boil", "heat"]
    assert len(warnings) == 1
    assert warnings[0].startswith(f"{path}:7: ") and "without an M line (motion)" in warnings[0]
    assert "its 1 object was skipped" in warnings[0]


def test_warning_points_at_the_block_not_at_a_comment_before_it(tmp_path):
    path = _write(tmp_path, "commented.txt", UNIT + f"# a stray block\n\nO{T}pan\n//\n" + UNIT)
    warnings: list[str] = []
    read_foon(path, warn=warnings.append)
    assert [w.split(": ")[0] for w in warnings] == [f"{path}:9"]


def test_unit_without_outputs_is_a_warning_with_its_line(tmp_path):
    path = _write(tmp_path, "noout.txt", UNIT + f"O{T}pan\nM{T}wipe\n//\n")
    warnings: list[str] = []
    foon = read_foon(path, warn=warnings.append)
    assert foon.n_units == 2
    assert warnings == [f"{path}:7: unit 'wipe' has no output objects"]


def test_missing_file(tmp_path):
    path = tmp_path / "nope.txt"
    with pytest.raises(ParseError) as ei:
        read_foon(path)
    _check(ei.value, path, None, "no such file; expected a FOON text file")


def test_missing_json_file(tmp_path):
    path = tmp_path / "nope.json"
    with pytest.raises(ParseError) as ei:
        read_foon(path)
    _check(ei.value, path, None, "no such file; expected FOON JSON")


def test_folder_without_foon_files(tmp_path):
    (tmp_path / "README.md").write_text("not a FOON\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "unit.txt").write_text(UNIT)       # subfolders are not searched
    with pytest.raises(ParseError) as ei:
        read_foon(tmp_path)
    _check(ei.value, tmp_path, None, "folder holds no FOON files (FOON.txt, or subgraphs: *.txt, *.foon, *.json)")


def test_one_broken_file_in_a_folder_is_named(tmp_path):
    _write(tmp_path, "a.txt", UNIT)
    bad = _write(tmp_path, "b.txt", UNIT + f"S{T}orphan\n")
    with pytest.raises(ParseError) as ei:
        read_foon(tmp_path, **QUIET)
    _check(ei.value, bad, 7, "S line before any O line")


def test_official_format_forced_on_a_course_file():
    path = need_shared("foon", "course-2021-10", "FOON.txt")
    with pytest.raises(ParseError) as ei:
        read_foon(path, "official", **QUIET)
    # Line 1 is a # header, line 2 the first //, line 3 the first O line (no id).
    _check(ei.value, path, 3, "expected an id after O (official format, e.g. O12)")


def test_course_format_forced_on_an_official_file():
    path = need_shared("foon", "foon-111", "0001-whipped_cream.txt")
    with pytest.raises(ParseError) as ei:
        read_foon(path, "course", **QUIET)
    _check(ei.value, path, 4, "unexpected id O278 in the course format")


def test_official_format_forced_on_a_small_course_file(tmp_path):
    path = _write(tmp_path, "course.txt", "//\n" + UNIT)
    with pytest.raises(ParseError) as ei:
        read_foon(path, "official")
    _check(ei.value, path, 2, "expected an id after O")


def test_json_format_forced_on_a_text_file(tmp_path):
    path = _write(tmp_path, "course.txt", UNIT)
    with pytest.raises(ParseError) as ei:
        read_foon(path, "json")
    _check(ei.value, path, 1, "invalid JSON")


def test_kitchen_list_given_as_a_foon(tmp_path):
    path = _write(tmp_path, "kitchen.json", '[{"label": "pot", "states": ["empty"]}]')
    with pytest.raises(ParseError) as ei:
        read_foon(path)
    _check(ei.value, path, None, "a list of objects (like kitchen.json or goal_nodes.json), not of units")


def test_unknown_format_name_is_rejected():
    with pytest.raises(ValueError, match="unknown format 'xml'; choose from auto, course"):
        read_foon(default_paths()["foon"], "xml")


# -- objects (kitchen and goal files) -------------------------------------------------------------

KITCHEN_CASES = [
    ("json-missing-comma", "kitchen.json", '[\n  {"label": "pot"},\n  {"label": "pan"}\n  {"label": "cup"}\n]\n', 4,
     "invalid JSON (Expecting ',' delimiter"),
    ("json-trailing-comma", "kitchen.json", '[\n  {"label": "pot",}\n]\n', 2, "invalid JSON"),
    ("json-truncated", "kitchen.json", '[\n  {"label": "pot"},\n  {"label": "pan"', 3, "invalid JSON"),
    ("json-object-not-list", "kitchen.json", '{"pot": 1, "pan": 2}', 1,
     "without an 'objects', 'kitchen' or 'goals' list"),
    ("json-string-not-list", "kitchen.json", '"pot"\n', 1, "a JSON string, not a list"),
    ("json-number-not-list", "kitchen.json", "42\n", 1, "a JSON number, not a list"),
    ("json-wrapped-not-list", "kitchen.json", '{"kitchen": {"label": "pot"}}', 1, "a JSON object, not a list"),
    ("json-item-without-label", "kitchen.json",
     '[\n  {"label": "pot", "states": ["empty"]},\n  {"label": "pan"},\n  {"states": ["clean"]}\n]\n', 4,
     'item 3: expected an object {"label": ...'),
    ("json-item-number", "kitchen.json", '[\n  "pot",\n  7\n]\n', 3, "item 2: expected an object"),
    ("json-label-not-string", "kitchen.json", '[{"label": 3}]', 1, "item 1: expected 'label' to be a string, got 3"),
    ("json-states-not-strings", "kitchen.json", '[\n  {"label": "pot", "states": [1, 2]}\n]', 2,
     "expected 'states' to be a list of strings"),
    ("os-text-m-line", "kitchen.txt", f"O{T}pot\nS{T}empty\nM{T}boil\n", 3, "an M line (a motion): this is a FOON file of units"),
    ("os-text-s-first", "kitchen.txt", f"S{T}empty\nO{T}pot\n", 1, "S line before any O line"),
    ("os-text-unclosed", "kitchen.txt", f"O{T}pot\nS{T}contains{T}{{water\n", 2, "unclosed '{'"),
    ("plain-unclosed", "kitchen.txt", f"pot\nbowl{T}empty{T}[shelf\n", 2, "unclosed '['"),
    ("comments-only", "kitchen.txt", "# my kitchen\n# (to do)\n", None, "only comments, no objects"),
    ("empty", "kitchen.json", "\n\n", None, "empty file; expected a list of objects"),
    ("binary", "kitchen.json", b"[\x00\x00]", None, "binary file (NUL bytes)"),
]


@pytest.mark.parametrize("name,content,line,phrase", [c[1:] for c in KITCHEN_CASES], ids=[c[0] for c in KITCHEN_CASES])
def test_broken_kitchen(tmp_path, name, content, line, phrase):
    path = _write(tmp_path, name, content)
    with pytest.raises(ParseError) as ei:
        read_kitchen(path)
    _check(ei.value, path, line, phrase)


def test_broken_goal_file_is_reported_like_a_kitchen(tmp_path):
    path = _write(tmp_path, "goal_nodes.json", '[\n  {"label": "macaroni"},\n  {"label": ["ice"]}\n]\n')
    with pytest.raises(ParseError) as ei:
        read_goals(path)
    _check(ei.value, path, 3, "item 2: expected 'label' to be a string, got a list of 1 item")


def test_missing_kitchen(tmp_path):
    path = tmp_path / "kitchen.json"
    with pytest.raises(ParseError) as ei:
        read_kitchen(path)
    _check(ei.value, path, None, "no such file; expected a list of objects")


def test_folder_given_as_kitchen(tmp_path):
    with pytest.raises(ParseError) as ei:
        read_kitchen(tmp_path)
    _check(ei.value, tmp_path, None, "is a folder; expected a list of objects")


def test_good_kitchens_still_read(tmp_path):
    """The checks above do not reject the layouts a kitchen may have."""
    js = _write(tmp_path, "k.json", '{"objects": [{"label": "Pot", "states": ["Empty"]}, "knife"]}')
    assert read_kitchen(js) == [ObjectNode.make("pot", ["empty"]), ObjectNode.make("knife")]
    os_text = _write(tmp_path, "k.txt", f"# kitchen\nO{T}pot\nS{T}contains{T}{{water}}\n//\nO{T}knife\n")
    assert read_kitchen(os_text) == [ObjectNode.make("pot", [], ["water"]), ObjectNode.make("knife")]
    plain = _write(tmp_path, "k2.txt", f"# labels\nknife\nbowl{T}empty{T}[shelf]\n")
    assert read_kitchen(plain) == [ObjectNode.make("knife"), ObjectNode.make("bowl", ["empty"], container="shelf")]


# -- profiles and utensils -------------------------------------------------------------------------

@pytest.mark.parametrize("rate", ["0", "0.0", "1.5", "-1", "nan", "inf", "1e-400"])
def test_profile_rate_outside_unit_interval(tmp_path, rate):
    path = _write(tmp_path, "motion.txt", f"# rates\nboil{T}0.9\nstir{T}{rate}\n")
    with pytest.raises(ParseError) as ei:
        read_profile(path)
    msg = _check(ei.value, path, 3, "is outside (0, 1]")
    assert f"success rate {rate} " in msg                # the value as the user wrote it


@pytest.mark.parametrize("rate", ["abc", "0,5", "50%", "high"])
def test_profile_rate_not_a_number(tmp_path, rate):
    path = _write(tmp_path, "motion.txt", f"boil{T}0.9\n\nstir{T}{rate}\n")
    with pytest.raises(ParseError) as ei:
        read_profile(path)
    msg = _check(ei.value, path, 3, "expected a success rate (a number in (0, 1])")
    assert repr(rate) in msg


def test_profile_override_rate_checked_too(tmp_path):
    path = _write(tmp_path, "motion.txt", f"boil{T}0.9\nboil{T}egg{T}2\n")
    with pytest.raises(ParseError) as ei:
        read_profile(path)
    _check(ei.value, path, 2, "success rate 2 is outside (0, 1]")


@pytest.mark.parametrize("line", ["boil", f"boil{T}pot{T}0.5{T}extra", "boil 0.5"],
                         ids=["one-field", "four-fields", "space-separated"])
def test_profile_wrong_number_of_fields(tmp_path, line):
    path = _write(tmp_path, "motion.txt", f"stir{T}0.9\n{line}\n")
    with pytest.raises(ParseError) as ei:
        read_profile(path)
    _check(ei.value, path, 2, "expected 'motion<TAB>rate' or 'motion<TAB>object<TAB>rate'")


def test_profile_same_motion_two_rates(tmp_path):
    path = _write(tmp_path, "motion.txt", f"stir{T}0.9\nboil{T}0.8\nstir{T}0.5\n")
    with pytest.raises(ParseError) as ei:
        read_profile(path)
    _check(ei.value, path, 3, "motion 'stir' is given two rates")


def test_profile_without_rates(tmp_path):
    path = _write(tmp_path, "motion.txt", "# nothing here yet\n")
    with pytest.raises(ParseError) as ei:
        read_profile(path)
    _check(ei.value, path, None, "no rates found; expected a success-rate profile")


def test_binary_utensils(tmp_path):
    path = _write(tmp_path, "utensils.txt", b"knife\x00spoon\n")
    with pytest.raises(ParseError) as ei:
        read_utensils(path)
    _check(ei.value, path, None, "binary file (NUL bytes); expected a list of utensil labels")


# -- goals -------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def embedded():
    return read_foon(default_paths()["foon"], **QUIET)


def test_unknown_goal_lists_close_matches(embedded):
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(embedded, "macaron")
    msg = str(ei.value)
    assert "goal 'macaron' is not an object of this FOON" in msg
    assert "closest labels: 'macaroni'" in msg
    assert ei.value.close_matches[0] == "macaroni"


def test_unknown_goal_is_case_and_space_insensitive_before_failing(embedded):
    assert resolve_goal(embedded, "  MACARONI ", states=["cooked"]).label == "macaroni"
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(embedded, "Tea Cupp")
    assert "'tea cup'" in str(ei.value)


def test_unknown_goal_without_any_close_label(embedded):
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(embedded, "zzqxj")
    assert "not an object of this FOON" in str(ei.value) and "closest" not in str(ei.value)
    assert ei.value.close_matches == []


def test_unknown_goal_in_the_goal_file(embedded):
    goals = read_goals(default_paths()["goals"])
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(embedded, "macaron", goals)
    # any label of the FOON is a goal with a goals file too: the closest labels are the FOON's
    assert "closest labels: 'macaroni'" in str(ei.value) and "Pick a label" not in str(ei.value)


def test_goal_states_that_match_nothing(embedded):
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(embedded, "macaroni", states=["burnt"])
    assert "No object with that label has those states/container" in str(ei.value)


def test_extra_field_on_a_state_line_is_an_error():
    with pytest.raises(ParseError) as ei:
        parse_lines("O\tegg\nS\traw\nM\tpick-and-place\nO\tegg\nS\ton\t[plate]\t1\n//\n", "x.txt")
    _check(ei.value, Path("x.txt"), 5, "unexpected field '1' after '[plate]'")    # it was dropped silently


def test_ambiguous_goal_lists_candidates(embedded):
    with pytest.raises(AmbiguousGoalError) as ei:
        resolve_goal(embedded, "tea cup")
    msg = str(ei.value)
    made = [o for o in embedded.objects if o.label == "tea cup" and embedded.producers[embedded.object_id[o]]]
    every = [o for o in embedded.objects if o.label == "tea cup"]
    assert len(ei.value.candidates) == len(made) >= 2 and len(every) > len(made)
    # the count is every tea cup; those no unit makes are said after the list (one may match a
    # --state too, and the next message would list it)
    assert f"goal label 'tea cup' names {len(every)} objects" in msg
    assert msg.splitlines()[-1].startswith("  (not listed, as no unit makes them: tea cup")
    # no tea cup is in a container, so the hint names --state alone; four have no states, so it
    # says --state cannot tell those apart
    assert "pick one with --goals FILE" in msg and "--container" not in msg
    assert ("or add --state (it cannot tell apart those that differ only in states one has on top of another's "
            "and their ingredients); retrieve and compare also pick by ingredients: --with ING, --without ING:") in msg
    for o in made:
        assert o.describe() in ei.value.candidates and f"\n  {o.describe()}" in msg
    # Narrowing by a state picks one of them.
    assert resolve_goal(embedded, "tea cup", states=["sweetened tea"]).states == ("sweetened tea",)


def test_ambiguous_goal_in_a_goal_file(embedded, tmp_path):
    path = _write(tmp_path, "goal_nodes.json",
                  '[{"label": "macaroni", "states": ["cooked"], "container": "pot"},'
                  ' {"label": "macaroni", "states": ["uncooked"], "container": "box"}]')
    with pytest.raises(AmbiguousGoalError) as ei:
        resolve_goal(embedded, "macaroni", read_goals(path))
    assert ei.value.candidates == ["macaroni (cooked; in [pot])", "macaroni (uncooked; in [box])"]
    msg = str(ei.value)
    assert "the goal file holds 2 objects with it" in msg and "--state/--container" in msg
    assert "--goals FILE" not in msg          # a goal file is what was given already


def test_goal_file_object_missing_from_the_foon(embedded, tmp_path):
    path = _write(tmp_path, "goal_nodes.json", '[{"label": "macaroni", "states": ["fried"]}]')
    with pytest.raises(UnknownGoalError) as ei:
        resolve_goal(embedded, "macaroni", read_goals(path))
    assert "goal 'macaroni (fried)' is not an object of this FOON" in str(ei.value)
    assert "The goal file names an object this FOON does not hold" in str(ei.value)


def test_parse_lines_rejects_an_unknown_dialect():
    with pytest.raises(ValueError, match="unknown dialect 'xml'"):
        parse_lines(UNIT, "x.txt", "xml")


def test_every_error_is_a_foon_error():
    assert issubclass(ParseError, FoonError)
    assert issubclass(UnknownGoalError, FoonError) and issubclass(AmbiguousGoalError, FoonError)


def test_goal_file_label_with_states_that_match_nothing():
    from foon_opt.goals import goal_from_file

    goals = [ObjectNode.make("macaroni", ["cooked"], container="pot")]
    with pytest.raises(UnknownGoalError, match="no goal with that label has those states|No goal with that label"):
        goal_from_file(goals, "macaroni", ["raw"])
    assert goal_from_file(goals, "Macaroni ", ["cooked"]) == goals[0]


# -- fields beyond an official O or M line's grammar (FORMATS.md section 1) -----------------------

OFFICIAL = f"//\nO1{T}bread{T}0\nS1{T}whole\nM1{T}cut{T}<Assumed>\nO1{T}bread{T}0\nS2{T}sliced\n//\n"


@pytest.mark.parametrize("old,new,phrase", [
    (f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}5{T}extra\nS1",
     "field 5 'extra' of the O line ignored; an O line is O<TAB>label<TAB>flag[<TAB>goal]"),
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}<Assumed>{T}robot",
     "field 4 'robot' of the M line ignored: an entity without its rate"),
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}1:00{T}1:10{T}robot",
     "field 5 'robot' of the M line ignored: an entity without its rate"),
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}1:00{T}1:10{T}robot{T}0.9{T}more",
     "field 7 'more' of the M line ignored; an M line is M<TAB>motion<TAB>times[<TAB>entity<TAB>rate]"),
])
def test_a_field_beyond_an_official_line_is_a_warning_with_its_line(tmp_path, old, new, phrase):
    path = _write(tmp_path, "extra.txt", OFFICIAL.replace(old, new, 1))
    warnings: list[str] = []
    foon = read_foon(path, warn=warnings.append)
    line = 2 if old.startswith("O") else 4
    assert foon.n_units == 1 and len(warnings) == 1, warnings
    assert warnings[0].startswith(f"{path}:{line}: ") and phrase in warnings[0], warnings[0]


@pytest.mark.parametrize("old,new", [
    (f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}5\nS1"),          # the goal field FORMATS.md documents
    (f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}!\nS1"),
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}<Assumed>{T}robot{T}0.9"),   # entity and rate
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}1:00{T}1:10"),
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}<Assumed>{T}<Assumed>"),     # two times, each in "<..>"
    (f"M1{T}cut{T}<Assumed>", f"M1{T}cut{T}<Assumed>{T}<Assumed>{T}robot{T}0.9"),
])
def test_the_fields_the_grammar_allows_stay_silent(tmp_path, old, new):
    path = _write(tmp_path, "allowed.txt", OFFICIAL.replace(old, new, 1))
    warnings: list[str] = []
    assert read_foon(path, warn=warnings.append).n_units == 1 and warnings == []


def test_grouped_warnings_give_each_line_its_own_value(tmp_path, capsys):
    """Two O lines whose extra fields differ: one grouped warning, each line with its own field
    and value (it once printed the first line's for both); identical warnings stay one line."""
    from foon_opt.cli.common import Console

    unit = OFFICIAL.replace(f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}5{T}more\nS1", 1)
    path = _write(tmp_path, "extra.txt", unit + unit.replace(f"5{T}more", f"5{T}{T}x")[3:])
    console = Console()
    read_foon(path, warn=console.quirk)
    console.quirk(f"{path}:30: unit 'cut' has no output objects")
    console.quirk(f"{path}:40: unit 'cut' has no output objects")
    console.flush()
    assert capsys.readouterr().err.splitlines() == [
        f"warning: {path}: 2 times (lines 2 (5 'more'), 8 (6 'x')): field … of the O line ignored; "
        "an O line is O<TAB>label<TAB>flag[<TAB>goal]",
        f"warning: {path}: 2 times (lines 30, 40): unit 'cut' has no output objects"]


def test_a_goal_field_that_is_neither_a_number_nor_a_bang_is_said_and_marks_no_goal(tmp_path):
    """foon-111 marks its goal with a number, the official writer with '!'; the official reader
    ignores any other word there, so 'extra' marks no goal, and the reader says so."""
    path = _write(tmp_path, "mark.txt", OFFICIAL.replace(f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}extra\nS1", 1))
    warnings: list[str] = []
    parsed = read_parsed(path, warn=warnings.append)
    assert parsed.goals == [] and len(warnings) == 1
    assert warnings[0].startswith(f"{path}:2: goal field 'extra' is neither a number nor '!'"), warnings
    marked = _write(tmp_path, "m2.txt", OFFICIAL.replace(f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}7\nS1", 1))
    assert [g.label for g in read_parsed(marked).goals] == ["bread"]
    # a field beyond that one is said in the same warning (it went unsaid)
    both = _write(tmp_path, "m3.txt", OFFICIAL.replace(f"O1{T}bread{T}0\nS1", f"O1{T}bread{T}0{T}extra{T}more\nS1", 1))
    warnings.clear()
    read_parsed(both, warn=warnings.append)
    assert len(warnings) == 1 and warnings[0].endswith("; and field 5 'more' of the O line ignored; an O line is "
                                                       "O<TAB>label<TAB>flag[<TAB>goal]"), warnings
