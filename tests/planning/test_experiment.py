"""The channel experiment closed loop in the Simulator: radar obstacle map, waypoints, outputs, CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely

from asvsim.planning.experiment import ChannelRunConfig, _radar_cfg, radar_obstacle_map, run_channel
from asvsim.planning.outputs import write_outputs

SUMMARY_KEYS = {"collisions", "waypoints_reached", "max_cross_track_m", "rms_cross_track_m", "median_plan_ms"}


@pytest.fixture(scope="module")
def dwa_radar_run():
    return run_channel(ChannelRunConfig())


@pytest.mark.slow
def test_dwa_with_radar_map_reaches_every_waypoint_without_collision(dwa_radar_run, channel):
    run = dwa_radar_run
    s = run.summary()
    assert s["collisions"] == 0
    assert s["waypoints_reached"] == len(channel.waypoints_n) == 11
    assert len(run.switch_times_s) == 11
    # the hull stayed in the water the whole way (independent check against the geometry)
    for eta in run.eta_n[::10]:
        assert not channel.footprint_collides(eta, 5.0, 2.8)
    # errors are the cross-track / heading errors of the active leg, recomputed here from scratch
    i = len(run.time_s) // 3
    a, b = channel.path_n[run.active[i] - 1], channel.path_n[run.active[i]]
    d = (b - a) / np.linalg.norm(b - a)
    e = -(run.eta_n[i, 0] - a[0]) * d[1] + (run.eta_n[i, 1] - a[1]) * d[0]
    assert run.errors.cross_track_m[i] == pytest.approx(e)
    assert s["max_cross_track_m"] < 25.0  # never left the 50 m channel's half-width
    assert s["max_cross_track_m"] >= s["rms_cross_track_m"] > 0


def test_radar_obstacle_map_is_aligned_with_the_world(channel):
    from asvsim.sensors.frames import BodyPose
    from asvsim.sensors.radar.sensor import Radar
    from asvsim.sensors.raycast import SceneCaster

    cfg = ChannelRunConfig()
    scene = channel.to_scene()
    radar = Radar(_radar_cfg(cfg))
    eta = np.array([250.0, 70.0, 0.5])
    data = radar.measure(SceneCaster(scene.static_mesh()), BodyPose.from_eta(eta[None]), scene.objects)
    om = radar_obstacle_map(data.image[0], data.p_radar_n[0], data.metres_per_pixel, cfg.radar_threshold)
    assert om.occupied.sum() > 1000
    pts = om.obstacle_points()
    # every radar obstacle cell lies on land or a moored vessel, or within the PSF smear of one: the
    # range semi-axis is c tau / 4 = 6 m for the 0.08 us pulse; a flipped or transposed image would put
    # the 90th percentile beyond 10 m
    smear = 0.25 * 299792458.0 * radar.cfg.pulse_length_s
    free = shapely.difference(channel.water(), channel.obstacles())
    dist_into_water = np.where(
        shapely.contains_xy(free, pts[:, 0], pts[:, 1]),
        shapely.distance(free.boundary, shapely.points(pts)),
        0.0,
    )
    assert np.percentile(dist_into_water, 90) < 2.0
    assert dist_into_water.max() < smear + 0.5
    # and the clearance the planner reads at the vessel is the geometry's, less at most the smear
    true_clearance = shapely.distance(free.boundary, shapely.Point(eta[0], eta[1]))
    assert true_clearance - smear - 0.5 < om.distance(eta[:2]) <= true_clearance + 0.5


def test_mppi_follows_the_first_legs():
    run = run_channel(ChannelRunConfig(planner="mppi", obstacles="geometry", max_time_s=60.0))
    s = run.summary()
    assert s["collisions"] == 0
    assert s["waypoints_reached"] >= 2
    assert s["planner"] == "mppi"


def test_outputs_and_cli(tmp_path, dwa_radar_run):
    summary = write_outputs(dwa_radar_run, tmp_path / "out")
    assert SUMMARY_KEYS <= set(summary)
    for name in ("summary.json", "trajectory.png", "radar.png", "errors.png", "run.npz"):
        assert (tmp_path / "out" / name).stat().st_size > 0
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == summary

    from asvsim.cli.main import main

    # a short run: exit status 1 because not every waypoint was reached in 40 s
    rc = main(["run", "channel-dwa", "--obstacles", "geometry", "--no-plots", "--max-time", "40",
               "--out-dir", str(tmp_path / "cli"), "--out", str(tmp_path / "traj.csv")])  # fmt: skip
    assert rc == 1
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert 1 <= cli["waypoints_reached"] < 11 and cli["collisions"] == 0
    rows = (tmp_path / "traj.csv").read_text().splitlines()
    assert rows[0].startswith("t_s,x_n_m") and len(rows) > 300


def test_run_config_validation():
    with pytest.raises(ValueError, match="planner"):
        ChannelRunConfig(planner="astar")
    with pytest.raises(ValueError, match="plan_period_s"):
        ChannelRunConfig(plan_period_s=0.0)
