"""`asvsim serve`: the ASVSim-compatible msgpack-RPC server (AirSim API on 127.0.0.1:41451)."""

from __future__ import annotations

import argparse
import logging
import signal
import threading
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `serve` subcommand."""
    p = subparsers.add_parser(
        "serve",
        help="serve ASVSim's RPC API (msgpack-RPC) so ASVSim/AirSim scripts can drive asvsim",
        description="Run a simulation and serve ASVSim's msgpack-RPC API. ASVSim Python scripts run "
        "against it with `import asvsim.client as airsim` in place of `import cosysairsim as airsim`; "
        "the Matlab client works as it is.",
    )
    p.add_argument(
        "--settings",
        type=Path,
        default=None,
        help='AirSim settings.json (SimMode "Vessel"); default: one MilliAmpere "MilliAmpere" '
        'with GNSS "Gps", IMU "Imu", LiDAR "Lidar1" and the five vessel cameras',
    )
    p.add_argument(
        "--scenario",
        default="port",
        help="world: scenario name (lake, port, canal, pcg_port) or scenario file (default: port)",
    )
    p.add_argument("--host", default=None, help="address to bind (default: the settings' LocalHostIp, else 127.0.0.1)")
    p.add_argument("--port", type=int, default=None, help="TCP port (default: the settings' ApiServerPort, else 41451)")
    p.add_argument(
        "--clock",
        choices=("realtime", "lockstep"),
        default="realtime",
        help="realtime: physics runs on its own thread at ClockSpeed; lockstep: time advances only "
        "on simContinueForTime / simContinueForFrames (default: realtime)",
    )
    p.add_argument(
        "--clock-speed",
        type=float,
        default=None,
        help="simulated seconds per wall second (overrides the settings' ClockSpeed)",
    )
    p.add_argument(
        "--physics-dt",
        type=float,
        default=None,
        help="physics step in seconds (default: the scenario's, 0.01)",
    )
    p.add_argument(
        "--mode",
        choices=("paper", "asvsim"),
        default="paper",
        help="physics mode (asvsim reproduces the original's quirks)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of everything random")
    p.add_argument("--max-request-mb", type=float, default=16.0, help="largest request accepted (MiB)")
    p.add_argument("--max-response-mb", type=float, default=64.0, help="largest response sent (MiB)")
    p.add_argument("--verbose", action="store_true", help="log every connection problem")
    p.set_defaults(func=run)


#: Fastest clock accepted, simulated seconds per wall second (the settings' ClockSpeed cap).
MAX_CLOCK_SPEED = 1.0e6


def run(args: argparse.Namespace) -> int:
    """Build the service, serve until interrupted; returns the exit status."""
    from asvsim.rpc.server import RpcServer
    from asvsim.rpc.service import ServeConfig, VesselService, server_version_string
    from asvsim.rpc.settings import default_settings, load_settings

    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    from asvsim.dynamics.limits import check_physics_dt, check_range

    if args.clock_speed is not None:
        check_range("--clock-speed", args.clock_speed, 0.0, MAX_CLOCK_SPEED, "simulated s per wall s", lo_open=True)
    if args.physics_dt is not None:
        check_physics_dt(args.physics_dt, "--physics-dt")
    check_range("--max-request-mb", args.max_request_mb, 0.001, 1024.0, "MiB")
    check_range("--max-response-mb", args.max_response_mb, 0.001, 1024.0, "MiB")
    settings = load_settings(args.settings) if args.settings else default_settings()
    for key in settings.unknown_keys:
        print(f"asvsim serve: warning: settings key {key} is not known and is ignored")
    host = args.host if args.host is not None else (settings.local_host_ip or "127.0.0.1")
    port = args.port if args.port is not None else settings.api_server_port
    service = VesselService(
        ServeConfig(
            settings=settings,
            scenario=args.scenario,
            clock=args.clock,
            clock_speed=args.clock_speed,
            physics_dt=args.physics_dt,
            mode=args.mode,
            seed=args.seed,
        )
    )
    server = RpcServer(
        host,
        port,
        max_request_bytes=int(args.max_request_mb * 2**20),
        max_response_bytes=int(args.max_response_mb * 2**20),
    )
    service.bind(server)
    try:
        server.listen()
    except OSError as exc:  # not an address of this machine, a port in use, a privileged port
        raise ValueError(f"--host/--port: cannot listen on {host}:{port}: {exc.strerror or exc}") from None
    bound = server.address
    print(
        f"{server_version_string()} serving {', '.join(service.sim.vessel_names)} in "
        f"'{args.scenario}' on {bound[0]}:{bound[1]} (clock {args.clock}, speed "
        f"{service.clock.clock_speed:g}, dt {service.sim.physics_dt:g} s)",
        flush=True,
    )
    stop = threading.Event()

    def _stop(*_: object) -> None:
        stop.set()

    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)
    service.start()
    server.start()
    try:
        while not stop.wait(0.5):
            pass
    finally:
        server.stop()
        service.stop()
    return 0
