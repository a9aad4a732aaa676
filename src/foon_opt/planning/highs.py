"""HiGHS through its own Python API: the MIP as sparse arrays (no cvxpy, no compile step).

Small models, and every model without a time limit, are solved in this process. With a
deadline, a model of more than :data:`ISOLATE_NNZ` nonzeros is solved in a child process
(:mod:`.highs_worker`) that is ended at the deadline, because HiGHS checks its clock only
between steps and a step of a large model is long: on the uniform 1e4-unit synthetic FOON
(82,870 rows, 180,862 nonzeros) HiGHS ran 1.7 s past its own ``time_limit`` in the root
node's cut rounds, and its interrupt callbacks are called no more often than it checks the
clock (3 calls in 5 s), so neither can stop it on time. The child streams every better bound
and every improving incumbent, so a query ended at its deadline still has the best tree and
bound HiGHS had found. Starting the child costs 0.3-0.4 s (Python, numpy, highspy): when
less than :data:`START_SECONDS` are left, HiGHS is not started and the caller keeps the tree
and bound it has.
"""
from __future__ import annotations

import json
import struct
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from .answers import Answer, Outcome, last_line, quiet_output, version
from .highs_worker import END_OPTION, build, result
from .limits import Deadline

__all__ = ["solve_highs", "ISOLATE_NNZ", "START_SECONDS", "END_MARGIN"]

#: Models above this many nonzeros run in a child process when the query has a time limit.
ISOLATE_NNZ = 20_000
#: Seconds needed to start the child (measured 0.3-0.4 s on a loaded 2-core machine).
START_SECONDS = 0.5
#: The child is ended this long before the deadline, for decoding and validating the tree.
END_MARGIN = 0.05
WORKER = Path(__file__).with_name("highs_worker.py")
NAME = "HiGHS"


def _arrays(A, b, c, lb, ub, integer) -> dict:
    csc = A.tocsc()
    csc.sort_indices()
    return {"shape": np.array(csc.shape), "start": csc.indptr, "index": csc.indices, "value": csc.data,
            "b": np.asarray(b, dtype=float), "c": np.asarray(c, dtype=float), "lb": np.asarray(lb, dtype=float),
            "ub": np.asarray(ub, dtype=float), "integer": np.asarray(integer).astype(np.int32)}


def _answer(kind: str, text: str, bound, x, **common) -> Answer:
    if kind == "optimal":
        return Answer(Outcome.OPTIMAL, x, bound, **common)
    if kind == "infeasible":
        return Answer(Outcome.INFEASIBLE, **common, message="HiGHS: infeasible")
    if kind == "limit":
        return Answer(Outcome.LIMIT, x, bound, **common, message=f"HiGHS: {text.lower()}")
    return Answer(Outcome.ERROR, **common, message=f"HiGHS returned status {text!r}")


def solve_highs(A, b, c, lb, ub, integer, deadline: Deadline, *, isolate: bool | None = None) -> Answer:
    """``min c @ z  s.t.  A z <= b, lb <= z <= ub, z[integer] integral`` by HiGHS (highspy).

    ``isolate``: solve in a child process ended at the deadline (default: with a deadline,
    for models of more than :data:`ISOLATE_NNZ` nonzeros).

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> A = sp.csr_matrix([[-1.0, -1.0]])            # z0 + z1 >= 1
    >>> ans = solve_highs(A, np.array([-1.0]), np.array([2.0, 1.0]), np.zeros(2), np.ones(2),
    ...                   np.array([True, True]), Deadline())
    >>> ans.outcome.value, (ans.x > 0.5).tolist(), ans.bound
    ('optimal', [False, True], 1.0)
    """
    arrays = _arrays(A, b, c, lb, ub, integer)
    options = {"mip_rel_gap": float(deadline.mip_gap)}
    if isolate is None:
        isolate = deadline.end is not None and A.nnz > ISOLATE_NNZ
    return _in_child(arrays, options, deadline) if isolate else _here(arrays, options, deadline)


def _here(arrays: dict, options: dict, deadline: Deadline) -> Answer:
    t0 = time.perf_counter()
    ver = version("highspy")
    left = deadline.for_solver()
    if left is not None:
        options["time_limit"] = left
    captured: list[str] = []
    try:
        with quiet_output() as captured:
            h = build(arrays, options)
            t_model = time.perf_counter() - t0
            h.run()
            kind, text, bound, x = result(h)
    except (ImportError, ValueError, RuntimeError, ArithmeticError) as e:
        return Answer(Outcome.ERROR, solver=NAME, version=ver, seconds=time.perf_counter() - t0,
                      message=f"HiGHS failed: {e}{last_line(captured)}")
    ans = _answer(kind, text, bound, x, solver=NAME, version=ver, seconds=time.perf_counter() - t0 - t_model,
                  compile_seconds=t_model)
    if ans.outcome is Outcome.ERROR:
        ans.message += last_line(captured)
    return ans


class _Stream:
    """What the child has reported so far (read by a thread while the caller waits)."""

    def __init__(self, pipe, n: int):
        self.pipe, self.n = pipe, n
        self.bound: float | None = None
        self.x: np.ndarray | None = None
        self.end: tuple | None = None
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _exactly(self, k: int) -> bytes | None:
        data = b""
        while len(data) < k:
            more = self.pipe.read(k - len(data))
            if not more:
                return None
            data += more
        return data

    def _read(self) -> None:
        while (head := self._exactly(5)) is not None:
            tag, size = head[:1], struct.unpack("<I", head[1:])[0]
            payload = self._exactly(size)
            if payload is None:
                return
            if tag == b"B":
                self.bound = struct.unpack("<d", payload)[0]
            elif tag == b"X" and size == 8 * (self.n + 1):
                self.x = np.frombuffer(payload[8:], dtype=np.float64).copy()
            elif tag == b"E":
                k = struct.unpack("<I", payload[:4])[0]
                info = json.loads(payload[4:4 + k].decode())
                rest = payload[4 + k:]
                x = np.frombuffer(rest, dtype=np.float64).copy() if len(rest) == 8 * self.n else None
                self.end = (info["kind"], info["status"], info["bound"], x)


def _in_child(arrays: dict, options: dict, deadline: Deadline) -> Answer:
    t0 = time.perf_counter()
    ver = version("highspy")
    common = dict(solver=NAME, version=ver)
    left = deadline.remaining()
    if left is not None and left < START_SECONDS + END_MARGIN:
        return Answer(Outcome.LIMIT, **common, message=f"{left:.2g} s left is too little to start HiGHS "
                                                        f"(its process needs about {START_SECONDS:g} s)")
    solver_s = deadline.for_solver()
    with tempfile.TemporaryDirectory(prefix="foon-opt-highs-") as tmp:
        model, opts, err = Path(tmp, "model.npz"), Path(tmp, "options.json"), Path(tmp, "stderr.txt")
        np.savez(model, **arrays)
        common["compile_seconds"] = time.perf_counter() - t0
        if solver_s is not None:
            # HiGHS's own limit ends at this (wall-clock) moment; the child sets it once it is ready
            options[END_OPTION] = time.time() + solver_s - (time.perf_counter() - t0)
        opts.write_text(json.dumps(options), encoding="utf-8")
        with open(err, "wb") as err_file:
            try:
                proc = subprocess.Popen([sys.executable, str(WORKER), str(model), str(opts)],
                                        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=err_file)
            except OSError as e:
                return Answer(Outcome.ERROR, **common, seconds=time.perf_counter() - t0,
                              message=f"HiGHS could not be started in a child process: {e}")
            stream = _Stream(proc.stdout, int(arrays["shape"][1]))
            ended = False
            try:
                wait = None if deadline.end is None else max(deadline.end - END_MARGIN - time.perf_counter(), 0.0)
                proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                ended = True
            stream.thread.join(timeout=1.0)
            proc.stdout.close()
        common["seconds"] = time.perf_counter() - t0 - common["compile_seconds"]
        if stream.end is not None:
            return _answer(*stream.end, **common)
        if ended:
            return Answer(Outcome.LIMIT, stream.x, stream.bound, **common,
                          message="HiGHS was stopped at the deadline (it checks its own time limit too rarely)")
        tail = last_line([err.read_text(encoding="utf-8", errors="replace")])
        return Answer(Outcome.ERROR, **common, message=f"HiGHS's process ended with exit status {proc.returncode}"
                                                       f"{tail}")
