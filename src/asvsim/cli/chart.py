"""`asvsim chart`: inspect chart / map files and build worlds from them.

    asvsim chart info FILE [--json]
    asvsim chart build FILE [FILE ...] [--bbox S,W,N,E] [--origin LAT,LON] [--cell M] [--depth M]
                       [--no-cache] [--cache-dir DIR] [--json] [--plot map.png]

FILE: an S-57 / Inland ENC cell (`.000`, its `.001`, `.002`, ... updates applied), an OSM extract
(`.osm`, `.pbf`) or a GeoJSON / GeoPackage / shapefile with S-57 class names (see
`asvsim.world.charts.vector`). Degrees at this edge (bbox south, west, north, east; origin lat,
lon), metres otherwise.

`info --json` prints {"file", "format", "driver", "layers": {layer: count}, "features", "bbox":
[S, W, N, E], "scale", "edition", "update", "issue_date", "update_date", "updates": [files]}.
`build --json` prints, as its last line, the build report: counts (land_polygons, depth_areas,
quays, bridges, buildings, buoys, beacons, obstructions, wrecks, ...), origin_lat, origin_lon, bbox,
hash (same files and options -> same hash), unused layers, cached (true when loaded from the
cache), build_s. `--plot` writes a top view of the world (depth shading, objects by class, buoys in
their colours; east right, north up).
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any


def _floats(text: str, n: int, flag: str, names: str) -> tuple[float, ...]:
    parts = [p for p in text.replace(" ", "").split(",") if p]
    try:
        vals = tuple(float(p) for p in parts)
    except ValueError:
        raise ValueError(f"{flag}: must be {names} (numbers, degrees), got {text!r}") from None
    if len(vals) != n:
        raise ValueError(f"{flag}: must be {n} comma-separated numbers {names}, got {text!r}")
    return vals


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `chart` subcommand (with `info` and `build`)."""
    p = subparsers.add_parser("chart", help="worlds from nautical charts (S-57) and maps (OSM)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    sub = p.add_subparsers(dest="chart_command", metavar="ACTION")
    info = sub.add_parser("info", help="layers, feature counts, box, scale and date of a file")
    info.add_argument("file")
    info.add_argument("--json", action="store_true", help="print the information as JSON")
    info.set_defaults(func=run_info)
    b = sub.add_parser("build", help="build the world of chart / map files and print its report")
    b.add_argument("files", nargs="+", metavar="FILE")
    b.add_argument("--bbox", metavar="S,W,N,E", help="part of the files to use, degrees")
    b.add_argument("--origin", metavar="LAT,LON", help="world origin, degrees (default: the box centre)")
    b.add_argument("--cell", type=float, metavar="M", help="depth grid spacing, m (default: 2 m or coarser)")
    b.add_argument("--depth", type=float, metavar="M", help="depth where the files give none, m")
    b.add_argument("--no-cache", action="store_true", help="build even if the world is cached (and do not store it)")
    b.add_argument("--cache-dir", metavar="DIR", help="cache folder (default $ASVSIM_CACHE_DIR/charts or "
                   "~/.cache/asvsim/charts)")  # fmt: skip
    b.add_argument("--json", action="store_true", help="print the report as JSON (last line)")
    b.add_argument("--quiet", action="store_true", help="no progress bar (none is drawn in pipes or CI logs)")
    b.add_argument("--plot", metavar="FILE", help="write a PNG top view of the world")
    b.set_defaults(func=run_build)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def file_info(path: str) -> dict[str, Any]:
    """What `chart info --json` prints for one file."""
    from asvsim.world.charts.reader import read_source

    src = read_source(path)
    b = src.bounds_lonlat()
    return {
        "file": str(src.path), "format": src.format, "driver": src.info.get("driver"),
        "layers": dict(sorted(src.layer_counts().items())), "features": len(src.features),
        "bbox": None if b is None else [b[1], b[0], b[3], b[2]],
        "scale": src.info.get("scale"), "edition": src.info.get("edition"), "update": src.info.get("update"),
        "issue_date": src.info.get("issue_date"), "update_date": src.info.get("update_date"),
        "updates": [str(f) for f in src.files[1:]],
    }  # fmt: skip


def run_info(args: argparse.Namespace) -> int:
    """`chart info`."""
    info = file_info(args.file)
    if args.json:
        print(json.dumps(info))
    else:
        print(f"{info['file']}: {info['format']} ({info['driver']}), {info['features']} features, bbox {info['bbox']}")
        if info["scale"]:
            print(f"  scale 1:{info['scale']}, edition {info['edition']}, update {info['update']}, "
                  f"issued {info['issue_date']}, updated {info['update_date']}")  # fmt: skip
        for layer, n in info["layers"].items():
            print(f"  {layer:14s} {n}")
    return 0


def run_build(args: argparse.Namespace) -> int:
    """`chart build`."""
    from asvsim.cli.outputs import check_output_file
    from asvsim.world.charts import ChartOptions, build_chart_world, load_chart_world

    check_output_file(args.plot, "--plot")
    bbox = _floats(args.bbox, 4, "--bbox", "S,W,N,E") if args.bbox else None
    origin = _floats(args.origin, 2, "--origin", "LAT,LON") if args.origin else None
    opts = ChartOptions(bbox=bbox, origin=origin, bathymetry_cell_m=args.cell, default_depth_m=args.depth)  # type: ignore[arg-type]
    from asvsim.viz.progress import progress_bar
    from asvsim.world.charts.build import build_stages

    t0 = time.perf_counter()
    with progress_bar(build_stages(args.files), desc="chart build", unit="stage", quiet=args.quiet) as bar:

        def stage(text: str) -> None:
            bar.set_postfix_str(text)
            bar.update(1)

        if args.no_cache:
            world, cached = build_chart_world(args.files, opts, progress=stage), False
        else:
            world, cached = load_chart_world(args.files, opts, cache_dir=args.cache_dir, progress=stage)
    report = {**world.summary(), "cached": cached, "build_s": round(time.perf_counter() - t0, 3)}
    if args.plot:
        plot_world(world, args.plot)
    if args.json:
        print(json.dumps(report))
    else:
        keys = ("land_polygons", "depth_areas", "quays", "bridges", "buildings", "buoys", "beacons", "obstructions",
                "wrecks")  # fmt: skip
        counts = ", ".join(f"{k} {report[k]}" for k in keys)
        print(f"chart world {report['name']}: {report['objects']} objects ({counts}); origin "
              f"{report['origin_lat']:.6f},{report['origin_lon']:.6f}; hash {report['hash'][:16]}"
              f"{' (cached)' if cached else ''}")  # fmt: skip
        if report["unused"]:
            print("  not used: " + ", ".join(f"{k} {v}" for k, v in report["unused"].items()))
    return 0


def plot_world(world: Any, path: str) -> None:
    """A PNG top view: depth grid (blues), objects by class, buoys in their own colours (east right, north up)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from asvsim.world.scene import Bathymetry, SemanticClass

    scene = world.scene
    fig, ax = plt.subplots(figsize=(7, 7))
    if isinstance(scene.depth, Bathymetry):
        b = scene.depth
        nx, ny = b.depth_m.shape
        ext = (b.origin_n[1], b.origin_n[1] + (ny - 1) * b.cell_m, b.origin_n[0], b.origin_n[0] + (nx - 1) * b.cell_m)
        im = ax.imshow(b.depth_m, origin="lower", extent=ext, cmap="Blues", vmin=0.0)
        fig.colorbar(im, ax=ax, shrink=0.7, label="depth [m]")
    colours = {SemanticClass.LAND: "#8a9a5b", SemanticClass.QUAY_WALL: "#6e6a66", SemanticClass.JETTY: "#7a5a3a",
               SemanticClass.BUILDING: "#b5651d", SemanticClass.BRIDGE: "#444444", SemanticClass.PIER: "#222222",
               SemanticClass.UNKNOWN: "#aa00aa"}  # fmt: skip
    for o in scene.objects:
        fp = np.asarray(o.footprint_n)
        if len(fp) < 3:
            continue
        if o.semantic == SemanticClass.BUOY:
            c = o.albedo if o.albedo is not None else (0.9, 0.4, 0.0)
            ax.fill(fp[:, 1], fp[:, 0], color=np.clip(np.asarray(c) ** (1 / 2.2), 0, 1), zorder=4)
            ctr = fp.mean(axis=0)
            ax.plot(ctr[1], ctr[0], "o", ms=4, mfc=np.clip(np.asarray(c) ** (1 / 2.2), 0, 1), mec="k", mew=0.4,
                    zorder=5)  # fmt: skip
        else:
            alpha = 0.6 if o.semantic == SemanticClass.BRIDGE else 1.0
            z = 2 if o.semantic == SemanticClass.LAND else 3  # buildings on land stay visible
            ax.fill(fp[:, 1], fp[:, 0], color=colours.get(o.semantic, "#999999"), alpha=alpha, lw=0, zorder=z)
    w = scene.water_n
    ax.plot(np.r_[w[:, 1], w[:1, 1]], np.r_[w[:, 0], w[:1, 0]], "k-", lw=0.6)
    ax.set_aspect("equal")
    ax.set_xlabel("east y_n [m]")
    ax.set_ylabel("north x_n [m]")
    ax.set_title(f"chart world {scene.name} (origin {world.frame.lat0_deg:.5f}, {world.frame.lon0_deg:.5f})")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
