"""Words for people: a count with its noun in the right number."""
from __future__ import annotations


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """``n`` and ``noun``, plural unless ``n`` is 1 (``plural``: an irregular plural).

    The ``s`` goes on the last word, so ``"kitchen item"`` and ``"more unit"`` work.

    >>> counted(1, "step"), counted(3, "step"), counted(0, "kitchen item"), counted(1, "dish", "dishes")
    ('1 step', '3 steps', '0 kitchen items', '1 dish')
    >>> counted(2, "dish", "dishes")
    '2 dishes'
    """
    return f"{n} {noun if n == 1 else plural or noun + 's'}"


def ordinal(n: int) -> str:
    """``n`` as an ordinal: 1st, 2nd, 3rd, 4th, 11th, 12th, 13th, 21st.

    >>> [ordinal(n) for n in (1, 2, 3, 4, 11, 12, 13, 21, 102)]
    ['1st', '2nd', '3rd', '4th', '11th', '12th', '13th', '21st', '102nd']
    """
    last = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{last}"


def bulleted(items: list[str], most: int, indent: str = "  ", rest: str = "") -> list[str]:
    """One ``- item`` line each for the first ``most`` items, then one line for the rest.

    A list that runs to hundreds of lines (an unreachable goal in a merged FOON can have 638
    missing objects) hides what comes after it; ``rest`` says where the whole list is.

    >>> bulleted(["a", "b", "c"], 2, rest="--json lists them all")
    ['  - a', '  - b', '  ... and 1 more (--json lists them all)']
    >>> bulleted(["a"], 2)
    ['  - a']
    """
    lines = [f"{indent}- {item}" for item in items[:most]]
    if len(items) > most:
        lines.append(f"{indent}... and {len(items) - most} more" + (f" ({rest})" if rest else ""))
    return lines


#: A text table's why_not column is cut at a word beyond this many characters (CSV and JSON keep it whole).
WHY_WIDTH = 200


def cut(text: str, limit: int) -> str:
    """``text`` cut to at most ``limit`` characters at a word boundary, ``…`` marking the cut (a
    cut mid-word, ``olive oil, oni``, reads as a label of its own); a list's comma goes with it.

    >>> cut("greek salad (contains olive oil, onion)", 34)
    'greek salad (contains olive oil…'
    >>> cut("short", 10), cut("abcdefghij", 5)
    ('short', 'abcd…')
    """
    if len(text) <= limit:
        return text
    head = text[:limit - 1]
    if not text[limit - 1].isspace():          # the cut falls inside a word: drop that word
        head = head.rsplit(" ", 1)[0] if " " in head else head
    return head.rstrip(" ,;") + "…"


def cut_note(column: str, texts, limit: int = WHY_WIDTH) -> list[str]:
    """The line to print below a text table whose ``column`` holds ``texts`` and is :func:`cut` at
    ``limit``: one line when any text is longer (a cut said once, not on every row), else none.

    >>> cut_note("why_not", ["short", "x" * 201])
    ['(why_not cut at 200 characters: --csv and --json have it whole)']
    >>> cut_note("why_not", ["short"])
    []
    """
    if any(len(t) > limit for t in texts):
        return [f"({column} cut at {limit} characters: --csv and --json have it whole)"]
    return []
