"""The paper's three algorithms: Fig. 5 exactly, determinism, and hand-made FOONs."""
from __future__ import annotations

import json

import pytest
from cases import CASES

from foon_opt import RETRIEVERS, Status, retrieve
from foon_opt.retrieval.unreachable import is_reachable

FIG5 = {  # goal: (IDDFS, Heuristic 1, Heuristic 2), the paper's Fig. 5
    "greek salad": (28, 35, 31), "ice": (1, 1, 1), "macaroni": (7, 7, 8),
    "sweet potato": (3, 3, 3), "whipped cream": (10, 10, 15),
}


def _goal(course10, label):
    foon, _, goals, _, _ = course10
    return foon.object_id[next(g for g in goals if g.label == label)]


def test_fig5_exactly(course10, course10_ctx):
    for label, sizes in FIG5.items():
        gid = _goal(course10, label)
        got = tuple(retrieve(course10_ctx, gid, m).n_units for m in ("iddfs", "h1", "h2"))
        assert got == sizes, label


def test_fig5_trees_equal_the_paper_programs_files(course10, course10_ctx):
    """Our trees are the same sets of units that the paper author's program wrote."""
    from conftest import need_shared

    from foon_opt.io.foonfile import read_parsed

    root = need_shared("peer-outputs", "sandeep24599+Task-Tree-Retrival-for-Robotic-cooking")
    names = {"iddfs": "IDDFS", "h1": "Heuristic1", "h2": "Heuristic2"}
    for label in FIG5:
        for method, name in names.items():
            res = retrieve(course10_ctx, _goal(course10, label), method)
            theirs = read_parsed(root / f"output_{name}_{label}.txt").units
            assert set(res.units) == set(theirs), (label, method)


def test_which_paper_trees_cannot_run(course10, course10_ctx):
    verdicts = {}
    for label in FIG5:
        for m in ("iddfs", "h1", "h2"):
            r = retrieve(course10_ctx, _goal(course10, label), m)
            verdicts[label, m] = (r.validity["course"].valid, r.validity["strict"].valid)
            # a heuristic never claims optimality, and its tree that cannot run is never "feasible"
            assert r.status is (Status.FEASIBLE if r.validity["course"].valid else Status.CANNOT_RUN)
    # whipped cream: every tree uses 'pour and blend', which waits on its own output
    assert all(verdicts["whipped cream", m] == (False, False) for m in ("iddfs", "h1", "h2"))
    # Heuristic 1's macaroni tree has a cycle (pot states wait on each other)
    assert verdicts["macaroni", "h1"] == (False, False)
    # greek salad runs only under the course utensil convention
    assert all(verdicts["greek salad", m] == (True, False) for m in ("iddfs", "h1", "h2"))
    assert verdicts["macaroni", "iddfs"] == verdicts["macaroni", "h2"] == (True, True)


def test_whipped_cream_and_fried_rice_are_unreachable(course10, course10_ctx):
    for label in ("whipped cream", "fried rice"):
        gid = _goal(course10, label)
        assert not is_reachable(course10_ctx, gid)
        assert not is_reachable(course10_ctx.with_semantics("strict"), gid)
        res = retrieve(course10_ctx, gid, "iddfs-full")
        assert res.status is Status.UNREACHABLE and "proved: no task tree exists" in res.message


def test_h2_plain_input_count_option(course10, course10_ctx):
    gid = _goal(course10, "greek salad")
    paper = retrieve(course10_ctx, gid, "h2")
    plain = retrieve(course10_ctx, gid, "h2", count="inputs")
    assert paper.n_units == 31 and plain.n_units != paper.n_units
    with pytest.raises(ValueError):
        retrieve(course10_ctx, gid, "h2", count="bogus")


def test_iddfs_reports_depth_and_nodes(course10, course10_ctx):
    res = retrieve(course10_ctx, _goal(course10, "macaroni"), "iddfs")
    assert res.stats["depth"] >= 1 and res.stats["expanded"] > 0
    full = retrieve(course10_ctx, _goal(course10, "macaroni"), "iddfs-full")
    assert full.valid and full.stats["depth"] <= res.stats["depth"] and full.n_units == 5


def test_same_output_twice(course10, course10_ctx):
    def run():
        out = []
        for g in course10[2]:
            gid = course10[0].object_id[g]
            for m in RETRIEVERS:
                d = retrieve(course10_ctx, gid, m).to_dict()
                d.pop("seconds"), d.pop("timings")
                out.append(d)
        return json.dumps(out)
    assert run() == run()


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.name)
@pytest.mark.parametrize("method", list(RETRIEVERS))
def test_hand_made_cases(case, method):
    ctx = case.context()
    res = retrieve(ctx, case.goal_id(ctx), method)
    if case.fewest_units is None:
        assert not res.valid
        if case.name == "unreachable":
            assert res.status is Status.UNREACHABLE and [b.label for b in res.blockers] == ["a"]
    elif res.status.has_tree and res.valid:
        assert res.n_units >= case.fewest_units
    if case.name == "in_kitchen":
        assert res.status.has_tree and res.n_units == 0 and res.valid


def test_two_producers_rules_disagree():
    case = next(c for c in CASES if c.name == "two_producers")
    ctx = case.context()
    gid = case.goal_id(ctx)
    h1, h2, dfs = (retrieve(ctx, gid, m) for m in ("h1", "h2", "iddfs"))
    assert [u.motion for u in h1.units] == ["cut", "blend"]        # highest rate: blend (0.9) over whisk (0.2)
    assert [u.motion for u in h2.units] == ["cut", "blend"]        # fewest inputs: blend (1) over whisk (3)
    assert [u.motion for u in dfs.units] == ["whisk"]              # first producer in FOON order
    assert h1.reliability == pytest.approx(0.81) and dfs.reliability == pytest.approx(0.2)


def test_paper_iddfs_accepts_cyclic_support_and_the_validator_catches_it():
    case = next(c for c in CASES if c.name == "cycle")
    ctx = case.context()
    res = retrieve(ctx, case.goal_id(ctx), "iddfs")
    # The visited mark makes q look solved while it waits on p, which waits on q.
    assert res.status is Status.CANNOT_RUN and res.n_units == 3 and not res.valid
    assert res.validity["strict"].problems[0].kind == "cycle"
    assert retrieve(ctx, case.goal_id(ctx), "iddfs-full").status is Status.UNREACHABLE
    self_loop = next(c for c in CASES if c.name == "self_loop")
    ctx = self_loop.context()
    res = retrieve(ctx, self_loop.goal_id(ctx), "h1")
    assert res.status is Status.CANNOT_RUN and not res.valid
    assert res.validity["strict"].problems[0].kind == "needs_own_output"


def test_a_tree_that_cannot_run_says_what_to_do(course10, course10_ctx):
    r = retrieve(course10_ctx, _goal(course10, "macaroni"), "h1")
    assert r.status is Status.CANNOT_RUN
    assert r.message.endswith("the tree cannot run under course (the validator says why): --method ilp "
                              "finds one that runs, or proves that none exists")
    ok = retrieve(course10_ctx, _goal(course10, "macaroni"), "h2")
    assert ok.status is Status.FEASIBLE and "cannot run" not in ok.message
