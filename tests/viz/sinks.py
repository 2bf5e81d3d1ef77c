"""Test helper sinks for `asvsim.viz.recorder.RunRecorder` (imported as `from sinks import Keep`)."""

from __future__ import annotations


class Keep:
    """A sink that keeps the captures (the reference the recordings are compared with)."""

    def __init__(self) -> None:
        self.captures: list = []

    def write(self, capture) -> None:
        self.captures.append(capture)

    def close(self) -> None:
        pass
