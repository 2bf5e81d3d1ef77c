"""Training and evaluation of port-navigation agents (`asvsim train`, `asvsim eval`).

Recipes (`RECIPES`):

* `crossq`: the paper's (Appendix B, Table 5): sb3-contrib CrossQ, learning rate 3e-4, gamma 0.99,
  batch 256, replay buffer 5e5, learning starts 5000, train frequency 1, 2.5e6 steps, MLP 2 x 512
  ReLU, observations normalised with running statistics; one environment.
* `dagger` (the default, and the recipe of the shipped agents): imitation of the scripted
  `asvsim.rl.expert.GapFollower` teacher by DAgger (`asvsim.rl.imitation`): 12 iterations of
  32 environments x 1000 steps (384 k env steps, ~4 min on one core), the student an SB3 PPO
  policy (MLP 2 x 256) seeing the LiDAR sectors as log(1 + range) (`Recipe.lidar_log`,
  `asvsim.rl.sb3.agent_features`: at 5-40 m, where buoys are, raw ranges normalised over a
  spread of hundreds of metres hardly differ). No reinforcement learning step.
* `ppo`: PPO on the batched vector env (32 environments x 256 steps per update, 10 epochs of
  minibatch 1024, MLP 2 x 256, normalised observations and rewards, learning rate 1e-4), warm-
  started by 8 DAgger iterations (raw LiDAR ranges), the policy's log-std then set to -1 and the
  actor frozen for the first 10 rollouts while the critic learns the warm-started policy's
  values. Measured: fine-tuning lowers the success rate (57 -> 48 % after 0.6 M steps); from
  scratch (`imitation_iterations=0`) PPO plateaus at 12-16 % (buoys must be avoided some 60
  decisions ahead; gamma 0.995 / lambda 0.98 did no better). Kept for research on the reward
  and the fine-tuning, see benchmarks/RESULTS.md.
* `sac`: SAC with the CrossQ network and batch settings (for comparison).

Every recipe acts in the action Box rescaled to [-1, 1] (`asvsim.rl.sb3.to_env_action` maps the
policy output onto the environment's Box; the checkpoint records it as `"action_scaling": "unit"`).

A checkpoint is `NAME.zip` (the SB3 model) plus `NAME.json` beside it: algorithm, env id,
observation normalisation statistics (mean, var, clip), training time and steps, and the
evaluation once `asvsim eval` has run. No pickles.
"""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.envs import PORT_NAVIGATION_IDS
from asvsim.envs.episode import eval_world_seeds
from asvsim.envs.vector import PortNavigationVectorEnv

ALGOS = ("crossq", "ppo", "sac")
#: columns of a run's progress.csv (one row per finished training episode).
CURVE_COLUMNS = ("timesteps", "wall_s", "return", "length", "success", "collision")


@dataclass(frozen=True, kw_only=True)
class Recipe:
    """Algorithm and hyper-parameters of one training recipe."""

    algo: str
    n_envs: int
    timesteps: int
    kwargs: dict[str, Any] = field(default_factory=dict)
    norm_reward: bool = False
    lidar_log: bool = False
    imitation: dict[str, Any] | None = None
    imitation_log_std: float = -1.0
    critic_warmup_rollouts: int = 0
    fine_tune: bool = True


def _recipes() -> dict[str, Recipe]:
    import torch

    paper = {
        "learning_rate": 3e-4, "gamma": 0.99, "batch_size": 256, "buffer_size": 500_000, "learning_starts": 5000,
        "train_freq": 1, "policy_kwargs": {"net_arch": [512, 512], "activation_fn": torch.nn.ReLU},
    }  # fmt: skip
    ppo = {
        "learning_rate": 1e-4, "n_steps": 256, "batch_size": 1024, "n_epochs": 10, "gamma": 0.99,
        "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.0, "max_grad_norm": 0.5,
        "policy_kwargs": {"net_arch": [256, 256], "activation_fn": torch.nn.ReLU, "log_std_init": -0.5},
    }  # fmt: skip
    return {
        "crossq": Recipe(algo="crossq", n_envs=1, timesteps=2_500_000, kwargs=paper),
        "sac": Recipe(algo="sac", n_envs=1, timesteps=2_500_000, kwargs=dict(paper)),
        "dagger": Recipe(
            algo="ppo", n_envs=32, timesteps=1, lidar_log=True, fine_tune=False,
            imitation={"iterations": 12, "steps": 1000, "n_envs": 32}, kwargs=dict(ppo),
        ),
        "ppo": Recipe(
            algo="ppo", n_envs=32, timesteps=5_000_000, norm_reward=True, critic_warmup_rollouts=10,
            imitation={"iterations": 8, "steps": 1000, "n_envs": 32}, imitation_log_std=-1.0,
            kwargs=ppo,
        ),
    }  # fmt: skip


def _algo_class(algo: str) -> Any:
    if algo == "crossq":
        from sb3_contrib import CrossQ

        return CrossQ
    if algo == "ppo":
        from stable_baselines3 import PPO

        return PPO
    if algo == "sac":
        from stable_baselines3 import SAC

        return SAC
    raise ValueError(f"algo: must be one of {', '.join(ALGOS)}, got {algo!r}")


def variant_of(env_id: str) -> str:
    """The task variant (`asvsim.envs.config.VARIANTS` key) of a port-navigation id."""
    if env_id not in PORT_NAVIGATION_IDS:
        raise ValueError(f"env: must be one of {', '.join(PORT_NAVIGATION_IDS)}, got {env_id!r}")
    return PORT_NAVIGATION_IDS[env_id]


def _norm_stats(vn: Any) -> dict[str, Any]:
    return {
        "mean": vn.obs_rms.mean.tolist(), "var": vn.obs_rms.var.tolist(), "count": float(vn.obs_rms.count),
        "clip_obs": float(vn.clip_obs), "epsilon": float(vn.epsilon),
    }  # fmt: skip


def normalizer(meta: dict[str, Any]) -> Callable[[np.ndarray], np.ndarray]:
    """The observation normalisation a checkpoint was trained with, as a function."""
    s = meta["obs_norm"]
    mean, var = np.asarray(s["mean"]), np.asarray(s["var"])
    clip, eps = s["clip_obs"], s["epsilon"]
    return lambda obs: np.clip((obs - mean) / np.sqrt(var + eps), -clip, clip).astype(np.float32)


def _save(model: Any, vn: Any, path: Path, meta: dict[str, Any]) -> None:
    model.save(str(path.with_suffix(".zip")))
    meta = dict(meta, obs_norm=_norm_stats(vn))
    path.with_suffix(".json").write_text(json.dumps(meta, indent=1))


def train(
    *,
    recipe: str = "dagger",
    env_id: str = "asvsim/PortNavigation-v0",
    timesteps: int | None = None,
    n_envs: int | None = None,
    seed: int = 0,
    out_dir: str | Path = "runs/port_navigation",
    device: str = "cpu",
    max_minutes: float = math.inf,
    save_every_minutes: float = 5.0,
    threads: int | None = None,
    resume: str | Path | None = None,
    imitation_iterations: int | None = None,
    log: Callable[[str], None] = print,
) -> Path:
    """Train one agent; returns the checkpoint path (without suffix). See the module docstring.

    Args:
        threads: torch intra-op threads (None: torch's default).
        resume: continue from this checkpoint (`NAME.zip`, same recipe and env): weights, optimiser
            and observation statistics are restored, `timesteps` counts on from its step count,
            the environments are reseeded with seed + that count, and its `progress.csv` rows
            (if beside it) head the new one. Reward statistics restart (re-estimated in a few
            updates). A resumed run does not repeat the imitation warm start.
        imitation_iterations: DAgger iterations of the recipe's warm start (None: the recipe's;
            0: none). The warm-started policy is also saved as `imitation.zip` / `.json`.
    """
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.running_mean_std import RunningMeanStd
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from asvsim.rl.sb3 import Sb3VecEnv

    recipes = _recipes()
    if recipe not in recipes:
        raise ValueError(f"recipe: must be one of {', '.join(recipes)}, got {recipe!r}")
    rc = recipes[recipe]
    variant = variant_of(env_id)
    n = rc.n_envs if n_envs is None else n_envs
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n_envs: must be an integer >= 1, got {n!r}")
    steps = rc.timesteps if timesteps is None else timesteps
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"timesteps: must be an integer >= 1, got {steps!r}")
    if imitation_iterations is not None and (
        isinstance(imitation_iterations, bool) or not isinstance(imitation_iterations, int) or imitation_iterations < 0
    ):
        raise ValueError(
            f"imitation_iterations: must be an integer >= 0 (0: no warm start), got {imitation_iterations!r}"
        )
    if not max_minutes > 0:
        raise ValueError(f"max_minutes: must be > 0, got {max_minutes!r}")
    if threads is not None:
        if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
            raise ValueError(f"threads: must be an integer >= 1, got {threads!r}")
        torch.set_num_threads(threads)
    if not rc.fine_tune and resume is not None:
        raise ValueError(f"resume: recipe {recipe!r} trains by imitation only and does not resume")
    if not rc.fine_tune and imitation_iterations == 0:
        raise ValueError(f"imitation_iterations: recipe {recipe!r} is imitation only and needs >= 1, got 0")
    prev: dict[str, Any] = {}
    if resume is not None:
        rpath = Path(resume).with_suffix(".zip")
        if not rpath.exists() or not rpath.with_suffix(".json").exists():
            raise FileNotFoundError(f"resume: {rpath} (with its .json beside it) does not exist")
        prev = json.loads(rpath.with_suffix(".json").read_text())
        if (prev.get("recipe"), prev.get("env_id")) != (recipe, env_id):
            raise ValueError(
                f"resume: checkpoint is recipe {prev.get('recipe')!r} on {prev.get('env_id')!r}, "
                f"not {recipe!r} on {env_id!r}"
            )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    done0 = int(prev.get("timesteps", 0))
    env_seed = seed + done0
    agent_env = Sb3VecEnv(PortNavigationVectorEnv(n, variant=variant), seed=env_seed, lidar_log=rc.lidar_log)
    venv = VecMonitor(agent_env)
    vn = VecNormalize(
        venv, norm_obs=True, norm_reward=rc.norm_reward, clip_obs=10.0, gamma=float(rc.kwargs.get("gamma", 0.99))
    )
    cls = _algo_class(rc.algo)
    kwargs = dict(rc.kwargs)
    if "n_steps" in kwargs:  # PPO: a minibatch no larger than the rollout
        kwargs["batch_size"] = min(kwargs["batch_size"], kwargs["n_steps"] * n)
    ckpt = out / "model"
    curve_path = out / "progress.csv"
    head_rows: list[list[str]] = []
    if resume is not None:
        s_ = prev["obs_norm"]
        rms = vn.obs_rms
        assert isinstance(rms, RunningMeanStd)  # a Box observation space: one set of statistics
        rms.mean = np.asarray(s_["mean"], float)
        rms.var = np.asarray(s_["var"], float)
        rms.count = float(s_["count"])
        model = cls.load(str(rpath), env=vn, device=device)
        old_csv = rpath.parent / "progress.csv"
        if old_csv.exists():
            rows = list(csv.reader(old_csv.open()))[1:]
            head_rows = [r for r in rows if int(r[0]) <= done0]
    else:
        model = cls("MlpPolicy", vn, seed=seed, device=device, verbose=0, **kwargs)
    wall0 = float(prev.get("train_wall_s", 0.0))
    t0 = time.time() - wall0
    meta = {
        "algo": rc.algo, "recipe": recipe, "env_id": env_id, "variant": variant, "n_envs": n, "seed": seed,
        "device": device, "hyperparameters": {k: str(v) for k, v in kwargs.items()}, "action_scaling": "unit",
        "norm_reward": rc.norm_reward, "lidar_features": "log1p" if rc.lidar_log else "raw",
    }  # fmt: skip
    imitation_stats: dict[str, Any] | None = prev.get("imitation")
    warmup = 0
    if resume is None and rc.imitation is not None and imitation_iterations != 0:
        rows_: list[list[Any]] = []

        def _episode(steps_: int, wall_: float, ret_: float, length_: int, succ_: bool, coll_: bool) -> None:
            rows_.append([steps_, round(wall_, 2), round(ret_, 3), length_, int(succ_), int(coll_)])

        imitation_stats = _warm_start(model, vn, rc, variant, agent_env.lidar_start, seed, imitation_iterations,
                                      log, _episode)  # fmt: skip
        if not rc.fine_tune:  # imitation only: the warm-started policy is the result
            with curve_path.open("w", newline="") as f:
                w = csv.writer(f)
                w.writerow(CURVE_COLUMNS)
                w.writerows(rows_)
            wall = time.time() - t0
            steps_done = int(imitation_stats["env_steps"])
            _save(model, vn, ckpt, dict(meta, imitation=imitation_stats, timesteps=steps_done, train_wall_s=wall))
            log(f"imitation: {steps_done} env steps in {wall / 60:.1f} min -> {ckpt}.zip")
            plot_curves(curve_path, out / "curves.png")
            return ckpt
        _save(model, vn, out / "imitation",
              dict(meta, imitation=imitation_stats, timesteps=0, train_wall_s=time.time() - t0))  # fmt: skip
        warmup = rc.critic_warmup_rollouts
    if imitation_stats is not None:
        meta["imitation"] = imitation_stats
    if resume is not None:
        meta["resumed_from"] = {"checkpoint": str(resume), "timesteps": done0, "train_wall_s": wall0}

    class _Log(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.f = curve_path.open("w", newline="")
            self.w = csv.writer(self.f)
            self.w.writerow(CURVE_COLUMNS)
            self.w.writerows(head_rows)
            self.last_save = time.time()
            self.recent: list[tuple[float, bool]] = []
            self.last_print = time.time()
            self.rollouts = 0
            if warmup > 0:
                _freeze_actor(model.policy, True)

        def _on_rollout_end(self) -> None:
            self.rollouts += 1
            if self.rollouts == warmup:
                _freeze_actor(self.model.policy, False)
                log(f"critic warm-up done after {warmup} rollouts; actor released")

        def _on_training_start(self) -> None:
            from asvsim.viz.progress import progress_bar

            self.bar = progress_bar(max(steps - done0, 1), desc=recipe, unit="step")

        def _on_step(self) -> bool:
            self.bar.update(self.model.n_envs)
            for info in self.locals.get("infos", []):
                ep = info.get("episode")
                if ep is None:
                    continue
                row = [self.num_timesteps, round(time.time() - t0, 2), round(float(ep["r"]), 3), int(ep["l"]),
                       int(info.get("is_success", False)), int(info.get("collision", False))]  # fmt: skip
                self.w.writerow(row)
                self.recent = ([*self.recent, (float(ep["r"]), bool(row[4]))])[-100:]
            now = time.time()
            if now - self.last_print > 60 and self.recent:
                self.f.flush()
                r = np.mean([x[0] for x in self.recent])
                s = np.mean([x[1] for x in self.recent])
                log(f"[{(now - t0) / 60:5.1f} min] steps {self.num_timesteps}  return(100) {r:8.1f}  success {s:.2f}")
                self.last_print = now
            if now - self.last_save > save_every_minutes * 60:
                _save(self.model, vn, ckpt, dict(meta, timesteps=self.num_timesteps, train_wall_s=now - t0))
                self.last_save = now
            return (now - t0 - wall0) < max_minutes * 60

        def _on_training_end(self) -> None:
            self.bar.close()
            self.f.close()

    model.learn(total_timesteps=max(steps - done0, 1), callback=_Log(), reset_num_timesteps=resume is None)
    wall = time.time() - t0
    _save(model, vn, ckpt, dict(meta, timesteps=int(model.num_timesteps), train_wall_s=wall))
    log(f"trained {model.num_timesteps} steps in {wall / 60:.1f} min -> {ckpt}.zip")
    plot_curves(curve_path, out / "curves.png")
    return ckpt


def _freeze_actor(policy: Any, frozen: bool) -> None:
    """Stop (or restart) gradient flow into the actor (policy net, action head, log-std)."""
    parts = [policy.mlp_extractor.policy_net, policy.action_net]
    for p in [q for m in parts for q in m.parameters()] + [policy.log_std]:
        p.requires_grad_(not frozen)


def _warm_start(
    model: Any, vn: Any, rc: Recipe, variant: str, lidar_start: int | None, seed: int, iterations: int | None,
    log: Callable[[str], None], episode_log: Callable[..., None] | None = None,
) -> dict[str, Any]:  # fmt: skip
    """DAgger from the `GapFollower` teacher (`asvsim.rl.imitation`), then the log-std reset.

    `lidar_start` is the agent's feature layout (`Sb3VecEnv.lidar_start`), used for the student too.
    """
    import dataclasses

    import torch

    from asvsim.envs.config import config_for
    from asvsim.rl.expert import GapFollower
    from asvsim.rl.imitation import dagger

    assert rc.imitation is not None
    kw = dict(rc.imitation)
    teacher_kw = kw.pop("teacher", {})
    if iterations is not None:
        kw["iterations"] = iterations
    teacher = dataclasses.replace(GapFollower.for_task(config_for(variant)), **teacher_kw)
    stats = dagger(model, vn, teacher, variant=variant, seed=seed + 7919, lidar_start=lidar_start, log=log,
                   episode_log=episode_log, **kw)  # fmt: skip
    with torch.no_grad():
        model.policy.log_std.fill_(rc.imitation_log_std)
    stats["teacher"] = {k: v for k, v in vars(teacher).items() if k != "config"}
    stats["log_std_after"] = rc.imitation_log_std
    return stats


def plot_curves(csv_path: str | Path, png_path: str | Path, window: int = 100) -> None:
    """Training curves (return and success rate, rolling mean over `window` episodes) as PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = list(csv.DictReader(Path(csv_path).open()))
    ep = np.arange(1, len(rows) + 1)
    ret = np.array([float(r["return"]) for r in rows])
    suc = np.array([float(r["success"]) for r in rows])
    col = np.array([float(r["collision"]) for r in rows])
    k = max(1, min(window, len(rows)))

    def roll(v: np.ndarray) -> np.ndarray:
        """Trailing mean over the last k values (fewer at the start)."""
        c = np.cumsum(np.r_[0.0, v])
        end = np.arange(1, len(v) + 1)
        lo = np.maximum(0, end - k)
        return (c[end] - c[lo]) / (end - lo)

    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax[0].plot(ep, ret, color="0.8", lw=0.5)
    ax[0].plot(ep, roll(ret), color="C0")
    ax[0].set_ylabel("return")
    ax[1].plot(ep, roll(suc), color="C2", label="success")
    ax[1].plot(ep, roll(col), color="C3", label="collision")
    ax[1].set_ylabel(f"rate (rolling {k})")
    ax[1].set_xlabel("episode")
    ax[1].set_ylim(0, 1)
    ax[1].legend()
    ax[0].set_title(f"{Path(csv_path).parent.name}: {len(rows)} episodes")
    fig.tight_layout()
    fig.savefig(png_path, dpi=100)
    plt.close(fig)


#: folder of the checkpoints shipped with the package.
CHECKPOINT_DIR = Path(__file__).parent / "checkpoints"


def default_checkpoint() -> Path:
    """The shipped checkpoint `asvsim eval` uses without --checkpoint (the first `*.zip`, by name)."""
    found = sorted(CHECKPOINT_DIR.glob("*.zip"))
    if not found:
        raise FileNotFoundError(f"checkpoint: none given and none shipped in {CHECKPOINT_DIR}")
    return found[0]


def load_checkpoint(path: str | Path, device: str = "cpu") -> tuple[Any, dict[str, Any]]:
    """(model, metadata) of a checkpoint `NAME.zip` with its `NAME.json`."""
    p = Path(path)
    meta_path = p.with_suffix(".json")
    if not p.with_suffix(".zip").exists():
        raise FileNotFoundError(f"checkpoint: {p.with_suffix('.zip')} does not exist")
    if not meta_path.exists():
        raise FileNotFoundError(f"checkpoint: {meta_path} (metadata beside the model) does not exist")
    meta = json.loads(meta_path.read_text())
    model = _algo_class(meta["algo"]).load(str(p.with_suffix(".zip")), device=device)
    return model, meta


def evaluate(
    policy: Callable[[np.ndarray], np.ndarray],
    *,
    env_id: str = "asvsim/PortNavigation-v0",
    worlds: int = 25,
    episodes: int = 10,
    seed: int = 0,
    quiet: bool = False,
) -> dict[str, Any]:
    """Success / collision / timeout rates of `policy` (batched obs -> actions) on held-out worlds.

    A progress bar counts the episodes on a terminal (not with `quiet`, in pipes or in CI).

    World k is the PCG seed `EVAL_SEED_BASE + k` (never drawn in training); each world runs
    `episodes` episodes with fresh obstacles (sub-env k seeded with seed + k).
    """
    if worlds < 1 or episodes < 1:
        raise ValueError(f"worlds and episodes: must be >= 1, got {worlds}, {episodes}")
    variant = variant_of(env_id)
    seeds = eval_world_seeds(worlds)
    venv = PortNavigationVectorEnv(worlds, variant=variant, world_seeds=[(s,) for s in seeds])
    obs, _ = venv.reset(seed=seed)
    done_count = np.zeros(worlds, np.int64)
    outcome = {"success": np.zeros(worlds), "collision": np.zeros(worlds), "timeout": np.zeros(worlds)}
    returns: list[float] = []
    ret = np.zeros(worlds)
    lengths: list[int] = []
    t0 = time.time()
    steps = 0
    from asvsim.viz.progress import progress_bar

    bar = progress_bar(worlds * episodes, desc="eval", unit="episode", quiet=quiet)
    while np.any(done_count < episodes):
        obs, r, term, trunc, info = venv.step(policy(obs))
        steps += 1
        ret += r
        for i in np.flatnonzero(term | trunc):
            if done_count[i] < episodes:
                fin = info["final_info"][i]
                key = "success" if fin["is_success"] else ("collision" if fin["collision"] else "timeout")
                outcome[key][i] += 1
                returns.append(float(ret[i]))
                lengths.append(int(fin["steps"]))
                done_count[i] += 1
                bar.update(1)
            ret[i] = 0.0
    bar.close()
    total_eps = worlds * episodes
    return {
        "env_id": env_id, "worlds": worlds, "episodes_per_world": episodes, "episodes": total_eps,
        "world_seeds": list(seeds), "seed": seed,
        "success_rate": float(outcome["success"].sum() / total_eps),
        "collision_rate": float(outcome["collision"].sum() / total_eps),
        "timeout_rate": float(outcome["timeout"].sum() / total_eps),
        "success_per_world": (outcome["success"] / episodes).tolist(),
        "mean_return": float(np.mean(returns)), "mean_length": float(np.mean(lengths)),
        "eval_wall_s": round(time.time() - t0, 1), "vector_steps": steps,
    }  # fmt: skip


def checkpoint_policy(
    path: str | Path, *, deterministic: bool = True, device: str = "cpu"
) -> tuple[Callable[[np.ndarray], np.ndarray], dict[str, Any]]:
    """A saved checkpoint as a policy (batched observations (N, O) -> env actions (N, A)) and its metadata."""
    from asvsim.envs.config import config_for
    from asvsim.envs.port_navigation import spaces_for
    from asvsim.rl.sb3 import agent_features, to_env_action

    model, meta = load_checkpoint(path, device)
    norm = normalizer(meta)
    cfg = config_for(variant_of(meta["env_id"]))
    obs_space, env_space = spaces_for(cfg)
    unit = meta.get("action_scaling") == "unit"
    lidar_start = obs_space.shape[0] - cfg.lidar.sectors if meta.get("lidar_features") == "log1p" else None

    def policy(obs: np.ndarray) -> np.ndarray:
        act, _ = model.predict(norm(agent_features(obs, lidar_start)), deterministic=deterministic)
        return to_env_action(env_space, act) if unit else act

    return policy, meta


def evaluate_checkpoint(
    path: str | Path, *, worlds: int = 25, episodes: int = 10, seed: int = 0, deterministic: bool = True,
    device: str = "cpu",
) -> dict[str, Any]:  # fmt: skip
    """`evaluate` a saved checkpoint on its own environment id."""
    policy, meta = checkpoint_policy(path, deterministic=deterministic, device=device)
    res = evaluate(policy, env_id=meta["env_id"], worlds=worlds, episodes=episodes, seed=seed)
    res.update(checkpoint=str(path), algo=meta["algo"], train_timesteps=meta.get("timesteps"),
               train_wall_s=meta.get("train_wall_s"), deterministic=deterministic)  # fmt: skip
    return res
