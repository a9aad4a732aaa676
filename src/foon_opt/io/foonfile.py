"""Reading FOONs from any file or folder: the format is detected, or forced by the caller."""
from __future__ import annotations

import sys
from collections.abc import Iterable
from pathlib import Path

from ..errors import ParseError
from ..foon import Foon
from .text import ParsedFoon, read_foon_text

FORMATS = ("auto", "course", "official", "fig3", "json")
_SUFFIXES = (".txt", ".foon", ".json")


def read_parsed(path: str | Path, fmt: str = "auto") -> ParsedFoon:
    """Parse one FOON file (text dialects or JSON)."""
    p = Path(path)
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r}; choose from {', '.join(FORMATS)}")
    if fmt == "json" or (fmt == "auto" and p.suffix.lower() == ".json"):
        from .jsonfmt import read_foon_json
        return read_foon_json(p)
    if fmt == "auto" and p.is_file() and p.read_bytes()[:64].lstrip()[:1] in (b"[", b"{"):
        from .jsonfmt import read_foon_json
        return read_foon_json(p)
    return read_foon_text(p, fmt)


def subgraph_files(folder: Path) -> list[Path]:
    files = sorted(f for f in folder.iterdir() if f.is_file() and f.suffix.lower() in _SUFFIXES)
    if not files:
        raise ParseError(str(folder), None, "folder holds no FOON files (*.txt or *.json)")
    return files


def read_foon(paths: str | Path | Iterable[str | Path], fmt: str = "auto", warn=None) -> Foon:
    """Read one or more FOON files or folders of subgraphs, merged into one universal FOON.

    Warnings (quirks of real files that do not stop the reading) go to ``warn``, by default
    to stderr.
    """
    if isinstance(paths, (str, Path)):
        paths = [paths]
    files: list[Path] = []
    for p in map(Path, paths):
        files.extend(subgraph_files(p) if p.is_dir() else [p])
    parsed = [read_parsed(f, fmt) for f in files]
    warn = warn or (lambda msg: print(f"warning: {msg}", file=sys.stderr))
    for pf in parsed:
        for w in pf.warnings:
            warn(w)
    foon = Foon.from_units((u for pf in parsed for u in pf.units), [str(f) for f in files])
    foon.__dict__["goals"] = [g for pf in parsed for g in pf.goals]
    foon.__dict__["dialects"] = sorted({pf.dialect for pf in parsed})
    return foon
