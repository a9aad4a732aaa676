"""What every subcommand shares: option groups (built once), loading, goals, limits, exit codes
(what the options ask beyond one plain goal is read in :mod:`.asked`).

Exit status, one map for every command: 0 a tree (or the tree runs), 1 no tree (or it cannot
run), 2 bad input, 3 time limit with no tree, 4 a picture was asked for but Graphviz is
missing (DOT written instead), 5 every solver failed.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
from collections import defaultdict

from ..errors import InputError
from ..identity import IDENTITIES
from ..io.foonfile import FORMATS as FOON_FORMATS
from ..io.foonfile import TREE_FORMATS
from ..planning.status import Status
from ..semantics import Semantics

EXIT_OK, EXIT_NO_TREE, EXIT_BAD_INPUT, EXIT_TIME_LIMIT, EXIT_NO_GRAPHVIZ, EXIT_SOLVER_ERROR = 0, 1, 2, 3, 4, 5
# a tree that cannot run is shown, but no usable tree came back
_EXIT = {Status.TIME_LIMIT_NO_TREE: EXIT_TIME_LIMIT, Status.SOLVER_ERROR: EXIT_SOLVER_ERROR,
         Status.CANNOT_RUN: EXIT_NO_TREE}

SEMANTICS = tuple(s.value for s in Semantics)
H2_COUNTS = ("paper", "inputs")
#: The choices of the options, for the subcommand modules.
CHOICES = {"semantics": SEMANTICS, "identity": IDENTITIES, "format": FOON_FORMATS, "tree_format": TREE_FORMATS,
           "h2_count": H2_COUNTS}


def exit_code(status: Status) -> int:
    """The exit status of one result."""
    return _EXIT.get(status, EXIT_OK if status.has_tree else EXIT_NO_TREE)


def worst_exit(statuses) -> int:
    """The exit status of a batch: 0 when every goal has a tree, else the most serious failure."""
    codes = {exit_code(s) for s in statuses}
    for code in (EXIT_SOLVER_ERROR, EXIT_TIME_LIMIT, EXIT_NO_TREE):
        if code in codes:
            return code
    return EXIT_OK


# -- stderr: notes and warnings ------------------------------------------------------------------

class Console:
    """Notes and warnings for stderr: data-quirk warnings once per file and kind, with a count;
    ``quiet`` keeps everything but errors off stderr."""

    _LINE = re.compile(r"^(?P<file>.*?):(?P<line>\d+): (?P<what>.*)$")
    # the values in a warning (quoted texts and numbers): warnings that differ only in them are one kind
    _VALUE = re.compile(r"('[^']*'|\d+)")

    def __init__(self, quiet: bool = False):
        self.quiet = quiet
        self.quirks: dict[tuple[str, str], list[tuple[str, str]]] = defaultdict(list)

    def note(self, message: str) -> None:
        if not self.quiet:
            print(message, file=sys.stderr)

    def error(self, message: str) -> None:
        """What makes the command fail (its exit status not 0) while it still finishes: printed
        even under ``quiet``, which silences notes and progress, not errors."""
        print(f"error: {message}", file=sys.stderr)

    def quirk(self, message: str) -> None:
        """A reader's warning: collected, and printed by :meth:`flush` grouped by file and kind."""
        m = self._LINE.match(message)
        if m is None:
            self.quirks[(message, "")].append(("", ""))
        else:
            self.quirks[(m["file"], self._VALUE.sub("#", m["what"]))].append((m["line"], m["what"]))

    @classmethod
    def grouped(cls, hits: list[tuple[str, str]]) -> str:
        """Warnings of one kind as one: their lines (the first five), each with its own values
        where the values differ, then the message with those values left out ("…").

        >>> Console.grouped([("9", "field 5 'more' of the O line ignored"), ("25", "field 6 'x' of the O line ignored")])
        "2 times (lines 9 (5 'more'), 25 (6 'x')): field … of the O line ignored"
        >>> Console.grouped([("3", "unit 'cut' has no outputs"), ("8", "unit 'cut' has no outputs")])
        "2 times (lines 3, 8): unit 'cut' has no outputs"
        """
        # one kind: the same texts around the values (even places), as many values (odd places)
        parts = [cls._VALUE.split(what) for _, what in hits]
        differs = [i % 2 == 1 and len({p[i] for p in parts}) > 1 for i in range(len(parts[0]))]
        # a slot: a run of differing values with nothing but blanks between them, said as one "…"
        slots: list[list[int]] = []
        message: list[str] = []
        for i, text in enumerate(parts[0]):
            if not differs[i]:
                message.append(text)
            elif slots and slots[-1][-1] == i - 2 and not parts[0][i - 1].strip():
                message.pop()
                slots[-1] += [i - 1, i]
            else:
                slots.append([i])
                message.append("…")
        own = ["" if not slots else " (" + ", ".join("".join(p[j] for j in slot) for slot in slots) + ")"
               for p in parts]
        lines = ", ".join(f"{line}{o}" for (line, _), o in zip(hits[:5], own)) + (", ..." if len(hits) > 5 else "")
        return f"{len(hits)} times (lines {lines}): {''.join(message)}"

    def flush(self) -> None:
        for (file, kind), hits in self.quirks.items():
            if not kind:
                self.note(f"warning: {file}")
            elif len(hits) == 1:
                self.note(f"warning: {file}:{hits[0][0]}: {hits[0][1]}")
            else:
                self.note(f"warning: {file}: {self.grouped(hits)}")
        self.quirks.clear()


#: The library's messages name its keywords (``buyable='unproduced'``); the command line names
#: the option that does the same: (command, option) by keyword text.
CLI_WORDS = {"buyable='unproduced'": ("explain", "--buyable unproduced")}


def cli_words(message: str, here: str) -> str:
    """``message`` in the command line's words, printed by the command ``here`` (an option of
    another command is named with that command).

    >>> cli_words("buyable='unproduced' also allows it", "explain")
    '--buyable unproduced also allows it'
    >>> cli_words("buyable='unproduced' also allows it", "retrieve")
    'foon-opt explain --buyable unproduced also allows it'
    """
    for api, (command, option) in CLI_WORDS.items():
        message = message.replace(api, option if command == here else f"foon-opt {command} {option}")
    return message


def dump(obj) -> None:
    """JSON on stdout (measured times only with ``--times``: :mod:`foon_opt.timing`)."""
    from ..timing import without_times

    sys.stdout.write(json.dumps(without_times(obj), indent=2, sort_keys=False) + "\n")


# -- argument types ------------------------------------------------------------------------------

def _number(convert, ok, what: str):
    """An argparse type: ``convert`` the text, and refuse values ``ok`` rejects, saying ``what``."""
    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not ok(value):
            raise argparse.ArgumentTypeError(f"expected {what}, got {text}")
        return value
    return parse


positive_float = _number(float, lambda v: math.isfinite(v) and v > 0, "a positive number of seconds")
positive_int = _number(int, lambda v: v >= 1, "a whole number of at least 1")
fraction = _number(float, lambda v: math.isfinite(v) and 0 <= v < 1, "a number in [0, 1)")
nonnegative_int = _number(int, lambda v: v >= 0, "a whole number of at least 0")
probability = _number(float, lambda v: math.isfinite(v) and 0 < v <= 1, "a number in (0, 1]")


def label(text: str) -> str:
    """An argparse type for an object's label: blank (``''``, ``'   '``) is refused alike, as a
    usage error, not looked up as a label (compare read an empty --goal as no --goal at all).

    >>> label("  whipped cream ")
    'whipped cream'
    """
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expected an object's label (e.g. 'whipped cream'), got {text!r}")
    return text.strip()


# -- option groups ---------------------------------------------------------------------------------

def add_data(p: argparse.ArgumentParser, *, foon: bool = True, goal: str = "one", semantics: str = "course",
             profile: bool = True, format_flag: str = "--format") -> None:
    """The data set, the goal and the semantics. ``goal``: ``one`` (required), ``optional``,
    ``many`` (``--goal`` optional, ``--all-goals``)."""
    g = p.add_argument_group("data (a folder, or its parts; nothing given: the embedded models/)")
    if foon:
        g.add_argument("--data", metavar="DIR", help="a data folder: FOON.txt (or subgraph files), kitchen.json, "
                       "goal_nodes.json, motion.txt, utensils.txt; 'models' is the embedded demo data")
        g.add_argument("--foon", nargs="+", metavar="FILE", help="FOON file(s) or folder(s) of subgraphs")
        g.add_argument(format_flag, dest="format", default="auto", choices=FOON_FORMATS,
                       help="force the FOON format (default: detect)")
        g.add_argument("--identity", choices=IDENTITIES, help="how objects are compared (default: the FOON "
                       "file's own rule: official for files with ids, course for course files)")
        g.add_argument("--official-loader-quirks", action="store_true", dest="quirks",
                       help="read official files as the official FOON loader does (a unit without outputs "
                       "takes in the next one)")
        g.add_argument("--no-cache", action="store_true", help="parse the FOON files even when the cache of "
                       "read FOONs (~/.cache/foon_opt, keyed by the files' content) holds them; FOON_OPT_CACHE=0 "
                       "turns the cache off for good")
    g.add_argument("--kitchen", metavar="FILE", help="objects on hand (a kitchen.json or kitchen.txt), or "
                   "'official' for the official default kitchen of the FOON")
    g.add_argument("--goals", metavar="FILE", help="goal_nodes.json/.txt giving the full goal objects")
    g.add_argument("--utensils", metavar="FILE", help="utensils.txt for the course semantics")
    if profile:
        g.add_argument("--profile", metavar="FILE", help="robot success rates, motion<TAB>rate lines")
    if goal == "many":
        g.add_argument("--goal", action=GoalAction, type=label, metavar="LABEL", help="the goal object's label (repeat it for "
                       "a meal: one tree that makes every goal)")
    elif goal != "none":
        g.add_argument("--goal", required=goal == "one", type=label, metavar="LABEL", help="the goal object's label" + (
            "" if goal == "one" else " (default: the one object the tree file marks as its goal)"))
    if goal != "none":
        g.add_argument("--state", action="append", metavar="STATE", help="narrow the goal by a state (repeatable)")
        g.add_argument("--container", metavar="LABEL", help="narrow the goal by its container")
    if goal == "many":
        g.add_argument("--all-goals", action="store_true",
                       help="every goal of --goals, or else every goal-marked object of the FOON")
        g.add_argument("--all-of", action="store_true", dest="all_of",
                       help="a meal of every goal of --goals: one tree that makes them all")
    p.set_defaults(parser=p)
    p.add_argument("--semantics", default=semantics, choices=SEMANTICS,
                   help=f"which inputs a unit needs (default: {semantics})")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")


class GoalAction(argparse.Action):
    """``--goal`` given once or more: ``args.goal`` is the first label, ``args.goal_list`` all of
    them (several make a meal)."""

    def __call__(self, parser, namespace, values, option_string=None):
        if getattr(namespace, "goal_list", None) is None:
            namespace.goal_list = []
        namespace.goal_list.append(values)
        namespace.goal = namespace.goal_list[0]


def add_beyond(p: argparse.ArgumentParser, *, human: bool = True, substitutes: bool = True) -> None:
    """A human sharing the work, and substitutes for what the kitchen lacks (``--method ilp``)."""
    g = p.add_argument_group("robot and human, substitutes (exact: --method ilp)")
    if human:
        g.add_argument("--human-costs", metavar="FILE", help="a human's cost per motion: motion<TAB>cost lines, "
                       "'*' for the default, an optional third column the human's success rate (else 1)")
        g.add_argument("--max-human", type=nonnegative_int, metavar="H",
                       help="the most reliable tree with at most H steps done by the human")
        g.add_argument("--min-reliability", type=probability, metavar="R",
                       help="the least human cost with reliability at least R")
    if substitutes:
        g.add_argument("--substitutes", metavar="FILE", help="object<TAB>substitute<TAB>penalty lines: a kitchen "
                       "object may stand in for one the kitchen lacks, the penalty added to the objective")


def add_method(p: argparse.ArgumentParser, default: str | None = "iddfs") -> None:
    """The retriever and its options."""
    from ..retrieval.names import METHODS, OBJECTIVES

    g = p.add_argument_group("method")
    g.add_argument("--method", default=default, choices=list(METHODS),
                   help=f"the retriever (default: {default})" if default else
                   "retrieve a tree with this method (default: none)")
    g.add_argument("--h2-count", default="paper", choices=H2_COUNTS,
                   help="Heuristic 2 counting rule (default: the paper's, inputs plus extra ingredients)")
    g.add_argument("--objective", default="units", choices=OBJECTIVES,
                   help="what --method ilp minimises (a-b: a first, then b among the a-optimal trees)")
    g.add_argument("--costs", metavar="FILE", help="motion<TAB>cost table for --objective cost")
    g.add_argument("--ilp-backend", default="auto", choices=("auto", "milp", "ihs", "reach"),
                   help="how --method ilp solves: milp (first-achiever MIP), ihs (hitting sets over LM-cut "
                        "landmarks), reach (the reachability IP, cycles cut by landmarks), auto (ihs up to "
                        "3,000 and above 30,000 relevant units, reach in between; default)")
    add_limits(g)


def add_variants(p: argparse.ArgumentParser) -> None:
    """A goal given as a pattern, and what the whole tree must avoid."""
    g = p.add_argument_group("recipe variants (a pattern: every object of --goal's label that matches)")
    g.add_argument("--with", dest="with_", action="append", metavar="ING",
                   help="the dish must contain this ingredient (repeatable)")
    g.add_argument("--without", action="append", metavar="ING", help="the dish must not contain it, and no unit "
                   "of the tree may use or make it or anything containing it (repeatable)")
    g.add_argument("--avoid-motion", dest="avoid_motions", action="append", metavar="M",
                   help="no unit of the tree may have this motion (repeatable; works with a plain --goal too)")
    g.add_argument("--patterns", metavar="FILE", help="a JSON list of patterns {\"label\", \"with\", \"without\", "
                   "\"avoid_motions\", \"states\", \"container\"}; --goal picks one label's")


def add_limits(p) -> None:
    p.add_argument("--time-limit", type=positive_float, metavar="S",
                   help="seconds for the whole query: model, bounds and solves (ilp)")
    p.add_argument("--mip-gap", type=fraction, metavar="G", help="relative gap at which the solver may stop (ilp)")


# -- loading ---------------------------------------------------------------------------------------

def load(args, console: Console, *, need_kitchen: bool = True, need_foon: bool = True):
    """The :class:`~foon_opt.workspace.Workspace` the options name; notes on what was assumed."""
    from ..io.datafolder import DataFiles
    from ..workspace import load_files

    files = DataFiles.choose(getattr(args, "data", None), foon=getattr(args, "foon", None),
                             kitchen=args.kitchen, goals=args.goals, profile=getattr(args, "profile", None),
                             utensils=args.utensils)
    try:
        ws = load_files(files, semantics=args.semantics, identity=getattr(args, "identity", None),
                        quirks=getattr(args, "quirks", False), warn=console.quirk, need_kitchen=need_kitchen,
                        need_foon=need_foon, fmt=getattr(args, "format", "auto"),
                        cache=not getattr(args, "no_cache", False))
    finally:
        console.flush()
    for n in ws.notes:
        console.note(f"note: {n}")
    return ws


def chosen_goals(args, ws) -> list[int]:
    """The goal ids the options name: ``--goal`` (narrowed), or ``--all-goals``."""
    if len(getattr(args, "goal_list", None) or []) > 1 or getattr(args, "all_of", False):
        raise InputError("several --goal (or --all-of) make a meal, which retrieve and compare take; here give one "
                         "--goal LABEL")
    if getattr(args, "all_goals", False):
        if args.goal:
            raise InputError("give either --goal LABEL or --all-goals, not both")
        return every_goal(ws, "--all-goals")
    if not args.goal:
        args.parser.error("give --goal LABEL" + (" or --all-goals" if hasattr(args, "all_goals") else ""))
    return [ws.goal_id(args.goal, args.state, args.container)]


#: What to do about a goals file naming objects the FOON lacks (every command says the same).
FIX_GOALS = "fix the goals file (each goal an object of this FOON), or name one goal with --goal LABEL"


def every_goal(ws, option: str, *, empty: str = "", fix: str = FIX_GOALS) -> list[int]:
    """The ids of every goal of the goals file (else the FOON's goal-marked objects) for ``option``.

    A goals file with a goal this FOON lacks is refused before any work, every such goal named
    with its closest labels: a batch that skipped it would look complete. ``empty`` is the
    message when there are no goals at all."""
    problem = ws.goals_problem()
    if problem:
        raise InputError(f"{option}: {problem}\n{fix}")
    goals = [ws.foon.object_id[g] for g in ws.all_goals()]
    if not goals:
        raise InputError(empty or f"{option}: no goals file given (--goals FILE) and the FOON marks no goal objects")
    return goals


def data_file(args, path: str | None) -> str | None:
    """A file option's path: as given when it exists, else the same name in the ``--data`` folder,
    else in the embedded ``models/`` (``--human-costs human-costs-course.txt`` works anywhere)."""
    from pathlib import Path

    from ..defaults import models_dir

    if path is None or Path(path).exists():
        return path
    for folder in (getattr(args, "data", None), models_dir()):
        if folder is not None and str(folder) != "models" and (Path(folder) / path).is_file():
            return str(Path(folder) / path)
    if (models_dir() / Path(path).name).is_file() and Path(path).parent.name == "models":
        return str(models_dir() / Path(path).name)
    return path


def tree_format(args, foon) -> str:
    """The tree file format: as asked, else JSON for ``-o FILE.json`` (files are read by their
    suffix: a ``.json`` file as JSON), else the FOON's own dialect."""
    asked = check_tree_output(args)
    return asked or ("official" if "official" in foon.dialects else "course")


def check_tree_output(args) -> str | None:
    """The format ``--tree-format`` and ``-o`` ask for (None: the FOON's own), or InputError for
    a text format asked into a ``.json`` file, which no reader would take back (checked before
    any work, so nothing is written)."""
    from pathlib import Path

    asked, out = getattr(args, "tree_format", None), getattr(args, "output", None)
    if out is None or Path(out).suffix.lower() != ".json":
        return asked
    if asked not in (None, "json"):
        raise InputError(f"-o {out}: a .json file is read as JSON, so a tree in the {asked} text format there "
                         f"could not be read back; name it {Path(out).stem}.txt for --tree-format {asked}, or drop "
                         "--tree-format to write the JSON tree format")
    return "json"


def tree_goals(res) -> list:
    """The goals a tree file marks: a meal's every goal, else the result's goal."""
    return list(getattr(res, "goals", None) or [res.goal])


def limits(args):
    from ..planning.limits import Limits

    return Limits(getattr(args, "time_limit", None), getattr(args, "mip_gap", None))


def variant_options(args) -> dict:
    """:func:`~foon_opt.retrieval.variants.retrieve_variants`'s options: the method's, and the
    objective and costs that rank the heuristics' trees too."""
    from ..io.profile import read_costs

    options = method_options(args)
    options.setdefault("objective", args.objective)
    options.setdefault("costs", read_costs(args.costs) if args.costs else None)
    return options


def method_options(args) -> dict:
    """The retriever's keyword options for ``args.method``."""
    if args.method == "h2":
        return {"count": args.h2_count}
    if args.method == "ilp":
        from ..io.profile import read_costs
        return {"objective": args.objective, "limits": limits(args),
                "costs": read_costs(args.costs) if args.costs else None,
                "ilp_backend": getattr(args, "ilp_backend", "auto")}
    return {}


def warn_uniform(args, ws, console: Console, rows: tuple[str, ...] | None = None) -> None:
    """Say so when a method compares success rates and there are none. ``rows``: compare's
    methods (``ilp:OBJECTIVE`` for the ILP), each row that compares rates named; else the one
    of ``--method`` and ``--objective``."""
    if not ws.profile.uniform:
        return
    asked = [(args.method, args.objective)] if rows is None else [
        (m.partition(":")[0], m.partition(":")[2] or "units") for m in rows]
    rated = [(m, o) for m, o in asked if m == "h1" or (m == "ilp" and "reliability" in o)]
    if not rated:
        return
    if rows is not None:
        names = [m if m == "h1" else f"ilp:{o}" for m, o in rated]
        what = f"the {' and '.join(dict.fromkeys(names))} {'row has' if len(set(names)) == 1 else 'rows have'}"
    else:
        what = "this method has"
    pure = rows is None and rated == [("ilp", "reliability")]
    console.note(f"note: every success rate is 1 (no profile), so {what} no rates to compare"
                 + ("; every tree is equally reliable, so the one returned need not be small: "
                    "--objective reliability-units breaks the tie by the fewest units" if pure else ""))
