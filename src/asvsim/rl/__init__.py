"""Training and evaluation of agents on asvsim's Gymnasium environments (above `asvsim.envs`).

Modules:

* `asvsim.rl.training`: the recipes (`dagger`, `ppo`, `crossq`, `sac`), `train`, `evaluate`,
  checkpoints (`NAME.zip` + `NAME.json`; the shipped ones under `asvsim/rl/checkpoints/`) and
  training curves (`asvsim train`, `asvsim eval`).
* `asvsim.rl.expert`: `GapFollower`, the scripted teacher that reads only the agent's observation.
* `asvsim.rl.imitation`: DAgger from that teacher into an SB3 policy.
* `asvsim.rl.sb3`: the Stable-Baselines3 adapter of `asvsim.envs.vector.PortNavigationVectorEnv`
  (unit action box, LiDAR features). Needs the `rl` extra (torch, stable-baselines3, sb3-contrib).

Only `asvsim.rl.sb3` and `asvsim.rl.imitation` import Stable-Baselines3 at module level; importing
this package does not.
"""

from __future__ import annotations

from asvsim.rl.expert import GapFollower
from asvsim.rl.training import (
    CHECKPOINT_DIR,
    default_checkpoint,
    evaluate,
    evaluate_checkpoint,
    load_checkpoint,
    train,
)

__all__ = [
    "CHECKPOINT_DIR",
    "GapFollower",
    "default_checkpoint",
    "evaluate",
    "evaluate_checkpoint",
    "load_checkpoint",
    "train",
]
