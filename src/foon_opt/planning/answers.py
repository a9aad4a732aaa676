"""What one solver call established (:class:`Outcome`, :class:`Answer`), and quiet solver output.

Shared by the gateway (:mod:`.solvers`) and its HiGHS backend (:mod:`.highs`). The C
libraries write to file descriptors 1 and 2 whatever their options say (HiGHS prints its
banner the first time it runs): :func:`quiet_output` captures those writes for the duration
of a call, so that solver output never reaches the user's stdout or stderr.
"""
from __future__ import annotations

import contextlib
import ctypes
import os
import sys
import tempfile
from dataclasses import dataclass
from enum import Enum
from functools import cache
from importlib import metadata

import numpy as np

__all__ = ["Outcome", "Answer", "version", "quiet_output", "last_line"]


class Outcome(str, Enum):
    """What a solver established."""

    OPTIMAL = "optimal"          # solved to its tolerances; ``x`` holds the solution
    INFEASIBLE = "infeasible"    # proved infeasible
    LIMIT = "limit"              # stopped at the time limit; ``x`` holds an incumbent, if any
    ERROR = "error"              # failed: nothing is known


@dataclass
class Answer:
    """One solver call: its outcome, a point, the proved bound, and who said so."""

    outcome: Outcome
    x: np.ndarray | None = None
    bound: float | None = None         # proved lower bound (MIP dual bound, LP dual objective)
    solver: str = ""
    version: str = ""
    seconds: float = 0.0
    compile_seconds: float = 0.0
    message: str = ""


@cache
def version(dist: str) -> str:
    """The installed version of a package (``"unknown"`` when it cannot be found).

    >>> version("no-such-package-here")
    'unknown'
    """
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "unknown"


def _c_fflush() -> None:
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # pragma: no cover - exotic platforms
        pass


@contextlib.contextmanager
def quiet_output():
    """Capture C-level writes to file descriptors 1 and 2 for the duration of a call.

    Yields a list that holds the captured text afterwards. Not thread-safe: file
    descriptors are process-wide.

    >>> with quiet_output() as captured:
    ...     _ = os.write(1, b"banner")
    >>> captured
    ['banner']
    """
    captured: list[str] = []
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, ValueError, OSError):
            pass
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:                  # no descriptor to protect
        yield captured
        return
    with tempfile.TemporaryFile() as sink:
        try:
            os.dup2(sink.fileno(), 1)
            os.dup2(sink.fileno(), 2)
            yield captured
        finally:
            _c_fflush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            sink.seek(0)
            captured.append(sink.read().decode("utf-8", "replace"))


def last_line(captured: list[str]) -> str:
    """The last non-empty line of captured solver output, as a note for an error message.

    >>> last_line(["Running HiGHS\\nPresolve failed\\n"])
    ' (solver output: Presolve failed)'
    """
    lines = [line.strip() for line in "".join(captured).splitlines() if line.strip()]
    return f" (solver output: {lines[-1][:200]})" if lines else ""
