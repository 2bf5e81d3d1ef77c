"""`asvsim trial`: virtual sea trials (speed, turning-circle, zigzag, run)."""

from __future__ import annotations

import argparse
import json
import math

from asvsim.dynamics import Disturbances


def _floats(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def _check_plot(args: argparse.Namespace) -> None:
    from asvsim.cli.outputs import check_output_file

    check_output_file(args.plot, "--plot")


def _emit(args: argparse.Namespace, result: dict, track, title: str) -> int:
    if args.plot:
        from asvsim.trials import plot_tracks

        plot_tracks({args.vessel: track}, args.plot, title, result)
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:>22}: {value:.4f}" if isinstance(value, float) else f"{key:>22}: {value}")
    return 0


def _speed(args: argparse.Namespace) -> int:
    _check_plot(args)
    from asvsim.trials import speed_trial

    result, track = speed_trial(args.vessel, args.thrust, args.mode, args.dt)
    return _emit(args, result, track, f"speed trial: {args.vessel}, thrust {args.thrust} ({args.mode})")


def _turning(args: argparse.Namespace) -> int:
    _check_plot(args)
    from asvsim.trials import turning_circle

    result, track = turning_circle(args.vessel, args.rudder, args.mode, args.dt, args.depth)
    return _emit(args, result, track, f"turning circle: {args.vessel}, helm {args.rudder:+g} deg ({args.mode})")


def _zigzag(args: argparse.Namespace) -> int:
    _check_plot(args)
    from asvsim.trials import zigzag

    result, track = zigzag(args.vessel, args.angle, args.mode, args.dt)
    return _emit(args, result, track, f"zig-zag {args.angle:g}/{args.angle:g}: {args.vessel} ({args.mode})")


def _run(args: argparse.Namespace) -> int:
    _check_plot(args)
    from asvsim.trials import free_run

    kw: dict = {}
    if args.current:
        kw.update(current_speed=args.current[0], current_dir=math.radians(args.current[1]))
    if args.wind:
        kw.update(wind_speed=args.wind[0], wind_dir=math.radians(args.wind[1]))
    if args.wind_force:
        kw.update(wind_force=args.wind_force[0], wind_force_dir=math.radians(args.wind_force[1]))
    result, track = free_run(args.vessel, args.thrusts, args.angles, args.duration, args.mode, args.dt,
                             Disturbances(**kw))
    return _emit(args, result, track, f"free run: {args.vessel} ({args.mode})")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `asvsim trial` and its four manoeuvres."""
    parser = subparsers.add_parser(
        "trial", help="virtual sea trials: speed, turning circle, zig-zag, free run",
        description="Standard manoeuvring trials on a registered vessel. Each prints its results "
        "(one JSON object with --json) and can draw the track (--plot FILE.png).",
    )
    sub = parser.add_subparsers(dest="trial", metavar="TRIAL", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("--vessel", required=True, help="vessel name (asvsim vessels: milliampere, qiuxin, "
                       "cybership2, mariner)")
        p.add_argument("--mode", choices=("paper", "asvsim"), default="paper",
                       help="physics mode: paper (default, corrected) or asvsim (the original code's quirks)")
        p.add_argument("--dt", type=float, default=None, help="physics step in s (default 0.02; Mariner 0.1)")
        p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
        p.add_argument("--plot", metavar="FILE.png", help="write a PNG of the track")

    p = sub.add_parser("speed", help="acceleration from rest: steady speed, t63, t95",
                       description="All thrusters at --thrust, angles straight, from rest (Mariner: from "
                       "service speed). Prints steady_speed_mps, t63_s, t95_s.")
    common(p)
    p.add_argument("--thrust", type=float, default=1.0, help="normalised thrust s (default 1)")
    p.set_defaults(func=_speed)

    p = sub.add_parser("turning-circle", help="MSS turning-circle protocol",
                       description="Heading 0 at service speed, helm order at t = 100 s, 700 s in all. "
                       "--rudder DEG: positive turns to starboard (MSS ui convention): aft units get theta = "
                       "-DEG, forward units +DEG, the Mariner delta_c = -DEG, fixed twin thrusters "
                       "differential thrust. Prints advance_m, transfer_m, tactical_diameter_m, "
                       "steady_radius_m, final_speed_mps, final_yaw_rate_dps.")
    common(p)
    p.add_argument("--rudder", type=float, required=True, help="helm order in deg, + = starboard turn")
    p.add_argument("--depth", type=float, default=math.inf, help="water depth h in m (default deep water)")
    p.set_defaults(func=_turning)

    p = sub.add_parser("zigzag", help="zig-zag test: overshoots and period",
                       description="Helm +ANGLE until the heading changed by +ANGLE, then -ANGLE, and so on. "
                       "Prints first_overshoot_deg, second_overshoot_deg, period_s.")
    common(p)
    p.add_argument("--angle", type=float, default=10.0, help="helm and heading switch angle in deg (default 10)")
    p.set_defaults(func=_zigzag)

    p = sub.add_parser("run", help="free run with fixed normalised commands",
                       description="Fixed normalised commands from rest at the origin, heading north. "
                       "Prints the final x_m, y_m, psi_deg, u_mps, v_mps, r_dps.")
    common(p)
    p.add_argument("--thrusts", type=_floats, required=True, help="normalised thrust per thruster, e.g. 1,1")
    p.add_argument("--angles", type=_floats, required=True, help="normalised angle per thruster, e.g. 0.55,0.5")
    p.add_argument("--duration", type=float, required=True, help="duration in s")
    p.add_argument("--current", type=float, nargs=2, metavar=("SPEED", "DIR_DEG"),
                   help="current speed m/s and the direction it flows towards, deg from north")
    wind = p.add_mutually_exclusive_group()
    wind.add_argument("--wind", type=float, nargs=2, metavar=("SPEED", "DIR_DEG"),
                      help="wind speed m/s and the direction it comes from, deg from north")
    wind.add_argument("--wind-force", type=float, nargs=2, metavar=("N", "DIR_DEG"),
                      help="the original's wind as a force in N pushing towards DIR_DEG")
    p.set_defaults(func=_run)
