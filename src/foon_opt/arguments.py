"""The Python API's arguments, checked once: one item or a list of them, strings, a type, and
``compare``'s tree files. A mistake is an :class:`~foon_opt.errors.InputError` saying what to give
(a string is one state, method or goal, never its letters)."""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from .errors import InputError
from .model import ObjectNode


def checked_options(options: dict, takes: tuple[str, ...] | None, what: str) -> dict:
    """``options`` for ``what`` (which takes ``takes``; None: any), checked at the call: an unknown
    one, a bad ``limits``/``time_limit``/``mip_gap`` or ``costs`` is an :class:`InputError`. A
    ``costs`` path is read as ``--costs FILE`` is (:func:`~foon_opt.io.profile.read_costs`)."""
    from .retrieval.registry import check_limits, refuse_unknown

    refuse_unknown(options, takes, what)
    check_limits(options)
    return with_costs(options)


def with_costs(options: dict) -> dict:
    """``options`` with a ``costs`` file read (a dict by motion is kept); anything else is refused."""
    costs = options.get("costs")
    if isinstance(costs, (str, Path)):
        from .io.profile import read_costs
        return {**options, "costs": read_costs(costs)}
    if costs is not None and not isinstance(costs, Mapping):
        raise InputError(f"costs: expected a dict {{motion: cost}} ('*' the default) or the path of a "
                         f"motion<TAB>cost file, got {type(costs).__name__} {costs!r:.60}")
    return options


def object_id(value, n: int, what: str = "object") -> int:
    """An object or unit id: an int (not a bool) in ``[0, n)``, else an :class:`InputError`."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"{what} id: expected an int, got {type(value).__name__} {value!r:.60}")
    if not 0 <= value < n:
        raise InputError(f"{what} id {value} is not in [0, {n})")
    return value


def unit_ids(items, n: int, name: str, expected: str) -> list[int]:
    """Unit ids as a list, each an int in ``[0, n)`` (a negative one would count from the end)."""
    return [object_id(u, n, "unit") for u in sequence_of(items, int, name, expected)]


def optional_word(value, name: str) -> str | None:
    """A string option (``container``) or None; anything else is an :class:`InputError`."""
    if value is not None and not isinstance(value, str):
        raise InputError(f"{name}: expected a string, got {type(value).__name__} {value!r:.60}")
    return value


def flag(value, name: str) -> bool:
    """A yes/no option: a bool (``"yes"`` or 1 is not one: a typo would read as true)."""
    if not isinstance(value, bool):
        raise InputError(f"{name}: expected True or False, got {type(value).__name__} {value!r:.60}")
    return value


def goal_list(goals) -> list:
    """Goals as a list: one label, object or id alone is one goal (not a label's letters)."""
    return [goals] if isinstance(goals, (str, ObjectNode, int)) else list(goals)


def sequence_of(items, kind: type, name: str, expected: str) -> list:
    """``items`` as a list, each a ``kind``; else an :class:`InputError` saying what was expected."""
    if isinstance(items, (str, bytes)) or not hasattr(items, "__iter__"):
        raise InputError(f"{name}: expected {expected}, got {type(items).__name__}")
    out = list(items)
    bad = next((x for x in out if not isinstance(x, kind) or isinstance(x, bool)), None)
    if bad is not None:
        raise InputError(f"{name}: expected {expected}, got an item of type {type(bad).__name__}")
    return out


def tree_files_argument(trees, goals: list[ObjectNode]) -> dict[str, dict[str, Path]] | None:
    """``compare``'s ``trees`` as a file per goal label for each name."""
    from .analysis.treefiles import files_for_pattern

    if trees is None:
        return None
    expected = ("a dict from a row name to a tree file's path (str or Path; {goal} stands for the goal's "
                "label) or to a dict from goal label to path")
    if not isinstance(trees, Mapping):
        raise InputError(f"trees: expected {expected}, got {type(trees).__name__}")
    out: dict[str, dict[str, Path]] = {}
    for name, spec in trees.items():
        if not isinstance(name, str) or not name:
            raise InputError(f"trees: a row name is a non-empty string, got {name!r:.60}")
        what = f"trees[{name!r}]"
        if isinstance(spec, (str, Path)):
            out[name] = files_for_pattern(spec, goals, what, "foon_opt.analysis.treefiles.tree_files(folder, "
                                          "goals) reads a folder")
        elif isinstance(spec, Mapping) and all(isinstance(k, str) and isinstance(v, (str, Path))
                                               for k, v in spec.items()):
            out[name] = {k: Path(v) for k, v in spec.items()}
        else:
            raise InputError(f"{what}: expected a path (str or Path; {{goal}} stands for the goal's label) or a "
                             f"dict from goal label to path, got {type(spec).__name__}")
    return out
