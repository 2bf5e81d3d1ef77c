"""`asvsim demo`: the default headless scenario of `make run`.

For now: the manoeuvring trials of every registered vessel (speed, turning circle to starboard
and port, zig-zag 10/10), their track plots (PNG) and one JSON summary under --out.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path


def _demo(args: argparse.Namespace) -> int:
    from asvsim import __version__
    from asvsim.trials import plot_tracks, speed_trial, turning_circle, zigzag
    from asvsim.vessels import get_vessel, list_vessels

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary: dict = {"asvsim_version": __version__, "mode": args.mode, "vessels": {}}
    start = time.perf_counter()
    for name in list_vessels():
        params = get_vessel(name)
        rudder = 35.0 if params.model == "mariner" else 20.0
        speed, speed_track = speed_trial(name, 1.0, args.mode)
        stbd, stbd_track = turning_circle(name, rudder, args.mode)
        port, port_track = turning_circle(name, -rudder, args.mode)
        zz, zz_track = zigzag(name, 10.0, args.mode)
        summary["vessels"][name] = {"speed": speed, f"turning_circle_{rudder:+g}": stbd,
                                    f"turning_circle_{-rudder:+g}": port, "zigzag_10": zz}
        plot_tracks({"speed": speed_track}, out / f"{name}_speed.png", f"{params.display_name}: speed trial", speed)
        plot_tracks({f"helm {rudder:+g}": stbd_track, f"helm {-rudder:+g}": port_track},
                    out / f"{name}_turning_circle.png", f"{params.display_name}: turning circles", stbd)
        plot_tracks({"zig-zag 10/10": zz_track}, out / f"{name}_zigzag.png", f"{params.display_name}: zig-zag", zz)
        print(f"{params.display_name:>14}: U = {speed['steady_speed_mps']:.4f} m/s, tactical diameter "
              f"{stbd['tactical_diameter_m']:.1f} m (helm {rudder:+g}), zig-zag overshoot "
              f"{zz['first_overshoot_deg']:.2f} deg")
    summary["wall_time_s"] = round(time.perf_counter() - start, 2)
    (out / "trials.json").write_text(json.dumps(summary, indent=2))
    print(f"wrote {out}/trials.json and {3 * len(summary['vessels'])} plots in {summary['wall_time_s']} s")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `asvsim demo`."""
    parser = subparsers.add_parser("demo", help="run the default headless scenario (make run) into --out",
                                   description="Manoeuvring trials of every registered vessel: plots and "
                                   "a JSON summary under --out.")
    parser.add_argument("--out", default="out", help="output folder (default out/)")
    parser.add_argument("--mode", choices=("paper", "asvsim"), default="paper", help="physics mode")
    parser.set_defaults(func=_demo)
