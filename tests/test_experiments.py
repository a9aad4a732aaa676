"""The experiment scripts' plumbing, on tiny runs into temporary folders: where they write,
what <script>.run.json records, declared CSV columns, resume keys that hold every option.
(Speed is measured by the scripts themselves, never asserted here.)"""
from __future__ import annotations

import csv
import importlib
import json
import sys
from pathlib import Path

import pytest

from conftest import need_shared

EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments"
pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def scripts():
    sys.path.insert(0, str(EXPERIMENTS))
    try:
        yield lambda name: importlib.import_module(name)
    finally:
        sys.path.remove(str(EXPERIMENTS))


def record(out: Path, script: str) -> dict:
    return json.loads((out / f"{script}.run.json").read_text())


def header(path: Path) -> list[str]:
    with open(path, newline="") as f:
        return next(csv.reader(f))


def check_record(rec: dict, script: str, outputs: set[str]) -> None:
    assert rec["script"] == script and rec["status"] == "finished" and rec["seconds"] >= 0
    assert rec["command"].startswith(f"python experiments/{script}.py")
    assert len(rec["git"]["commit"]) == 40 and isinstance(rec["git"]["dirty"], bool)
    m = rec["machine"]
    assert m["cpu_count"] >= 1 and m["python"] and m["platform"]
    assert all(m["versions"][p] for p in ("numpy", "scipy", "highspy", "cvxpy", "clarabel"))
    assert outputs <= set(rec["outputs"]) and all(len(h) == 64 for h in rec["outputs"].values())


def test_default_output_is_a_new_folder_never_the_committed_results(scripts, tmp_path, monkeypatch):
    common = scripts("_common")
    monkeypatch.setattr(common, "RUNS", tmp_path / "runs")
    a = common.Run("trial", argv=["--x", "1"])
    b = common.Run("trial", argv=[])
    assert a.out != b.out and a.out.parent == b.out.parent == tmp_path / "runs"
    assert a.out.name.startswith("trial-") and common.RESULTS not in (a.out, a.out.parent)
    rec = record(a.out, "trial")
    assert rec["status"] == "running" and rec["command"] == "python experiments/trial.py --x 1"


def test_scaling_records_its_run_and_resumes_only_the_same_options(scripts, tmp_path):
    scaling = scripts("scaling")
    out = tmp_path / "sc"
    args = ["--sizes", "300", "--variants", "foon_like", "--goals", "1", "--time-limit", "5", "--out", str(out)]
    assert scaling.main(args) == 0
    check_record(record(out, "scaling"), "scaling", {"scaling.md", "scaling.png", "scaling.csv"})
    assert header(out / "scaling.csv") == scaling.COLUMNS
    rows = list(csv.DictReader(open(out / "scaling.csv")))
    assert [(r["units"], r["goals"], r["time_limit_s"]) for r in rows] == [("300", "1", "5.0")]
    # another --goals is another task: measured again, and the old row is not shown under the new options
    assert scaling.main(args[:5] + ["2"] + args[6:]) == 0
    rows = list(csv.DictReader(open(out / "scaling.csv")))
    assert [(r["goals"], r["time_limit_s"]) for r in rows] == [("2", "5.0")]
    assert header(out / "scaling.csv") == scaling.COLUMNS
    rec = record(out, "scaling")                       # a resumed run keeps the record of the one before
    assert rec["options"]["goals"] == 2 and rec["earlier_runs"][0]["options"]["goals"] == 1


def test_bench_limits_checks_every_query(scripts, tmp_path):
    limits = scripts("bench_limits")
    out = tmp_path / "bl"
    assert limits.main(["--units", "300", "--seeds", "0", "--goals", "1", "--limits", "1", "--out", str(out)]) == 0
    check_record(record(out, "bench_limits"), "bench_limits", {"limits.md", "limits.png", "limits.csv"})
    assert header(out / "limits.csv") == limits.COLUMNS
    rows = list(csv.DictReader(open(out / "limits.csv")))
    assert {r["variant"] for r in rows} == {"uniform", "foon_like"} and len(rows) == 2 * len(limits.BACKENDS)
    assert {r["ilp_backend"] for r in rows} == set(limits.BACKENDS) == {"auto", "milp", "ihs", "reach"}   # every backend
    assert all(r["allowed_s"] == "1.4" and r["within"] in ("True", "False") for r in rows)
    assert "queries over the allowed time" in (out / "limits.md").read_text()


def test_paper_figures_and_gaps_and_retrieval_on_the_course_data(scripts, tmp_path):
    need_shared("foon", "course-2021-10")
    pf = scripts("paper_figures")
    out = tmp_path / "pf"
    assert pf.main(["--repeat", "2", "--out", str(out)]) == 0
    rec = record(out, "paper_figures")
    check_record(rec, "paper_figures", {"paper_figures.csv", "paper_fig5.png", "paper_fig6.png"})
    assert any(p.endswith("course-2021-10/FOON.txt") for p in rec["data_files"])
    assert all(len(h) == 64 for h in rec["data_files"].values())
    assert rec["summary"]["fig5_matched"] == "15/15"
    assert header(out / "paper_figures.csv") == pf.COLUMNS

    gaps = scripts("gaps")
    out = tmp_path / "gaps"
    assert gaps.main(["--datasets", "course-2021-10", "--max-goals", "2", "--workers", "1", "--out", str(out)]) == 0
    check_record(record(out, "gaps"), "gaps", {"gaps.md", "gaps.png", "gaps.csv"})
    assert header(out / "gaps.csv") == gaps.COLUMNS
    assert len(list(csv.DictReader(open(out / "gaps.csv")))) == 2

    br = scripts("bench_retrieval")
    out = tmp_path / "br"
    assert br.main(["--repeat", "2", "--out", str(out)]) == 0
    check_record(record(out, "bench_retrieval"), "bench_retrieval", {"retrieval.csv", "retrieval.md"})
    assert header(out / "retrieval.csv") == br.COLUMNS


def test_bench_ilp_has_an_out_option(scripts, capsys):
    bench = scripts("bench_ilp")
    with pytest.raises(SystemExit) as e:
        bench.main(["--help"])
    assert e.value.code == 0 and "--out" in capsys.readouterr().out


def test_the_new_records_of_pathological_hard_and_startup(scripts, tmp_path):
    need_shared("foon", "course-2021-10")
    patho = scripts("bench_pathological")
    out = tmp_path / "bp"
    assert patho.main(["--sizes", "200", "--writer-sizes", "200", "--repeat", "1", "--out", str(out)]) == 0
    check_record(record(out, "bench_pathological"), "bench_pathological", {"pathological.md", "pathological.csv"})
    assert "| chain | 200 |" in (out / "pathological.md").read_text()

    hard = scripts("bench_hard")
    out = tmp_path / "bh"
    assert hard.main(["--sections", "beef", "--repeat", "1", "--no-fd", "--out", str(out)]) == 0
    rec = record(out, "bench_hard")
    check_record(rec, "bench_hard", {"hard.md", "hard.csv"})
    assert rec["summary"]["checks_failed"] == []
    beef = [r for r in csv.DictReader(open(out / "hard.csv")) if r["section"] == "beef"]
    assert {r["method"] for r in beef} == {"milp", "ihs", "reach", "auto"} and {r["units"] for r in beef} == {"46"}

    startup = scripts("bench_startup")
    out = tmp_path / "bs"
    assert startup.main(["--goals", "1", "--repeat", "1", "--no-fd", "--out", str(out)]) == 0
    rec = record(out, "bench_startup")
    check_record(rec, "bench_startup", {"startup.md", "startup.csv"})
    rows = list(csv.DictReader(open(out / "startup.csv")))
    assert len(rows) == 1 and rows[0]["status"] == "unreachable" and float(rows[0]["ilp_over_h2"]) > 0


def test_bench_speed_records_its_run_and_checks_the_optima(scripts, tmp_path):
    need_shared("foon", "course-2021-10")
    speed = scripts("bench_speed")
    out = tmp_path / "sp"
    assert speed.main(["--no-before", "--repeat", "1", "--out", str(out)]) == 0
    rec = record(out, "bench_speed")
    check_record(rec, "bench_speed", {"speed.md", "speed.csv"})
    rows = list(csv.DictReader(open(out / "speed.csv")))
    assert {r["section"] for r in rows} == {"load", "validate", "startup"}
    assert rec["summary"]["summary"][0]["help_heavy"] == "none"
    assert all(float(r["median_ms"]) > 0 for r in rows)


@pytest.mark.parametrize("script", ["paper_figures", "gaps", "meal", "bench_retrieval"])
def test_a_script_without_the_reference_data_stops_with_one_line(tmp_path, script):
    import os
    import subprocess

    env = dict(os.environ, FOON_SHARED=str(tmp_path / "nowhere"))
    proc = subprocess.run([sys.executable, str(EXPERIMENTS / f"{script}.py"), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert "set FOON_SHARED" in proc.stderr and str(tmp_path / "nowhere") in proc.stderr
    assert not (tmp_path / "out").exists()          # nothing written, not even a run record
