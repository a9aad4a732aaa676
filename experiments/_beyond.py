"""Shared by the beyond-the-paper experiments (meal.py, human.py, substitutes.py); not part of the package.

Each run writes into its own folder (``--out DIR``, default a new ``experiments/runs/NAME-<time>/``):
the tables (CSV, Markdown), the plots (PNG) and ``run.json``, the record of the run (command, commit,
versions, machine, seconds). A trial run never overwrites committed results.
"""
from __future__ import annotations

import csv
import io
import json
import platform
import subprocess
import sys
import time
from pathlib import Path

from foon_opt.defaults import shared_dir
from foon_opt.io.files import write_atomic

HERE = Path(__file__).resolve().parent


def out_dir(name: str, given: str | None) -> Path:
    """The run's folder: ``given``, else a new ``experiments/runs/NAME-YYYYmmdd-HHMMSS``."""
    path = Path(given) if given else HERE / "runs" / f"{name}-{time.strftime('%Y%m%d-%H%M%S')}"
    path.mkdir(parents=True, exist_ok=True)
    return path


def course():
    """course-2021-10 as a Workspace, loaded once."""
    import foon_opt

    return foon_opt.load(shared_dir() / "foon" / "course-2021-10", warn=lambda m: None)


def write_csv(path: Path, rows: list[dict]) -> None:
    buf = io.StringIO()
    cols = list(dict.fromkeys(k for r in rows for k in r))
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    w.writerows({k: ("" if v is None else v) for k, v in r.items()} for r in rows)
    write_atomic(path, buf.getvalue())


def markdown(rows: list[dict], cols: list[str]) -> str:
    def cell(v):
        return f"{v:.4g}" if isinstance(v, float) else "" if v is None else str(v)
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    return "\n".join(out + ["| " + " | ".join(cell(r.get(c)) for c in cols) + " |" for r in rows]) + "\n"


def save_figure(fig, path: Path) -> None:
    """A PNG, written atomically."""
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    tmp.replace(path)


def record(folder: Path, name: str, started: float, headline: dict) -> None:
    """``run.json``: what ran, where, on what code, how long, and the headline numbers."""
    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=HERE, capture_output=True, text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    from importlib import metadata

    versions = {}
    for dist in ("foon-opt", "numpy", "scipy", "cvxpy", "highspy", "clarabel", "matplotlib"):
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[dist] = None
    rec = {"experiment": name, "command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
           "commit": git("rev-parse", "HEAD"), "dirty": bool(git("status", "--porcelain", "--untracked-files=no")),
           "started": time.strftime("%Y-%m-%dT%H:%M:%S", time.localtime(started)),
           "seconds": round(time.time() - started, 1), "python": sys.version.split()[0],
           "machine": {"system": platform.system(), "processor": platform.machine(), "node": platform.node()},
           "versions": versions, "headline": headline}
    write_atomic(folder / "run.json", json.dumps(rec, indent=2) + "\n")


def finish(fig, folder: Path, name: str, started: float, headline: dict) -> int:
    """Save the figure as ``NAME.png``, write ``run.json``, say where; the exit status 0."""
    fig.tight_layout()
    save_figure(fig, folder / f"{name}.png")
    record(folder, name, started, headline)
    print(f"wrote {folder}: {headline}")
    return 0
