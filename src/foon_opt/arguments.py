"""The Python API's arguments, checked once: one item or a list of them, strings, a type, and
``compare``'s tree files. A mistake is an :class:`~foon_opt.errors.InputError` saying what to give
(a string is one state, method or goal, never its letters)."""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from .errors import InputError
from .model import ObjectNode


def goal_list(goals) -> list:
    """Goals as a list: one label, object or id alone is one goal (not a label's letters)."""
    return [goals] if isinstance(goals, (str, ObjectNode, int)) else list(goals)


def words(items, name: str) -> tuple[str, ...]:
    """States, methods or ingredients as a tuple of strings: a string is one of them (not its
    letters), None none; anything else not strings is an :class:`InputError`."""
    if items is None:
        return ()
    if isinstance(items, str):
        return (items,)
    if isinstance(items, bytes) or not hasattr(items, "__iter__"):
        raise InputError(f"{name}: expected a string or a list of strings, got {type(items).__name__}")
    out = tuple(items)
    bad = next((x for x in out if not isinstance(x, str)), None)
    if bad is not None:
        raise InputError(f"{name}: expected strings, got an item of type {type(bad).__name__}")
    return out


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
    from .analysis.compare import files_for_pattern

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
            out[name] = files_for_pattern(spec, goals, what, "foon_opt.analysis.compare.tree_files(folder, "
                                          "goals) reads a folder")
        elif isinstance(spec, Mapping) and all(isinstance(k, str) and isinstance(v, (str, Path))
                                               for k, v in spec.items()):
            out[name] = {k: Path(v) for k, v in spec.items()}
        else:
            raise InputError(f"{what}: expected a path (str or Path; {{goal}} stands for the goal's label) or a "
                             f"dict from goal label to path, got {type(spec).__name__}")
    return out
