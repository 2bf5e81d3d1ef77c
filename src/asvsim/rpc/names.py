"""Bounded matching of object names against a client's regular expression (`simListSceneObjects`).

AirSim matches names with `std::regex_match`: the whole name must match. Python's `re` backtracks
without limit and holds the interpreter lock while it does, so one pathological pattern such as
`(.*){13}X` would stall every other client and the physics clock for seconds. Patterns are matched
with the `regex` module instead: its engine avoids most catastrophic backtracking, it releases the
lock while matching (`concurrent=True`), and a whole call has a time budget after which it stops
and answers with an error.
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import regex

#: Longest pattern accepted, characters.
MAX_PATTERN_LEN = 1000
#: Time budget of one call over all names, s.
MATCH_BUDGET_S = 0.5


class PatternError(ValueError):
    """A pattern that is too long, invalid, or takes too long to match."""


def compile_pattern(pattern: str) -> regex.Pattern:
    """Compile a client's name pattern (at most `MAX_PATTERN_LEN` characters)."""
    if len(pattern) > MAX_PATTERN_LEN:
        raise PatternError(f"name_regex must be at most {MAX_PATTERN_LEN} characters, got {len(pattern)}")
    try:
        return regex.compile(pattern, flags=regex.VERSION0)
    except regex.error as exc:
        raise PatternError(f"name_regex is not a valid regular expression: {exc}") from exc


def match_names(pattern: str, names: Iterable[str], budget_s: float = MATCH_BUDGET_S) -> list[str]:
    """The names that `pattern` matches whole, in their order.

    Raises:
        PatternError: the pattern is too long or invalid, or matching took more than `budget_s`
            seconds in all (the answer then names the pattern as too costly).
    """
    rx = compile_pattern(pattern)
    deadline = time.monotonic() + budget_s
    out = []
    for name in names:
        left = deadline - time.monotonic()
        try:
            if left <= 0:
                raise TimeoutError
            if rx.fullmatch(name, timeout=left, concurrent=True) is not None:
                out.append(name)
        except TimeoutError:
            raise PatternError(
                f"name_regex {pattern[:80]!r} takes more than {budget_s:g} s to match the scene's names; "
                "use a simpler pattern"
            ) from None
    return out
