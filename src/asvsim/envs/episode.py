"""Episode plan of the port-navigation task: worlds, waypoints, traffic, vessel variants, actions.

Pure functions shared by the single environment (`PortNavigationEnv`, over `asvsim.sim.Simulator`)
and the batched one (`PortNavigationVectorEnv`, stepping the dynamics directly), so that both
draw the same worlds, obstacles and randomisations from the same seeds.

Random draws per episode, from the environment's `numpy.random.Generator` in this order:
1. every `world.regen_every` episodes (and on the first): the PCG world seed (an integer below
   `TRAIN_SEED_LIMIT`, or the next entry of a fixed `world_seeds` list) and the number of sections;
2. the episode seed (traffic spawn, `Simulator.reset(seed=...)`);
3. with randomisation: mass scale, damping scale, current speed and direction, wind speed and
   direction (drawn from a Generator of the episode seed, after the traffic).

Held-out evaluation worlds use seeds at or above `EVAL_SEED_BASE`, which training never draws.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from asvsim.envs.config import PortNavConfig
from asvsim.vessels import get_vessel, list_vessels, register_vessel
from asvsim.world.pcg import PortChannel, PortParams, generate_port
from asvsim.world.traffic import TrafficConfig

#: training world seeds are drawn from [0, TRAIN_SEED_LIMIT).
TRAIN_SEED_LIMIT = 1_000_000_000
#: held-out evaluation world k uses seed EVAL_SEED_BASE + k.
EVAL_SEED_BASE = 2_000_000_000


def eval_world_seeds(n: int = 25) -> tuple[int, ...]:
    """The n held-out PCG world seeds used by `asvsim eval` (never drawn in training)."""
    return tuple(EVAL_SEED_BASE + k for k in range(int(n)))


@dataclass(frozen=True)
class WorldPlan:
    """One generated port and its waypoints (world NED, m)."""

    seed: int
    port: PortChannel
    waypoints_n: np.ndarray  # (W, 2): goal(1) .. goal(W) centre points
    start_pose_n: np.ndarray  # (3,) x, y, psi


@dataclass(frozen=True)
class EpisodePlan:
    """What one episode needs besides the world (all drawn by `draw_episode`)."""

    world_seed: int
    segments: int
    episode_seed: int
    mass_scale: float = 1.0
    damping_scale: float = 1.0
    current_speed_mps: float = 0.0
    current_dir_rad: float = 0.0
    wind_speed_mps: float = 0.0
    wind_dir_rad: float = 0.0


def draw_episode(
    rng: np.random.Generator,
    cfg: PortNavConfig,
    episode_index: int,
    previous: EpisodePlan | None,
    world_seeds: tuple[int, ...] | None = None,
) -> EpisodePlan:
    """The plan of episode `episode_index` (0-based since the last seeded reset)."""
    w = cfg.world
    if previous is None or episode_index % w.regen_every == 0:
        if world_seeds:
            world_seed = int(world_seeds[(episode_index // w.regen_every) % len(world_seeds)])
        else:
            world_seed = int(rng.integers(0, TRAIN_SEED_LIMIT))
        segments = int(rng.integers(w.segments[0], w.segments[1] + 1))
    else:
        world_seed, segments = previous.world_seed, previous.segments
    episode_seed = int(rng.integers(0, 2**62))
    r = cfg.randomization
    if not r.enabled:
        return EpisodePlan(world_seed, segments, episode_seed)
    g = np.random.default_rng([episode_seed, 1])
    return EpisodePlan(
        world_seed, segments, episode_seed,
        mass_scale=float(g.uniform(*r.mass_scale)), damping_scale=float(g.uniform(*r.damping_scale)),
        current_speed_mps=float(g.uniform(*r.current_speed_mps)), current_dir_rad=float(g.uniform(-math.pi, math.pi)),
        wind_speed_mps=float(g.uniform(*r.wind_speed_mps)), wind_dir_rad=float(g.uniform(-math.pi, math.pi)),
    )  # fmt: skip


@lru_cache(maxsize=64)
def _port(seed: int, segments: int, length: tuple, angle: tuple, width: tuple) -> PortChannel:
    return generate_port(PortParams(segments=segments, seed=seed, length_m=length, angle_deg=angle, width_m=width))


def make_world(cfg: PortNavConfig, world_seed: int, segments: int) -> WorldPlan:
    """The PCG port of a seed (cached: ports are immutable values)."""
    w = cfg.world
    port = _port(int(world_seed), int(segments), w.length_m, w.angle_deg, w.width_m)
    wps = np.array([g.centre_n for g in port.goals()])
    return WorldPlan(int(world_seed), port, wps, port.start_pose_n.copy())


def traffic_config(cfg: PortNavConfig) -> TrafficConfig:
    """The buoys and moving vessels spawned along the channel each episode."""
    w = cfg.world
    return TrafficConfig(static=w.static_obstacles, dynamic=w.dynamic_obstacles, speed_mps=w.traffic_speed_mps)


def traffic_path(world: WorldPlan) -> np.ndarray:
    """(W + 1, 2) path the obstacles are spawned along: start point then the waypoints."""
    return np.vstack([world.start_pose_n[None, :2], world.waypoints_n])


def vessel_type(cfg: PortNavConfig, plan: EpisodePlan | None = None) -> str:
    """Registry name of the vessel the episode uses (registering a variant when needed).

    Reverse and bow actions need reversible thrusters: the MilliAmpere's azimuth units turn
    through 360 deg, so a variant with `min_thrust_n = -max_thrust_n` models thrust astern (and a
    sideways bow thrust to either side at a fixed angle of 90 deg). Randomised mass/damping give
    a variant named after the rounded scales (at most a few hundred distinct ones).
    """
    base = get_vessel(cfg.vessel)
    params = base
    suffix = ""
    if cfg.uses_bow or cfg.uses_reverse:
        params = dataclasses.replace(
            params,
            thrusters=tuple(dataclasses.replace(t, min_thrust_n=-t.max_thrust_n) for t in params.thrusters),
        )
        suffix += "rev"
    if plan is not None and (plan.mass_scale != 1.0 or plan.damping_scale != 1.0):
        ms, ds = round(plan.mass_scale, 3), round(plan.damping_scale, 3)
        params = dataclasses.replace(
            params,
            mass_matrix=np.asarray(params.mass_matrix, float) * ms,
            damping={k: v * ds for k, v in params.damping.items()},
        )
        suffix += f"m{int(round(ms * 1000))}d{int(round(ds * 1000))}"
    if not suffix:
        return base.name
    name = f"{base.name}{suffix}".lower().replace("_", "")
    if name not in list_vessels():
        register_vessel(dataclasses.replace(params, name=name))
    return name


def action_bounds(cfg: PortNavConfig) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of the action Box: [rear thrust, rear angle] (+ [bow thrust] for bow kinds)."""
    lo = [-cfg.thrust_max if cfg.uses_reverse else 0.0, cfg.angle_range[0]]
    hi = [cfg.thrust_max, cfg.angle_range[1]]
    if cfg.uses_bow:
        lo.append(-cfg.bow_max)
        hi.append(cfg.bow_max)
    return np.array(lo, np.float32), np.array(hi, np.float32)


def action_to_controls(cfg: PortNavConfig, action: np.ndarray, n_thrusters: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Normalised (thrust (N, K), angle (N, K)) commands of actions (N, A), clipped to the Box.

    Thruster 0 is the rear unit, thruster 1 the bow unit: off and straight in the paper's action
    space, at a fixed 90 deg (angle 0.75) with signed thrust in the bow kinds.
    """
    lo, hi = action_bounds(cfg)
    a = np.clip(np.asarray(action, dtype=float).reshape(-1, len(lo)), lo, hi)
    n = len(a)
    thrust = np.zeros((n, n_thrusters))
    angle = np.full((n, n_thrusters), 0.5)
    thrust[:, 0] = a[:, 0]
    angle[:, 0] = a[:, 1]
    if cfg.uses_bow and n_thrusters > 1:
        thrust[:, 1] = a[:, 2]
        angle[:, 1] = 0.75
    return thrust, angle
