"""Where each part of a data set is: a data folder's files by their usual names, or parts given one by one.

A folder is course-2021-10's layout (``FOON.txt``, ``kitchen.json``, ``goal_nodes.json``,
``motion.txt``, ``utensils.txt``) or a folder of subgraph files (merged), whose kitchen is the
official default rule unless it holds a kitchen file. ``"models"`` is the embedded demo data
wherever foon_opt is installed. Nothing is read here: :func:`foon_opt.workspace.load_files`
reads what :class:`DataFiles` names.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from ..defaults import models_dir
from ..errors import InputError

__all__ = ["DataFiles", "foon_files_in", "default_kitchen", "OFFICIAL", "FOON_NAMES", "KITCHEN_NAMES", "GOAL_NAMES", "PROFILE_NAMES", "UTENSIL_NAMES"]

#: ``kitchen=OFFICIAL``: the official FOON code's default kitchen rule on the FOON read.
OFFICIAL = "official"
FOON_NAMES = ("FOON.txt", "foon.txt", "FOON.json", "foon.json")
KITCHEN_NAMES = ("kitchen.json", "kitchen.txt")
GOAL_NAMES = ("goal_nodes.json", "goal_nodes.txt", "goals.json", "goals.txt")
PROFILE_NAMES = ("motion.txt", "profile.txt")
UTENSIL_NAMES = ("utensils.txt",)
_PARTS = KITCHEN_NAMES + GOAL_NAMES + PROFILE_NAMES + UTENSIL_NAMES
#: The suffixes of subgraph files in a folder of subgraphs.
SUBGRAPH_SUFFIXES = (".txt", ".foon", ".json")


def default_kitchen(foon_files: Sequence[str | Path]) -> str | None:
    """The kitchen of a FOON given without one, the one rule for ``--data`` and ``--foon``:

    A FOON read only from subgraph files (files not named FOON.txt, foon.txt, FOON.json or
    foon.json, one or a folder of them) gets the official default kitchen rule, with a note;
    a universal FOON file (FOON.txt, or a folder holding one) without a kitchen is an error.

    :data:`OFFICIAL` for the first, None for the second (an error where a kitchen is needed).
    Decided by the files' names, as a data folder is read, so that ``--data DIR`` and
    ``--foon DIR`` agree and a user can tell the outcome without opening the files (a FOON
    file's format or identity rule does not change it).

    >>> default_kitchen(["foon-111/0001-whipped_cream.txt"]), default_kitchen(["course-2021-10/FOON.txt"])
    ('official', None)
    >>> default_kitchen(["-"]) is None            # standard input
    True
    """
    if any(str(p) == "-" for p in foon_files):    # standard input has no name to go by: ask for a kitchen
        return None
    names = [f.name for p in map(Path, foon_files) for f in (foon_files_in(p) if p.is_dir() else [p])]
    return OFFICIAL if names and not any(n in FOON_NAMES for n in names) else None


def _first(folder: Path, names: Sequence[str]) -> Path | None:
    return next((folder / n for n in names if (folder / n).is_file()), None)


def foon_files_in(folder: str | Path) -> list[Path]:
    """The FOON files of a folder: its ``FOON.txt`` when it is a data folder, else every
    subgraph file (``*.txt``, ``*.foon``, ``*.json``, sorted) except a data folder's other
    parts (``kitchen.json``, ``goal_nodes.json``, ``motion.txt``, ...). Empty when there are none.

    >>> from foon_opt.defaults import models_dir
    >>> [p.name for p in foon_files_in(models_dir())]
    ['foon.txt']
    """
    folder = Path(folder)
    foon = _first(folder, FOON_NAMES)
    if foon is not None:
        return [foon]
    return sorted(f for f in folder.iterdir() if f.is_file() and f.name not in _PARTS
                  and f.suffix.lower() in SUBGRAPH_SUFFIXES)


@dataclass(frozen=True)
class DataFiles:
    """Where each part of a data set is. ``kitchen`` is a file or :data:`OFFICIAL`; ``given``
    names the parts given on their own (not found in a data folder), for messages."""

    foon: tuple[Path, ...]
    kitchen: Path | str | None = None
    goals: Path | None = None
    profile: Path | None = None
    utensils: Path | None = None
    origin: str = "files"
    given: tuple[str, ...] = ()

    @classmethod
    def in_folder(cls, folder: str | Path) -> "DataFiles":
        """The parts of a data folder by their usual names; ``"models"`` is the embedded demo
        data wherever foon_opt is installed. A folder without a ``FOON.txt`` is a folder of
        subgraphs (merged), and its kitchen is the official rule unless it holds a kitchen file."""
        folder = Path(folder)
        if str(folder) == "models" and not (folder / "foon.txt").is_file():
            folder = models_dir()
        if folder.is_file():
            # a user with one FOON file reaches for --data first; say which option reads it
            raise InputError(f"--data {folder}: a file, not a folder; read one FOON file with --foon {folder} "
                             "(and --kitchen FILE for its kitchen)")
        if not folder.is_dir():
            raise InputError(f"--data {folder}: not a folder; give a folder holding FOON.txt (and kitchen.json, "
                             "goal_nodes.json, motion.txt, utensils.txt) or a folder of subgraph files")
        parts = tuple(foon_files_in(folder))
        if not parts:
            raise InputError(f"--data {folder}: no FOON.txt and no subgraph files (*.txt, *.foon, *.json) in it")
        kitchen = _first(folder, KITCHEN_NAMES) or default_kitchen(parts)
        return cls(parts, kitchen, _first(folder, GOAL_NAMES), _first(folder, PROFILE_NAMES),
                   _first(folder, UTENSIL_NAMES), str(folder))

    @classmethod
    def embedded(cls) -> "DataFiles":
        """The demo FOON, kitchen, goals, profile and utensils in ``models/``."""
        m = models_dir()
        return cls((m / "foon.txt",), m / "kitchen.json", m / "goals.json", m / "profile.txt",
                   m / "utensils.txt", "models")

    @classmethod
    def choose(cls, data: str | Path | None = None, *, foon=None, kitchen=None, goals=None, profile=None,
               utensils=None) -> "DataFiles":
        """The parts to read. A data folder gives every part it holds and each part given on
        its own takes its place (a bare name not found here is looked up in the folder). The
        embedded models are used only when nothing at all is given: a user's data never gets
        an embedded kitchen, profile, goals or utensils."""
        given = {"kitchen": kitchen, "goals": goals, "profile": profile, "utensils": utensils}
        if kitchen == OFFICIAL and data is None and foon is None:
            # the rule picks objects by the units that make them: without a FOON it holds nothing
            raise InputError("--kitchen official is the official default rule applied to a FOON's units (every "
                             "object no unit makes, and the raw ones): give the FOON too, --data DIR or --foon FILE")
        if data is not None:
            base = cls.in_folder(data)
            folder = Path(base.origin)
        elif foon is None and all(v is None for v in given.values()):
            return cls.embedded()
        else:
            base, folder = cls(()), None

        def where(v) -> Path | str:
            if v == OFFICIAL:
                return v
            p = Path(v)
            if folder is not None and not p.exists() and (folder / p).exists():
                return folder / p
            return p

        if foon is not None:
            paths = [foon] if isinstance(foon, (str, Path)) else list(foon)
            base = replace(base, foon=tuple(Path(where(p)) for p in paths))
            if base.kitchen in (None, OFFICIAL):      # no kitchen file in the folder: the FOON read decides
                base = replace(base, kitchen=default_kitchen(base.foon))
        return replace(base, given=tuple(k for k, v in given.items() if v is not None),
                       **{k: where(v) for k, v in given.items() if v is not None})
