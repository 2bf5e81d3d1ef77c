"""`asvsim replay FILE.mcap|FILE.rrd`: play a recording back into the viewer or into a video.

    asvsim replay run.mcap --video replay.mp4 [--fps 10] [--size 1280x720]
    asvsim replay run.rrd                   # opens the Rerun viewer on the file (needs a display)

With `--video`, the frames of an MCAP recording made by asvsim (`--mcap`) are drawn again (map,
radar panel, HUD) into an MP4. Without it, the Rerun viewer opens the file (`.rrd`, or `.mcap`,
which Rerun reads too).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `replay` subcommand."""
    p = subparsers.add_parser("replay", help="play a recording back into the viewer or a video",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("recording", help="an .mcap or .rrd file recorded by asvsim")
    p.add_argument("--video", metavar="FILE.mp4", help="draw the recording into this MP4 (MCAP recordings)")
    p.add_argument("--fps", type=float, default=10.0, help="video frame rate (default 10)")
    p.add_argument("--size", default="1280x720", metavar="WxH", help="video size in px (default 1280x720)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run `asvsim replay`."""
    from asvsim.cli.recording import parse_size
    from asvsim.viz.video import check_fps, check_writable

    path = Path(args.recording)
    if not path.is_file():
        raise ValueError(f"recording {args.recording!r} does not exist or is not a file")
    suffix = path.suffix.lower()
    if suffix not in (".mcap", ".rrd"):
        raise ValueError(f"recording must be an .mcap or .rrd file, got {args.recording!r}")
    if args.video is None:
        return subprocess.call([sys.executable, "-m", "rerun", str(path)])
    if suffix != ".mcap":
        raise ValueError("--video replays MCAP recordings (record with --mcap); open .rrd files in the Rerun viewer")
    size = parse_size(args.size)
    check_fps(args.fps)
    check_writable(args.video)
    from asvsim.viz.progress import progress_bar
    from asvsim.viz.replay import replay_to_video

    with progress_bar(desc="replay", unit="frame", quiet=args.quiet) as bar:
        n = replay_to_video(path, args.video, fps=args.fps, size=size, progress=bar.update)
    print(f"replay: {n} frames -> {args.video}")
    return 0
