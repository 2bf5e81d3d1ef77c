"""Imitation warm start of an SB3 actor-critic policy from a scripted teacher (DAgger).

The paper's task punishes late reactions: with the rear azimuth unit limited to +-7.2 deg the
MilliAmpere needs about 20 m of travel to side-step a buoy by one beam, so the avoiding action
comes some 60 decisions before the collision it prevents, beyond what PPO's advantage estimate
credits (0.95 x 0.99 per step). A policy that already avoids obstacles gives PPO something to
refine. `dagger` trains the actor's mean on the teacher's actions at the states the student
itself visits (Ross et al., 2011, "DAgger"):

* iteration 0 runs the teacher; iteration k runs, per environment and step, the teacher with
  probability `beta0 ** k` and the student (its deterministic action) otherwise;
* every visited observation is labelled with the teacher's action, mapped into the agent's
  [-1, 1] action Box, and added to the data set;
* after each iteration the observation statistics of the `VecNormalize` wrapper take in the new
  observations and the actor (policy network, action head) is fitted to the whole data set by
  mean-squared error on the Gaussian mean; the critic and the log-std are untouched.

Deterministic for a given seed (environment seeds, minibatch order and mixing draws come from
explicit generators; torch is seeded by SB3 from the model's seed).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from asvsim.envs.vector import PortNavigationVectorEnv
from asvsim.rl.sb3 import agent_features, as_box, from_env_action, to_env_action


def _fit_actor(policy: Any, x: np.ndarray, y: np.ndarray, epochs: int, batch: int, lr: float,
               rng: np.random.Generator) -> float:  # fmt: skip
    """MSE fit of the policy's action mean to y on observations x (already normalised); last loss."""
    import torch

    params = list(policy.mlp_extractor.policy_net.parameters()) + list(policy.action_net.parameters())
    opt = torch.optim.Adam(params, lr=lr)
    xt = torch.as_tensor(x, dtype=torch.float32, device=policy.device)
    yt = torch.as_tensor(y, dtype=torch.float32, device=policy.device)
    loss_v = float("nan")
    policy.set_training_mode(True)
    for _ in range(epochs):
        order = rng.permutation(len(x))
        for k in range(0, len(x), batch):
            idx = torch.as_tensor(order[k : k + batch], device=policy.device)
            features = policy.extract_features(xt[idx], policy.pi_features_extractor)
            mean = policy.action_net(policy.mlp_extractor.forward_actor(features))
            loss = torch.mean((mean - yt[idx]) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
            loss_v = float(loss.detach())
    policy.set_training_mode(False)
    return loss_v


def dagger(
    model: Any,
    vn: Any,
    teacher: Callable[[np.ndarray], np.ndarray],
    *,
    variant: str,
    n_envs: int = 32,
    iterations: int = 6,
    steps: int = 800,
    beta0: float = 0.5,
    epochs: int = 8,
    batch: int = 1024,
    lr: float = 1e-3,
    seed: int = 0,
    lidar_start: int | None = None,
    log: Callable[[str], None] = print,
    episode_log: Callable[[int, float, float, int, bool, bool], None] | None = None,
) -> dict[str, Any]:
    """Warm-start `model.policy`'s actor from `teacher` (see the module docstring).

    Args:
        model: an SB3 on-policy model (PPO) whose policy acts in [-1, 1].
        vn: its `VecNormalize` wrapper (observation statistics updated here).
        teacher: batched observations (N, D) -> environment actions (N, A).
        variant: task variant of the environments (`asvsim.envs.config.VARIANTS`).
        steps: vector steps per iteration (each gives `n_envs` samples).
        episode_log: called once per finished episode with (env steps so far, wall s, return,
            length, success, collision): the rows of a training curve (`progress.csv`).

    Returns:
        statistics per iteration (samples, episodes, success rate of the executed mixture, loss).
    """
    if iterations < 1 or steps < 1 or n_envs < 1 or epochs < 1:
        raise ValueError(f"dagger: iterations, steps, n_envs and epochs must be >= 1, got "
                         f"{iterations}, {steps}, {n_envs}, {epochs}")  # fmt: skip
    if not 0.0 <= beta0 <= 1.0:
        raise ValueError(f"dagger beta0: must be in [0, 1], got {beta0!r}")
    env = PortNavigationVectorEnv(n_envs, variant=variant)
    space = as_box(env.single_action_space, "action space")
    low, high = space.low, space.high
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    xs: list[np.ndarray] = []
    ys: list[np.ndarray] = []
    history = []
    ret = np.zeros(n_envs)
    done_steps = 0
    t0 = time.time()
    from asvsim.viz.progress import progress_bar

    bar = progress_bar(iterations * steps * n_envs, desc="dagger", unit="step")
    for it in range(iterations):
        beta = beta0**it
        new: list[np.ndarray] = []
        succ = eps = 0
        for _ in range(steps):
            a_teacher = teacher(obs)
            feat = agent_features(obs, lidar_start)
            new.append(feat.astype(np.float32))
            ys.append(from_env_action(low, high, a_teacher))
            if it == 0:
                act = a_teacher
            else:
                a_student, _ = model.predict(vn.normalize_obs(feat), deterministic=True)
                use_teacher = rng.random(n_envs) < beta
                act = np.where(use_teacher[:, None], a_teacher, to_env_action(space, a_student))
            obs, reward, term, trunc, info = env.step(act)
            ret += reward
            done_steps += n_envs
            bar.update(n_envs)
            for i in np.flatnonzero(term | trunc):
                fin = info["final_info"][i]
                eps += 1
                succ += bool(fin["is_success"])
                if episode_log is not None:
                    episode_log(done_steps, time.time() - t0, float(ret[i]), int(fin["steps"]), bool(fin["is_success"]),
                                bool(fin["collision"]))  # fmt: skip
                ret[i] = 0.0
        batch_x = np.concatenate(new)
        vn.obs_rms.update(batch_x)
        xs.append(batch_x)
        x_all = vn.normalize_obs(np.concatenate(xs))
        loss = _fit_actor(model.policy, x_all, np.concatenate(ys), epochs, batch, lr, rng)
        row = {"iteration": it, "beta": beta, "samples": len(x_all), "episodes": eps,
               "success_rate": succ / max(eps, 1), "loss": loss, "wall_s": round(time.time() - t0, 1)}  # fmt: skip
        history.append(row)
        log(f"[dagger {it}] beta {beta:.3f}  samples {len(x_all)}  episodes {eps}  "
            f"success {row['success_rate']:.2f}  mse {loss:.4f}  {row['wall_s']:.0f} s")  # fmt: skip
    bar.close()
    env.close()
    return {"iterations": history, "env_steps": iterations * steps * n_envs, "wall_s": round(time.time() - t0, 1)}
