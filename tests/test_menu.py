"""The menu: which dishes can be made, the best M within a unit budget, against brute force."""
from __future__ import annotations

import re

import pytest
from brute import DISHES, reached, small_foons, subsets
from cases import c, k, p, q
from conftest import need_shared, run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, Status
from foon_opt.analysis.menu import menu, menu_text
from foon_opt.errors import InputError
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode
from foon_opt.validate import validate

o = ObjectNode.make
x, w = o("x", ["raw"]), o("w", ["w"])
# k -> c (cut); c -> p (cook); c -> q (fry); x -> w (stir; x is not in the kitchen)
UNITS = [U((k,), "cut", (c,)), U((c,), "cook", (p,)), U((c,), "fry", (q,)), U((x,), "stir", (w,))]


def ctx() -> Context:
    return Context(Foon.from_units(UNITS), frozenset({k}), None, "strict")


def test_makeable_dishes_and_the_best_pair():
    cx = ctx()
    ids = [cx.foon.object_id[d] for d in (p, q, w, c)]
    r = menu(cx, ids, dishes=2)
    assert [d.makeable for d in r.dishes] == [True, True, False, True]
    assert r.status is Status.OPTIMAL and r.tree.n_units == 2 and r.tree.valid
    assert {d.goal for d in r.chosen} in ({p, c}, {q, c})       # c is on the way of both
    r = menu(cx, ids, dishes=3)
    assert r.status is Status.OPTIMAL and r.tree.n_units == 3 and {d.goal for d in r.chosen} == {p, q, c}
    r = menu(cx, ids, dishes=4)
    assert r.status is Status.UNREACHABLE and "only 3 of the 4" in r.message


def test_the_most_dishes_within_a_budget():
    cx = ctx()
    ids = [cx.foon.object_id[d] for d in (p, q, w, c)]
    r = menu(cx, ids, max_units=2)
    assert r.status is Status.OPTIMAL and r.wanted == 2 and r.tree.n_units <= 2
    assert [(m, v) for m, v, _ in r.curve] == [(1, 1.0), (2, 2.0), (3, None)] and "3 do not fit" in r.message
    r = menu(cx, ids, dishes=3, max_units=2)
    assert r.status is Status.UNREACHABLE and "at most 2 units" in r.message
    assert "cannot be made (proved)" in menu_text(r)


def test_bad_menus_are_refused():
    cx = ctx()
    for kw in ({}, {"dishes": 0}, {"max_units": -1}):
        with pytest.raises(InputError):
            menu(cx, [0], **kw)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_foons(), st.integers(0, 5), st.integers(1, 3))
def test_the_best_set_equals_brute_force(data, budget, m):
    units, kitchen, _ = data
    foon = Foon.from_units(units)
    cx = Context(foon, kitchen, None, "strict")
    dishes = [d for d in DISHES + [foon.objects[-1]] if d in foon.object_id]
    dishes = list(dict.fromkeys(dishes))
    ids = [foon.object_id[d] for d in dishes]
    best = next((len(s) for s in subsets(foon.n_units, budget)
                 if sum(d in reached(foon.units, kitchen, s) for d in dishes) >= m), None)
    r = menu(cx, ids, dishes=m, max_units=budget)
    if best is None:
        assert r.status is Status.UNREACHABLE and r.tree is None
        return
    assert r.status is Status.OPTIMAL and r.tree.n_units == best and r.tree.valid
    assert len(r.chosen) >= m and {d.goal for d in r.chosen} <= reached(foon.units, kitchen, r.tree.unit_ids)


def test_course_menu_of_three_and_within_forty_units():
    import foon_opt

    ws = foon_opt.load(need_shared("foon", "course-2021-10"), warn=lambda m: None)
    r = ws.menu(dishes=3)
    assert r.status is Status.OPTIMAL and len(r.makeable) == 23 and r.tree.n_units == 5
    r = ws.menu(max_units=40)
    assert r.status is Status.OPTIMAL and r.wanted == 6 and r.tree.n_units == 30
    assert [v for _, v, _ in r.curve] == [1, 2, 5, 10, 19, 30, None]


def test_cli_menu(capsys):
    rc, out, _ = run_cli(capsys, "menu", "--dishes", "2", "--steps")
    assert rc == 0 and "dishes can be made" in out and "To make" in out
    rc, out, _ = run_cli(capsys, "menu", "--max-units", "10", "--json")
    assert rc == 0 and '"curve"' in out
    rc, _, err = run_cli(capsys, "menu")
    assert rc == 2 and "--dishes" in err


def test_menu_cuts_long_dish_names_at_a_word_with_an_ellipsis(capsys):
    d = need_shared("foon", "course-2021-10")
    rc, out, _ = run_cli(capsys, "menu", "--data", d, "--dishes", "1", "-q")
    dishes = [line for line in out.splitlines() if re.match(r"^  [ *][ \d]\d\. ", line)]
    assert rc == 0 and len(dishes) == 25
    cut = [line for line in dishes if "…" in line]
    assert cut and ("    2. greek salad (mixed; contains black olive, cucumber, feta cheese, green pepper, lemon, olive oil"
                    "…  makeable") in out
    described = ws_dishes(d)
    for line in cut:
        name = line[7:].split("…")[0]
        assert len(name) <= 99 and not name.endswith((",", " "))
        whole = next(o for o in described if o.startswith(name))
        assert whole[len(name)] in " ,;"                  # the cut is at a word's end


def ws_dishes(d) -> list[str]:
    import foon_opt

    return [g.describe() for g in foon_opt.load(d, warn=lambda m: None).all_goals()]


def test_one_time_limit_covers_the_whole_menu(monkeypatch):
    # the dishes alone share the first half of the limit; every solve ends by the one deadline
    import time

    from foon_opt.planning.limits import Deadline
    shares = []
    real = Deadline.share

    def recording(self, parts=1, keep=0.0):
        lim = real(self, parts, keep)
        shares.append((time.perf_counter(), lim.time_limit, self.end))
        return lim

    monkeypatch.setattr(Deadline, "share", recording)
    cx = ctx()
    ids = [cx.foon.object_id[d] for d in (p, q, w, c)]
    r = menu(cx, ids, dishes=2, time_limit=8.0)
    assert r.status is Status.OPTIMAL and len(shares) >= 5
    assert len({end for _, _, end in shares}) == 1             # one deadline for everything
    assert all(now + t <= end + 1e-3 for now, t, end in shares)
    alone = shares[:3]                                          # p, q and c (w cannot be made)
    assert all(now + t <= end - 4.0 + 1e-3 for now, t, end in alone)


def test_the_most_dishes_is_not_claimed_when_the_next_count_is_not_settled(monkeypatch):
    """A limit that stops the step for m + 1 dishes leaves m the best found, not the proved most
    (a fresh-eyes run saw 'optimal: the most dishes within 40 units: 3' where 6 fit)."""
    import foon_opt.analysis.menu as menu_module
    from foon_opt.planning.solution import Solution
    from foon_opt.retrieval.examples import tiny_context

    ctx, goal = tiny_context()
    settled = menu(ctx, [goal, 2], max_units=2)
    assert settled.status is Status.OPTIMAL and settled.wanted == 2
    real = menu_module._select

    def stopped_after_one(ctx, dishes, m, *rest):
        return real(ctx, dishes, m, *rest) if m == 1 else (Solution(Status.TIME_LIMIT_NO_TREE), [], [])

    monkeypatch.setattr(menu_module, "_select", stopped_after_one)
    cut = menu(ctx, [goal, 2], max_units=2)
    assert cut.wanted == 1 and cut.status is Status.TIME_LIMIT and cut.tree.valid
    assert "2 dishes: time_limit_no_tree, so 1 is not proved the most" in cut.message
    assert "optimal" not in menu_text(cut).split("status", 1)[1].split(":")[0]


def _phase_one_stopped(monkeypatch, bound):
    """Phase 1's solver stopped by its limit before any point: the selection gives no tree (a
    patched solver, so the test is no race against the clock)."""
    import foon_opt.analysis.menu as menu_module
    from foon_opt.planning.answers import Answer, Outcome

    calls = []

    def stopped(*args, **kwargs):
        calls.append(1)
        return Answer(Outcome.LIMIT, None, bound, solver="patched", message="stopped by the test")

    monkeypatch.setattr(menu_module, "solve_mip", stopped)
    return calls


def test_no_joint_tree_in_time_falls_back_to_the_dishes_own_trees(monkeypatch):
    """The N cheapest makeable dishes alone (ties by number), their union validated, status
    time_limit with a bound: the selection's, or the N-th least own optimum when higher. When
    that bound meets the union, the union is proved the best N dishes."""
    calls = _phase_one_stopped(monkeypatch, 1.5)
    cx = ctx()
    ids = [cx.foon.object_id[d] for d in (p, q, w, c)]
    r = menu(cx, ids, dishes=2, time_limit=30.0)
    assert calls and r.tree.valid
    # c alone is 1 unit, p and q 2 each: p is first in the goals, so p and c
    assert [d.goal for d in r.chosen] == [p, c] and r.tree.n_units == 2
    assert r.stats["best_bound"] == 2.0 and r.stats["gap"] == 0.0        # 2nd least own optimum: 2 > 1.5
    # no 2 dishes cost less than the dearer of them alone (2): the union of 2 units is proved best
    assert r.status is Status.OPTIMAL and r.tree.status is Status.OPTIMAL
    assert r.curve == [(2, 2.0, "optimal")] and "the best 2 dishes: the selection gave no tree" in r.message
    # asked for the most dishes instead, the same union proves nothing about how many fit
    most = menu(cx, ids, max_units=2, time_limit=30.0)
    assert most.status is Status.TIME_LIMIT and "nor the most" in most.message
    assert "optimal" not in menu_text(most).split("status", 1)[1].split(":")[0]
    r3 = menu(cx, ids, dishes=3, time_limit=30.0)
    assert r3.status is Status.TIME_LIMIT and r3.tree.n_units == 3 and r3.tree.valid
    assert r3.stats["best_bound"] == 2.0 and abs(r3.stats["gap"] - 1 / 3) < 1e-9
    assert "best bound 2, gap 0.333" in r3.message
    for res in (r, r3):
        for d in res.chosen:     # the project's validator, once per chosen dish
            assert validate(res.tree.units, cx.kitchen, d.goal, cx.semantics).valid


def test_the_fallback_keeps_the_budget_and_the_validator(monkeypatch):
    import foon_opt.analysis.menu as menu_module

    _phase_one_stopped(monkeypatch, None)
    cx = ctx()
    ids = [cx.foon.object_id[d] for d in (p, q, w, c)]
    r = menu(cx, ids, dishes=3, max_units=2, time_limit=30.0)       # the union has 3 units
    assert r.status is Status.TIME_LIMIT_NO_TREE and r.tree is None
    r = menu(cx, ids, max_units=5, time_limit=30.0)                 # the most dishes: stopped at 1
    assert r.status is Status.TIME_LIMIT and [d.goal for d in r.chosen] == [c] and "nor the most" in r.message

    class Refused:
        valid = False

    monkeypatch.setattr(menu_module, "validate", lambda *a, **k: Refused())
    r = menu(cx, ids, dishes=2, time_limit=30.0)
    assert r.status is Status.TIME_LIMIT_NO_TREE and r.tree is None  # a union the validator refuses is not returned


def test_cli_menu_falls_back_under_a_stopped_selection(capsys, monkeypatch):
    import json

    _phase_one_stopped(monkeypatch, None)
    rc, out, _ = run_cli(capsys, "menu", "--dishes", "2", "--time-limit", "60", "--json")
    d = json.loads(out)
    assert rc == 0 and d["status"] == "time_limit" and d["tree"]["status"] == "time_limit"
    assert d["tree"]["validity"]["course"]["valid"] and "best_bound" in d["stats"] and "gap" in d["stats"]
    sizes = sorted((x["alone_units"], x["number"]) for x in d["dishes"] if x["alone_units"] is not None)
    assert sorted(x["number"] for x in d["dishes"] if x["chosen"]) == sorted(n for _, n in sizes[:2])


@pytest.mark.parametrize("kwargs, phrase", [
    ({"dishes": "tea cup"}, "the dishes to choose from go to goals=[...]"),
    ({"dishes": True}, "dishes must be a whole number"),
    ({"max_units": "x"}, "max_units must be a whole number"),
    ({"dishes": float("nan")}, "dishes must be a whole number"),
    ({"max_units": float("inf")}, "max_units must be a whole number"),
])
def test_menu_mistakes_in_the_api_are_foon_errors(kwargs, phrase):
    """ws.menu("tea cup") passed the goal as the number of dishes: int() raised a bare ValueError."""
    from foon_opt.errors import FoonError
    from foon_opt.workspace import load

    with pytest.raises(FoonError, match=re.escape(phrase)):
        load("models").menu(**kwargs)
