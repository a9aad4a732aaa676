"""One line of the FOON text formats: its fields, its checks, its state line; an object as read;
and the reader's GC pause.

:mod:`.text` and :mod:`.textunits` read units; these functions read the fields of one line and
say, with the file and line, what is wrong with it.
"""
from __future__ import annotations

import gc
import re
from collections.abc import Iterator
from contextlib import contextmanager

from ..errors import ParseError
from ..identity import INGREDIENTS, PLAIN, RELATION, StateLine
from ..model import ObjectNode

__all__ = ["Block", "split_record", "check_brackets", "check_field", "related_value", "state_line", "dialect_of",
           "no_gc"]

_TAG = re.compile(r"^([OSM])(\d*)$")
_BRACKET = re.compile(r"[{}\[\]]")


def split_record(raw: str, path: str, no: int) -> tuple[str, str, list[str]]:
    fields = raw.split("\t")
    head = fields[0].strip()
    if head and fields[0][0] in " \t":
        # the FOON's own programs read a tag only at the start of a line: such a line means
        # nothing to them, so it is not quietly read here either (a leading TAB fails below)
        raise ParseError(path, no, f"the line starts with spaces before its {head[0]} tag, which the FOON "
                                   f"programs do not read: remove them (got {raw[:40]!r})")
    m = _TAG.match(head)
    if not m and _TAG.match(head.split(" ")[0]):
        raise ParseError(path, no, f"fields must be separated by TAB, got {raw[:40]!r}")
    if not m:
        raise ParseError(path, no, f"expected a line starting with O, S, M, // or #, got {raw[:40]!r}")
    return m.group(1), m.group(2), [f.strip() for f in fields[1:]]


def check_brackets(text: str, path: str, no: int) -> None:
    for o, c in ("{}", "[]"):
        if text.count(o) != text.count(c):
            raise ParseError(path, no, f"unbalanced '{o}' in {text!r}; expected {o}...{c} closed on the same line")


def check_field(text: str, what: str, marks: str, path: str, no: int) -> None:
    """A label, motion or state word holds no ``{..}`` (nor, but for state words, ``[..]``):
    those mark their own TAB-separated field, so one here means a lost TAB."""
    if _BRACKET.search(text) is None:            # nearly every field: nothing to check
        return
    check_brackets(text, path, no)
    hit = next((c for c in text if c in marks), None)
    if hit is not None:
        raise ParseError(path, no, f"{hit!r} in the {what} {text[:60]!r}: ingredients {{a,b}} and related objects "
                                   "[x] go in their own field after a TAB; expected a TAB before it")


def related_value(word: str, field: str, sid: int | None, path: str, no: int) -> StateLine:
    """The state line ``word`` with its ``{a,b}`` (ingredients) or ``[x]`` (related object)
    ``field``: the one rule for a bracketed field, in O/S lines and one-object-a-line files.
    The field must close with its own bracket and hold no other bracket: ``{heavy cream}}``
    would otherwise give an item ``heavy cream}``."""
    open_, close = field[0], "}" if field[0] == "{" else "]"
    shape = "{a,b,...}" if open_ == "{" else "[label]"
    end = field.find(close)
    if end < 0:
        raise ParseError(path, no, f"unclosed {open_!r} in {field!r}; expected {shape}")
    inner, rest = field[1:end], field[end + 1:].strip()
    stray = next((c for c in inner if c in "{}[]"), None)
    if stray is not None:
        raise ParseError(path, no, f"{stray!r} inside {field[:end + 1][:60]!r}; expected {shape} with no other "
                                   "bracket inside")
    if rest:
        if rest[0] in "{}[]":
            raise ParseError(path, no, f"stray {rest[0]!r} after {field[:end + 1][:40]!r} in {field[:60]!r}; "
                                       f"expected {shape} closed once")
        raise ParseError(path, no, f"unexpected field {rest[:40]!r} after {field[:end + 1][:40]!r} (separated "
                                   "from it by a space; fields are separated by TAB); nothing may follow the "
                                   f"closing {close!r} of a field")
    if open_ == "{":
        return StateLine(word, INGREDIENTS, tuple(s.lower() for s in inner.split(",")), sid)
    return StateLine(word, RELATION, inner.strip().lower(), sid)


def state_line(fields: list[str], sid: str, path: str, no: int) -> StateLine:
    if not fields or not fields[0]:
        raise ParseError(path, no, "expected S<TAB>state")
    word = fields[0].lower()
    check_field(word, "state", "{}", path, no)      # "under [cooking pan]" occurs in course-2021-10
    sid_ = int(sid) if sid else None
    given = [f for f in fields[1:] if f]
    if not given:
        return StateLine(word, PLAIN, "", sid_)
    rel = given[0]
    if rel[0] not in "{[":
        raise ParseError(path, no, f"expected {{ingredients}} or [related object] after the state, got {rel!r}")
    if len(given) > 1:
        related_value(word, rel, sid_, path, no)        # a mistake inside the field first
        raise ParseError(path, no, f"unexpected field {given[1][:40]!r} after {rel[:40]!r}; an S line is "
                                   "S<TAB>state, then at most one {ingredients} or [related object] field")
    return related_value(word, rel, sid_, path, no)


def dialect_of(tag_id: str, fields: list[str]) -> str:
    if tag_id:
        return "official"
    return "fig3" if len(fields) > 1 and fields[1] in ("0", "1", "00", "01") else "course"


class Block:
    """An object as read: its O line's fields and its state lines.

    ``shared``: the object of every block of the same text, never changed (a later S line
    changes a copy). ``fields``: what a unit keeps of it (object, motion flag, goal mark),
    set when a unit first takes it.

    >>> b = Block("egg", states=[StateLine("whole")])
    >>> b.node("course").describe()
    'egg (whole)'
    """

    __slots__ = ("label", "oid", "moving", "mark", "states", "shared", "built", "fields")

    def __init__(self, label: str, oid: int | None = None, moving: bool = False, mark: str = "",
                 states: list[StateLine] | None = None):
        self.label, self.oid, self.moving, self.mark = label, oid, moving, mark
        self.states = [] if states is None else states
        self.shared = False
        self.built: ObjectNode | None = None
        self.fields: tuple[ObjectNode, bool, str] | None = None

    def node(self, identity: str) -> ObjectNode:
        """The object, built once per identity rule."""
        n = self.built
        if n is None or n.identity != identity:
            n = self.built = ObjectNode(self.label, self.states, identity, self.oid)
        return n

    def copy(self) -> "Block":
        return Block(self.label, self.oid, self.moving, self.mark, list(self.states))



@contextmanager
def no_gc() -> Iterator[None]:
    """Pause Python's cycle collector inside the block (nested blocks are fine).

    Reading a FOON makes tens of thousands of objects that live on and form no cycles; the
    collector would walk every live object of the process several times meanwhile (half
    the reading time, measured on course-2021-10 with numpy and scipy loaded), and find
    nothing to collect. At the end, what the block made joins the oldest generation at once
    (``gc.freeze`` then ``gc.unfreeze``: a list splice, not a walk), where a full collection
    still finds any garbage; skipped when the process keeps frozen objects of its own.

    >>> with no_gc():
    ...     gc.isenabled()
    False
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            if not gc.get_freeze_count():
                gc.freeze()
                gc.unfreeze()
            gc.enable()
