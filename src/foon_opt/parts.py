"""A data set's parts read from the files :class:`~foon_opt.io.datafolder.DataFiles` names.

The FOON, the kitchen (a file, or the official default rule for subgraph files), the goals,
the robot profile and the utensils, with a note for every part that was missing and so
assumed (no profile: every rate is 1), and a warning for a kitchen item or a motion that
nearly names something of the FOON (:mod:`foon_opt.datachecks`).
"""
from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from .datachecks import kitchen_mismatches, unrated_motions
from .errors import InputError
from .foon import Foon
from .io.datafolder import OFFICIAL, DataFiles
from .io.files import reader_warning, source_name
from .io.foonfile import read_foon
from .io.kitchen import json_state_hint, read_goals, read_kitchen
from .io.profile import read_profile, read_utensils
from .model import ObjectNode
from .profile import Profile
from .semantics import Semantics
from .wording import counted

__all__ = ["Parts", "read_parts"]


class Parts(NamedTuple):
    foon: Foon
    kitchen: frozenset[ObjectNode]
    goals: list[ObjectNode] | None
    profile: Profile | None          # None: none given (every rate is 1)
    utensils: frozenset[str]
    notes: list[str]                 # what was assumed


def read_parts(files: DataFiles, *, semantics: Semantics | str = Semantics.COURSE, identity: str | None = None,
               quirks: bool = False, warn: Callable[[str], None] | None = None, need_kitchen: bool = True,
               need_foon: bool = True, fmt: str = "auto", cache: bool = False) -> Parts:
    """The parts ``files`` names, read (the options as :func:`foon_opt.workspace.load_files` takes them)."""
    if not files.foon and need_foon:
        raise InputError("no FOON given: give --data DIR, or --foon FILE (a FOON file or a folder of subgraphs); "
                         "with none of the data options the embedded models/ are used")
    foon = read_foon(list(files.foon), fmt, warn=warn, identity=identity, quirks=quirks, cache=cache) if files.foon \
        else Foon.from_units([], identity=identity or "course")
    notes: list[str] = []
    if files.kitchen == OFFICIAL:
        kitchen = foon.official_kitchen()
        given = "kitchen" in files.given
        on = "kitchen: the official default rule" if given else \
            "no kitchen given: the official default rule on these subgraph files"
        notes.append(f"{on} ({counted(len(kitchen), 'object')} no unit makes or in raw states)"
                     + ("" if given else "; give --kitchen FILE to use a kitchen of your own"))
    elif files.kitchen is not None:
        kitchen = frozenset(read_kitchen(files.kitchen))
        typos, unused = kitchen_mismatches(foon, kitchen, source_name(files.kitchen), hint=json_state_hint)
        for w in typos:
            (warn or reader_warning)(w)
        notes += unused
    elif need_kitchen:
        # subgraph files got the official rule already (DataFiles: default_kitchen); a universal FOON has none
        raise InputError("no kitchen given: give --kitchen FILE (a kitchen.json or kitchen.txt), "
                         "or --kitchen official for the official FOON code's default kitchen"
                         + (" (only subgraph files get it by default, not a FOON.txt)" if foon.n_units
                            else " (which needs --foon or --data)"))
    else:
        kitchen = frozenset()
    profile = read_profile(files.profile) if files.profile is not None else None
    if profile is None and need_foon:
        notes.append("no robot profile: every success rate is 1 (give --profile motion.txt)")
    elif profile is not None and (unrated := unrated_motions(foon, profile)):
        (warn or reader_warning)(unrated)
    utensils = read_utensils(files.utensils) if files.utensils is not None else frozenset()
    if files.utensils is None and Semantics.parse(semantics) is Semantics.COURSE and files.origin != "models":
        notes.append("no utensils list: the course utensil convention pairs no objects (give --utensils utensils.txt)")
    goals = read_goals(files.goals) if files.goals is not None else None
    return Parts(foon, kitchen, goals, profile, utensils, notes)
