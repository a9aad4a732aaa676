"""The cache of read FOONs (foon_opt.io.cache): the same FOON and warnings as a parse, a changed
file parsed again, a corrupt, hostile or unreachable cache ignored with one warning."""
from __future__ import annotations

import json
import os
import stat
import zlib

import pytest

from foon_opt.defaults import models_dir
from foon_opt.io import cache
from foon_opt.io.foonfile import read_foon

UNIT = "O\tbowl\nS\tempty\nO\tegg\nS\twhole\nM\tcrack\nO\tbowl\nS\tcontains\t{egg}\n//\n"
NO_OUTPUT = "O\tcup\nS\tempty\nM\tlook\n//\n"


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("FOON_OPT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("FOON_OPT_CACHE", raising=False)
    cache.forget_warnings()
    yield tmp_path
    cache.forget_warnings()


def entries(folder):
    d = folder / "cache"
    return sorted(d.iterdir()) if d.is_dir() else []


def same(a, b):
    assert [o.lines for o in a.objects] == [o.lines for o in b.objects]
    assert [(o.label, o.oid, o.identity) for o in a.objects] == [(o.label, o.oid, o.identity) for o in b.objects]
    assert a.units == b.units
    for u, v in zip(a.units, b.units):
        assert [(o.lines, o.oid) for o in u.inputs + u.outputs] == [(o.lines, o.oid) for o in v.inputs + v.outputs]
        assert (u.input_moving, u.output_moving, u.times, u.source, u.motion_id, u.input_marks, u.output_marks) == \
            (v.input_moving, v.output_moving, v.times, v.source, v.motion_id, v.input_marks, v.output_marks)
    assert (a.unit_inputs, a.unit_outputs, a.producers, a.consumers) == \
        (b.unit_inputs, b.unit_outputs, b.producers, b.consumers)
    assert (a.goals, a.goal_files, a.sources, a.dialects, a.identity, a.duplicates_dropped) == \
        (b.goals, b.goal_files, b.sources, b.dialects, b.identity, b.duplicates_dropped)


def test_a_hit_is_the_parse_with_its_warnings(folder):
    f = folder / "f.txt"
    f.write_text(UNIT + NO_OUTPUT + UNIT)
    said = [], [], []
    parsed = read_foon(f, warn=said[0].append)
    first = read_foon(f, warn=said[1].append, cache=True)
    assert len(entries(folder)) == 1
    hit = read_foon(f, warn=said[2].append, cache=True)
    assert said[0] == said[1] == said[2] and any("no output objects" in w for w in said[0])
    same(parsed, first)
    same(parsed, hit)
    assert hit.duplicates_dropped == 1


def test_models_and_official_files_round_trip(folder):
    same(read_foon(models_dir() / "foon.txt"), read_foon(models_dir() / "foon.txt", cache=True))
    same(read_foon(models_dir() / "foon.txt"), read_foon(models_dir() / "foon.txt", cache=True))
    official = folder / "o.txt"
    official.write_text("O1\tbowl\t0\nS2\tempty\nO3\tegg\t1\tgoal!\nM4\tcrack\t0:01\t0:02\nO1\tbowl\t0\nS5\tcontains"
                        "\t{egg}\n//\n")
    for _ in range(2):
        same(read_foon(official, warn=lambda m: None), read_foon(official, warn=lambda m: None, cache=True))


def test_a_changed_file_is_parsed_again(folder):
    f = folder / "f.txt"
    f.write_text(UNIT)
    assert read_foon(f, cache=True).n_units == 1
    f.write_text(UNIT + UNIT.replace("crack", "break"))
    assert read_foon(f, cache=True).n_units == 2
    assert len(entries(folder)) == 2


def test_off_switch_writes_nothing(folder, monkeypatch):
    monkeypatch.setenv("FOON_OPT_CACHE", "0")
    f = folder / "f.txt"
    f.write_text(UNIT)
    assert read_foon(f, cache=True).n_units == 1
    assert entries(folder) == []


@pytest.mark.parametrize("damage", ["truncate", "garbage", "flip", "empty"])
def test_a_corrupt_entry_is_parsed_and_said_once(folder, damage):
    f = folder / "f.txt"
    f.write_text(UNIT)
    read_foon(f, cache=True)
    (entry,) = entries(folder)
    data = entry.read_bytes()
    entry.write_bytes({"truncate": data[: len(data) // 2], "garbage": os.urandom(len(data)),
                       "flip": data[:-3] + bytes([data[-3] ^ 0xFF]) + data[-2:], "empty": b""}[damage])
    said = []
    for _ in range(3):
        foon = read_foon(f, warn=said.append, cache=True)
        assert foon.n_units == 1 and foon.units[0].motion == "crack"
    assert len(said) <= 1
    if damage != "empty":
        assert len(said) == 1 and "parsed instead" in said[0]


def rewrite(entry, change):
    """A hostile entry: its tables changed and its hash made to match."""
    data = entry.read_bytes()
    m = len(b"FOONOPT-CACHE\n")
    n = int(data[m:m + 16])
    head = json.loads(data[m + 16:m + 16 + n])
    import numpy as np
    start = m + 16 + n + (-(m + 16 + n) % 8)
    flat = np.frombuffer(data[start:], dtype=head["dtype"]).copy()
    change(head, flat)
    blob = flat.astype(head["dtype"]).tobytes()
    head["blob_crc32"] = zlib.crc32(blob)
    h = json.dumps(head, separators=(",", ":")).encode()
    pad = -(m + 16 + len(h)) % 8
    entry.write_bytes(data[:m] + f"{len(h):016d}".encode() + h + b" " * pad + blob)


def out_of_range(head, flat):
    at, size = head["spans"]["in_node"]
    flat[at] = 10 ** 9


def negative(head, flat):
    at, size = head["spans"]["objects"]
    flat[at] = -5


def bad_strings(head, flat):
    head["strings"] = [{"x": 1}]


def deep(head, flat):
    head["sources"] = [[[[["x"]]]]]


@pytest.mark.parametrize("change", [out_of_range, negative, bad_strings, deep])
def test_a_hostile_entry_is_refused(folder, change):
    f = folder / "f.txt"
    f.write_text(UNIT)
    read_foon(f, cache=True)
    (entry,) = entries(folder)
    rewrite(entry, change)
    said = []
    assert read_foon(f, warn=said.append, cache=True).units[0].motion == "crack"
    assert len(said) == 1 and "cannot be used" in said[0]


def test_an_entry_others_may_write_is_not_used(folder):
    f = folder / "f.txt"
    f.write_text(UNIT)
    read_foon(f, cache=True)
    (entry,) = entries(folder)
    entry.chmod(entry.stat().st_mode | stat.S_IWOTH)
    said = []
    assert read_foon(f, warn=said.append, cache=True).n_units == 1
    assert len(said) == 1 and "writable by no one else" in said[0]


def test_an_unwritable_cache_folder_is_said_once(folder, monkeypatch):
    blocker = folder / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("FOON_OPT_CACHE_DIR", str(blocker / "cache"))
    f = folder / "f.txt"
    f.write_text(UNIT)
    said = []
    for _ in range(2):
        assert read_foon(f, warn=said.append, cache=True).n_units == 1
    assert len(said) == 1 and "cannot write the cache" in said[0]


def test_workspace_and_cli_load_through_the_cache(folder, capsys):
    from foon_opt import load
    from foon_opt.cli import main

    a = load("models")
    assert len(entries(folder)) == 1
    b = load("models")
    assert a.retrieve("tea cup", method="h2").unit_ids == b.retrieve("tea cup", method="h2").unit_ids
    assert main(["retrieve", "--goal", "tea cup", "--method", "h2"]) == 0
    kept = entries(folder)
    assert 1 <= len(kept) <= 2            # the CLI may name the same files by another path
    assert main(["retrieve", "--goal", "tea cup", "--method", "h2", "--no-cache"]) == 0
    assert entries(folder) == kept


@pytest.mark.parametrize("how", ["symlink", "hardlink"])
def test_a_planted_link_is_never_written_through(folder, how):
    f = folder / "f.txt"
    f.write_text(UNIT)
    read_foon(f, cache=True)
    (entry,) = entries(folder)
    victim = folder / "victim.txt"
    victim.write_text("precious\n")
    entry.unlink()
    (entry.symlink_to if how == "symlink" else entry.hardlink_to)(victim)
    said = []
    assert read_foon(f, warn=said.append, cache=True).n_units == 1
    assert victim.read_text() == "precious\n"
    assert read_foon(f, warn=said.append, cache=True).n_units == 1       # a fresh entry took its place
    assert entry.is_file() and not entry.is_symlink() and entry.stat().st_nlink == 1


def test_a_large_foon_is_parsed_each_time_not_kept(folder, monkeypatch):
    """Above MAX_CACHED_UNITS units no entry is written (there it saves nothing), and the
    reading is the parse's."""
    monkeypatch.setattr(cache, "MAX_CACHED_UNITS", 10)
    path = models_dir() / "foon.txt"
    first = read_foon(path, cache=True)
    assert first.n_units > 10 and entries(folder) == []
    same(read_foon(path, cache=True), read_foon(path))
    assert entries(folder) == []


def test_an_edit_that_keeps_size_and_mtime_is_parsed_again(folder):
    """The key is the files' bytes, not their size or times: a one-byte edit that keeps the
    size and the modification time (as a restore or a fast editor may) is still seen."""
    f = folder / "f.txt"
    f.write_text(UNIT)
    before = f.stat()
    assert read_foon(f, cache=True).units[0].motion == "crack"
    f.write_text(UNIT.replace("crack", "brack"))
    os.utime(f, ns=(before.st_atime_ns, before.st_mtime_ns))
    after = f.stat()
    assert (after.st_size, after.st_mtime_ns) == (before.st_size, before.st_mtime_ns)
    assert read_foon(f, cache=True).units[0].motion == "brack"
    assert len(entries(folder)) == 2


def test_the_id_lists_are_made_on_first_use_and_equal_the_parse(folder):
    """A hit knows its sizes at once and makes each list of ids when it is first read; each is
    the parse's (units holding an object twice on a side included)."""
    twice = "O\tbowl\nS\tempty\nO\tbowl\nS\tempty\nO\tegg\nS\twhole\nM\tcrack\nO\tbowl\nS\tcontains\t{egg}\n" \
            "O\tbowl\nS\tcontains\t{egg}\n//\n"
    f = folder / "f.txt"
    f.write_text(UNIT + twice + UNIT.replace("crack", "beat") + NO_OUTPUT)
    parsed = read_foon(f, warn=lambda m: None)
    read_foon(f, warn=lambda m: None, cache=True)
    hit = read_foon(f, warn=lambda m: None, cache=True)
    assert (hit.n_units, hit.n_objects) == (parsed.n_units, parsed.n_objects)
    assert not {"unit_inputs", "unit_outputs", "producers", "consumers"} & set(vars(hit))
    assert hit.consumers == parsed.consumers and "producers" not in vars(hit)
    same(parsed, hit)
    assert (hit.n_units, hit.n_objects) == (parsed.n_units, parsed.n_objects)


def test_ids_beyond_int32_round_trip(folder):
    """Object, state and motion ids of an official file that need 64 bits: the entry keeps
    them as int64 (otherwise int32)."""
    big = 1 << 40
    f = folder / "o.txt"
    f.write_text(f"O{big}\tbowl\t0\nS{big + 1}\tempty\nO3\tegg\t1\nM{big + 2}\tcrack\t0:01\t0:02\nO{big}\tbowl\t0\n"
                 "S5\tcontains\t{egg}\n//\n")
    parsed = read_foon(f, warn=lambda m: None)
    read_foon(f, warn=lambda m: None, cache=True)
    (entry,) = entries(folder)
    data = entry.read_bytes()
    m = len(b"FOONOPT-CACHE\n")
    assert json.loads(data[m + 16:m + 16 + int(data[m:m + 16])])["dtype"] == "<i8"
    hit = read_foon(f, warn=lambda m: None, cache=True)
    same(parsed, hit)
    assert max(o.oid for o in hit.objects) == big


def test_an_earlier_files_own_error_comes_first(folder):
    """Two broken files: the first one's error is said, as when the text was read first."""
    bad = folder / "a.txt"
    bad.write_bytes(b"O\tbowl\xff\n")
    with pytest.raises(Exception) as cached:
        read_foon([bad, folder / "missing.txt"], cache=True)
    with pytest.raises(Exception) as parsed:
        read_foon([bad, folder / "missing.txt"])
    assert "not UTF-8" in str(cached.value) and str(cached.value) == str(parsed.value)
    assert entries(folder) == []


def test_rows_are_the_plain_slices():
    """cacheformat's rows of a flat table (grouped by length, zipped, put back): the plain
    slices, for empty tables, empty rows and rows of many lengths."""
    import numpy as np

    from foon_opt.io.cacheformat import rows_of

    rng = np.random.default_rng(7)
    for n in (0, 1, 2, 50, 500):
        lengths = rng.choice([0, 1, 1, 2, 3, 9, 40], size=n)
        ptr = np.concatenate(([0], np.cumsum(lengths))).astype(np.int64)
        flat = rng.integers(0, 1000, size=int(ptr[-1])).astype(np.int32)
        f, p = flat.tolist(), ptr.tolist()
        assert rows_of(flat, ptr) == [tuple(f[a:b]) for a, b in zip(p, p[1:])]
