"""Example planning scenarios run by ``asvsim run NAME``: ``channel-dwa`` and ``channel-mppi``.

    asvsim run channel-dwa --out-dir runs/channel-dwa --json
    asvsim run channel-dwa --prediction model --obstacles geometry
    asvsim run channel-mppi --seed 3
    asvsim run channel-dwa --full-window      # every step scores all 80 x 60 candidates

Each runs :func:`asvsim.planning.experiment.run_channel` and writes into ``--out-dir`` (default
``runs/NAME``): ``summary.json``, ``trajectory.png``, ``radar.png``, ``errors.png`` and ``run.npz``
(:mod:`asvsim.planning.outputs`); ``--out FILE.csv`` also writes the trajectory as CSV.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.planning.experiment import ChannelRun, ChannelRunConfig, run_channel
from asvsim.planning.outputs import write_outputs

__all__ = ["EXAMPLES", "add_arguments", "run_example"]

#: example name -> planner
EXAMPLES = {"channel-dwa": "dwa", "channel-mppi": "mppi"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the planning examples (added to ``asvsim run``)."""
    g = parser.add_argument_group("planning examples (channel-dwa, channel-mppi) and --planner runs")
    g.add_argument("--planner", choices=("dwa", "mppi"), default=None,
                   help="sail the scenario's route (its `route`, else its `goal`) with this planner: "
                        "any scenario file or bundled world, chart worlds too")  # fmt: skip
    g.add_argument("--out-dir", default=None, help="output folder (default runs/NAME)")
    g.add_argument("--prediction", choices=("linear", "model"), default="linear",
                   help="DWA trajectory model: the paper's linear model or the vessel dynamics")  # fmt: skip
    g.add_argument("--obstacles", choices=("radar", "geometry"), default="radar",
                   help="obstacle map from the radar image or from the channel outline")  # fmt: skip
    g.add_argument("--max-time", type=float, default=900.0, help="give up after this many simulated s")
    g.add_argument("--plan-period", type=float, default=0.5, help="seconds between planner calls")
    g.add_argument("--full-window", action="store_true",
                   help="DWA without acceleration limits: the full 4,800-candidate window of Appendix A")  # fmt: skip
    g.add_argument("--no-plots", action="store_true", help="skip the PNG figures")


def config_from_args(args: argparse.Namespace) -> ChannelRunConfig:
    """The run configuration of the CLI arguments (ValueError names a bad field)."""
    cfg = ChannelRunConfig(
        planner=getattr(args, "planner", None) or EXAMPLES[args.scenario],  # type: ignore[arg-type]
        prediction=args.prediction,
        obstacles=args.obstacles,
        max_time_s=float(args.max_time),
        plan_period_s=float(args.plan_period),
    )
    if getattr(args, "full_window", False):
        cfg = replace(cfg, dwa=cfg.dwa.full_window())
    changes: dict[str, Any] = {}
    if getattr(args, "seed", None) is not None:
        changes["seed"] = int(args.seed)
    if getattr(args, "mode", None) is not None:
        changes["physics_mode"] = args.mode
    if getattr(args, "dt", None) is not None:
        changes["dt_s"] = float(args.dt)
    return replace(cfg, **changes) if changes else cfg


def write_csv(run: ChannelRun, path: str) -> None:
    """Write the trajectory CSV.

    Columns: t_s, x_n_m, y_n_m, psi_rad, u_mps, v_mps, r_radps, waypoint, v_cmd, omega_cmd,
    cross_track_m, heading_error_rad.
    """
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["t_s", "x_n_m", "y_n_m", "psi_rad", "u_mps", "v_mps", "r_radps", "waypoint", "v_cmd_mps",
                    "omega_cmd_radps", "cross_track_m", "heading_error_rad"])  # fmt: skip
        for i in range(len(run.time_s)):
            w.writerow([f"{run.time_s[i]:.3f}", *(f"{v:.6f}" for v in run.eta_n[i]), *(f"{v:.6f}" for v in run.nu_b[i]),
                        int(run.active[i]), *(f"{v:.6f}" for v in run.command[i]),
                        f"{run.errors.cross_track_m[i]:.6f}", f"{run.errors.heading_error_rad[i]:.6f}"])  # fmt: skip


def run_example(args: argparse.Namespace, recorder: Callable[[Any, np.ndarray], Any] | None = None) -> int:
    """Run ``args.scenario`` and print the summary.

    ``args.scenario`` is a key of :data:`EXAMPLES`, or any scenario with ``args.planner`` (its route from
    its first vessel, see :mod:`asvsim.planning.scene_route`).

    `recorder(sim, waypoints_n)` may make a recorder (an object with ``capture(plan_n=..., values=...)`` and
    ``close()``, e.g. `asvsim.viz.recorder.RunRecorder`) that sees every step of the run.
    Returns the exit status: 0 on success, 1 when the vessel collided or missed waypoints.
    """
    cfg = config_from_args(args)
    route = None
    if args.scenario not in EXAMPLES:
        from asvsim.planning.scene_route import route_of_scenario
        from asvsim.sim import load_scenario

        route = route_of_scenario(load_scenario(args.scenario))
        cfg = replace(cfg, vessel=route.vessel)
    made: list[Any] = []

    def on_step(sim: Any, plan_n: np.ndarray | None, path: np.ndarray, planned: dict[str, float]) -> None:
        if not made:
            made.append(recorder(sim, path) if recorder is not None else None)
        if made[0] is not None:
            made[0].capture(plan_n=plan_n, values=planned)

    try:
        run = run_channel(cfg, route, on_step=on_step if recorder is not None else None)
    finally:
        if made and made[0] is not None:
            made[0].close()
    out_dir = args.out_dir or f"runs/{Path(str(args.scenario)).stem}"
    summary = write_outputs(run, out_dir, plots=not args.no_plots)
    if getattr(args, "out", None):
        write_csv(run, args.out)
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{args.scenario}: {summary['waypoints_reached']}/{summary['waypoints']} waypoints, "
              f"{summary['collisions']} collisions, cross-track max {summary['max_cross_track_m']:.2f} m "
              f"rms {summary['rms_cross_track_m']:.2f} m, median plan {summary['median_plan_ms']:.2f} ms "
              f"({summary['sim_time_s']:.0f} s simulated); files in {out_dir}")  # fmt: skip
    ok = summary["collisions"] == 0 and summary["waypoints_reached"] == summary["waypoints"]
    return 0 if ok and math.isfinite(float(np.sum(run.eta_n))) else 1
