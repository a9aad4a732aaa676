"""Files in and out: every reader gets its text here, every writer writes through here.

Reading checks what every reader needs, so that no input can trap the program: a regular
file (or ``-``, standard input), at most :func:`max_input_bytes` long, UTF-8 text without
NUL bytes. A FIFO, a device (``/dev/zero``) or a socket is refused at once, before it is
opened for reading, so nothing blocks and nothing reads forever. :func:`parse_json` is the
one JSON parser of the readers: too deep nesting, lone surrogates and oversized numbers
become errors naming the file and the line. Writing is atomic, so a reader never sees a
half-written file.
"""
from __future__ import annotations

import json
import os
import re
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from ..errors import OutputError, ParseError

STDIN = "-"
#: The default input size limit; ``FOON_OPT_MAX_INPUT_MB`` (a number of MiB) changes it.
MAX_INPUT_MB = 512
_KINDS = ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


class Unwritable(OutputError):
    """A result its output format cannot hold (a label with a line break in a text format, say).

    Raised before anything was written. The message names the object; the caller that knows
    the target (a file, standard output) adds it.

    >>> issubclass(Unwritable, OutputError)
    True
    """


_SINKS: list[Callable[[str], None]] = []


def reader_warning(message: str) -> None:
    """Report a reader's warning when its caller gave no ``warn``.

    It goes to the innermost sink of :func:`reader_warnings` (the command line's console),
    else to stderr as ``warning: MESSAGE``.

    >>> with reader_warnings(print):
    ...     reader_warning("FOON.txt:12: a unit without outputs")
    FOON.txt:12: a unit without outputs
    """
    if _SINKS:
        _SINKS[-1](message)
    else:
        print(f"warning: {message}", file=sys.stderr)


@contextmanager
def reader_warnings(sink: Callable[[str], None]) -> Iterator[None]:
    """Send the readers' default warnings to ``sink`` inside the block.

    >>> seen = []
    >>> with reader_warnings(seen.append):
    ...     reader_warning("f.txt:3: a quirk")
    >>> seen
    ['f.txt:3: a quirk']
    """
    _SINKS.append(sink)
    try:
        yield
    finally:
        _SINKS.pop()


def source_name(path: str | Path) -> str:
    """The name messages use for an input: the path, or ``<stdin>`` for ``-``.

    >>> source_name("-"), source_name("kitchen.json")
    ('<stdin>', 'kitchen.json')
    """
    return "<stdin>" if str(path) == STDIN else str(path)


def _limit_mb() -> float:
    raw = os.environ.get("FOON_OPT_MAX_INPUT_MB", "").strip()
    try:
        mb = float(raw) if raw else MAX_INPUT_MB
    except ValueError:
        return MAX_INPUT_MB
    return mb if mb > 0 and mb != float("inf") else MAX_INPUT_MB


def max_input_bytes() -> int:
    """The largest input read: ``FOON_OPT_MAX_INPUT_MB`` MiB (default 512; a value that is not
    a positive number is ignored).

    >>> max_input_bytes() == 512 * 2 ** 20 or "FOON_OPT_MAX_INPUT_MB" in os.environ
    True
    """
    return int(_limit_mb() * 1024 * 1024)


def _too_big(name: str, size: str, what: str) -> ParseError:
    return ParseError(name, None, f"{size} is more than the input limit of {_limit_mb():g} MiB; expected {what} "
                                  "(set FOON_OPT_MAX_INPUT_MB to a larger number of MiB to read it)")


def _read_bytes(path: str | Path, what: str) -> bytes:
    cap = max_input_bytes()
    if str(path) == STDIN:
        stream = getattr(sys.stdin, "buffer", None)
        if stream is None:
            raise ParseError("<stdin>", None, f"standard input is closed; expected {what}")
        data = stream.read(cap + 1)
        if len(data) > cap:
            raise _too_big("<stdin>", "standard input", what)
        return data
    p = str(path)
    try:
        st = os.stat(p)                   # follows symlinks; never opens the file
    except FileNotFoundError:
        raise ParseError(p, None, f"no such file; expected {what}") from None
    except OSError as e:
        raise ParseError(p, None, f"cannot read it ({e.strerror or e}); expected {what}") from None
    if stat.S_ISDIR(st.st_mode):
        raise ParseError(p, None, f"is a folder; expected {what}")
    if not stat.S_ISREG(st.st_mode):
        kind = next((name for test, name in _KINDS if test(st.st_mode)), "not a regular file")
        raise ParseError(p, None, f"is {kind}, not a regular file; expected {what} (save it to a file, "
                                  "or pass - to read standard input)")
    if st.st_size > cap:
        raise _too_big(p, f"{st.st_size:,} bytes", what)
    try:
        # O_NONBLOCK: if the path became a FIFO since the stat, opening it does not wait for a writer.
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise ParseError(p, None, f"cannot read it ({e.strerror or e}); expected {what}") from None
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(f.fileno())
        if not stat.S_ISREG(st.st_mode):
            raise ParseError(p, None, f"is not a regular file; expected {what}")
        try:
            # read(cap + 1) would reserve the whole cap (512 MiB) for any file; a file that grew
            # since the stat is read on up to the cap
            data = f.read(min(cap, st.st_size) + 1)
            if len(data) > st.st_size:
                data += f.read(cap + 1 - len(data))
        except OSError as e:
            raise ParseError(p, None, f"cannot read it ({e.strerror or e}); expected {what}") from None
    if len(data) > cap:
        raise _too_big(p, "the file", what)
    return data


# Raw control characters besides TAB and the line ends, and Unicode line separators: no FOON,
# kitchen, profile or tree file holds one, and echoed to a terminal they can rewrite it.
_RAW_CONTROL = re.compile("[\x01-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\u2028\u2029]")
_NOT_C0 = bytes(b for b in range(256) if not (0x01 <= b <= 0x1f and b not in (0x09, 0x0a, 0x0d) or b == 0x7f))


def read_binary(path: str | Path, what: str) -> bytes:
    """The bytes of a regular file, with the checks of :func:`read_text` on the file itself
    (no FIFO, device or socket; at most :func:`max_input_bytes`), for the readers of binary
    files (the FOON cache)."""
    return _read_bytes(path, what)


def read_text(path: str | Path, what: str) -> str:
    """Return the text of a regular file (or of standard input for ``-``) with line ends
    normalised to LF.

    Refused, with a :class:`~foon_opt.errors.ParseError` naming the file and saying what was
    expected (``what``): a missing file, a folder, a FIFO, device or socket, a file larger
    than :func:`max_input_bytes`, a NUL byte anywhere (the message gives its line), text that
    is not UTF-8 (its line), another raw control character or a Unicode line separator (its
    line; JSON strings may still hold any character as an escape), an empty file.

    >>> read_text("/dev/zero", "a FOON file")
    Traceback (most recent call last):
    ...
    foon_opt.errors.ParseError: /dev/zero: is a character device, not a regular file; expected a FOON file (save it to a file, or pass - to read standard input)
    """
    data = _read_bytes(path, what)
    text = _checked_text(data, source_name(path), what)
    del data                                  # a 1e6-unit file is 127 MB: not three copies at once
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def decode_text(data: bytes, name: str, what: str) -> str:
    """The text of a file's bytes ``data`` (read by :func:`read_binary`), with every check of
    :func:`read_text` on the content, whose errors name the file ``name``: a caller that
    needs the bytes (the FOON cache hashes them) reads the file once.

    >>> decode_text(b"O\\tcup\\r\\n", "f.txt", "a FOON file")
    'O\\tcup\\n'
    """
    text = _checked_text(data, name, what)
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def _checked_text(data: bytes, name: str, what: str) -> str:
    """``data`` decoded (line ends as they are), or the :class:`ParseError` of :func:`read_text`."""
    nul = data.find(b"\x00")
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        hint = " (UTF-16? save it as UTF-8)" if data[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise ParseError(name, None, f"binary file (NUL bytes); expected {what} as text{hint} (the first "
                                     f"NUL byte is on line {line})")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise ParseError(name, line, f"not UTF-8 text (byte {e.start}); expected {what}") from None
    # (an ASCII file holds no C1 character nor a Unicode line separator: one fast test, not three scans)
    suspect = data.translate(None, _NOT_C0) or not data.isascii() and (
        b"\xc2" in data or b"\xe2\x80\xa8" in data or b"\xe2\x80\xa9" in data)
    bad = _RAW_CONTROL.search(text) if suspect else None        # the byte scan first: it is ten times faster
    if bad is not None:
        line = text.count("\n", 0, bad.start()) + 1
        column = bad.start() - (text.rfind("\n", 0, bad.start()) + 1) + 1
        raise ParseError(name, line, f"control character U+{ord(bad.group()):04X} at column {column}; expected "
                                     f"{what} as text (no FOON file holds one; a label that needs one can only "
                                     "be written in JSON, as an escape)")
    if not text or text.isspace():            # (not text.strip(): no copy of the whole text)
        raise ParseError(name, None, f"empty file; expected {what}")
    return text


# -- JSON ----------------------------------------------------------------------------------------

_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')
_SURROGATE = re.compile(r"(\\+)u([dD][89abAB][0-9a-fA-F]{2}|[dD][c-fC-F][0-9a-fA-F]{2})")
_BRACKET = re.compile(r"[\[\]{}]")
_LONG_NUMBER = re.compile(r"\d{4000,}")
_CONSTANT = re.compile(r"-?\b(?:NaN|Infinity)\b")


def _blank_strings(text: str) -> str:
    """``text`` with the inside of every JSON string blanked, positions and lines kept."""
    return _STRING.sub(lambda m: '"' + " " * (len(m.group()) - 2) + '"', text)


def _line_of(text: str, pos: int) -> int:
    return text.count("\n", 0, pos) + 1


def _deepest(text: str) -> tuple[int, int]:
    """The greatest nesting depth of JSON text and where it is first reached (strings blanked)."""
    depth = best = where = 0
    for m in _BRACKET.finditer(_blank_strings(text)):
        if m.group() in "[{":
            depth += 1
            if depth > best:
                best, where = depth, m.start()
        else:
            depth -= 1
    return best, where


def _lone_surrogate(text: str) -> int | None:
    """The position of a ``\\uD800``-``\\uDFFF`` escape that is not half of a pair, or None."""
    if "\\u" not in text:
        return None
    hits = [(m.start(2) - 1, m.group(2).lower()) for m in _SURROGATE.finditer(text) if len(m.group(1)) % 2]
    for k, (pos, code) in enumerate(hits):
        high = code[1] in "89ab"
        if high:
            nxt = hits[k + 1] if k + 1 < len(hits) else None
            if nxt is None or nxt[0] != pos + 6 or nxt[1][1] in "89ab":
                return pos - 1
        else:
            prev = hits[k - 1] if k else None
            if prev is None or prev[0] != pos - 6 or prev[1][1] not in "89ab":
                return pos - 1
    return None


def parse_json(text: str, path: str, what: str):
    r"""``json.loads`` for the readers: every way JSON text can fail is a ParseError naming
    ``path`` and, where there is one, the line.

    Refused besides invalid JSON: nesting deeper than the parser can go (about 1,000 levels),
    a ``\uD800`` escape that is half of a surrogate pair (no writer could write it), a
    number of more than 4,300 digits, ``NaN`` and ``Infinity``.

    >>> parse_json('[{"label": "egg"}]', "k.json", "a kitchen")
    [{'label': 'egg'}]
    >>> parse_json('["\\ud800"]', "k.json", "a kitchen")
    Traceback (most recent call last):
    ...
    foon_opt.errors.ParseError: k.json:1: a lone surrogate '\\ud800' (half of a UTF-16 pair) is not text; expected a kitchen
    """
    bad = _lone_surrogate(text)
    if bad is not None:
        raise ParseError(path, _line_of(text, bad), f"a lone surrogate {text[bad:bad + 6]!r} (half of a UTF-16 pair) "
                                                    f"is not text; expected {what}")

    def constant(name: str):
        raise ValueError(name)

    try:
        return json.loads(text, parse_constant=constant)
    except json.JSONDecodeError as e:
        raise ParseError(path, e.lineno, f"invalid JSON ({e.msg}, column {e.colno}); expected {what}") from None
    except RecursionError:
        # The C parser stops at the interpreter's recursion limit (about 1,000 levels) and says
        # so cleanly; no reader walks parsed JSON recursively, so shallower nesting is safe.
        depth, where = _deepest(text)
        raise ParseError(path, _line_of(text, where), f"JSON nested {depth:,} levels deep, too deep to read "
                                                      f"(FOON JSON needs 6); expected {what}") from None
    except ValueError as e:  # a number too long to convert, NaN, Infinity
        bare = _blank_strings(text)
        long, const = _LONG_NUMBER.search(bare), _CONSTANT.search(bare)
        if long is not None:
            line, why = _line_of(text, long.start()), f"a number of {len(long.group()):,} digits is too long"
        elif const is not None:
            line, why = _line_of(text, const.start()), f"{const.group()} is not a JSON number"
        else:
            line, why = None, str(e)
        raise ParseError(path, line, f"{why}; expected {what}") from None


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8 with LF line ends) to ``path``, never half-written.

    A new file or a regular file is written to a temporary file beside it and renamed into
    place, keeping the old file's permissions; a symlink is followed (its target is
    replaced). A file with several hard links, a device (``/dev/null``) or a FIFO is written
    through, so that the links or the device stay what they are.

    Raises
    ------
    OutputError
        On every failure (a folder, a missing folder, no permission, a full disk, text that
        is not UTF-8), naming the file.

    >>> import pathlib, tempfile
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> write_atomic(d / "tree.txt", "O\\tegg\\t0\\n")
    >>> (d / "tree.txt").read_text()
    'O\\tegg\\t0\\n'
    >>> write_atomic(d / "missing" / "tree.txt", "")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    foon_opt.errors.OutputError: folder .../missing does not exist; create it first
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


def make_folder(path: str | Path, option: str = "") -> Path:
    """An output folder: made when missing (with its missing parents), else checked to be one.

    Every command that writes into a folder (``--out-dir``, ``demo --out``, ``render -o DIR/``,
    ``export -o DIR/``) goes through here, so the rule is one: a missing output folder is
    made; a file's own folder (``-o DIR/tree.txt``) must exist (:func:`write_atomic`).

    Raises
    ------
    OutputError
        The path, or one of its parents, is a file, or the folder cannot be made (no
        permission, a read-only file system); the message names ``option`` and the path.

    >>> import pathlib, tempfile
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> make_folder(d / "a" / "b").is_dir()
    True
    >>> (d / "f.txt").write_text("")
    0
    >>> make_folder(d / "f.txt" / "sub", "--out-dir")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    foon_opt.errors.OutputError: --out-dir .../f.txt/sub: .../f.txt is a file, not a folder; give a folder
    """
    p = Path(path)
    where = f"{option} {p}".strip()
    for q in (p, *p.parents):
        if q.exists() or q.is_symlink():
            if not q.is_dir():
                raise OutputError(f"{where}: {q} is a file, not a folder; give a folder")
            break
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(f"{where}: cannot make this folder ({e.strerror or e}); give a folder you can "
                          "write to") from None
    return p
