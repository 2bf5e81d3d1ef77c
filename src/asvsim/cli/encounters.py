"""`asvsim encounters`: run one encounter case or benchmark planners over the suites."""

from __future__ import annotations

import argparse
import json
import sys


def _placed(cases: list, world: str, at: str | None) -> list:
    """The cases moved into the world of scenario `world` at `--at X,Y[,DEG]` (ValueError names the field)."""
    from asvsim.encounters.world import place_case

    if not at:
        raise ValueError("--at: required with --world: X,Y or X,Y,DEG (where the case's centre goes, m / deg)")
    try:
        nums = [float(v) for v in at.split(",")]
    except ValueError:
        nums = []
    if len(nums) not in (2, 3):
        raise ValueError(f"--at: X,Y or X,Y,DEG in metres / degrees (where the case's centre goes), got {at!r}")
    return [place_case(c, world, (nums[0], nums[1]), nums[2] if len(nums) == 3 else 0.0) for c in cases]


def _run(args: argparse.Namespace) -> int:
    from asvsim.cli.outputs import check_output_file

    check_output_file(args.trajectory, "--trajectory")
    check_output_file(args.plot, "--plot")
    if args.video:
        from asvsim.cli.recording import parse_size
        from asvsim.viz.video import check_fps, check_writable

        for flag, check, value in (("--fps", check_fps, args.fps), ("--size", parse_size, args.size),
                                   ("--video", check_writable, args.video)):  # fmt: skip
            try:
                check(value)
            except ValueError as exc:  # the message names the option (once)
                msg = str(exc)
                raise ValueError(msg if msg.startswith(flag) else f"{flag}: {msg}") from None
    from asvsim.encounters.harness import run_case
    from asvsim.encounters.suites import get_case, get_suite

    key = args.case
    suite, _, index = key.partition(":")
    cases = [get_case(key, own_vessel=args.vessel)] if index else list(get_suite(suite))
    if not index and args.vessel:
        cases = [get_case(f"{suite}:{c.index}", own_vessel=args.vessel) for c in cases]
    if args.world:
        cases = _placed(cases, args.world, args.at)
    if len(cases) > 1 and (args.trajectory or args.plot or args.video):
        raise ValueError("--trajectory / --plot / --video: name one case (SUITE:CASE)")
    from asvsim.viz.progress import progress_bar

    results = []
    with progress_bar(total=len(cases), desc="encounters", unit="case", quiet=args.quiet or args.json) as bar:
        for case in cases:
            video = None
            if args.video:
                from asvsim.cli.recording import parse_size
                from asvsim.viz.encounter_video import EncounterVideoObserver

                video = EncounterVideoObserver(args.video, fps=args.fps, size=parse_size(args.size))
            try:
                res = run_case(case, args.planner, args.seed, target_behaviour=args.targets,
                               ignore_share=args.ignore_share, observer=video,
                               targets_from=args.targets_from)  # fmt: skip
            finally:
                if video is not None:
                    video.close()
            results.append((case, res))
            bar.update(1)
    if args.trajectory:
        from asvsim.encounters.output import write_trajectory

        write_trajectory(results[0][1], args.trajectory)
    if args.plot:
        from asvsim.encounters.output import plot_run
        from asvsim.encounters.world import case_scene

        case0 = results[0][0]
        world = None if case0.world.kind == "open_water" else case_scene(case0)
        plot_run(results[0][1], args.plot, case0.goal_n, world)
    summaries = [r.summary() for _, r in results]
    if args.json:
        print(json.dumps(summaries[0] if len(summaries) == 1 else {"runs": summaries}))
    else:
        for s in summaries:
            verdict = "COLLISION" if s["collision"] else ("near miss" if s["near_miss"] else "clear")
            print(f"{s['case']:>14} {s['planner']:>6}: {verdict:9} min CPA {s['min_cpa_m']:9.1f} m, "
                  f"rule score {s['mean_rule_score']:.3f}, path {s['path_length_m']:.0f} m, {s['duration_s']:.0f} s")
    return 0


def _bench(args: argparse.Namespace) -> int:
    from asvsim.encounters.bench import summarise, timed_bench, write_tables
    from asvsim.viz.progress import progress_bar

    suites = [s for s in args.suite.split(",") if s]
    planners = [p for p in args.planners.split(",") if p]
    from asvsim.encounters.bench import bench_jobs

    n = len(bench_jobs(suites, planners, args.seeds))
    with progress_bar(total=n, desc="encounters bench", unit="run", quiet=args.quiet or args.json) as bar:
        rows, wall = timed_bench(suites, planners, args.seeds, workers=args.workers, ray_address=args.ray,
                                 own_vessel=args.vessel, progress=bar.update,
                                 targets_from=args.targets_from)  # fmt: skip
    table = summarise(rows)
    for p in table:
        table[p]["wall_s"] = round(wall, 2)
    paths = write_tables(rows, table, args.out)
    if args.json:
        print(json.dumps(table))
    else:
        print((args_out := paths[3]).read_text(), end="")
        print(f"tables and plots in {args_out.parent}", file=sys.stderr)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `asvsim encounters run` and `asvsim encounters bench`."""
    parser = subparsers.add_parser("encounters", help="COLREG encounter suites: run a case, benchmark planners")
    sub = parser.add_subparsers(dest="encounters_command", metavar="ACTION", required=True)
    from asvsim.planning.colav import PLANNERS

    run = sub.add_parser("run", help="sail one case (SUITE:CASE) or a whole suite (SUITE) with a planner")
    run.add_argument("case", help="trafficgen, imazu, channel or random, with :N for case N (1-based)")
    run.add_argument("--planner", default=PLANNERS[0], choices=PLANNERS,
                     help=f"COLAV planner (default {PLANNERS[0]}, the COLREG-aware DWA; none: straight to the goal)")
    run.add_argument("--seed", type=int, default=0, help="0: the case as designed; k > 0: targets perturbed")
    run.add_argument("--vessel", default=None, help="own ship's vessel (the case scaled to it by length)")
    run.add_argument("--targets", default=None, choices=("constant", "waypoints", "reactive"),
                     help="every target's behaviour (default: the case's); reactive: COLREG-abiding")
    run.add_argument("--ignore-share", type=float, default=0.0,
                     help="share of reactive targets that ignore the rules (seeded), [0, 1]")
    run.add_argument("--world", default=None, metavar="SCENARIO",
                     help="sail in this scenario's world (a chart world, a port) instead of the case's own")
    run.add_argument("--at", default=None, metavar="X,Y[,DEG]",
                     help="with --world: where the case's centre goes (world NED m) and its rotation (deg)")
    run.add_argument("--targets-from", default="truth", choices=("truth", "radar"),
                     help="the planner's targets: ground-truth tracks (AIS-like) or ARPA tracks of the own radar")
    run.add_argument("--json", action="store_true", help="print the result as one JSON object (last line)")
    run.add_argument("--trajectory", default=None, help="write t_s, ship, x_n, y_n, psi_rad rows to this CSV")
    run.add_argument("--plot", default=None, help="write a plot of the tracks with CPA markers (PNG)")
    run.add_argument("--video", default=None, metavar="FILE.mp4",
                     help="write an MP4 of the run: map with tracks and CPA markers, classification, rule scores")
    run.add_argument("--fps", type=float, default=10.0, help="video frames per second (one frame per plan period)")
    run.add_argument("--size", default="1280x720", metavar="WxH", help="video size in px (default 1280x720)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.set_defaults(func=_run)
    bench = sub.add_parser("bench", help="every case x seed x planner; tables (CSV, JSON, Markdown) and plots")
    bench.add_argument("--suite", default="imazu", help="comma-separated suites (trafficgen,imazu,channel,random)")
    bench.add_argument("--planners", default=",".join(PLANNERS[:3]), help="comma-separated planners")
    bench.add_argument("--seeds", type=int, default=1, help="seeds 0..K-1 per case")
    bench.add_argument("--workers", type=int, default=1, help="worker processes (same result for any number)")
    bench.add_argument("--ray", default=None, metavar="ADDRESS", help="run on a Ray cluster ('local' starts one)")
    bench.add_argument("--vessel", default=None, help="own ship's vessel (cases scaled to it by length)")
    bench.add_argument("--targets-from", default="truth", choices=("truth", "radar"),
                       help="the planners' targets: ground truth or ARPA tracks of the own radar (slower)")
    bench.add_argument("--out", default="out/encounters", help="folder for the tables and plots")
    bench.add_argument("--json", action="store_true", help="print the per-planner summary as JSON (last line)")
    bench.add_argument("--quiet", action="store_true", help="no progress bar")
    bench.set_defaults(func=_bench)
