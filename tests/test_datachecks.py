"""Silent data mistakes get a warning on stderr: a motion the profile does not rate, a kitchen
item whose label (or a close one) the FOON has but no object of it; the real data gets none. And "1 unit", not "1 units"."""
from __future__ import annotations

import json

import pytest
from conftest import need_shared

from foon_opt.cli import main
from foon_opt.datachecks import kitchen_mismatches, unrated_motions
from foon_opt.io.foonfile import read_foon
from foon_opt.io.kitchen import read_kitchen
from foon_opt.model import ObjectNode
from foon_opt.profile import Profile
from foon_opt.wording import counted
from foon_opt.workspace import load

# onion (whole) -chop-> onion (chopped) -fry-> onion (fried): two units, two motions
FOON = ("O\tonion\nS\twhole\nO\tknife\nM\tchop\nO\tonion\nS\tchopped\nO\tknife\n//\n"
        "O\tonion\nS\tchopped\nO\tpan\nM\tfry\nO\tonion\nS\tfried\nO\tpan\n//\n")


def item(label, *states):
    return {"label": label, "states": list(states), "ingredients": [], "container": None}


def data(tmp_path, kitchen, profile="chop\t0.9\n"):
    """A data folder: the FOON above, ``kitchen`` (a list of JSON items) and ``profile``."""
    (tmp_path / "FOON.txt").write_text(FOON)
    (tmp_path / "kitchen.json").write_text(json.dumps(kitchen))
    if profile is not None:
        (tmp_path / "motion.txt").write_text(profile)
    return tmp_path


def run(capsys, *argv):
    capsys.readouterr()
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def warnings_of(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("warning:")]


# -- the profile ---------------------------------------------------------------------------------

def test_a_motion_the_profile_lacks_is_a_warning_naming_it_and_its_rate(capsys, tmp_path):
    d = data(tmp_path, [item("onion", "whole")])
    rc, out, err = run(capsys, "retrieve", "--data", d, "--goal", "onion", "--state", "fried", "--method", "h1")
    assert rc == 0 and "status" in out and "warning" not in out
    hits = [w for w in warnings_of(err) if "no rate for" in w]
    assert hits == [f"warning: {d / 'motion.txt'}: no rate for 1 motion of this FOON ('fry'), so its units get the "
                    "lowest rate given, 0.9; add a 'motion<TAB>rate' line for it to the profile"], err


def test_the_warning_names_the_default_rate_and_caps_the_list(tmp_path):
    foon = load(data(tmp_path, [item("onion", "whole")])).foon
    many = Profile({"stir": 0.5}, default=0.7, source="p.txt")
    text = unrated_motions(foon, many, shown=1)
    assert text == ("p.txt: no rate for 2 motions of this FOON ('chop', and 1 more), so their units get the "
                    "profile's default rate ('*'), 0.7; add a 'motion<TAB>rate' line for each to the profile")


def test_no_profile_and_a_full_profile_give_no_warning(capsys, tmp_path):
    d = data(tmp_path, [item("onion", "whole")], profile=None)
    rc, _, err = run(capsys, "retrieve", "--data", d, "--goal", "onion", "--state", "fried")
    assert rc == 0 and "no rate for" not in err and "no robot profile" in err
    (d / "motion.txt").write_text("chop\t0.9\nfry\t0.8\n")
    rc, _, err = run(capsys, "retrieve", "--data", d, "--goal", "onion", "--state", "fried")
    assert rc == 0 and warnings_of(err) == []


def test_most_reliable_without_a_profile_says_how_to_break_the_tie(capsys, tmp_path):
    """With every rate 1 any tree is the most reliable: the note points to reliability-units."""
    d = data(tmp_path, [item("onion", "whole")], profile=None)
    args = ["retrieve", "--data", d, "--goal", "onion", "--state", "fried", "--method", "ilp"]
    rc, _, err = run(capsys, *args, "--objective", "reliability")
    assert rc == 0 and "--objective reliability-units breaks the tie by the fewest units" in err
    rc, _, err = run(capsys, *args, "--objective", "reliability-units")
    assert rc == 0 and "no rates to compare" in err and "breaks the tie" not in err


def test_compare_without_a_profile_names_the_rows_with_no_rates_to_compare(capsys, tmp_path):
    """compare says what retrieve --method h1 says, for its h1 and ilp:reliability rows."""
    d = data(tmp_path, [item("onion", "whole")], profile=None)
    args = ["compare", "--data", d, "--goal", "onion", "--state", "fried"]
    rc, out, err = run(capsys, *args)
    assert rc == 0 and "note: every success rate is 1 (no profile), so the h1 and ilp:reliability rows have no " \
        "rates to compare\n" in err and "breaks the tie" not in err
    rc, out, err = run(capsys, *args, "--method", "h1", "--method", "h2")
    assert rc == 0 and "so the h1 row has no rates to compare" in err
    rc, out, err = run(capsys, *args, "--method", "h2", "--method", "ilp:units")
    assert rc == 0 and "no rates to compare" not in err
    (d / "motion.txt").write_text("chop\t0.9\nfry\t0.8\n")
    rc, out, err = run(capsys, *args)
    assert rc == 0 and "no rates to compare" not in err


def test_course_2021_10_motion_file_rates_every_motion(course10):
    foon, _, _, profile, _ = course10
    assert len(foon.motions) == 129 and profile.missing(foon.motions) == []
    assert unrated_motions(foon, profile) is None


# -- the kitchen ---------------------------------------------------------------------------------

def test_a_mistyped_kitchen_item_is_a_warning_with_the_closest_object(capsys, tmp_path):
    kitchen = [item("onion", "whole"), item("onion", "choped"), item("onoin", "whole"), item("truffle", "whole")]
    d = data(tmp_path, kitchen, "chop\t0.9\nfry\t0.8\n")
    rc, out, err = run(capsys, "retrieve", "--data", d, "--goal", "onion", "--state", "fried")
    assert rc == 0 and "warning" not in out
    assert warnings_of(err) == [
        f"warning: {d / 'kitchen.json'}: 2 of 4 kitchen items match no object of this FOON, though it has their "
        "labels or close ones (a typo? other states?), so they cannot be used: 'onion (choped)' (closest: "
        "'onion (chopped)'), 'onoin (whole)' "
        "(closest: 'onion (whole)'); correct them in the kitchen file"], err
    # a label far from every FOON label is only unused: a note, as before
    assert "note: kitchen: 1 of 4 items name no object of this FOON and cannot be used: 'truffle (whole)'" in err


def test_the_kitchen_warning_is_sorted_and_capped(tmp_path):
    d = data(tmp_path, [item("onion", s) for s in ("whole", "diced", "sliced", "minced", "peeled", "raw", "grated")])
    ws = load(d, warn=lambda m: None)
    warns, notes = kitchen_mismatches(ws.foon, ws.kitchen, "k.json", shown=2)
    assert notes == [] and len(warns) == 1
    assert warns[0].startswith("k.json: 6 of 7 kitchen items match no object of this FOON")
    assert "'onion (diced)' (closest: " in warns[0] and "'onion (grated)' (closest: " in warns[0]
    assert "'onion (minced)'" not in warns[0] and warns[0].endswith(", and 4 more; correct them in the kitchen file")


def test_one_mistyped_item_is_worded_in_the_singular(tmp_path):
    d = data(tmp_path, [item("onion", "whole"), item("onion", "choped")])
    ws = load(d, warn=lambda m: None)
    warns, _ = kitchen_mismatches(ws.foon, ws.kitchen, "k.json")
    assert warns == ["k.json: 1 of 2 kitchen items matches no object of this FOON, though it has its label or a "
                     "close one (a typo? other states?), so it cannot be used: 'onion (choped)' (closest: "
                     "'onion (chopped)'); correct it in the kitchen file"]


@pytest.mark.parametrize("folder, kitchen", [("course-2021-10", "kitchen.json"), ("course-2021-09", "kitchen.txt")])
def test_the_real_kitchens_give_no_warning(folder, kitchen):
    d = need_shared("foon", folder)
    foon = read_foon(d / "FOON.txt", warn=lambda m: None)
    items = read_kitchen(d / kitchen)
    warns, notes = kitchen_mismatches(foon, items, kitchen)
    assert warns == []
    # course-2021-10's one item no FOON object has is far from every label: ranch dressing, a note
    expected = ["kitchen: 1 of 1174 items name no object of this FOON and cannot be used: 'ranch dressing (creamy)' "
                "(closest: 'salad dressing', 'greek salad dressing')"] if folder == "course-2021-10" else []
    assert notes == expected


def test_course_2021_10_loads_without_a_warning(capsys):
    d = need_shared("foon", "course-2021-10")
    rc, _, err = run(capsys, "retrieve", "--data", d, "--goal", "greek salad", "--method", "h2")
    assert rc == 0
    # its one data quirk (a unit without outputs) is the only warning
    assert [w for w in warnings_of(err) if "has no output objects" not in w] == [], err


def test_the_python_api_sends_the_warnings_to_warn(tmp_path):
    seen = []
    load(data(tmp_path, [item("onion", "choped")]), warn=seen.append)
    assert [s.split(": ", 1)[1][:20] for s in seen] == ["1 of 1 kitchen item ", "no rate for 1 motion"]


def test_an_official_kitchen_is_not_checked_against_its_own_foon(tmp_path):
    foon = load(data(tmp_path, [item("onion", "whole")]), warn=lambda m: None).foon
    assert kitchen_mismatches(foon, foon.official_kitchen(), "official") == ([], [])
    assert kitchen_mismatches(foon, [ObjectNode.make("onion", ["whole"])], "k") == ([], [])


# -- plurals ---------------------------------------------------------------------------------------

def test_counted():
    assert [counted(n, "unit") for n in (0, 1, 2)] == ["0 units", "1 unit", "2 units"]
    assert counted(1, "kitchen item") == "1 kitchen item" and counted(2, "dish", "dishes") == "2 dishes"


def test_one_unit_reads_one_unit(capsys, tmp_path):
    d = data(tmp_path, [item("onion", "whole")], "chop\t0.9\nfry\t0.8\n")
    tree = tmp_path / "tree.txt"
    rc, out, err = run(capsys, "retrieve", "--data", d, "--goal", "onion", "--state", "chopped", "--steps", "-o", tree)
    assert rc == 0
    assert f"wrote 1 unit to {tree}" in err and "(1 step, course semantics)" in out, (out, err)
    rc, out, _ = run(capsys, "validate", tree, "--data", d, "--goal", "onion", "--state", "chopped")
    assert rc == 0 and f"tree      {tree} (1 unit)" in out
    assert "1 units" not in out + err and "1 steps" not in out + err
