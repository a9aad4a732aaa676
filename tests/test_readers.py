"""Every real FOON file parses, with its counts, and text -> model -> text -> model is the identity."""
from __future__ import annotations

import pytest
from conftest import need_shared

from foon_opt import (
    Foon,
    read_foon,
    read_goals,
    read_kitchen,
    read_profile,
    read_utensils,
)
from foon_opt.io.text import format_course, format_official, parse_lines, read_foon_text
from foon_opt.model import ObjectNode

QUIET = {"warn": lambda m: None}


def test_course_2021_10_counts(course10):
    foon, kitchen, goals, profile, utensils = course10
    assert (foon.n_units, foon.duplicates_dropped, len(foon.motions)) == (2376, 0, 129)
    # 4,305: the course programs keep repeated ingredients, so lentil kofta with paprika twice
    # is another object than lentil kofta with paprika once (4,304 when repetitions are merged)
    assert foon.n_objects == 4305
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
    # Official file, official identity: relation words count, so every unit is distinct ...
    assert foon.identity == "official" and foon.n_units == 1887 and foon.duplicates_dropped == 0
    # ... while the course rule drops them: four pairs differ only by "attached" vs "with" [x].
    course = Foon.from_units(read_foon_text(d / "FOON.txt", identity="course").units)
    assert course.n_units == 1883 and course.duplicates_dropped == 4
    kitchen = read_kitchen(d / "kitchen.txt")
    goals = read_goals(d / "goal_nodes.txt")
    assert len(kitchen) == 803
    assert [g.label for g in goals] == ["greek salad", "whipped cream", "sweet potato", "macaroni", "ice"]
    assert goals[4] == ObjectNode.make("ice", ["crushed", "frozen"], container="drinking glass", identity="official")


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


def _records(text: str) -> list[str]:
    """The O and S lines of the units of FOON text (blocks without an M line, which readers
    skip, left out); LF line ends, blanks at line ends dropped."""
    out: list[str] = []
    for block in text.replace("\r\n", "\n").split("\n//"):
        lines = [l.rstrip() for l in block.split("\n")]
        if any(l.startswith("M") for l in lines):
            out += [l for l in lines if l[:1] in ("O", "S")]
    return out


def _shared_text_files():
    files = [need_shared("foon", "course-2021-10", "FOON.txt"), need_shared("foon", "course-2021-09", "FOON.txt")]
    return files + sorted(need_shared("foon", "foon-111").glob("*.txt"))


def test_roundtrip_line_for_line_every_shared_text_file():
    """Written in its own dialect, every file gives back its O and S lines as they were:
    ids, relation words, several relations per object, repeated ingredients."""
    for f in _shared_text_files():
        parsed = read_foon_text(f)
        fmt = format_official if parsed.dialect == "official" else format_course
        # "00" is one motion flag read as 0 (and written 0); nothing else may change
        want = [l.replace("\t00", "\t0") for l in _records(f.read_text(encoding="utf-8-sig"))]
        assert _records(fmt(parsed.units, parsed.header)) == want, f.name
        again = parse_lines(fmt(parsed.units), "<rt>", identity=parsed.identity).units
        assert again == parsed.units, f.name
        assert [[o.lines for o in u.inputs + u.outputs] for u in again] == \
               [[o.lines for o in u.inputs + u.outputs] for u in parsed.units], f.name


@pytest.mark.parametrize("fmt", [format_course, format_official])
def test_roundtrip_across_writers_keeps_every_object(fmt):
    """Either writer, read back under the file's own identity, gives the same FOON."""
    for f in _shared_text_files():
        parsed = read_foon_text(f)
        again = parse_lines(fmt(parsed.units), "<rt>", identity=parsed.identity).units
        assert again == parsed.units, f.name
        assert Foon.from_units(again).objects == Foon.from_units(parsed.units).objects, f.name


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
    # Fig. 3 files compare under the official rule, which keeps the word of the ingredient list
    assert parsed.identity == "official"
    assert cup == ObjectNode.make("tea cup", ingredients=["sugar", "tea"], ingredient_word="unsweetened tea",
                                  identity="official")
    assert unit.input_moving == (False, True) and unit.times == ("Assumed",)
    # the list on its own word (the official rule keeps it), not a plain state beside "contains"
    assert [o.describe() for o in unit.outputs][1] == "tea cup (sweetened tea {sugar, tea})"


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
