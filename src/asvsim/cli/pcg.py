"""`asvsim pcg`: generate a procedural port channel and print its summary.

    asvsim pcg --seed S --segments N [--length MIN MAX] [--angle MIN MAX] [--width MIN MAX]
               [--inlets K] --json [--plot FILE]

Lengths and widths in metres, angles in degrees (turn between consecutive segments). `--json`
prints `{"hash", "goals": [[x, y], ...], "min_width_m", "max_width_m", "length_m"}` (goals in the
world NED frame, metres); without it a short text summary is printed. `--plot FILE` writes a PNG of
the channel (east to the right, north up).
"""

from __future__ import annotations

import argparse
import json

from asvsim.world.pcg import PortChannel, PortParams, generate_port


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `pcg` subcommand."""
    p = subparsers.add_parser(
        "pcg",
        help="generate a procedural port channel",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--segments", type=int, default=10, help="number of segments (default 10)")
    p.add_argument(
        "--length",
        type=float,
        nargs=2,
        metavar=("MIN", "MAX"),
        default=(30.0, 60.0),
        help="segment length range, m (default 30 60)",
    )
    p.add_argument(
        "--angle",
        type=float,
        nargs=2,
        metavar=("MIN", "MAX"),
        default=(-45.0, 45.0),
        help="turn between segments, deg (default -45 45)",
    )
    p.add_argument(
        "--width",
        type=float,
        nargs=2,
        metavar=("MIN", "MAX"),
        default=(25.0, 45.0),
        help="channel width range, m (default 25 45)",
    )
    p.add_argument("--inlets", type=int, default=0, help="basins off the channel (default 0)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--plot", metavar="FILE", help="write a PNG plot of the channel")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Generate, print, optionally plot; returns the exit status."""
    from asvsim.cli.outputs import check_output_file

    check_output_file(args.plot, "--plot")
    params = PortParams(
        segments=args.segments,
        seed=args.seed,
        length_m=tuple(args.length),
        angle_deg=tuple(args.angle),
        width_m=tuple(args.width),
        inlets=args.inlets,
    )
    port = generate_port(params)
    summary = port.summary()
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"port seed {args.seed}: {port.segments} segments, {summary['length_m']:.1f} m long, "
            f"width {summary['min_width_m']:.1f}-{summary['max_width_m']:.1f} m, hash {summary['hash'][:16]}"
        )
    if args.plot:
        plot_port(port, args.plot)
    return 0


def plot_port(port: PortChannel, path: str) -> None:
    """Write a PNG of the channel: water, quay wall, centre line, goals and gates (east right, north up)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scene = port.scene
    fig, ax = plt.subplots(figsize=(7, 7))
    quay = scene.objects[0]
    ax.fill(quay.footprint_n[:, 1], quay.footprint_n[:, 0], color="0.55", label="quay wall")
    ax.fill(scene.water_n[:, 1], scene.water_n[:, 0], color="#9cc9e8", label="water")
    ax.plot(port.centre_n[:, 1], port.centre_n[:, 0], "k--", lw=0.8, label="centre line")
    for k, g in enumerate(port.goals(), start=1):
        ax.plot([g.left_n[1], g.right_n[1]], [g.left_n[0], g.right_n[0]], "g-", lw=1)
        ax.annotate(str(k), (g.centre_n[1], g.centre_n[0]), fontsize=7)
    ax.plot(port.centre_n[0, 1], port.centre_n[0, 0], "r^", label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("east y_n [m]")
    ax.set_ylabel("north x_n [m]")
    ax.set_title(f"PCG port, seed {port.params.seed}, {port.segments} segments")
    ax.legend(loc="best", fontsize=7)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
