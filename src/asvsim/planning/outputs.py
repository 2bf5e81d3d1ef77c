"""Files of a channel run: figures (matplotlib, headless), the JSON summary and the recorded arrays.

``write_outputs(run, out_dir)`` writes

- ``summary.json``: ``{"collisions", "waypoints_reached", "max_cross_track_m", "rms_cross_track_m",
  "median_plan_ms", ...}`` (:meth:`ChannelRun.summary`);
- ``trajectory.png``: the trajectory over the map (land, moored vessels, global path, 10 m switch
  circles, collisions);
- ``radar.png``: a mid-run radar image with the goal as a purple circle, beside the obstacle map with
  the planner's candidate trajectories (as the paper's Fig. 10);
- ``errors.png``: cross-track and heading error over time, waypoint switches dotted (the paper's
  Fig. 11);
- ``run.npz``: time, poses, velocities, active waypoint, commands, errors and planning times.

Plots are map views: east to the right, north up, metres.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.planning.experiment import ChannelRun

__all__ = ["write_outputs"]


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _draw_map(ax: Any, run: ChannelRun) -> None:
    sc = run.scenario
    x0, x1, y0, y1 = sc.bounds_n()
    ax.set_facecolor("#d8cfb8")
    water = np.asarray(sc.water().exterior.coords)
    ax.fill(water[:, 1], water[:, 0], color="#bcd7ee", zorder=0)
    for m in sc.moored:
        p = np.asarray(m.polygon().exterior.coords)
        ax.fill(p[:, 1], p[:, 0], color="#555555", zorder=1)
    ax.set_xlim(y0, y1)
    ax.set_ylim(x0, x1)
    ax.set_aspect("equal")
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")


def plot_trajectory(run: ChannelRun, path: Path) -> None:
    """The trajectory over the channel map."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 6))
    _draw_map(ax, run)
    gp = run.scenario.path_n
    ax.plot(gp[:, 1], gp[:, 0], "k--", lw=0.8, label="global path")
    for i, wp in enumerate(gp[1:]):
        ax.add_patch(plt.Circle((wp[1], wp[0]), run.scenario.switch_radius_m, fill=False, ec="purple", lw=0.8))
        ax.annotate(str(i + 1), (wp[1], wp[0]), fontsize=7, ha="center", va="center")
    ax.plot(run.eta_n[:, 1], run.eta_n[:, 0], "r-", lw=1.2, label=f"{run.config.planner} trajectory")
    for tc in run.collision_times_s:
        i = int(np.searchsorted(run.time_s, tc))
        i = min(i, len(run.time_s) - 1)
        ax.plot(run.eta_n[i, 1], run.eta_n[i, 0], "kx", ms=8)
    s = run.summary()
    ax.set_title(
        f"{run.config.planner.upper()} ({s['prediction']} prediction, {run.config.obstacles} map): "
        f"{s['waypoints_reached']}/{s['waypoints']} waypoints, {s['collisions']} collisions"
    )
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def plot_radar(run: ChannelRun, path: Path) -> None:
    """Radar image with the goal, and the obstacle map with the candidate trajectories."""
    plt = _plt()
    snap = run.snapshot
    if not snap:
        return
    eta, goal, om, res = snap["eta_n"], snap["goal_n"], snap["map"], snap["plan"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    r = run.config.radar_range_m
    extent = [eta[1] - r, eta[1] + r, eta[0] - r, eta[0] + r]
    ax = axes[0]
    if snap.get("image") is not None:
        ax.imshow(snap["image"], cmap="gray", extent=extent, origin="upper", vmin=0, vmax=1)
        ax.set_title(f"radar image at t = {snap['time_s']:.1f} s, goal in purple")
    else:
        ax.imshow(om.occupied, cmap="gray", origin="lower", extent=_map_extent(om))
        ax.set_title(f"obstacle points at t = {snap['time_s']:.1f} s, goal in purple")
    ax.add_patch(plt.Circle((goal[1], goal[0]), run.scenario.switch_radius_m, color="purple", alpha=0.8))
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax = axes[1]
    ax.imshow(om.occupied, cmap="Greys", origin="lower", extent=_map_extent(om), alpha=0.8)
    if hasattr(res, "prediction"):
        px, py = res.prediction.x_n, res.prediction.y_e
        flat_x = px.reshape(-1, px.shape[-1])
        flat_y = py.reshape(-1, py.shape[-1])
        step = max(1, len(flat_x) // 300)
        for i in range(0, len(flat_x), step):
            ax.plot(flat_y[i], flat_x[i], color="tab:green", lw=0.4, alpha=0.5)
        title = f"DWA: {res.n_candidates} candidates, chosen in red"
    else:
        ro = res.rollouts_n
        step = max(1, len(ro) // 300)
        for i in range(0, len(ro), step):
            ax.plot(ro[i, :, 1], ro[i, :, 0], color="tab:green", lw=0.4, alpha=0.5)
        title = f"MPPI: {len(ro)} rollouts, best in red"
    traj = res.trajectory_n
    ax.plot(traj[:, 1], traj[:, 0], "r-", lw=2)
    ax.plot(eta[1], eta[0], "bo", ms=4)
    ax.add_patch(plt.Circle((goal[1], goal[0]), run.scenario.switch_radius_m, color="purple", alpha=0.5))
    w = 40.0
    ax.set_xlim(eta[1] - w, eta[1] + w)
    ax.set_ylim(eta[0] - w, eta[0] + w)
    ax.set_aspect("equal")
    ax.set_title(title)
    ax.set_xlabel("east y (m)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _map_extent(om: Any) -> list[float]:
    n_n, n_e = om.shape
    h = 0.5 * om.resolution_m
    return [
        om.origin_n[1] - h,
        om.origin_n[1] + (n_e - 1) * om.resolution_m + h,
        om.origin_n[0] - h,
        om.origin_n[0] + (n_n - 1) * om.resolution_m + h,
    ]


def plot_errors(run: ChannelRun, path: Path) -> None:
    """Cross-track (top) and heading error (bottom) over time; waypoint switches dotted."""
    plt = _plt()
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    axes[0].plot(run.time_s, run.errors.cross_track_m, "b-", lw=1)
    axes[0].set_ylabel("cross-track error (m)")
    axes[1].plot(run.time_s, np.degrees(run.errors.heading_error_rad), "b-", lw=1)
    axes[1].set_ylabel("heading error (deg)")
    axes[1].set_xlabel("time (s)")
    for ax in axes:
        for ts in run.switch_times_s:
            ax.axvline(ts, color="k", ls=":", lw=0.8)
        ax.axhline(0.0, color="gray", lw=0.5)
        ax.grid(alpha=0.3)
    axes[0].set_title("path-following errors (Lekkas & Fossen 2014); dotted: waypoint switches")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def write_outputs(run: ChannelRun, out_dir: str | Path, *, plots: bool = True) -> dict[str, Any]:
    """Write the run's files into ``out_dir`` (created); returns the summary dict."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary = run.summary()
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    np.savez_compressed(
        out / "run.npz",
        time_s=run.time_s,
        eta_n=run.eta_n,
        nu_b=run.nu_b,
        active=run.active,
        command=run.command,
        cross_track_m=run.errors.cross_track_m,
        heading_error_rad=run.errors.heading_error_rad,
        switch_times_s=np.asarray(run.switch_times_s),
        plan_ms=np.asarray(run.plan_ms),
        path_n=run.scenario.path_n,
    )
    if plots:
        plot_trajectory(run, out / "trajectory.png")
        plot_radar(run, out / "radar.png")
        plot_errors(run, out / "errors.png")
    return summary
