"""Recipe variants: goal patterns, whole-tree avoidance, one model over all matches, honest heuristics."""
from __future__ import annotations

import json
import re
from itertools import combinations

import pytest
from conftest import need_shared, run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, Status, validate
from foon_opt.errors import InputError
from foon_opt.goal_patterns import GoalPattern
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.profile import Profile
from foon_opt.retrieval.avoid import Avoidance, restricted_view
from foon_opt.io.patterns import read_patterns
from foon_opt.retrieval.variants import retrieve_variants, why_blocked

o = ObjectNode.make
HEURISTICS = ("iddfs", "iddfs-full", "h1", "h2")
METHODS = ("ilp",) + HEURISTICS

# -- a salad: the cheapest variant's tree uses pepper ---------------------------------------------
lettuce, bowl = o("lettuce", ["raw"]), o("bowl", ["empty"])
pepper, salt = o("pepper", ["ground"]), o("salt", ["granulated"])
chopped = o("lettuce", ["chopped"])
plain = o("salad", ingredients=["lettuce"])
salted = o("salad", ingredients=["lettuce", "salt"])
peppered = o("salad", ingredients=["lettuce", "pepper"])
SALAD = [
    U((lettuce, bowl, pepper), "toss", (plain,)),          # 1 unit, but it uses pepper
    U((lettuce,), "chop", (chopped,)),
    U((chopped, bowl), "mix", (plain,)),                   # 2 units, no pepper
    U((plain, salt), "sprinkle", (salted,)),
    U((plain, pepper), "grind", (peppered,)),
]


def salad_ctx(semantics: str = "strict") -> Context:
    return Context(Foon.from_units(SALAD), frozenset({lettuce, bowl, pepper, salt}), None, semantics)


def names(res) -> set[str]:
    return {x.describe() for u in res.units for x in (*u.inputs, *u.outputs)}


@pytest.mark.parametrize("method", METHODS)
def test_the_cheapest_variant_uses_a_forbidden_ingredient(method):
    ctx = salad_ctx()
    free = retrieve_variants(ctx, GoalPattern("salad", with_=["lettuce"]), method)
    assert [v.goal for v in free.variants] == [plain, salted, peppered]
    assert free.goal == plain and free.valid and free.n_units == (2 if method == "h2" else 1)  # h2: fewest inputs
    safe = retrieve_variants(ctx, GoalPattern("salad", with_=["lettuce"], without=["pepper"]), method)
    assert [v.goal for v in safe.variants] == [plain, salted]      # the peppered salad is no match
    assert safe.goal == plain and safe.n_units == 2 and safe.valid  # and the tossing unit is forbidden
    assert not any("pepper" in n for n in names(safe))
    assert safe.n_forbidden == 2 and safe.chosen == 0
    expected = Status.OPTIMAL if method == "ilp" else Status.FEASIBLE
    assert safe.status is expected and free.status is expected


def test_with_and_without_pick_the_variant():
    ctx = salad_ctx()
    r = retrieve_variants(ctx, GoalPattern("salad", with_=["salt"], without=["pepper"]), "ilp")
    assert r.goal == salted and r.n_units == 3 and r.status is Status.OPTIMAL
    assert [u.motion for u in r.units] == ["chop", "mix", "sprinkle"]
    assert "one model over the one matching object" in r.message


def test_heuristic_ties_break_by_match_order_and_never_claim_optimality():
    a, b = o("dish", ingredients=["a"]), o("dish", ingredients=["b"])
    k = o("k", ["raw"])
    ctx = Context(Foon.from_units([U((k,), "m", (a,)), U((k,), "n", (b,))]), frozenset({k}), None, "strict")
    for method in HEURISTICS:
        r = retrieve_variants(ctx, GoalPattern("dish"), method)
        assert r.chosen == 0 and r.goal == a and r.status is Status.FEASIBLE
        assert [v.n_units for v in r.variants] == [1, 1] and len(r.per_match) == 2
        assert "ties by match order" in r.message and "optimal" not in r.status.value


# -- a soup: one variant only through an avoided motion -----------------------------------------------
carrot, leek, pot = o("carrot", ["raw"]), o("leek", ["raw"]), o("pot", ["empty"])
c_sliced, l_washed, l_cut = o("carrot", ["sliced"]), o("leek", ["washed"]), o("leek", ["cut"])
soup_c, soup_l = o("soup", ingredients=["carrot"]), o("soup", ingredients=["leek"])
SOUP = [
    U((carrot,), "slice", (c_sliced,)), U((c_sliced, pot), "boil", (soup_c,)),
    U((leek,), "wash", (l_washed,)), U((l_washed,), "cut", (l_cut,)), U((l_cut, pot), "boil", (soup_l,)),
]


def soup_ctx() -> Context:
    return Context(Foon.from_units(SOUP), frozenset({carrot, leek, pot}), None, "strict")


@pytest.mark.parametrize("method", METHODS)
def test_a_variant_reachable_only_through_an_avoided_motion(method):
    ctx = soup_ctx()
    assert retrieve_variants(ctx, GoalPattern("soup"), method).goal == soup_c      # 2 units
    r = retrieve_variants(ctx, GoalPattern("soup", avoid_motions=["slice"]), method)
    assert r.goal == soup_l and r.n_units == 3 and r.valid and r.chosen == 1
    assert [v.reachable for v in r.variants] == [False, True]
    assert all(u.motion != "slice" for u in r.units)


@pytest.mark.parametrize("method", METHODS)
def test_every_match_blocked_says_why_per_match(method):
    ctx = soup_ctx()
    r = retrieve_variants(ctx, GoalPattern("soup"), method, avoid=Avoidance(motions={"slice", "cut"}))
    assert r.status is Status.UNREACHABLE and not r.status.has_tree and r.chosen is None
    why = [v.why for v in r.variants]
    assert "lifting the motion slice alone makes it reachable" in why[0]
    assert "lifting the motion cut alone makes it reachable" in why[1]
    assert "carrot (sliced)" in why[0] and "leek (cut)" in why[1]        # the blocking objects
    assert "why: see the variants" in r.message and "why:" in str(r)


def test_unreachable_even_without_the_avoidance():
    k, x, g = o("k", ["raw"]), o("x", ["raw"]), o("g", ingredients=["x"])
    ctx = Context(Foon.from_units([U((k, x), "mix", (g,))]), frozenset({k}), None, "strict")
    text = why_blocked(ctx, 2, Avoidance(motions={"stir"}))
    assert text.startswith("unreachable even without the avoidance") and "x (raw)" in text


def test_avoided_kitchen_items_are_not_used():
    # the kitchen holds the dish itself with pepper, and the plain dish; only the plain one may be used
    ctx = Context(Foon.from_units(SALAD), frozenset({lettuce, bowl, pepper, salt, peppered}), None, "strict")
    r = retrieve_variants(ctx, GoalPattern("salad", without=["pepper"]), "ilp")
    assert r.goal == plain and r.n_units == 2
    r = retrieve_variants(ctx, GoalPattern("salad"), "ilp")
    assert r.goal == peppered and r.n_units == 0 and r.status is Status.OPTIMAL     # on hand already


def test_no_match_names_the_closest():
    ctx = salad_ctx()
    r = retrieve_variants(ctx, GoalPattern("salad", with_=["lettuce", "tomato"]), "ilp")
    assert r.status is Status.UNREACHABLE and r.variants == [] and r.stats["matches"] == 0
    assert "lacks tomato" in r.message and "no 'salad' contains 'tomato' at all" in r.message
    r = retrieve_variants(ctx, GoalPattern("salat"), "h2")
    assert r.status is Status.UNREACHABLE and "closest labels: " in r.message and "'salad'" in r.message


def test_contradictory_patterns_are_bad_input():
    with pytest.raises(InputError, match="both wanted"):
        GoalPattern("salad", with_=["Salt"], without=["salt "])
    with pytest.raises(InputError, match="itself avoided"):
        GoalPattern("salad", without=["salad"])
    with pytest.raises(InputError, match="unknown key"):
        GoalPattern.from_dict({"label": "salad", "with_out": ["x"]})


def test_compare_variants_obeys_the_patterns_avoidance():
    from foon_opt.analysis.compare import compare_variants, format_variants

    rows = compare_variants(salad_ctx(), GoalPattern("salad", with_=["lettuce"], without=["pepper"]),
                            methods=["ilp", "h2"])
    by = {(r.variant, r.method): r for r in rows}
    assert [by[(n, "ilp")].units for n in (1, 2, None)] == [2, 3, 2]      # tossing with pepper is out
    assert by[(1, "h2")].units == 2 and by[(1, "h2")].chosen and not by[(2, "ilp")].chosen
    assert all(r.gap_units == 0 for r in rows if r.variant in (1, None))
    text = format_variants(rows)
    assert "#1 salad (contains lettuce)" in text and text.splitlines()[-1].split() == ["pick", "#1:", "2", "(+0)",
                                                                                      "#1:", "2", "(+0)"]


def test_pattern_json_form_round_trips(tmp_path):
    p = GoalPattern("Salad", with_=["lettuce"], without=["pepper"], avoid_motions=["toss"])
    assert GoalPattern.from_dict(json.loads(json.dumps(p.to_dict()))) == p
    f = tmp_path / "patterns.json"
    f.write_text(json.dumps([p.to_dict(), {"label": "soup"}]))
    assert read_patterns(f) == [p, GoalPattern("soup")]


def test_restricted_view_maps_back_by_identity():
    ctx = salad_ctx()
    view = restricted_view(ctx, Avoidance(ingredients={"pepper"}))
    assert view.units.tolist() == [1, 2, 3]
    assert [ctx.foon.units[u] for u in view.units] == view.ctx.foon.units
    assert view.object_id(ctx.foon.object_id[peppered]) is None
    assert view.full_object(view.object_id(ctx.foon.object_id[salted])) == ctx.foon.object_id[salted]
    assert restricted_view(ctx, Avoidance(ingredients={"pepper"})) is view        # built once


def test_motion_avoidance_covers_folded_additions():
    a = Avoidance(motions={"Pour"})
    assert a.why(U((lettuce,), "pour*", (chopped,))) == "motion pour"
    assert a.why(U((lettuce,), "pour", (chopped,))) == "motion pour"
    assert a.why(U((lettuce,), "pour and stir", (chopped,))) is None


# -- random small FOONs: the one-model ILP against brute force -------------------------------------------
LABELS, INGREDIENTS, MOTIONS = ("dish", "a", "x", "y"), ("a", "b", "c"), ("m0", "m1", "m2", "m3")
POOL = [o(lab, ["s"], ing) for lab in LABELS for ing in ((), ("a",), ("b",), ("a", "b"), ("c",))]
DISHES = [x for x in POOL if x.label == "dish"]
OTHERS = [x for x in POOL if x.label != "dish"]




@st.composite
def variant_problems(draw):
    """Mostly chains from the kitchen: a unit takes what is at hand or made so far (now and then
    anything), and a unit that makes a dish takes something made first, so that several matches
    have trees of several units by several routes, some through forbidden units."""
    kitchen = draw(st.lists(st.sampled_from(OTHERS if draw(st.integers(0, 4)) else POOL), min_size=1,
                            max_size=4, unique=True))
    have, made, units = list(kitchen), [], []
    for _ in range(draw(st.integers(2, 8))):
        dish = bool(made) and draw(st.integers(0, 2)) == 0
        first = [draw(st.sampled_from(made))] if dish else []
        ins = first + draw(st.lists(st.sampled_from(have if draw(st.integers(0, 3)) else POOL), min_size=1 - len(first),
                                    max_size=2, unique=True))
        outs = draw(st.lists(st.sampled_from(DISHES if dish else OTHERS if draw(st.integers(0, 3)) else POOL),
                             min_size=1, max_size=2, unique=True))
        units.append(U(tuple(dict.fromkeys(ins)), draw(st.sampled_from(MOTIONS)), tuple(outs)))
        new = [x for x in outs if x not in have]
        have += new
        made += new
    role = {i: draw(st.sampled_from(["-", "-", "with", "without", "-", "-"])) for i in INGREDIENTS}
    pattern = GoalPattern("dish", tuple(i for i, r in role.items() if r == "with"),
                          tuple(i for i, r in role.items() if r == "without"),
                          tuple(draw(st.lists(st.sampled_from(MOTIONS), max_size=1))))
    rates = {m: draw(st.sampled_from([0.2, 0.5, 0.9, 1.0])) for m in MOTIONS}
    return units, kitchen, pattern, rates


def _forbidden(unit: U, pattern: GoalPattern) -> bool:
    """Written out again from the definition, independently of :class:`Avoidance`."""
    bad = set(pattern.without)
    return unit.motion in pattern.avoid_motions or any(
        x.label in bad or bad & set(x.ingredients) for x in (*unit.inputs, *unit.outputs))


def _brute_force(foon: Foon, kitchen, pattern: GoalPattern):
    """(fewest units, highest reliability) over every match and every subset of allowed units."""
    matches = [x for x in foon.objects if x.label == "dish" and set(pattern.with_) <= set(x.ingredients)
               and not set(pattern.without) & set(x.ingredients)]
    allowed = [u for u in foon.units if not _forbidden(u, pattern)]
    if any(m in kitchen for m in matches):
        return 0, 1.0, matches
    fewest, safest = None, None
    for size in range(1, len(allowed) + 1):
        for subset in combinations(allowed, size):
            if any(validate(list(subset), kitchen, m, "strict").valid for m in matches):
                fewest = size if fewest is None else fewest
                rel = 1.0
                for u in subset:
                    rel *= RATES[u.motion]
                safest = rel if safest is None else max(safest, rel)
    return fewest, safest, matches


RATES: dict[str, float] = {}


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(variant_problems())
def test_one_model_equals_brute_force_over_all_matches(data):
    units, kitchen, pattern, rates = data
    RATES.clear()
    RATES.update(rates)
    foon = Foon.from_units(units)
    kitchen = frozenset(kitchen)
    ctx = Context(foon, kitchen, Profile(rates, {}, 1.0), "strict")
    fewest, safest, matches = _brute_force(foon, kitchen, pattern)
    opt = retrieve_variants(ctx, pattern, "ilp")
    assert [v.goal for v in opt.variants] == matches
    if fewest is None:
        assert opt.status is Status.UNREACHABLE and not opt.units
        assert not matches or all(v.why for v in opt.variants)
        return
    assert opt.status is Status.OPTIMAL and opt.valid and opt.n_units == fewest
    assert opt.goal in matches and not any(_forbidden(u, pattern) for u in opt.units)
    rel = retrieve_variants(ctx, pattern, "ilp", objective="reliability")
    assert rel.status is Status.OPTIMAL and rel.reliability == pytest.approx(safest)
    for method in HEURISTICS:
        h = retrieve_variants(ctx, pattern, method)
        assert h.status is not Status.OPTIMAL
        if h.status.has_tree and h.valid:
            assert h.goal in matches and not any(_forbidden(u, pattern) for u in h.units)
            assert validate(h.units, kitchen, h.goal, "strict").valid
            assert opt.n_units <= h.n_units and rel.reliability >= h.reliability - 1e-12


# -- course-2021-10: the salad bowl ------------------------------------------------------------------------
def test_course_salad_bowl_without_black_pepper(course10_ctx):
    ctx = course10_ctx
    salad = GoalPattern("salad bowl", with_=["avocado", "salt"], without=["black pepper"])
    r = retrieve_variants(ctx, salad, "ilp")
    assert r.status is Status.OPTIMAL and r.valid and r.n_units == 24
    assert len(r.variants) == 1 and "black pepper" not in r.goal.ingredients
    assert not any("black pepper" in n for n in names(r))
    both = retrieve_variants(ctx, GoalPattern("salad bowl", with_=["avocado", "salt"]), "ilp")
    assert [v.goal.ingredients.count("black pepper") for v in both.variants] == [0, 1]
    assert both.n_units == 24 and both.chosen == 0
    peppered = retrieve_variants(ctx, [both.variants[1].goal_id], "ilp")
    assert peppered.status is Status.OPTIMAL and peppered.n_units == 25


def test_course_club_sandwich_without_butter(course10_ctx):
    """The sandwich holds no butter, but its fewest-units tree butters the toast: the allergy
    costs 6 units; the heuristics' trees under the restriction wait on their own output."""
    ctx = course10_ctx
    plain = retrieve_variants(ctx, GoalPattern("club sandwich", states=["ready"]), "ilp")
    safe = retrieve_variants(ctx, GoalPattern("club sandwich", without=["butter"], states=["ready"]), "ilp")
    assert plain.status is Status.OPTIMAL and plain.n_units == 14 and any("butter" in n for n in names(plain))
    assert safe.status is Status.OPTIMAL and safe.n_units == 20 and not any("butter" in n for n in names(safe))
    for method in ("iddfs", "h1", "h2"):
        h = retrieve_variants(ctx, GoalPattern("club sandwich", without=["butter"], states=["ready"]), method)
        assert h.status is Status.CANNOT_RUN and h.n_units == 19 and not h.valid   # caught by the validator
        assert "the kitchen lacks and only this unit makes" in h.validity["course"].reason


def test_course_one_model_equals_the_best_single_variant(course10_ctx):
    ctx = course10_ctx
    pattern = GoalPattern("salad bowl", with_=["avocado"])
    for objective in ("units", "reliability"):
        whole = retrieve_variants(ctx, pattern, "ilp", objective=objective)
        singles = [retrieve_variants(ctx, [v.goal_id], "ilp", objective=objective) for v in whole.variants]
        assert len(singles) == 7 and all(s.status is Status.OPTIMAL for s in singles)
        assert whole.status is Status.OPTIMAL
        assert whole.stats["objective_value"] == pytest.approx(min(s.stats["objective_value"] for s in singles))
    h = [retrieve_variants(ctx, pattern, m) for m in HEURISTICS]
    assert all(x.status is Status.FEASIBLE and x.n_units >= 13 for x in h)


def test_cli_salad_bowl(capsys):
    data = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "retrieve", "--data", data, "--goal", "salad bowl", "--with", "avocado", "--with",
                         "salt", "--without", "black pepper", "--method", "ilp")
    assert rc == 0 and "status    optimal" in out and "units     24" in out
    assert "variants  1 matching object considered; chosen #1" in out
    steps = [line for line in out.splitlines() if re.match(r"\s+\d+\. ", line)]
    assert len(steps) == 24 and not any("black pepper" in s for s in steps)
    rc, ihs_out, err = run_cli(capsys, "retrieve", "--data", data, "--goal", "salad bowl", "--with", "avocado",
                               "--with", "salt", "--without", "black pepper", "--method", "ilp", "--ilp-backend", "ihs")
    assert rc == 0 and "--ilp-backend ihs does not apply to a pattern" in err      # said, not silent
    assert [x for x in ihs_out.splitlines() if re.match(r"\s+\d+\. ", x)] == steps and "status    optimal" in ihs_out
    rc, out, _ = run_cli(capsys, "retrieve", "--data", data, "--goal", "salad bowl", "--with", "avocado",
                         "--method", "h2", "--json")
    d = json.loads(out)
    assert rc == 0 and d["status"] == "feasible" and len(d["variants"]) == 7 and d["chosen"] == 1


def test_cli_exit_codes_and_messages(capsys, tmp_path):
    data = need_shared("foon", "course-2021-10")
    base = ("retrieve", "--data", data, "--goal", "salad bowl")
    rc, _, err = run_cli(capsys, *base, "--with", "salt", "--without", "salt")
    assert rc == 2 and "contradictory" in err
    rc, out, _ = run_cli(capsys, *base, "--with", "avocado", "--with", "mango", "--method", "ilp")
    assert rc == 1 and "lacks mango" in out
    rc, out, _ = run_cli(capsys, *base, "--with", "avocado", "--avoid-motion", "dice", "--method", "ilp")
    assert rc == 1 and out.count("lifting the motion dice alone makes it reachable") == 7
    rc, _, err = run_cli(capsys, *base, "--with", "avocado", "--k", "2", "--method", "ilp")
    assert rc == 2 and "do not combine" in err
    f = tmp_path / "p.json"
    f.write_text(json.dumps([{"label": "salad bowl", "with": ["avocado", "salt"], "without": ["black pepper"]},
                             {"label": "greek salad", "avoid_motions": ["slice"]}]))
    rc, out, _ = run_cli(capsys, "retrieve", "--data", data, "--patterns", f, "--method", "ilp")
    assert rc == 1 and out.count("method    ilp") == 2 and "units     24" in out    # greek salad needs slicing
    rc, out, _ = run_cli(capsys, "retrieve", "--data", data, "--patterns", f, "--goal", "salad bowl", "--method", "ilp")
    assert rc == 0 and out.count("method    ilp") == 1
    rc, _, err = run_cli(capsys, "retrieve", "--data", data, "--patterns", f, "--goal", "salad", "--method", "ilp")
    assert rc == 2 and "no pattern for 'salad'" in err


def test_cli_avoid_motion_on_a_plain_goal(capsys):
    data = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "retrieve", "--data", data, "--goal", "greek salad", "--avoid-motion", "slice",
                         "--method", "iddfs")
    assert rc == 1 and "status    unreachable" in out and "lifting the motion slice alone" in out


def test_cli_compare_variants_side_by_side(capsys):
    data = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "compare", "--data", data, "--goal", "salad bowl", "--with", "avocado",
                         "--with", "salt", "--method", "iddfs", "--method", "ilp")
    assert rc == 0 and "#1 salad bowl" in out and "#2 salad bowl" in out
    table = {line.split()[0]: line.split()[1:] for line in out.splitlines()[4:]}
    assert table["1"] == ["25*", "24*"] and table["2"] == ["26", "25"]
    assert table["pick"] == ["#1:", "25", "(+1)", "#1:", "24", "(+0)"]
    rc, out, _ = run_cli(capsys, "compare", "--data", data, "--goal", "salad bowl", "--with", "avocado",
                         "--method", "h1", "--csv")
    lines = out.splitlines()
    assert rc == 0 and lines[0].startswith("pattern,variant,goal,method") and len(lines) == 1 + 8


def test_workspace_api():
    from foon_opt import load

    ws = load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    r = ws.retrieve("salad bowl", with_=["avocado", "salt"], without="black pepper")
    assert r.status is Status.OPTIMAL and r.n_units == 24 and r.pattern.without == ("black pepper",)
    assert ws.retrieve(GoalPattern("salad bowl", with_=["avocado"]), method="h2").chosen == 0
    rows = ws.compare_variants("salad bowl", with_=["avocado"], methods=["ilp"])
    assert [r.units for r in rows] == [13, 18, 20, 22, 23, 24, 25, 13]
    assert [r.gap_units for r in rows] == [0] * 8
    with pytest.raises(InputError):
        ws.retrieve(GoalPattern("salad bowl"), with_=["avocado"])
