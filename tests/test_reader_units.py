"""The text reader's whole-unit reading against its line-by-line reading.

:func:`~foon_opt.io.text.parse_lines` reads a unit's text at once when every line of it reads
cleanly and line by line otherwise; ``by_line=True`` reads every unit line by line. On real
files and on thousands of damaged copies of them (lines deleted, repeated, swapped; blank,
comment and ``//`` lines put in; ids, flags, goal marks, brackets, stray blanks and spaces
for TABs) both readings must give the same units (every annotation), objects, ids, goal
marks, header, warnings (with their lines), or the same error.
"""
from __future__ import annotations

import random

import pytest
from conftest import need_shared

from foon_opt.defaults import models_dir
from foon_opt.errors import FoonError
from foon_opt.io import textunits
from foon_opt.io.text import parse_lines
from foon_opt.io.textwrite import format_course


def _obj(o):
    return (o.label, tuple(tuple(ln) for ln in o.lines), o.identity, o.oid)


def _reading(text: str, **options):
    """Everything a reading gives, as plain values (or the error it stops with)."""
    try:
        pf = parse_lines(text, "f.txt", **options)
    except FoonError as e:
        return ("error", type(e).__name__, str(e))
    units = [(tuple(map(_obj, u.inputs)), u.motion, tuple(map(_obj, u.outputs)), u.input_moving, u.output_moving,
              u.times, u.source, u.motion_id, u.input_marks, u.output_marks) for u in pf.units]
    numbered = None if pf.numbered is None else ([_obj(o) for o in pf.numbered[0]], list(pf.numbered[1]),
                                                 list(pf.numbered[2]))
    return (pf.dialect, units, [_obj(g) for g in pf.goals], [_obj(o) for o in pf.objects], pf.header,
            pf.warnings, pf.identity, numbered)


_MUTATIONS = ("delete", "repeat", "blank", "comment", "separator", "trailing", "id", "bracket", "space", "mark",
              "flag", "swap", "state", "motion", "leading", "identity")


def _damaged(text: str, rng: random.Random) -> str:
    lines = text.split("\n")
    if len(lines) > 400:
        a = rng.randrange(len(lines) - 300)
        lines = lines[a:a + rng.randrange(20, 300)]
    for _ in range(rng.randrange(0, 4)):
        i, m = rng.randrange(len(lines)), rng.choice(_MUTATIONS)
        line = lines[i]
        if m == "delete":
            del lines[i]
        elif m == "repeat":
            lines.insert(i, line)
        elif m == "blank":
            lines.insert(i, rng.choice(["", "  ", "\t"]))
        elif m == "comment":
            lines.insert(i, "# note")
        elif m == "separator":
            lines.insert(i, rng.choice(["//", "// x", "//x "]))
        elif m == "trailing":
            lines[i] = line + rng.choice([" ", "\t", "  \t"])
        elif m == "id":
            lines[i] = line[:1] + str(rng.randrange(9)) + line[1:]
        elif m == "bracket":
            lines[i] = line + rng.choice(["{", "]", "\t[x]", "\t{a,b}", "[y]"])
        elif m == "space":
            lines[i] = line.replace("\t", " ", 1)
        elif m == "mark" and line.startswith("O"):
            lines[i] = line + "\t\t!"
        elif m == "flag" and line.startswith("O"):
            lines[i] = line + rng.choice(["\t0", "\t1", "\t7", "\t!", "\t01"])
        elif m == "swap" and i + 1 < len(lines):
            lines[i], lines[i + 1] = lines[i + 1], line
        elif m == "state":
            lines.insert(i, "S\tempty")
        elif m == "motion":
            lines.insert(i, "M\tpour")
        elif m == "leading":
            lines[i] = " " + line
        elif m == "identity":
            lines.insert(0, "# Identity:\tofficial")
    out = "\n".join(lines)
    return out.rstrip("\n") if rng.random() < 0.2 else out


def _sources() -> list[str]:
    texts = [(models_dir() / "foon.txt").read_text(encoding="utf-8")]
    try:
        course = need_shared("foon", "course-2021-10", "FOON.txt")
        official = need_shared("foon", "foon-111")
    except pytest.skip.Exception:
        return texts
    texts.append(course.read_text(encoding="utf-8"))
    texts += [p.read_text(encoding="utf-8") for p in sorted(official.glob("*.txt"))[:12]]
    return texts


OPTIONS = ({}, {"dialect": "official"}, {"dialect": "course"}, {"identity": "official"}, {"quirks": True})


@pytest.mark.parametrize("seed", range(8))
def test_whole_units_read_as_line_by_line_on_damaged_files(seed):
    rng = random.Random(seed)
    sources = _sources()
    for _ in range(60):
        text = _damaged(rng.choice(sources), rng)
        options = rng.choice(OPTIONS)
        assert _reading(text, **options) == _reading(text, by_line=True, **options), (seed, options, text[:300])


@pytest.mark.parametrize("seed", range(3))
def test_tiny_windows_and_caches_read_as_line_by_line(monkeypatch, seed):
    """Windows of a few hundred characters (units longer than a window, many windows, a new one
    after every unit read line by line) and caches of 4 entries: the same reading."""
    monkeypatch.setattr(textunits, "WINDOW", 64)
    monkeypatch.setattr(textunits, "MAX_WINDOW", 512)
    monkeypatch.setattr(textunits, "CACHE_LIMIT", 4)
    rng = random.Random(100 + seed)
    sources = _sources()
    for _ in range(40):
        text = _damaged(rng.choice(sources), rng)
        options = rng.choice(OPTIONS)
        assert _reading(text, **options) == _reading(text, by_line=True, **options), (seed, options, text[:300])


def _line_variants(line: str, rng: random.Random) -> list[str]:
    """A line and damaged copies of it: ids, flags, brackets, blanks, case, odd characters."""
    out = [line, line + " ", " " + line, line.upper(), line.replace("\t", " ", 1), line + "\t", line + "\t[x]",
           line + "\t{a, B}", line[:1] + "7" + line[1:], line.replace("[", "{"), line + "]", line + "\u00a0",
           line + "\x1c", line.replace("\t", "\t\t"), line[:1] + "\t" + "\u0130" + line[2:]]
    for _ in range(3):
        i = rng.randrange(len(line) + 1)
        out.append(line[:i] + rng.choice(["{", "}", "[", "]", " ", "\t", ",", "\u2003", "\u03a3"]) + line[i:])
    return out


def test_line_values_at_once_are_the_general_readings():
    """The commonest lines are read by one regular expression and the others by the general
    code: on every distinct line of the real files and damaged copies of them, the values
    read at once are those of the general code (None where it warns or fails), under each
    dialect and id convention."""
    rng = random.Random(7)
    lines = dict.fromkeys(line for text in _sources() for line in text.split("\n"))
    lines = [v for line in lines for v in _line_variants(line, rng) if line[:1] in ("O", "S", "M")]
    for dialect, first_id, mixed in (("course", False, False), ("official", True, False), ("course", True, True)):
        for forced in (False, True):
            reader = textunits.UnitReader("f.txt", "f.txt")
            reader.dialect, reader.forced, reader.first_id, reader.mixed = dialect, forced, first_id, mixed
            got = reader.line_values(lines)
            assert got == [reader.check(line) for line in lines]
            assert sum(v is not None for v in got) > len(lines) // 10


def test_whole_units_read_as_line_by_line_on_real_files():
    for text in _sources():
        for options in OPTIONS:
            fast = _reading(text, **options)
            assert fast == _reading(text, by_line=True, **options)
    course = need_shared("foon", "course-2021-10", "FOON.txt").read_text(encoding="utf-8")
    reading = _reading(course)
    assert reading[0] != "error" and len(reading[1]) == 2376 and len(reading[7][0]) == 4305
    assert reading[5] == ["f.txt:25423: unit 'pick-and-place' has no output objects"]


def test_small_caches_drop_blocks_and_make_no_extra_objects(monkeypatch):
    """With caches of 4 entries, blocks and lines leave them all the time: the reading is the
    same, and a block met again after it left gives back the object a unit took before (no
    more object instances than with caches that keep every block)."""
    text = (models_dir() / "foon.txt").read_text(encoding="utf-8")
    expected = _reading(text)

    def instances():
        return len({id(o) for u in parse_lines(text, "f.txt").units for o in (*u.inputs, *u.outputs)})

    kept_all = instances()
    monkeypatch.setattr(textunits, "CACHE_LIMIT", 4)
    assert _reading(text) == expected
    assert instances() <= kept_all


def test_the_reading_round_trips():
    """text -> units -> course text -> the same units (every state line as read)."""
    pf = parse_lines((models_dir() / "foon.txt").read_text(encoding="utf-8"), "f.txt")
    again = parse_lines(format_course(pf.units, pf.header), "f.txt")
    assert [(_obj_all(u)) for u in again.units] == [_obj_all(u) for u in pf.units]


def _obj_all(u):
    return (tuple(map(_obj, u.inputs)), u.motion, tuple(map(_obj, u.outputs)), u.input_moving, u.output_moving)


# -- the FOON built from what was read: ids, duplicates, incidence -----------------------------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from foon_opt.foon import Foon  # noqa: E402
from foon_opt.model import FunctionalUnit, ObjectNode  # noqa: E402

_POOL = [ObjectNode.make(label, states) for label in ("cup", "tea") for states in ((), ("empty",), ("hot",))]
# (the official raw states met here: "empty" is one, "hot" is not)
_unit = st.builds(lambda i, m, o: FunctionalUnit(tuple(_POOL[x] for x in i), m, tuple(_POOL[x] for x in o)),
                  st.lists(st.integers(0, 5), max_size=3), st.sampled_from(["pour", "stir"]),
                  st.lists(st.integers(0, 5), max_size=2))


@settings(max_examples=200, deadline=None)
@given(st.lists(_unit, max_size=12))
def test_foon_ids_duplicates_and_incidence_against_brute_force(units):
    foon = Foon.from_units(units)
    ids: dict = {}
    for u in units:                       # first appearance, inputs before outputs, unit by unit
        for o in (*u.inputs, *u.outputs):
            ids.setdefault(o, len(ids))
    assert foon.objects == list(ids) and foon.object_id == ids
    keys, kept = set(), []
    for u in units:
        key = (u.motion, frozenset(ids[o] for o in u.inputs), frozenset(ids[o] for o in u.outputs))
        if key not in keys:
            keys.add(key)
            kept.append(u)
    assert [id(u) for u in foon.units] == [id(u) for u in kept]
    assert foon.duplicates_dropped == len(units) - len(kept)
    for x in range(len(ids)):
        assert foon.producers[x] == tuple(u for u, out in enumerate(foon.unit_outputs) if x in out)
        assert foon.consumers[x] == tuple(u for u, i in enumerate(foon.unit_inputs) if x in i)
    assert foon.self_loops == [u for u, unit in enumerate(foon.units) if unit.loop_objects]
    assert foon.motions == list(dict.fromkeys(u.motion_name for u in foon.units))
    assert foon.official_kitchen() == frozenset(
        o for x, o in enumerate(foon.objects) if not foon.producers[x] or
        (foon.consumers[x] and all(ln.word in ("empty", "off", "clean", "whole") for ln in o.lines)))
    text = format_course(units) if units else ""
    if units and all(u.outputs for u in units):
        read = parse_lines(text, "f.txt")
        again = Foon.from_numbered([(read.units, *read.numbered)], identity="course")
        assert again.objects == foon.objects and again.unit_inputs == foon.unit_inputs
        assert again.unit_outputs == foon.unit_outputs and again.duplicates_dropped == foon.duplicates_dropped


@pytest.mark.parametrize("parts", [("foon", "course-2021-10", "FOON.txt"), ("foon", "foon-111")])
def test_a_summary_builds_only_the_units_it_looks_at(parts):
    # `info` on a huge file: the objects alone, and only the units whose ids could be a
    # self-loop; the summary must be what the fully built FOON gives
    from foon_opt.analysis.summary import foon_summary
    from foon_opt.io.foonfile import read_foon

    path = need_shared(*parts)
    lazy = read_foon(path, warn=lambda m: None, cache=False)
    summary = foon_summary(lazy)
    built = "units" in lazy.__dict__
    eager = read_foon(path, warn=lambda m: None, cache=False)
    units = eager.units                                # every unit built first
    assert foon_summary(eager) == summary
    if type(lazy).__name__ == "DeferredFoon":          # one text file: read as numbers
        assert not built
    few = lazy.self_loops
    assert [u.key for u in lazy.units_at(few)] == [units[u].key for u in few]
    assert lazy.objects == eager.objects and lazy.units == units


# -- the pieces read at once: identity tails, shared nodes, sides that hold an object twice ------

from foon_opt.identity import (
    INGREDIENTS,
    PLAIN,
    RELATION,
    StateLine,
    identity_tail,
    identity_tails,  # noqa: E402
)

_LINE = st.builds(StateLine, st.sampled_from(["empty", "in", "on", "contains", "hot", "Cut"]),
                  st.sampled_from([PLAIN, RELATION, INGREDIENTS]), st.just(""))
_ITEMS = st.lists(st.sampled_from(["egg", " egg", "milk ", "", "salt"]), min_size=1, max_size=4).map(tuple)


def _state(line, items, word):
    """A state line of its kind: a related object's label, or ingredient items."""
    if line.kind == RELATION:
        return line._replace(value=word)
    if line.kind == INGREDIENTS:
        return line._replace(value=items)
    return line


@settings(max_examples=200, deadline=None)
@given(st.lists(st.lists(st.tuples(_LINE, _ITEMS, st.sampled_from(["bowl", "pan"])), max_size=4), max_size=8))
def test_identity_tails_at_once_are_each_ones_tail(groups):
    many = [tuple(_state(*x) for x in g) for g in groups]
    kept: dict = {}
    for identity in ("course", "official"):
        expected = [identity_tail(identity, lines) for lines in many]
        assert identity_tails(identity, many) == expected
        assert identity_tails(identity, many, kept) == expected      # sorted items kept from a call before
        assert identity_tails(identity, many, kept) == expected


def test_identity_tails_on_the_real_files():
    groups = {tuple(n[1]) for text in _sources() for n in parse_lines(text, "f.txt").tables.nodes}
    for identity in ("course", "official"):
        assert identity_tails(identity, list(groups)) == [identity_tail(identity, g) for g in groups]


_SAME = """O\tbowl
S\tin\t[table]
O\tbowl\t1
S\tin\t[table]
O\tbowl
S\ton\t[table]
O\tegg
M\tput
O\tbowl
S\tcontains\t{egg}
//
O\tbowl\t0
S\tin\t[table]
O\tegg
S\twhole
O\tegg\t1
S\twhole
M\tcrack
O\tegg
S\tcracked
//
"""


@pytest.mark.parametrize("window", [64, 1 << 13])
def test_sides_holding_an_object_twice_and_blocks_sharing_a_node(monkeypatch, window):
    """Blocks of other texts of one object (a motion flag, another relation word under the
    course rule) are that object once in a side; a block with the same lines, label and id
    as the object's first block takes that very node, one with other lines its own."""
    monkeypatch.setattr(textunits, "WINDOW", window)
    assert _reading(_SAME) == _reading(_SAME, by_line=True)
    pf = parse_lines(_SAME, "f.txt")
    assert pf.numbered[1] == [(0, 1), (0, 3)] and pf.numbered[2] == [(2,), (4,)]
    first, second = pf.units
    assert first.inputs[0] is first.inputs[1] is second.inputs[0]       # one node for the same lines
    assert first.inputs[2] is not first.inputs[0] and first.inputs[2] == first.inputs[0]
    assert second.inputs[1] is second.inputs[2] and second.input_moving == (False, False, True)
