"""The COLREG DWA on the trafficgen runs it once collided in, and its own-ship prediction.

The five runs (case, seed) had collisions with the DWA of commit 91d01f4 (Mariner own ship; closest
ranges 16 m, 17 m, 84 m, 102 m, 103 m): the planner slowed to the Mariner's slowest steady speed and
asked for turns the model cannot make there, and predicted constant-rate arcs where the autopilot
turns (after a lag) at its rate and then holds the course. Each must now pass every target at more than the pair's
minimum distance r_min (taken, conservatively, for the longer of the Mariner and the case's hull).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.colreg.params import ColregParams
from asvsim.colreg.track import ShipTrack
from asvsim.encounters.harness import run_case
from asvsim.encounters.suites import get_case
from asvsim.planning.colav import ColregDWAConfig
from asvsim.planning.colav.prediction import predict_turn_and_hold, steerage
from asvsim.vessels import get_vessel

ONCE_COLLIDED = [("trafficgen:13", 3), ("trafficgen:28", 6), ("trafficgen:24", 2), ("trafficgen:48", 8),
                 ("trafficgen:48", 6)]  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize(("name", "seed"), ONCE_COLLIDED)
def test_dwa_keeps_the_minimum_distance_where_it_collided(name: str, seed: int):
    case = get_case(name)
    res = run_case(case, "dwa", seed, keep_trajectory=False)
    assert not res.collision and not res.near_miss, res.summary()
    own_length = get_vessel("mariner").length_m
    for t in case.targets:
        r_min = ColregParams().for_pair(own_length, max(own_length, t.length_m or 0.0)).r_min_m
        assert res.report["targets"][t.name]["min_range_m"] > r_min, (t.name, res.summary())


def test_steerage_falls_to_zero_at_the_slowest_speed():
    s = steerage(np.array([3.0, 4.0, 4.6, 5.2, 8.0]), 4.0, 0.3)
    assert s == pytest.approx([0.0, 0.0, 0.5, 1.0, 1.0])
    assert steerage(np.array([4.8]), 4.0, 0.4) == pytest.approx([0.5])
    assert steerage(np.array([0.0, 1.0]), 0.0, 0.3) == pytest.approx([1.0, 1.0])


def test_turn_and_hold_prediction():
    own = ShipTrack(0.0, 0.0, 0.0, 5.0, 0.0, 50.0)
    times = np.arange(1, 101) * 2.0
    x, y, psi = predict_turn_and_hold(own, np.array([5.0]), np.array([0.0, math.pi / 2, -math.pi / 2]), times,
                                      radius_m=250.0, speed_time_s=0.1)  # fmt: skip
    # straight on: 5 m/s x t
    assert x[0, 0] == pytest.approx(5.0 * times) and np.abs(y[0, 0]).max() == 0.0
    # a 90 deg turn at 5 / 250 rad/s takes 78.5 s, then the course is held
    assert psi[0, 1, -1] == pytest.approx(math.pi / 2) and psi[0, 1, 10] == pytest.approx(0.02 * 22.0)
    assert np.all(np.diff(psi[0, 1]) >= 0.0) and psi[0, 1, 39] == pytest.approx(math.pi / 2)
    # held course: east at 5 m/s once turned; mirror image to port
    assert np.diff(y[0, 1, 50:]) == pytest.approx(10.0) and np.diff(x[0, 1, 50:]) == pytest.approx(0.0, abs=1e-9)
    assert y[0, 2] == pytest.approx(-y[0, 1]) and x[0, 2] == pytest.approx(x[0, 1])
    # the speed goes from 5 to 3 m/s with a 20 s time constant: 3 t + 2 T (1 - exp(-t / T)) along the course
    x3, _, _ = predict_turn_and_hold(own, np.array([3.0]), np.array([0.0]), times, 250.0, 20.0)
    assert x3[0, 0, -1] == pytest.approx(3.0 * 200.0 + 2.0 * 20.0 * (1.0 - math.exp(-10.0)), rel=0.005)
    # no steerage at the slowest speed: the ship cannot turn there
    _, _, psi0 = predict_turn_and_hold(own, np.array([3.0]), np.array([1.0]), times, 250.0, 1e-3,
                                       min_speed_mps=3.0, steerage_margin=0.3)  # fmt: skip
    assert np.abs(psi0).max() == 0.0
    # a first-order yaw response (T = 30 s) from rest: behind the instant turn by about T x rate once turning
    _, _, psi_lag = predict_turn_and_hold(own, np.array([5.0]), np.array([math.pi / 2]), times, 250.0, 0.1,
                                          yaw_time_s=30.0)  # fmt: skip
    k = 40  # t = 82 s: the instant turn is done (90 deg), the lagged one at 0.02 (82 - 30 (1 - e^-82/30)) rad
    assert psi_lag[0, 0, k] == pytest.approx(0.02 * (82.0 - 30.0 * (1.0 - math.exp(-82.0 / 30.0))), rel=0.02)
    assert psi_lag[0, 0, -1] == pytest.approx(math.pi / 2)
    # already turning at the ship's rate: no lag; turning the other way: first to port, then back
    _, _, psi_on = predict_turn_and_hold(own, np.array([5.0]), np.array([math.pi / 2]), times, 250.0, 0.1,
                                         yaw_rate_rad_s=0.02, yaw_time_s=30.0)  # fmt: skip
    assert psi_on[0, 0, :39] == pytest.approx(psi[0, 1, :39])
    _, _, psi_back = predict_turn_and_hold(own, np.array([5.0]), np.array([math.pi / 2]), times, 250.0, 0.1,
                                           yaw_rate_rad_s=-0.02, yaw_time_s=30.0)  # fmt: skip
    assert psi_back[0, 0, 0] < 0.0 and psi_back[0, 0, -1] == pytest.approx(math.pi / 2)


def test_new_dwa_settings_are_checked():
    for name in ("fast_turn_factor", "steerage_margin"):
        with pytest.raises(ValueError, match=name):
            ColregDWAConfig(5.0, **{name: 0.0})
    with pytest.raises(ValueError, match="fast_turn_factor"):
        ColregDWAConfig(5.0, fast_turn_factor=1.5)
    with pytest.raises(ValueError, match="speed_time_s"):
        ColregDWAConfig(5.0, speed_time_s=0.0)
    for name in ("hold_weight", "yaw_time_s", "speed_floor_margin", "fallback_band"):
        with pytest.raises(ValueError, match=name):
            ColregDWAConfig(5.0, **{name: -1.0})
