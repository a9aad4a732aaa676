"""Text that reaches Graphviz: every label, tooltip and caption of a picture goes through here.

A FOON label can hold anything JSON allows: control characters, quotes, ``<script>``, HTML
entities, ``"; rankdir=LR``, lone surrogates, 10,000 characters. None of it may break the
DOT text or reach the SVG as markup, so every piece of text is shown in its *visible form*:

* control characters (C0, DEL, C1, the line and paragraph separators), the XML
  non-characters U+FFFE/U+FFFF and lone surrogates are written as ``\\xNN`` or ``\\uNNNN``;
  everything else stays as it is (a backslash too);
* a line of a label is cut at :data:`LINE_CHARS` characters with ``…``; a tooltip at
  :data:`TOOLTIP_CHARS` characters with a note saying how many were left out (Graphviz
  refuses any string of 16,384 characters or more);
* then HTML-escaped (``<``, ``>``, ``&``) for HTML-like labels, or backslash-, quote- and
  ampersand-escaped for quoted DOT strings (Graphviz would otherwise read ``\\N`` as the
  node name and ``&lt;`` as an entity).

>>> visible("egg\\n#x\\x00")
'egg\\\\x0a#x\\\\x00'
>>> html_text('<script>"a" & b</script>')
'&lt;script&gt;"a" &amp; b&lt;/script&gt;'
>>> print(dot_string('say "hi"; rankdir=LR &lt;'))
"say \\"hi\\"; rankdir=LR &amp;lt;"
"""
from __future__ import annotations

import html
import re

LINE_CHARS = 60            # characters per line of a node label before it is cut with "…"
CAPTION_CHARS = 220        # characters per line of a caption
TOOLTIP_CHARS = 2000       # a tooltip (the full object) is cut here; Graphviz's limit is 16,384
# C0 and C1 controls, DEL, line/paragraph separators, XML non-characters, surrogates (lone
# ones reach Python from JSON "\ud800" and cannot be written as UTF-8)
_HIDDEN = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\ufffe\uffff\ud800-\udfff]")


def _code(m: re.Match) -> str:
    c = ord(m.group())
    return f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}"


def visible(text: str) -> str:
    """``text`` with every character that could break DOT, XML or UTF-8 written as ``\\xNN`` / ``\\uNNNN``.

    >>> visible("a\\tb\\u2028c\\ud800")
    'a\\\\x09b\\\\u2028c\\\\ud800'
    """
    text = str(text)
    return _HIDDEN.sub(_code, text) if _HIDDEN.search(text) else text


def clip(text: str, limit: int = LINE_CHARS) -> str:
    """The visible form of ``text``, cut to ``limit`` characters with ``…``.

    >>> clip("x" * 100, 10)
    'xxxxxxxxx…'
    """
    text = visible(text)
    return text if len(text) <= limit else text[: limit - 1] + "…"


def html_text(text: str, limit: int = LINE_CHARS) -> str:
    """One line for an HTML-like label: visible, cut, HTML-escaped, backslashes doubled (Graphviz
    reads ``\\N`` in a label as the node's name and ``\\G`` as the graph's)."""
    return html.escape(clip(text, limit), quote=False).replace("\\", "\\\\")


def tooltip_text(text: str) -> str:
    """The visible form of a tooltip, cut at :data:`TOOLTIP_CHARS` with a note of how much was left out.

    >>> tooltip_text("y" * 5000)[-55:]
    'yyyy… (cut here: 3,000 more characters; Graphviz limit)'
    """
    text = visible(text)
    if len(text) <= TOOLTIP_CHARS:
        return text
    return text[:TOOLTIP_CHARS] + f"… (cut here: {len(text) - TOOLTIP_CHARS:,} more characters; Graphviz limit)"


def dot_string(text: str) -> str:
    """A quoted DOT string (for tooltips) that Graphviz shows as :func:`tooltip_text` of ``text``."""
    # a backslash is read twice in a quoted string (as DOT, then as an escString: \\N is the node name)
    body = tooltip_text(text).replace("\\", "\\" * 4).replace('"', '\\"').replace("&", "&amp;")
    return f'"{body}"'
