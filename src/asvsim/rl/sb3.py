"""Stable-Baselines3 adapter for `PortNavigationVectorEnv` (imports SB3 only when used).

SB3 algorithms consume its own `VecEnv` interface, not Gymnasium's `VectorEnv`; `Sb3VecEnv`
maps one onto the other: same-step autoreset with `infos[i]["terminal_observation"]` and
`"TimeLimit.truncated"`, `is_success` for SB3's success-rate logging, seeds passed through.

The agent sees the action Box rescaled to [-1, 1] per dimension (`to_env_action` maps it back):
the paper's rear angle spans only [0.48, 0.52], which a Gaussian policy with unit-scale noise
would otherwise hit only at its clipped ends.

With `lidar_log=True` the agent sees the LiDAR sectors as log(1 + range / 1 m) (`agent_features`):
linear ranges, normalised over a spread of tens of metres, hardly separate a buoy at 5 m from
one at 15 m; their logarithms do. The environment's own observation stays the paper's.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from asvsim.envs.vector import PortNavigationVectorEnv


def agent_features(obs: np.ndarray, lidar_start: int | None) -> np.ndarray:
    """Observations (N, D) with the LiDAR entries from `lidar_start` on as log(1 + range / 1 m).

    `lidar_start` None returns `obs` unchanged (raw features).
    """
    if lidar_start is None:
        return obs
    out = np.array(obs, dtype=np.float32, copy=True)
    out[..., lidar_start:] = np.log1p(np.maximum(out[..., lidar_start:], 0.0))
    return out


def as_box(space: spaces.Space, where: str) -> spaces.Box:
    """`space` as a Box; a TypeError naming `where` for any other space."""
    if not isinstance(space, spaces.Box):
        raise TypeError(f"{where}: must be a gymnasium Box, got {type(space).__name__}")
    return space


def unit_box(space: spaces.Box) -> spaces.Box:
    """The [-1, 1] Box of the same shape as `space`."""
    return spaces.Box(-1.0, 1.0, shape=space.shape, dtype=np.float32)


def to_env_action(space: spaces.Box, a_unit: np.ndarray) -> np.ndarray:
    """Actions in [-1, 1] (clipped) mapped linearly onto `space` (low at -1, high at +1)."""
    a = np.clip(np.asarray(a_unit, dtype=np.float64), -1.0, 1.0)
    return (space.low + 0.5 * (a + 1.0) * (space.high - space.low)).astype(np.float32)


def from_env_action(low: np.ndarray, high: np.ndarray, a_env: np.ndarray) -> np.ndarray:
    """Inverse of `to_env_action`: environment actions in [low, high] onto [-1, 1] (clipped)."""
    a = 2.0 * (np.asarray(a_env, dtype=np.float64) - low) / (high - low) - 1.0
    return np.clip(a, -1.0, 1.0).astype(np.float32)


class Sb3VecEnv(VecEnv):
    """SB3 view of a `PortNavigationVectorEnv`.

    Args:
        venv: the batched environment.
        seed: seed of the first reset (sub-env i gets seed + i); None = unseeded.
        lidar_log: the agent sees log(1 + range) LiDAR sectors (`agent_features`).
    """

    def __init__(self, venv: PortNavigationVectorEnv, seed: int | None = None, lidar_log: bool = False) -> None:
        self.venv = venv
        obs_space = as_box(venv.single_observation_space, "observation space")
        self.lidar_start = obs_space.shape[0] - venv.cfg.lidar.sectors if lidar_log else None
        self.env_action_space = as_box(venv.single_action_space, "action space")
        super().__init__(venv.num_envs, obs_space, unit_box(self.env_action_space))
        self._next_seed = seed
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Reset all sub-environments (seeded on the first call if a seed was given)."""
        seed = self._next_seed
        seeds = getattr(self, "_seeds", None)
        if seeds and seeds[0] is not None:
            seed = int(seeds[0])
        self._next_seed = None
        obs, _ = self.venv.reset(seed=seed)
        obs = agent_features(obs, self.lidar_start)
        if hasattr(self, "_reset_seeds"):
            self._reset_seeds()
        return obs

    def seed(self, seed: int | None = None) -> list[int | None]:
        """Seed the next reset."""
        self._next_seed = seed
        return [None if seed is None else seed + i for i in range(self.num_envs)]

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions (in [-1, 1]) of the next `step_wait`."""
        self._actions = to_env_action(self.env_action_space, actions)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict]]:
        """Step all sub-environments; finished ones restart in the same call."""
        if self._actions is None:
            raise RuntimeError("step_wait: call step_async first")
        obs, reward, term, trunc, info = self.venv.step(self._actions)
        done = term | trunc
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(done):
            fin = info["final_info"][i]
            infos[i] = {
                "terminal_observation": agent_features(info["final_obs"][i], self.lidar_start),
                "TimeLimit.truncated": bool(trunc[i] and not term[i]),
                "is_success": bool(fin["is_success"]),
                "collision": bool(fin["collision"]),
                "waypoint": int(fin["waypoint"]),
            }
        return agent_features(obs, self.lidar_start), reward.astype(np.float32), done, infos

    def close(self) -> None:
        """Close the batch."""
        self.venv.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The attribute of the batch, once per selected sub-env."""
        return [getattr(self.venv, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set an attribute on the batch."""
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        """Call a method of the batch once."""
        return [getattr(self.venv, method_name)(*method_args, **method_kwargs)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """No Gymnasium wrappers inside the batch."""
        return [False] * len(self._get_indices(indices))

    def _get_indices(self, indices: Any) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)
