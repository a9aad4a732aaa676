"""When a bound proves a tree optimal: one tolerance, one integrality test, one gap."""
from __future__ import annotations

import math

import numpy as np

#: Relative tolerance when a tree's cost is compared with a (float) lower bound.
PROOF_TOL = 1e-6

#: The proof of a tree the MIP solver itself closed (the other proofs name their bound the same
#: way: "proved by LP bound", "proved by hitting set"; a bare "solver" beside them read as no proof).
SOLVER_PROOF = "proved by the MIP solver"


def is_integral(costs) -> bool:
    """Every cost is a whole number, so an optimum is at least the ceiling of any bound.

    >>> is_integral([1.0, 2.0]), is_integral([0.5])
    (True, False)
    """
    c = np.asarray(costs, dtype=float)
    return bool(np.all(np.abs(c - np.round(c)) < 1e-9))


def closes(value: float, bound: float | None, integral: bool) -> bool:
    """Does the proved lower bound ``bound`` meet a tree of cost ``value``?

    >>> closes(3.0, 2.4, True), closes(3.0, 2.4, False), closes(3.0, None, True)
    (True, False, False)
    """
    if bound is None:
        return False
    if integral:
        bound = math.ceil(bound - PROOF_TOL * max(1.0, abs(bound)))
    return value <= bound + PROOF_TOL * max(1.0, abs(bound))


def gap(value: float | None, bound: float | None) -> float | None:
    """``(value - bound) / |value|``, at least 0; ``None`` when either is unknown.

    >>> gap(4.0, 3.0), gap(4.0, None)
    (0.25, None)
    """
    if value is None or bound is None:
        return None
    g = max(0.0, (value - bound) / max(abs(value), 1e-9))
    return 0.0 if g < PROOF_TOL * 10 else g


def primary_cap(value: float, costs) -> float:
    """The cap on the primary cost in a lexicographic second stage: every tree as cheap as the
    optimum ``value`` meets it and no dearer one does (``+ 0.5`` for whole ``costs``, else
    the proof tolerance).

    >>> primary_cap(3.0, [1.0, 2.0]), primary_cap(3.0, [0.5]) > 3.0
    (3.5, True)
    """
    return value + (0.5 if is_integral(costs) else PROOF_TOL * max(1.0, abs(value)))


def whole_cost_cap(upper: float, offset: float, mip_gap: float) -> tuple[float, float]:
    """For whole costs and a known plan of cost ``upper`` (``offset`` of it outside the MIP):
    the cap on the MIP's cost and the relative gap that still proves. Every plan at most as
    dear meets the cap ``left + 0.5``, so every incumbent does too, and a gap below
    ``1 / (left + 0.5)`` leaves less than 1 between an incumbent and the bound.

    >>> whole_cost_cap(10.0, 2.0, 1e-4)
    (8.5, 0.11752941176470588)
    """
    left = max(upper - offset, 1.0)
    return left + 0.5, max(mip_gap, 0.999 / (left + 0.5))
