"""`EncounterVectorEnv` (N worlds in one world core) sails the same episodes as N `EncounterEnv`s.

Same seeds, same actions: observations, rewards, terminations and truncations agree step by step
over several episodes per sub-env, the same-step autoreset and the finished episodes' results
included (collisions, goals and time-outs all occur: the actions mix straight runs with turns).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import asvsim.envs  # noqa: F401  (registers the ids)
from asvsim.envs.encounter import EncounterEnv
from asvsim.envs.encounter_vector import EncounterVectorEnv

N_ENVS = 4
EPISODES = 12


def _actions(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    """Random course offsets and speeds; every other stretch of 15 steps straight at full speed (collisions)."""
    a = rng.uniform(-1.0, 1.0, (n, 2))
    if (k // 15) % 2 == 1:
        a[:, 0] = 0.0
        a[:, 1] = 1.0
    return a.astype(np.float32)


@pytest.mark.slow
def test_single_and_vector_encounter_envs_agree_over_episodes():
    seed = 11
    venv = EncounterVectorEnv(N_ENVS, suites=("imazu", "trafficgen"))
    envs = [EncounterEnv(suites=("imazu", "trafficgen")) for _ in range(N_ENVS)]
    ov, iv = venv.reset(seed=seed)
    os_ = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    assert list(iv["case"]) == [e.key for e in envs]
    np.testing.assert_allclose(ov, os_, rtol=1e-6, atol=1e-6)
    rng = np.random.default_rng(3)
    ends = np.zeros(N_ENVS, int)
    outcomes: set[str] = set()
    k = 0
    while ends.min() < EPISODES // N_ENVS or ends.sum() < EPISODES:
        a = _actions(rng, N_ENVS, k)
        k += 1
        ov, rv, tv, trv, iv = venv.step(a)
        for i, env in enumerate(envs):
            o, r, te, tr, info = env.step(a[i])
            assert (te, tr) == (bool(tv[i]), bool(trv[i]))
            assert r == pytest.approx(rv[i], rel=1e-9, abs=1e-9)
            if te or tr:
                ends[i] += 1
                fin = iv["final_info"][i]
                res, vres = info["result"], fin["result"]
                for key in ("case", "collision", "near_miss", "reached_goal", "rule_scores"):
                    assert res[key] == vres[key], key
                for key in ("min_cpa_m", "path_length_m", "duration_s"):
                    assert res[key] == pytest.approx(vres[key], rel=1e-9, abs=1e-6), key
                outcomes.add("collision" if res["collision"] else "goal" if res["reached_goal"] else "time")
                np.testing.assert_allclose(iv["final_obs"][i], o, rtol=1e-6, atol=1e-6)
                o, _ = env.reset()
                assert venv.run(i).key == env.key
            np.testing.assert_allclose(ov[i], o, rtol=1e-6, atol=1e-6)
    assert {"collision", "goal"} <= outcomes


def test_make_vec_gives_the_batch_and_bad_input_is_named():
    venv = gym.make_vec("asvsim/Encounter-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(venv.unwrapped, EncounterVectorEnv)
    obs, info = venv.reset(seed=0, options={"case": ["imazu:1", "imazu:5"], "case_seed": 0})
    assert obs.shape == (2, venv.single_observation_space.shape[0])
    assert list(info["case"]) == ["imazu:1", "imazu:5"]
    with pytest.raises(ValueError, match="actions"):
        venv.step(np.zeros((3, 2), np.float32))
    with pytest.raises(ValueError, match="action"):
        venv.step(np.array([[np.nan, 0.0], [0.0, 0.0]]))
    with pytest.raises(ValueError, match="own_vessel"):
        EncounterVectorEnv(2, suites=("imazu", "channel"))
    with pytest.raises(ValueError, match="num_envs"):
        EncounterVectorEnv(0)


def test_fused_guided_chunks_in_a_batch_equal_single_steps():
    """The batch fuses the guided targets' steps between control updates (every world's clock is on
    the control grid); one physics step at a time gives the same bytes."""
    fused, single = EncounterVectorEnv(3), EncounterVectorEnv(3)
    single.core.set_max_chunk(single.core.physics_dt)  # chunks of one step: no fusion
    opts = {"case": ["imazu:1", "imazu:7", "trafficgen:4"], "case_seed": [0, 3, 5]}
    a0, _ = fused.reset(seed=1, options=opts)
    b0, _ = single.reset(seed=1, options=opts)
    np.testing.assert_array_equal(a0, b0)
    rng = np.random.default_rng(0)
    for _ in range(40):
        act = rng.uniform(-1.0, 1.0, (3, 2)).astype(np.float32)
        a, ra, *_ = fused.step(act)
        b, rb, *_ = single.step(act)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(ra, rb)
    np.testing.assert_array_equal(fused.core.x, single.core.x)


@pytest.mark.slow
@pytest.mark.parametrize("kwargs", [{"suites": ("channel",)},
                                    {"suites": ("imazu", "random"), "target_behaviour": "reactive",
                                     "ignore_share": 0.3}])  # fmt: skip
def test_channels_and_reactive_targets_agree_too(kwargs):
    """The MilliAmpere in the channel suite (quays, Rule 9) and COLREG-reactive targets (policies that
    read the other ships of their world)."""
    n = 3
    venv = EncounterVectorEnv(n, **kwargs)
    envs = [EncounterEnv(**kwargs) for _ in range(n)]
    ov, _ = venv.reset(seed=4)
    np.testing.assert_array_equal(ov, np.stack([e.reset(seed=4 + i)[0] for i, e in enumerate(envs)]))
    rng = np.random.default_rng(1)
    for _ in range(80):
        a = rng.uniform(-1.0, 1.0, (n, 2)).astype(np.float32)
        ov, rv, tv, trv, _ = venv.step(a)
        for i, env in enumerate(envs):
            o, r, te, tr, _ = env.step(a[i])
            assert (te, tr, r) == (tv[i], trv[i], rv[i])
            if te or tr:
                o, _ = env.reset()
            np.testing.assert_array_equal(ov[i], o)
