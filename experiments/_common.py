"""Shared loading and table writing for the experiment scripts (not part of the package)."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from foon_opt import Context, read_foon, read_goals, read_kitchen, read_profile, read_utensils
from foon_opt.defaults import shared_dir
from foon_opt.io.files import write_atomic

RESULTS = Path(__file__).resolve().parent / "results"


@lru_cache(maxsize=None)
def course(semantics: str = "course"):
    """course-2021-10: (context, goals); loaded once per process."""
    d = shared_dir() / "foon" / "course-2021-10"
    foon = read_foon(d / "FOON.txt", warn=lambda m: None)
    ctx = Context(foon, frozenset(read_kitchen(d / "kitchen.json")), read_profile(d / "motion.txt"), semantics,
                  read_utensils(d / "utensils.txt")).prepare()
    return ctx, read_goals(d / "goal_nodes.json")


@lru_cache(maxsize=None)
def foon111(semantics: str = "strict"):
    """foon-111 merged, the official default kitchen, the goal-marked object of each file.

    Rates: course-2021-10's motion.txt (motions it lacks get its lowest rate)."""
    foon = read_foon(shared_dir() / "foon" / "foon-111", warn=lambda m: None)
    profile = read_profile(shared_dir() / "foon" / "course-2021-10" / "motion.txt")
    ctx = Context(foon, foon.official_kitchen(), profile, semantics).prepare()
    return ctx, list(dict.fromkeys(foon.goals))


def markdown(rows: list[dict], cols: list[str], title: str) -> str:
    def cell(v):
        if isinstance(v, float):
            return f"{v:.4g}"
        return "" if v is None else str(v)
    out = [f"# {title}", "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    out += ["| " + " | ".join(cell(r.get(c)) for c in cols) + " |" for r in rows]
    return "\n".join(out) + "\n"


def write(name: str, text: str) -> Path:
    path = RESULTS / name
    write_atomic(path, text)
    return path


def save_figure(fig, name: str) -> Path:
    """Save a matplotlib figure atomically (to a temporary name, then renamed)."""
    import os
    import tempfile

    RESULTS.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=RESULTS, suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    os.replace(tmp, RESULTS / name)
    return RESULTS / name
