"""The scripted teacher (`GapFollower`) on hand-built observations and in closed loop, and the DAgger
warm start (`asvsim.rl.imitation`) on real environments and a real SB3 model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asvsim.envs.config import PortNavConfig, WorldSpec, config_for
from asvsim.envs.observation import N_KINEMATIC
from asvsim.envs.vector import PortNavigationVectorEnv
from asvsim.rl.expert import GapFollower
from asvsim.rl.imitation import dagger
from asvsim.rl.sb3 import from_env_action, to_env_action, unit_box


def _obs(bearing: float, lidar: np.ndarray | None = None, action_size: int = 2) -> np.ndarray:
    """One observation with the waypoint at `bearing` (rad, > 0 to starboard) and the given sectors."""
    o = np.zeros(N_KINEMATIC + action_size + 36)
    o[9] = bearing
    o[N_KINEMATIC + action_size :] = 1000.0 if lidar is None else lidar
    return o[None, :]


def test_clear_water_steers_for_the_waypoint():
    t = GapFollower(config=config_for("paper"))
    straight = t(_obs(0.0))[0]
    assert straight == pytest.approx([0.7, 0.5])
    # The azimuth unit turns the other way than the bow: a waypoint to starboard lowers the angle.
    stbd, port = t(_obs(0.3))[0], t(_obs(-0.3))[0]
    assert stbd[1] == pytest.approx(0.48) and port[1] == pytest.approx(0.52)
    small = t(_obs(0.01))[0]  # proportional below saturation: 0.5 - 0.02 x gain x bearing
    assert small[1] == pytest.approx(0.5 - 0.02 * t.gain * 0.01)


def test_blocked_bearing_turns_to_the_free_side():
    t = GapFollower(config=config_for("paper"))
    lidar = np.full(36, 1000.0)
    lidar[[17, 18]] = 12.0  # something 12 m dead ahead (sectors -10..0 and 0..10 deg)
    lidar[[19, 20]] = 15.0  # and more of it to starboard
    a = t(_obs(0.0, lidar))[0]
    assert a[1] == pytest.approx(0.52)  # hard to port (bow to port)
    lidar = lidar[::-1].copy()  # mirror image (sector j <-> 35 - j): the obstacle extends to port
    assert t(_obs(0.0, lidar))[0][1] == pytest.approx(0.48)


def test_bow_and_reverse_kinds():
    t = GapFollower(config=config_for("extended"), bow_gain=0.5, stop_range_m=8.0)
    a = t(_obs(0.4, action_size=3))[0]
    assert a.shape == (3,) and a[2] == pytest.approx(0.5 * 0.4 * 0.5)  # bow pushes towards the target
    lidar = np.full(36, 1000.0)
    lidar[[17, 18]] = 5.0
    a = t(_obs(0.0, lidar, action_size=3))[0]
    assert a[0] == pytest.approx(t.reverse_thrust * 0.7)  # backs off when something is 5 m ahead
    assert GapFollower(config=config_for("extended"))(_obs(0.0, lidar, action_size=3))[0][0] == pytest.approx(0.7)
    slow = GapFollower(config=config_for("paper"), slow_range_m=20.0, slow_thrust=0.3)
    lidar[[17, 18]] = 12.0
    assert slow(_obs(0.0, lidar))[0][0] == pytest.approx(0.3 * 0.7)  # blocked 12 m ahead: slows down
    assert slow(_obs(0.0))[0][0] == pytest.approx(0.7)  # clear water: full thrust


def test_closed_loop_turns_onto_the_waypoint_bearing():
    """No traffic: the teacher brings the waypoint onto the bow and reaches the goal of a straight port."""
    cfg = PortNavConfig(world=WorldSpec(static_obstacles=0, dynamic_obstacles=0, angle_deg=(0.0, 0.0)))
    env = PortNavigationVectorEnv(1, config=cfg, world_seeds=[(3,)])
    obs, _ = env.reset(seed=0)
    t = GapFollower(config=cfg)
    success = False
    for _ in range(cfg.max_steps):
        obs, _, term, trunc, info = env.step(t(obs))
        if term[0] or trunc[0]:
            success = bool(info["final_info"][0]["is_success"])
            break
    assert success


def test_bad_settings_are_named():
    cfg = config_for("paper")
    with pytest.raises(ValueError, match="safe_range_m"):
        GapFollower(config=cfg, safe_range_m=0.0)
    with pytest.raises(ValueError, match="neighbours"):
        GapFollower(config=cfg, neighbours=40)
    with pytest.raises(ValueError, match="thrust"):
        GapFollower(config=cfg, thrust=1.5)
    with pytest.raises(ValueError, match="slow_thrust"):
        GapFollower(config=cfg, slow_thrust=-0.1)
    with pytest.raises(ValueError, match="slow_range_m"):
        GapFollower(config=cfg, slow_range_m=math.inf)
    with pytest.raises(ValueError, match="bow_gain"):
        GapFollower(config=cfg, bow_gain=math.nan)


def test_from_env_action_inverts_to_env_action():
    space = PortNavigationVectorEnv(1, variant="extended").single_action_space
    u = np.random.default_rng(0).uniform(-1, 1, (50, 3)).astype(np.float32)
    back = from_env_action(space.low, space.high, to_env_action(space, u))
    np.testing.assert_allclose(back, u, atol=1e-5)
    assert unit_box(space).contains(from_env_action(space.low, space.high, space.high * 2))


@pytest.mark.slow
def test_dagger_fits_the_student_to_the_teacher():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from asvsim.rl.sb3 import Sb3VecEnv

    vn = VecNormalize(Sb3VecEnv(PortNavigationVectorEnv(2), seed=0))
    model = PPO("MlpPolicy", vn, n_steps=16, batch_size=32, seed=0, device="cpu")
    teacher = GapFollower(config=config_for("paper"))
    env = PortNavigationVectorEnv(4)
    o, _ = env.reset(seed=100)  # held-out states: the teacher's own run on other seeds
    seen = []
    for _ in range(60):
        seen.append(o)
        o = env.step(teacher(o))[0]
    obs = np.concatenate(seen)
    space = env.single_action_space
    target = from_env_action(space.low, space.high, teacher(obs))

    def gap() -> float:
        act, _ = model.predict(vn.normalize_obs(obs), deterministic=True)
        return float(np.mean((act - target) ** 2))

    before = gap()
    stats = dagger(
        model, vn, teacher, variant="paper", n_envs=4, iterations=2, steps=100, epochs=20, batch=64, log=lambda s: None
    )
    assert stats["env_steps"] == 2 * 100 * 4 and len(stats["iterations"]) == 2
    assert stats["iterations"][1]["samples"] == 2 * 100 * 4
    assert gap() < 0.5 * before
    with pytest.raises(ValueError, match="beta0"):
        dagger(model, vn, teacher, variant="paper", beta0=2.0)


def test_ppo_recipe_warm_start_freezes_the_actor_during_critic_warmup(tmp_path, monkeypatch):
    import dataclasses

    import asvsim.rl.training as rl

    full = rl._recipes

    def small() -> dict:
        r = full()
        r["ppo"] = dataclasses.replace(r["ppo"], imitation={"iterations": 1, "steps": 20, "n_envs": 2},
                                       critic_warmup_rollouts=1000)  # fmt: skip
        return r

    monkeypatch.setattr(rl, "_recipes", small)
    ckpt = rl.train(recipe="ppo", n_envs=2, timesteps=600, out_dir=tmp_path, threads=1, log=lambda s: None)
    warm, warm_meta = rl.load_checkpoint(tmp_path / "imitation.zip")
    final, meta = rl.load_checkpoint(ckpt.with_suffix(".zip"))
    assert meta["imitation"]["env_steps"] == 40 and warm_meta["imitation"]["iterations"][0]["samples"] == 40
    assert float(final.policy.log_std.detach()[0]) == pytest.approx(-1.0)
    a, b = warm.policy.state_dict(), final.policy.state_dict()
    actor = [k for k in a if k.startswith(("mlp_extractor.policy_net", "action_net"))]
    critic = [k for k in a if k.startswith(("mlp_extractor.value_net", "value_net"))]
    assert actor and critic
    assert all(np.array_equal(a[k].numpy(), b[k].numpy()) for k in actor)  # frozen: PPO left it alone
    assert not all(np.array_equal(a[k].numpy(), b[k].numpy()) for k in critic)  # the critic learnt
    # no warm start when asked for none
    ckpt0 = rl.train(recipe="ppo", n_envs=2, timesteps=300, out_dir=tmp_path / "none", threads=1,
                     imitation_iterations=0, log=lambda s: None)  # fmt: skip
    assert "imitation" not in rl.load_checkpoint(ckpt0.with_suffix(".zip"))[1]
    assert not (tmp_path / "none" / "imitation.zip").exists()


def test_dagger_recipe_is_imitation_only(tmp_path, monkeypatch):
    import csv
    import dataclasses

    import asvsim.rl.training as rl

    full = rl._recipes

    def small() -> dict:
        r = full()
        r["dagger"] = dataclasses.replace(r["dagger"], imitation={"iterations": 2, "steps": 400, "n_envs": 2})
        return r

    monkeypatch.setattr(rl, "_recipes", small)
    ckpt = rl.train(recipe="dagger", out_dir=tmp_path, threads=1, log=lambda s: None)
    model, meta = rl.load_checkpoint(ckpt.with_suffix(".zip"))
    assert meta["recipe"] == "dagger" and meta["timesteps"] == 2 * 400 * 2 and meta["lidar_features"] == "log1p"
    assert meta["imitation"]["teacher"]["gain"] == GapFollower.for_task(config_for("paper")).gain
    rows = list(csv.DictReader((tmp_path / "progress.csv").open()))
    assert rows and all(int(r["length"]) <= 800 for r in rows)  # 1,600 env steps: at least one episode ended
    assert [int(r["timesteps"]) for r in rows] == sorted(int(r["timesteps"]) for r in rows)
    assert (tmp_path / "curves.png").exists() and not (tmp_path / "imitation.zip").exists()
    res = rl.evaluate_checkpoint(ckpt.with_suffix(".zip"), worlds=1, episodes=1)
    assert res["episodes"] == 1
    with pytest.raises(ValueError, match="does not resume"):
        rl.train(recipe="dagger", resume=ckpt.with_suffix(".zip"), out_dir=tmp_path / "r")
    with pytest.raises(ValueError, match="imitation_iterations"):
        rl.train(recipe="dagger", imitation_iterations=0, out_dir=tmp_path / "r")
    assert not (tmp_path / "r").exists()


def test_extended_teacher_settings():
    t = GapFollower.for_task(config_for("extended"))
    assert t.bow_gain > 0 and t.stop_range_m > 0
    assert GapFollower.for_task(config_for("paper")) == GapFollower(config=config_for("paper"))
