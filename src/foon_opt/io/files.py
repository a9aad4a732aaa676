"""Files in and out: every reader gets its text here, every writer writes through here.

Reading checks what every reader needs (exists, is a file, is text); writing is atomic, so
a reader never sees a half-written file.
"""
from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from ..errors import OutputError, ParseError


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


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8 with LF line ends) to ``path``, never half-written.

    A new file or a regular file is written to a temporary file beside it and renamed into
    place, keeping the old file's permissions; a symlink is followed (its target is
    replaced). A file with several hard links, a device (``/dev/null``) or a FIFO is written
    through, so that the links or the device stay what they are. Every failure (a folder,
    a missing folder, no permission, a full disk, text that is not UTF-8) raises
    :class:`~foon_opt.errors.OutputError` naming the file.
    """
    p = Path(path)
    if isinstance(data, str):
        try:
            data = data.encode("utf-8")
        except UnicodeEncodeError as e:
            raise OutputError(f"{p}: cannot write {data[max(e.start - 20, 0):e.end + 20]!r} as UTF-8 "
                              f"({e.reason}); a label holds a character that is not text") from None
    target = p.resolve() if p.is_symlink() else p
    try:
        st = target.stat()
    except FileNotFoundError:
        st = None
    except OSError as e:
        raise OutputError(f"{p}: {e.strerror or e}") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{p} is a folder; give a file name to write")
    if st is not None and (not stat.S_ISREG(st.st_mode) or st.st_nlink > 1):
        _write_through(p, target, data)
        return
    if not target.parent.is_dir():
        raise OutputError(f"folder {target.parent} does not exist; create it first")
    try:
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as e:
        raise OutputError(f"{p}: cannot write in {target.parent}: {e.strerror or e}") from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        if st is not None:
            mode = stat.S_IMODE(st.st_mode)
        else:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask         # mkstemp makes 0600; follow the umask like open() does
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except OSError as e:
        Path(tmp).unlink(missing_ok=True)
        raise OutputError(f"{p}: {e.strerror or e}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _write_through(p: Path, target: Path, data: bytes) -> None:
    try:
        with open(target, "wb") as f:
            f.write(data)
    except OSError as e:
        raise OutputError(f"{p}: {e.strerror or e}") from None
