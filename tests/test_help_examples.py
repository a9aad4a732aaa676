"""Every example in every subcommand's --help runs, from an empty folder, as it is written, and
gives the same output when it runs again."""
from __future__ import annotations

import argparse
import re
import shlex

from conftest import SHARED, need_shared, run_cli
from foon_opt.cli import build_parser


def _examples() -> list[tuple[str, list[str]]]:
    ap = build_parser()
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    found = []
    for name, p in sub.choices.items():
        for line in (p.epilog or "").splitlines():
            m = re.match(r"^(?:example:)?\s*foon-opt (.+?)(?:\s{2,}\(.*\))?$", line)
            if m:
                found.append((name, shlex.split(m.group(1))))
    return found


def test_every_help_example_runs(capsys, tmp_path, monkeypatch):
    need_shared("foon", "course-2021-10")
    monkeypatch.chdir(tmp_path)
    examples = _examples()
    assert {name for name, _ in examples} >= {"info", "validate", "retrieve", "compare", "explain", "pareto",
                                              "render", "export", "demo"}
    # the examples that write the trees the others read run first
    examples.sort(key=lambda e: e[0] != "retrieve")
    for name, argv in examples:
        argv = [a.replace("../shared", str(SHARED)) for a in argv]
        rc, out, err = run_cli(capsys, *argv)
        assert "Traceback" not in err and not err.startswith("error:") and "\nerror:" not in err, (argv, err)
        assert rc in (0, 1), (argv, rc, err[-500:])
        # and again: the same output, byte for byte (measured times are only shown with --times)
        assert run_cli(capsys, *argv)[:2] == (rc, out), argv
