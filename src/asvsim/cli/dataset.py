"""`asvsim dataset`: generate a labelled camera / LiDAR dataset from a scenario.

    asvsim dataset --scenario S --frames N --out DIR [--seed K] [--workers W] [--ray ADDRESS]
                   [--camera NAME] [--width W] [--height H] [--fov DEG] [--poses random|path|run]
                   [--vessel TYPE] [--traffic N] [--buoys N] [--frame-dt S] [--speed MPS]
                   [--time-of-day H] [--visibility M]
                   [--box-classes vessel,buoy] [--randomize-light] [--no-lidar] [--no-radar] [--quiet]

Scenario: a bundled name (lake, port, canal, pcg_port), a scenario file, or pcg:SEED[:SEGMENTS].
Per frame: rgb/, depth/ (uint16 cm), segmentation/ (colour map), instance/ (ids), semantic/
(classes) PNGs, lidar/ (.npz and .ply), yolo/ txt and labels/ JSON; then annotations/coco.json,
segmentation_colormap_list.csv, nav.csv and manifest.json (seed, scenario, version, sha256 of
every file). Killed and started again with the same arguments, it resumes; the same seed gives the
same bytes whatever --workers / --ray. --ray ADDRESS runs the frames as Ray tasks on that cluster
(its nodes need asvsim and the EGL runtime installed; they return the files and this process writes
them, so no shared file system is needed); --ray local starts a Ray instance on this machine.
--poses run records the frames along one simulated run (the ego a simulated vessel following the
scenario's path, the simulator's traffic; frame k at k * --frame-dt s), for temporal models: the
labels get a "sequence" entry and the traffic keeps its ids from frame to frame.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from asvsim.datasets.generate import DatasetConfig, generate_dataset


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `dataset` subcommand."""
    p = subparsers.add_parser(
        "dataset",
        help="generate a labelled camera/LiDAR dataset",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--scenario", required=True, help="lake | port | canal | pcg_port | FILE | pcg:SEED[:SEGMENTS]")
    p.add_argument("--frames", type=int, required=True, help="number of frames")
    p.add_argument("--out", required=True, help="output folder (resumed if it holds the same dataset)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--workers", type=int, default=1, help="local processes (default 1)")
    p.add_argument("--ray", default=None, metavar="ADDRESS", help="run on a Ray cluster ('local': start one)")
    p.add_argument(
        "--camera",
        default="front_center",
        help="ego camera: front_center|0, front_right|1, "
        "front_left|2, bottom_center|3, back_center|4 (default front_center)",
    )
    p.add_argument("--width", type=int, default=640, help="image width, px (default 640)")
    p.add_argument("--height", type=int, default=480, help="image height, px (default 480)")
    p.add_argument("--fov", type=float, default=90.0, help="horizontal field of view, deg (default 90)")
    p.add_argument(
        "--poses",
        default="random",
        choices=("random", "path", "run"),
        help="random free-water poses, sail the scenario's path, or record a simulated run along it "
        "(default random)",
    )
    p.add_argument("--vessel", default="milliampere", help="ego vessel type (default milliampere)")
    p.add_argument("--traffic", type=int, default=3, help="traffic vessels per frame, or of the run (default 3)")
    p.add_argument("--buoys", type=int, default=8, help="buoys added to the world (default 8)")
    p.add_argument(
        "--frame-dt", type=float, default=1.0, help="simulated seconds between frames, path and run poses (default 1)"
    )
    p.add_argument("--speed", type=float, default=2.0, help="ego speed along the path, m/s (default 2)")
    p.add_argument("--time-of-day", type=float, default=11.0, help="local solar time, h (default 11)")
    p.add_argument("--visibility", type=float, default=8000.0, help="fog visibility, m (default 8000)")
    p.add_argument("--box-classes", default="vessel,buoy", help="classes that get boxes (default vessel,buoy)")
    p.add_argument("--randomize-light", action="store_true",
                   help="random time of day (06:30-17:30) and visibility (300 m-20 km) per frame")
    p.add_argument("--no-lidar", action="store_true", help="do not write LiDAR scans")
    p.add_argument("--no-radar", action="store_true", help="do not write radar images")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run `asvsim dataset`."""
    if not math.isfinite(args.fov):
        raise ValueError(f"--fov must be finite degrees, got {args.fov}")
    cfg = DatasetConfig(
        scenario=args.scenario,
        frames=args.frames,
        seed=args.seed,
        camera=args.camera,
        width=args.width,
        height=args.height,
        fov_deg=args.fov,
        poses=args.poses,
        vessel=args.vessel,
        traffic=args.traffic,
        buoys=args.buoys,
        frame_dt_s=args.frame_dt,
        speed_mps=args.speed,
        time_of_day_h=args.time_of_day,
        visibility_m=args.visibility,
        randomize_light=args.randomize_light,
        lidar=not args.no_lidar,
        radar=not args.no_radar,
        box_classes=tuple(c.strip() for c in args.box_classes.split(",") if c.strip()),
    )
    from asvsim.sensors.camera.render import RenderUnavailable

    try:
        manifest = generate_dataset(
            cfg, args.out, workers=args.workers, ray_address=args.ray, progress_bar=not args.quiet
        )
    except RenderUnavailable as exc:
        print(f"asvsim dataset: error: {exc}", file=sys.stderr)
        return 2
    summary = {
        "out": args.out,
        "frames": manifest["frames"],
        "files": len(manifest["files"]),
        "seed": manifest["seed"],
        "scenario": manifest["scenario"],
    }
    print(
        json.dumps(summary)
        if args.json
        else f"dataset: {summary['frames']} frames, {summary['files']} files in {args.out}"
    )
    return 0
