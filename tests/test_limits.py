"""Time limits that hold: HiGHS in a child process ended at the deadline, and an ILP command
that loads cvxpy only when a MIP must be solved through it.

No timed assertions here (speed is measured in experiments/bench_limits.py): the checks are
about what a query says when its solver is stopped, and that a stopped solver does stop.
"""
from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import scipy.sparse as sp

from conftest import need_shared
from foon_opt import Status
from foon_opt.planning import highs, solvers
from foon_opt.planning.driver import Query
from foon_opt.planning.limits import Deadline, Limits
from foon_opt.planning.problem import PlanningProblem
from foon_opt.planning.solvers import Outcome, solve_mip

# z0 + z1 >= 1, z1 + z2 >= 1, cost 2, 1, 2: the optimum takes z1 alone
A = sp.csr_matrix([[-1.0, -1.0, 0.0], [0.0, -1.0, -1.0]])
B, C = np.array([-1.0, -1.0]), np.array([2.0, 1.0, 2.0])
LB, UB, INT = np.zeros(3), np.ones(3), np.ones(3, dtype=bool)
TWO_ROUTES = dict(n=5, ins=[[0, 1, 2], [0], [3]], outs=[[4], [3], [4]], init=[0, 1, 2], goal=4)


def _worker(tmp_path, body: str):
    script = tmp_path / "worker.py"
    script.write_text(f"import sys, time\n{body}\n", encoding="utf-8")
    return script


def test_the_child_process_gives_the_same_answer_as_highs_in_this_process():
    here = highs.solve_highs(A, B, C, LB, UB, INT, Deadline(), isolate=False)
    child = highs.solve_highs(A, B, C, LB, UB, INT, Deadline(30.0), isolate=True)
    for ans in (here, child):
        assert ans.outcome is Outcome.OPTIMAL and ans.solver == "HiGHS"
        assert (ans.x > 0.5).tolist() == [False, True, False] and ans.bound == 1.0


def test_a_solver_that_does_not_stop_is_ended_at_the_deadline(tmp_path, monkeypatch):
    monkeypatch.setattr(highs, "WORKER", _worker(tmp_path, "time.sleep(120)"))
    t0 = time.perf_counter()
    ans = highs.solve_highs(A, B, C, LB, UB, INT, Deadline(1.0), isolate=True)
    assert time.perf_counter() - t0 < 60            # far less than the child's 120 s: it was ended
    assert ans.outcome is Outcome.LIMIT and ans.x is None and "stopped at the deadline" in ans.message


def test_too_little_time_to_start_highs_is_a_limit_not_a_failure():
    ans = highs.solve_highs(A, B, C, LB, UB, INT, Deadline(0.1), isolate=True)
    assert ans.outcome is Outcome.LIMIT and ans.x is None and "too little" in ans.message


def test_a_child_that_crashes_is_a_failure_retried_on_scipy(tmp_path, monkeypatch):
    monkeypatch.setattr(highs, "WORKER", _worker(tmp_path, "sys.stderr.write('boom\\n'); sys.exit(3)"))
    monkeypatch.setattr(highs, "ISOLATE_NNZ", 0)
    ans = solve_mip(A, B, C, LB, UB, INT, Deadline(30.0))
    assert ans.outcome is Outcome.OPTIMAL and ans.solver == "scipy.optimize.milp"
    assert "exit status 3" in ans.message and "boom" in ans.message


def test_a_query_whose_solver_is_ended_keeps_its_tree_and_bound(tmp_path, monkeypatch):
    monkeypatch.setattr(highs, "WORKER", _worker(tmp_path, "time.sleep(120)"))
    monkeypatch.setattr(highs, "ISOLATE_NNZ", 0)
    p = PlanningProblem.from_lists(5, TWO_ROUTES["ins"], TWO_ROUTES["outs"], TWO_ROUTES["init"], TWO_ROUTES["goal"])
    sol = Query(p, Limits(1.0)).solve(np.ones(3), use_bounds=False)
    assert sol.status is Status.TIME_LIMIT and sol.units == [0] and sol.proof == ""
    assert sol.best_bound is not None and sol.gap is not None


def test_cvxpy_stays_a_working_mip_path():
    ans = solve_mip(A, B, C, LB, UB, INT, Deadline(), backend="cvxpy")
    assert ans.outcome is Outcome.OPTIMAL and ans.solver == "HiGHS via cvxpy" and ans.bound == 1.0
    assert (ans.x > 0.5).tolist() == [False, True, False]


def test_cvxpy_is_skipped_when_its_compile_cannot_fit(monkeypatch):
    monkeypatch.setattr(solvers, "CVXPY_SECONDS_PER_NNZ", 1e3)     # as if the model were huge
    ans = solve_mip(A, B, C, LB, UB, INT, Deadline(5.0), backend="cvxpy")
    assert ans.outcome is Outcome.OPTIMAL and ans.solver == "HiGHS" and "too little to load cvxpy" in ans.message


def _imports_after(*argv: str) -> set[str]:
    code = ("import sys\nfrom foon_opt.cli import main\nrc = main(sys.argv[1:])\n"
            "print('loaded:', *(m for m in ('cvxpy', 'highspy', 'clarabel') if m in sys.modules), file=sys.stderr)\n"
            "sys.exit(rc)")
    done = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return set(done.stderr.strip().splitlines()[-1].split()[1:])


def test_retrieve_ilp_imports_no_cvxpy_for_a_goal_proved_by_landmarks():
    data = need_shared("foon", "course-2021-10")
    for extra in ([], ["--ilp-backend", "milp"]):
        loaded = _imports_after("retrieve", "--data", str(data), "--goal", "ice", "--method", "ilp", "-q", *extra)
        assert "cvxpy" not in loaded
    # a goal that needs the MIP: HiGHS's own API solves it, still without cvxpy
    loaded = _imports_after("retrieve", "--data", str(data), "--goal", "beef stroganoff", "--method", "ilp",
                            "--ilp-backend", "milp", "-q")
    assert "cvxpy" not in loaded and "highspy" in loaded
