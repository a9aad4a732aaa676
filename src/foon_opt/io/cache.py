"""A cache of read FOONs, keyed by the files' content: a repeated load skips the parsing.

:func:`~foon_opt.io.foonfile.read_foon` reads the FOON files' bytes (the checks of
:func:`~foon_opt.io.files.read_text` on the file itself still apply; those on the text, when
the files are parsed), hashes them with the options that change the reading (format,
identity, quirks) and the reader's own code, and looks for the FOON in
the cache folder under that key. A hit rebuilds the same :class:`~foon_opt.foon.Foon` (the
same units, objects, state lines, ids and goal marks) and gives the same warnings the
parse gave; a miss parses and stores the result. A changed file changes the key, so a
stale entry is never read (old entries are simply not used again).

An entry is a JSON header and one block of integer arrays read by numpy (no pickle: nothing
in it is ever executed; a CRC-32 of the block catches a damaged file). An entry is used only
when it is a regular file owned by this user, not writable by others, not larger than
:data:`MAX_ENTRY_BYTES`, and it passes every check of its shape and its ids; anything else
(a corrupt or hostile file, a folder that cannot be written) means the files are parsed, and
one warning per process says why.

Where: ``$FOON_OPT_CACHE_DIR``, else ``$XDG_CACHE_HOME/foon_opt``, else
``~/.cache/foon_opt``. ``FOON_OPT_CACHE=0`` (or ``off``, ``no``, ``false``) turns it off.
"""
from __future__ import annotations

import hashlib
import os
import stat
from collections.abc import Callable, Sequence
from pathlib import Path

from ..errors import FoonError
from ..foon import Foon
from .cacheformat import CACHE_VERSION, dump_foon, load_foon
from .files import read_binary, write_atomic

__all__ = ["CACHE_VERSION", "MAX_CACHED_UNITS", "MAX_ENTRY_BYTES", "cache_dir", "cache_enabled", "cache_key", "dump_foon",
           "forget_warnings", "load_foon", "lookup", "store"]

MAX_ENTRY_BYTES = 256 << 20
#: Larger FOONs are parsed each time, not kept: there the entry saves nothing. Measured on the
#: FOON-shaped file of 1e5 units (experiments/bench_pathological.py): parsing 1.65 s, storing
#: the entry 1.4 s more (and twice the memory), building every object and unit from it 2.8 s;
#: on course-2021-10 (2,376 units) a hit is about 19x faster than parsing (2.2 against 40 ms
#: of CPU), 7x with the FOON's four lists of ids made.
MAX_CACHED_UNITS = 50_000
_OFF = ("0", "off", "no", "false")
#: The reader's sources in the key; files.py too, since a hit skips its checks of the text (they
#: passed on these very bytes when the entry was made, unless they have changed since).
_CODE = ("text.py", "textlines.py", "textunits.py", "textvalues.py", "texttables.py", "textwrite.py", "jsonfmt.py",
         "foonfile.py", "cache.py", "cacheformat.py", "files.py")
_warned: list[str] = []


def cache_enabled() -> bool:
    """False when ``FOON_OPT_CACHE`` says ``0``, ``off``, ``no`` or ``false``."""
    return os.environ.get("FOON_OPT_CACHE", "1").strip().lower() not in _OFF


def cache_dir() -> Path:
    """The cache folder (not created here).

    >>> isinstance(cache_dir(), Path)
    True
    """
    d = os.environ.get("FOON_OPT_CACHE_DIR")
    if d:
        return Path(d)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "foon_opt"


def forget_warnings() -> None:
    """Let the next problem with the cache be said again (it is said once per process)."""
    _warned.clear()


def _warn_once(warn: Callable[[str], None], message: str) -> None:
    if not _warned:
        _warned.append(message)
        warn(f"{message}; the FOON files are parsed instead (set FOON_OPT_CACHE=0 to turn the cache off)")


_code_hash: list[str] = []


def _code() -> str:
    """A hash of the reader's own source, so that a changed reader never reads old entries."""
    if not _code_hash:
        h = hashlib.sha256()
        here = Path(__file__).resolve().parent
        # the objects' classes and their identity rules build what the readers read
        for name in (*_CODE, "../model.py", "../identity.py", "../foon.py"):
            try:
                h.update((here / name).read_bytes())
            except OSError:
                h.update(name.encode())
        _code_hash.append(h.hexdigest())
    return _code_hash[0]


def cache_key(files: Sequence[tuple[str, bytes]], fmt: str, identity: str | None, quirks: bool) -> str:
    """The key of a reading: each file's name and bytes, the options, the reader's version.

    The bytes as read, not the decoded text: a hit then needs no decoding (the checks of
    :func:`~foon_opt.io.files.read_text` passed when the entry was made, on these very bytes).

    >>> cache_key([("f.txt", b"O\\ta\\n")], "auto", None, False) == cache_key([("f.txt", b"O\\ta\\n")], "auto", None, True)
    False
    """
    h = hashlib.sha256(f"{CACHE_VERSION}\0{_code()}\0{fmt}\0{identity}\0{quirks}\0{len(files)}".encode())
    for name, data in files:
        h.update(f"\0{name}\0{len(data)}\0".encode("utf-8", "surrogatepass"))
        h.update(data)
    return h.hexdigest()


# -- the folder -----------------------------------------------------------------------------------

def _entry(key: str) -> Path:
    return cache_dir() / f"foon-{key[:40]}.bin"


def lookup(key: str, warn: Callable[[str], None]) -> tuple[Foon, list[str]] | None:
    """The cached FOON and its warnings under ``key``, or None (a miss, or an entry not to
    be trusted: then one warning per process)."""
    path = _entry(key)
    try:
        st = path.lstat()
    except OSError:
        return None
    if not stat.S_ISREG(st.st_mode) or (hasattr(os, "getuid") and st.st_uid != os.getuid()) or \
            st.st_mode & (stat.S_IWGRP | stat.S_IWOTH) or st.st_size > MAX_ENTRY_BYTES:
        _warn_once(warn, f"cache entry {path} is not a regular file of this user's, writable by no one else")
        return None
    try:
        foon, warnings = load_foon(read_binary(path, "a foon_opt cache entry"))
    except (FoonError, ValueError) as e:
        _warn_once(warn, f"cache entry {path} cannot be used ({e})")
        return None
    return foon, warnings


def store(key: str, foon: Foon, warnings: Sequence[str], warn: Callable[[str], None]) -> None:
    """Keep the FOON under ``key``; a folder that cannot be written gives one warning per
    process and nothing else. Whatever stands at the entry's name and is not a plain file of
    this user's (a link, say, to a file elsewhere) is removed first, never written through.
    A FOON of more than :data:`MAX_CACHED_UNITS` units is not kept."""
    if foon.n_units > MAX_CACHED_UNITS:
        return
    text = dump_foon(foon, warnings)
    if text is None:
        return
    folder = cache_dir()
    path = _entry(key)
    try:
        folder.mkdir(mode=0o700, parents=True, exist_ok=True)
        try:
            st = path.lstat()
        except FileNotFoundError:
            st = None
        if st is not None and (not stat.S_ISREG(st.st_mode) or st.st_nlink != 1 or
                               (hasattr(os, "getuid") and st.st_uid != os.getuid())):
            path.unlink()
        write_atomic(path, text)
    except (OSError, FoonError) as e:
        _warn_once(warn, f"cannot write the cache in {folder} ({e})")
