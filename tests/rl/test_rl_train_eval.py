"""`asvsim train` / `asvsim eval` end to end on tiny budgets (real SB3 models, real files), and their errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from asvsim.cli.main import main
from asvsim.envs.episode import EVAL_SEED_BASE, TRAIN_SEED_LIMIT, eval_world_seeds
from asvsim.envs.vector import PortNavigationVectorEnv
from asvsim.rl.sb3 import Sb3VecEnv, agent_features, to_env_action, unit_box
from asvsim.rl.training import evaluate, load_checkpoint, normalizer, train


@pytest.fixture(scope="module")
def ppo_ckpt(tmp_path_factory):
    out = tmp_path_factory.mktemp("ppo")
    rc = main(["train", "--algo", "ppo", "--timesteps", "300", "--n-envs", "2", "--out", str(out), "--threads", "1",
               "--imitation-iterations", "0"])  # fmt: skip
    assert rc == 0
    return out / "model.zip"


def test_ppo_train_writes_a_loadable_checkpoint(ppo_ckpt):
    out = ppo_ckpt.parent
    for name in ("model.zip", "model.json", "progress.csv", "curves.png"):
        assert (out / name).exists(), name
    model, meta = load_checkpoint(ppo_ckpt)
    assert meta["algo"] == "ppo" and meta["env_id"] == "asvsim/PortNavigation-v0" and meta["timesteps"] >= 300
    assert meta["action_scaling"] == "unit" and len(meta["obs_norm"]["mean"]) == 54
    obs, _ = PortNavigationVectorEnv(2).reset(seed=0)
    act, _ = model.predict(normalizer(meta)(obs), deterministic=True)
    assert act.shape == (2, 2)


def test_eval_cli_rates_sum_to_one(ppo_ckpt, tmp_path, capsys):
    res_path = tmp_path / "res.json"
    rc = main(["eval", "--checkpoint", str(ppo_ckpt), "--worlds", "2", "--episodes", "1", "--json", str(res_path)])
    assert rc == 0
    res = json.loads(capsys.readouterr().out)
    assert res == json.loads(res_path.read_text())
    rates = [res["success_rate"], res["collision_rate"], res["timeout_rate"]]
    assert all(0.0 <= r <= 1.0 for r in rates) and sum(rates) == pytest.approx(1.0)
    assert res["episodes"] == 2 and res["world_seeds"] == [EVAL_SEED_BASE, EVAL_SEED_BASE + 1]


def test_crossq_train_writes_a_loadable_checkpoint(tmp_path):
    ckpt = train(recipe="crossq", timesteps=200, out_dir=tmp_path, threads=1, log=lambda s: None)
    model, meta = load_checkpoint(ckpt.with_suffix(".zip"))
    assert meta["algo"] == "crossq" and type(model).__name__ == "CrossQ"
    assert meta["hyperparameters"]["learning_rate"] == "0.0003" and meta["hyperparameters"]["batch_size"] == "256"


def test_evaluate_scripted_policies_and_held_out_worlds():
    assert min(eval_world_seeds(25)) >= TRAIN_SEED_LIMIT
    # Full thrust, hard over: every episode ends on the quay.
    res = evaluate(lambda obs: np.tile([0.7, 0.52], (len(obs), 1)), worlds=2, episodes=2)
    assert res["collision_rate"] == 1.0 and res["success_rate"] == 0.0 and res["episodes"] == 4
    # Standing still: every episode times out at 800 steps with return -0.1 x 800.
    still = evaluate(lambda obs: np.tile([0.0, 0.5], (len(obs), 1)), worlds=1, episodes=1)
    assert still["timeout_rate"] == 1.0 and still["mean_length"] == 800
    assert still["mean_return"] == pytest.approx(-80.0, abs=0.5)


def test_action_rescaling_round_trip():
    space = PortNavigationVectorEnv(1).single_action_space
    np.testing.assert_allclose(to_env_action(space, np.array([[-1.0, -1.0], [1.0, 1.0], [0.0, 0.0]])),
                               [[0.0, 0.48], [0.7, 0.52], [0.35, 0.5]], atol=1e-6)  # fmt: skip
    np.testing.assert_allclose(to_env_action(space, np.array([[5.0, -5.0]])), [[0.7, 0.48]], atol=1e-6)
    assert unit_box(space).shape == (2,) and float(unit_box(space).low[0]) == -1.0


def test_bad_inputs(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["train", "--algo", "dqn"])
    with pytest.raises(ValueError, match="recipe"):
        train(recipe="dqn", out_dir=tmp_path / "a")
    out = tmp_path / "never"
    assert main(["train", "--env", "asvsim/Nope-v0", "--out", str(out)]) == 2
    assert "env: must be one of" in capsys.readouterr().err
    assert not out.exists()  # a rejected command writes nothing
    with pytest.raises(ValueError, match="n_envs"):
        train(n_envs=0, out_dir=out)
    with pytest.raises(ValueError, match="timesteps"):
        train(timesteps=-5, out_dir=out)
    with pytest.raises(ValueError, match="imitation_iterations"):
        train(imitation_iterations=-1, out_dir=out)
    assert not out.exists()
    assert main(["eval", "--expert", "--checkpoint", "x.zip"]) == 2
    assert "--expert and --checkpoint" in capsys.readouterr().err
    missing = tmp_path / "none.zip"
    assert main(["eval", "--checkpoint", str(missing)]) == 2
    assert "none.zip" in capsys.readouterr().err
    assert main(["eval", "--checkpoint", str(missing), "--worlds", "0"]) == 2
    assert "--worlds" in capsys.readouterr().err
    with pytest.raises(ValueError, match="worlds"):
        evaluate(lambda o: o, worlds=0)
    with pytest.raises(ValueError, match="env"):
        evaluate(lambda o: o, env_id="asvsim/ShipSim-v0")


def test_agent_features_log_lidar_only(ppo_ckpt):
    venv = PortNavigationVectorEnv(2)
    obs, _ = venv.reset(seed=0)
    f = agent_features(obs, 18)
    np.testing.assert_array_equal(f[:, :18], obs[:, :18])
    np.testing.assert_allclose(f[:, 18:], np.log1p(obs[:, 18:]), rtol=1e-6)
    assert agent_features(obs, None) is obs
    adapter = Sb3VecEnv(venv, seed=0, lidar_log=True)
    assert adapter.lidar_start == 18
    np.testing.assert_allclose(adapter.reset(), f, rtol=1e-6)  # same seed, same first observation
    assert load_checkpoint(ppo_ckpt)[1]["lidar_features"] == "raw"


def test_resume_continues_the_step_count_and_the_curve(ppo_ckpt, tmp_path):
    _, meta0 = load_checkpoint(ppo_ckpt)
    n0 = meta0["timesteps"]
    ckpt = train(recipe="ppo", n_envs=2, timesteps=n0 + 300, out_dir=tmp_path, threads=1, resume=ppo_ckpt, log=print)
    _, meta = load_checkpoint(ckpt.with_suffix(".zip"))
    assert meta["timesteps"] > n0 and meta["resumed_from"]["timesteps"] == n0
    assert meta["train_wall_s"] > meta0["train_wall_s"]
    head = (ppo_ckpt.parent / "progress.csv").read_text().splitlines()
    assert (tmp_path / "progress.csv").read_text().splitlines()[: len(head)] == head
    with pytest.raises(ValueError, match="resume"):
        train(recipe="crossq", resume=ppo_ckpt, out_dir=tmp_path / "x")
    with pytest.raises(FileNotFoundError, match="resume"):
        train(recipe="ppo", resume=tmp_path / "nothing.zip", out_dir=tmp_path / "x")
    assert not (tmp_path / "x").exists()
