"""Episodes: truncation vs termination, seeding, vector env = N single envs, check_env, bad inputs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import asvsim.envs  # noqa: F401  (registers the ids)
from asvsim.envs import ENV_IDS, PORT_NAVIGATION_IDS
from asvsim.envs.config import PortNavConfig
from asvsim.envs.port_navigation import PortNavigationEnv
from asvsim.envs.vector import PortNavigationVectorEnv


def test_time_limit_truncates_and_does_not_terminate():
    venv = PortNavigationVectorEnv(2, config=PortNavConfig(max_steps=5))
    venv.reset(seed=1)
    idle = np.zeros((2, 2), np.float32) + [0.0, 0.5]
    for k in range(1, 6):
        _, _, term, trunc, info = venv.step(idle)
        assert not term.any()
        assert trunc.all() == (k == 5) and trunc.any() == (k == 5)
    assert all(f["steps"] == 5 and not f["is_success"] and not f["collision"] for f in info["final_info"])
    assert info["_final_obs"].all()
    _, _, term, trunc, _ = venv.step(idle)  # the next episode runs
    assert not trunc.any() and np.all(venv._steps == 1)


def test_single_env_truncates_at_max_steps():
    env = PortNavigationEnv(config=PortNavConfig(max_steps=3))
    env.reset(seed=0)
    out = [env.step(np.array([0.0, 0.5], np.float32))[2:4] for _ in range(3)]
    assert out == [(False, False), (False, False), (False, True)]


def _rollout(venv: PortNavigationVectorEnv, seed: int, steps: int) -> list[np.ndarray]:
    rng = np.random.default_rng(123)
    obs, _ = venv.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        a = np.c_[rng.uniform(0, 0.7, venv.num_envs), rng.uniform(0.48, 0.52, venv.num_envs)].astype(np.float32)
        obs, r, term, trunc, _ = venv.step(a)
        out += [obs, r, term, trunc]
    return out


def test_same_seed_same_episodes_other_seed_other_world():
    venv = PortNavigationVectorEnv(3, config=PortNavConfig(max_steps=20))  # short episodes: autoresets included
    a = _rollout(venv, 7, 45)
    b = _rollout(PortNavigationVectorEnv(3, config=PortNavConfig(max_steps=20)), 7, 45)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    c = _rollout(venv, 7, 45)  # reseeding the same env restarts the same sequence
    for x, y in zip(a, c, strict=True):
        np.testing.assert_array_equal(x, y)
    _, info8 = venv.reset(seed=8)
    _, info7 = venv.reset(seed=7)
    assert not np.array_equal(info7["world_seed"], info8["world_seed"])


def test_single_env_same_seed_same_episode():
    def run(seed: int) -> list:
        env = PortNavigationEnv()
        obs, info = env.reset(seed=seed)
        out = [obs, info["world_seed"]]
        for _ in range(5):
            out.append(env.step(np.array([0.6, 0.51], np.float32))[:2])
        return out

    a, b = run(3), run(3)
    np.testing.assert_array_equal(a[0], b[0])
    assert a[1] == b[1]
    for (oa, ra), (ob_, rb) in zip(a[2:], b[2:], strict=True):
        np.testing.assert_array_equal(oa, ob_)
        assert ra == rb


def test_vector_env_equals_n_single_envs():
    """The numpy batch (prism LiDAR, batched RK4) against N Simulator envs (Embree LiDAR), episode ends included."""
    n, seed = 3, 5
    venv = PortNavigationVectorEnv(n)
    ov, _ = venv.reset(seed=seed)
    envs = [PortNavigationEnv() for _ in range(n)]
    os_ = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    np.testing.assert_allclose(ov, os_, atol=1e-3)
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(120):  # full thrust, turning hard: into the quay after about 110 steps
        a = np.c_[np.full(n, 0.7), rng.uniform(0.515, 0.52, n)].astype(np.float32)
        ov, rv, tv, trv, iv = venv.step(a)
        for i, env in enumerate(envs):
            o, r, te, tr, info = env.step(a[i])
            assert (te, tr) == (tv[i], trv[i])
            assert r == pytest.approx(rv[i], abs=1e-6)
            if te or tr:
                ends += 1
                fin = iv["final_info"][i]
                assert (fin["is_success"], fin["collision"]) == (info["is_success"], info["collision"])
                np.testing.assert_allclose(iv["final_obs"][i], o, atol=1e-3)
                o, _ = env.reset()
            # kinematics to float32; LiDAR sectors to Embree's float32 ray precision
            np.testing.assert_allclose(ov[i, :18], o[:18], atol=1e-4)
            np.testing.assert_allclose(ov[i, 18:], o[18:], atol=5e-3, rtol=1e-5)
    assert ends >= 1  # at least one episode end and autoreset compared


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env_every_registered_id(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)


@pytest.mark.parametrize("env_id", list(PORT_NAVIGATION_IDS))
def test_make_vec_native_batch(env_id):
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(venv.unwrapped, PortNavigationVectorEnv)
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (2, *venv.single_observation_space.shape)
    assert venv.single_observation_space.contains(obs[0])
    obs, r, term, trunc, _ = venv.step(venv.action_space.sample())
    assert obs.shape[0] == 2 and r.shape == term.shape == trunc.shape == (2,)


def test_bad_inputs_name_the_field():
    with pytest.raises(ValueError, match="num_envs"):
        PortNavigationVectorEnv(0)
    with pytest.raises(ValueError, match="variant"):
        PortNavigationVectorEnv(1, variant="turbo")
    with pytest.raises(ValueError, match="max_steps"):
        PortNavConfig(max_steps=0)
    with pytest.raises(ValueError, match="world_seeds"):
        PortNavigationVectorEnv(2, world_seeds=[(1,), (2,), (3,)])
    venv = PortNavigationVectorEnv(2)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step(np.zeros((2, 2), np.float32))
    venv.reset(seed=0)
    before = venv.state(0)["eta_n"]
    with pytest.raises(ValueError, match="actions"):
        venv.step(np.zeros((2, 3), np.float32))
    with pytest.raises(ValueError, match="actions"):
        venv.step(np.full((2, 2), np.nan, np.float32))
    np.testing.assert_array_equal(venv.state(0)["eta_n"], before)  # a rejected step changes nothing
    env = PortNavigationEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(5, np.float32))
