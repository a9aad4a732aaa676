"""Robot success-rate profiles (``motion<TAB>rate`` lines, optional per-object overrides),
utensil lists and cost tables."""
from __future__ import annotations

import math
from pathlib import Path

from ..errors import ParseError
from ..profile import Profile
from .files import read_text, source_name

WHAT = "a success-rate profile: 'motion<TAB>rate' lines, optionally 'motion<TAB>object<TAB>rate'"


def _rate(text: str, path: str, no: int) -> float:
    try:
        r = float(text)
    except ValueError:
        raise ParseError(path, no, f"expected a success rate (a number in (0, 1]), got {text!r}") from None
    if not (0.0 < r <= 1.0) or math.isnan(r):
        raise ParseError(path, no, f"success rate {text} is outside (0, 1]; expected a probability > 0 and <= 1")
    return r


def _once(seen: dict, key, value: float, path: str, no: int, what: str, noun: str = "rates") -> None:
    """Record ``key -> value`` from line ``no``; a second line giving another value is an error
    naming both lines (the same value twice is harmless)."""
    if key in seen and seen[key][0] != value:
        first_value, first_line = seen[key]
        raise ParseError(path, no, f"{what} is given two {noun}: {first_value:g} on line {first_line} and "
                                   f"{value:g} on line {no}; keep one line for it")
    seen.setdefault(key, (value, no))


def read_profile(path: str | Path) -> Profile:
    """Read ``motion.txt``-style files; ``*<TAB>rate`` sets the rate of unlisted motions.

    A motion (``pour`` and ``pour*`` are one motion), a motion and object pair, or the ``*``
    default given two different rates is an error naming both lines.
    """
    p = source_name(path)
    rates: dict[str, tuple[float, int]] = {}
    overrides: dict[tuple[str, str], tuple[float, int]] = {}
    default: dict[str, tuple[float, int]] = {}
    for no, raw in enumerate(read_text(path, WHAT).split("\n"), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split("\t") if f.strip()]
        if len(fields) == 2:
            motion, rate = fields[0].lower().rstrip("*").strip(), _rate(fields[1], p, no)
            if motion == "":
                _once(default, "*", rate, p, no, "the default rate ('*')")
            else:
                _once(rates, motion, rate, p, no, f"motion {motion!r}")
        elif len(fields) == 3:
            key = (fields[0].lower().rstrip("*").strip(), fields[1].lower())
            _once(overrides, key, _rate(fields[2], p, no), p, no, f"motion {key[0]!r} with object {key[1]!r}")
        else:
            raise ParseError(p, no, f"expected 'motion<TAB>rate' or 'motion<TAB>object<TAB>rate', got {line[:50]!r}")
    if not rates and not default:
        raise ParseError(p, None, f"no rates found; expected {WHAT}")
    return Profile({m: r for m, (r, _) in rates.items()}, {k: r for k, (r, _) in overrides.items()},
                   default["*"][0] if default else None, p)


def read_utensils(path: str | Path) -> frozenset[str]:
    """One utensil label a line (``utensils.txt``)."""
    text = read_text(path, "a list of utensil labels, one a line")
    return frozenset(l.strip().lower() for l in text.split("\n") if l.strip() and not l.startswith("#"))


def read_costs(path: str | Path) -> dict[str, float]:
    """A cost table: ``name<TAB>cost`` lines (cost >= 0; a motion's cost, or an object's price
    for ``explain --prices``), ``*<TAB>cost`` as default; a name given two different costs is
    an error naming both lines."""
    p = source_name(path)
    out: dict[str, tuple[float, int]] = {}
    for no, raw in enumerate(read_text(path, "a cost table: 'motion<TAB>cost' lines").split("\n"), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split("\t") if f.strip()]
        if len(fields) != 2:
            raise ParseError(p, no, f"expected 'motion<TAB>cost', got {line[:50]!r}")
        try:
            cost = float(fields[1])
        except ValueError:
            raise ParseError(p, no, f"expected a cost (a number >= 0), got {fields[1]!r}") from None
        if not (cost >= 0 and math.isfinite(cost)):
            raise ParseError(p, no, f"cost {fields[1]} must be a finite number >= 0")
        motion = fields[0].lower().rstrip("*").strip() or "*"
        _once(out, motion, cost, p, no, "the default cost ('*')" if motion == "*" else repr(motion), "costs")
    if not out:
        raise ParseError(p, None, "no costs found; expected 'motion<TAB>cost' lines")
    return {m: c for m, (c, _) in out.items()}
