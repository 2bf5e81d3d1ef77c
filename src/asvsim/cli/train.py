"""`asvsim train`: train a port-navigation agent (CrossQ as the paper, or a faster CPU recipe)."""

from __future__ import annotations

import argparse
import math


def _run(args: argparse.Namespace) -> int:
    from asvsim.rl.training import train

    train(
        recipe=args.algo, env_id=args.env, timesteps=args.timesteps, n_envs=args.n_envs, seed=args.seed,
        out_dir=args.out, device=args.device, threads=args.threads, resume=args.resume,
        imitation_iterations=args.imitation_iterations,
        max_minutes=args.max_minutes if args.max_minutes is not None else math.inf,
    )  # fmt: skip
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `asvsim train`."""
    p = subparsers.add_parser(
        "train",
        help="train an RL agent on asvsim/PortNavigation-v0 (or a variant)",
        description="Train an agent. --algo dagger (default) imitates the scripted GapFollower teacher by "
        "DAgger on the batched vector env (~8 min on one core); --algo ppo adds PPO fine-tuning after that "
        "warm start; --algo crossq uses the paper's Table 5 hyper-parameters (sb3-contrib CrossQ, one env). Writes "
        "OUT/model.zip, OUT/model.json (normalisation, metadata), OUT/progress.csv and OUT/curves.png.",
    )
    p.add_argument(
        "--algo", choices=("dagger", "ppo", "crossq", "sac"), default="dagger",
        help="training recipe (default dagger: imitation of the scripted teacher, the shipped agents' recipe)",
    )  # fmt: skip
    p.add_argument("--env", default="asvsim/PortNavigation-v0", help="environment id (asvsim/PortNavigation-*-v0)")
    p.add_argument(
        "--timesteps", type=int, default=None, help="total env steps (default: the recipe's; unused by dagger)"
    )
    p.add_argument("--n-envs", type=int, default=None, help="environments in the batch (default: the recipe's)")
    p.add_argument("--seed", type=int, default=0, help="seed of the training run")
    p.add_argument("--out", default="runs/port_navigation", help="output directory")
    p.add_argument("--device", default="cpu", help="torch device: cpu or cuda")
    p.add_argument("--max-minutes", type=float, default=None, help="stop after this wall-clock time (minutes)")
    p.add_argument("--threads", type=int, default=None, help="torch threads (default: torch's choice)")
    p.add_argument("--resume", default=None, help="continue training from this checkpoint (.zip, same --algo/--env)")
    p.add_argument(
        "--imitation-iterations", type=int, default=None,
        help="DAgger iterations of the ppo recipe's warm start from the scripted teacher (0: none; "
        "default: the recipe's)",
    )  # fmt: skip
    p.set_defaults(func=_run)
