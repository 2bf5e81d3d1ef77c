"""The ASVSim paper's channel-navigation experiment (section V-B1): DWA on a radar obstacle map.

    python examples/channel_dwa.py [--out runs/channel_dwa] [--compare]

Sails the MilliAmpere from (0, 0) through 11 waypoints to (580, 240) m in a 50 m channel with moored
vessels, closed loop in the Simulator: the radar image becomes an obstacle map every antenna
revolution, the vectorised DWA (the paper's eq. 16 and Table 4) chooses (v, omega) every 0.5 s, and a
speed / yaw-rate controller turns it into thruster commands. Writes the trajectory over the map, the
radar image with the goal, cross-track and heading errors with the waypoint switches, and
summary.json. ``--compare`` also runs the DWA with the vessel model as its predictor and MPPI, and
prints the three summaries side by side.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from asvsim.planning.experiment import ChannelRunConfig, run_channel
from asvsim.planning.outputs import write_outputs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="runs/channel_dwa", help="output folder")
    parser.add_argument("--compare", action="store_true", help="also run model-predicted DWA and MPPI")
    args = parser.parse_args()

    runs = {"dwa-linear": ChannelRunConfig()}
    if args.compare:
        runs["dwa-model"] = ChannelRunConfig(prediction="model")
        runs["mppi"] = ChannelRunConfig(planner="mppi")
    results = {}
    for name, cfg in runs.items():
        out = Path(args.out) / name if args.compare else Path(args.out)
        results[name] = write_outputs(run_channel(cfg), out)
        print(f"{name}: {json.dumps(results[name])}")
        print(f"  files in {out}")
    if args.compare:
        keys = ("waypoints_reached", "collisions", "max_cross_track_m", "rms_cross_track_m",
                "max_heading_error_deg", "median_plan_ms", "sim_time_s")  # fmt: skip
        print(f"{'':>24}" + "".join(f"{n:>14}" for n in results))
        for k in keys:
            print(f"{k:>24}" + "".join(f"{results[n][k]:>14}" for n in results))


if __name__ == "__main__":
    main()
