"""One deadline for a whole query: model building, bounds, the LP and every MIP solve.

:class:`Limits` is the value a user gives (made at the edge: the command line or an API
call); :meth:`Limits.start` turns it into a :class:`Deadline` when a query begins, and the
deadline is passed down to every step, which asks it how long it may take.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

#: Relative MIP gap the solver must close before it says optimal (HiGHS's default is 1e-4).
DEFAULT_MIP_GAP = 1e-6
#: The shortest time a solver call is given (solvers refuse a limit of zero).
MIN_SECONDS = 1e-3
#: A solver is given the time left less this share of it, at most :data:`SOLVER_MARGIN` seconds.
SOLVER_SHARE, SOLVER_MARGIN = 0.3, 0.6


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


@dataclass(frozen=True)
class Limits:
    """A time limit in seconds (``None``: none) and a relative MIP gap (``None``: the default).

    >>> Limits(2.0).start().remaining() <= 2.0
    True
    >>> Limits(-1)
    Traceback (most recent call last):
    ...
    ValueError: the time limit must be a positive number of seconds, got -1
    """

    time_limit: float | None = None
    mip_gap: float | None = None

    def __post_init__(self) -> None:
        t, g = self.time_limit, self.mip_gap
        if t is not None and not (_number(t) and math.isfinite(t) and t > 0):
            raise ValueError(f"the time limit must be a positive number of seconds, got {t!r}")
        if g is not None and not (_number(g) and math.isfinite(g) and 0 <= g < 1):
            raise ValueError(f"the MIP gap must be a number in [0, 1), got {g!r}")

    @property
    def gap(self) -> float:
        return DEFAULT_MIP_GAP if self.mip_gap is None else float(self.mip_gap)

    def start(self) -> "Deadline":
        return Deadline(self.time_limit, self.gap)


class Deadline:
    """The end of a running query's time budget (``None``: no end)."""

    __slots__ = ("end", "mip_gap", "started")

    def __init__(self, seconds: float | None = None, mip_gap: float = DEFAULT_MIP_GAP):
        self.started = time.perf_counter()
        self.end = None if seconds is None else self.started + float(seconds)
        self.mip_gap = mip_gap

    def remaining(self) -> float | None:
        """Seconds left (at least :data:`MIN_SECONDS`), or ``None`` without a limit."""
        return None if self.end is None else max(self.end - time.perf_counter(), MIN_SECONDS)

    def for_solver(self) -> float | None:
        """The time limit to give a solver: what is left, less a margin for the solver's own
        overrun (HiGHS checks its clock between steps: measured 0.1-1.7 s past its limit on
        the uniform 1e4-unit synthetic FOON), so that the query keeps its limit. A solver
        that may overrun more is run where it can be ended at :attr:`end` (:mod:`.highs`).

        >>> d = Deadline(10.0)
        >>> 9.3 < d.for_solver() <= 9.4
        True
        """
        left = self.remaining()
        if left is None:
            return None
        return max(left - min(SOLVER_MARGIN, SOLVER_SHARE * left), MIN_SECONDS)

    def share(self, parts: int = 1, keep: float = 0.0) -> Limits:
        """The limits of the next of ``parts`` sub-queries that split the time left, less
        ``keep`` seconds saved for what comes after them. A query made of several (a meal's
        separate dishes, then its joint model) stays within one limit this way.

        >>> d = Deadline(10.0)
        >>> 3.9 < d.share(2, keep=2.0).time_limit <= 4.0
        True
        >>> Deadline().share(3).time_limit is None
        True
        """
        left = self.remaining()
        if left is None:
            return Limits(None, self.mip_gap)
        return Limits(max((left - keep) / max(parts, 1), MIN_SECONDS), self.mip_gap)

    def expired(self) -> bool:
        return self.end is not None and time.perf_counter() >= self.end

    def elapsed(self) -> float:
        return time.perf_counter() - self.started

    def __repr__(self) -> str:
        left = self.remaining()
        return f"<Deadline: {'no limit' if left is None else f'{left:.3g} s left'}>"
