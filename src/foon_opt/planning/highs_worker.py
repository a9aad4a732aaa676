"""HiGHS on one MIP given as arrays, through highspy alone: in this process, or as a child.

Used two ways by :mod:`.highs`: :func:`build` and :func:`result` in the calling process, and
as a script (``python highs_worker.py MODEL.npz OPTIONS.json``) in a child process that the
caller ends at the query's deadline. The script imports numpy and highspy only (not
foon_opt: it starts in 0.3-0.4 s) and reports on its stdout, in frames of one tag byte, a
4-byte length and a payload:

``B``  a proved lower bound (8-byte float), whenever HiGHS reports a better one;
``X``  an improving incumbent: its objective, then the point (8-byte floats);
``E``  the end: a JSON object (``kind``, ``status``, ``bound``), then the point, if any.

HiGHS's own output goes to stderr, which the caller keeps in a file for its messages.
"""
from __future__ import annotations

import json
import math
import os
import struct
import sys
import time

import numpy as np

#: HiGHS model statuses, by what they establish (anything else is a failure).
OPTIMAL, INFEASIBLE, LIMITS = "Optimal", "Infeasible", ("Time limit reached", "Interrupted by user")
#: Not a HiGHS option: the wall-clock moment (``time.time()``) HiGHS's time limit ends at.
END_OPTION = "end_epoch"


def build(arrays: dict, options: dict):
    """A ``highspy.Highs`` holding ``min c z  s.t.  A z <= b, lb <= z <= ub, z[int] integral``.

    ``arrays`` holds ``c, lb, ub, b, integer`` and the column-wise matrix ``start, index,
    value`` with ``shape`` (rows, columns); ``options`` are HiGHS options (``output_flag`` is
    always off). Raises ``ValueError`` when HiGHS refuses the model.
    """
    import highspy

    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    m, n = (int(v) for v in arrays["shape"])
    inf = highspy.kHighsInf
    lb = np.where(np.isfinite(arrays["lb"]), arrays["lb"], -inf).astype(np.float64)
    ub = np.where(np.isfinite(arrays["ub"]), arrays["ub"], inf).astype(np.float64)
    status = h.passModel(n, m, int(arrays["index"].size), 1, 1, 0.0,
                         np.asarray(arrays["c"], dtype=np.float64), lb, ub, np.full(m, -inf),
                         np.asarray(arrays["b"], dtype=np.float64), np.asarray(arrays["start"], dtype=np.int32),
                         np.asarray(arrays["index"], dtype=np.int32), np.asarray(arrays["value"], dtype=np.float64),
                         np.asarray(arrays["integer"], dtype=np.int32))
    if status == highspy.HighsStatus.kError:
        raise ValueError("HiGHS refused the model (passModel)")
    for key, value in options.items():
        h.setOptionValue(key, value)
    return h


def result(h) -> tuple[str, str, float | None, np.ndarray | None]:
    """(kind, HiGHS's status text, proved bound, point) after ``h.run()``.

    ``kind`` is ``optimal``, ``infeasible``, ``limit`` or ``error``; the point is HiGHS's
    incumbent when it holds a feasible one.
    """
    text = h.modelStatusToString(h.getModelStatus())
    info = h.getInfo()
    bound = float(info.mip_dual_bound) if math.isfinite(info.mip_dual_bound) else None
    x = np.asarray(h.getSolution().col_value, dtype=float) if info.primal_solution_status == 2 else None
    kind = ("optimal" if text == OPTIMAL and x is not None else "infeasible" if text == INFEASIBLE
            else "limit" if text in LIMITS else "error")
    return kind, text, bound, x


def _frame(out, tag: bytes, payload: bytes) -> None:
    out.write(tag + struct.pack("<I", len(payload)) + payload)


def main(model: str, options: str) -> int:
    out = os.fdopen(os.dup(1), "wb", buffering=0)
    os.dup2(2, 1)                        # HiGHS writes its banner on fd 1: not into the frames
    with np.load(model) as data:
        arrays = {k: data[k] for k in data.files}
    opts = json.loads(open(options, encoding="utf-8").read())
    end = opts.pop(END_OPTION, None)
    h = build(arrays, opts)
    if end is not None:                  # the limit counts from now: starting this process was not free
        h.setOptionValue("time_limit", max(end - time.time(), 1e-3))
    best = [-math.inf]

    def improving(e) -> None:
        x = np.asarray(e.data_out.mip_solution, dtype=np.float64)
        _frame(out, b"X", struct.pack("<d", float(e.data_out.objective_function_value)) + x.tobytes())

    def progress(e) -> None:
        bound = float(e.data_out.mip_dual_bound)
        if math.isfinite(bound) and bound > best[0]:
            best[0] = bound
            _frame(out, b"B", struct.pack("<d", bound))

    h.cbMipImprovingSolution += improving
    h.cbMipInterrupt += progress
    h.cbMipLogging += progress
    h.run()
    kind, text, bound, x = result(h)
    head = json.dumps({"kind": kind, "status": text, "bound": bound}).encode()
    _frame(out, b"E", struct.pack("<I", len(head)) + head + (b"" if x is None else x.tobytes()))
    out.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
