"""Reading a file as text, with the checks every reader shares."""
from __future__ import annotations

from pathlib import Path

from ..errors import ParseError


def read_text(path: str | Path, what: str) -> str:
    """Return the file's text with line ends normalised; refuse empty and binary files."""
    p = Path(path)
    if not p.exists():
        raise ParseError(str(p), None, f"no such file; expected {what}")
    if p.is_dir():
        raise ParseError(str(p), None, f"is a folder; expected {what}")
    data = p.read_bytes()
    if b"\x00" in data[:8192]:
        raise ParseError(str(p), None, f"binary file (NUL bytes); expected {what} as text")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise ParseError(str(p), line, f"not UTF-8 text (byte {e.start}); expected {what}") from None
    if not text.strip():
        raise ParseError(str(p), None, f"empty file; expected {what}")
    return text.replace("\r\n", "\n").replace("\r", "\n")
