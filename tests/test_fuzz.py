"""A seeded fuzzer over the real files in ../shared/foon and every input kind.

Each mutation breaks one rule of its file's grammar (a NUL or control byte, invalid UTF-8,
TABs turned into spaces, a lost ``//``, a second M line, an unclosed brace, a value of the
wrong JSON type, a missing or misspelt key, a 5,000-digit number, nesting 100,000 deep, a
lone surrogate, a motion given two rates, ...) or changes nothing that matters (CRLF line
ends, a BOM, blank lines, comments, trailing blanks, another JSON layout). It goes through
the file's reader and through a subcommand that reads it (in-process, ``conftest.run_cli``),
and one of these must hold:

* exit 2, with the mutated file named in the ``error:`` line (and the reader raises a
  :class:`~foon_opt.errors.ParseError` naming it);
* the result is identical to the unmutated file's;
* a warning names the file and the line (or, for JSON, the unit).

Anything else fails: a traceback, or a silent wrong acceptance. ``FOON_FUZZ_SEED`` and
``FOON_FUZZ_N`` (mutations per kind, default 1) replay or widen a run; the failure message
lists every mutation that failed, with its seed, so each can be replayed.
"""
from __future__ import annotations

import json
import os
import random
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import pytest
from conftest import need_shared, run_cli

from foon_opt import read_foon, read_goals, read_kitchen, read_profile
from foon_opt.errors import FoonError, ParseError
from foon_opt.io.foonfile import format_tree, read_parsed
from foon_opt.io.profile import read_costs, read_utensils

SEED = int(os.environ.get("FOON_FUZZ_SEED", "14"))
SCALE = int(os.environ.get("FOON_FUZZ_N", "1"))
CONTROL = [chr(c) for c in (*range(1, 9), 0x0B, 0x0C, *range(0x0E, 0x20), 0x7F, 0x85, 0x9B, 0x2028)]
GOALS = ("ice", "sweet potato", "macaroni", "greek salad")


# -- the world the subcommands run in: real data, small enough to load hundreds of times ------

@dataclass
class World:
    dir: Path
    foon: Path          # the course-2021-10 units relevant to GOALS (real units, course text)
    kitchen: Path
    goals: Path
    profile: Path
    utensils: Path
    costs: Path
    part_kitchen: Path  # the first 150 items of kitchen.json: macaroni needs purchases
    prices: Path


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    from foon_opt import Context
    from foon_opt.export import relevant_unit_ids
    from foon_opt.goals import resolve_goal

    src = need_shared("foon", "course-2021-10")
    d = tmp_path_factory.mktemp("fuzz-world")
    foon = read_foon(src / "FOON.txt", warn=lambda m: None)
    kitchen, goals = read_kitchen(src / "kitchen.json"), read_goals(src / "goal_nodes.json")
    ctx = Context(foon, frozenset(kitchen), read_profile(src / "motion.txt"), "course",
                  read_utensils(src / "utensils.txt"))
    keep = sorted({u for g in GOALS for u in relevant_unit_ids(ctx, foon.object_id[resolve_goal(foon, g, goals)])})
    (d / "FOON.txt").write_text(format_tree([foon.units[u] for u in keep], "course"))
    rates = [l.split("\t") for l in (src / "motion.txt").read_text().splitlines() if "\t" in l]
    (d / "costs.txt").write_text("".join(f"{m}\t{round(1 / float(r), 3)}\n" for m, r in rates))
    items = json.loads((src / "kitchen.json").read_text())
    (d / "kitchen.json").write_text(json.dumps(items[:150], indent=4))
    labels = list(dict.fromkeys(o["label"] for o in items))
    (d / "prices.txt").write_text("".join(f"{label}\t{1 + i % 7}\n" for i, label in enumerate(labels)))
    return World(d, d / "FOON.txt", src / "kitchen.json", src / "goal_nodes.json", src / "motion.txt",
                 src / "utensils.txt", d / "costs.txt", d / "kitchen.json", d / "prices.txt")


# -- mutations: (name, function(text, rng) -> new text or None, expectation) -------------------

def _lines(text):
    return text.split("\n")


def insert_char(chars):
    def mutate(text, rng):
        i = rng.randrange(len(text))
        return text[:i] + rng.choice(chars) + text[i:]
    return mutate


def neutral_crlf(text, rng):
    return text.replace("\n", "\r\n")


def neutral_bom(text, rng):
    return "\ufeff" + text


def neutral_blank_lines(text, rng):
    lines = _lines(text)
    for _ in range(3):
        lines.insert(rng.randrange(len(lines) + 1), "")
    return "\n".join(lines)


def neutral_comment(text, rng):
    lines = _lines(text)
    lines.insert(rng.randrange(1, len(lines) + 1), "# a comment { [ , } ]")
    return "\n".join(lines)


def neutral_trailing_blanks(text, rng):
    lines = _lines(text)
    i = rng.randrange(len(lines))
    lines[i] += "  "
    return "\n".join(lines)


def tabs_to_spaces(text, rng):
    lines = _lines(text)
    with_tabs = [i for i, l in enumerate(lines) if "\t" in l]
    if not with_tabs:
        return None
    i = rng.choice(with_tabs)
    lines[i] = lines[i].replace("\t", "    ")          # an editor's TAB stop
    return "\n".join(lines)


def _unit_spans(lines):
    seps = [i for i, l in enumerate(lines) if l.strip() == "//"]
    return [(a, b) for a, b in zip(seps, seps[1:]) if b - a > 2]


def truncate_inside_unit(text, rng):
    lines = _lines(text)
    spans = _unit_spans(lines)
    a, b = rng.choice(spans)
    keep = "\n".join(lines[:a + 1 + rng.randrange(1, b - a)])          # some lines of the unit
    return keep[:len(keep) - rng.randrange(0, 4)] if rng.random() < 0.5 else keep


def drop_separator(text, rng):
    lines = _lines(text)
    spans = _unit_spans(lines)
    if len(spans) < 2:
        return None
    a, _ = rng.choice(spans[1:])
    return "\n".join(lines[:a] + lines[a + 1:])


def second_m_line(text, rng):
    lines = _lines(text)
    ms = [i for i, l in enumerate(lines) if l.startswith("M")]
    i = rng.choice(ms)
    return "\n".join(lines[:i + 1] + [lines[i]] + lines[i + 1:])


def s_line_first(text, rng):
    lines = _lines(text)
    seps = [i for i, l in enumerate(lines) if l.strip() == "//"][:-1]
    i = rng.choice(seps)
    s = next(l for l in lines if l.startswith("S"))
    return "\n".join(lines[:i + 1] + [s] + lines[i + 1:])


def unclose(text, rng):
    lines = _lines(text)
    closing = [i for i, l in enumerate(lines) if l.rstrip().endswith(("}", "]")) and l.startswith("S")]
    if not closing:
        return None
    i = rng.choice(closing)
    lines[i] = lines[i].rstrip()[:-1]
    return "\n".join(lines)


def bad_tag(text, rng):
    lines = _lines(text)
    tagged = [i for i, l in enumerate(lines) if l[:1] in ("O", "S", "M")]
    i = rng.choice(tagged)
    lines[i] = rng.choice("XoQ") + lines[i][1:]
    return "\n".join(lines)


def m_line_in_objects(text, rng):
    lines = _lines(text)
    lines.insert(rng.randrange(1, len(lines)), "M\tstir")
    return "\n".join(lines)


def rate_twice(text, rng):
    lines = [l for l in _lines(text) if "\t" in l and not l.startswith("#")]
    motion, value = rng.choice(lines).split("\t")[:2]
    other = f"{(float(value) * 0.5 + 0.01):.3f}" if float(value) < 1.9 else "0.5"
    return text.rstrip("\n") + f"\n{motion}\t{other}\n"


def default_twice(text, rng):
    return text.rstrip("\n") + "\n*\t0.5\n*\t0.25\n"


def bad_number(values):
    def mutate(text, rng):
        lines = _lines(text)
        rated = [i for i, l in enumerate(lines) if "\t" in l and not l.startswith("#")]
        i = rng.choice(rated)
        head = lines[i].rsplit("\t", 1)[0]
        lines[i] = f"{head}\t{rng.choice(values)}"
        return "\n".join(lines)
    return mutate


TEXT_BREAKS = [("nul", insert_char(["\x00"]), "break"), ("control", insert_char(CONTROL), "break"),
               ("tabs-to-spaces", tabs_to_spaces, "break")]
NEUTRAL = [("crlf", neutral_crlf, "same"), ("bom", neutral_bom, "same"), ("blank-lines", neutral_blank_lines, "same")]
LINE_NEUTRAL = [("comment", neutral_comment, "same"), ("trailing-blanks", neutral_trailing_blanks, "same")]
FOON_TEXT = TEXT_BREAKS + NEUTRAL + LINE_NEUTRAL + [
    ("truncate-inside-unit", truncate_inside_unit, "break"), ("drop-separator", drop_separator, "break"),
    ("second-m", second_m_line, "break"), ("s-line-first", s_line_first, "break"), ("unclose", unclose, "break"),
    ("bad-tag", bad_tag, "break")]
OBJECT_TEXT = TEXT_BREAKS + NEUTRAL + LINE_NEUTRAL + [
    ("unclose", unclose, "break"), ("bad-tag", bad_tag, "break"), ("m-line", m_line_in_objects, "break")]
PROFILE = TEXT_BREAKS + NEUTRAL + LINE_NEUTRAL + [
    ("rate-twice", rate_twice, "break"), ("default-twice", default_twice, "break"),
    ("bad-rate", bad_number(["1.5", "0", "-0.1", "nan", "inf", "x", "0.9\t0.8\tx"]), "break")]
COSTS = TEXT_BREAKS + NEUTRAL + LINE_NEUTRAL + [
    ("cost-twice", rate_twice, "break"), ("bad-cost", bad_number(["-1", "inf", "nan", "x", "1e400"]), "break")]
UTENSILS = [m for m in TEXT_BREAKS if m[0] != "tabs-to-spaces"] + NEUTRAL + LINE_NEUTRAL


# -- JSON mutations: values of the wrong type, missing and misspelt keys, numbers, nesting ------

BAD = {
    "str": [3, True, None, ["x"], {"k": "v"}, "", "   "],
    "str?": [3, True, ["x"], {"k": "v"}],
    "strs": ["whole", True, 3, {"k": 1}, [1], [None], [["x"]]],
    "list": ["x", 3, True, None, {"k": 1}],
    "node": [3, True, None, [1]],
    "api-states": ["whole", 3, True, {"k": 1}, [3], [None], [True]],
    "motion": [3, True, None, ["x"]],
}
# expected type of each key, per layout
SCHEMA = {"label": "str", "states": "strs", "ingredients": "strs", "container": "str?", "motion_node": "motion",
          "input_nodes": "list", "output_nodes": "list", "object_label": "str", "object_states": "api-states",
          "state_label": "str", "relative_object": "str?", "motion_label": "str", "functional_units": "list",
          "source": "node"}
REQUIRED = {"label", "motion_node", "input_nodes", "output_nodes", "object_label", "state_label", "motion_label",
            "functional_units"}


def _targets(value, path=()):
    """(path, key) of every schema field in a parsed JSON value."""
    if isinstance(value, dict):
        for k, v in value.items():
            if k in SCHEMA:
                yield path, k
            yield from _targets(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            if isinstance(v, dict) and path and path[-1] in ("input_nodes", "output_nodes"):
                yield (*path, i), None                     # a whole node of a unit
            yield from _targets(v, (*path, i))


def _at(data, path):
    for p in path:
        data = data[p]
    return data


PLACEHOLDER = "\x01PLACEHOLDER\x01"


def json_mutation(how):
    def mutate(text, rng):
        data = json.loads(text)
        targets = list(_targets(data))
        path, key = rng.choice(targets)
        holder = _at(data, path[:-1]) if key is None else _at(data, path)
        slot = path[-1] if key is None else key
        if how == "wrong-type":
            holder[slot] = rng.choice(BAD["node"] if key is None else BAD[SCHEMA[key]])
        elif how == "drop-key":
            required = [(p, k) for p, k in targets if k in REQUIRED]
            path, key = rng.choice(required)
            del _at(data, path)[key]
        elif how == "misspell-key":
            path, key = rng.choice([(p, k) for p, k in targets if k is not None])
            parent = _at(data, path)
            parent[key.rstrip("s") if key.endswith("s") else key + "s"] = parent.pop(key)
        else:
            holder[slot] = PLACEHOLDER
        out = json.dumps(data, indent=2)
        bad = {"huge-number": "9" * 5000, "deep": "[" * 100_000 + "]" * 100_000,
               "surrogate": '"egg\\udc00"'}.get(how)
        return out.replace(json.dumps(PLACEHOLDER), bad) if bad else out
    return mutate


def truncate_json(text, rng):
    end = text.rstrip().rfind("]")
    return text[:rng.randrange(1, end)]


def reformat_json(text, rng):
    return json.dumps(json.loads(text), indent=rng.choice([None, 1, 4]), separators=rng.choice([None, (",", ":")]))


JSON = ([("nul", insert_char(["\x00"]), "break"), ("control", insert_char(CONTROL), "break"),
         ("truncate", truncate_json, "break"), ("reformat", reformat_json, "same")] + NEUTRAL +
        [(h, json_mutation(h), "break") for h in ("wrong-type", "drop-key", "misspell-key", "huge-number", "deep",
                                                  "surrogate")])


# -- the inputs and how each is run --------------------------------------------------------------

def _slice_units(path: Path, n: int) -> str:
    """The first ``n`` units of a large real FOON file, cut at a // line."""
    lines = path.read_text(encoding="utf-8").split("\n")
    seps = [i for i, l in enumerate(lines) if l.strip() == "//"]
    return "\n".join(lines[:seps[min(n, len(seps) - 1)] + 1]) + "\n"


def _sources(world: World, rng: random.Random):
    """(kind, file name, original text, mutations, reader, command) for every input kind."""
    shared = need_shared("foon")
    c10, c09 = shared / "course-2021-10", shared / "course-2021-09"
    w = world
    base = ["--foon", w.foon, "--kitchen", w.kitchen, "--goals", w.goals, "--profile", w.profile,
            "--utensils", w.utensils]

    def retrieve(part, method="h1", *extra):
        def argv(path):
            args = list(base)
            args[args.index(part) + 1] = path
            return ["retrieve", *args, "--goal", rng_goal[0], "--method", method, "--json", *extra]
        return argv

    rng_goal = ["macaroni"]
    out = []
    foon111 = sorted((shared / "foon-111").glob("*.txt"))
    for f in rng.sample(foon111, 3):
        out.append(("foon-111 text", f.name, f.read_text(encoding="utf-8"), FOON_TEXT, read_foon,
                    lambda p: ["info", p, "--json"]))
    out.append(("course-2021-10 text", "FOON.txt", _slice_units(c10 / "FOON.txt", 60), FOON_TEXT, read_foon,
                lambda p: ["export", "--format", "foon-json", "--foon", p, "--kitchen", "official"]))
    out.append(("course-2021-09 text", "FOON.txt", _slice_units(c09 / "FOON.txt", 60), FOON_TEXT, read_foon,
                lambda p: ["info", p, "--json"]))
    for f in rng.sample(sorted((shared / "json-subgraphs").glob("*.json")), 3):
        out.append(("FOON JSON", f.name, f.read_text(encoding="utf-8"), JSON, read_foon,
                    lambda p: ["info", p, "--json"]))
    api = format_tree(read_parsed(foon111[0]).units, "json")          # the FOON_API layout, from a real file
    out.append(("FOON_API JSON", "api.json", api, JSON, read_foon, lambda p: ["info", p, "--json"]))
    kitchen = json.loads((c10 / "kitchen.json").read_text())
    out.append(("kitchen JSON", "kitchen.json", (c10 / "kitchen.json").read_text(), JSON, read_kitchen,
                retrieve("--kitchen")))
    out.append(("kitchen JSON (part)", "kitchen.json", json.dumps(kitchen[:150], indent=4), JSON, read_kitchen,
                retrieve("--kitchen")))
    out.append(("kitchen text", "kitchen.txt", (c09 / "kitchen.txt").read_text(), OBJECT_TEXT, read_kitchen,
                lambda p: ["validate", w.foon, "--kitchen", p, "--goals", w.goals, "--goal", "ice", "--json"]))
    out.append(("goals JSON", "goal_nodes.json", (c10 / "goal_nodes.json").read_text(), JSON, read_goals,
                retrieve("--goals")))
    out.append(("goals text", "goal_nodes.txt", (c09 / "goal_nodes.txt").read_text(), OBJECT_TEXT, read_goals,
                lambda p: ["validate", w.foon, "--kitchen", w.kitchen, "--goals", p, "--goal", "greek salad",
                           "--json"]))
    for name in ("motion.txt", "motion_all_0.1.txt"):
        out.append(("profile", "motion.txt", (c10 / name).read_text(), PROFILE, read_profile, retrieve("--profile")))
    out.append(("utensils", "utensils.txt", (c10 / "utensils.txt").read_text(), UTENSILS, read_utensils,
                retrieve("--utensils", "h2")))
    out.append(("costs", "costs.txt", w.costs.read_text(), COSTS, read_costs,
                lambda p: ["retrieve", *base, "--goal", "ice", "--method", "ilp", "--objective", "cost",
                           "--costs", p, "--json"]))
    out.append(("prices", "prices.txt", w.prices.read_text(), COSTS, read_costs,
                lambda p: ["explain", "--foon", w.foon, "--kitchen", w.part_kitchen, "--goals", w.goals,
                           "--goal", "macaroni", "--prices", p, "--json"]))
    peers = sorted(f for f in need_shared("peer-outputs").rglob("*.txt")
                   if any(f.stem.endswith(g) for g in GOALS) and "sivaa-s" not in str(f))
    for f in rng.sample(peers, 4):
        goal = next(g for g in GOALS if f.stem.endswith(g))
        out.append(("tree", f.name, f.read_text(encoding="utf-8", errors="replace"), FOON_TEXT, read_parsed,
                    lambda p, goal=goal: ["validate", p, "--kitchen", w.kitchen, "--goals", w.goals,
                                          "--utensils", w.utensils, "--goal", goal, "--semantics", "course",
                                          "--json"]))
    return out


def _normal(out: str):
    """The output without measured times (JSON keys seconds, timings, ms, *_s)."""
    def strip(v):
        if isinstance(v, dict):
            return {k: strip(x) for k, x in v.items() if k not in ("seconds", "timings", "ms") and not k.endswith("_s")}
        if isinstance(v, list):
            return [strip(x) for x in v]
        return v
    try:
        return strip(json.loads(out))
    except ValueError:
        return out


def _warned(err: str, path: Path) -> bool:
    p = re.escape(str(path))
    return bool(re.search(rf"^warning: {p}(:\d+: | unit | \d+ times \(lines \d|: unit \d)", err, re.M))


def test_fuzz_every_reader_and_subcommand(world, tmp_path, capsys):
    rng = random.Random(SEED)
    failures: list[str] = []
    outcomes: Counter = Counter()
    count = 0
    for kind, name, original, mutations, reader, command in _sources(world, rng):
        folder = tmp_path / f"{count}"
        folder.mkdir()
        path = folder / name
        path.write_bytes(original.encode("utf-8"))
        base_rc, base_out, base_err = run_cli(capsys, *command(path))
        assert base_rc in (0, 1), f"{kind} {name}: the unmutated input fails: {base_err}"
        for _ in range(SCALE):
            for label, mutate, expect in mutations:
                seed = rng.randrange(2 ** 32)
                text = mutate(original, random.Random(seed))
                if text is None:
                    continue
                count += 1
                what = f"{kind} {name} / {label} (FOON_FUZZ_SEED={SEED}, mutation seed {seed})"
                try:
                    path.write_bytes(text.encode("utf-8", "surrogatepass"))
                    try:
                        reader(path)
                    except ParseError as e:
                        if not str(e).startswith(str(path)):
                            failures.append(f"{what}: the reader's error does not name the file: {e}")
                    except FoonError as e:
                        failures.append(f"{what}: the reader raised {type(e).__name__}, not ParseError: {e}")
                    rc, out, err = run_cli(capsys, *command(path))
                except Exception as e:        # a traceback: the worst outcome
                    failures.append(f"{what}: {type(e).__name__}: {e}")
                    continue
                errors = [l for l in err.splitlines() if l.startswith("error:")]
                if rc == 2 and errors and str(path) in errors[-1]:
                    outcomes[expect, "refused"] += 1
                    if expect == "same":
                        failures.append(f"{what}: a harmless change was refused: {errors[-1][:300]}")
                    continue
                if rc == base_rc and _normal(out) == _normal(base_out):
                    outcomes[expect, "same result"] += 1
                    continue
                if _warned(err, path):
                    outcomes[expect, "warned"] += 1
                    continue
                failures.append(f"{what}: exit {rc} (unmutated {base_rc}), "
                                + (f"error not naming the file: {errors[-1][:300]}" if errors else
                                   "a different result without an error or a warning naming the line"))
        path.write_bytes(original.encode("utf-8"))
    assert count >= 200, count
    print(f"{count} mutations:", dict(outcomes))
    # not vacuous: most breaking mutations are refused, every harmless one gives the same result
    assert outcomes["break", "refused"] > 0.7 * sum(n for (e, _), n in outcomes.items() if e == "break")
    assert not failures, f"{len(failures)} of {count} mutations:\n" + "\n".join(failures)
