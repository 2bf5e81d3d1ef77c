"""`PortNavigationVectorEnv`: N port-navigation environments stepped as one batch of the world core.

Gymnasium `VectorEnv` API (`asvsim/PortNavigation-v0` via `gymnasium.make_vec(...,
vectorization_mode="vector_entry_point")`), same-step autoreset: when an episode ends, `step`
returns the first observation of the next one, and `info["final_obs"]` / `info["final_info"]`
(with `info["_final_obs"]` masks) hold the last observation and info of the finished one.

It runs the same world core as `PortNavigationEnv` (`asvsim.sim.core.WorldCore`, there with one
world inside `Simulator`, here with N): the core integrates the vessels (grouped by vessel variant
under domain randomisation), moves the traffic, tests contacts and applies the "stop" response.
This module only adds the episode plans (`asvsim.envs.episode`), the 2.5-D prism LiDAR
(`asvsim.sensors.lidar.prism`, the planar reduction of the Embree LiDAR the single env uses) and
the shared observation and reward functions (`asvsim.envs.observation` / `.reward`).

Sub-environment i is seeded with `seed + i` (as Gymnasium's SyncVectorEnv), so for the same seeds
it runs the same episodes as N `PortNavigationEnv`s; `tests/envs` checks that they agree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from asvsim.dynamics import VesselDynamics
from asvsim.envs.config import PortNavConfig, config_for
from asvsim.envs.episode import (
    EpisodePlan,
    WorldPlan,
    action_to_controls,
    draw_episode,
    make_world,
    traffic_config,
    traffic_path,
    vessel_type,
)
from asvsim.envs.observation import pool_sectors, port_observation, waypoint_triplet
from asvsim.envs.port_navigation import EGO, lidar_cfg, spaces_for
from asvsim.envs.reward import TERM_NAMES, advance_waypoints, reward_terms, total
from asvsim.sensors.lidar.pattern import ray_angles_rad
from asvsim.sensors.lidar.prism import PrismLidar
from asvsim.sim.core import VesselSlot, WorldCore, WorldStatic
from asvsim.vessels import get_vessel
from asvsim.world.scene import SemanticClass, hull_footprint
from asvsim.world.traffic import spawn_traffic

_PAD = 12  # traffic outline points (buoys: 12-gon; hulls padded with their last point)


@dataclass(eq=False)
class _StaticWorld:
    """Per-port geometry the batch needs (built once per world seed)."""

    world: WorldPlan
    core: WorldStatic
    p_in: np.ndarray  # water-outline edges (enter the quay), (E1, 2)
    q_in: np.ndarray
    p_out: np.ndarray  # quay outer edges (leave it), (E2, 2)
    q_out: np.ndarray
    z_top: float
    z_bottom: float


def _ring_edges(ring: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r = np.asarray(ring, float)
    return r, np.roll(r, -1, axis=0)


def _static_world(world: WorldPlan) -> _StaticWorld:
    scene = world.port.scene
    quay = next(o for o in scene.objects if o.semantic == SemanticClass.QUAY_WALL)
    p_in, q_in = _ring_edges(quay.holes_n[0])
    p_out, q_out = _ring_edges(quay.footprint_n)
    return _StaticWorld(world, WorldStatic.of(scene), p_in, q_in, p_out, q_out, float(quay.z_top),
                        float(quay.z_bottom))  # fmt: skip


class PortNavigationVectorEnv(VectorEnv):
    """N port-navigation environments as one batch (see the module docstring).

    Args:
        num_envs: number of environments N.
        config: task configuration (default: the paper's).
        world_seeds: fixed PCG world seeds shared by every environment, or one tuple per
            environment (evaluation); None = random training worlds.
        variant: named configuration when `config` is None (see `asvsim.envs.config.VARIANTS`).
    """

    single_observation_space: gym.spaces.Box
    single_action_space: gym.spaces.Box

    metadata: dict[str, Any] = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self,
        num_envs: int = 16,
        config: PortNavConfig | None = None,
        world_seeds: Sequence[int] | Sequence[Sequence[int]] | None = None,
        render_mode: str | None = None,
        variant: str = "paper",
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs: must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError(f"render_mode: only None is supported, got {render_mode!r}")
        self.cfg = config_for(variant, config)
        cfg = self.cfg
        if (cfg.uses_bow or cfg.uses_reverse) and cfg.mode == "asvsim":
            raise ValueError("action: bow and reverse thrust need mode='paper' (the original has no reverse)")
        self.num_envs = num_envs
        self.render_mode = None
        self.single_observation_space, self.single_action_space = spaces_for(cfg)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.world_seeds = self._per_env_seeds(world_seeds)
        lc = lidar_cfg(cfg)
        az, el = ray_angles_rad(lc)
        self._ray_azimuth = az
        self._scan_azimuth = az[:: lc.channels]  # one per measurement (scan order is azimuth-major)
        self._lidar = PrismLidar.from_cfg(lc)
        self._z0 = float(cfg.lidar.mount_z_m)
        self._n_traffic = cfg.world.static_obstacles + cfg.world.dynamic_obstacles
        self._worlds: dict[tuple[int, int], _StaticWorld] = {}
        self._slots: dict[str, VesselSlot] = {}
        self._rngs = [seeding.np_random(None)[0] for _ in range(num_envs)]
        self._plans: list[EpisodePlan | None] = [None] * num_envs
        self._episode = np.zeros(num_envs, np.int64)
        self._static: list[_StaticWorld | None] = [None] * num_envs
        base = get_vessel(vessel_type(cfg))
        self._K = base.n_thrusters
        self._L, self._B = base.length_m, base.beam_m
        self._air = max(1.5, 0.2 * base.length_m)
        self._core = WorldCore(num_envs, [EGO], physics_dt=cfg.physics_dt_s, mode=cfg.mode, collision_response="stop")
        A = self.single_action_space.shape[0]
        n = num_envs
        self._steps = np.zeros(n, np.int64)
        self._index = np.zeros(n, np.int64)
        self._d_prev = np.zeros(n)
        self._prev_action = np.zeros((n, A))
        self._wmax = cfg.world.segments[1]
        self._wps = np.zeros((n, self._wmax, 2))
        self._counts = np.ones(n, np.int64)
        self._start = np.zeros((n, 2))
        T = self._n_traffic
        self._tr_outline = np.zeros((n, T, _PAD, 2))
        self._tr_ztop = np.zeros((n, T))
        self._tr_zbot = np.zeros((n, T))
        self._edges: dict[str, np.ndarray] | None = None  # static LiDAR edges of the current worlds
        self._buf = (np.empty(0), np.empty(0))  # LiDAR crossing buffers, reused every step
        self._has_reset = False

    def _per_env_seeds(self, world_seeds: Any) -> list[tuple[int, ...] | None]:
        if world_seeds is None:
            return [None] * self.num_envs
        seq = list(world_seeds)
        if seq and all(isinstance(s, (int, np.integer)) for s in seq):
            return [tuple(int(s) for s in seq)] * self.num_envs
        if len(seq) != self.num_envs:
            raise ValueError(f"world_seeds: need one tuple per environment ({self.num_envs}), got {len(seq)}")
        return [tuple(int(v) for v in s) if s else None for s in seq]

    # ------------------------------------------------------------------ episode set-up
    def _slot(self, vtype: str) -> VesselSlot:
        slot = self._slots.get(vtype)
        if slot is None:
            dyn = VesselDynamics(get_vessel(vtype), mode=self.cfg.mode)
            slot = self._slots[vtype] = VesselSlot(EGO, dyn, self._air)
        return slot

    def _reset_env(self, i: int) -> None:
        cfg = self.cfg
        plan = draw_episode(self._rngs[i], cfg, int(self._episode[i]), self._plans[i], self.world_seeds[i])
        self._episode[i] += 1
        self._plans[i] = plan
        key = (plan.world_seed, plan.segments)
        sw = self._worlds.get(key)
        if sw is None:
            if len(self._worlds) > 4 * self.num_envs:
                self._worlds.clear()
            sw = self._worlds[key] = _static_world(make_world(cfg, plan.world_seed, plan.segments))
        if self._static[i] is not sw:
            self._edges = None
        self._static[i] = sw
        world = sw.world
        core = self._core
        core.set_world(i, sw.core)
        core.set_vessel(i, 0, self._slot(vessel_type(cfg, plan)))
        core.reset_world(i, world.start_pose_n[None])
        # Traffic exactly as Simulator.reset(seed=episode_seed) spawns it.
        rng = np.random.default_rng(plan.episode_seed)
        keep = [hull_footprint(self._L, self._B, core.x[i, 0:3])]
        objs = tuple(spawn_traffic(world.port.scene, traffic_path(world), traffic_config(cfg), rng, keep))
        core.set_traffic(i, objs)
        for k, o in enumerate(objs):
            outline = o.footprint_at(o.t0_s) if o.is_buoy else hull_footprint(o.length_m, o.beam_m, np.zeros(3))
            if o.is_buoy:
                outline = outline - o.eta0_n[:2]
            pad = np.vstack([outline, np.repeat(outline[-1:], _PAD - len(outline), axis=0)])
            self._tr_outline[i, k] = pad
            self._tr_ztop[i, k] = -o.height_m
            self._tr_zbot[i, k] = o.draft_m
        dist = (
            (plan.current_speed_mps, plan.current_dir_rad, plan.wind_speed_mps, plan.wind_dir_rad, 0.0, 0.0)
            if cfg.randomization.enabled
            else (0.0,) * 6
        )
        core.set_disturbances(i, dist)
        self._steps[i] = 0
        w = len(world.waypoints_n)
        self._counts[i] = w
        self._wps[i] = world.waypoints_n[-1]
        self._wps[i, :w] = world.waypoints_n
        self._start[i] = world.start_pose_n[:2]
        self._index[i] = 0
        self._d_prev[i] = float(np.hypot(*(world.waypoints_n[0] - world.start_pose_n[:2])))
        self._prev_action[i] = 0.0

    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """Reset every environment; `seed` (int: sub-env i gets seed + i, or one per env)."""
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, (int, np.integer)) else list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: need {self.num_envs} seeds, got {len(seeds)}")
            self._rngs = [seeding.np_random(int(s))[0] for s in seeds]
            self._episode[:] = 0
            self._plans = [None] * self.num_envs
        for i in range(self.num_envs):
            self._reset_env(i)
        self._has_reset = True
        return self._observe(np.arange(self.num_envs)), self._reset_info(np.arange(self.num_envs))

    def _reset_info(self, rows: np.ndarray) -> dict:
        ws = np.zeros(self.num_envs, np.int64)
        mask = np.zeros(self.num_envs, bool)
        for i in rows:
            plan = self._plans[i]
            assert plan is not None  # every row in `rows` has been reset
            ws[i] = plan.world_seed
            mask[i] = True
        return {"world_seed": ws, "_world_seed": mask}

    # ------------------------------------------------------------------ observation
    def _static_edges(self, rows: np.ndarray) -> dict[str, np.ndarray]:
        """Quay edges of the worlds of `rows` (all envs: cached until a world changes).

        Slot 0 is the water outline (a ray enters the quay there), slot T + 1 the quay's outer
        edge (it leaves it there); the traffic takes slots 1..T.
        """
        full = len(rows) == self.num_envs
        if full and self._edges is not None:
            return self._edges
        T = self._n_traffic
        ps, qs, envs, slots = [], [], [], []
        worlds = [self._static[i] for i in rows]
        for j, sw in enumerate(worlds):
            assert sw is not None  # every row in `rows` has a world
            for p, q, slot in ((sw.p_in, sw.q_in, 0), (sw.p_out, sw.q_out, T + 1)):
                ps.append(p)
                qs.append(q)
                envs.append(np.full(len(p), j, np.int64))
                slots.append(np.full(len(p), slot, np.int64))
        out = {
            "p": np.concatenate(ps), "q": np.concatenate(qs), "env": np.concatenate(envs),
            "slot": np.concatenate(slots), "z_top": np.array([sw.z_top for sw in worlds if sw is not None]),
            "z_bottom": np.array([sw.z_bottom for sw in worlds if sw is not None]),
        }  # fmt: skip
        if full:
            self._edges = out
        return out

    def _lidar_sectors(self, rows: np.ndarray) -> np.ndarray:
        n = len(rows)
        eta = self._core.x[rows, 0:3]
        origin = eta[:, 0:2]
        psi = eta[:, 2]
        st = self._static_edges(rows)
        T = self._n_traffic
        p, q, env, slot = st["p"], st["q"], st["env"], st["slot"]
        z_top = np.empty((n, T + 1))
        z_bot = np.empty((n, T + 1))
        z_top[:, 0], z_bot[:, 0] = st["z_top"], st["z_bottom"]
        if T:
            t = self._core.steps[rows] * self.cfg.physics_dt_s
            tp = self._core.traffic_poses(rows, t)[:, :T]
            ol = self._tr_outline[rows]
            c, s = np.cos(tp[..., 2])[..., None], np.sin(tp[..., 2])[..., None]
            pts = np.empty((n, T, _PAD, 2))
            pts[..., 0] = tp[..., 0:1] + c * ol[..., 0] - s * ol[..., 1]
            pts[..., 1] = tp[..., 1:2] + s * ol[..., 0] + c * ol[..., 1]
            p = np.concatenate([p, pts.reshape(-1, 2)])
            q = np.concatenate([q, np.roll(pts, -1, axis=2).reshape(-1, 2)])
            env = np.concatenate([env, np.repeat(np.arange(n), T * _PAD)])
            slot = np.concatenate([slot, np.tile(np.repeat(np.arange(1, T + 1), _PAD), n)])
            z_top[:, 1:], z_bot[:, 1:] = self._tr_ztop[rows], self._tr_zbot[rows]
        size = n * (T + 2) * self._lidar.unique
        if self._buf[0].size < size:
            self._buf = (np.empty(size), np.empty(size))
        t_min, t_max = self._lidar.crossings(origin, psi, p, q, env, slot, T + 2, out=self._buf)
        assert t_max is not None
        # quay: enter at the nearest water-outline crossing, leave at the nearest outer-edge one;
        # traffic: its nearest and farthest crossings
        t_max[:, 0] = t_min[:, T + 1]
        ranges = self._lidar.planar_min_ranges(t_min[:, : T + 1], t_max[:, : T + 1], z_top, z_bot, self._z0)
        return pool_sectors(ranges, self._scan_azimuth, self.cfg.lidar.sectors, self.cfg.lidar.range_m)

    def _observe(self, rows: np.ndarray) -> np.ndarray:
        prev, cur, nxt = waypoint_triplet(self._wps[rows], self._counts[rows], self._index[rows], self._start[rows])
        x = self._core.x[rows]
        return port_observation(
            x[:, 0:3], x[:, 3:6], self._core.nu_dot(rows), prev, cur, nxt, self._prev_action[rows],
            self._lidar_sectors(rows),
        )  # fmt: skip

    # ------------------------------------------------------------------ step
    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Step all environments; finished ones are reset in the same call (see module docstring)."""
        if not self._has_reset:
            raise RuntimeError("call reset() before step()")
        cfg = self.cfg
        n = self.num_envs
        a = np.asarray(actions, dtype=np.float32).reshape(n, -1)
        A = self.single_action_space.shape[0]
        if a.shape[1] != A or not np.all(np.isfinite(a)):
            raise ValueError(f"actions: must be ({n}, {A}) finite numbers, got shape {np.shape(actions)}")
        thrust, angle = action_to_controls(cfg, a, self._K)
        core = self._core
        core.thrust[:, : self._K] = thrust
        core.angle[:, : self._K] = angle
        core.hit[:] = False
        core.step(cfg.substeps)
        collided = core.hit.copy()
        self._steps += 1
        d_now, self._index, d_prev_next, goal = advance_waypoints(
            core.x[:, 0:2], self._wps, self._counts, self._index, self._d_prev, cfg.waypoint_radius_m
        )
        terms = reward_terms(cfg, self._d_prev, d_now, goal, collided)
        self._d_prev = d_prev_next
        self._prev_action = np.clip(a.astype(float), self.single_action_space.low, self.single_action_space.high)
        reward = total(terms)
        terminated = goal | collided
        truncated = (self._steps >= cfg.max_steps) & ~terminated
        rows = np.arange(n)
        obs = self._observe(rows)
        info: dict[str, Any] = {f"reward/{k}": terms[k] for k in TERM_NAMES}
        info.update(
            is_success=goal.copy(), collision=collided.copy(), waypoint=self._index.copy(), steps=self._steps.copy(),
            world_seed=np.array([_plan(p).world_seed for p in self._plans], np.int64),
        )  # fmt: skip
        done = terminated | truncated
        if np.any(done):
            final_obs = np.empty(n, dtype=object)
            final_info = np.empty(n, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = obs[i].copy()
                final_info[i] = {k: (v[i].item() if hasattr(v[i], "item") else v[i]) for k, v in info.items()}
            dn = np.flatnonzero(done)
            for i in dn:
                self._reset_env(int(i))
            obs[dn] = self._observe(dn)
            info["final_obs"] = final_obs
            info["_final_obs"] = done.copy()
            info["final_info"] = final_info
            info["_final_info"] = done.copy()
        return obs, reward.astype(np.float64), terminated, truncated, info

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""

    # ------------------------------------------------------------------ inspection
    def state(self, i: int) -> dict[str, Any]:
        """Pose, velocity, waypoint index and plan of environment i (for tests and tools)."""
        return {
            "eta_n": self._core.x[i, 0:3].copy(), "nu_b": self._core.x[i, 3:6].copy(), "waypoint": int(self._index[i]),
            "plan": self._plans[i], "traffic": self._core.traffic[i], "time_s": self._core.time_s(i),
        }  # fmt: skip


def make_vector_env(num_envs: int = 16, config: PortNavConfig | None = None, **kwargs: Any) -> gym.vector.VectorEnv:
    """Factory used as the `vector_entry_point` of the registered ids."""
    return PortNavigationVectorEnv(num_envs=num_envs, config=config, **kwargs)


def _plan(plan: EpisodePlan | None) -> EpisodePlan:
    """The episode plan of a sub-environment that has been reset."""
    if plan is None:
        raise RuntimeError("call reset() before step()")
    return plan

