"""Errors for user mistakes: each message says what went wrong and what to do.

Every error foon_opt raises for bad input is a :class:`FoonError` (a ``ValueError`` too, so
code that catches ``ValueError`` keeps working). The command line prints ``str(error)`` and
exits with status 2; any other exception is a bug and keeps its traceback.
"""
from __future__ import annotations

import difflib
from collections.abc import Iterable

from .wording import counted


class FoonError(ValueError):
    """Base class of every error foon_opt raises for bad input.

    Catch it to tell a user's mistake from a bug; it is a ``ValueError`` too.

    >>> issubclass(ParseError, FoonError), issubclass(FoonError, ValueError)
    (True, True)
    """


class InputError(FoonError):
    """A bad option, argument or combination of them (the message says which and why).

    >>> raise InputError("--k must be at least 1, got 0")
    Traceback (most recent call last):
    ...
    foon_opt.errors.InputError: --k must be at least 1, got 0
    """


class OutputError(FoonError):
    """A result could not be written (the message names the file and the reason).

    >>> str(OutputError("out/tree.txt: No such file or directory"))
    'out/tree.txt: No such file or directory'
    """


class ParseError(FoonError):
    """A malformed input file; carries the file name and the 1-based line number.

    Parameters
    ----------
    path : str or path
        The file (``<stdin>`` for standard input).
    line : int or None
        1-based; None when the mistake is not on one line (an empty file, say).
    message : str
        What is wrong and what was expected.

    >>> e = ParseError("kitchen.json", 3, "expected a list")
    >>> str(e), e.path, e.line
    ('kitchen.json:3: expected a list', 'kitchen.json', 3)
    """

    def __init__(self, path: str, line: int | None, message: str):
        self.path, self.line, self.message = str(path), line, message
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


def closest(word: str, known: Iterable[str], n: int = 5) -> list[str]:
    """The ``known`` words closest to ``word`` (difflib, cutoff 0.5, best first): the one rule for
    the "closest labels" of an unknown goal, wherever it is named.

    >>> closest("macaron", ["macaroni", "salad", "tea cup"])
    ['macaroni']
    """
    return difflib.get_close_matches(word, sorted(set(known)), n=n, cutoff=0.5)


class UnknownGoalError(FoonError):
    """A goal label or object that matches nothing in the FOON.

    Parameters
    ----------
    wanted : str
        The label (or described object) asked for.
    known : iterable of str
        What could have been meant; the closest five are named in the message and kept in
        ``close_matches``.
    hint : str
        A sentence appended to the message, saying what to do.
    objects : list of str, optional
        The objects that do carry the label (described), listed one a line after the message
        (the first 20), as :class:`AmbiguousGoalError` lists its candidates.
    label : str, optional
        The label to find close labels for when ``wanted`` is a described object.
    what : str, optional
        The first sentence instead of "goal ... is not an object of this FOON".

    >>> e = UnknownGoalError("greek salat", ["greek salad", "salad", "egg"])
    >>> print(e)
    goal 'greek salat' is not an object of this FOON; closest labels: 'greek salad', 'salad'
    >>> e.close_matches
    ['greek salad', 'salad']
    >>> print(UnknownGoalError("tea", [], "No object with that label has those states/container",
    ...                        objects=["tea (liquid)", "tea (in [cup])"]))
    goal 'tea' is not an object of this FOON. No object with that label has those states/container; the 2 objects labelled 'tea':
      tea (liquid)
      tea (in [cup])
    """

    def __init__(self, wanted: str, known: Iterable[str], hint: str = "", *, objects: list[str] | None = None,
                 label: str | None = None, what: str | None = None):
        close = closest(label or wanted, known)
        msg = what or f"goal {wanted!r} is not an object of this FOON"
        if close:
            msg += "; closest labels: " + ", ".join(repr(c) for c in close)
        if hint:
            msg += f". {hint}"
        if objects:
            msg += (f"; the {counted(len(objects), 'object')} labelled {(label or wanted)!r}:\n  "
                    + "\n  ".join(objects[:20])
                    + (f"\n  ... and {len(objects) - 20} more" if len(objects) > 20 else ""))
        super().__init__(msg)
        self.close_matches = close
        self.objects = list(objects or [])


class AmbiguousGoalError(FoonError):
    """A goal label that several objects carry; the message lists them (the first 20).

    >>> e = AmbiguousGoalError("bowl", ["bowl (empty)", "bowl (contains egg)"])
    >>> print(str(e).splitlines()[0])
    goal label 'bowl' names 2 objects; pick one with --goals FILE (a goal_nodes.json or goal_nodes.txt) or add --state/--container:
    >>> e.candidates
    ['bowl (empty)', 'bowl (contains egg)']
    """

    def __init__(self, label: str, candidates: list[str], in_goal_file: bool = False, goals_note: str = "",
                 narrowing: tuple[str, ...] = ("--state", "--container"), differ: str = "",
                 sources: list[str] | None = None, by_ingredients: bool = False, aside: str = "",
                 n_left: int = 0):
        # narrowing: the options that can tell the candidates apart (goals.separating); none of
        # them: ``differ`` says what does, and the hint points to a goals file holding the object;
        # both: the options tell only some apart, and ``differ`` says what the others differ in
        lines = [c + (f"   (the goal of {s})" if s else "") for c, s in zip(candidates, sources or [""] * len(candidates))]
        shown = "\n  ".join(lines[:20])
        more = f"\n  ... and {len(candidates) - 20} more" if len(candidates) > 20 else ""
        one = "object" if len(candidates) == 1 else "objects"
        named = len(candidates) + n_left        # n_left more are said after the list (aside)
        opts = "/".join(narrowing) + (f" (it cannot tell apart those that differ only in {differ})"
                                      if narrowing and differ else "")
        alike = (f": they differ only in {differ or 'their state lines'}, which --state/--container cannot "
                 "tell apart")
        exact = "(its O and S lines as the FOON file has them, or a goal_nodes.json entry)"
        if in_goal_file:
            what = f"goal label {label!r}: the goal file holds {len(candidates)} {one} with it" + (
                f"; add {opts}" if narrowing else f"{alike}; keep only the one you mean in the goal file")
        elif goals_note:       # a goals file is already given and does not settle it: only narrowing helps
            what = f"goal label {label!r} names {named} {one} of the FOON ({goals_note})" + (
                f"; pick one with {opts}" if narrowing else f"{alike}; add the one you mean to the goals file {exact}")
        elif narrowing:
            what = (f"goal label {label!r} names {named} {one}; pick one with --goals FILE (a goal_nodes.json "
                    f"or goal_nodes.txt) or add {opts}")
        else:
            what = (f"goal label {label!r} names {named} {one}{alike}; pick one with --goals FILE holding "
                    f"it {exact}")
        if by_ingredients:      # some differ in which ingredients they hold: a pattern picks by them
            what += "; retrieve and compare also pick by ingredients: --with ING, --without ING"
        # aside: the objects of the label left out of the list, and why ("no unit makes them: ...")
        super().__init__(f"{what}:\n  {shown}{more}" + (f"\n  (not listed, as {aside})" if aside else ""))
        self.candidates = candidates
