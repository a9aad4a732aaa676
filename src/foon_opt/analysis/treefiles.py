"""Finding the tree files to score: a folder of files named after goal labels (other programs'
output), a folder that ``retrieve --all-goals --out-dir`` wrote (its summary names each goal's
file), or a ``NAME=PATH`` pattern with ``{goal}`` in it; and the row names they may take.
"""
from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterable
from pathlib import Path

from ..errors import InputError
from ..io.files import reader_warning
from ..model import ObjectNode


#: What ``retrieve --all-goals --out-dir`` writes beside its trees: each goal and its file.
SUMMARY = "summary.json"


def summary_files(folder: str | Path, goals: list[ObjectNode]) -> dict[str, Path] | None:
    """The tree file of each of ``goals`` that a ``retrieve --all-goals --out-dir`` folder holds,
    by the goal's description (its files are named after recipe files or slugs, not labels),
    read from its :data:`SUMMARY`; None when the folder has no such summary.

    >>> import json, tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> _ = (d / SUMMARY).write_text(json.dumps([{"goal": "ice (frozen)", "tree": "ice.txt"}]))
    >>> _ = (d / "ice.txt").write_text("//")
    >>> {k: v.name for k, v in summary_files(d, [ObjectNode.make("ice", ["frozen"])]).items()}
    {'ice (frozen)': 'ice.txt'}
    """
    path = Path(folder) / SUMMARY
    try:
        entries = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else None
    except (OSError, ValueError):
        return None                          # not ours: the folder is read by its file names
    if not isinstance(entries, list) or not all(isinstance(e, dict) and "goal" in e and "tree" in e
                                                for e in entries):
        return None
    wanted = {g.describe() for g in goals}
    # a name that would leave the folder is never followed (the summary is a file like any other)
    return {e["goal"]: Path(folder) / e["tree"] for e in entries
            if e["goal"] in wanted and isinstance(e["tree"], str) and e["tree"] and Path(e["tree"]).name == e["tree"]
            and not e["tree"].startswith(".") and (Path(folder) / e["tree"]).is_file()}


def tree_files(folder: str | Path, goals: list[ObjectNode]) -> dict[str, dict[str, Path]]:
    """Group the files of a folder by name prefix: ``output_IDDFS_greek salad.txt`` ->
    ``{"output_IDDFS": {"greek salad": path}}`` for the goals given. A folder that
    ``retrieve --all-goals --out-dir`` wrote is one group, named after the folder, by goal
    description (:func:`summary_files`)."""
    ours = summary_files(folder, goals)
    if ours:           # (a summary of other goals: the files are read by their names, as any folder's)
        # the folder as given names the row, not a link's target (absolute: '.' has a name too)
        return {Path(folder).absolute().name: ours}
    labels = sorted({g.label for g in goals}, key=len, reverse=True)
    out: dict[str, dict[str, Path]] = {}
    for f in sorted(Path(folder).iterdir()):
        if not f.is_file():
            continue
        for label in labels:
            m = re.fullmatch(rf"(.*?)[_ -]?{re.escape(label)}\.\w+", f.name)
            if m:
                out.setdefault(m.group(1) or f.stem, {})[label] = f
                break
    return out


def unmatched_files(folder: str | Path, goals: list[ObjectNode]) -> list[str]:
    """The names of the files of ``folder`` that :func:`tree_files` matches to none of ``goals``
    (sorted): files a ``--trees`` run leaves out, such as notes or a misspelt goal."""
    matched = {p.name for files in tree_files(folder, goals).values() for p in files.values()}
    if summary_files(folder, goals):      # the summaries are no trees
        matched |= {SUMMARY, Path(SUMMARY).with_suffix(".csv").name}
    return sorted(f.name for f in Path(folder).iterdir() if f.is_file() and f.name not in matched)


def _leaves_folder(label: str) -> bool:
    return any(c in label for c in "/\\\0") or label.startswith(".")


def _exists(path: str) -> bool:
    try:
        return Path(path).exists()
    except (OSError, ValueError):       # a NUL in the name, a name too long
        return False


def files_for_pattern(pattern: str | Path, goals: list[ObjectNode], what: str,
                      folder_hint: str = "give the folder to --trees DIR",
                      warn: Callable[[str], None] | None = None) -> dict[str, Path]:
    """The file of each goal that has one: ``pattern`` with ``{goal}`` replaced by the goal's label.

    The label replaces ``{goal}`` as it is (peer files are named after labels with blanks), but
    a label that would leave the pattern's folder (a path separator, a leading ``.``, a NUL) is
    never substituted; when such a file exists, the refusal is said (an error when no goal has a
    file, else a warning to ``warn``). ``what`` starts the messages (``--tree NAME=PATH``).
    A folder is refused with ``folder_hint``.
    """
    pattern = str(pattern)
    if "{goal}" not in pattern and Path(pattern).is_dir():
        raise InputError(f"{what}: {pattern} is a folder, not a tree file; {folder_hint} "
                         "(its files named PREFIX<goal label>.txt)")
    found: dict[str, Path] = {}
    refused: list[str] = []
    for g in goals:
        label = g.label
        if "{goal}" in pattern and _leaves_folder(label):
            if _exists(pattern.replace("{goal}", label)):
                refused.append(label)
            continue
        path = Path(pattern.replace("{goal}", label))
        if path.is_file():
            found[label] = path
    why = ("its label would take the path out of the folder of PATH (a '/', a '\\' or a leading '.'), "
           "so it is refused")
    if refused and not found:
        raise InputError(f"{what}: the file of goal {refused[0]!r} was not read: {why}; no other goal has a file")
    for label in refused:
        (warn or reader_warning)(f"{what}: the file of goal {label!r} is left out: {why}")
    if not found:
        raise InputError(f"{what}: no such file for any goal (use {{goal}} in PATH for several goals)")
    return found


def pattern_files(spec: str, goals: list[ObjectNode],
                  warn: Callable[[str], None] | None = None) -> tuple[str, dict[str, Path]]:
    """``NAME=PATH`` with ``{goal}`` in PATH: the name, and the file of each goal that has one
    (:func:`files_for_pattern`)."""
    name, sep, pattern = spec.partition("=")
    if not sep or not name or not pattern:
        raise InputError(f"--tree expects NAME=PATH, got {spec!r}")
    return name, files_for_pattern(pattern, goals, f"--tree {spec}", "use --trees DIR for a folder", warn)


def check_tree_names(names: Iterable[str], methods: Iterable[str], what: str = "--tree") -> None:
    """Refuse a tree name given twice, or one that is also a method's row name: the rows of both
    would carry one name (a dict would keep only the last)."""
    methods = set(methods)
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise InputError(f"{what} {name}: the name is given twice; give each tree file its own name")
        if name in methods:
            raise InputError(f"{what} {name}: the name is also a method's row; give the tree file another name")
        seen.add(name)
