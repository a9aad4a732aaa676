"""The value of one clean line of the FOON text formats, read with every check, alone or many at once.

A line is *clean* when it reads without a warning or an error; its value (an ``O`` line's
label, id, motion flag and goal mark; an ``S`` line's :class:`~foon_opt.identity.StateLine`; an
``M`` line's motion, fields and id) is what a line-by-line reading takes from it. The
commonest lines (``O``, ``S`` or ``M`` without an id, one word without blanks around it nor
any bracket, an S line's ``[x]`` or ``{a,b}`` field) are recognised by one regular expression,
which no check can fail on, and get the same value; every other line is read by the general
code (:func:`~.textlines.split_record` and the checks of :mod:`.textlines`).
"""
from __future__ import annotations

import re

from ..errors import ParseError
from ..identity import INGREDIENTS, PLAIN, RELATION, StateLine
from .textlines import check_field, split_record, state_line

__all__ = ["LineValues"]

_FLAGS = ("0", "1", "00", "01")
# one word: not empty, no blank at either end (``\s`` is the whitespace ``str.strip`` strips:
# both test Py_UNICODE_ISSPACE), no TAB and no bracket inside
_WORD = r"[^\s{}\[\]](?:[^\t{}\[\]]*[^\s{}\[\]])?"
# (no bracket inside a field's own brackets: "{heavy cream}}" is left to the general code's error)
_SIMPLE = re.compile(rf"([OM])\t({_WORD})|S\t({_WORD})(?:\t(?:\[([^\t{{}}\[\]]*)\]|\{{([^\t{{}}\[\]]*)\}}))?").fullmatch
# a state line made as the tuple it is (a NamedTuple's own __new__ costs twice as much)
_line = tuple.__new__


def _no_match(line: str) -> None:
    return None


def _motion_fields(rest: tuple[str, ...], path: str, no: int) -> str | None:
    """The warning for an official M line whose fields after the motion are more than its
    times (two, or one in the angle form ``<a,b>`` unless a second field starts with ``<`` too)
    and an entity with its rate, or None. The fields are kept (the writers give them back) but
    foon_opt reads no entity or rate from them.

    >>> _motion_fields(("<Assumed>", "robot"), "f.txt", 4)
    "f.txt:4: field 4 'robot' of the M line ignored: an entity without its rate; an M line is M<TAB>motion<TAB>times[<TAB>entity<TAB>rate]"
    >>> _motion_fields(("1:15", "1:31", "robot", "0.9"), "f.txt", 4) is None
    True
    >>> _motion_fields(("<Assumed>", "<Assumed>"), "f.txt", 4) is None
    True
    """
    # FORMATS.md's times are two fields or one "<..>"; "<Assumed><TAB><Assumed>" is two, not one and an entity
    times = 1 if rest and rest[0].startswith("<") and not (len(rest) > 1 and rest[1].startswith("<")) else 2
    after = rest[times:]
    if len(after) in (0, 2):
        return None
    field, why = (after[0], ": an entity without its rate") if len(after) == 1 else (after[2], "")
    at = len(rest) - len(after) + (0 if len(after) == 1 else 2) + 3
    return (f"{path}:{no}: field {at} {field[:40]!r} of the M line ignored{why}; an M line is "
            "M<TAB>motion<TAB>times[<TAB>entity<TAB>rate]")


class LineValues:
    """The checks and values of single lines, under one reading's dialect and id convention."""

    path: str
    dialect: str
    forced: bool
    first_id: bool
    mixed: bool

    def id_issue(self, tag: str, tag_id: str) -> str | None:
        """An error message when the line's id breaks the forced dialect, ``""`` when a
        line-by-line reading warns that ids are mixed, None when the id is fine."""
        if self.forced:
            if self.dialect == "official" and not tag_id:
                return f"expected an id after {tag} (official format, e.g. {tag}12)"
            if self.dialect != "official" and tag_id:
                return f"unexpected id {tag}{tag_id} in the {self.dialect} format"
        elif not self.mixed and bool(tag_id) != self.first_id:
            return ""
        return None

    def object_value(self, fields: list[str], tag_id: str, no: int) -> tuple[tuple, str | None]:
        """An O line's (label, id, motion flag, goal mark), and its warning or None."""
        path = self.path
        if not fields or not fields[0]:
            raise ParseError(path, no, "expected O<TAB>label")
        check_field(fields[0], "label", "{}[]", path, no)
        moving, mark, warning = False, "", None
        if len(fields) > 1:
            flag = fields[1]
            if flag in _FLAGS:
                moving = flag.endswith("1")
            elif flag == "!":
                mark = "!"
            elif flag:
                warning = f"{path}:{no}: motion flag {flag!r} is not 0 or 1; read as 0"
            if len(fields) > 2 and fields[2]:
                mark = fields[2]
                # a recipe-category id (foon-111) or '!' (the official writer) marks the goal; the
                # official reader takes '!' anywhere and ignores any other word, as this one does
                if not (mark.isdigit() or "!" in mark):
                    warning = warning or (f"{path}:{no}: goal field {mark[:40]!r} is neither a number nor '!'; "
                                          "ignored (the object is not marked as a goal)")
                    mark = ""
        # label, flag, goal: the most any dialect's O line holds (the official one's); a further
        # field would otherwise vanish unsaid (the FOON programs split on TAB and ignore it too)
        extra = [f for f in fields[3:] if f]
        if extra:
            beyond = (f"field {fields.index(extra[0], 3) + 2} {extra[0][:40]!r} of the O line ignored; an O line "
                      "is O<TAB>label<TAB>flag[<TAB>goal]")
            warning = f"{path}:{no}: {beyond}" if warning is None else f"{warning}; and {beyond}"
        return (fields[0].lower(), int(tag_id) if tag_id else None, moving, mark), warning

    def motion_value(self, fields: list[str], tag_id: str, no: int) -> tuple[tuple, str | None]:
        """An M line's (motion, the fields after it, motion id), and its warning or None."""
        if not fields or not fields[0]:
            raise ParseError(self.path, no, "expected M<TAB>motion")
        check_field(fields[0], "motion", "{}[]", self.path, no)
        rest = tuple(f for f in fields[1:] if f)
        warning = _motion_fields(rest, self.path, no) if tag_id else None
        return (fields[0].lower(), rest, int(tag_id) if tag_id else None), warning

    def check(self, line: str) -> tuple | None:
        """The value of an O, S or M line read with every check by the general code; None
        when the line warns or fails (its unit is then read line by line, which says so)."""
        try:
            tag, tag_id, fields = split_record(line.rstrip(), self.path, 0)
            if self.id_issue(tag, tag_id) is not None:
                return None
            if tag == "O":
                value, warning = self.object_value(fields, tag_id, 0)
                return None if warning is not None else value
            if tag == "S":
                return state_line(fields, tag_id, self.path, 0)
            value, warning = self.motion_value(fields, tag_id, 0)
            return None if warning is not None else value
        except ParseError:
            return None

    def line_values(self, lines: list[str]) -> list[tuple | None]:
        """The values of ``lines`` (each :meth:`check`'s value, None for a line that is not
        clean); the commonest lines by one regular expression (a line without an id is clean
        only where the id convention allows one)."""
        simple = _SIMPLE if self.id_issue("O", "") is None else _no_match
        check = self.check
        out: list[tuple | None] = []
        add = out.append
        for line in lines:
            m = simple(line)
            if m is None:
                add(check(line))
                continue
            tag, w, s, rel, items = m.groups()
            if tag is None:
                if rel is not None:
                    add(_line(StateLine, (s.lower(), RELATION, rel.strip().lower(), None)))
                elif items is not None:
                    # (lowered whole: "," is neither cased nor case-ignorable, so no item's final
                    # sigma depends on its neighbour; each item as lowered alone)
                    add(_line(StateLine, (s.lower(), INGREDIENTS, tuple(items.lower().split(",")), None)))
                else:
                    add(_line(StateLine, (s.lower(), PLAIN, "", None)))
            elif tag == "O":
                add((w.lower(), None, False, ""))
            else:
                add((w.lower(), (), None))
        return out
