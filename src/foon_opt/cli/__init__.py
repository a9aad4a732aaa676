"""The foon-opt command line: one thin module per group of subcommands.

Results go to stdout, notes and warnings to stderr. The exit status is mapped once, in
:mod:`.common`. Only foon_opt's own errors (bad input) become an ``error:`` line and exit 2;
anything else is a bug and keeps its traceback.
"""
from __future__ import annotations

import argparse
import os
import re
import sys

from .. import timing
from . import analyse, beyond, demo, draw, inspect, retrieve
from .common import EXIT_BAD_INPUT, Console

GROUPS = (inspect, retrieve, analyse, beyond, draw, demo)


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("foon-opt")
    except metadata.PackageNotFoundError:  # pragma: no cover - running from a plain checkout
        return "unknown"


def positionals(usage: str) -> str:
    """``usage`` without its options: every top-level ``[-...]`` group goes, with what it nests;
    the positionals stay, optional ones (``[FILE ...]``) too.

    >>> positionals("usage: foon-opt info [-h] [--foon FILE [FILE ...]] [FILE ...]")
    'usage: foon-opt info [FILE ...]'
    """
    kept, depth, group = [], 0, ""
    for ch in " ".join(usage.split()):
        if depth:
            group += ch
            depth += (ch == "[") - (ch == "]")
            if not depth and not group.startswith("[-"):
                kept.append(group)
        elif ch == "[":
            depth, group = 1, ch
        else:
            kept.append(ch)
    return " ".join("".join(kept).split())


class Parser(argparse.ArgumentParser):
    """argparse with a one-line usage before an error: the full usage of ``retrieve`` is 19
    lines, which pushed the one line that says what went wrong out of sight."""

    #: The command line being parsed (set by :func:`parse`), to name an option the error is about.
    argv: list[str] = []

    def error(self, message: str):
        known = self._option_string_actions
        unknown = [a for a in self.argv if a.startswith("-") and a.split("=", 1)[0] not in known]
        missing = message.startswith("the following arguments are required: COMMAND")
        # "foon-opt --goal x retrieve": argparse takes the option's value for the command
        bad = re.match(r"argument COMMAND: invalid choice: '(.*?)'", message)
        taken = bad is not None and unknown and bad.group(1) in self.argv and \
            self.argv.index(unknown[0]) < self.argv.index(bad.group(1))
        if unknown and (missing or taken):   # argparse kept them for later, then complained of the command
            message = (f"unrecognized arguments: {' '.join(unknown)}; give a command, its options after it "
                       "(foon-opt --help lists the commands)")
        usage = self.format_usage()
        if usage.count("\n") > 3:
            usage = f"{positionals(usage)} [options] (all of them: {self.prog} --help)\n"
        self.exit(EXIT_BAD_INPUT, f"{usage}{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    ap = Parser(prog="foon-opt", description="Task-tree retrieval from FOON knowledge graphs: "
                                 "the paper's searches, a validator, and provably optimal trees.")
    ap.add_argument("--version", action="version", version=f"foon-opt {_version()}")
    # -q and --times also before the subcommand (their own dests: a subcommand's defaults would
    # overwrite a value set here)
    ap.add_argument("-q", "--quiet", dest="quiet_first", action="store_true", help="nothing on stderr but errors")
    ap.add_argument("--times", dest="times_first", action="store_true", help="print measured times")
    quiet = Parser(add_help=False)
    quiet.add_argument("-q", "--quiet", action="store_true", help="nothing on stderr but errors")
    quiet.add_argument("--times", action="store_true", help="print measured times (search ms, seconds in JSON "
                       "and summaries); without it the same input gives the same output, byte for byte")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    real = sub.add_parser

    def add_parser(name, **kw):
        p = real(name, parents=[quiet], **kw)
        p.set_defaults(parser=p)          # its own usage line for its own errors (see parse)
        return p

    sub.add_parser = add_parser
    for group in GROUPS:
        group.add_parsers(sub, argparse.RawDescriptionHelpFormatter)
    return ap


class _Stdout:
    """``sys.stdout`` for one command: writes pass through until the stream fails, then the
    rest of the result is counted, not written, so the command still finishes its other work
    (files it writes) and :func:`main` can say what was lost.

    Three ways stdout fails. A reader that went away (``foon-opt ... | head``: EPIPE) took what
    it wanted: the rest is dropped quietly and the exit status stays the command's own, as
    with ``head`` itself. A closed descriptor (``foon-opt ... >&-``; Python then has no
    ``sys.stdout`` at all) or a failing one (``> /dev/full``: ENOSPC, EIO) loses the result:
    :func:`main` prints an ``error:`` line on stderr and exits 2.
    """

    def __init__(self, stream, closed: bool = False):
        self.stream = stream
        self.broken = "standard output is closed" if closed or stream is None else ""
        self.pipe_gone = False
        self.lost = 0

    def _failed(self, e: OSError) -> None:
        if isinstance(e, BrokenPipeError):
            self.pipe_gone = True
        elif not self.broken:
            self.broken = f"cannot write to standard output ({e.strerror or e})"
        # Later flushes (at interpreter exit too) must not fail again: point fd 1 at /dev/null.
        _occupy(1, force=True)

    def write(self, text: str) -> int:
        if self.broken or self.pipe_gone:
            self.lost += len(text)
            return len(text)
        try:
            return self.stream.write(text)
        except OSError as e:
            self._failed(e)
            self.lost += len(text)
            return len(text)

    def flush(self) -> None:
        if self.broken or self.pipe_gone:
            return
        try:
            self.stream.flush()
        except OSError as e:
            self._failed(e)
            self.lost += 1            # something buffered is gone

    def isatty(self) -> bool:
        return not (self.broken or self.pipe_gone) and self.stream.isatty()

    def __getattr__(self, name):      # encoding, fileno, ... of the real stream
        return getattr(self.stream, name)


def _occupy(fd: int, force: bool = False) -> bool:
    """Put /dev/null on descriptor ``fd`` when it is closed (or always, with ``force``), so that
    no file opened later gets 0, 1 or 2 and receives output meant for the terminal. True when
    ``fd`` was closed."""
    try:
        os.fstat(fd)
        closed = False
    except OSError:
        closed = True
    if closed or force:
        null = os.open(os.devnull, os.O_RDWR)
        if null != fd:
            os.dup2(null, fd)
            os.close(null)
    return closed


def parse(ap: argparse.ArgumentParser, argv: list[str] | None) -> argparse.Namespace:
    """The options; an option the subcommand does not know is refused with the subcommand's
    usage line (argparse's own check would print the top-level one)."""
    ap.argv = list(sys.argv[1:] if argv is None else argv)
    args, extra = ap.parse_known_args(argv)
    if extra:
        args.parser.error(f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv: list[str] | None = None) -> int:
    from ..errors import FoonError
    from ..io.files import Unwritable, reader_warnings

    _, stdout_closed, stderr_closed = (_occupy(fd) for fd in (0, 1, 2))
    real_stdout, real_stderr = sys.stdout, sys.stderr
    if sys.stderr is None or stderr_closed:     # print(file=None) would go to stdout
        sys.stderr = open(os.devnull, "w")
    out = _Stdout(real_stdout, stdout_closed)
    sys.stdout = out
    try:
        args = parse(build_parser(), argv)
        console = Console(getattr(args, "quiet", False) or args.quiet_first)
        timing.show(getattr(args, "times", False) or args.times_first)
        try:
            with reader_warnings(console.quirk):     # a tree file's warnings too, grouped and quiet-able
                try:
                    code = args.run(args, console)
                finally:
                    console.flush()
        except Unwritable as e:
            where = getattr(args, "output", None) or getattr(args, "out_dir", None) or "standard output"
            print(f"error: {where}: {e}", file=sys.stderr)
            code = EXIT_BAD_INPUT
        except FoonError as e:
            print(f"error: {e}", file=sys.stderr)
            code = EXIT_BAD_INPUT
        out.flush()
        if out.broken and out.lost:
            print(f"error: {out.broken}: the result ({out.lost:,} characters) was not written; redirect "
                  "standard output to a file (or give -o FILE where the command takes one)", file=sys.stderr)
            return EXIT_BAD_INPUT
        return code
    finally:
        timing.show(True)                 # the API's default again (tests call main in one process)
        if sys.stderr is not real_stderr:
            sys.stderr.close()
        sys.stdout, sys.stderr = real_stdout, real_stderr


if __name__ == "__main__":
    sys.exit(main())
