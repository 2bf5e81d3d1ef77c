"""The vectorised DWA against the per-candidate loop reference, analytic motion, and eq. 16 edge cases."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from planning_helpers import radar_like_map  # noqa: I001 (puts benchmarks/ on sys.path first)

from asvsim.planning.channel import ChannelScenario
from asvsim.planning.dwa import (
    DWAConfig,
    DWAPlanner,
    candidate_grid,
    dynamic_window,
    plan,
    predict_linear,
    wrap_angle,
)
from asvsim.planning.dwa_reference import dwa_control_reference, predict_trajectory
from asvsim.planning.obstacle_map import ObstacleMap


def random_state(rng: np.random.Generator, channel: ChannelScenario):
    """A pose in the channel's water, a speed, a yaw rate and the next waypoint as goal."""
    path = channel.path_n
    while True:
        seg = int(rng.integers(0, len(path) - 1))
        a, b = path[seg], path[seg + 1]
        d = (b - a) / np.linalg.norm(b - a)
        p = a + rng.uniform(0, 1) * (b - a) + rng.uniform(-15, 15) * np.array([-d[1], d[0]])
        psi = math.atan2(d[1], d[0]) + rng.normal(0, 0.6)
        eta = np.array([p[0], p[1], float(wrap_angle(psi))])
        if not channel.footprint_collides(eta, 8.0, 4.0):
            return eta, float(rng.uniform(0.0, 8.0)), float(rng.uniform(-0.6, 0.6)), b


CONFIGS = {
    "table4": DWAConfig(),
    "coarse_full": replace(
        DWAConfig(), speed_resolution_mps=2.0, yaw_rate_resolution_rad_s=math.radians(5)
    ).full_window(),
}


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_same_command_as_loop_reference_on_random_states(name, channel, boundary_points):
    cfg = CONFIGS[name]
    rng = np.random.default_rng(8)
    n_infeasible = 0
    for _ in range(12):
        eta, v, w, goal = random_state(rng, channel)
        om = radar_like_map(boundary_points, eta, 60.0)
        res = plan(eta, v, w, goal, om, cfg)
        ref_v, ref_w, ref_cost, ref_feasible = dwa_control_reference(
            eta, v, w, goal, om.obstacle_points(), om.origin_n, om.resolution_m, om.shape, cfg
        )
        assert res.feasible == ref_feasible
        n_infeasible += not res.feasible
        assert (res.speed_mps, res.yaw_rate_rad_s) == (ref_v, ref_w)
        if ref_feasible:
            assert res.cost == pytest.approx(ref_cost, rel=1e-12)
    assert n_infeasible < 12


def test_full_window_is_appendix_a_size():
    cfg = DWAConfig().full_window()
    speeds, yaw_rates = candidate_grid(5.0, 0.0, cfg)
    assert (speeds.size, yaw_rates.size, cfg.n_steps) == (80, 60, 40)
    res = plan(np.zeros(3), 5.0, 0.0, np.array([100.0, 0.0]), None, cfg)
    assert res.n_candidates == 4800
    assert res.prediction.x_n.shape == (80, 60, 40)


def test_dynamic_window_table4_reach():
    cfg = DWAConfig()
    v_lo, v_hi, w_lo, w_hi = dynamic_window(3.0, 0.0, cfg)
    assert (v_lo, v_hi) == pytest.approx((1.0, 5.0))  # a_max dt = 2 m/s, v_min = 1 m/s
    assert (w_lo, w_hi) == pytest.approx((-math.radians(3), math.radians(3)))
    # far outside the limits the window collapses onto the nearest limit
    assert dynamic_window(40.0, 2.0, cfg) == (25.0, 25.0, cfg.max_yaw_rate_rad_s, cfg.max_yaw_rate_rad_s)


def test_linear_prediction_straight_line_and_circle():
    cfg = DWAConfig()
    eta = np.array([10.0, -5.0, 0.3])
    pred = predict_linear(eta, np.array([2.0]), np.array([0.0, 0.2]), cfg)
    k = np.arange(1, 41)
    # omega = 0: a straight line at v dt per step along the heading
    np.testing.assert_allclose(pred.x_n[0, 0], 10.0 + 2.0 * 0.1 * k * math.cos(0.3), atol=1e-12)
    np.testing.assert_allclose(pred.y_e[0, 0], -5.0 + 2.0 * 0.1 * k * math.sin(0.3), atol=1e-12)
    # omega = 0.2: the points lie on the circumcircle of the regular polygon with side v dt, turning
    # to starboard; its centre is R to starboard of ... found from the chord geometry
    w, v, dt = 0.2, 2.0, 0.1
    radius = v * dt / (2.0 * math.sin(w * dt / 2.0))
    # the first chord is at heading psi0 + w dt; the centre is the circumcentre of the polygon
    pts = np.stack([np.r_[eta[0], pred.x_n[0, 1]], np.r_[eta[1], pred.y_e[0, 1]]], axis=1)
    mid_psi = eta[2] + w * dt  # heading of chord 1, from p0 to p1
    mid = 0.5 * (pts[0] + pts[1])
    apothem = radius * math.cos(w * dt / 2.0)
    centre = mid + apothem * np.array([-math.sin(mid_psi), math.cos(mid_psi)])
    np.testing.assert_allclose(np.hypot(*(pts - centre).T), radius, rtol=1e-10)
    np.testing.assert_allclose(pred.psi[0, 1], eta[2] + w * dt * k, atol=1e-12)


def test_prediction_matches_reference_loop():
    cfg = DWAConfig()
    eta = np.array([3.0, 4.0, -2.5])
    pred = predict_linear(eta, np.array([1.3, 7.0]), np.array([-0.4, 0.1]), cfg)
    for iv, v in enumerate([1.3, 7.0]):
        for iw, w in enumerate([-0.4, 0.1]):
            traj = predict_trajectory(np.r_[eta, 0.0, 0.0], v, w, cfg)
            np.testing.assert_allclose(pred.x_n[iv, iw], traj[:, 0], atol=1e-10)
            np.testing.assert_allclose(pred.y_e[iv, iw], traj[:, 1], atol=1e-10)
            np.testing.assert_allclose(pred.psi[0, iw], traj[:, 2], atol=1e-12)


def test_open_water_goal_ahead_goes_straight_at_top_speed():
    cfg = DWAConfig()
    res = plan(np.array([0.0, 0.0, 0.0]), 3.0, 0.0, np.array([500.0, 0.0]), None, cfg)
    assert res.feasible
    assert res.speed_mps == pytest.approx(res.speeds_mps.max())
    assert abs(res.yaw_rate_rad_s) == pytest.approx(np.abs(res.yaw_rates_rad_s).min())


def test_goal_to_starboard_turns_starboard():
    res = plan(np.array([0.0, 0.0, 0.0]), 3.0, 0.0, np.array([0.0, 100.0]), None, DWAConfig())
    assert res.yaw_rate_rad_s > 0  # psi clockwise from north: east is a starboard turn


def test_wall_ahead_is_avoided_and_never_entered():
    # a wall across the path 12 m ahead; the goal lies behind it
    xs = np.full(401, 12.0)
    ys = np.linspace(-100.0, 100.0, 401)
    om = ObstacleMap.from_points(np.stack([xs, ys], 1), 0.5, bounds_n=(-50, 50, -100, 100))
    cfg = DWAConfig()
    res = plan(np.array([0.0, 0.0, 0.0]), 2.0, 0.0, np.array([40.0, 0.0]), om, cfg)
    assert res.feasible
    assert om.distance(res.trajectory_n[1:, :2]).min() > cfg.d_threshold_m
    # candidates whose trajectory comes within d_threshold of the wall are infinite
    assert np.all(np.isinf(res.cost_total[res.d_min_m <= cfg.d_threshold_m]))
    assert np.all(np.isfinite(res.cost_total[res.d_min_m > cfg.d_threshold_m]))


def test_all_colliding_picks_largest_clearance():
    xs = np.full(201, 3.0)
    ys = np.linspace(-50.0, 50.0, 201)
    om = ObstacleMap.from_points(np.stack([xs, ys], 1), 0.5, bounds_n=(-50, 50, -50, 50))
    res = plan(np.array([0.0, 0.0, 0.0]), 5.0, 0.0, np.array([40.0, 0.0]), om, DWAConfig())
    assert not res.feasible and math.isinf(res.cost)
    assert res.d_min_m[res.index] == res.d_min_m.max()


def test_cost_terms_follow_eq16():
    cfg = DWAConfig()
    om = ObstacleMap.from_points(np.array([[30.0, 20.0]]), 0.5, bounds_n=(-50, 50, -50, 50))
    res = plan(np.array([0.0, 0.0, 0.2]), 2.0, 0.05, np.array([40.0, -10.0]), om, cfg)
    iv, iw = 2, 1
    x_end, y_end = res.prediction.x_n[iv, iw, -1], res.prediction.y_e[iv, iw, -1]
    psi_end = res.prediction.psi[0, iw, -1]
    bearing = math.atan2(-10.0 - y_end, 40.0 - x_end)
    err = abs(math.atan2(math.sin(bearing - psi_end), math.cos(bearing - psi_end)))
    assert res.cost_goal[iv, iw] == pytest.approx(0.5 * err)
    assert res.cost_speed[iv, iw] == pytest.approx(0.2 * (25.0 - res.speeds_mps[iv]))
    assert res.cost_obstacle[iv, iw] == pytest.approx(1.0 / res.d_min_m[iv, iw])


def test_config_validation_names_the_field():
    with pytest.raises(ValueError, match="dt_s"):
        DWAConfig(dt_s=0.0)
    with pytest.raises(ValueError, match="min_speed_mps"):
        DWAConfig(min_speed_mps=30.0)
    with pytest.raises(ValueError, match="horizon_s"):
        DWAConfig(horizon_s=0.25, dt_s=0.1)
    with pytest.raises(ValueError, match="goal_n"):
        plan(np.zeros(3), 1.0, 0.0, np.array([np.nan, 0.0]), None)
    with pytest.raises(ValueError, match="predictor"):
        DWAPlanner(prediction="model")
    assert DWAConfig().d_threshold_m == pytest.approx(math.hypot(8, 4) / 2)
