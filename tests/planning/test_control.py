"""Low-level controller and model-based DWA prediction on the MilliAmpere."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.dynamics import CALM, VesselDynamics
from asvsim.planning.control import SpeedYawRateController
from asvsim.planning.dwa import DWAConfig, plan
from asvsim.planning.model_prediction import ModelPredictor
from asvsim.vessels import get_vessel


@pytest.fixture(scope="module")
def dyn() -> VesselDynamics:
    return VesselDynamics(get_vessel("milliampere"))


def test_allocation_reproduces_the_generalised_force_when_unsaturated(dyn):
    ctrl = SpeedYawRateController(dyn)
    fx = np.array([300.0, -200.0, 0.0])
    mn = np.array([150.0, -80.0, 400.0])
    f = ctrl.allocate(fx, mn)
    xs = np.array([t.x_m for t in dyn.params.thrusters])
    ys = np.array([t.y_m for t in dyn.params.thrusters])
    np.testing.assert_allclose(f[..., 0].sum(axis=1), fx, atol=1e-9)
    np.testing.assert_allclose(f[..., 1].sum(axis=1), 0.0, atol=1e-9)
    np.testing.assert_allclose((xs * f[..., 1] - ys * f[..., 0]).sum(axis=1), mn, atol=1e-9)


def test_allocation_keeps_yaw_and_limits_under_saturation(dyn):
    ctrl = SpeedYawRateController(dyn)
    f = ctrl.allocate(np.array([5000.0]), np.array([900.0]))
    mag = np.hypot(f[..., 0], f[..., 1])
    assert np.all(mag <= 500.0 + 1e-9)
    assert mag.max() == pytest.approx(500.0)
    xs = np.array([t.x_m for t in dyn.params.thrusters])
    assert (xs * f[0, :, 1]).sum() == pytest.approx(900.0)  # yaw moment kept, surge reduced
    assert 0 < f[0, :, 0].sum() < 1000.0


def test_normalised_commands_follow_the_thruster_convention(dyn):
    ctrl = SpeedYawRateController(dyn)
    thrust, angle = ctrl.normalise(np.array([[[250.0, 0.0], [0.0, 500.0]]]))
    np.testing.assert_allclose(thrust, [[0.5, 1.0]])
    np.testing.assert_allclose(angle, [[0.5, 0.75]])  # +90 deg (starboard) of a +-180 deg azimuth
    thrust, angle = dyn.validate_controls(thrust, angle)  # accepted by the model


def test_tracks_speed_and_yaw_rate_setpoints(dyn):
    ctrl = SpeedYawRateController(dyn)
    x = dyn.initial_state(2)
    v_d = np.array([1.2, 1.8])
    w_d = np.array([0.0, -0.08])
    for _ in range(900):
        thrust, angle = ctrl.command(x, v_d, w_d, 0.1)
        x = dyn.step(x, thrust, angle, CALM, dt=0.1)
    nu = dyn.nu(x)
    np.testing.assert_allclose(nu[:, 0], v_d, atol=0.05)
    np.testing.assert_allclose(nu[:, 2], w_d, atol=0.005)


def test_rejects_vessels_without_azimuth_thrusters():
    with pytest.raises(ValueError, match="azimuth"):
        SpeedYawRateController(VesselDynamics(get_vessel("qiuxin")))


def test_model_prediction_matches_a_single_closed_loop_rollout(dyn):
    cfg = DWAConfig(max_speed_mps=2.5, min_speed_mps=0.5, max_accel_mps2=3.0, speed_resolution_mps=0.5)
    x0 = dyn.initial_state(1, eta_n=[5.0, -3.0, 0.4], nu_b=[1.5, 0.0, 0.02])
    pred = ModelPredictor(dyn).bind(x0)
    res = plan(dyn.eta(x0)[0], 1.5, 0.02, np.array([60.0, 30.0]), None, cfg, predictor=pred)
    iv, iw = 1, 2
    v, w = res.speeds_mps[iv], res.yaw_rates_rad_s[iw]
    ctrl = SpeedYawRateController(dyn)
    x = x0.copy()
    for k in range(cfg.n_steps):
        thrust, angle = ctrl.command(x, v, w, cfg.dt_s)
        x = dyn.step(x, thrust, angle, CALM, dt=cfg.dt_s)
        assert res.prediction.x_n[iv, iw, k] == pytest.approx(x[0, 0], abs=1e-9)
        assert res.prediction.psi[iv, iw, k] == pytest.approx(x[0, 2], abs=1e-9)
    # the model's trajectory differs from the linear one: sway and the thrust lag are in it
    lin = plan(dyn.eta(x0)[0], 1.5, 0.02, np.array([60.0, 30.0]), None, cfg)
    gap = math.hypot(
        lin.prediction.x_n[iv, iw, -1] - res.prediction.x_n[iv, iw, -1],
        lin.prediction.y_e[iv, iw, -1] - res.prediction.y_e[iv, iw, -1],
    )
    assert gap > 0.05


def test_dwa_planner_with_model_prediction_avoids_a_wall(dyn):
    from asvsim.planning.dwa import DWAPlanner
    from asvsim.planning.obstacle_map import ObstacleMap

    ys = np.linspace(-60.0, 60.0, 241)
    om = ObstacleMap.from_points(np.stack([np.full_like(ys, 14.0), ys], 1), 0.5, bounds_n=(-30, 60, -60, 60))
    cfg = DWAConfig()
    x0 = dyn.initial_state(1, nu_b=[2.0, 0.0, 0.0])
    predictor = ModelPredictor(dyn).bind(x0)
    planner = DWAPlanner(cfg, prediction="model", predictor=predictor)
    res = planner.plan(dyn.eta(x0)[0], 2.0, 0.0, np.array([40.0, 0.0]), om)
    assert res.feasible
    assert om.distance(res.trajectory_n[1:, :2]).min() > cfg.d_threshold_m
    # heading and speed come from the model: the predicted surge stays below the 25 m/s candidates
    assert res.prediction.speed_end_mps.max() < 3.0
