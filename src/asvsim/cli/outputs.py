"""Checks of the output files a command will write, made before it runs.

A bad path then costs nothing and never leaves half a result.
"""

from __future__ import annotations


def check_output_file(path: str | None, flag: str) -> None:
    """`path` (when given) names a file that can be created: not a folder, in a writable folder.

    Raises:
        ValueError: naming `flag` and the problem.
    """
    if path is None:
        return
    from asvsim.viz.video import check_writable

    try:
        check_writable(path)
    except ValueError as exc:
        raise ValueError(f"{flag}: {str(exc).replace('video path ', 'path ')}") from None
