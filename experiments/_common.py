"""What every experiment script shares (not part of the package): where a run writes, what it
records about itself, the data sets, tables and plot conventions.

A run writes into ``--out DIR``, by default a new folder ``experiments/runs/<script>-<UTC time>/``;
the committed results change only with ``--out experiments/results``. Beside its tables and
plots each run writes ``<script>.run.json`` (one per script, so that several scripts can share
``experiments/results``): the git commit (and whether the tree was dirty), the SHA-256
of every data file it read and of every file it wrote, the machine (platform, CPUs, load, Python
and the solver stack's versions) and the exact command line.
"""
from __future__ import annotations

import argparse
import hashlib
import io
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from datetime import datetime, timezone
from functools import lru_cache
from importlib import metadata
from pathlib import Path

import foon_opt
from foon_opt.defaults import shared_dir
from foon_opt.io.files import write_atomic

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
RUNS = HERE / "runs"
PACKAGES = ("foon-opt", "numpy", "scipy", "highspy", "cvxpy", "clarabel", "networkx", "matplotlib", "dask")

#: One colour per method in every plot (the paper's numbers are drawn hollow in the same colour).
COLOURS = {"iddfs": "#1f77b4", "iddfs-full": "#17becf", "h1": "#ff7f0e", "h2": "#2ca02c", "ilp": "#9467bd"}
METHOD_NAMES = {"iddfs": "IDDFS", "iddfs-full": "IDDFS-full", "h1": "H1", "h2": "H2", "ilp": "ILP (proved)"}
#: Status colours (bench_limits, scaling).
STATUS_COLOURS = {"optimal": "#2ca02c", "time_limit": "#d62728", "time_limit_no_tree": "#8c564b",
                  "unreachable": "#7f7f7f", "feasible": "#1f77b4", "cannot_run": "#bcbd22",
                  "solver_error": "#e377c2"}


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def git_state() -> dict:
    """The commit the code is at, and whether tracked or untracked files differ from it."""
    def git(*args) -> str:
        return subprocess.run(["git", "-C", str(HERE), *args], capture_output=True, text=True,
                              timeout=30, check=True).stdout
    try:
        commit = git("rev-parse", "HEAD").strip()
        # porcelain lines are "XY path": the two status letters may be blanks, so no strip()
        changed = [line[3:] for line in git("status", "--porcelain").splitlines() if line.strip()]
    except (OSError, subprocess.SubprocessError) as e:
        return {"commit": None, "dirty": None, "error": str(e)}
    # results written by an earlier script of the same session are not a change to the code
    code = [c for c in changed if not c.startswith(("experiments/results/", "experiments/runs/"))]
    return {"commit": commit, "branch": git("rev-parse", "--abbrev-ref", "HEAD").strip(), "dirty": bool(changed),
            "dirty_outside_results": bool(code), "changed_files": changed[:50], "changed_files_total": len(changed)}


def machine() -> dict:
    versions = {}
    for p in PACKAGES:
        try:
            versions[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            versions[p] = None
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    return {"platform": platform.platform(), "machine": platform.machine(), "processor": platform.processor(),
            "cpu_count": os.cpu_count(), "python": platform.python_version(),
            "python_implementation": platform.python_implementation(), "versions": versions,
            "load_average_1_5_15": [round(x, 2) for x in load] if load else None}


def utc_now() -> str:
    return datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def add_out_argument(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--out", type=Path, help="folder for the results (default: a new folder "
                    "experiments/runs/<script>-<UTC time>/; the committed results are experiments/results)")


def add_grid_arguments(ap: argparse.ArgumentParser, workers: int = 2) -> None:
    ap.add_argument("--workers", type=int, default=workers, help=f"processes (default {workers})")
    ap.add_argument("--dask", action="store_true", help="run on a Dask LocalCluster")
    ap.add_argument("--scheduler", help="run on an existing Dask scheduler at ADDRESS")
    ap.add_argument("--fresh", action="store_true", help="ignore the journal in --out instead of resuming")


class Run:
    """One run of an experiment script: its output folder and its record (``<script>.run.json``).

    >>> import tempfile
    >>> r = Run("demo", Path(tempfile.mkdtemp()), argv=["--x"])
    >>> r.write("t.md", "# hi\\n").name, json.loads((r.out / "demo.run.json").read_text())["script"]
    ('t.md', 'demo')
    """

    def __init__(self, script: str, out: Path | None = None, argv: list[str] | None = None,
                 options: dict | None = None, resumes: bool = False):
        stamp = datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")
        if out is None:
            out = RUNS / f"{script}-{stamp}"
            n = 1
            while out.exists():
                n += 1
                out = RUNS / f"{script}-{stamp}-{n}"
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.t0 = time.perf_counter()
        argv = sys.argv[1:] if argv is None else argv
        self.record = {
            "script": script, "status": "running", "started_utc": utc_now(), "finished_utc": None,
            "seconds": None,
            "command": shlex.join(["python", f"experiments/{script}.py", *argv]),
            "argv": list(argv), "process_argv": [sys.executable, *sys.argv],
            "cwd": os.getcwd(), "options": options or {}, "git": git_state(), "machine": machine(),
            "foon_shared": str(shared_dir()), "data_files": {}, "outputs": {}, "summary": {},
        }
        earlier = self.out / f"{script}.run.json"
        if resumes and earlier.is_file():
            # rows resumed from the journal were measured by the earlier runs: keep their records
            try:
                old = json.loads(earlier.read_text(encoding="utf-8"))
                self.record["earlier_runs"] = [{k: v for k, v in old.items() if k != "earlier_runs"},
                                               *old.get("earlier_runs", [])]
            except (ValueError, AttributeError):
                log(f"warning: {earlier} is not a run record; its history is not kept")
        log(f"{script}: writing to {self.out}")
        self.save()

    def read(self, *paths) -> None:
        """Record the SHA-256 of data files this run reads."""
        for p in paths:
            p = Path(p)
            if p.is_file():
                self.record["data_files"][str(p)] = sha256(p)

    def data(self, ws: foon_opt.Workspace) -> foon_opt.Workspace:
        """Record every file a :class:`~foon_opt.Workspace` was read from; returns it."""
        f = ws.files
        if f is not None:
            self.read(*f.foon, *(p for p in (f.kitchen, f.goals, f.profile, f.utensils)
                                if p is not None and p != "official"))
        return ws

    def write(self, name: str, text: str | bytes) -> Path:
        path = self.out / name
        write_atomic(path, text)
        self.record["outputs"][name] = sha256(path)
        self.save()
        return path

    def figure(self, fig, name: str, dpi: int = 110) -> Path:
        """Save a matplotlib figure (atomically: written whole, then renamed)."""
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
        import matplotlib.pyplot as plt
        plt.close(fig)
        return self.write(name, buf.getvalue())

    def output(self, name: str) -> Path:
        """Register a file written by someone else (a grid's CSV)."""
        path = self.out / name
        if path.is_file():
            self.record["outputs"][name] = sha256(path)
        return path

    def finish(self, **summary) -> None:
        self.record.update(status="finished", finished_utc=utc_now(), seconds=round(time.perf_counter() - self.t0, 3))
        self.record["summary"].update(summary)
        self.record["machine"]["load_average_at_end"] = (
            [round(x, 2) for x in os.getloadavg()] if hasattr(os, "getloadavg") else None)
        for name in list(self.record["outputs"]):
            self.output(name)
        self.save()
        log(f"wrote {self.out}")

    def finish_figure(self, fig, name: str, **summary) -> int:
        """Save ``fig`` as ``NAME.png`` (laid out tight), finish the record with ``summary``, print
        the summary on stdout; the script's exit status 0."""
        fig.tight_layout()
        self.figure(fig, f"{name}.png")
        self.finish(**summary)
        print(f"{name}: {summary}")
        return 0

    def save(self) -> None:
        text = json.dumps(self.record, indent=2, default=str) + "\n"
        write_atomic(self.out / f"{self.record['script']}.run.json", text)


def start(script: str, args: argparse.Namespace, argv: list[str] | None, needs_shared: bool = True) -> Run:
    """The run of a script from its parsed options; a grid script without ``--fresh`` resumes its
    journal in ``--out``, and then keeps the earlier runs' records in ``earlier_runs``.

    A script that reads the reference data (``needs_shared``) stops first, with one line and
    exit status 2, when the data is not there: before it writes anything."""
    if needs_shared and not shared().is_dir():
        print(f"error: {script}: the reference data is not at {shared()}; set FOON_SHARED to the folder that "
              "holds foon/ (by default ../shared, beside the checkout)", file=sys.stderr)
        raise SystemExit(2)
    opts = {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()}
    return Run(script, args.out, argv, opts, resumes=getattr(args, "fresh", True) is False)


# ------------------------------------------------------------------------------------ data sets
COURSE = "course-2021-10"
FOON111 = "foon-111"
FOON111_QUIRKS = "foon-111 (official loader)"


def shared(*parts: str) -> Path:
    return shared_dir().joinpath("foon", *parts)


@lru_cache(maxsize=None)
def dataset(name: str, semantics: str | None = None) -> foon_opt.Workspace:
    """A data set loaded once per process.

    ``course-2021-10``: FOON.txt, kitchen.json, goal_nodes.json (25 goals), motion.txt,
    utensils.txt; course semantics by default (the paper's).
    ``foon-111``: the 111 subgraphs merged, read faithfully (2,212 units), official identity,
    the official default kitchen (815 objects), strict semantics by default; success rates from
    course-2021-10's motion.txt (motions it lacks get its lowest rate), so that the reliability
    objective means something.
    ``foon-111 (official loader)``: the same read as the official loader reads it
    (``quirks=True``: 2,211 units, kitchen 813).
    """
    quiet = dict(warn=lambda m: None)
    if name == COURSE:
        return foon_opt.load(shared(COURSE), semantics=semantics or "course", **quiet)
    if name in (FOON111, FOON111_QUIRKS):
        return foon_opt.load(shared(FOON111), kitchen="official", profile=shared(COURSE, "motion.txt"),
                             semantics=semantics or "strict", quirks=name == FOON111_QUIRKS, **quiet)
    raise ValueError(f"unknown data set {name!r}")


def pick_goals(goals: list, n: int) -> list:
    """``n`` goals evenly spread over a list (first and last included), in order."""
    import numpy as np
    idx = np.unique(np.linspace(0, len(goals) - 1, min(n, len(goals))).astype(int))
    return [goals[i] for i in idx]


def goals_of(ws: foon_opt.Workspace) -> list:
    """The goals file's goals, else the goal-marked objects (foon-111: one per subgraph)."""
    return ws.all_goals()


def fd_script() -> Path | None:
    """Fast Downward's driver script from the ``up-fast-downward`` wheel (the ``[bench]`` extra),
    or None when it is not installed."""
    import importlib.util

    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    path = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return path if path.is_file() else None


# ------------------------------------------------------------------------------------ tables
def cell(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return "" if v is None else str(v)


def markdown_table(rows: list[dict], cols: list[str], header: list[str] | None = None) -> list[str]:
    out = ["| " + " | ".join(header or cols) + " |", "|" + "---|" * len(cols)]
    return out + ["| " + " | ".join(cell(r.get(c)) for c in cols) + " |" for r in rows]


def table(rows: list[dict], cols: list[str]) -> str:
    """A Markdown table as one string (ends with a newline)."""
    return "\n".join(markdown_table(rows, cols)) + "\n"


def csv_text(rows: list[dict]) -> str:
    """CSV of dict rows: the union of their keys as columns, in first-seen order; None is empty."""
    import csv

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(dict.fromkeys(k for r in rows for k in r)), lineterminator="\n")
    w.writeheader()
    w.writerows({k: ("" if v is None else v) for k, v in r.items()} for r in rows)
    return buf.getvalue()


def markdown(rows: list[dict], cols: list[str], title: str, notes: list[str] = ()) -> str:
    lines = [f"# {title}", ""] + [*notes] + ([""] if notes else []) + markdown_table(rows, cols)
    return "\n".join(lines) + "\n"


def provenance(run: Run) -> str:
    """A Markdown line on where a table comes from (the rest is in the run's record)."""
    g, m = run.record["git"], run.record["machine"]
    load = m.get("load_average_1_5_15")
    v = m["versions"]
    return (f"Command: `{run.record['command']}`; commit {(g.get('commit') or '?')[:12]}"
            f"{' (uncommitted code changes)' if g.get('dirty_outside_results') else ''}; {m['cpu_count']} CPUs"
            f"{f', load {load[0]:.2f} at start' if load else ''}; Python {m['python']}, numpy {v['numpy']}, "
            f"scipy {v['scipy']}, highspy {v['highspy']}, cvxpy {v['cvxpy']}, clarabel {v['clarabel']}. "
            f"Data hashes and the machine: `{run.record['script']}.run.json`.")


# ------------------------------------------------------------------------------------ plots
def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"figure.dpi": 110, "axes.titlesize": 10, "axes.labelsize": 9, "xtick.labelsize": 8,
                         "ytick.labelsize": 8, "legend.fontsize": 8, "axes.spines.top": False,
                         "axes.spines.right": False})
    return plt


def legend_outside(fig, handles, labels, ncol: int | None = None, y: float = -0.02) -> None:
    """One legend for the figure, below the panels, never over the data."""
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, y), ncol=ncol or min(len(labels), 6),
               frameon=False)
