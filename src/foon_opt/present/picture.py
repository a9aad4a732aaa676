"""Writing pictures: Graphviz's ``dot`` turns DOT text into SVG, PNG or PDF.

The ``graphviz`` Python package and the ``dot`` program are used only here (and by
:func:`graphviz_json` for measuring panels), imported when a picture is asked for. Without
either, the DOT text is written instead and the outcome says what to install; when ``dot``
fails (exit status not 0, or no output), :class:`GraphvizError` says why with dot's message,
and nothing is written.

>>> output_format("greek.png")
'png'
"""
from __future__ import annotations

import json
import os
import re
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError, OutputError
from ..io.files import write_atomic
from .dottext import clip

PICTURE_FORMATS = ("svg", "png", "pdf")

#: A PDF's dates as cairo writes them (``/CreationDate (D:20261224114609Z)``).
_PDF_DATE = re.compile(rb"(/(?:CreationDate|ModDate) \(D:)\d{14}")


class GraphvizError(OutputError):
    """Graphviz's ``dot`` could not draw a picture; the message holds what it said."""


@dataclass
class RenderOutcome:
    path: Path                  # the file actually written
    format: str                 # svg | png | pdf | dot
    complete: bool              # False: a picture was asked for but only DOT could be written
    message: str = ""


def output_format(path: str | Path) -> str:
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix in ("dot", "gv"):
        return "dot"
    if suffix in PICTURE_FORMATS:
        return suffix
    raise InputError(f"cannot tell the picture format from {str(path)!r}; end the name with .svg, .png, .pdf or .dot")


def pipe_dot(dot: str, fmt: str, what: str) -> bytes:
    """``dot -T fmt`` on the text; a failure (or no output) is a :class:`GraphvizError` with dot's message."""
    import graphviz

    try:
        with utc_clock():
            data = graphviz.Source(dot).pipe(format=fmt, quiet=True)
    except graphviz.CalledProcessError as e:
        said = (e.stderr or b"").decode("utf-8", "replace") if isinstance(e.stderr, bytes) else str(e.stderr or "")
        said = " | ".join(line.strip() for line in said.splitlines() if line.strip())
        raise GraphvizError(f"Graphviz's dot could not draw {what} (exit {e.returncode}): "
                            f"{clip(said or 'no message', 600)}; write -o FILE.dot to keep the DOT text") from None
    if not data:
        raise GraphvizError(f"Graphviz's dot drew nothing for {what} (no output and no error); "
                            "write -o FILE.dot to keep the DOT text")
    return data


def write_picture(dot: str, path: str | Path) -> RenderOutcome:
    """Write ``dot`` as the file ``path`` names (.svg, .png, .pdf or .dot).

    Without the ``graphviz`` package or the ``dot`` binary, the DOT text goes to
    ``path`` with the suffix ``.dot`` and the outcome says what to install. When ``dot``
    fails, :class:`GraphvizError` (a FoonError: exit 2 on the command line) says why and
    nothing is written.
    """
    path = Path(path)
    fmt = output_format(path)
    if fmt == "dot":
        write_atomic(path, dot)
        return RenderOutcome(path, "dot", True)
    fallback = path.with_suffix(".dot")
    try:
        import graphviz
    except ImportError:
        write_atomic(fallback, dot)
        return RenderOutcome(fallback, "dot", False,
                             f"the graphviz Python package is not installed (pip install 'foon-opt[render]'), "
                             f"so {path} was not drawn; wrote the DOT text to {fallback} instead")
    try:
        data = pipe_dot(dot, fmt, str(path))
    except graphviz.ExecutableNotFound:
        write_atomic(fallback, dot)
        return RenderOutcome(fallback, "dot", False,
                             f"Graphviz's 'dot' program was not found on PATH, so {path} was not drawn; wrote the "
                             f"DOT text to {fallback} instead. Install Graphviz (apt-get install graphviz, brew install "
                             f"graphviz) and run: dot -T{fmt} {fallback} -o {path}")
    write_atomic(path, fixed_dates(data) if fmt == "pdf" else data)
    return RenderOutcome(path, fmt, True)


@contextmanager
def utc_clock():
    """``dot`` run on UTC: cairo writes a PDF's date with the local offset (``-05'00``), which
    :func:`fixed_dates` cannot replace in place (``Z`` is shorter); under UTC it is ``Z``."""
    old = os.environ.get("TZ")
    os.environ["TZ"] = "UTC"
    try:
        yield
    finally:
        if old is None:
            del os.environ["TZ"]
        else:
            os.environ["TZ"] = old


def fixed_dates(pdf: bytes) -> bytes:
    """``pdf`` with its creation date set to 1970-01-01, so that one input gives one file.

    cairo stamps the time of drawing and does not read ``SOURCE_DATE_EPOCH`` (Graphviz 2.43);
    the date keeps its length, so the cross-reference offsets stay right.

    >>> fixed_dates(b"<< /CreationDate (D:20261224114609Z) >>")
    b'<< /CreationDate (D:19700101000000Z) >>'
    """
    return _PDF_DATE.sub(rb"\g<1>19700101000000", pdf)


def graphviz_json(dot: str) -> dict | None:
    """Graphviz's layout of ``dot`` (``dot -Tjson``), or None when Graphviz is missing or fails."""
    try:
        import graphviz
    except ImportError:
        return None
    try:
        return json.loads(graphviz.Source(dot).pipe(format="json", quiet=True))
    except (graphviz.ExecutableNotFound, graphviz.CalledProcessError, ValueError):
        return None
