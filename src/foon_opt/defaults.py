"""Where the embedded models/ live, in a source checkout or an installed wheel."""
from __future__ import annotations

import os
from pathlib import Path


def models_dir() -> Path:
    """The embedded models/ folder: ``foon_opt/_models`` in a wheel, ``models/`` in a checkout.

    Raises
    ------
    FileNotFoundError
        Neither holds ``foon.txt`` (a broken install).

    >>> (models_dir() / "foon.txt").is_file()
    True
    """
    here = Path(__file__).resolve().parent
    for cand in (here / "_models", here.parents[1] / "models"):
        if (cand / "foon.txt").is_file():
            return cand
    raise FileNotFoundError("the embedded models/ folder is missing; reinstall foon-opt")


def shared_dir() -> Path:
    """The reference data folder (``FOON_SHARED``, default ``../shared`` from the project root).

    >>> from unittest import mock
    >>> with mock.patch.dict(os.environ, {"FOON_SHARED": "/data/foon-shared"}):
    ...     print(shared_dir())
    /data/foon-shared
    """
    env = os.environ.get("FOON_SHARED")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2].parent / "shared"


def default_paths() -> dict[str, Path]:
    """The files of the embedded models/ by part: foon, kitchen, goals, profile, utensils.

    >>> sorted((part, path.name) for part, path in default_paths().items())[:2]
    [('foon', 'foon.txt'), ('goals', 'goals.json')]
    """
    m = models_dir()
    return {"foon": m / "foon.txt", "kitchen": m / "kitchen.json", "goals": m / "goals.json",
            "profile": m / "profile.txt", "utensils": m / "utensils.txt"}
