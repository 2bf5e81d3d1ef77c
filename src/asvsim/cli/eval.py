"""`asvsim eval`: success and collision rates of a checkpoint on held-out PCG worlds."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np


def _run(args: argparse.Namespace) -> int:
    from asvsim.rl.training import default_checkpoint, evaluate_checkpoint, plot_curves

    if args.worlds < 1 or args.episodes < 1:
        raise ValueError(f"--worlds and --episodes must be >= 1, got {args.worlds}, {args.episodes}")
    from asvsim.cli.outputs import check_output_file

    check_output_file(args.json, "--json")
    size = None
    if args.video:
        from asvsim.cli.recording import parse_size
        from asvsim.viz.video import check_fps, check_writable

        try:
            check_writable(args.video)
        except ValueError as exc:
            raise ValueError(f"--video: {exc}") from exc
        size = parse_size(args.size)
        check_fps(args.fps)
    if args.expert:
        if args.checkpoint:
            raise ValueError("--expert and --checkpoint: give one of them")
        from asvsim.envs.config import config_for
        from asvsim.rl.expert import GapFollower
        from asvsim.rl.training import evaluate, variant_of

        teacher = GapFollower.for_task(config_for(variant_of(args.env)))
        res = evaluate(teacher, env_id=args.env, worlds=args.worlds, episodes=args.episodes, seed=args.seed,
                       quiet=args.quiet)  # fmt: skip
        res["policy"] = "GapFollower.for_task (asvsim.rl.expert)"
        policy: Callable[[np.ndarray], np.ndarray] = teacher
        env_id = args.env
    else:
        from asvsim.rl.training import checkpoint_policy

        ckpt = args.checkpoint or default_checkpoint()
        res = evaluate_checkpoint(
            ckpt, worlds=args.worlds, episodes=args.episodes, seed=args.seed,
            deterministic=not args.stochastic, device=args.device,
        )  # fmt: skip
        if args.video:
            policy, meta = checkpoint_policy(ckpt, deterministic=not args.stochastic, device=args.device)
            env_id = meta["env_id"]
    if args.video:
        from asvsim.rl.episode_video import record_episode

        assert size is not None
        res["video"] = {"path": args.video} | record_episode(policy, env_id, args.video, world=0, seed=args.seed,
                                                             fps=args.fps, size=size)  # fmt: skip
    if args.curves:
        plot_curves(args.curves, Path(args.curves).with_name("curves.png"))
    text = json.dumps(res, indent=1)
    if args.json:
        Path(args.json).write_text(text + "\n")
    print(text)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add `asvsim eval`."""
    p = subparsers.add_parser(
        "eval",
        help="evaluate an RL checkpoint on held-out port worlds",
        description="Run a checkpoint (NAME.zip with NAME.json beside it) on WORLDS held-out PCG seeds "
        "(never used in training), EPISODES episodes each; prints success / collision / timeout rates.",
    )
    p.add_argument(
        "--checkpoint", default=None, help="model .zip, its .json beside it (default: the checkpoint shipped in asvsim)"
    )
    p.add_argument(
        "--expert", action="store_true", help="evaluate the scripted GapFollower teacher instead of a checkpoint"
    )
    p.add_argument("--env", default="asvsim/PortNavigation-v0", help="environment id for --expert")
    p.add_argument("--worlds", type=int, default=25, help="held-out worlds (default 25)")
    p.add_argument("--episodes", type=int, default=10, help="episodes per world (default 10)")
    p.add_argument("--seed", type=int, default=0, help="seed of the obstacle draws")
    p.add_argument("--stochastic", action="store_true", help="sample actions instead of the mean")
    p.add_argument("--device", default="cpu", help="torch device")
    p.add_argument("--json", default=None, help="also write the result to this file")
    p.add_argument("--curves", default=None, help="progress.csv of the training run: (re)draw curves.png beside it")
    p.add_argument("--video", metavar="FILE.mp4", help="also record one episode on the first held-out world")
    p.add_argument("--fps", type=float, default=10.0, help="video frames per simulated second (default 10)")
    p.add_argument("--size", default="1280x720", metavar="WxH", help="video size in px (default 1280x720)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)
