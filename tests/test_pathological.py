"""Valid but pathological FOONs: long chains, long cycles, every file order.

No recursion limit and no quadratic path: the searches are iterative, and the paper's
iterative deepening finds its bound by doubling and bisecting. The answers are those of the
bound-by-bound loops (kept here as references), checked by hypothesis on random small FOONs.
Speed is measured in experiments/bench_pathological.py, not here.
"""
from __future__ import annotations

import random
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from foon_opt import Context, Foon, retrieve
from foon_opt.io.foonfile import format_tree, read_parsed
from foon_opt.model import FunctionalUnit as U
from foon_opt.model import ObjectNode as O
from foon_opt.profile import Profile
from foon_opt.retrieval.iddfs import first_producer_pass, iddfs, iddfs_full
from foon_opt.retrieval.unreachable import is_reachable
from foon_opt.validate import validate


# -- the bound-by-bound references (the previous implementations) -------------------------------

def iddfs_linear(ctx, goal):
    """The paper's loop: bounds 1, 2, 3, ... until a pass succeeds or finds a dead object."""
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    if avail[goal]:
        return [], 0, []
    for depth in range(1, ctx.foon.n_objects + 2):
        p = first_producer_pass(avail, producers, needs, goal, depth)
        if p.dead:
            return None, depth, sorted(set(p.dead))
        if not p.missed:
            return p.post, depth, []
    return None, None, []


def iddfs_full_recursive(ctx, goal):
    """Bound-by-bound iterative deepening over every producer, with a transposition table."""
    avail, producers, needs = ctx.available_list, ctx.foon.producers, ctx.needs
    if avail[goal]:
        return [], 0
    if not is_reachable(ctx, goal):
        return None, 0
    table: dict = {}

    def solve(o, r):
        if avail[o]:
            return True
        if r == 0:
            return False
        if (o, r) not in table:
            table[(o, r)] = next((u for u in producers[o] if o not in needs[u]
                                  and all(solve(n, r - 1) for n in needs[u])), -1)
        return table[(o, r)] >= 0

    depth = next((d for d in range(1, ctx.foon.n_objects + 2) if solve(goal, d)), None)
    if depth is None:
        return None, None
    tree, in_tree, done, on_path = [], set(), set(), set()

    def extract(o, r):
        if avail[o] or (o in done and o not in on_path):
            return
        u = table[(o, r)]
        on_path.add(o)
        for n in needs[u]:
            extract(n, r - 1)
        on_path.discard(o)
        done.add(o)
        if u not in in_tree:
            in_tree.add(u)
            tree.append(u)

    extract(goal, depth)
    return tree, depth


@st.composite
def small_foons(draw):
    """Random FOONs of up to 9 objects and 12 units: shared inputs, cycles, self-loops, dead ends."""
    n_obj = draw(st.integers(2, 9))
    objs = [O.make(f"o{i}", ["s"]) for i in range(n_obj)]
    ids = st.integers(0, n_obj - 1)
    units = []
    for k in range(draw(st.integers(1, 12))):
        ins = draw(st.lists(ids, min_size=0, max_size=3, unique=True))
        outs = draw(st.lists(ids, min_size=1, max_size=2, unique=True))
        units.append(U(tuple(objs[i] for i in ins), f"m{k}", tuple(objs[i] for i in outs)))
    kitchen = draw(st.sets(ids, max_size=3))
    foon = Foon.from_units(units)
    ctx = Context(foon, frozenset(objs[i] for i in kitchen), Profile({}, {}, 1.0), "strict")
    goal = draw(st.integers(0, foon.n_objects - 1))
    return ctx, goal


@settings(max_examples=400, deadline=None)
@given(small_foons())
def test_iddfs_bound_search_gives_the_linear_loops_answer(case):
    ctx, goal = case
    tree, stats, dead = iddfs(ctx, goal)
    ref_tree, ref_depth, ref_dead = iddfs_linear(ctx, goal)
    assert tree == ref_tree
    if tree is not None:
        assert stats["depth"] == ref_depth and dead == []
        # success is monotone: every bound above the smallest gives the same tree
        for d in range(ref_depth, ctx.foon.n_objects + 2):
            p = first_producer_pass(ctx.available_list, ctx.foon.producers, ctx.needs, goal, d)
            assert p.success and p.post == tree
    else:
        assert set(ref_dead) <= set(dead)       # the loop names those of its last bound; we name all
    assert stats["bounds_tried"] == (0 if ctx.available_list[goal] else 1)


@settings(max_examples=400, deadline=None)
@given(small_foons())
def test_iddfs_full_levels_give_the_recursive_answer(case):
    ctx, goal = case
    tree, stats, _ = iddfs_full(ctx, goal)
    ref_tree, ref_depth = iddfs_full_recursive(ctx, goal)
    assert tree == ref_tree
    if tree is not None:
        assert stats["depth"] == ref_depth


# -- long chains and cycles --------------------------------------------------------------------

def chain(n: int):
    """dough s0 (kitchen) -> knead -> dough s1 -> ... -> dough sn (the goal)."""
    objs = [O.make("dough", [f"s{i}"]) for i in range(n + 1)]
    units = [U((objs[i],), "knead", (objs[i + 1],)) for i in range(n)]
    return units, frozenset([objs[0]]), objs[n]


def ring(n: int):
    """A cycle of n units with no way in: p0 -> p1 -> ... -> p(n-1) -> p0, and p0 -> goal."""
    objs = [O.make("p", [f"s{i}"]) for i in range(n)]
    units = [U((objs[i],), "turn", (objs[(i + 1) % n],)) for i in range(n)]
    goal = O.make("goal", ["done"])
    units.append(U((objs[0],), "finish", (goal,)))
    return units, frozenset([O.make("k", ["x"])]), goal


@pytest.fixture(scope="module")
def long_chain():
    units, kitchen, goal = chain(3000)
    foon = Foon.from_units(units)
    return units, kitchen, goal, Context(foon, kitchen, Profile({}, {}, 1.0), "strict")


@pytest.mark.parametrize("method", ["iddfs", "iddfs-full", "h1", "h2", "ilp"])
def test_every_method_on_a_3000_unit_chain_without_recursion(long_chain, method):
    units, kitchen, goal, ctx = long_chain
    assert sys.getrecursionlimit() < 3000      # so a recursive search would fail here
    res = retrieve(ctx, ctx.foon.object_id[goal], method)
    assert res.status.has_tree and res.n_units == 3000 and res.valid
    if method == "iddfs":
        assert res.stats["depth"] == 3000 and res.stats["bounds_tried"] == 1


def test_iddfs_full_on_a_chain_longer_than_the_recursion_limit():
    units, kitchen, goal = chain(sys.getrecursionlimit() * 3)
    ctx = Context(Foon.from_units(units), kitchen, Profile({}, {}, 1.0), "course")
    tree, stats, _ = iddfs_full(ctx, ctx.foon.object_id[goal])
    assert tree == list(range(len(units))) and stats["depth"] == len(units)


@pytest.mark.parametrize("order", ["forward", "reverse", "shuffled"])
def test_validate_a_long_chain_in_any_file_order(long_chain, order):
    units, kitchen, goal, _ = long_chain
    units = list(units)
    if order == "reverse":
        units.reverse()
    elif order == "shuffled":
        random.Random(7).shuffle(units)
    rep = validate(units, kitchen, goal, "strict")
    assert rep.valid and sorted(rep.order) == list(range(len(units)))
    assert [units[i] for i in rep.order] == chain(3000)[0]


def test_a_long_cycle_is_reported_as_a_cycle_not_a_recursion_error():
    units, kitchen, goal = ring(5000)
    ctx = Context(Foon.from_units(units), kitchen, Profile({}, {}, 1.0), "strict")
    gid = ctx.foon.object_id[goal]
    res = retrieve(ctx, gid, "iddfs")
    # The paper's visited mark takes the ring for a tree; the validator finds the cycle.
    assert res.status.has_tree and res.n_units == 5001 and not res.valid
    assert res.validity["strict"].problems[0].kind == "cycle"
    assert retrieve(ctx, gid, "iddfs-full").status.value == "unreachable"
    rep = validate(units, kitchen, goal, "strict")
    assert not rep.valid and any(p.kind == "cycle" for p in rep.problems)


def test_a_long_chain_round_trips_through_the_official_writer(tmp_path):
    units, _, _ = chain(20000)
    path = tmp_path / "chain.txt"
    path.write_text(format_tree(units, "official"), encoding="utf-8")
    back = read_parsed(path).units
    assert back == units
