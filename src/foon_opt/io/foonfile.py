"""Reading FOONs from any file or folder: the format is detected, or forced by the caller."""
from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from ..errors import InputError, ParseError
from ..foon import Foon
from ..identity import IDENTITIES, RULE_DROPS
from ..model import FunctionalUnit, ObjectNode, merged_objects
from .cache import cache_enabled, cache_key, lookup, store
from .datafolder import foon_files_in
from .files import (
    STDIN,
    decode_text,
    read_binary,
    read_text,
    reader_warning,
    source_name,
    write_atomic,
)
from .jsonfmt import WHAT as JSON_WHAT
from .jsonfmt import parse_foon_json
from .jsonwrite import format_foon_api_json
from .text import WHAT as TEXT_WHAT
from .text import ParsedFoon, ReadFoon, format_course, format_official, parse_lines
from .textlines import no_gc
from .textwrite import header_sources

FORMATS = ("auto", "course", "official", "fig3", "json")


def read_parsed(path: str | Path, fmt: str = "auto", identity: str | None = None,
                quirks: bool = False, warn: Callable[[str], None] | None = None) -> ParsedFoon:
    """Parse one FOON file (text dialects or JSON), or standard input for ``-``; ``identity``
    overrides the format's rule. Its warnings (a file cut inside a unit, a unit without
    outputs, ...) go to ``warn``, by default :func:`~foon_opt.io.files.reader_warning`, and
    stay in ``.warnings``."""
    parsed = _parse(path, fmt, identity, quirks)
    for w in parsed.warnings:
        (warn or reader_warning)(w)
    return parsed


def _check_options(fmt: str, identity: str | None) -> None:
    if fmt not in FORMATS:
        raise InputError(f"unknown format {fmt!r}; choose from {', '.join(FORMATS)}")
    if identity is not None and identity not in IDENTITIES:
        raise InputError(f"unknown identity {identity!r}; choose from {', '.join(IDENTITIES)}")


def _is_json(p: Path, fmt: str) -> bool:
    return fmt == "json" or (fmt == "auto" and p.suffix.lower() == ".json")


def _parse(path: str | Path, fmt: str, identity: str | None, quirks: bool, text: str | None = None) -> ParsedFoon:
    p = Path(path)
    _check_options(fmt, identity)
    name = source_name(p)
    if _is_json(p, fmt):
        return parse_foon_json(read_text(p, JSON_WHAT) if text is None else text, name, identity)
    if text is None:
        text = read_text(p, TEXT_WHAT)       # read once: never a second open (stdin, a changed file)
    if fmt == "auto" and text.lstrip()[:1] in ("[", "{"):
        return parse_foon_json(text, name, identity)
    return parse_lines(text, name, "auto" if fmt == "auto" else fmt, identity=identity, quirks=quirks)


def subgraph_files(folder: Path) -> list[Path]:
    """A folder's FOON files (:func:`~foon_opt.io.datafolder.foon_files_in`: a data folder's
    FOON.txt, else its subgraph files)."""
    files = foon_files_in(folder)
    if not files:
        raise ParseError(str(folder), None, "folder holds no FOON files (FOON.txt, or subgraphs: *.txt, *.foon, "
                                            "*.json)")
    return files


def read_foon(paths: str | Path | Iterable[str | Path], fmt: str = "auto",
              warn: Callable[[str], None] | None = None, *, identity: str | None = None,
              quirks: bool = False, cache: bool = False) -> Foon:
    """Read one or more FOON files or folders of subgraphs, merged into one universal FOON.

    Objects compare under ``identity`` (``course`` or ``official``); by default under the
    rule of the files' format, and when files of both rules are merged, under ``official``
    (the finer one), which a warning says. ``quirks`` reads official files as the official
    loader does (:mod:`foon_opt.io.text`). Goal-marked objects become the FOON's ``goals``.
    Warnings (quirks of real files that do not stop the reading) go to ``warn``, by default
    :func:`~foon_opt.io.files.reader_warning` (stderr). ``cache``: look the files' content up
    in the cache of :mod:`foon_opt.io.cache` first (the same FOON and the same warnings; the
    cache's own switch, ``FOON_OPT_CACHE=0``, turns it off), and keep what was parsed there.

    >>> from foon_opt.defaults import models_dir
    >>> read_foon(models_dir() / "foon.txt").n_units
    39
    """
    if isinstance(paths, (str, Path)):
        paths = [paths]
    files: list[Path] = []
    for p in map(Path, paths):
        files.extend(subgraph_files(p) if p.is_dir() else [p])
    warn = warn or reader_warning
    if cache and cache_enabled() and all(str(f) != STDIN for f in files):
        return _read_cached(files, fmt, identity, quirks, warn)
    with no_gc():
        parsed = [_parse(f, fmt, identity, quirks) for f in files]
        foon = _merge(files, parsed, identity, warn)
    return foon


def _read_cached(files: list[Path], fmt: str, identity: str | None, quirks: bool,
                 warn: Callable[[str], None]) -> Foon:
    _check_options(fmt, identity)
    what = [JSON_WHAT if _is_json(f, fmt) else TEXT_WHAT for f in files]
    data: list = []
    for f, w in zip(files, what):
        try:
            data.append(read_binary(f, w))
        except ParseError:
            for d, g, v in zip(data, files, what):      # an earlier file's own error first, as before
                decode_text(d, source_name(g), v)
            raise
    key = cache_key([(str(f), d) for f, d in zip(files, data)], fmt, identity, quirks)
    with no_gc():
        hit = lookup(key, warn)
        if hit is not None:
            foon, warnings = hit
            for w in warnings:
                warn(w)
            return foon
        texts = []
        for i, (f, w) in enumerate(zip(files, what)):     # the checks of read_text, each file's bytes let go
            texts.append(decode_text(data[i], source_name(f), w))
            data[i] = None
        said: list[str] = []

        def keep(message: str) -> None:
            said.append(message)
            warn(message)

        parsed = [_parse(f, fmt, identity, quirks, t) for f, t in zip(files, texts)]
        foon = _merge(files, parsed, identity, keep)
    store(key, foon, said, warn)
    return foon


def _merge(files: list[Path], parsed: list[ParsedFoon], identity: str | None, warn: Callable[[str], None]) -> Foon:
    rules = sorted({pf.identity for pf in parsed})
    if identity is None and len(rules) > 1:
        identity = "official"
        warn(f"{len(files)} files use both identity rules ({', '.join(rules)}); objects are compared "
             "under the official rule (pass --identity course to compare them as the course programs do)")
    for pf in parsed:
        for w in pf.warnings:
            warn(w)
    if identity is not None:
        for native in sorted({pf.native for pf in parsed if pf.native not in (None, identity)}):
            said = merged_warning(identity, native, (i for pf in parsed if pf.native == native for i in pf.instances()))
            if said:
                warn(said)
    goal_files = {}
    for pf in parsed:
        for g in pf.goals:
            goal_files.setdefault(g.with_identity(identity or pf.identity), Path(pf.path).name)
    rule = identity or rules[0]
    common = dict(identity=rule, dialects=[pf.dialect for pf in parsed], goals=[g for pf in parsed for g in pf.goals],
                  goal_files=goal_files)
    if len(parsed) == 1 and isinstance(parsed[0], ReadFoon) and parsed[0].identity == rule:
        t = parsed[0].tables            # one text file: its objects and units made on first use
        foon = Foon.from_ids([m[0] for m in t.motions], t.unit_inputs, t.unit_outputs, len(t.obj_node), t.build,
                             [str(f) for f in files], build_objects=t.build_objects,
                             build_units=t.some_units, **common)
    elif all(pf.numbered is not None and pf.identity == rule for pf in parsed):
        foon = Foon.from_numbered([(pf.units, *pf.numbered) for pf in parsed], [str(f) for f in files], **common)
    else:
        foon = Foon.from_units((u for pf in parsed for u in pf.units), [str(f) for f in files], **common)
    # the files' "# Source:" URLs, each once, in file order (a whole-FOON export writes them back)
    foon.source_urls = tuple(dict.fromkeys(u for pf in parsed for u in header_sources(pf.header)))
    return foon


def merged_warning(identity: str, native: str, instances, n: int = 3) -> str | None:
    """What ``--identity identity`` merged of the objects (label, state lines) of files whose own rule
    is ``native``, for people, or None when it merged none: how many, the first ``n`` groups, why
    (:data:`~foon_opt.identity.RULE_DROPS`), and the option that keeps them apart."""
    groups = merged_objects(identity, native, instances)
    if not groups:
        return None
    shown = "; ".join(" and ".join(o.describe() for o in g) + f" become {g[0].with_identity(identity).describe()}"
                      for g in groups[:n]) + (f"; ... and {len(groups) - n} more" if len(groups) > n else "")
    return (f"--identity {identity}: {sum(map(len, groups))} objects that the files' own rule ({native}) tells apart "
            f"are compared as {len(groups)}, since {RULE_DROPS[identity]} ({shown}); a unit that turns one of them "
            f"into another now reads as a self-loop; --identity {native} keeps them apart")


TREE_FORMATS = ("course", "official", "json")


def mark_goals(units: list[FunctionalUnit], goals: Iterable[ObjectNode]) -> list[FunctionalUnit]:
    """The tree's units with a goal mark on each output that is one of ``goals`` and on no other
    object.

    A merged FOON's units keep the marks of the files they came from: a tree may carry another
    recipe's goal mark, or lose its own goal's when a copy of the unit from another file was kept.
    A mark the goal already had is kept (foon-111's recipe number), else ``!``, the official
    writer's mark.

    >>> egg, cracked = ObjectNode.make("egg", ["whole"]), ObjectNode.make("egg", ["cracked"])
    >>> u = FunctionalUnit((egg,), "crack", (cracked,), input_marks=("3",))
    >>> v, = mark_goals([u], [cracked])
    >>> v.input_marks, v.output_marks
    (('',), ('!',))
    """
    goals = set(goals)
    own = {o: m for u in units for objs, marks in ((u.inputs, u.input_marks), (u.outputs, u.output_marks))
           for o, m in zip(objs, marks) if m and o in goals}
    out = []
    for u in units:
        ins = tuple("" for _ in u.inputs) if any(u.input_marks) else u.input_marks
        outs = tuple(own.get(o, "!") if o in goals else "" for o in u.outputs)
        if not any(outs) and not any(u.output_marks):
            outs = u.output_marks
        if ins == u.input_marks and outs == u.output_marks:
            out.append(u)
            continue
        out.append(FunctionalUnit(u.inputs, u.motion, u.outputs, u.input_moving, u.output_moving, u.times, u.source,
                                  u.motion_id, ins, outs))
    return out


def format_tree(units: list[FunctionalUnit], fmt: str, goals: Iterable[ObjectNode] = ()) -> str:
    """A task tree as text in one of :data:`TREE_FORMATS` (``json``: the FOON_API layout).

    ``goals``: the tree's goals, marked in the official format (:func:`mark_goals`) so that a
    validator reading the file knows which object of the label is meant; the course format and
    the JSON layout have no goal mark."""
    goals = list(goals)
    if goals:
        units = mark_goals(units, goals)
    if fmt == "course":
        return format_course(units)
    if fmt == "official":
        return format_official(units)
    if fmt == "json":
        return format_foon_api_json(units)
    raise InputError(f"unknown tree format {fmt!r}; choose from {', '.join(TREE_FORMATS)}")


def write_text(units: list[FunctionalUnit], path: str | Path, dialect: str = "course") -> None:
    """Write units atomically (a temporary file renamed into place: nothing half-written)."""
    write_atomic(path, format_tree(units, dialect))
