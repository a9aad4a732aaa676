"""Synthetic FOONs (foon_opt.lab.synthetic): reproducible, FOON-shaped or hard, and solved exactly."""
from __future__ import annotations

import collections
import math
import time

import numpy as np
import pytest

from foon_opt import Context, Status, retrieve, validate
from foon_opt.analysis.summary import cycle_summary
from foon_opt.lab.synthetic import (
    foon_like,
    foon_like_arrays,
    random_profile,
    uniform,
    uniform_arrays,
)
from foon_opt.planning.bounds import forward_reachable
from foon_opt.planning.problem import PlanningProblem
from foon_opt.profile import uniform_profile

GENERATORS = {"foon_like": (foon_like, foon_like_arrays), "uniform": (uniform, uniform_arrays)}
HEURISTICS = ("iddfs", "iddfs-full", "h1", "h2")


def _signature(foon):
    return [(u.motion, u.inputs, u.outputs) for u in foon.units]


# ----------------------------------------------------------------------------- determinism
@pytest.mark.parametrize("name", GENERATORS)
def test_same_seed_same_foon_different_seed_different(name):
    gen, _ = GENERATORS[name]
    a, b, c = gen(400, seed=11), gen(400, seed=11), gen(400, seed=12)
    assert _signature(a.foon) == _signature(b.foon)            # identical units in identical order
    assert a.foon.objects == b.foon.objects and a.kitchen == b.kitchen and a.goals == b.goals
    assert _signature(a.foon) != _signature(c.foon)
    assert gen(400, seed=11, n_kitchen=120).foon.units != a.foon.units


@pytest.mark.parametrize("name", GENERATORS)
@pytest.mark.parametrize("n", [1, 2, 7, 50, 999, 3001])
def test_exact_unit_count_and_no_duplicate_units(name, n):
    gen, _ = GENERATORS[name]
    s = gen(n, seed=n)
    assert s.foon.n_units == n and s.foon.duplicates_dropped == 0
    assert s.goals and all(g in s.foon.object_id for g in s.goals)


@pytest.mark.parametrize("name", GENERATORS)
def test_integer_form_has_the_foon_ids(name):
    gen, arrays = GENERATORS[name]
    s, a = gen(700, seed=3), arrays(700, seed=3)
    f = s.foon
    assert a.n_objects == f.n_objects
    assert a.inputs == [list(x) for x in f.unit_inputs] and a.outputs == [list(x) for x in f.unit_outputs]
    assert a.kitchen == sorted(f.object_id[o] for o in s.kitchen if o in f.object_id)
    assert a.goals.tolist() == [f.object_id[g] for g in s.goals]
    # the same planning problem as the retrievers build under strict semantics
    ctx = Context(f, s.kitchen, semantics="strict")
    p = ctx.problem(int(a.goals[0]))
    q = PlanningProblem.from_lists(a.n_objects, a.inputs, a.outputs, a.kitchen, int(a.goals[0]))
    assert (p.pre != q.pre).nnz == 0 and (p.add != q.add).nnz == 0
    assert p.initial.tolist() == q.initial.tolist()


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="positive integer"):
        foon_like(0, seed=1)
    with pytest.raises(ValueError, match="seed"):
        uniform(10, seed=None)
    with pytest.raises(ValueError, match="recipe"):
        foon_like(10, seed=1, recipe=(5, 2))
    with pytest.raises(ValueError, match="probability"):
        foon_like(10, seed=1, alt=1.5)
    with pytest.raises(ValueError, match="range"):
        uniform(10, seed=1, fan_in=(0, 3))


def test_random_profile_is_seeded():
    f = foon_like(300, seed=2).foon
    assert random_profile(f, 5).rates == random_profile(f, 5).rates != random_profile(f, 6).rates


# ----------------------------------------------------------------------------- shapes
def test_foon_like_is_shaped_like_real_foon():
    s = foon_like(6000, seed=4)
    f = s.foon
    made = [p for p in f.producers if p]
    n_prod = collections.Counter(len(p) for p in made)
    assert n_prod[1] / len(made) > 0.85                       # most objects have one producer
    second = sum(v for k, v in n_prod.items() if k >= 2) / len(made)
    assert 0.03 < second < 0.2                                # ~10 % of objects have a second one
    steps = [i for i, o in enumerate(f.objects) if len(o.states) == 1 and o.states[0].startswith("step ")]
    second_steps = np.mean([len(f.producers[i]) >= 2 for i in steps])
    assert 0.05 < second_steps < 0.15
    # recipes of 3-40 steps (the last one may be cut by the unit budget)
    lengths = [int(g.states[0].split()[1]) for g in s.goals]
    assert all(3 <= n <= 40 for n in lengths[:-1]) and max(lengths) <= 40
    assert 3 < np.mean(lengths[:-1]) < 40 and len(set(lengths)) > 10
    # fan-in and outputs like the real files: mostly 2-4 inputs, 1-3 outputs
    fan = collections.Counter(len(i) for i in f.unit_inputs)
    assert sum(fan[k] for k in (2, 3, 4)) / f.n_units > 0.75
    assert max(len(o) for o in f.unit_outputs) <= 4
    # the kitchen pool is shared by many recipes, and container states cycle
    uses = collections.Counter(o for u in f.units for o in u.inputs if o in s.kitchen)
    assert len(uses) > 200 and np.median(list(uses.values())) > 10
    empties = [f.object_id[o] for o in s.kitchen if o.states == ("empty",) and o in f.object_id]
    assert any(f.producers[i] for i in empties)               # wash: dirty -> empty
    assert cycle_summary(f)["objects_on_cycles"] > 0.2 * f.n_objects
    # units are real FOON values: describe and motion names work
    assert all(m in f.motions for m in ("wash", "pour"))


def test_uniform_has_wide_units_and_many_producers():
    s = uniform(4000, seed=9)
    f = s.foon
    fan = collections.Counter(len(i) for i in f.unit_inputs)
    assert set(fan) <= {1, 2, 3, 4, 5} and min(fan.values()) > 0.1 * f.n_units
    made = collections.Counter(len(p) for p in f.producers if p)
    assert set(made) <= {1, 2, 3, 4} and min(made.values()) > 0.15 * sum(made.values())
    assert all(not f.producers[f.object_id[o]] for o in s.kitchen if o in f.object_id)
    assert len(s.goals) == 25


@pytest.mark.parametrize("name", GENERATORS)
@pytest.mark.parametrize("semantics", ["strict", "course"])
def test_every_goal_is_reachable(name, semantics):
    gen, _ = GENERATORS[name]
    s = gen(5000, seed=21)
    ctx = Context(s.foon, s.kitchen, semantics=semantics)
    reached, _ = forward_reachable(ctx.problem(s.foon.object_id[s.goals[0]]))
    assert all(reached[s.foon.object_id[g]] for g in s.goals)


def test_hundred_thousand_units_in_a_few_seconds():
    t0 = time.perf_counter()
    a = foon_like_arrays(100_000, seed=1)
    t1 = time.perf_counter()
    assert len(a.inputs) == 100_000 and a.goals.size > 2000
    assert t1 - t0 < 5, t1 - t0          # ~0.25 s on the dev machine; the Foon itself ~2 s


# ----------------------------------------------------------------------------- exact trees
@pytest.fixture(scope="module", params=list(GENERATORS))
def instance(request):
    gen, _ = GENERATORS[request.param]
    s = gen(300, seed=5, **({"n_goals": 8} if request.param == "uniform" else {}))
    return request.param, s


@pytest.mark.parametrize("rates", ["uniform", "random"])
def test_ilp_is_optimal_valid_and_never_above_a_valid_heuristic_tree(instance, rates):
    name, s = instance
    foon = s.foon
    profile = uniform_profile() if rates == "uniform" else random_profile(foon, seed=8)
    ctx = Context(foon, s.kitchen, profile, "strict")
    beaten = 0
    for g in s.goals:
        gid = foon.object_id[g]
        opt = retrieve(ctx, gid, "ilp")
        assert opt.status is Status.OPTIMAL and opt.valid, (name, g.describe(), opt.message)
        assert validate(opt.units, s.kitchen, g, "strict").valid
        rel = retrieve(ctx, gid, "ilp", objective="reliability") if rates == "random" else opt
        assert rel.status is Status.OPTIMAL and rel.valid
        assert rel.reliability >= opt.reliability - 1e-12
        for m in HEURISTICS:
            h = retrieve(ctx, gid, m)
            if h.valid:
                assert opt.n_units <= h.n_units, (name, g.describe(), m)
                assert math.log(rel.reliability) >= math.log(h.reliability) - 1e-9, (name, m)
                beaten += opt.n_units < h.n_units
    if name == "uniform":
        assert beaten > 0          # the hard variant is where the heuristics lose units
