"""Reward terms (paper eqs. 18-19) on hand-built situations, and how the environments report them."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from asvsim.envs.config import PortNavConfig, default_config
from asvsim.envs.reward import TERM_NAMES, advance_waypoints, reward_terms, total
from asvsim.envs.vector import PortNavigationVectorEnv

CFG = default_config()


def test_progress_and_time_terms():
    t = reward_terms(
        CFG, np.array([50.0, 50.0, 50.0]), np.array([49.2, 50.0, 50.5]), np.zeros(3, bool), np.zeros(3, bool)
    )
    np.testing.assert_allclose(t["progress"], [0.8, 0.0, -0.5])
    np.testing.assert_allclose(t["time"], [-0.1, -0.1, -0.1])
    np.testing.assert_allclose(t["goal"], 0.0)
    np.testing.assert_allclose(t["collision"], 0.0)
    np.testing.assert_allclose(total(t), [0.7, -0.1, -0.6])


def test_goal_and_collision_terms():
    t = reward_terms(
        CFG, np.array([10.5, 30.0]), np.array([9.5, 30.0]), np.array([True, False]), np.array([False, True])
    )
    np.testing.assert_allclose(t["goal"], [500.0, 0.0])
    np.testing.assert_allclose(t["collision"], [0.0, -100.0])
    np.testing.assert_allclose(total(t), [1.0 - 0.1 + 500.0, -0.1 - 100.0])
    assert set(t) == set(TERM_NAMES)


def test_weights_come_from_the_config():
    cfg = dataclasses.replace(CFG, progress_weight=2.0, time_penalty=0.5, goal_reward=10.0, collision_penalty=3.0)
    t = reward_terms(cfg, np.array([5.0]), np.array([4.0]), np.array([True]), np.array([True]))
    assert total(t)[0] == pytest.approx(2.0 - 0.5 + 10.0 - 3.0)


def test_advance_waypoints_switches_without_a_jump():
    wps = np.array([[[0.0, 20.0], [0.0, 50.0]]] * 3)
    counts = np.array([2, 2, 2])
    pos = np.array([[0.0, 5.0], [0.0, 12.0], [0.0, 45.0]])
    index = np.array([0, 0, 1])
    d_prev = np.array([16.0, 9.0, 6.0])
    d_now, new_index, new_prev, goal = advance_waypoints(pos, wps, counts, index, d_prev, 10.0)
    np.testing.assert_allclose(d_now, [15.0, 8.0, 5.0])  # progress measured to the waypoint that was active
    assert new_index.tolist() == [0, 1, 2]
    np.testing.assert_allclose(new_prev, [15.0, 38.0, 5.0])  # the next step measures to the new waypoint
    assert goal.tolist() == [False, False, True]


def test_env_reports_every_term_and_sums_them():
    venv = PortNavigationVectorEnv(3)
    venv.reset(seed=2)
    for _ in range(5):
        _, r, _, _, info = venv.step(np.tile([0.7, 0.5], (3, 1)).astype(np.float32))
        np.testing.assert_allclose(r, sum(info[f"reward/{k}"] for k in TERM_NAMES))
        np.testing.assert_allclose(info["reward/time"], -0.1)
    # cruise at 0.7 thrust: each decision gains at most 0.25 s x 3 m/s towards the waypoint
    assert np.all(np.abs(info["reward/progress"]) < 0.75)


def test_goal_reached_terminates_with_the_bonus():
    # A 1 km reach radius: every step ticks off one waypoint, the 4th one is the goal.
    cfg = PortNavConfig(waypoint_radius_m=1000.0)
    venv = PortNavigationVectorEnv(2, config=cfg)
    venv.reset(seed=0)
    act = np.zeros((2, 2), np.float32) + [0.0, 0.5]
    for k in range(1, 5):
        obs, r, term, trunc, info = venv.step(act)
        if k < 4:
            assert not term.any() and not trunc.any()
            assert np.all(info["waypoint"] == k) and np.all(info["reward/goal"] == 0.0)
    assert term.all() and not trunc.any()
    fin = info["final_info"]
    assert all(f["is_success"] and not f["collision"] and f["reward/goal"] == 500.0 for f in fin)
    np.testing.assert_allclose(r, info["reward/progress"] - 0.1 + 500.0)
    # same-step autoreset: the returned observation is the next episode's first, at waypoint 0
    assert np.all(venv._index == 0) and np.all(venv._steps == 0)
    assert not np.array_equal(obs, np.stack(info["final_obs"]))


def test_collision_terminates_with_the_penalty():
    venv = PortNavigationVectorEnv(4)
    venv.reset(seed=4)
    act = np.tile([0.7, 0.52], (4, 1)).astype(np.float32)  # full thrust, hard turn: into the quay
    seen = 0
    for _ in range(400):
        _, r, term, trunc, info = venv.step(act)
        for i in np.flatnonzero(term | trunc):
            fin = info["final_info"][i]
            assert fin["collision"] and term[i] and not trunc[i] and not fin["is_success"]
            assert fin["reward/collision"] == -100.0 and r[i] < -99.0
            seen += 1
        if seen >= 4:
            break
    assert seen >= 4
