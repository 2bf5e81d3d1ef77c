"""`asvsim/PortNavigation-v0`: the paper's RL task (Sec. V-B2, eqs. 17-19, Table 5) over `Simulator`.

The MilliAmpere steers through a procedurally generated port channel (`asvsim.world.pcg`; a new
port every 10 episodes) past the goals of its sections in order, with 4 static buoys and 2 moving
vessels spawned along the channel each episode. A thin adapter over `asvsim.sim.Simulator`: the
simulator steps the physics (RK4), the traffic and the collisions; the LiDAR is
`asvsim.sensors.lidar.Lidar` (Embree); observation and reward come from the pure functions of
`asvsim.envs.observation` and `asvsim.envs.reward`, shared with `PortNavigationVectorEnv`.

Action (paper space, `Box(2,)` float32, normalised controls of the rear azimuth thruster):

=====  ============  ============  ================================================
index  name          range         meaning
=====  ============  ============  ================================================
0      thrust        [0, 0.7]      rear thrust command s (1 = 500 N)
1      angle         [0.48, 0.52]  rear thruster angle a (0.5 straight; +-0.02 = +-7.2 deg)
=====  ============  ============  ================================================

Variants: `asvsim/PortNavigation-Bow-v0` adds index 2, a sideways bow thrust in [-0.5, 0.5]
(bow unit at 90 deg, + pushes the bow to starboard); `-Reverse-v0` lets the thrust run in
[-0.7, 0.7]; `-Extended-v0` has both; `-Randomized-v0` draws mass and damping (x0.8..1.2),
current (0..0.3 m/s) and wind (0..6 m/s) per episode.

Observation: `Box(54,)` float32 (56 with the bow), laid out in `asvsim.envs.observation`.

Reward (eqs. 18-19): (d_{t-1} - d_t) - 0.1 per step, +500 on reaching the final goal, -100 on a
collision; `info["reward/<term>"]` holds each term.

Episode end: `terminated` when the final goal is within 10 m (`info["is_success"]`) or the hull
touches a quay, buoy or vessel (`info["collision"]`); `truncated` after 800 decisions (200 s at
4 Hz). A waypoint counts as reached within 10 m.

Seeding: `reset(seed=s)` restarts the episode sequence; worlds, obstacles and randomisation are
drawn by `asvsim.envs.episode.draw_episode`, so the same seed gives the same episodes.

Version history:
    v0: first version (physics step 0.05 s RK4, LiDAR 1 m above the water line).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np

from asvsim.envs.config import PortNavConfig, config_for
from asvsim.envs.episode import (
    EpisodePlan,
    WorldPlan,
    action_bounds,
    action_to_controls,
    draw_episode,
    make_world,
    traffic_config,
    traffic_path,
    vessel_type,
)
from asvsim.envs.observation import obs_size, pool_sectors, port_observation, waypoint_triplet
from asvsim.envs.reward import TERM_NAMES, advance_waypoints, reward_terms, total
from asvsim.sensors.frames import BodyPose
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sensors.world_view import CasterCache
from asvsim.sim import Simulator
from asvsim.sim.scenario import VesselSpec

EGO = "ego"


def lidar_cfg(cfg: PortNavConfig) -> LidarCfg:
    """The task's LiDAR configuration (paper Table 5): `cfg.lidar.sensor`, one scan per decision."""
    return dataclasses.replace(cfg.lidar.sensor, rotations_per_s=cfg.control_hz)


def spaces_for(cfg: PortNavConfig) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """(observation_space, action_space) of one environment."""
    lo, hi = action_bounds(cfg)
    act = gym.spaces.Box(lo, hi, dtype=np.float32)
    n = obs_size(len(lo), cfg.lidar.sectors)
    obs = gym.spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)
    return obs, act


class PortNavigationEnv(gym.Env):
    """The port-navigation task over one `Simulator` (see the module docstring).

    Args:
        config: task configuration (default: the `variant`'s).
        world_seeds: fixed PCG world seeds to cycle through (evaluation); None = random worlds.
        render_mode: only None (headless).
        variant: named configuration ("paper", "bow", "reverse", "extended", "randomized").
    """

    observation_space: gym.spaces.Box
    action_space: gym.spaces.Box

    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 4}

    def __init__(
        self,
        config: PortNavConfig | None = None,
        world_seeds: tuple[int, ...] | None = None,
        render_mode: str | None = None,
        variant: str = "paper",
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode: only None is supported, got {render_mode!r}")
        self.cfg = config_for(variant, config)
        if (self.cfg.uses_bow or self.cfg.uses_reverse) and self.cfg.mode == "asvsim":
            raise ValueError("action: bow and reverse thrust need mode='paper' (the original has no reverse)")
        self.world_seeds = tuple(int(s) for s in world_seeds) if world_seeds else None
        self.render_mode = render_mode
        self.observation_space, self.action_space = spaces_for(self.cfg)
        self._lidar = Lidar(lidar_cfg(self.cfg), casters=CasterCache())
        self._sim: Simulator | None = None
        self._sim_key: tuple | None = None
        self._world: WorldPlan | None = None
        self._plan: EpisodePlan | None = None
        self._episode = 0
        self._steps = 0
        self._index = np.zeros(1, np.int64)
        self._d_prev = np.zeros(1)
        self._prev_action = np.zeros((1, self.action_space.shape[0]))

    # ------------------------------------------------------------------ helpers
    @property
    def simulator(self) -> Simulator:
        """The simulator of the current episode."""
        if self._sim is None:
            raise RuntimeError("call reset() first")
        return self._sim

    @property
    def world(self) -> WorldPlan:
        """The current port and its waypoints."""
        if self._world is None:
            raise RuntimeError("call reset() first")
        return self._world

    @property
    def plan(self) -> EpisodePlan:
        """The current episode's plan (seeds, randomisation)."""
        if self._plan is None:
            raise RuntimeError("call reset() first")
        return self._plan

    def _lidar_sectors(self) -> np.ndarray:
        sim = self.simulator
        st = sim.vessel_state(EGO)
        data = self._lidar.measure(
            self._lidar.casters.for_sim(sim), BodyPose.from_eta(st.eta_n[None, :]), sim.all_objects(), time_s=sim.time_s
        )
        planar = np.hypot(data.points_s[..., 0], data.points_s[..., 1])
        planar = np.where(np.isfinite(data.ranges_m), planar, np.inf)
        return pool_sectors(planar, data.azimuth_rad, self.cfg.lidar.sectors, self.cfg.lidar.range_m)

    def _observe(self) -> np.ndarray:
        sim = self.simulator
        st = sim.vessel_state(EGO)
        w = self.world
        prev, cur, nxt = waypoint_triplet(
            w.waypoints_n[None], np.array([len(w.waypoints_n)]), self._index, w.start_pose_n[None, :2]
        )
        return port_observation(
            st.eta_n[None], st.nu_b[None], st.nu_dot_b[None], prev, cur, nxt, self._prev_action, self._lidar_sectors()
        )[0]

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """Start an episode (a new port every `world.regen_every` episodes)."""
        super().reset(seed=seed)
        if seed is not None:
            self._episode = 0
            self._plan = None
        plan = draw_episode(self.np_random, self.cfg, self._episode, self._plan, self.world_seeds)
        self._episode += 1
        self._plan = plan
        world = make_world(self.cfg, plan.world_seed, plan.segments)
        vtype = vessel_type(self.cfg, plan)
        key = (plan.world_seed, plan.segments, vtype)
        if key != self._sim_key:
            x0, y0, psi0 = (float(v) for v in world.start_pose_n)
            start = (x0, y0, psi0)
            self._sim = Simulator(
                world.port.scene, [VesselSpec(EGO, vtype, start)], mode=self.cfg.mode,
                physics_dt=self.cfg.physics_dt_s, seed=plan.episode_seed, traffic=traffic_config(self.cfg),
                traffic_path_n=traffic_path(world), goal_n=world.waypoints_n[-1],
            )  # fmt: skip
            self._sim_key = key
        sim = self.simulator
        sim.reset(seed=plan.episode_seed)
        if self.cfg.randomization.enabled:
            sim.set_disturbances(
                current_speed_mps=plan.current_speed_mps, current_dir_rad=plan.current_dir_rad,
                wind_speed_mps=plan.wind_speed_mps, wind_dir_rad=plan.wind_dir_rad,
            )  # fmt: skip
        self._world = world
        self._steps = 0
        self._index = np.zeros(1, np.int64)
        self._d_prev = np.array([float(np.hypot(*(world.waypoints_n[0] - world.start_pose_n[:2])))])
        self._prev_action = np.zeros((1, self.action_space.shape[0]))
        info = {"world_seed": plan.world_seed, "episode_seed": plan.episode_seed, "waypoints": len(world.waypoints_n)}
        return self._observe(), info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Apply one action for 1 / control_hz seconds."""
        sim = self.simulator
        a = np.asarray(action, dtype=np.float32).reshape(1, -1)
        if a.shape[1] != self.action_space.shape[0] or not np.all(np.isfinite(a)):
            raise ValueError(f"action: must be {self.action_space.shape[0]} finite numbers, got {action!r}")
        thrust, angle = action_to_controls(self.cfg, a, sim.vessel_params(EGO).n_thrusters)
        sim.set_controls(EGO, thrust[0], angle[0])
        sim.step(self.cfg.substeps)
        self._steps += 1
        hit = sim.collision_info(EGO, clear=True)
        collided = np.array([hit.has_collided])
        w = self.world
        pos = sim.vessel_state(EGO).eta_n[None, :2]
        counts = np.array([len(w.waypoints_n)])
        d_now, self._index, d_prev_next, goal = advance_waypoints(
            pos, w.waypoints_n[None], counts, self._index, self._d_prev, self.cfg.waypoint_radius_m
        )
        terms = reward_terms(self.cfg, self._d_prev, d_now, goal, collided)
        self._d_prev = d_prev_next
        self._prev_action = np.clip(a.astype(float), self.action_space.low, self.action_space.high)
        terminated = bool(goal[0] or collided[0])
        truncated = bool(self._steps >= self.cfg.max_steps and not terminated)
        info: dict[str, Any] = {f"reward/{k}": float(terms[k][0]) for k in TERM_NAMES}
        info.update(
            is_success=bool(goal[0]), collision=bool(collided[0]), collision_object=hit.object_name,
            waypoint=int(self._index[0]), steps=self._steps, world_seed=self.plan.world_seed,
        )  # fmt: skip
        return self._observe(), float(total(terms)[0]), terminated, truncated, info
