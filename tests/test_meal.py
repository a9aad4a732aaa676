"""Meals: one tree that makes every goal, shared units paid once, the saving against the separate
optima; heuristics goal by goal, their union validated; against brute force on small FOONs."""
from __future__ import annotations

import pytest
from brute import DISHES, reached, small_foons, subsets
from cases import c, g, k, o, p, q
from conftest import need_shared, run_cli
from hypothesis import HealthCheck, given, settings

from foon_opt import Context, Foon, Status
from foon_opt.model import FunctionalUnit as U
from foon_opt.profile import Profile
from foon_opt.retrieval.meal import meal_text, retrieve_meal, serving

# k -> c (cut); c -> p (cook); c -> q (fry); k -> q (boil); p, q -> g (mix)
UNITS = [U((k,), "cut", (c,)), U((c,), "cook", (p,)), U((c,), "fry", (q,)), U((k,), "boil", (q,)),
         U((p, q), "mix", (g,))]


def ctx(kitchen=(k,)) -> Context:
    return Context(Foon.from_units(UNITS), frozenset(kitchen), None, "strict")


def ids(cx, *objs):
    return [cx.foon.object_id[x] for x in objs]


def test_a_shared_sub_tree_is_paid_once_and_the_saving_is_proved():
    cx = ctx()
    m = retrieve_meal(cx, ids(cx, p, q))
    # alone: p = cut + cook (2), q = boil (1); together cut, cook and fry (or boil): 3, nothing saved
    assert m.status is Status.OPTIMAL and m.valid and m.n_units == 3
    assert m.separate_values == [2.0, 1.0] and m.separate_total == 3.0 and m.saving == 0.0 and m.saving_proved
    m = retrieve_meal(cx, ids(cx, p, c))           # c is on p's way: the meal costs p's tree alone
    assert m.n_units == 2 and m.separate_total == 3.0 and m.saving == 1.0
    assert m.serves == {0: [0, 1], 1: [0]} and m.shared == [0]


def test_every_goal_is_validated_and_the_report_names_them():
    cx = ctx()
    m = retrieve_meal(cx, ids(cx, g, q))
    assert m.valid and [x.label for x in m.goals] == ["g", "q"]
    text = meal_text(m)
    assert "a meal of 2 goals" in text and "saves" in text and "every goal is made" in text
    assert m.to_dict()["serves"] and m.to_dict()["separate"][0]["goal"] == "g"


def test_an_unreachable_goal_makes_the_meal_unreachable_and_is_named():
    x = o("x", ["raw"])
    cx = Context(Foon.from_units(UNITS + [U((x,), "stir", (o("w", ["w"]),))]), frozenset({k}), None, "strict")
    w = cx.foon.object_id[o("w", ["w"])]
    for method in ("ilp", "h2"):
        m = retrieve_meal(cx, [cx.foon.object_id[p], w], method)
        assert m.status is Status.UNREACHABLE and not m.units
        assert "1 of the 2 goals" in m.message and "w (w)" in m.message and m.blockers == [x]


def test_heuristics_go_goal_by_goal_and_their_union_is_scored_the_same_way():
    cx = ctx()
    for method in ("iddfs", "h1", "h2"):
        m = retrieve_meal(cx, ids(cx, g, p), method)
        assert m.status is Status.FEASIBLE and m.valid and m.value == m.n_units
        assert m.separate_total == sum(r.n_units for r in m.separate)
        assert m.n_units >= retrieve_meal(cx, ids(cx, g, p)).n_units


def test_serving_follows_first_achievers():
    cx = ctx()
    order = [0, 1, 3, 4]                            # cut, cook, boil, mix
    assert serving(cx, order, ids(cx, g, q)) == {0: [0], 1: [0], 3: [0, 1], 4: [0]}


def test_bad_meals_are_refused():
    from foon_opt.errors import InputError

    with pytest.raises(InputError):
        retrieve_meal(ctx(), [])
    with pytest.raises(InputError):
        retrieve_meal(ctx(), [0], method="nope")


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons())
def test_the_meal_optimum_equals_brute_force(data):
    units, kitchen, rates = data
    foon = Foon.from_units(units)
    cx = Context(foon, kitchen, Profile(rates, {}, 1.0), "strict")
    goals = [d for d in DISHES if d in foon.object_id][:2] or [foon.objects[-1]]
    gids = [foon.object_id[d] for d in goals]
    fewest = next((len(s) for s in subsets(foon.n_units) if set(goals) <= reached(foon.units, kitchen, s)), None)
    m = retrieve_meal(cx, gids)
    if fewest is None:
        assert m.status is Status.UNREACHABLE and not m.units
        return
    assert m.status is Status.OPTIMAL and m.valid and m.n_units == fewest
    assert set(goals) <= reached(foon.units, kitchen, m.unit_ids)
    assert m.saving == pytest.approx(m.separate_total - fewest) and m.saving >= 0
    assert {i for gs in m.serves.values() for i in gs} == set(range(len(goals))) or fewest == 0
    for method in ("h1", "h2"):
        h = retrieve_meal(cx, gids, method)
        assert h.status is not Status.OPTIMAL
        if h.status.has_tree and h.valid:
            assert h.n_units >= fewest


def test_course_shrimp_mango_salad_and_vinaigrette_save_nine_units():
    need_shared("foon", "course-2021-10")
    import foon_opt

    ws = foon_opt.load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    m = ws.meal(["shrimp mango salad", "vinaigrette"])
    assert m.status is Status.OPTIMAL and m.valid and m.n_units == 42
    assert m.separate_values == [42.0, 9.0] and m.saving == 9.0 and m.saving_proved
    assert len(m.shared) == 9


def test_cli_meal_and_all_of(capsys, tmp_path):
    rc, out, _ = run_cli(capsys, "retrieve", "--goal", "tea cup", "--goal", "whipped cream", "--method", "ilp")
    assert rc == 0 and "a meal of 2 goals" in out and "saves" in out
    rc, out, _ = run_cli(capsys, "retrieve", "--goal", "tea cup", "--goal", "whipped cream", "--method", "h2",
                         "--json")
    assert rc == 0 and '"saving"' in out
    rc, out, _ = run_cli(capsys, "retrieve", "--all-of", "--method", "ilp", "--steps", "-o", tmp_path / "meal.txt")
    assert rc in (0, 1) and (tmp_path / "meal.txt").exists() == (rc == 0)
    rc, _, err = run_cli(capsys, "retrieve", "--goal", "tea cup", "--goal", "whipped cream", "--k", "2")
    assert rc == 2 and "one question at a time" in err


def test_compare_a_meal_shows_each_methods_gap(capsys):
    from foon_opt.analysis.meals import compare_meal, format_meal

    cx = ctx()
    rows = compare_meal(cx, ids(cx, g, p), ["h1", "h2", "ilp"])
    best = next(r for r in rows if r.method == "ilp")
    assert best.status == "optimal" and best.gap_units == 0 and best.valid
    assert all(r.gap_units is None or r.gap_units >= 0 for r in rows)
    assert "gap_units" in format_meal(rows)
    rc, out, _ = run_cli(capsys, "compare", "--goal", "tea cup", "--goal", "whipped cream", "--method", "h2",
                         "--method", "ilp", "--csv")
    assert rc == 0 and out.startswith("meal,method,status") and "ilp,optimal" in out


def test_one_time_limit_covers_the_separate_dishes_and_the_joint_model(monkeypatch):
    # the separate optima share the first half of the limit (what one leaves passes on), the joint
    # model gets what is left: every separate query must end by half time
    import time

    import foon_opt.retrieval.meal as meal_module
    ends = []
    real = meal_module.retrieve_ilp

    def recording(*args, limits=None, **kw):
        ends.append((time.perf_counter(), limits.time_limit))
        return real(*args, limits=limits, **kw)

    monkeypatch.setattr(meal_module, "retrieve_ilp", recording)
    cx = ctx()
    t0 = time.perf_counter()
    m = retrieve_meal(cx, ids(cx, p, q, g), time_limit=9.0)
    assert m.status is Status.OPTIMAL and m.valid
    assert len(ends) == 3 and ends[0][1] <= 1.5 + 1e-9           # the first of three: a third of half
    assert all(0 < t and at - t0 + t <= 4.5 + 0.2 for at, t in ends), (t0, ends)


def test_compare_a_meal_with_tree_files_says_how_to_compare_the_goals_one_by_one(capsys):
    rc, out, err = run_cli(capsys, "compare", "--goal", "macaroni", "--goal", "whipped cream", "--tree", "a=b.txt")
    assert rc == 2 and out == "" and err == (
        "error: --tree/--trees score files for single goals; they do not combine with a meal. Compare the goals one "
        "by one (foon-opt compare --goal macaroni --tree ..., then --goal 'whipped cream'), or drop --tree/--trees "
        "to compare the methods on the meal\n")
    rc, out, err = run_cli(capsys, "compare", "--all-of", "--trees", ".")
    assert rc == 2 and "(--all-goals instead of --all-of: a row for each goal)" in err


def test_a_heuristic_meal_measures_no_saving_against_a_tree_that_cannot_run(capsys):
    # h1's whipped cream tree cannot run and whipped cream is proved unreachable: the meal is
    # unreachable, as the ILP meal says; h1's macaroni tree cannot run (a cycle) though macaroni can
    # be made: the union is shown as cannot_run, with no separate total and no saving against it
    from foon_opt.analysis.meals import compare_meal

    d = need_shared("foon", "course-2021-10")
    import foon_opt

    ws = foon_opt.load(d, warn=lambda m: None)
    m = ws.meal(["whipped cream", "greek salad"], method="h1")
    assert m.status is Status.UNREACHABLE and not m.status.has_tree and m.separate_total is None
    assert m.separate[0].status is Status.CANNOT_RUN
    assert m.message.startswith("proved: no tree makes every goal; 1 of the 2 goals cannot be made")
    assert "[cannot_run]" in meal_text(m) and "alone" not in meal_text(m)
    m = ws.meal(["macaroni", "greek salad"], method="h1")
    assert m.status is Status.CANNOT_RUN and m.n_units == 42
    assert m.separate_values == [None, 35.0] and m.separate_total is None and m.saving is None
    assert "h1's own tree for macaroni (cooked; in [pot]) cannot run, so no saving is measured" in m.message
    text = meal_text(m)
    assert "macaroni (cooked; in [pot])  [cannot_run]" in text and "[35 alone]" in text and "saves" not in text
    row = compare_meal(ws.context(), m.goal_ids, ["h1"])[0]
    assert (row.status, row.units, row.separate_total, row.saving, row.valid) == ("cannot_run", 42, None, None, False)


def test_the_meal_table_cuts_a_long_why_not_at_a_word_and_says_so(capsys):
    from foon_opt.analysis.compare import WHY_WIDTH

    # the proved reason is over 200 characters: the table cuts it at a word, and says so below it
    d = need_shared("foon", "course-2021-10")
    args = ("compare", "--data", d, "--goal", "whipped cream", "--goal", "greek salad", "--method", "ilp")
    rc, out, _ = run_cli(capsys, *args, "--csv")
    import csv
    import io

    why = next(csv.DictReader(io.StringIO(out)))["why_not"]
    assert len(why) > WHY_WIDTH and why.endswith("333 (pour and blend). (foon-opt menu chooses among the dishes "
                                                 "that can be made)")
    # the goal that cannot be made comes before the cut
    assert why.startswith("proved: no tree makes every goal; 1 of the 2 goals cannot be made: whipped cream")
    rc, out, _ = run_cli(capsys, *args)
    row = next(x for x in out.splitlines() if x.startswith("ilp "))
    shown = row.split("  no  ", 1)[1].strip()
    assert shown.endswith(" on…") and len(shown) <= WHY_WIDTH and why.startswith(shown[:-1])
    assert out.rstrip("\n").endswith(f"(why_not cut at {WHY_WIDTH} characters: --csv and --json have it whole)")
