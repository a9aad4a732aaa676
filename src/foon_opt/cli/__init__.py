"""The foon-opt command line: one thin module per group of subcommands.

Results go to stdout, notes and warnings to stderr. The exit status is mapped once, in
:mod:`.common`. Only foon_opt's own errors (bad input) become an ``error:`` line and exit 2;
anything else is a bug and keeps its traceback.
"""
from __future__ import annotations

import argparse
import os
import sys

from . import analyse, beyond, demo, draw, inspect, retrieve
from .common import EXIT_BAD_INPUT, Console

GROUPS = (inspect, retrieve, analyse, beyond, draw, demo)


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("foon-opt")
    except metadata.PackageNotFoundError:  # pragma: no cover - running from a plain checkout
        return "unknown"


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="foon-opt", description="Task-tree retrieval from FOON knowledge graphs: "
                                 "the paper's searches, a validator, and provably optimal trees.")
    ap.add_argument("--version", action="version", version=f"foon-opt {_version()}")
    quiet = argparse.ArgumentParser(add_help=False)
    quiet.add_argument("-q", "--quiet", action="store_true", help="nothing on stderr but errors")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    real = sub.add_parser

    def add_parser(name, **kw):
        return real(name, parents=[quiet], **kw)

    sub.add_parser = add_parser
    for group in GROUPS:
        group.add_parsers(sub, argparse.RawDescriptionHelpFormatter)
    return ap


def main(argv: list[str] | None = None) -> int:
    from ..errors import FoonError

    args = build_parser().parse_args(argv)
    console = Console(getattr(args, "quiet", False))
    try:
        return args.run(args, console)
    except BrokenPipeError:
        # The reader went away (``| head``): say so once, and keep Python quiet at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except FoonError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
