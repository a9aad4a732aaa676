"""The FOON text dialects: course (no ids), official (ids, flags, times) and the paper's Fig. 3.

One tolerant line reader serves all three; the dialect is detected from the record
tags (``O`` vs ``O12``) and the O-line fields, or forced by the caller. Known quirks of
the real files (a block without an M line, an unknown flag) become warnings that carry
``file:line``; structural errors raise :class:`~foon_opt.errors.ParseError`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ParseError
from ..model import FunctionalUnit, ObjectNode
from ._source import read_text

DIALECTS = ("course", "official", "fig3")
_TAG = re.compile(r"^([OSM])(\d*)$")
_INGREDIENT_WORDS = {"contains", "ingredients", "ingredient"}
WHAT = "a FOON text file (O/S/M lines and // separators)"


@dataclass
class ParsedFoon:
    """What a FOON text file holds, before merging into a :class:`~foon_opt.foon.Foon`."""

    path: str
    dialect: str
    units: list[FunctionalUnit]
    goals: list[ObjectNode] = field(default_factory=list)
    objects: list[ObjectNode] = field(default_factory=list)
    header: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


@dataclass
class _Obj:
    label: str
    line: int
    moving: bool = False
    states: list[str] = field(default_factory=list)
    ingredients: list[str] = field(default_factory=list)
    container: str | None = None
    goal: bool = False

    def node(self) -> ObjectNode:
        return ObjectNode.make(self.label, self.states, self.ingredients, self.container)


def _split_record(raw: str, path: str, no: int) -> tuple[str, str, list[str]]:
    fields = raw.split("\t")
    head = fields[0].strip()
    m = _TAG.match(head)
    if not m and _TAG.match(head.split(" ")[0]):
        raise ParseError(path, no, f"fields must be separated by TAB, got {raw[:40]!r}")
    if not m:
        raise ParseError(path, no, f"expected a line starting with O, S, M, // or #, got {raw[:40]!r}")
    return m.group(1), m.group(2), [f.strip() for f in fields[1:]]


def _parse_relation(rel: str, path: str, no: int) -> tuple[str, list[str] | str]:
    if rel.startswith("{"):
        if not rel.endswith("}"):
            raise ParseError(path, no, f"unclosed '{{' in {rel!r}; expected {{a,b,...}}")
        return "ingredients", [s.strip() for s in rel[1:-1].split(",")]
    if rel.startswith("["):
        if not rel.endswith("]"):
            raise ParseError(path, no, f"unclosed '[' in {rel!r}; expected [label]")
        return "container", rel[1:-1].strip()
    raise ParseError(path, no, f"expected {{ingredients}} or [container] after the state, got {rel!r}")


def _check_brackets(text: str, path: str, no: int) -> None:
    for o, c in ("{}", "[]"):
        if text.count(o) != text.count(c):
            raise ParseError(path, no, f"unbalanced '{o}' in {text!r}; expected {o}...{c} closed on the same line")


def parse_lines(text: str, path: str, dialect: str = "auto", objects_only: bool = False) -> ParsedFoon:
    """Parse FOON text. ``objects_only`` reads a kitchen or goal file (O/S lines, no units)."""
    if dialect not in ("auto", *DIALECTS):
        raise ValueError(f"unknown dialect {dialect!r}")
    units: list[FunctionalUnit] = []
    goals: list[ObjectNode] = []
    header: list[str] = []
    warnings: list[str] = []
    with_ids = without_ids = flags = 0
    inputs: list[_Obj] = []
    outputs: list[_Obj] = []
    loose: list[_Obj] = []          # objects_only mode
    motion: tuple[str, tuple[str, ...], int] | None = None
    cur: _Obj | None = None
    block_start: int | None = None  # line of the current block's first record
    no_motion: list[int] = []       # first lines of blocks skipped for lacking an M line
    seen_record = False

    def flush_obj() -> None:
        nonlocal cur
        if cur is None:
            return
        (loose if objects_only else outputs if motion else inputs).append(cur)
        if cur.goal:
            goals.append(cur.node())
        cur = None

    def flush_unit(no: int) -> None:
        nonlocal inputs, outputs, motion, block_start
        flush_obj()
        if motion is not None:
            label, times, _ = motion
            if not outputs:
                warnings.append(f"{path}:{block_start}: unit '{label}' has no output objects")
            units.append(FunctionalUnit(
                tuple(o.node() for o in inputs), label, tuple(o.node() for o in outputs),
                tuple(o.moving for o in inputs), tuple(o.moving for o in outputs),
                times, Path(path).name))
        elif inputs:
            no_motion.append(block_start or no)
            warnings.append(f"{path}:{block_start or no}: a unit without an M line (motion); "
                            f"its {len(inputs)} object(s) were skipped")
        inputs, outputs, motion = [], [], None
        block_start = None

    for no, raw in enumerate(text.split("\n"), 1):
        line = raw.rstrip()
        if not line.strip():
            continue
        if line.startswith("#"):
            if not seen_record:
                header.append(line)
            continue
        if line.startswith("//"):
            if objects_only:
                flush_obj()
            else:
                flush_unit(no)
            continue
        seen_record = True
        if block_start is None:
            block_start = no
        tag, ident, fields = _split_record(line, path, no)
        if ident:
            with_ids += 1
        else:
            without_ids += 1
        if dialect == "official" and not ident:
            raise ParseError(path, no, f"expected an id after {tag} (official format, e.g. {tag}12)")
        if dialect in ("course", "fig3") and ident:
            raise ParseError(path, no, f"unexpected id {tag}{ident} in the {dialect} format")
        if tag == "O":
            flush_obj()
            if not fields or not fields[0]:
                raise ParseError(path, no, "expected O<TAB>label")
            _check_brackets(fields[0], path, no)
            cur = _Obj(fields[0].lower(), no)
            extra = fields[1:]
            if extra:
                flag = extra[0]
                if flag in ("0", "1", "00", "01"):
                    cur.moving = flag.endswith("1")
                    flags += 1
                elif flag == "!":
                    cur.goal = True
                elif flag:
                    warnings.append(f"{path}:{no}: motion flag {flag!r} is not 0 or 1; read as 0")
            if len(extra) > 1 and extra[1]:
                cur.goal = True
            if any("!" == f for f in extra):
                cur.goal = True
        elif tag == "S":
            if cur is None:
                raise ParseError(path, no, "S line before any O line; expected O<TAB>label first")
            if not fields or not fields[0]:
                raise ParseError(path, no, "expected S<TAB>state")
            state = fields[0].lower()
            _check_brackets(state, path, no)
            rel = next((f for f in fields[1:] if f), None)
            if rel is None:
                cur.states.append(state)
                continue
            kind, value = _parse_relation(rel, path, no)
            if kind == "ingredients":
                cur.ingredients = [v.lower() for v in value]
                if state not in _INGREDIENT_WORDS:
                    cur.states.append(state)
            else:
                cur.container = value.lower()
        else:  # M
            if objects_only:
                raise ParseError(path, no, "unexpected M line: a kitchen or goal file holds only O/S lines")
            flush_obj()
            if motion is not None:
                raise ParseError(path, no, "a second M line in one unit; expected // before it")
            if not fields or not fields[0]:
                raise ParseError(path, no, "expected M<TAB>motion")
            times = tuple(f for f in fields[1:3] if f)
            motion = (fields[0].lower(), times, no)
    if objects_only:
        flush_obj()
        if not loose:
            raise ParseError(path, None, "no objects found; expected O<TAB>label lines")
    else:
        flush_unit(no + 1 if text else 1)
        if not units and no_motion:
            raise ParseError(path, no_motion[0], "no functional units found: the block starting here has no "
                                                 "M line (motion); expected O/S lines, an M line and // for "
                                                 "each unit")
        if not units:
            raise ParseError(path, None, "no functional units found; expected O/S lines, an M line and // "
                                         "for each unit")
    if dialect == "auto":
        if with_ids and without_ids:
            warnings.append(f"{path}: mixes lines with and without ids; read as the official format")
        dialect = "official" if with_ids else ("fig3" if flags else "course")
    return ParsedFoon(path, dialect, units, goals, [o.node() for o in loose], header, warnings)


def read_foon_text(path: str | Path, dialect: str = "auto") -> ParsedFoon:
    """Read one FOON text file in any of the three dialects."""
    return parse_lines(read_text(path, WHAT), str(path), dialect)


def read_objects_text(path: str | Path) -> list[ObjectNode]:
    """Read a list of objects as O/S lines (course-2021-09 ``kitchen.txt``, ``goal_nodes.txt``)."""
    parsed = parse_lines(read_text(path, "objects as O/S lines"), str(path), "auto", objects_only=True)
    return parsed.objects


# -- writers -------------------------------------------------------------------------------

def _course_object(o: ObjectNode) -> list[str]:
    lines = [f"O\t{o.label}"] + [f"S\t{s}" for s in o.states]
    if o.ingredients:
        lines.append("S\tcontains\t{" + ",".join(o.ingredients) + "}")
    if o.container:
        lines.append(f"S\tin\t[{o.container}]")
    return lines


def format_course(units: list[FunctionalUnit]) -> str:
    """The course text format, laid out as the course programs write task trees."""
    out = ["//"]
    for u in units:
        for o in u.inputs:
            out += _course_object(o)
        out.append(f"M\t{u.motion}")
        for o in u.outputs:
            out += _course_object(o)
        out.append("//")
    return "\n".join(out) + "\n"


def format_official(units: list[FunctionalUnit], header: list[str] | None = None) -> str:
    """The official format with ids (labels, states and motions numbered by first use)."""
    ids: dict[tuple[str, str], int] = {}

    def nid(kind: str, key: str) -> int:
        return ids.setdefault((kind, key), sum(1 for k in ids if k[0] == kind))

    out = list(header or []) + ["//"]

    def obj(o: ObjectNode, moving: bool) -> None:
        out.append(f"O{nid('O', o.label)}\t{o.label}\t{int(moving)}")
        out.extend(f"S{nid('S', s)}\t{s}" for s in o.states)
        if o.ingredients:
            out.append(f"S{nid('S', 'contains')}\tcontains\t{{{','.join(o.ingredients)}}}")
        if o.container:
            out.append(f"S{nid('S', 'in')}\tin\t[{o.container}]")

    for u in units:
        for i, o in enumerate(u.inputs):
            obj(o, u.input_moving[i] if i < len(u.input_moving) else False)
        times = list(u.times or ()) + ["Assumed", "Assumed"]
        out.append(f"M{nid('M', u.motion_name)}\t{u.motion}\t{times[0]}\t{times[1]}")
        for i, o in enumerate(u.outputs):
            obj(o, u.output_moving[i] if i < len(u.output_moving) else False)
        out.append("//")
    return "\n".join(out) + "\n"


def write_text(units: list[FunctionalUnit], path: str | Path, dialect: str = "course") -> None:
    """Write units atomically (a temporary file renamed into place: nothing half-written)."""
    text = format_official(units) if dialect == "official" else format_course(units)
    from ._atomic import write_atomic
    write_atomic(path, text)
