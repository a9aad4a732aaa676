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
    """Read a ``motion.txt``-style success-rate profile.

    Lines are ``motion<TAB>rate`` or ``motion<TAB>object<TAB>rate`` (an override for units
    with that input); ``*<TAB>rate`` sets the rate of unlisted motions. Rates are in (0, 1].

    Raises
    ------
    ParseError
        A malformed line, a rate outside (0, 1], no rates at all, or a motion (``pour`` and
        ``pour*`` are one motion), a motion and object pair, or the ``*`` default given two
        different rates (the message names both lines).

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "motion.txt"
    >>> _ = f.write_text("slice\\t0.9\\nslice\\tonion\\t0.5\\n*\\t0.7\\n")
    >>> p = read_profile(f)
    >>> p.rates, p.overrides, p.default
    ({'slice': 0.9}, {('slice', 'onion'): 0.5}, 0.7)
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
    """Read a list of utensil labels, one a line (``utensils.txt``); ``#`` lines are skipped.

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "utensils.txt"
    >>> _ = f.write_text("# tools\\nbowl\\nKnife\\n")
    >>> sorted(read_utensils(f))
    ['bowl', 'knife']
    """
    text = read_text(path, "a list of utensil labels, one a line")
    return frozenset(l.strip().lower() for l in text.split("\n") if l.strip() and not l.startswith("#"))


def table_rows(path: str | Path, what: str):
    """Yield ``(line number, TAB-separated fields, line)`` of a table file.

    Blank and ``#`` lines are skipped; ``what`` says what the file should be, for errors.

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "costs.txt"
    >>> _ = f.write_text("# costs\\nslice\\t2\\n")
    >>> list(table_rows(f, "a cost table"))
    [(2, ['slice', '2'], 'slice\\t2')]
    """
    for no, raw in enumerate(read_text(path, what).split("\n"), 1):
        line = raw.strip()
        if line and not line.startswith("#"):
            yield no, [f.strip() for f in line.split("\t") if f.strip()], line


def nonnegative(text: str, path: str, no: int, what: str = "cost") -> float:
    """A finite number >= 0 from a table cell, or a ParseError naming the line.

    >>> nonnegative("2.5", "costs.txt", 3)
    2.5
    >>> nonnegative("-1", "costs.txt", 3)
    Traceback (most recent call last):
    ...
    foon_opt.errors.ParseError: costs.txt:3: cost -1 must be a finite number >= 0
    """
    try:
        value = float(text)
    except ValueError:
        raise ParseError(path, no, f"expected a {what} (a number >= 0), got {text!r}") from None
    if not (value >= 0 and math.isfinite(value)):
        raise ParseError(path, no, f"{what} {text} must be a finite number >= 0")
    return value


def read_costs(path: str | Path, key: str = "motion", value: str = "cost") -> dict[str, float]:
    """Read a cost table: ``name<TAB>cost`` lines, ``*<TAB>cost`` as the default.

    A cost is >= 0: a motion's cost, or an object's price for ``explain --prices``
    (``key="object", value="price"``: the words the messages use). A name given two different
    costs is a ParseError naming both lines.

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "costs.txt"
    >>> _ = f.write_text("slice\\t2\\n*\\t1\\n")
    >>> read_costs(f)
    {'slice': 2.0, '*': 1.0}
    >>> _ = f.write_text("milk 2\\n")
    >>> read_costs(f, "object", "price")
    Traceback (most recent call last):
    ...
    foon_opt.errors.ParseError: ...costs.txt:1: expected 'object<TAB>price', got 'milk 2'
    """
    p = source_name(path)
    shape = f"'{key}<TAB>{value}'"
    out: dict[str, tuple[float, int]] = {}
    for no, fields, line in table_rows(path, f"a {value} table: {shape} lines"):
        if len(fields) != 2:
            raise ParseError(p, no, f"expected {shape}, got {line[:50]!r}")
        name = fields[0].lower().rstrip("*").strip() or "*"
        _once(out, name, nonnegative(fields[1], p, no, value), p, no,
              f"the default {value} ('*')" if name == "*" else repr(name), f"{value}s")
    if not out:
        raise ParseError(p, None, f"no {value}s found; expected {shape} lines")
    return {m: c for m, (c, _) in out.items()}

HUMAN_WHAT = "a human-cost table: 'motion<TAB>cost' or 'motion<TAB>cost<TAB>rate' lines, '*' for the default"


def read_human_costs(path: str | Path) -> tuple[dict[str, float], dict[str, float]]:
    """A human's cost per motion, and optionally the human's success rate: ``motion<TAB>cost``
    or ``motion<TAB>cost<TAB>rate`` lines (cost >= 0, rate in (0, 1]); ``*`` sets the default
    of either. A motion without a rate (and no ``*`` rate) is done by a human with rate 1; a
    motion given two different costs or rates is an error naming both lines.

    Returns
    -------
    (costs, rates) : tuple of dict
        By motion name (``*`` for the defaults).

    >>> import pathlib, tempfile
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "human.txt"
    >>> _ = f.write_text("*\\t5\\nslice\\t1\\t0.95\\n")
    >>> read_human_costs(f)
    ({'*': 5.0, 'slice': 1.0}, {'slice': 0.95})
    """
    p = source_name(path)
    costs: dict[str, tuple[float, int]] = {}
    rates: dict[str, tuple[float, int]] = {}
    for no, fields, line in table_rows(path, HUMAN_WHAT):
        if len(fields) not in (2, 3):
            raise ParseError(p, no, f"expected 'motion<TAB>cost' or 'motion<TAB>cost<TAB>rate', got {line[:50]!r}")
        motion = fields[0].lower().rstrip("*").strip() or "*"
        _once(costs, motion, nonnegative(fields[1], p, no, "human cost"), p, no, repr(motion), "human costs")
        if len(fields) == 3:
            _once(rates, motion, _rate(fields[2], p, no), p, no, repr(motion), "human rates")
    if not costs:
        raise ParseError(p, None, f"no human costs found; expected {HUMAN_WHAT}")
    return {m: c for m, (c, _) in costs.items()}, {m: r for m, (r, _) in rates.items()}
