"""`asvsim run SCENARIO`: run a scenario headless with constant commands and write its trajectory.

    asvsim run lake --duration 60 --thrust 0.8 --angle 0.5 --out traj.csv --json
    asvsim run path/to/scenario.toml --seed 3 --mode asvsim --sample 0.5
    asvsim run port --settings settings.json --duration 30


SCENARIO is a bundled name (lake, port, canal, pcg_port), a scenario file, or a planning example
(channel-dwa, channel-mppi: see `asvsim.planning.examples`). `--thrust`/`--angle`
are normalised commands applied to every thruster of every vessel (thrust s, angle a in [0, 1],
0.5 straight). The CSV has one row per vessel every `--sample` seconds: t_s, vessel, x_n_m, y_n_m,
psi_rad, u_mps, v_mps, r_radps, collided, object. The summary (text or `--json`) gives final poses,
collisions, the geometry hash and the speed (simulated seconds per wall-clock second).

With `--settings FILE` an AirSim settings.json (SimMode "Vessel") supplies the vessels, their
start poses (NED metres from the scenario's start) and sensors, exactly as `asvsim serve` reads
it; SCENARIO then only supplies the world.

Recording: `--video run.mp4` (map, LiDAR, radar, camera panels and HUD at `--fps` frames per
simulated second), `--mcap run.mcap` (Foxglove / Lichtblick), `--rerun`, `--rerun-save run.rrd`,
`--rerun-serve` (Rerun viewer; web viewer on 127.0.0.1). `asvsim replay run.mcap --video v.mp4`
draws a recording again.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time

from asvsim.sim import Simulator

# Example scenarios run by asvsim.planning (closed-loop local planners in the paper-like channel).
PLANNING_EXAMPLES = ("channel-dwa", "channel-mppi")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `run` subcommand."""
    p = subparsers.add_parser("run", help="run a scenario headless and write its trajectory",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    p.add_argument("scenario", help="bundled scenario name or scenario file")
    p.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--thrust", type=float, default=0.5, help="normalised thrust for all thrusters (default 0.5)")
    p.add_argument("--angle", type=float, default=0.5, help="normalised angle for all thrusters (default 0.5)")
    p.add_argument("--seed", type=int, default=None, help="override the scenario seed")
    p.add_argument("--mode", choices=("paper", "asvsim"), default=None, help="physics mode")
    p.add_argument("--dt", type=float, default=None, help="physics step, s (default: the scenario's)")
    p.add_argument("--sample", type=float, default=1.0, help="trajectory sample period, s (default 1)")
    p.add_argument("--out", metavar="FILE.csv", help="write the trajectory CSV here")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--settings", metavar="SETTINGS.json", help="AirSim settings.json for vessels and sensors")
    from asvsim.cli import recording
    from asvsim.planning.examples import add_arguments as add_planning_arguments

    add_planning_arguments(p)
    recording.add_arguments(p)
    p.set_defaults(func=run)


def _simulator(args: argparse.Namespace) -> Simulator:
    """The scenario's Simulator, or with `--settings` the one `asvsim serve` builds (lockstep clock)."""
    if not args.settings:
        return Simulator.from_scenario(args.scenario, seed=args.seed, mode=args.mode, physics_dt=args.dt)
    from asvsim.rpc.service import ServeConfig, VesselService
    from asvsim.rpc.settings import load_settings

    cfg = ServeConfig(
        settings=load_settings(args.settings), scenario=args.scenario, clock="lockstep", physics_dt=args.dt,
        mode=args.mode or "paper", seed=0 if args.seed is None else args.seed,
    )  # fmt: skip
    return VesselService(cfg).sim


def run(args: argparse.Namespace) -> int:
    """Run the scenario; returns the exit status."""
    from asvsim.cli import recording
    from asvsim.cli.outputs import check_output_file

    if args.dt is not None:
        from asvsim.dynamics.limits import check_physics_dt

        check_physics_dt(args.dt, "--dt")
    check_output_file(args.out, "--out")
    if recording.wanted(args):
        recording.check_arguments(args)
    if args.scenario in PLANNING_EXAMPLES or getattr(args, "planner", None):
        from asvsim.planning.examples import run_example

        return run_example(args, recorder=lambda sim, path: recording.make_recorder(sim, args, waypoints_n=path))
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise ValueError(f"--duration: must be > 0 s, got {args.duration}")
    if not (math.isfinite(args.sample) and args.sample > 0):
        raise ValueError(f"--sample: must be > 0 s, got {args.sample}")
    sim = _simulator(args)
    for name in sim.vessel_names:
        sim.set_controls(name, args.thrust, args.angle)
    every = max(1, int(round(args.sample / sim.physics_dt)))
    total = max(1, int(round(args.duration / sim.physics_dt)))
    rows = []

    def sample() -> None:
        for name in sim.vessel_names:
            st = sim.vessel_state(name)
            info = sim.collision_info(name)
            rows.append([f"{sim.time_s:.6f}", name, *(f"{v:.6f}" for v in (*st.eta_n, *st.nu_b)),
                         int(info.has_collided), info.object_name])  # fmt: skip

    sample()
    rec = recording.make_recorder(sim, args)
    t0 = time.perf_counter()
    done = 0
    from asvsim.viz.progress import progress_bar

    bar = progress_bar(total * sim.physics_dt, desc=str(args.scenario), unit="sim-s", quiet=args.quiet)
    try:
        if rec is not None:
            rec.capture()
        while done < total:
            k = min(every - done % every, total - done)
            if rec is not None:
                k = min(k, rec.steps_to_next_frame())
            sim.step(k)
            done += k
            bar.update(k * sim.physics_dt)
            if done % every == 0 or done == total:
                sample()
            if rec is not None:
                rec.capture()
    finally:
        bar.close()
        if rec is not None:
            rec.close()
    wall = time.perf_counter() - t0
    if args.out:
        with open(args.out, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["t_s", "vessel", "x_n_m", "y_n_m", "psi_rad", "u_mps", "v_mps", "r_radps", "collided",
                        "object"])  # fmt: skip
            w.writerows(rows)
    summary = {
        "scenario": args.scenario,
        "hash": sim.scene.geometry_hash(),
        "time_s": sim.time_s,
        "steps": sim.step_count,
        "realtime_factor": round(sim.time_s / wall, 1) if wall > 0 else None,
        "vessels": {
            n: {
                "eta_n": [float(v) for v in sim.vessel_state(n).eta_n],
                "collided": sim.collision_info(n).has_collided,
                "object": sim.collision_info(n).object_name,
            }
            for n in sim.vessel_names
        },
        "traffic": len(sim.traffic),
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{args.scenario}: {sim.time_s:.1f} s simulated in {wall:.2f} s ({summary['realtime_factor']}x)",
              file=sys.stdout)  # fmt: skip
        for n, v in summary["vessels"].items():
            x, y, psi = v["eta_n"]
            hit = f", collided with {v['object']}" if v["collided"] else ""
            print(f"  {n}: x {x:.1f} m, y {y:.1f} m, heading {math.degrees(psi):.1f} deg{hit}")
    if rec is not None:
        recording.keep_serving(rec)
    return 0
