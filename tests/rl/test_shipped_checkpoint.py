"""The checkpoint shipped with asvsim: small, self-describing, and what `asvsim eval` runs by default."""

from __future__ import annotations

import json

import pytest

from asvsim.cli.main import main
from asvsim.rl.training import CHECKPOINT_DIR, default_checkpoint, load_checkpoint


def test_shipped_checkpoint_is_small_and_carries_its_evaluation():
    ckpt = default_checkpoint()
    assert ckpt.parent == CHECKPOINT_DIR
    assert ckpt.stat().st_size < 5_000_000
    model, meta = load_checkpoint(ckpt)
    assert meta["env_id"] == "asvsim/PortNavigation-v0" and meta["action_scaling"] == "unit"
    ev = meta["evaluation"]
    assert ev["worlds"] == 25 and ev["episodes_per_world"] == 10
    assert ev["success_rate"] + ev["collision_rate"] + ev["timeout_rate"] == pytest.approx(1.0)


def test_eval_defaults_to_the_shipped_checkpoint(capsys):
    assert main(["eval", "--worlds", "1", "--episodes", "1"]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["checkpoint"] == str(default_checkpoint())
    assert res["success_rate"] + res["collision_rate"] + res["timeout_rate"] == pytest.approx(1.0)


@pytest.mark.parametrize("path", sorted(CHECKPOINT_DIR.glob("*.zip")), ids=lambda p: p.stem)
def test_every_shipped_checkpoint_loads_and_names_its_env(path):
    import gymnasium as gym

    import asvsim.envs  # noqa: F401  (registers the ids)

    model, meta = load_checkpoint(path)
    assert path.stat().st_size < 5_000_000
    env = gym.make(meta["env_id"])
    assert model.observation_space.shape == env.observation_space.shape
    ev = meta["evaluation"]
    assert ev["env_id"] == meta["env_id"] and ev["episodes"] == ev["worlds"] * ev["episodes_per_world"]
    assert ev["success_rate"] + ev["collision_rate"] + ev["timeout_rate"] == pytest.approx(1.0)


@pytest.mark.slow
def test_recorded_evaluation_reproduces_on_its_first_world():
    """The evaluation in the shipped JSON is what `evaluate_checkpoint` gives (world 0, all its episodes)."""
    from asvsim.rl.training import evaluate_checkpoint

    ckpt = default_checkpoint()
    ev = load_checkpoint(ckpt)[1]["evaluation"]
    res = evaluate_checkpoint(ckpt, worlds=1, episodes=ev["episodes_per_world"], seed=ev["seed"])
    assert res["world_seeds"] == ev["world_seeds"][:1]
    assert res["success_per_world"][0] == pytest.approx(ev["success_per_world"][0])
