"""Turning circles of the Mariner in deep and shallow water, and MilliAmpere drift in a current.

Run: .venv/bin/python examples/sea_trials.py [OUT_DIR]  (writes PNG plots and prints the figures)
"""

from __future__ import annotations

import sys
from pathlib import Path

from asvsim.dynamics import Disturbances
from asvsim.trials import free_run, plot_tracks, turning_circle


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    tracks = {}
    for ratio in (float("inf"), 3.0, 1.5, 1.25):
        depth = 8.23 * ratio
        result, track = turning_circle("mariner", 35.0, depth_m=depth)
        label = "deep" if ratio == float("inf") else f"h/T = {ratio:g}"
        tracks[label] = track
        print(f"Mariner helm +35, {label:>10}: tactical diameter {result['tactical_diameter_m']:7.1f} m, "
              f"steady radius {result['steady_radius_m']:6.1f} m")
    plot_tracks(tracks, out / "mariner_shallow_water.png", "Mariner turning circles, deep and shallow water")

    runs = {}
    for mode in ("paper", "asvsim"):
        result, track = free_run("milliampere", [1, 1], [0.55, 0.5], 300.0, mode=mode,
                                 env=Disturbances(current_speed=0.5, current_dir=0.0))
        runs[mode] = track
        print(f"MilliAmpere turning in a 0.5 m/s northward current, {mode:>6} mode: "
              f"ends at N {result['x_m']:6.1f} m, E {result['y_m']:6.1f} m")
    plot_tracks(runs, out / "milliampere_current.png", "MilliAmpere turning in a current: paper vs asvsim")


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples"))
