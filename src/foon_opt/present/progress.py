"""A progress bar on stderr for long batches and grids (nothing when quiet)."""
from __future__ import annotations

import sys


class Progress:
    """``label [#####.....] done/total key``, redrawn in place; a newline when complete. Drawn
    only on a terminal, so that logs of long runs do not fill with redraws."""

    def __init__(self, total: int, done: int = 0, label: str = "", stream=None, quiet: bool = False):
        self.total, self.done, self.label = total, done, label
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.quiet = quiet or not (isatty and isatty())

    def step(self, key: str = "") -> None:
        self.done += 1
        if self.quiet:
            return
        width = 30
        fill = int(width * self.done / max(self.total, 1))
        self.stream.write(f"\r{self.label} [{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total} "
                          f"{key[:40]:<40}")
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()
