"""Single and vector environments run the same world core: they agree for every variant.

`PortNavigationVectorEnv(n)` (the core with n worlds, prism LiDAR) against n `PortNavigationEnv`s
(the core with one world inside `Simulator`, Embree LiDAR) over 50 episodes per variant, autoresets,
collisions and the randomised vessels and disturbances included. Kinematics, rewards and episode ends
are the same numbers; the LiDAR sectors agree to Embree's float32 ray precision.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from asvsim.envs.config import VARIANTS
from asvsim.envs.port_navigation import PortNavigationEnv
from asvsim.envs.vector import PortNavigationVectorEnv

EPISODES = 50
N_ENVS = 5


def _actions(rng: np.random.Generator, venv: PortNavigationVectorEnv, k: int) -> np.ndarray:
    """Random actions; every third episode phase at full thrust turning hard (into the quay)."""
    lo, hi = venv.single_action_space.low, venv.single_action_space.high
    a = rng.uniform(lo, hi, (venv.num_envs, len(lo)))
    if (k // 10) % 3 == 2:
        a[:, 0] = hi[0]
        a[:, 1] = hi[1]
    return a.astype(np.float32)


@pytest.mark.slow
@pytest.mark.parametrize("variant", list(VARIANTS))
def test_single_and_vector_envs_agree_over_50_episodes(variant):
    cfg = dataclasses.replace(VARIANTS[variant](), max_steps=12)  # short episodes: many worlds and resets
    seed = 100
    venv = PortNavigationVectorEnv(N_ENVS, config=cfg)
    envs = [PortNavigationEnv(config=cfg) for _ in range(N_ENVS)]
    ov, _ = venv.reset(seed=seed)
    os_ = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    np.testing.assert_allclose(ov, os_, atol=1e-4)
    rng = np.random.default_rng(7)
    ends = 0
    k = 0
    while ends < EPISODES:
        a = _actions(rng, venv, k)
        k += 1
        ov, rv, tv, trv, iv = venv.step(a)
        for i, env in enumerate(envs):
            o, r, te, tr, info = env.step(a[i])
            assert (te, tr) == (tv[i], trv[i])
            assert r == rv[i]  # the same core: the same positions, the same reward
            if te or tr:
                ends += 1
                fin = iv["final_info"][i]
                assert (fin["is_success"], fin["collision"]) == (info["is_success"], info["collision"])
                np.testing.assert_allclose(iv["final_obs"][i], o, atol=5e-3, rtol=1e-5)
                o, _ = env.reset()
            np.testing.assert_array_equal(venv.state(i)["eta_n"], env.simulator.vessel_state("ego").eta_n)
            np.testing.assert_array_equal(ov[i, :18], o[:18])  # kinematics, waypoints, previous action
            np.testing.assert_allclose(ov[i, 18:], o[18:], atol=5e-3, rtol=1e-5)  # LiDAR: Embree's float32
    assert ends >= EPISODES


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_single_and_vector_envs_agree_into_the_quay(variant):
    """Full thrust turning hard: every env hits the quay after about 110 steps (the stop response,
    the collision end and the autoreset after it compared)."""
    n, seed = 3, 5
    cfg = VARIANTS[variant]()
    venv = PortNavigationVectorEnv(n, config=cfg)
    envs = [PortNavigationEnv(config=cfg) for _ in range(n)]
    venv.reset(seed=seed)
    for i, e in enumerate(envs):
        e.reset(seed=seed + i)
    rng = np.random.default_rng(0)
    collisions = 0
    for _ in range(125):
        a = np.zeros((n, venv.single_action_space.shape[0]), np.float32)
        a[:, 0] = 0.7
        a[:, 1] = rng.uniform(0.515, 0.52, n)
        ov, rv, tv, trv, iv = venv.step(a)
        for i, env in enumerate(envs):
            o, r, te, tr, info = env.step(a[i])
            assert (te, tr, r) == (tv[i], trv[i], rv[i])
            if te or tr:
                collisions += info["collision"]
                assert iv["final_info"][i]["collision"] == info["collision"]
                o, _ = env.reset()
            np.testing.assert_array_equal(ov[i, :18], o[:18])
            np.testing.assert_allclose(ov[i, 18:], o[18:], atol=5e-3, rtol=1e-5)
    assert collisions >= 1
