"""Measured times in what a command prints: shown only when asked, so that output is reproducible.

A time measured on a shared machine differs from run to run; every other field of foon_opt's
output is a function of the input. The command line therefore leaves times out unless
``--times`` is given, and then the same input gives the same stdout and the same files, byte for
byte. The Python API shows them (``print(result)``, ``to_dict()``): there, a call is a measurement.

This module is the one switch, and the one list of what counts as a time: the keys
:data:`TIME_KEYS` and any key ending in ``_s`` (``build_s``, ``solve_s``).
"""
from __future__ import annotations

__all__ = ["TIME_KEYS", "shown", "show", "is_time_key", "visible", "without_times"]

#: Keys of measured times in the dictionaries foon_opt writes.
TIME_KEYS = frozenset({"seconds", "timings", "ms"})

_shown = [True]


def shown() -> bool:
    """Are measured times part of the output?"""
    return _shown[0]


def show(flag: bool) -> None:
    """Put measured times in the output (the API's default) or leave them out (the CLI's)."""
    _shown[0] = bool(flag)


def is_time_key(key) -> bool:
    """Does this dictionary key hold a measured time?

    >>> [is_time_key(k) for k in ("seconds", "solve_s", "units", "n_vars")]
    [True, True, False, False]
    """
    return isinstance(key, str) and (key in TIME_KEYS or key.endswith("_s"))


def visible(columns) -> list[str]:
    """The columns of a table or CSV file to print: all, or all but the times.

    >>> show(False); visible(["units", "ms", "why_not"]); show(True)
    ['units', 'why_not']
    """
    return [c for c in columns if shown() or not is_time_key(c)]


def without_times(obj):
    """``obj`` (JSON-like: dicts, lists, values) with every measured time taken out, when times
    are not :func:`shown`; else ``obj`` itself.

    >>> show(False)
    >>> without_times({"units": 5, "seconds": 0.01, "stats": {"solve_s": 0.2, "gap": 0}})
    {'units': 5, 'stats': {'gap': 0}}
    >>> show(True)
    """
    if shown():
        return obj
    return _strip(obj)


def _strip(obj):
    if isinstance(obj, dict):
        return {k: _strip(v) for k, v in obj.items() if not is_time_key(k)}
    if isinstance(obj, (list, tuple)):
        return [_strip(v) for v in obj]
    return obj
