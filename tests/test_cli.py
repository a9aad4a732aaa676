"""The command line: run in-process through ``foon_opt.cli.main`` (and a few times as a real
process), checking exit codes, that stdout holds only results and that user mistakes give
one ``error:`` line, never a traceback.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import need_shared

from foon_opt import RETRIEVERS, read_foon
from foon_opt.cli import main
from foon_opt.defaults import default_paths

M = {k: str(v) for k, v in default_paths().items()}
MODELS = Path(M["foon"]).parent
PEER = ("peer-outputs", "sandeep24599+Task-Tree-Retrival-for-Robotic-cooking")
STEP = re.compile(r"^\s+(\d+)\. (\S[^:]*): (.+) -> (.+)$")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    """``foon-opt argv`` in-process: (exit status, stdout, stderr)."""
    capsys.readouterr()
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as e:          # argparse: --help and usage errors
        rc = e.code
    out, err = capsys.readouterr()
    return rc, out, err


def run_process(*argv: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "foon_opt.cli", *map(str, argv)], cwd=cwd, capture_output=True,
                          text=True, timeout=120, env={**os.environ, **(env or {})})


def steps(out: str) -> list[tuple[int, str]]:
    """The numbered steps of a retrieve printout: (number, motion)."""
    return [(int(m.group(1)), m.group(2)) for m in map(STEP.match, out.splitlines()) if m]


def course10_world() -> list[str]:
    d = need_shared("foon", "course-2021-10")
    return ["--kitchen", d / "kitchen.json", "--goals", d / "goal_nodes.json", "--utensils", d / "utensils.txt"]


def _info_table(out: str) -> dict[str, str]:
    rows = {}
    for line in out.splitlines():
        key, _, value = line.partition("  ")
        rows[key.strip()] = value.strip()
    return rows


# -- info ----------------------------------------------------------------------------------------

def test_info_embedded_text(capsys):
    foon = read_foon(M["foon"], warn=lambda m: None)
    rc, out, err = run(capsys, "info", M["foon"])
    assert rc == 0 and "Traceback" not in err
    rows = _info_table(out)
    assert rows["files"] == "1" and rows["dialects"] == "course"
    assert rows["units"] == str(foon.n_units) and int(rows["units"]) > 0
    assert rows["objects"] == str(foon.n_objects)
    assert rows["motions"] == str(len(foon.motions))


def test_info_embedded_json_matches_text(capsys):
    rc, out, _ = run(capsys, "info", M["foon"], "--json")
    assert rc == 0
    info = json.loads(out)
    rc, text, _ = run(capsys, "info", M["foon"])
    rows = _info_table(text)
    assert {k: str(v) if not isinstance(v, list) else ", ".join(v) for k, v in info.items()} == \
        {k.replace(" ", "_"): v for k, v in rows.items()}


def test_info_course_2021_10_text(capsys):
    path = need_shared("foon", "course-2021-10", "FOON.txt")
    rc, out, err = run(capsys, "info", path)
    assert rc == 0
    rows = _info_table(out)
    assert rows["units"] == "2376" and rows["motions"] == "129" and rows["dialects"] == "course"
    # The file's one unit without outputs is a warning on stderr, with its line, not on stdout.
    assert f"warning: {path}:25423: unit 'pick-and-place' has no output objects" in err
    assert "warning" not in out


def test_info_course_2021_10_json(capsys):
    path = need_shared("foon", "course-2021-10", "FOON.txt")
    rc, out, err = run(capsys, "info", path, "--json")
    assert rc == 0
    info = json.loads(out)
    assert info["units"] == 2376 and info["motions"] == 129
    assert info["files"] == 1 and info["dialects"] == ["course"] and info["objects"] == 4305
    assert "warning:" in err


def test_info_folder_of_subgraphs(capsys):
    folder = need_shared("foon", "foon-111")
    rc, out, _ = run(capsys, "info", folder, "--json")
    assert rc == 0
    info = json.loads(out)
    assert info["files"] == 111 and info["units"] == 2212 and info["duplicates_dropped"] == 125


# -- retrieve ------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", list(RETRIEVERS))
def test_retrieve_embedded_tea_cup(capsys, method):
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", method)
    assert rc == 0, err
    assert f"method    {method} (course semantics)" in out
    assert "goal      tea cup (sweetened tea; contains sugar, tea)" in out
    assert ("status    optimal" if method == "ilp" else "status    feasible") in out   # only the ILP proves
    n = int(re.search(r"^units\s+(\d+)", out, re.M).group(1))
    numbered = steps(out)
    assert n > 0 and [s for s, _ in numbered] == list(range(1, n + 1))
    assert numbered[-1][1] == "stir"              # the last step makes the sweetened tea
    assert "valid     course  yes" in out
    assert "Traceback" not in err and "error:" not in err


@pytest.mark.parametrize("method", list(RETRIEVERS))
def test_retrieve_json_stdout_is_pure_json(capsys, method, tmp_path):
    tree = tmp_path / "tree.txt"
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", method, "--json", "-o", tree)
    assert rc == 0
    res = json.loads(out)                          # the whole of stdout, nothing else
    assert res["method"] == method and res["status"] == ("optimal" if method == "ilp" else "feasible")
    assert res["n_units"] == len(res["units"]) == len(res["unit_ids"]) > 0
    assert res["goal"] == {"label": "tea cup", "states": ["sweetened tea"], "ingredients": ["sugar", "tea"],
                           "container": None}
    assert res["validity"]["course"]["valid"] is True
    # The log line goes to stderr.
    assert f"wrote {res['n_units']} units to {tree}" in err and "wrote" not in out


def test_retrieve_output_is_accepted_by_validate(capsys, tmp_path):
    tree = tmp_path / "tree.txt"
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", "h1", "-o", tree)
    assert rc == 0 and tree.is_file()
    n = len(steps(out))
    assert tree.read_text().count("\nM\t") == n
    rc, out, err = run(capsys, "validate", tree, "--kitchen", M["kitchen"], "--goals", M["goals"],
                       "--utensils", M["utensils"], "--goal", "tea cup")
    assert rc == 0, out + err
    assert f"tree      {tree} ({n} units)" in out
    assert " strict   CAN RUN" in out and "*course   CAN RUN" in out     # the default: course, as retrieve's
    assert len(re.findall(r"^\s+\d+\. unit \d+: ", out, re.M)) == n


def test_retrieve_output_validates_under_course_too(capsys, tmp_path):
    tree = tmp_path / "mac.txt"
    assert run(capsys, "retrieve", "--goal", "macaroni", "-o", tree)[0] == 0
    rc, out, _ = run(capsys, "validate", tree, "--kitchen", M["kitchen"], "--goals", M["goals"],
                     "--utensils", M["utensils"], "--goal", "macaroni", "--semantics", "course", "--json")
    assert rc == 0
    rep = json.loads(out)
    assert rep["valid"] is True and rep["semantics"] == "course" and rep["goal"]["label"] == "macaroni"


def test_hundreds_of_blocking_objects_are_cut_to_twenty(capsys, tmp_path):
    # a small kitchen on the merged foon-111: 638 missing leaves, the report names 20 and says where the rest are
    kitchen = tmp_path / "k.json"
    items = [("mixing bowl", ["empty"], [], None), ("mixer", ["off"], [], None), ("carton", [], ["heavy cream"], None),
             ("heavy cream", [], [], "carton"), ("bowl", ["empty"], [], None)]
    kitchen.write_text(json.dumps([{"label": a, "states": b, "ingredients": c, "container": d} for a, b, c, d in items]))
    rc, out, err = run(capsys, "-q", "retrieve", "--data", need_shared("foon", "foon-111"), "--kitchen", kitchen,
                       "--goal", "whipped cream", "--method", "ilp", "--semantics", "strict")
    listed = out.split("blocking objects:\n", 1)[1].splitlines()
    assert rc == 1 and sum(line.startswith("  - ") for line in listed) == 20, out
    more = re.search(r"^  \.\.\. and (\d+) more \(--json lists them all; foon-opt explain finds the fewest to buy\)$",
                     out, re.M)
    assert more and int(more.group(1)) > 100 and "foon-opt explain finds the fewest to buy." in out
    rc, out, err = run(capsys, "-q", "retrieve", "--data", need_shared("foon", "foon-111"), "--kitchen", kitchen,
                       "--goal", "whipped cream", "--method", "ilp", "--semantics", "strict", "--json")
    assert len(json.loads(out)["blockers"]) == 20 + int(more.group(1))


def test_retrieve_bare_kitchen_names_the_blocker(capsys, tmp_path):
    tree = tmp_path / "never.txt"
    bare = MODELS / "kitchen-bare.json"
    rc, out, err = run(capsys, "retrieve", "--data", "models", "--kitchen", bare, "--goal", "macaroni", "-o", tree)
    assert rc == 1
    assert "status    unreachable" in out
    blockers = out.split("blocking objects:\n", 1)[1].splitlines()
    assert any(line.startswith("  - macaroni") for line in blockers), out
    assert not tree.exists() and not list(tmp_path.iterdir())    # no file, not even a temporary one
    assert f"no tree, so {tree} was not written" in err
    assert "Traceback" not in err


def test_a_kitchen_of_labels_the_foon_lacks_is_named_with_close_matches(capsys, tmp_path):
    kitchen = tmp_path / "kitchen.json"
    kitchen.write_text('["tea bag", "kettel", "faucet"]')
    rc, out, err = run(capsys, "retrieve", "--data", "models", "--kitchen", kitchen, "--goal", "tea cup")
    assert rc == 1 and "status    unreachable" in out
    # a label close to a FOON label, or a FOON label without the states of any of its objects: a warning
    warning = next(line for line in err.splitlines() if line.startswith("warning:"))
    assert warning.startswith(f"warning: {kitchen}: 3 of 3 kitchen items match no object of this FOON"), warning
    assert "'kettel' (closest: 'kettle (empty)')" in warning and "'faucet' (closest: 'faucet (" in warning
    # a label far from every FOON label: a note with the closest labels
    kitchen.write_text('["tea bag", "rooibos"]')
    rc, out, err = run(capsys, "retrieve", "--data", "models", "--kitchen", kitchen, "--goal", "tea cup")
    note = next(line for line in err.splitlines() if line.startswith("note: kitchen:"))
    assert note.startswith("note: kitchen: 1 of 2 items name no object of this FOON and cannot be used: 'rooibos'"), note
    rc, _, err = run(capsys, "retrieve", "--data", "models", "--goal", "tea cup")
    assert rc == 0 and "note: kitchen:" not in err and "warning" not in err  # the embedded kitchen: FOON objects only


def test_retrieve_bare_kitchen_json(capsys, tmp_path):
    rc, out, _ = run(capsys, "retrieve", "--data", "models", "--kitchen", "kitchen-bare.json", "--goal", "macaroni",
                     "--json")
    assert rc == 1
    res = json.loads(out)
    assert res["status"] == "unreachable" and res["units"] == []
    assert "macaroni" in [b["label"] for b in res["blockers"]]


# -- validate the peer outputs (course-2021-10) ---------------------------------------------------

@pytest.mark.parametrize("semantics", ["course", "strict"])
def test_validate_peer_macaroni_has_a_cycle(capsys, semantics):
    tree = need_shared(*PEER, "output_Heuristic1_macaroni.txt")
    rc, out, err = run(capsys, "validate", tree, *course10_world(), "--goal", "macaroni", "--semantics", semantics)
    assert rc == 1, err
    main_line = next(l for l in out.splitlines() if l.startswith("*"))
    assert main_line.startswith(f"*{semantics}") and "CANNOT RUN" in main_line
    assert "cycle" in main_line
    rc, out, _ = run(capsys, "validate", tree, *course10_world(), "--goal", "macaroni", "--semantics", semantics,
                     "--json")
    assert rc == 1
    rep = json.loads(out)
    assert rep["valid"] is False and rep["reports"][semantics]["problems"][0]["kind"] == "cycle"


def test_validate_peer_greek_salad_course_runs(capsys):
    tree = need_shared(*PEER, "output_IDDFS_greek salad.txt")
    rc, out, err = run(capsys, "validate", tree, *course10_world(), "--goal", "greek salad", "--semantics", "course")
    assert rc == 0, err
    assert "*course   CAN RUN" in out and " strict   CANNOT RUN" in out
    assert "execution order (course):" in out


def test_validate_peer_greek_salad_strict_misses_the_bottle(capsys):
    tree = need_shared(*PEER, "output_IDDFS_greek salad.txt")
    rc, out, err = run(capsys, "validate", tree, *course10_world(), "--goal", "greek salad", "--semantics", "strict")
    assert rc == 1, err
    main_line = next(l for l in out.splitlines() if l.startswith("*"))
    assert main_line.startswith("*strict   CANNOT RUN") and "needs bottle" in main_line
    rc, out, _ = run(capsys, "validate", tree, *course10_world(), "--goal", "greek salad", "--semantics", "strict",
                     "--json")
    rep = json.loads(out)
    first = rep["reports"]["strict"]["problems"][0]
    assert rc == 1 and first["kind"] == "missing" and [o["label"] for o in first["objects"]] == ["bottle"]
    assert rep["reports"]["course"]["valid"] is True


# -- bad input: exit 2, one error line, no traceback ------------------------------------------------

def _bad_inputs(tmp: Path) -> list[tuple[str, list[str], str]]:
    """(id, argv, a phrase the error names) for mistakes a user makes."""
    broken = tmp / "broken.txt"
    broken.write_text("O\tpot\nS\tempty\nM\tboil\nM\theat\nO\tpot\n//\n")
    bad_kitchen = tmp / "kitchen.json"
    bad_kitchen.write_text('[\n  {"label": "pot"}\n  {"label": "pan"}\n]\n')
    comments = tmp / "kitchen.txt"
    comments.write_text("# to do\n")
    bad_profile = tmp / "profile.txt"
    bad_profile.write_text("boil\t1.5\n")
    tree = tmp / "tree.txt"
    tree.write_text(Path(M["foon"]).read_text())
    return [
        ("missing-foon", ["retrieve", "--foon", tmp / "nope.txt", "--goal", "tea cup"], f"{tmp / 'nope.txt'}: no such file"),
        ("missing-info", ["info", tmp / "nope.txt"], "no such file"),
        ("missing-tree", ["validate", tmp / "nope.txt", "--goal", "macaroni"], "no such file"),
        ("missing-kitchen", ["retrieve", "--data", "models", "--goal", "tea cup", "--kitchen", tmp / "nope.json"], "no such file"),
        ("unknown-goal", ["retrieve", "--goal", "macaron"], "closest labels: 'macaroni'"),
        ("unknown-goal-no-goal-file", ["retrieve", "--foon", M["foon"], "--goal", "macaron", "--kitchen", M["kitchen"]],
         "goal 'macaron' is not an object of this FOON"),
        ("ambiguous-goal", ["validate", tree, "--kitchen", M["kitchen"], "--goal", "tea cup"],
         "objects; pick one with --goals FILE"),
        ("malformed-foon-info", ["info", broken], f"{broken}:4: a second M line"),
        ("malformed-foon-retrieve", ["retrieve", "--foon", broken, "--goal", "pot"], f"{broken}:4:"),
        ("malformed-tree", ["validate", broken, "--goal", "pot"], f"{broken}:4:"),
        ("malformed-kitchen", ["retrieve", "--data", "models", "--goal", "tea cup", "--kitchen", bad_kitchen], f"{bad_kitchen}:3: invalid JSON"),
        ("comment-only-kitchen", ["retrieve", "--data", "models", "--goal", "tea cup", "--kitchen", comments], "only comments, no objects"),
        ("bad-profile", ["retrieve", "--data", "models", "--goal", "tea cup", "--profile", bad_profile], f"{bad_profile}:1: success rate 1.5"),
        ("wrong-format", ["info", M["foon"], "--format", "official"], "expected an id after O"),
        ("empty-folder", ["info", tmp / "empty"], "folder holds no FOON files"),
        ("output-is-a-folder", ["retrieve", "--goal", "tea cup", "-o", tmp], "is a folder"),
        ("file-as-data", ["retrieve", "--data", M["foon"], "--goal", "tea cup"],
         f"a file, not a folder; read one FOON file with --foon {M['foon']}"),
    ]


BAD_IDS = [
    "missing-foon", "missing-info", "missing-tree", "missing-kitchen", "unknown-goal", "unknown-goal-no-goal-file",
    "ambiguous-goal", "malformed-foon-info", "malformed-foon-retrieve", "malformed-tree", "malformed-kitchen",
    "comment-only-kitchen", "bad-profile", "wrong-format", "empty-folder", "output-is-a-folder", "file-as-data"]


@pytest.mark.parametrize("case", BAD_IDS)
def test_bad_input_exits_2_with_one_error(capsys, tmp_path, case):
    (tmp_path / "empty").mkdir()
    cases = {c[0]: c for c in _bad_inputs(tmp_path)}
    assert set(cases) == set(BAD_IDS)
    _, argv, phrase = cases[case]
    rc, out, err = run(capsys, *argv)
    assert rc == 2, (out, err)
    assert "Traceback" not in err and "Traceback" not in out
    errors = [l for l in err.splitlines() if l.startswith("error: ")]
    assert len(errors) == 1, err
    assert phrase in err, err
    assert out == ""                                # nothing half-printed on stdout


def test_bad_inputs_in_a_real_process_give_no_traceback(tmp_path):
    (tmp_path / "empty").mkdir()
    for name, argv, phrase in _bad_inputs(tmp_path):
        proc = run_process(*argv, cwd=tmp_path)
        assert proc.returncode == 2, (name, proc.stderr)
        assert "Traceback" not in proc.stderr, (name, proc.stderr)
        assert proc.stderr.startswith("error: ") or "\nerror: " in proc.stderr, (name, proc.stderr)
        assert phrase in proc.stderr, (name, proc.stderr)
        assert proc.stdout == "", name


@pytest.mark.parametrize("argv", [["retrieve", "--goal", "tea cup", "--method", "astar"], ["retrieve"],
                                  ["frobnicate"], ["info"]],
                         ids=["unknown-method", "no-goal", "unknown-command", "info-no-file"])
def test_usage_errors_exit_2(capsys, argv):
    rc, out, err = run(capsys, *argv)
    assert rc == 2 and "usage: foon-opt" in err and "error:" in err and "Traceback" not in err and out == ""


def test_an_unknown_option_before_the_command_is_named(capsys):
    rc, out, err = run(capsys, "--bogus")
    assert rc == 2 and out == "" and err.splitlines()[-1] == (
        "foon-opt: error: unrecognized arguments: --bogus; give a command, its options after it "
        "(foon-opt --help lists the commands)")
    rc, out, err = run(capsys, "-q", "--bogus=3", "--times")
    assert rc == 2 and "unrecognized arguments: --bogus=3;" in err and "-q" not in err.splitlines()[-1]
    rc, out, err = run(capsys)                             # nothing unknown: the missing command is the error
    assert rc == 2 and err.endswith("error: the following arguments are required: COMMAND\n")
    # an unknown option with a value: argparse took the value for the command
    rc, out, err = run(capsys, "--goal", "x", "retrieve")
    assert rc == 2 and "error: unrecognized arguments: --goal; give a command, its options after it" in err
    rc, out, err = run(capsys, "retriev", "--goal", "x")   # a mistyped command stays the error
    assert rc == 2 and "invalid choice: 'retriev'" in err


@pytest.mark.parametrize("argv", [["retrieve"], ["compare"], ["explain"], ["render"], ["validate", "t.txt"]])
@pytest.mark.parametrize("blank", ["", "   "])
def test_a_blank_goal_is_a_usage_error_like_an_empty_one(capsys, argv, blank):
    """compare read --goal '' as no --goal (every goal compared); '   ' was looked up as a label."""
    rc, out, err = run(capsys, *argv, "--goal", blank)
    assert rc == 2 and out == "" and err.splitlines()[-1] == (
        f"foon-opt {argv[0]}: error: argument --goal: expected an object's label (e.g. 'whipped cream'), got {blank!r}")


def test_a_usage_error_is_two_lines_with_the_positionals_kept(capsys):
    # retrieve's full usage is 19 lines: the error line was lost below it
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--time-limit", "0")
    assert rc == 2 and err.splitlines() == [
        "usage: foon-opt retrieve [options] (all of them: foon-opt retrieve --help)",
        "foon-opt retrieve: error: argument --time-limit: expected a positive number of seconds, got 0"]
    rc, out, err = run(capsys, "validate", "--bogus")
    assert rc == 2 and err.startswith("usage: foon-opt validate TREE [options]")


# -- help ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("command", ["info", "validate", "retrieve"])
def test_subcommand_help_shows_an_example(capsys, command):
    rc, out, err = run(capsys, command, "--help")
    assert rc == 0 and err == ""
    assert out.startswith(f"usage: foon-opt {command}")
    assert "example:" in out and f"foon-opt {command}" in out.split("example:", 1)[1]


def test_top_level_help_lists_the_subcommands(capsys):
    rc, out, _ = run(capsys, "--help")
    assert rc == 0
    for command in ("info", "validate", "retrieve"):
        assert command in out


def test_retrieve_help_lists_every_method(capsys):
    rc, out, _ = run(capsys, "retrieve", "--help")
    assert rc == 0
    choices = re.search(r"--method \{([^}]*)\}", out).group(1).split(",")
    assert choices == list(RETRIEVERS)


# -- determinism ----------------------------------------------------------------------------------------

def _drop_timing(obj):
    if isinstance(obj, dict):
        return {k: _drop_timing(v) for k, v in obj.items() if k not in ("seconds", "timings", "time", "elapsed", "ms")}
    if isinstance(obj, list):
        return [_drop_timing(v) for v in obj]
    return obj


_TIMING = re.compile(r"search \d+(\.\d+)? ms")


@pytest.mark.parametrize("method", list(RETRIEVERS))
def test_retrieve_twice_gives_the_same_output(capsys, method):
    argv = ["retrieve", "--goal", "macaroni", "--method", method]
    first, second = run(capsys, *argv), run(capsys, *argv)
    assert first[0] == second[0] == 0
    assert first[1] == second[1] and "units" in first[1] and not _TIMING.search(first[1])   # byte for byte
    j1, j2 = run(capsys, *argv, "--json"), run(capsys, *argv, "--json")
    assert j1[1] == j2[1]
    d1, d2 = json.loads(j1[1]), json.loads(j2[1])
    assert "seconds" not in d1 and "timings" not in d1 and d1["unit_ids"] == d2["unit_ids"] != []
    # --times puts the measured times back, and nothing else changes
    t1 = run(capsys, *argv, "--times")
    assert _TIMING.search(t1[1]) and _TIMING.sub("", t1[1]).replace("   \n", "\n") == first[1].replace("   \n", "\n")
    dt = json.loads(run(capsys, *argv, "--json", "--times")[1])
    assert isinstance(dt["seconds"], float) and _drop_timing(dt) == _drop_timing(d1)


def test_batch_compare_and_demo_are_byte_identical_across_runs(capsys, tmp_path):
    """Without --times every output, stdout and files, is a function of the input alone."""
    outs = []
    for run_dir in ("a", "b"):
        rc, out, _ = run(capsys, "retrieve", "--all-goals", "--method", "ilp", "--out-dir", tmp_path / run_dir)
        assert rc == 0
        files = {p.name: p.read_bytes() for p in sorted((tmp_path / run_dir).iterdir())}
        outs.append((out, files, run(capsys, "compare", "--goal", "macaroni")[1],
                     run(capsys, "compare", "--goal", "macaroni", "--csv")[1]))
    assert outs[0] == outs[1]
    summary = json.loads(outs[0][1]["summary.json"])
    assert summary and all("seconds" not in r and isinstance(r["valid"], bool) for r in summary)
    assert outs[0][1]["summary.csv"].decode().splitlines()[0] == "goal,source,status,valid,n_units,reliability,tree"
    assert " ms" not in outs[0][2] and ",ms," not in outs[0][3]
    timed = run(capsys, "compare", "--goal", "macaroni", "--csv", "--times")[1]
    assert timed.splitlines()[0].split(",")[-2] == "ms"


def test_retrieve_is_the_same_across_processes_and_hash_seeds(tmp_path):
    """Set and dict order must not leak into the result: two processes, two hash seeds."""
    d = need_shared("foon", "course-2021-10")
    argv = ["retrieve", "--foon", d / "FOON.txt", *course10_world(), "--profile", d / "motion.txt",
            "--goal", "greek salad", "--method", "h2", "--json"]
    outs = []
    for seed in ("1", "2"):
        proc = run_process(*argv, cwd=tmp_path, env={"PYTHONHASHSEED": seed})
        assert proc.returncode == 0, proc.stderr
        outs.append(_drop_timing(json.loads(proc.stdout)))
    assert outs[0] == outs[1]
    assert outs[0]["n_units"] > 0


def test_written_tree_is_byte_identical_across_runs(capsys, tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    assert run(capsys, "retrieve", "--goal", "tea cup", "-o", a)[0] == 0
    assert run(capsys, "retrieve", "--goal", "tea cup", "-o", b)[0] == 0
    assert a.read_bytes() == b.read_bytes() and a.read_bytes().startswith(b"//\n")


def test_closed_stdout_is_not_an_error(tmp_path):
    r, w = os.pipe()
    os.close(r)                                   # like `foon-opt retrieve ... | head -0`
    try:
        proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", "retrieve", "--goal", "tea cup", "--json"],
                              cwd=tmp_path, stdout=w, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(w)
    assert "error:" not in proc.stderr and "Traceback" not in proc.stderr
    assert proc.returncode == 0


# -- what a new user ran into (a fresh-eyes session, 2026-12-24) ---------------------------------------

def test_info_reads_a_data_folder_as_every_command_does(capsys):
    by_data = run(capsys, "info", "--data", "models")
    by_folder = run(capsys, "info", MODELS)
    by_file = run(capsys, "info", M["foon"])
    assert by_data[0] == by_folder[0] == by_file[0] == 0
    assert by_data[1] == by_folder[1] == by_file[1] and "39" in _info_table(by_file[1])["units"]
    rc, out, err = run(capsys, "info", "--bogus", M["foon"])
    assert rc == 2 and "usage: foon-opt info" in err and "unrecognized arguments: --bogus" in err


def test_a_data_folder_given_to_foon_is_its_foon_txt(capsys):
    d = need_shared("foon", "course-2021-10")
    rc, out, err = run(capsys, "info", d, "--json")
    assert rc == 0 and json.loads(out)["units"] == 2376      # not goal_nodes.json read as subgraphs


def test_validate_names_the_goal_as_retrieve_does(capsys, tmp_path):
    d = need_shared("foon", "foon-111")
    tree = tmp_path / "wc.txt"
    rc, out, _ = run(capsys, "retrieve", "--data", d, "--goal", "whipped cream", "--method", "ilp",
                     "--semantics", "strict", "-o", tree)
    assert rc == 0 and tree.is_file()
    rc, out, err = run(capsys, "validate", tree, "--data", d, "--goal", "whipped cream", "--semantics", "strict")
    assert rc == 0 and "*strict   CAN RUN" in out, out + err


@pytest.mark.parametrize("command", [["retrieve", "--all-goals", "--method", "h2", "--out-dir", "{bad}"],
                                     ["demo", "--picture", "dot", "--out", "{bad}"],
                                     ["render", "--all-goals", "--method", "h2", "-o", "{bad}/"],
                                     ["export", "--format", "dot", "--goal", "tea cup", "--method", "h2",
                                      "-o", "{bad}/"]],
                         ids=["retrieve", "demo", "render", "export"])
def test_an_output_folder_that_cannot_be_made_is_one_error_line(capsys, tmp_path, command):
    (tmp_path / "file.txt").write_text("")
    bad = tmp_path / "file.txt" / "sub"
    rc, out, err = run(capsys, *[a.replace("{bad}", str(bad)) for a in command])
    assert rc == 2 and "Traceback" not in err and "file.txt is a file, not a folder" in err, err
    # a missing folder, with its missing parents, is made
    deep = tmp_path / "new" / "deeper"
    rc, out, err = run(capsys, *[a.replace("{bad}", str(deep)) for a in command])
    assert rc in (0, 4) and deep.is_dir() and any(deep.iterdir()), err


def test_k_best_with_o_writes_every_tree_numbered(capsys, tmp_path):
    out_file = tmp_path / "wc.txt"
    rc, out, err = run(capsys, "retrieve", "--goal", "whipped cream", "--method", "ilp", "--k", "9", "-o", out_file)
    files = sorted(p.name for p in tmp_path.iterdir())
    n = len(re.findall(r"^#\d+ ", out, re.M))
    assert rc == 0 and files == [f"wc-{i}.txt" for i in range(1, n + 1)] and not out_file.exists()
    if n < 9:                                 # fewer than asked: the title says they are all there are
        assert f"(only {n} exist: no other minimal tree makes the goal)" in out
    for i in range(1, n + 1):
        rc, vout, verr = run(capsys, "validate", tmp_path / f"wc-{i}.txt", "--goal", "whipped cream")
        assert rc == 0, vout + verr


def test_k_best_says_when_no_tree_exists(capsys):
    # the title says why the list is short (a time limit ending it: the shortfall doctest)
    d = need_shared("foon", "course-2021-10")
    rc, out, _ = run(capsys, "retrieve", "--data", d, "--goal", "whipped cream", "--method", "ilp", "--k", "3")
    assert rc == 1 and out.startswith("the 3 best distinct trees for 'units' (none: the goal is unreachable)")


def test_a_time_limit_for_a_heuristic_gets_a_note(capsys):
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", "h2", "--time-limit", "0.01")
    assert rc == 0 and "--time-limit and --mip-gap apply to --method ilp; h2 runs to its end" in err
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", "h2", "--ilp-backend", "milp")
    assert rc == 0 and "--ilp-backend applies to --method ilp; h2 has no backend to choose" in err


def test_no_tree_has_no_size_in_json(capsys):
    d = need_shared("foon", "course-2021-10")
    rc, out, _ = run(capsys, "retrieve", "--data", d, "--goal", "whipped cream", "--method", "ilp", "--json")
    res = json.loads(out)
    assert rc == 1 and res["status"] == "unreachable" and res["units"] == []
    assert res["n_units"] is None and res["reliability"] is None and res["total_inputs"] is None


def test_a_misspelt_motion_to_avoid_gets_the_closest_motions(capsys):
    for method in ("ilp", "h2"):
        rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", method, "--avoid-motion", "stirr")
        assert rc == 2 and "motion 'stirr' to avoid: no unit of this FOON has it; closest: 'stir'" in err, err


def test_quiet_and_times_work_before_the_subcommand_too(capsys):
    mine = ["--foon", M["foon"], "--kitchen", M["kitchen"], "--goals", M["goals"]]    # no profile: a note
    rc, out, err = run(capsys, "-q", "--times", "retrieve", "--goal", "tea cup", "--method", "h2", *mine)
    assert rc == 0 and err == "" and _TIMING.search(out)
    rc, out, err = run(capsys, "retrieve", "--goal", "tea cup", "--method", "h2", *mine)
    assert rc == 0 and "note:" in err and not _TIMING.search(out)


def test_batch_counts_one_tree_file_in_the_singular(capsys, tmp_path):
    models = Path(__file__).resolve().parents[1] / "models"
    one = tmp_path / "goals.json"
    one.write_text(json.dumps(json.loads((models / "goals.json").read_text())[:1]))
    rc, _, err = run(capsys, "retrieve", "--foon", models / "foon.txt", "--kitchen", models / "kitchen.json",
                     "--goals", one, "--all-goals", "--method", "ilp", "--out-dir", tmp_path / "out")
    assert rc == 0 and f"wrote 1 tree file (course), summary.json and summary.csv to {tmp_path / 'out'}" in err


# -- the kitchen a FOON gets, info --foon (fresh-eyes report, 2026-12-24, second round) ------------------

def test_kitchen_official_without_a_foon_is_an_error(capsys, tmp_path):
    """The official rule picks objects by the units that make them: without a FOON it is empty."""
    f = need_shared("foon", "foon-111", "0001-whipped_cream.txt")
    tree = tmp_path / "t.txt"
    rc, _, err = run(capsys, "-q", "export", "--foon", f, "--goal", "whipped cream", "--method", "ilp",
                     "--format", "official", "-o", tree)
    assert rc == 0 and tree.is_file(), err
    rc, out, err = run(capsys, "validate", tree, "--kitchen", "official")
    assert rc == 2 and out == "" and err.startswith("error: --kitchen official is the official default rule applied "
                                                    "to a FOON's units") and "give the FOON too, --data DIR or --foon FILE" in err
    assert "0 objects" not in err
    rc, out, err = run(capsys, "validate", tree, "--kitchen", "official", "--foon", f)
    assert rc == 0 and "CAN RUN" in out and "note: kitchen: the official default rule (" in err, err


def test_official_kitchen_note_counts_in_the_right_number(capsys, tmp_path):
    foon = tmp_path / "one.txt"
    foon.write_text("//\nO\tegg\nS\twhole\nM\tcrack\nO\tegg\nS\tcracked\n//\n")
    rc, out, err = run(capsys, "retrieve", "--foon", foon, "--kitchen", "official", "--goal", "egg", "--state", "cracked")
    assert rc == 0 and "note: kitchen: the official default rule (1 object no unit makes or in raw states)\n" in err


def test_foon_and_data_give_subgraph_files_the_same_kitchen(capsys):
    """One rule (io.datafolder.default_kitchen): subgraph files, one or a folder, given to --data or --foon,
    get the official rule with the same note; a universal FOON.txt without a kitchen is an error."""
    js = need_shared("foon", "json-subgraphs")
    note = "note: no kitchen given: the official default rule on these subgraph files (945 objects"
    for option in ("--data", "--foon"):
        rc, _, err = run(capsys, "retrieve", option, js, "--goal", "whipped cream", "--container", "bowl")
        assert note in err and "no kitchen given: give" not in err, (option, err)
    # one subgraph file, JSON or official text: the same rule
    for f in (js / "0001-whipped_cream.json", need_shared("foon", "foon-111", "0001-whipped_cream.txt")):
        rc, _, err = run(capsys, "retrieve", "--foon", f, "--goal", "whipped cream", "--method", "ilp")
        assert "note: no kitchen given: the official default rule on these subgraph files" in err, (f, err)
    # a universal FOON file is not a subgraph: its kitchen must be given, whatever its format
    for d in ("course-2021-10", "course-2021-09"):
        rc, _, err = run(capsys, "retrieve", "--foon", need_shared("foon", d, "FOON.txt"), "--goal", "tea")
        assert rc == 2 and "error: no kitchen given: give --kitchen FILE" in err and "not a FOON.txt" in err, d
    from foon_opt.io.datafolder import OFFICIAL, DataFiles
    from foon_opt.workspace import load
    assert DataFiles.choose(foon=js).kitchen == DataFiles.in_folder(js).kitchen == OFFICIAL
    assert DataFiles.choose(foon=need_shared("foon", "course-2021-10", "FOON.txt")).kitchen is None
    # a folder's kitchen file still wins over the rule when --foon replaces the folder's FOON
    d10 = need_shared("foon", "course-2021-10")
    assert DataFiles.choose(d10, foon=js).kitchen == d10 / "kitchen.json"
    assert len(load(foon=js / "0001-whipped_cream.json", warn=lambda m: None).kitchen) == 10


def test_info_takes_foon_as_every_command_does(capsys):
    a = need_shared("foon", "foon-111", "0001-whipped_cream.txt")
    b = a.parent / "0002-bacon_macaroni_and_cheese.txt"
    by_option = run(capsys, "info", "--foon", a, b, "--json")
    by_files = run(capsys, "info", a, b, "--json")
    assert by_option[0] == by_files[0] == 0 and by_option[1] == by_files[1] and json.loads(by_option[1])["files"] == 2
    # --foon replaces the folder's FOON, as elsewhere
    rc, out, _ = run(capsys, "info", "--data", "models", "--foon", a, "--json")
    assert rc == 0 and json.loads(out)["files"] == 1 and json.loads(out)["units"] == json.loads(run(
        capsys, "info", a, "--json")[1])["units"]
    rc, _, err = run(capsys, "info", a, "--foon", b)
    assert rc == 2 and "not both FILE and those options" in err
