"""The solver gateway: a failure is retried with the other backend, and when every backend
fails the status is solver_error, never a time limit, never unreachable, never optimal."""
from __future__ import annotations

import numpy as np
import pytest

from cases import CASES
from conftest import need_shared, run_cli
from foon_opt import Status, load, retrieve
from foon_opt.analysis import k_best, pareto
from foon_opt.planning import solvers
from foon_opt.planning.driver import Query
from foon_opt.planning.limits import Limits
from foon_opt.planning.solvers import Answer, Outcome

REGRESSION = ("regressions", "highs-presolve-empty")


def _fail(name: str):
    def backend(*args, **kwargs) -> Answer:
        return Answer(Outcome.ERROR, solver=name, version="test", message=f"{name} made to fail by the test")
    return backend


def _shared_case():
    cs = next(c for c in CASES if c.name == "two_producers")
    ctx = cs.context()
    return ctx, cs.goal_id(ctx)


def test_a_failing_backend_is_retried_with_the_other(monkeypatch):
    ctx, goal = _shared_case()
    for broken, other in (("highs", "scipy.optimize.milp"), ("scipy", "HiGHS")):
        monkeypatch.setitem(solvers.BACKENDS, broken, _fail(broken))
        sol = Query(ctx.problem(goal)).solve(np.ones(ctx.foon.n_units), use_bounds=False, backend=broken)
        assert sol.status is Status.OPTIMAL and sol.units and sol.solver == other
        assert f"{broken} made to fail" in sol.message
        monkeypatch.undo()


def test_every_backend_failing_is_a_solver_error_not_a_proof(monkeypatch):
    ctx, goal = _shared_case()
    for name in list(solvers.BACKENDS):
        monkeypatch.setitem(solvers.BACKENDS, name, _fail(name))
    sol = Query(ctx.problem(goal)).solve(np.ones(ctx.foon.n_units), use_bounds=False)
    assert sol.status is Status.SOLVER_ERROR and sol.units == [] and sol.proof == ""
    assert "highs made to fail" in sol.message and "scipy made to fail" in sol.message
    assert not sol.status.has_tree


def _regression():
    d = need_shared(*REGRESSION)
    ws = load(d, semantics="strict", warn=lambda m: None)
    goal = next(o for o in ws.foon.objects if o.label == "apple" and "l5x0" in o.states)
    return ws, ws.foon.object_id[goal]


def test_regression_highs_presolve_empty_gives_its_true_answer():
    """HiGHS 1.16 fails in presolve here; scipy solves the same matrices: one Pareto point,
    3 units, reliability 0.1575 (../shared/regressions/README.md)."""
    ws, goal = _regression()
    front = pareto(ws.context(), goal)
    assert [(r.status, r.n_units, round(r.reliability, 4)) for r in front] == [(Status.OPTIMAL, 3, 0.1575)]
    res = retrieve(ws.context(), goal, "ilp", objective="units-reliability")
    assert res.status is Status.OPTIMAL and res.n_units == 3 and round(res.reliability, 4) == 0.1575
    assert res.valid


def test_regression_with_every_solver_broken_says_solver_error(monkeypatch, capsys):
    ws, goal = _regression()
    for name in list(solvers.BACKENDS):
        monkeypatch.setitem(solvers.BACKENDS, name, _fail(name))
    # the first-achiever MIP needs a solver here (the hitting-set backend proves it by LM-cut alone)
    res = retrieve(ws.context(), goal, "ilp", objective="units-reliability", ilp_backend="milp")
    assert res.status is Status.SOLVER_ERROR and res.units == [] and "failed" in res.message
    front = pareto(ws.context(), goal)
    assert front[-1].status is Status.SOLVER_ERROR
    assert k_best(ws.context(), goal, 2, "units-reliability")[-1].status is not Status.TIME_LIMIT_NO_TREE
    rc, out, err = run_cli(capsys, "retrieve", "--data", need_shared(*REGRESSION), "--semantics", "strict",
                           "--goal", "apple", "--state", "l5x0", "--method", "ilp", "--ilp-backend", "milp",
                           "--objective", "units-reliability")
    assert rc == 5 and "status    solver_error" in out and "Traceback" not in err


def test_limits_refuse_nonsense():
    for bad in (0, -1, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="time limit"):
            Limits(bad)
    with pytest.raises(ValueError, match="MIP gap"):
        Limits(None, 1.5)


def test_an_infeasibility_claim_is_confirmed_by_the_other_backend(monkeypatch):
    ctx, goal = _shared_case()

    def says_infeasible(*args, **kwargs) -> Answer:
        return Answer(Outcome.INFEASIBLE, solver="HiGHS", version="test", message="made to say infeasible")

    monkeypatch.setitem(solvers.BACKENDS, "highs", says_infeasible)
    sol = Query(ctx.problem(goal)).solve(np.ones(ctx.foon.n_units), use_bounds=False)
    assert sol.status is Status.OPTIMAL and sol.units and "did not agree" in sol.message
    monkeypatch.setitem(solvers.BACKENDS, "scipy", _fail("scipy"))
    sol = Query(ctx.problem(goal)).solve(np.ones(ctx.foon.n_units), use_bounds=False)
    assert sol.status is Status.SOLVER_ERROR and "could not confirm" in sol.message
    monkeypatch.setitem(solvers.BACKENDS, "scipy", says_infeasible)
    sol = Query(ctx.problem(goal)).solve(np.ones(ctx.foon.n_units), use_bounds=False)
    assert sol.status is Status.UNREACHABLE          # both builds agree: the proof stands
