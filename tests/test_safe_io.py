"""Files in and out that cannot trap or hurt the user.

Writes: a device, a symlink, a 0600 file, a hard-linked file stay what they are; a folder the
user cannot write to is a clear error; kill -9 in the middle of a write never leaves a
half-written file. Reads: regular files only (or ``-``, standard input), a size cap, NUL bytes
anywhere, FIFOs and /dev/zero refused at once, JSON that is too deep, of the wrong type or
with a 5,000-digit number, duplicate rates. Standard output that is closed or failing loses a
result only with an ``error:`` line and exit 2; ``| head`` stays quiet.
"""
from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time

import pytest
from conftest import run_cli

from foon_opt import read_foon, read_goals, read_kitchen, read_profile
from foon_opt.defaults import default_paths
from foon_opt.errors import OutputError, ParseError
from foon_opt.io.files import read_text, write_atomic
from foon_opt.io.profile import read_costs, read_utensils

T = "\t"
UNIT = f"O{T}pot\nS{T}empty\nM{T}boil\nO{T}pot\nS{T}hot\n//\n"
M = default_paths()
ROOT = os.geteuid() == 0 if hasattr(os, "geteuid") else False


# -- writes ----------------------------------------------------------------------------------------

@pytest.mark.skipif(not ROOT, reason="making a device node needs root")
def test_writing_onto_a_device_writes_through_and_keeps_the_device(tmp_path):
    dev = tmp_path / "null"
    os.mknod(dev, stat.S_IFCHR | 0o666, os.makedev(1, 3))        # a copy of /dev/null
    write_atomic(dev, "a tree\n")
    assert stat.S_ISCHR(os.stat(dev).st_mode) and os.stat(dev).st_rdev == os.makedev(1, 3)
    assert list(tmp_path.iterdir()) == [dev]                        # no temporary file left beside it


def test_writing_onto_a_symlink_replaces_the_target_and_keeps_the_link(tmp_path):
    target = tmp_path / "real.txt"
    target.write_text("old\n")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    write_atomic(link, "new\n")
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text() == "new\n"


def test_writing_keeps_a_private_files_mode(tmp_path):
    path = tmp_path / "secret.txt"
    path.write_text("old\n")
    path.chmod(0o600)
    write_atomic(path, "new\n")
    assert stat.S_IMODE(path.stat().st_mode) == 0o600 and path.read_text() == "new\n"


def test_a_new_file_follows_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        write_atomic(tmp_path / "new.txt", "x\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == 0o640


def test_writing_onto_a_hard_linked_file_keeps_the_links(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old\n")
    os.link(a, b)
    write_atomic(a, "new\n")
    assert a.stat().st_ino == b.stat().st_ino and a.stat().st_nlink == 2
    assert b.read_text() == "new\n"


def test_a_read_only_folder_is_a_clear_error(tmp_path):
    folder = tmp_path / "ro"
    folder.mkdir()
    target = folder / "tree.txt"
    if ROOT:
        # Root writes into a 0555 folder; an immutable folder stops root too.
        if subprocess.run(["chattr", "+i", str(folder)], capture_output=True).returncode != 0:
            pytest.skip("running as root and chattr +i is not available")
        undo = ["chattr", "-i", str(folder)]
    else:
        folder.chmod(0o555)
        undo = ["chmod", "755", str(folder)]
    try:
        with pytest.raises(OutputError) as e:
            write_atomic(target, "x\n")
        assert str(e.value).startswith(f"{target}: cannot write in {folder}: "), str(e.value)
        assert "Permission denied" in str(e.value) or "Operation not permitted" in str(e.value)
        assert list(folder.iterdir()) == []
    finally:
        subprocess.run(undo, check=True)


@pytest.mark.parametrize("where,phrase", [("folder", "is a folder"), ("missing/x.txt", "does not exist")])
def test_write_errors_name_the_file(tmp_path, where, phrase):
    (tmp_path / "folder").mkdir()
    with pytest.raises(OutputError, match=phrase):
        write_atomic(tmp_path / where, "x\n")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
def test_a_full_disk_names_the_file():
    with pytest.raises(OutputError, match="^/dev/full: No space left on device"):
        write_atomic("/dev/full", "a tree\n")


def test_text_that_cannot_be_utf8_is_refused_naming_the_file(tmp_path):
    with pytest.raises(OutputError, match=f"{tmp_path / 'x.txt'}: cannot write"):
        write_atomic(tmp_path / "x.txt", "egg\ud800")
    assert not (tmp_path / "x.txt").exists()


KILLED_WRITER = """
import sys
from foon_opt.io.files import write_atomic
i = 0
while True:
    i += 1
    write_atomic(sys.argv[1], f"version {i}\\n" * 200_000)
"""


def test_kill_9_during_writes_never_leaves_a_half_written_file(tmp_path):
    """The writer replaces a 2.8 MB file over and over; killed at random moments, the file is
    always one complete version (a leftover temporary file is allowed, a partial target is not)."""
    target = tmp_path / "tree.txt"
    write_atomic(target, "version 0\n" * 200_000)
    seen = set()
    for delay in (0.35, 0.6, 0.9, 1.3, 1.7):
        proc = subprocess.Popen([sys.executable, "-c", KILLED_WRITER, str(target)])
        time.sleep(delay)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        lines = target.read_text().splitlines()
        assert len(lines) == 200_000 and len(set(lines)) == 1, f"half-written after {delay} s"
        seen.add(lines[0])
    assert len(seen) > 1              # the writer was killed between and during writes, not before them
    leftovers = {f.name for f in tmp_path.iterdir()} - {"tree.txt"}
    assert all(n.startswith(".tree.txt.") and n.endswith(".tmp") for n in leftovers)


# -- reads -----------------------------------------------------------------------------------------

def _never_block(seconds: int = 20):
    def alarm(*_):
        raise TimeoutError("a read blocked")
    signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)


def test_a_fifo_is_refused_at_once(tmp_path):
    fifo = tmp_path / "foon.txt"
    os.mkfifo(fifo)
    _never_block()
    try:
        with pytest.raises(ParseError, match=r"is a FIFO \(named pipe\), not a regular file.*pass - to read"):
            read_foon(fifo)
        link = tmp_path / "link.txt"
        link.symlink_to(fifo)
        with pytest.raises(ParseError, match="is a FIFO"):
            read_kitchen(link)
    finally:
        signal.alarm(0)


@pytest.mark.parametrize("reader", [read_foon, read_kitchen, read_goals, read_profile, read_utensils, read_costs])
def test_dev_zero_is_refused_by_every_reader(reader):
    _never_block()
    try:
        with pytest.raises(ParseError, match="^/dev/zero: is a character device, not a regular file"):
            reader("/dev/zero")
    finally:
        signal.alarm(0)


def test_the_size_cap_says_how_to_raise_it(tmp_path, monkeypatch):
    path = tmp_path / "big.txt"
    path.write_text(UNIT * 400)                     # 14.4 kB
    monkeypatch.setenv("FOON_OPT_MAX_INPUT_MB", "0.005")
    with pytest.raises(ParseError, match=r"14,400 bytes is more than the input limit of 0.005 MiB.*FOON_OPT_MAX_INPUT_MB"):
        read_foon(path)
    monkeypatch.setenv("FOON_OPT_MAX_INPUT_MB", "1")
    assert read_foon(path, warn=lambda m: None).n_units == 1


@pytest.mark.parametrize("reader,name", [(read_foon, "foon.txt"), (read_kitchen, "kitchen.json"),
                                         (read_profile, "motion.txt"), (read_utensils, "utensils.txt"),
                                         (read_costs, "costs.txt")])
def test_nul_bytes_after_the_first_8_kib_are_refused_with_their_line(tmp_path, reader, name):
    body = {"foon.txt": UNIT * 2000, "kitchen.json": "[\n" + '  "pot",\n' * 2000 + '  "pan"\n]\n',
            "motion.txt": f"boil{T}0.9\n" * 2000, "utensils.txt": "pot\n" * 4000, "costs.txt": f"boil{T}1\n" * 2000}[name]
    lines = body.split("\n")
    at = len(lines) * 3 // 4
    lines[at] = lines[at][:2] + "\x00" + lines[at][2:]
    path = tmp_path / name
    path.write_text("\n".join(lines))
    assert path.read_bytes().index(b"\x00") > 8192
    with pytest.raises(ParseError) as e:
        reader(path)
    assert str(e.value).startswith(f"{path}: binary file (NUL bytes)") and f"line {at + 1})" in str(e.value)


def test_dash_reads_standard_input(tmp_path):
    tree = tmp_path / "tree.txt"
    rc = subprocess.run([sys.executable, "-m", "foon_opt.cli", "retrieve", "--goal", "tea cup", "-o", tree, "-q"],
                        capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert rc.returncode == 0, rc.stderr
    proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", "validate", "-", "--goal", "tea cup"],
                          input=tree.read_text(), capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 0 and "can run" in proc.stdout.lower(), proc.stdout + proc.stderr
    proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", "info", "-"], input="O\tpot\n",
                          capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 2 and proc.stderr.startswith("error: <stdin>:1: no functional units found"), proc.stderr


def test_deep_json_is_an_error_naming_the_file_not_a_recursion_error(tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    for name, reader in (("foon.json", read_foon), ("kitchen.json", read_kitchen), ("goals.json", read_goals)):
        path = tmp_path / name
        path.write_text('[\n  "pot",\n  ' + deep + "\n]\n")
        with pytest.raises(ParseError) as e:
            reader(path)
        assert e.value.path == str(path) and e.value.line == 3 and "nested 100,001 levels deep" in str(e.value)


@pytest.mark.parametrize("node,phrase", [
    ({"label": "onion", "states": "whole"}, "expected 'states' to be a list of strings, got 'whole'"),
    ({"label": "onion", "states": True}, "expected 'states' to be a list of strings, got true"),
    ({"label": "onion", "ingredients": {"a": 1}}, "expected 'ingredients' to be a list of strings, got an object"),
    ({"label": "onion", "container": ["bowl"]}, "expected 'container' to be a string, got a list of 1 item"),
    ({"label": "onion", "relations": [["in"]]}, "expected 'relations' to be a list of [word, object] pairs"),
    ({"label": 7}, "expected 'label' to be a string, got 7"),
])
def test_json_values_of_the_wrong_type_name_the_file_and_the_item(tmp_path, node, phrase):
    path = tmp_path / "kitchen.json"
    path.write_text(json.dumps(["pot", node], indent=2))
    with pytest.raises(ParseError) as e:
        read_kitchen(path)
    assert str(e.value).startswith(f"{path}:3: item 2: ") and phrase in str(e.value), str(e.value)


def test_a_5000_digit_number_names_the_file_and_line(tmp_path):
    path = tmp_path / "foon.json"
    path.write_text('{"functional_units": [],\n "source": [' + "9" * 5000 + "]}")
    with pytest.raises(ParseError) as e:
        read_foon(path)
    assert str(e.value).startswith(f"{path}:2: a number of 5,000 digits is too long")


@pytest.mark.parametrize("text,line,phrase", [
    (f"*{T}0.9\nstir{T}0.8\n*{T}0.5\n", 3, "the default rate ('*') is given two rates: 0.9 on line 1 and 0.5 on line 3"),
    (f"stir{T}0.9\nstir*{T}0.5\n", 2, "motion 'stir' is given two rates: 0.9 on line 1 and 0.5 on line 2"),
    (f"stir{T}egg{T}0.9\nstir{T}egg{T}0.5\n", 2, "motion 'stir' with object 'egg' is given two rates"),
])
def test_a_profile_that_gives_one_motion_two_rates_is_refused(tmp_path, text, line, phrase):
    path = tmp_path / "motion.txt"
    path.write_text(text)
    with pytest.raises(ParseError) as e:
        read_profile(path)
    assert str(e.value).startswith(f"{path}:{line}: ") and phrase in str(e.value), str(e.value)
    path.write_text(f"*{T}0.9\n*{T}0.9\nstir{T}0.5\nstir{T}0.5\n")      # the same rate twice is harmless
    profile = read_profile(path)
    assert profile.rates == {"stir": 0.5} and profile.default == 0.9


def test_a_cost_table_that_gives_one_motion_two_costs_is_refused(tmp_path):
    path = tmp_path / "costs.txt"
    path.write_text(f"stir{T}1\nboil{T}2\nstir{T}3\n")
    with pytest.raises(ParseError, match=r":3: 'stir' is given two costs: 1 on line 1 and 3 on line 3"):
        read_costs(path)


@pytest.mark.parametrize("text,line", [("O304    plate\nS46    empty\n", 1), ("pot\nbowl    empty    [shelf]\n", 2),
                                       ("pot\nbowl empty {egg}\n", 2), (f"O{T}pot\nS    empty\n", 2)])
def test_kitchen_text_with_spaces_for_tabs_names_the_line(tmp_path, text, line):
    path = tmp_path / "kitchen.txt"
    path.write_text(text)
    with pytest.raises(ParseError) as e:
        read_kitchen(path)
    assert e.value.line == line and "fields must be separated by TAB" in str(e.value)


@pytest.mark.parametrize("option", [["--max-units", "-5"], ["--max-units", "0"], ["--time-limit", "nan"],
                                    ["--time-limit", "-1"], ["--time-limit", "inf"], ["--levels", "0"]])
def test_out_of_range_numbers_are_refused(capsys, option):
    rc, out, err = run_cli(capsys, "render", "--around", "tea cup", *option)
    assert rc == 2 and "error: argument" in err and "expected" in err


# -- standard output ---------------------------------------------------------------------------------

PRINTING = {
    "plain": ["retrieve", "--goal", "tea cup"],
    "json": ["retrieve", "--goal", "tea cup", "--json"],
    "export": ["export", "--format", "official"],
    "dot": ["render", "--goal", "tea cup"],
    "info": ["info", str(M["foon"])],
}
CLOSE_AFTER_START = "import os, sys; os.close(1); from foon_opt.cli import main; sys.exit(main(sys.argv[1:]))"


def _close_fd_1():
    os.close(1)


@pytest.mark.parametrize("how", ["closed-before-start", "closed-after-start", "disk-full"])
@pytest.mark.parametrize("command", list(PRINTING))
def test_a_lost_result_is_an_error_on_stderr(tmp_path, command, how):
    argv = [str(a) for a in PRINTING[command]]
    kw = dict(stderr=subprocess.PIPE, text=True, timeout=120, cwd=tmp_path)
    if how == "closed-before-start":           # Python starts without a sys.stdout
        proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", *argv], preexec_fn=_close_fd_1, **kw)
    elif how == "closed-after-start":          # sys.stdout exists, its descriptor is gone
        proc = subprocess.run([sys.executable, "-c", CLOSE_AFTER_START, *argv], **kw)
    else:
        if not os.path.exists("/dev/full"):
            pytest.skip("no /dev/full")
        with open("/dev/full", "w") as full:
            proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", *argv], stdout=full, **kw)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and "Exception ignored" not in proc.stderr, proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ") and "the result (" in last and "was not written" in last, last


@pytest.mark.parametrize("command", list(PRINTING))
def test_a_reader_that_goes_away_is_not_an_error(tmp_path, command):
    """`foon-opt ... | head`: the reader took what it wanted; the rest is dropped quietly."""
    r, w = os.pipe()
    os.close(r)
    try:
        proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", *map(str, PRINTING[command])], stdout=w,
                              stderr=subprocess.PIPE, text=True, timeout=120, cwd=tmp_path)
    finally:
        os.close(w)
    assert proc.returncode == 0 and "error" not in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_no_file_opened_later_takes_the_closed_descriptor(tmp_path):
    """With fd 1 closed, the next file opened would get 1 and receive stdout: it must not."""
    tree = tmp_path / "tree.txt"
    proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", "retrieve", "--goal", "tea cup", "-o", tree],
                          preexec_fn=_close_fd_1, stderr=subprocess.PIPE, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 2 and "was not written" in proc.stderr
    assert tree.read_text().startswith("//\n") and "method" not in tree.read_text()


def test_read_text_refuses_a_missing_file_with_what_was_expected(tmp_path):
    with pytest.raises(ParseError, match="no such file; expected a thing"):
        read_text(tmp_path / "nope", "a thing")


@pytest.mark.parametrize("option", ["--kitchen", "--goals"])
def test_dash_reads_a_kitchen_or_goals_file_from_standard_input(tmp_path, option):
    """The JSON hint for odd states once read the file a second time, which left standard input
    empty ('<stdin>: empty file'): the file is read once."""
    from foon_opt.defaults import default_paths

    paths = default_paths()
    args = {"--foon": paths["foon"], "--kitchen": paths["kitchen"], "--goals": paths["goals"], option: "-"}
    given = paths["kitchen" if option == "--kitchen" else "goals"]
    proc = subprocess.run([sys.executable, "-m", "foon_opt.cli", "retrieve", *[str(x) for kv in args.items() for x in kv],
                           "--goal", "tea cup", "--method", "h2", "-q"], input=given.read_text(),
                          capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 0 and "status    feasible" in proc.stdout, proc.stderr
