"""Shared fixtures: the reference data in FOON_SHARED (default ../shared).

A test that needs the data is skipped when it is missing on a developer's machine, and
fails when it is missing on CI (CI=true), so it can never pass silently there.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from foon_opt.defaults import shared_dir

SHARED = shared_dir()
# the cache of read FOONs goes to a folder of this test session, never the user's own
if not os.environ.get("FOON_OPT_CACHE_DIR"):
    import tempfile
    os.environ["FOON_OPT_CACHE_DIR"] = tempfile.mkdtemp(prefix="foon_opt-cache-")


def need_shared(*parts: str) -> Path:
    path = SHARED.joinpath(*parts)
    if not path.exists():
        msg = f"reference data missing: {path} (set FOON_SHARED)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return path


@pytest.fixture(scope="session")
def course10():
    """course-2021-10 loaded once: (foon, kitchen, goals, profile, utensils)."""
    from foon_opt import (
        read_foon,
        read_goals,
        read_kitchen,
        read_profile,
        read_utensils,
    )

    d = need_shared("foon", "course-2021-10")
    return (read_foon(d / "FOON.txt", warn=lambda m: None), frozenset(read_kitchen(d / "kitchen.json")),
            read_goals(d / "goal_nodes.json"), read_profile(d / "motion.txt"), read_utensils(d / "utensils.txt"))


@pytest.fixture(scope="session")
def course10_ctx(course10):
    from foon_opt import Context

    foon, kitchen, goals, profile, utensils = course10
    return Context(foon, kitchen, profile, "course", utensils)


def run_cli(capsys, *argv) -> tuple[int, str, str]:
    """Run ``foon-opt ARGV`` in-process: (exit status, stdout, stderr)."""
    from foon_opt.cli import main

    capsys.readouterr()
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as e:          # argparse errors and --help
        rc = e.code
    out, err = capsys.readouterr()
    return rc, out, err
