"""The ILP retriever on the registry: proofs, cross-checks against the heuristics and scipy."""
from __future__ import annotations

import pytest

from cases import CASES
from foon_opt import RETRIEVERS, Status, retrieve


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
def test_hand_made_optima(case):
    ctx = case.context()
    res = retrieve(ctx, case.goal_id(ctx), "ilp")
    if case.fewest_units is None:
        assert res.status is Status.UNREACHABLE and res.n_units == 0
    else:
        assert res.status is Status.OPTIMAL and res.valid and res.n_units == case.fewest_units


def test_fewest_units_and_most_reliable_disagree():
    case = next(c for c in CASES if c.name == "two_producers")
    ctx = case.context()
    gid = case.goal_id(ctx)
    fewest = retrieve(ctx, gid, "ilp", objective="units")
    safest = retrieve(ctx, gid, "ilp", objective="reliability")
    assert (fewest.n_units, safest.n_units) == (1, case.most_reliable_units)
    assert safest.reliability == pytest.approx(0.81) and safest.reliability > fewest.reliability
    lex = retrieve(ctx, gid, "ilp", objective="units-reliability")
    assert lex.n_units == 1 and lex.status is Status.OPTIMAL


def test_course_goals_optimal_and_never_above_a_valid_heuristic_tree(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    unreachable = []
    for g in goals:
        gid = foon.object_id[g]
        opt = retrieve(course10_ctx, gid, "ilp")
        if opt.status is Status.UNREACHABLE:
            unreachable.append(g.label)
            continue
        assert opt.status is Status.OPTIMAL and opt.valid, g.label
        for m in ("iddfs", "iddfs-full", "h1", "h2"):
            h = retrieve(course10_ctx, gid, m)
            if h.valid:
                assert opt.n_units <= h.n_units, (g.label, m)
        rel = retrieve(course10_ctx, gid, "ilp", objective="reliability")
        assert rel.status is Status.OPTIMAL and rel.valid and rel.reliability >= opt.reliability - 1e-12
    assert unreachable == ["whipped cream", "fried rice"]


def test_greek_salad_optimum_is_smaller_than_every_paper_tree(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    gid = foon.object_id[next(g for g in goals if g.label == "greek salad")]
    assert retrieve(course10_ctx, gid, "ilp").n_units == 25
    assert [retrieve(course10_ctx, gid, m).n_units for m in ("iddfs", "h1", "h2")] == [28, 35, 31]


def test_scipy_backend_agrees_on_every_course_goal(course10, course10_ctx):
    foon, _, goals, _, _ = course10
    for g in goals:
        gid = foon.object_id[g]
        a = retrieve(course10_ctx, gid, "ilp")
        b = retrieve(course10_ctx, gid, "ilp", backend="scipy")
        assert a.status == b.status and a.n_units == b.n_units, g.label


def test_ilp_is_registered():
    assert "ilp" in RETRIEVERS
