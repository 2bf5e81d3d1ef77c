"""Progress bars with an ETA (tqdm) for long commands.

Shown on a terminal; silent in pipes and CI logs (stderr is not a TTY, or `CI` is set) and with
`--quiet`.

    with progress_bar(total=200, desc="dataset", unit="frame", quiet=args.quiet) as bar:
        for ...:
            bar.update(1)
"""

from __future__ import annotations

import os
import sys
from types import TracebackType
from typing import Any


def bars_wanted(quiet: bool = False) -> bool:
    """True if a bar should be drawn: not quiet, stderr is a terminal and not a CI run."""
    return not quiet and sys.stderr.isatty() and not os.environ.get("CI")


class Progress:
    """A tqdm bar, or nothing when bars are not wanted (same methods either way)."""

    def __init__(self, total: float | None, desc: str, unit: str, initial: float, quiet: bool) -> None:
        self._bar: Any = None
        if bars_wanted(quiet):
            from tqdm import tqdm

            try:
                size = os.get_terminal_size(sys.stderr.fileno())
                columns, rows = size.columns, size.lines
            except OSError:
                columns = rows = 0
            # A terminal that reports no size (0 x 0): 100 x 24, else tqdm draws nothing.
            self._bar = tqdm(total=total, desc=desc, unit=unit, initial=initial,
                             ncols=None if columns > 0 else 100, nrows=None if rows > 0 else 24)  # fmt: skip

    def update(self, n: float = 1) -> None:
        """Advance by `n` units."""
        if self._bar is not None:
            self._bar.update(n)

    def set_postfix_str(self, text: str) -> None:
        """Show `text` after the bar."""
        if self._bar is not None:
            self._bar.set_postfix_str(text, refresh=False)

    def close(self) -> None:
        """Remove the bar."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()


def progress_bar(
    total: float | None = None, *, desc: str = "", unit: str = "it", initial: float = 0, quiet: bool = False
) -> Progress:
    """A progress bar (a no-op one in pipes, CI logs or when `quiet`)."""
    return Progress(total, desc, unit, initial, quiet)
