"""Every real FOON file parses, with its counts, and text -> model -> text -> model is the identity."""
from __future__ import annotations

import pytest

from conftest import need_shared
from foon_opt import Foon, read_foon, read_goals, read_kitchen, read_profile, read_utensils
from foon_opt.io.text import format_course, format_official, parse_lines, read_foon_text
from foon_opt.model import ObjectNode

QUIET = {"warn": lambda m: None}


def test_course_2021_10_counts(course10):
    foon, kitchen, goals, profile, utensils = course10
    assert (foon.n_units, foon.duplicates_dropped, len(foon.motions)) == (2376, 0, 129)
    assert foon.n_objects == 4304
    assert len(kitchen) == 1174 and len(goals) == 25
    assert len(profile.rates) == 129 and not profile.missing(foon.motions)
    assert len(utensils) == 109          # 108 newlines, the last label has none
    assert [g.label for g in goals[:5]] == ["whipped cream", "greek salad", "macaroni", "sweet potato", "ice"]
    assert all(g in foon.object_id for g in goals)


def test_course_2021_10_quirks_found():
    path = need_shared("foon", "course-2021-10", "FOON.txt")
    parsed = read_foon_text(path)
    assert parsed.dialect == "course" and parsed.header == ["# Date created:\t21.10.2021"]
    # The one unit with no outputs is reported with its line, not dropped.
    assert len(parsed.warnings) == 1 and ":25423: unit 'pick-and-place' has no output objects" in parsed.warnings[0]
    foon = Foon.from_units(parsed.units)
    motions = {foon.units[u].motion for u in foon.self_loops}
    assert "pour and blend" in motions


def test_course_2021_09_counts():
    d = need_shared("foon", "course-2021-09")
    parsed = read_foon_text(d / "FOON.txt")
    assert parsed.dialect == "official" and len(parsed.units) == 1887
    foon = Foon.from_units(parsed.units)
    # Four pairs differ only by a relation word ("attached" vs "with" [x]), which identity drops.
    assert foon.n_units == 1883 and foon.duplicates_dropped == 4
    kitchen = read_kitchen(d / "kitchen.txt")
    goals = read_goals(d / "goal_nodes.txt")
    assert len(kitchen) == 803
    assert [g.label for g in goals] == ["greek salad", "whipped cream", "sweet potato", "macaroni", "ice"]
    assert goals[4] == ObjectNode.make("ice", ["crushed", "frozen"], container="drinking glass")


def test_foon_111_merged_counts():
    folder = need_shared("foon", "foon-111")
    warnings: list[str] = []
    foon = read_foon(folder, warn=warnings.append)
    assert len(foon.sources) == 111
    assert foon.n_units == 2212 and foon.duplicates_dropped == 125     # 2,337 units read
    assert len(foon.motions) == 98 and len({u.motion for u in foon.units}) == 109
    assert len(foon.goals) == 111                                        # one goal-marked O line per file
    assert any("0083-" in w and "without an M line" in w for w in warnings)
    assert any("0018-" in w and "no output objects" in w for w in warnings)


def test_foon_111_every_file_official_crlf():
    folder = need_shared("foon", "foon-111")
    for f in sorted(folder.glob("*.txt")):
        assert b"\r\n" in f.read_bytes()
        parsed = read_foon_text(f)
        assert parsed.dialect == "official" and parsed.units and len(parsed.goals) == 1, f.name


def _roundtrip(units, fmt):
    text = fmt(units)
    again = parse_lines(text, "<roundtrip>").units
    assert again == units                      # unit identity: motion, inputs, outputs
    assert [u.inputs for u in again] == [u.inputs for u in units]
    return again


@pytest.mark.parametrize("fmt", [format_course, format_official])
def test_roundtrip_every_shared_text_file(fmt):
    files = [need_shared("foon", "course-2021-10", "FOON.txt"), need_shared("foon", "course-2021-09", "FOON.txt")]
    files += sorted(need_shared("foon", "foon-111").glob("*.txt"))
    for f in files:
        units = read_foon_text(f).units
        again = _roundtrip(units, fmt)
        assert Foon.from_units(again).objects == Foon.from_units(units).objects, f.name


def test_official_roundtrip_keeps_times_and_flags():
    f = need_shared("foon", "foon-111", "0001-whipped_cream.txt")
    units = read_foon_text(f).units
    again = parse_lines(format_official(units), "<rt>").units
    assert [u.times for u in again] == [u.times for u in units]
    assert [u.input_moving for u in again] == [u.input_moving for u in units]
    assert units[1].times == ("1:10", "1:11")


def test_fig3_dialect_sweetened_tea():
    text = ("//\nO\ttea cup\t0\nS\tunsweetened tea\t{ tea, sugar }\nO\tspoon\t1\nS\tclean\nM\tstir\tAssumed\n"
            "O\ttea\t0\nS\tsweetened tea\nO\ttea cup\t0\nS\tsweetened tea\t{ tea, sugar }\nO\tspoon\t1\nS\tdirty\n//\n")
    parsed = parse_lines(text, "fig3.txt")
    assert parsed.dialect == "fig3"
    (unit,) = parsed.units
    cup = unit.inputs[0]
    assert cup == ObjectNode.make("tea cup", ["unsweetened tea"], ["sugar", "tea"])
    assert unit.input_moving == (False, True) and unit.times == ("Assumed",)
    assert [o.describe() for o in unit.outputs][1] == "tea cup (sweetened tea; contains sugar, tea)"


def test_identity_ignores_order_and_flag():
    a = parse_lines("O\tbowl\t1\nS\tb\nS\ta\nS\tcontains\t{y,x}\nM\tmix\nO\tbowl\nS\tz\n//\n", "a").units[0]
    b = parse_lines("O\tbowl\t0\nS\ta\nS\tb\nS\tcontains\t{x,y}\nM\tmix\nO\tbowl\nS\tz\n//\n", "b").units[0]
    assert a == b and hash(a) == hash(b)


def test_embedded_models_load():
    from foon_opt.defaults import default_paths

    d = default_paths()
    foon = read_foon(d["foon"], **QUIET)
    goals = read_goals(d["goals"])
    assert foon.n_units >= 25 and len(goals) >= 4
    assert all(g in foon.object_id for g in goals)
    profile = read_profile(d["profile"])
    assert not profile.missing(foon.motions)
    assert min(profile.rate(u) for u in foon.units) <= 0.3      # at least one unreliable unit
    assert read_utensils(d["utensils"])


def test_profile_overrides(tmp_path):
    p = tmp_path / "motion.txt"
    p.write_text("# rates\npour\t0.9\npour\tsugar\t0.5\n*\t0.4\n")
    prof = read_profile(p)
    sugar, cup = ObjectNode.make("sugar", ["granulated"]), ObjectNode.make("cup", ["empty"])
    from foon_opt.model import FunctionalUnit as U
    assert prof.rate(U((cup, sugar), "pour", (cup,))) == 0.5
    assert prof.rate(U((cup,), "pour*", (cup,))) == 0.9
    assert prof.rate(U((cup,), "stir", (cup,))) == 0.4


def test_plain_kitchen_list(tmp_path):
    p = tmp_path / "kitchen.txt"
    p.write_text("knife\nonion\twhole\nwheat flour\t[cup]\nbowl\t{salt,egg}\n")
    assert read_kitchen(p) == [ObjectNode.make("knife"), ObjectNode.make("onion", ["whole"]),
                               ObjectNode.make("wheat flour", container="cup"),
                               ObjectNode.make("bowl", ingredients=["egg", "salt"])]
