"""The one gateway to the solvers: every MIP and LP of foon_opt is solved here.

``solve_mip`` gives the matrices to one of three MIP backends and maps each one's own status
once, here, to an :class:`~.answers.Outcome`:

``highs`` (the default)
    HiGHS through its own Python API, the matrices passed as sparse arrays (:mod:`.highs`);
    with a time limit, a large model runs in a child process that is ended at the deadline.
``scipy``
    ``scipy.optimize.milp``: scipy's own build of HiGHS, another build on the same matrices;
``cvxpy``
    HiGHS through cvxpy (the modelling layer of the project's design), kept as a MIP path.

Why ``highs`` is the default (measured, experiments/results/limits.md): cvxpy's import costs
1.0-1.9 s and its compile 1.1-1.4 microseconds per nonzero (0.2 s on the uniform 1e4-unit
model) before HiGHS starts, and neither can be bounded by a time limit, while highspy starts
at once; and a HiGHS run inside cvxpy cannot be stopped when HiGHS overruns its own limit
(1.7 s on that model), while the child process of :mod:`.highs` is ended at the deadline
with the best bound and incumbent HiGHS had streamed.

A backend that fails (raises, or answers with a status that is neither a solution, an
infeasibility proof nor a limit) is an ``ERROR``, and ``solve_mip`` then tries the others
before it reports one; an infeasibility claim counts only when the other build (scipy for
HiGHS, HiGHS for scipy) agrees. Solver output never reaches the user's stdout or stderr
(:func:`~.answers.quiet_output`). The MIP is never warm-started: HiGHS 1.16 given a MIP start
through cvxpy's cache mapped it into presolve's space, proved the optimum there and then
returned the original, worse start as "optimal" (course-2021-10, grilled cheese sandwich).
"""
from __future__ import annotations

import sys
import time
import warnings

import numpy as np
import scipy.sparse as sp

from .answers import Answer, Outcome, last_line, quiet_output, version
from .highs import solve_highs
from .limits import Deadline

__all__ = ["Outcome", "Answer", "solve_mip", "solve_lp", "quiet_output", "version", "BACKENDS"]


# -- MIP backends --------------------------------------------------------------------------------

def _cvxpy(A, b, c, lb, ub, integer, deadline: Deadline) -> Answer:
    """HiGHS through cvxpy: one variable vector, one sparse block of rows."""
    t0 = time.perf_counter()
    name, ver = "HiGHS via cvxpy", f"{version('highspy')} (cvxpy {version('cvxpy')})"
    try:
        import cvxpy as cp
    except ImportError as e:  # pragma: no cover - a dependency
        return Answer(Outcome.ERROR, solver=name, version=ver, message=f"cvxpy cannot be imported: {e}")
    kw = {"boolean": (np.flatnonzero(integer),)} if integer.any() else {}
    z = cp.Variable(A.shape[1], bounds=[lb, ub], **kw)
    prob = cp.Problem(cp.Minimize(c @ z), [A @ z <= b])
    opts = {"mip_rel_gap": deadline.mip_gap}
    captured: list[str] = []
    try:
        prob.get_problem_data(cp.HIGHS)          # compile now, to time it apart from the solve
        t_comp = time.perf_counter() - t0
        left = deadline.for_solver()
        if left is not None:
            opts["time_limit"] = left
        t1 = time.perf_counter()
        with quiet_output() as captured, warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)   # "may be inaccurate" on a time limit
            prob.solve(solver=cp.HIGHS, verbose=False, **opts)
    except (cp.error.SolverError, ValueError, ArithmeticError) as e:
        return Answer(Outcome.ERROR, solver=name, version=ver, seconds=time.perf_counter() - t0,
                      message=f"HiGHS failed: {e}{last_line(captured)}")
    seconds = time.perf_counter() - t1
    info = prob.solver_stats.extra_stats if prob.solver_stats is not None else None
    bound = getattr(info, "mip_dual_bound", None)
    bound = float(bound) if bound is not None and np.isfinite(bound) else None
    # On a time limit cvxpy says user_limit even when HiGHS holds no incumbent (values zeros).
    has_x = z.value is not None and (info is None or getattr(info, "primal_solution_status", 2) == 2)
    x = np.asarray(z.value, dtype=float) if has_x else None
    common = dict(solver=name, version=ver, seconds=seconds, compile_seconds=t_comp)
    if prob.status == cp.OPTIMAL and x is not None:
        return Answer(Outcome.OPTIMAL, x, bound, **common)
    if prob.status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
        return Answer(Outcome.INFEASIBLE, **common, message="HiGHS: infeasible")
    if prob.status == cp.USER_LIMIT:
        return Answer(Outcome.LIMIT, x, bound, **common, message="HiGHS: time limit")
    return Answer(Outcome.ERROR, **common, message=f"HiGHS returned status {prob.status}{last_line(captured)}")


def _scipy(A, b, c, lb, ub, integer, deadline: Deadline) -> Answer:
    """``scipy.optimize.milp`` (scipy's own build of HiGHS) on the same matrices."""
    from scipy.optimize import Bounds, LinearConstraint, milp

    name, ver = "scipy.optimize.milp", version("scipy")
    opts = {"mip_rel_gap": deadline.mip_gap, "disp": False}
    left = deadline.for_solver()
    if left is not None:
        opts["time_limit"] = left
    t0 = time.perf_counter()
    captured: list[str] = []
    try:
        with quiet_output() as captured:
            res = milp(c, integrality=integer.astype(int), bounds=Bounds(lb, ub),
                       constraints=LinearConstraint(A, -np.inf, b), options=opts)
    except (ValueError, ArithmeticError, RuntimeError) as e:
        return Answer(Outcome.ERROR, solver=name, version=ver, seconds=time.perf_counter() - t0,
                      message=f"scipy.optimize.milp failed: {e}{last_line(captured)}")
    common = dict(solver=name, version=ver, seconds=time.perf_counter() - t0)
    bound = getattr(res, "mip_dual_bound", None)
    bound = float(bound) if bound is not None and np.isfinite(bound) else None
    x = None if res.x is None else np.asarray(res.x, dtype=float)
    if res.status == 0 and x is not None:
        return Answer(Outcome.OPTIMAL, x, bound, **common)
    if res.status == 2:
        return Answer(Outcome.INFEASIBLE, **common, message=f"scipy: {res.message}")
    if res.status == 1:
        return Answer(Outcome.LIMIT, x, bound, **common, message=f"scipy: {res.message}")
    return Answer(Outcome.ERROR, **common, message=f"scipy.optimize.milp: {res.message}{last_line(captured)}")


#: The MIP backends, by name; ``solve_mip`` tries the one asked for, then the others in this order.
BACKENDS = {"highs": solve_highs, "scipy": _scipy, "cvxpy": _cvxpy}
#: Which build of HiGHS each backend runs (an infeasibility claim is confirmed by another build).
BUILDS = {"highs": "highspy", "cvxpy": "highspy", "scipy": "scipy"}
#: Seconds ``import cvxpy`` takes here (measured: 1.0-1.9 s, most of it scipy.stats).
CVXPY_IMPORT_SECONDS = 1.5
#: Seconds cvxpy's compile takes per nonzero of the matrix (measured 1.1-1.4 microseconds).
CVXPY_SECONDS_PER_NNZ = 2e-6


def _cvxpy_fits(A, deadline: Deadline) -> str:
    """Empty when cvxpy can load and compile the model in half the time left; else why not."""
    left = deadline.remaining()
    if left is None:
        return ""
    need = (0.0 if "cvxpy" in sys.modules else CVXPY_IMPORT_SECONDS) + CVXPY_SECONDS_PER_NNZ * A.nnz
    if need <= 0.5 * left:
        return ""
    return f"{left:.2g} s left is too little to load cvxpy and compile the model (about {need:.2g} s)"


def solve_mip(A: sp.csr_matrix, b: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray,
              integer: np.ndarray, deadline: Deadline, backend: str = "highs", *,
              mip_gap: float | None = None) -> Answer:
    """``min c @ z  s.t.  A z <= b, lb <= z <= ub, z[integer] integral``.

    A backend that fails is followed by the next one on the same matrices; only when all
    fail is the answer an ``ERROR``, whose message names every solver, its version and what
    it said. An ``INFEASIBLE`` is confirmed by a backend of another build (:data:`BUILDS`): a
    proof only when both say so, the other's answer when it finds a point, an ``ERROR`` when it
    cannot tell. cvxpy is left out when its import and compile would not fit the time left.
    ``mip_gap`` replaces the deadline's relative gap for this call (same end).
    """
    if mip_gap is not None:
        same_end = Deadline(None, float(mip_gap))
        same_end.started, same_end.end = deadline.started, deadline.end
        deadline = same_end
    if backend not in BACKENDS:
        raise ValueError(f"unknown MIP backend {backend!r}; choose from {', '.join(BACKENDS)}")
    notes: list[str] = []
    tried: list[str] = []
    spent = compile_s = 0.0
    order = [backend] + [k for k in BACKENDS if k != backend]
    too_little = _cvxpy_fits(A, deadline) if "cvxpy" in order else ""
    if too_little:
        # cvxpy's import and compile cannot be stopped: HiGHS's own API starts at once
        order = [k for k in order if k != "cvxpy"]
        if backend == "cvxpy":
            notes.append(f"{too_little}, so HiGHS directly")
    for i, name in enumerate(order):
        ans = BACKENDS[name](A, b, c, lb, ub, integer, deadline)
        spent += ans.seconds
        compile_s += ans.compile_seconds
        tried.append(f"{ans.solver} {ans.version}")
        confirm = next((k for k in order[i + 1:] if BUILDS[k] != BUILDS[name]), None)
        if ans.outcome is Outcome.INFEASIBLE and confirm is not None:
            # An infeasibility claim is confirmed by the other build before it counts as a proof:
            # HiGHS 1.16 through cvxpy called a feasible model with budget rows infeasible
            # (course-2021-10 macaroni, reliability >= 0.5 and a human-cost cap of 3.5).
            other = BACKENDS[confirm](A, b, c, lb, ub, integer, deadline)
            spent += other.seconds
            tried.append(f"{other.solver} {other.version}")
            if other.outcome is Outcome.INFEASIBLE:
                ans.message = f"infeasible, confirmed by {tried[-1]}"
            elif other.outcome is Outcome.ERROR:
                ans = Answer(Outcome.ERROR, solver=ans.solver, version=ans.version,
                             message=f"{tried[-2]} said infeasible and {tried[-1]} could not confirm it: "
                                     f"{other.message}")
            else:
                other.message = "; ".join(filter(None, [f"{tried[-2]} said infeasible; {tried[-1]} did not "
                                                        "agree and its answer is used", other.message]))
                ans = other
            ans.seconds, ans.compile_seconds = spent, compile_s
            return ans
        if ans.outcome is not Outcome.ERROR:
            if len(tried) > 1:
                notes.append(f"solved by {tried[-1]}")
            ans.message = "; ".join(notes + ([ans.message] if ans.message else []))
            ans.seconds, ans.compile_seconds = spent, compile_s
            return ans
        notes.append(f"{tried[-1]} failed: {ans.message}")
        if deadline.expired():
            break
    return Answer(Outcome.ERROR, solver=" and ".join(t.split(" ")[0] for t in tried), seconds=spent,
                  compile_seconds=compile_s, message="; ".join(notes))


def solve_lp(A: sp.csr_matrix, b: np.ndarray, c: np.ndarray, lb: np.ndarray, ub: np.ndarray,
             deadline: Deadline) -> Answer:
    """The LP ``min c @ z  s.t.  A z <= b, lb <= z <= ub`` by Clarabel's own API.

    ``bound`` is the dual objective, a lower bound on the optimum by weak duality (up to
    Clarabel's tolerances, 1e-8); it is set only when Clarabel reports ``Solved``.
    """
    import clarabel

    t0 = time.perf_counter()
    name, ver = "Clarabel", version("clarabel")
    n = A.shape[1]
    eye = sp.identity(n, format="csr")
    up, lo = np.isfinite(ub), np.isfinite(lb)
    G = sp.vstack([A, eye[up], -eye[lo]]).tocsc()
    h = np.concatenate([b, ub[up], -lb[lo]])
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    left = deadline.for_solver()
    if left is not None:
        settings.time_limit = left
    try:
        with quiet_output():
            sol = clarabel.DefaultSolver(sp.csc_matrix((n, n)), np.asarray(c, dtype=float), G, h,
                                         [clarabel.NonnegativeConeT(G.shape[0])], settings).solve()
    except (ValueError, ArithmeticError, RuntimeError) as e:  # pragma: no cover - solver internals
        return Answer(Outcome.ERROR, solver=name, version=ver, seconds=time.perf_counter() - t0,
                      message=f"Clarabel failed: {e}")
    status = str(sol.status)
    common = dict(solver=name, version=ver, seconds=time.perf_counter() - t0)
    if status == "Solved":
        return Answer(Outcome.OPTIMAL, np.asarray(sol.x, dtype=float), float(sol.obj_val_dual), **common)
    if status == "PrimalInfeasible":
        return Answer(Outcome.INFEASIBLE, **common, message="Clarabel: infeasible")
    if status in ("MaxTime", "MaxIterations", "AlmostSolved"):
        return Answer(Outcome.LIMIT, **common, message=f"Clarabel: {status}")
    return Answer(Outcome.ERROR, **common, message=f"Clarabel: {status}")
