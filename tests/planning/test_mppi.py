"""MPPI: seeded, bounded, heads for the goal, keeps clear of a wall it sees in the distance transform."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.dynamics import CALM, VesselDynamics
from asvsim.planning.control import SpeedYawRateController
from asvsim.planning.mppi import MPPIConfig, MPPIPlanner
from asvsim.planning.obstacle_map import ObstacleMap
from asvsim.vessels import get_vessel


@pytest.fixture(scope="module")
def dyn() -> VesselDynamics:
    return VesselDynamics(get_vessel("milliampere"))


def closed_loop(dyn, planner, goal, om, seconds, leg_start=None):
    ctrl = SpeedYawRateController(dyn)
    x = dyn.initial_state(1, nu_b=[1.5, 0.0, 0.0])
    track = []
    for k in range(int(seconds / 0.1)):
        if k % 5 == 0:
            res = planner.plan(x, goal, om, leg_start)
        thrust, angle = ctrl.command(x, res.speed_mps, res.yaw_rate_rad_s, 0.1)
        x = dyn.step(x, thrust, angle, CALM, dt=0.1)
        track.append(x[0, :3].copy())
    return np.array(track), res


def test_same_seed_same_plan_and_limits_respected(dyn):
    cfg = MPPIConfig(n_samples=64, horizon_steps=10)
    x = dyn.initial_state(1, nu_b=[1.0, 0.0, 0.0])
    a = MPPIPlanner(dyn, cfg, rng=np.random.default_rng(5)).plan(x, np.array([50.0, 20.0]), None)
    b = MPPIPlanner(dyn, cfg, rng=np.random.default_rng(5)).plan(x, np.array([50.0, 20.0]), None)
    assert (a.speed_mps, a.yaw_rate_rad_s) == (b.speed_mps, b.yaw_rate_rad_s)
    assert cfg.min_speed_mps <= a.speed_mps <= cfg.max_speed_mps
    assert abs(a.yaw_rate_rad_s) <= cfg.max_yaw_rate_rad_s
    assert a.weights.shape == (64,) and a.weights.sum() == pytest.approx(1.0)
    assert a.rollouts_n.shape == (64, 10, 2)


def test_reaches_a_goal_to_starboard(dyn):
    planner = MPPIPlanner(dyn, MPPIConfig(n_samples=128, horizon_steps=20), rng=np.random.default_rng(0))
    goal = np.array([40.0, 40.0])
    track, _ = closed_loop(dyn, planner, goal, None, 60.0)
    dist = np.hypot(track[:, 0] - goal[0], track[:, 1] - goal[1])
    assert dist.min() < 5.0


def test_keeps_clear_of_a_wall_beside_the_leg(dyn):
    # a wall 6 m to starboard of a northbound leg; the collision distance is 4 m
    xs = np.linspace(-20.0, 120.0, 281)
    om = ObstacleMap.from_points(np.stack([xs, np.full_like(xs, 6.0)], 1), 0.5, bounds_n=(-30, 130, -40, 40))
    planner = MPPIPlanner(dyn, MPPIConfig(n_samples=128, horizon_steps=20), rng=np.random.default_rng(1))
    track, _ = closed_loop(dyn, planner, np.array([100.0, 4.0]), om, 40.0, leg_start=np.array([0.0, 4.0]))
    assert om.distance(track[:, :2]).min() > 4.0
    assert track[-1, 0] > 50.0


def test_config_and_input_validation(dyn):
    with pytest.raises(ValueError, match="n_samples"):
        MPPIConfig(n_samples=0)
    with pytest.raises(ValueError, match="min_speed_mps"):
        MPPIConfig(min_speed_mps=3.0, max_speed_mps=2.0)
    with pytest.raises(ValueError, match="rng"):
        MPPIPlanner(dyn, rng=None)  # type: ignore[arg-type]
    planner = MPPIPlanner(dyn, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="state values"):
        planner.plan(np.zeros((1, 3)), np.array([1.0, 1.0]), None)
    assert math.isfinite(planner.sequence.sum())
