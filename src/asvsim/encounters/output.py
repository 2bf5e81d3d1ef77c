"""Files of one encounter run: the trajectory CSV and a plot of the tracks with CPA markers.

CSV columns: t_s, ship, x_n, y_n, psi_rad (one row per ship and monitor step; the own ship is "own").
Plot: east (y_n) to the right, north (x_n) up, metres; own ship blue, targets in the colour cycle; at
each target's closest approach a line joins the two ships and is labelled with the range (m).
"""

from __future__ import annotations

import csv
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.encounters.harness import OWN, EncounterResult

TRAJECTORY_COLUMNS = ("t_s", "ship", "x_n", "y_n", "psi_rad")
_COLOURS = ("tab:red", "tab:orange", "tab:purple", "tab:green")


def write_trajectory(result: EncounterResult, path: str | Path) -> Path:
    """The trajectory rows of `result` as CSV at `path`."""
    out = Path(path)
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(TRAJECTORY_COLUMNS)
        for t, ship, x, y, psi in result.trajectory:
            w.writerow([f"{t:.3f}", ship, f"{x:.3f}", f"{y:.3f}", f"{psi:.6f}"])
    return out


def tracks(result: EncounterResult) -> dict[str, np.ndarray]:
    """Per ship, (N, 4) rows [t_s, x_n, y_n, psi_rad]."""
    by: dict[str, list[tuple[float, float, float, float]]] = defaultdict(list)
    for t, ship, x, y, psi in result.trajectory:
        by[ship].append((t, x, y, psi))
    return {k: np.array(v) for k, v in by.items()}


def _draw_world(ax: Any, scene: Any, view: tuple[float, float, float, float]) -> None:
    """The scene's static objects (land, quays, buoys) in grey, clipped to `view` = (x0, y0, x1, y1) (m)."""
    import shapely

    box = shapely.box(*view)
    for obj in scene.objects:
        if not obj.static or len(obj.footprint_n) < 3:
            continue
        shape = obj.polygon().intersection(box)
        for part in getattr(shape, "geoms", [shape]):
            if part.is_empty or part.geom_type != "Polygon":
                continue
            xy = np.asarray(part.exterior.coords)
            ax.fill(xy[:, 1], xy[:, 0], color="0.6", lw=0, zorder=0)
            for hole in part.interiors:  # water inside a quay ring or a shore
                h = np.asarray(hole.coords)
                ax.fill(h[:, 1], h[:, 0], color="white", lw=0, zorder=0)


def plot_run(
    result: EncounterResult, path: str | Path, goal_n: tuple[float, float] | None = None, scene: Any = None
) -> Path:
    """Tracks and CPA markers of `result` to an image file (PNG/SVG/PDF by suffix).

    `scene`: the case's world (`case_scene`), whose static objects are drawn around the tracks.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(path)
    if out.suffix.lower() not in {".png", ".svg", ".pdf"}:
        raise ValueError(f"--plot: must end in .png, .svg or .pdf, got {str(path)!r}")
    tr = tracks(result)
    own = tr[OWN]
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(own[:, 2], own[:, 1], color="tab:blue", lw=2, label="own")
    ax.plot(own[0, 2], own[0, 1], "o", color="tab:blue")
    for k, (name, tgt) in enumerate((n, v) for n, v in tr.items() if n != OWN):
        c = _COLOURS[k % len(_COLOURS)]
        ax.plot(tgt[:, 2], tgt[:, 1], color=c, lw=1.5, label=name)
        ax.plot(tgt[0, 2], tgt[0, 1], "o", color=c)
        m = min(len(own), len(tgt))
        rng = np.hypot(own[:m, 1] - tgt[:m, 1], own[:m, 2] - tgt[:m, 2])
        i = int(np.argmin(rng))
        ax.plot([own[i, 2], tgt[i, 2]], [own[i, 1], tgt[i, 1]], "k--", lw=1)
        ax.plot([own[i, 2], tgt[i, 2]], [own[i, 1], tgt[i, 1]], "kx")
        mid = ((own[i, 2] + tgt[i, 2]) / 2, (own[i, 1] + tgt[i, 1]) / 2)
        ax.annotate(f"CPA {rng[i]:.0f} m at {own[i, 0]:.0f} s", mid, fontsize=8, xytext=(5, 5),
                    textcoords="offset points")  # fmt: skip
    if goal_n is not None:
        ax.plot(goal_n[1], goal_n[0], "*", color="tab:blue", ms=14, label="goal")
    if scene is not None:
        allp = np.concatenate([v[:, 1:3] for v in tr.values()] + ([np.array([goal_n])] if goal_n else []))
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        pad = 0.15 * float(max(hi - lo)) + 10.0
        _draw_world(ax, scene, (lo[0] - pad, lo[1] - pad, hi[0] + pad, hi[1] + pad))
        ax.set_xlim(lo[1] - pad, hi[1] + pad)
        ax.set_ylim(lo[0] - pad, hi[0] + pad)
    verdict = "COLLISION" if result.collision else ("near miss" if result.near_miss else "clear")
    ax.set_title(f"{result.case} — {result.planner}, seed {result.seed}: {verdict}, "
                 f"rule score {result.mean_rule_score:.2f}")  # fmt: skip
    ax.set_xlabel("east y_n (m)")
    ax.set_ylabel("north x_n (m)")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
