"""Recording options shared by the commands that run a simulation (`run`, the planning examples).

    --video FILE.mp4 [--fps N] [--size WxH] [--png-dir DIR] [--view scene|follow]
    --mcap FILE.mcap
    --rerun | --rerun-save FILE.rrd | --rerun-serve

Every output path is checked before the simulation starts, so a bad one costs nothing.
"""

from __future__ import annotations

import argparse
from typing import Any

from asvsim.viz.composite import check_size
from asvsim.viz.video import check_fps, check_writable


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the recording options to a subcommand's parser."""
    g = parser.add_argument_group("recording (video, MCAP, Rerun)")
    g.add_argument("--video", metavar="FILE.mp4", help="write an MP4 of the run (map, sensors, HUD)")
    g.add_argument("--fps", type=float, default=10.0, help="recorded frames per simulated second (default 10)")
    g.add_argument("--size", default="1280x720", metavar="WxH", help="video size in px (default 1280x720)")
    g.add_argument("--png-dir", metavar="DIR", help="also write the video's frames as PNG files")
    g.add_argument("--view", choices=("scene", "follow"), default="scene", help="main map view (default scene)")
    g.add_argument("--mcap", metavar="FILE.mcap", help="record the run as MCAP (Foxglove schemas)")
    g.add_argument("--rerun", action="store_true", help="stream the run to a Rerun viewer on this machine")
    g.add_argument("--rerun-save", metavar="FILE.rrd", help="record the run as a Rerun .rrd file")
    g.add_argument("--rerun-serve", action="store_true", help="serve the Rerun web viewer on 127.0.0.1")


def parse_size(text: str) -> tuple[int, int]:
    """'1280x720' -> (1280, 720), checked (even, 64 to 4096 px)."""
    parts = str(text).lower().split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise ValueError(f"--size must be WIDTHxHEIGHT in px (for example 1280x720), got {text!r}")
    return check_size((int(parts[0]), int(parts[1])))


def wanted(args: argparse.Namespace) -> bool:
    """True if any recording option is set."""
    return bool(args.video or args.png_dir or args.mcap or args.rerun or args.rerun_save or args.rerun_serve)


def check_arguments(args: argparse.Namespace) -> None:
    """Check every recording option before anything runs (ValueError names the option)."""
    check_fps(args.fps)
    parse_size(args.size)
    for flag, path in (("--video", args.video), ("--mcap", args.mcap), ("--rerun-save", args.rerun_save)):
        if path is not None:
            try:
                check_writable(path)
            except ValueError as exc:
                raise ValueError(f"{flag}: {exc}") from exc
    if args.mcap is not None:
        from pathlib import Path

        if Path(args.mcap).exists():
            raise ValueError(f"--mcap: {args.mcap!r} exists; choose another file or remove it")
    if args.png_dir is not None and args.video is None:
        raise ValueError("--png-dir needs --video")


def make_recorder(sim: Any, args: argparse.Namespace, *, ego: str | None = None, waypoints_n: Any = None) -> Any:
    """The `RunRecorder` the options ask for, or None when none is set."""
    if not wanted(args):
        return None
    check_arguments(args)
    from asvsim.viz.recorder import RunRecorder, VideoSink, detail_span_m

    name = ego if ego is not None else sim.vessel_names[0]
    sinks: list[Any] = []
    if args.video:
        length = float(sim.vessel_params(name).length_m)
        sinks.append(VideoSink(sim.scene, args.video, fps=args.fps, size=parse_size(args.size), view=args.view,
                               detail_span_m=detail_span_m(length), png_dir=args.png_dir))  # fmt: skip
    if args.mcap:
        from asvsim.viz.mcap_sink import McapSink

        sinks.append(McapSink(sim.scene, args.mcap, t0_s=float(sim.time_s)))
    if args.rerun or args.rerun_save or args.rerun_serve:
        from asvsim.viz.rerun_sink import RerunSink

        sink = RerunSink(sim.scene, save_path=args.rerun_save, spawn=args.rerun, serve=args.rerun_serve)
        if sink.web_url is not None:
            print(f"rerun web viewer: {sink.web_url}", flush=True)
        sinks.append(sink)
    return RunRecorder(sim, sinks, ego=name, rate_hz=args.fps, waypoints_n=waypoints_n)


def keep_serving(recorder: Any) -> None:
    """With `--rerun-serve`, keep the served viewer up after the run until Ctrl-C (or SIGTERM)."""
    import time

    urls = [getattr(s, "web_url", None) for s in getattr(recorder, "sinks", [])]
    urls = [u for u in urls if u]
    if not urls:
        return
    print(f"run finished; serving the recording at {urls[0]} (Ctrl-C to stop)", flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass

