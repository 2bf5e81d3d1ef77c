"""A video of one port-navigation episode of an agent (`asvsim eval --video`, the demo).

The episode runs in the single Gymnasium environment of the agent's id, on a held-out evaluation
world; the composite (map with waypoints and trail, detail map, HUD with the outcome) is drawn
every 1 / fps simulated seconds.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import numpy as np


def record_episode(
    policy: Callable[[np.ndarray], np.ndarray],
    env_id: str,
    video: str | os.PathLike,
    *,
    world: int = 0,
    seed: int = 0,
    fps: float = 10.0,
    size: tuple[int, int] = (1280, 720),
    mcap: str | os.PathLike | None = None,
) -> dict[str, Any]:
    """Run one episode of `policy` (batched obs (N, O) -> actions (N, A)) and write its video.

    Args:
        policy: the agent.
        env_id: its Gymnasium id (decides the variant: paper, extended, ...).
        video: the .mp4 file.
        world: index of the held-out evaluation world (`asvsim.rl.training.eval_world_seeds`).
        seed: episode seed.
        fps: frames per simulated second (the video plays in real time).
        size: picture size, px.
        mcap: also record the episode as MCAP there.

    Returns:
        The outcome: success, collision, steps, return, world_seed, frames.
    """
    from asvsim.envs.port_navigation import PortNavigationEnv
    from asvsim.rl.training import eval_world_seeds, variant_of
    from asvsim.viz.recorder import RunRecorder, VideoSink, detail_span_m

    world_seed = eval_world_seeds(world + 1)[world]
    env = PortNavigationEnv(variant=variant_of(env_id), world_seeds=(world_seed,))
    obs, _ = env.reset(seed=seed)
    sim = env.simulator
    ego = sim.vessel_names[0]
    span = detail_span_m(sim.vessel_params(ego).length_m)
    sinks: list[Any] = [VideoSink(sim.scene, video, fps=fps, size=size, detail_span_m=span)]
    if mcap is not None:
        from asvsim.viz.mcap_sink import McapSink

        sinks.append(McapSink(sim.scene, mcap, t0_s=float(sim.time_s)))
    rec = RunRecorder(sim, sinks, ego=ego, rate_hz=fps, waypoints_n=env.world.waypoints_n)
    total, steps = 0.0, 0
    info: dict[str, Any] = {}
    try:
        rec.capture(notes={"agent": env_id})
        done = False
        while not done:
            action = policy(obs[None])[0]
            obs, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            steps += 1
            done = terminated or truncated
            outcome = "success" if info["is_success"] else ("collision" if info["collision"] else "")
            notes = {"agent": env_id, "waypoint": f"{info['waypoint']} / {len(env.world.waypoints_n)}",
                     "return": f"{total:.1f}"} | ({"outcome": outcome} if outcome else {})  # fmt: skip
            rec.capture(notes=notes)
    finally:
        rec.close()
    return {
        "success": bool(info.get("is_success", False)),
        "collision": bool(info.get("collision", False)),
        "steps": steps,
        "return": round(total, 2),
        "world_seed": int(world_seed),
        "frames": rec.captures,
    }
