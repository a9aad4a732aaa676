"""The retrievers hand their trees over in an execution order, and the validator does not rely on it.

The greedy searches explore depth first and return the chosen units in post-order: the same
units, explored objects and dead objects as the paper's level-wise search (kept here as the
reference), checked by hypothesis. :func:`~foon_opt.validate.judge_tree` (on a FOON's tables)
gives exactly the report :func:`~foon_opt.validate.judge` gives on the tree's copied rows, in
any order of the tree, repeats and no-op units included.
"""
from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st
from test_pathological import small_foons

from foon_opt import retrieve
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode as O
from foon_opt.planning.plans import run
from foon_opt.retrieval.greedy import level_search
from foon_opt.semantics import Semantics
from foon_opt.validate import judge, judge_tree


def level_wise(ctx, goal, score):
    """The paper's Algorithms 2 and 3 as the program runs them: breadth first from the goal, each
    object its lowest-score producer (the first in FOON order on ties), the list reversed."""
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    queue, seen, tree, in_tree, dead, head = [goal], {goal}, [], set(), [], 0
    while head < len(queue):
        o = queue[head]
        head += 1
        if avail[o]:
            continue
        if not producers[o]:
            dead.append(o)
            continue
        best = min(producers[o], key=lambda u: (score[u], producers[o].index(u)))
        if best in in_tree:
            continue
        in_tree.add(best)
        tree.append(best)
        for n in needs[best]:
            if n not in seen:
                seen.add(n)
                queue.append(n)
    return (None if dead else tree[::-1]), head, sorted(set(dead))


@settings(max_examples=400, deadline=None)
@given(small_foons(), st.sampled_from(["h2_counts", "neg_rates", "input_counts"]))
def test_depth_first_chooses_what_the_level_wise_search_chooses(case, score_name):
    ctx, goal = case
    score = getattr(ctx, score_name)
    tree, stats, dead = level_search(ctx, goal, score)
    ref_tree, ref_expanded, ref_dead = level_wise(ctx, goal, score)
    assert (tree is None) == (ref_tree is None) and dead == ref_dead
    assert stats["expanded"] == ref_expanded
    if tree is not None:
        assert sorted(tree) == sorted(ref_tree) and len(set(tree)) == len(tree)


@settings(max_examples=400, deadline=None)
@given(small_foons())
def test_a_greedy_tree_that_can_run_comes_in_an_execution_order(case):
    """Unless the chosen producers wait on each other and another unit of the tree breaks the
    wait (an object made twice in the tree): then the validator finds the order itself."""
    ctx, goal = case
    for method in ("h1", "h2", "iddfs", "iddfs-full"):
        res = retrieve(ctx, goal, method)
        rep = res.validity[ctx.semantics.value]
        made = [o for u in res.unit_ids for o in ctx.new_outputs[u]]
        if res.status.has_tree and rep.valid and len(made) == len(set(made)):
            # the search's own order ran as it came: the validator's plain pass was the whole judging
            assert rep.file_order_ok and rep.order == list(range(res.n_units)), method


def test_every_course_tree_that_can_run_comes_in_an_execution_order(course10_ctx, course10):
    foon, _, goals, _, _ = course10
    for goal in goals:
        for method in ("h1", "h2", "iddfs", "iddfs-full"):
            res = retrieve(course10_ctx, foon.object_id[goal], method)
            rep = res.validity["course"]
            made = [o for u in res.unit_ids for o in course10_ctx.new_outputs[u]]
            if len(made) == len(set(made)):      # (salmon and rib by H2 make an object twice)
                assert not rep.valid or rep.file_order_ok, (goal.label, method)


def _judge_both(ctx, goal, tree):
    foon = ctx.foon
    args = (ctx.available_list, goal, foon.objects.__getitem__, Semantics.STRICT)
    fast = judge_tree(tree, foon.units, ctx.missing_needs, ctx.new_outputs, *args, foon.no_ops)
    slow = judge([foon.units[u] for u in tree], [ctx.missing_needs[u] for u in tree],
                 [ctx.new_outputs[u] for u in tree], *args, [foon.no_ops[u] for u in tree])
    return fast, slow


@settings(max_examples=400, deadline=None)
@given(small_foons(), st.randoms(use_true_random=False), st.booleans())
def test_judge_tree_reports_what_judge_reports_in_any_order(case, rnd, repeat):
    ctx, goal = case
    tree = list(range(ctx.foon.n_units))
    rnd.shuffle(tree)
    tree = tree[:rnd.randint(0, len(tree))]
    if repeat and tree:
        tree.insert(rnd.randint(0, len(tree)), rnd.choice(tree))     # a unit listed twice
    fast, slow = _judge_both(ctx, goal, tree)
    assert fast.to_dict() == slow.to_dict()


def test_judge_tree_names_no_ops_and_finds_the_order_itself():
    a, b, c = O.make("a"), O.make("b", ["cut"]), O.make("c", ["cooked"])
    units = [U((b,), "cook", (c,)), U((a,), "cut", (b,)), U((a,), "hold", (a,))]
    needs, outs, initial = [[1], [], []], [[2], [1], []], [True, False, False]
    rep = judge_tree([0, 1], units, needs, outs, initial, 2, [a, b, c].__getitem__, Semantics.STRICT,
                     [False, False, True])
    assert rep.valid and not rep.file_order_ok and rep.order == [1, 0]      # never trusts the order
    rep = judge_tree([1, 2, 0], units, needs, outs, initial, 2, [a, b, c].__getitem__, Semantics.STRICT,
                     [False, False, True])
    assert rep.valid and rep.file_order_ok and [r.units for r in rep.remarks] == [(1,)]
    assert "gives back exactly its inputs" in rep.remarks[0].message


def test_run_in_order_reports_every_output_and_can_run_repeats_again():
    initial = [True, False, False]
    ins, outs = [[0], [1]], [[0, 1], [2]]       # unit 0 gives back 0 (at hand) and makes 1
    assert run(initial, ins, outs, [0, 1, 0], in_order=True) == ([0, 1], {0, 1, 2})
    assert run(initial, ins, outs, [0, 1, 0], in_order=True, once=False) == ([0, 1, 0], {0, 1, 2})
    assert run(initial, ins, outs, [1, 0]) == ([0, 1], {0, 1, 2})


def test_lowest_first_run_on_a_shuffled_chain_with_shared_waiters():
    """The waiting table keeps one waiting unit as an int and several in a list: both wake."""
    n = 200
    ins = [[i] for i in range(n)] + [[5], [5, 7]]          # units n, n+1 also wait for 5 (and 7)
    outs = [[i + 1] for i in range(n)] + [[n + 1], [n + 2]]
    initial = [True] + [False] * (n + 2)
    units = list(range(n + 2))
    random.Random(3).shuffle(units)
    fired, made = run(initial, ins, outs, units)
    assert sorted(fired) == list(range(n + 2)) and made == set(range(1, n + 3))
    pos = {u: i for i, u in enumerate(fired)}
    assert all(pos[u] < pos[u + 1] for u in range(n - 1)) and pos[n] > pos[4] and pos[n + 1] > pos[6]


def lowest_first(initial, ins, outs, units):
    """The rule itself, quadratic: fire the lowest unit that can run, until none can."""
    have, left, fired = {o for o, a in enumerate(initial) if a}, sorted(set(units)), []
    while True:
        u = next((u for u in left if all(o in have for o in ins[u])), None)
        if u is None:
            return fired, have
        left.remove(u)
        fired.append(u)
        have.update(outs[u])


@settings(max_examples=400, deadline=None)
@given(st.integers(1, 8).flatmap(lambda m: st.tuples(
    st.lists(st.booleans(), min_size=m, max_size=m),
    st.lists(st.tuples(st.lists(st.integers(0, m - 1), max_size=3), st.lists(st.integers(0, m - 1), max_size=2)),
             min_size=1, max_size=10))))
def test_run_fires_the_lowest_unit_that_can_run(case):
    initial, rows = case
    ins, outs = [r[0] for r in rows], [r[1] for r in rows]
    n = len(rows)
    want, have = lowest_first(initial, ins, outs, range(n))
    for units in (range(n), list(range(n))[::-1]):          # dense tables and dicts
        fired, made = run(initial, ins, outs, units)
        assert fired == want and {o for o, a in enumerate(initial) if a} | made == have
        assert made == {o for u in fired for o in outs[u]}
