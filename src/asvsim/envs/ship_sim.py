"""`asvsim/ShipSim-v0`: the original repository's `ship-sim-v0` environment, for comparison.

A port of `PythonClient/Vessel/envs/Shipsim_gym.py` (reference `asvsim-rpc-api.md` section 4.1)
onto `asvsim.sim.Simulator`: the MilliAmpere in the `lake` scenario, starting at the origin
heading north, must reach the goal (-60, -10) m (world NED, relative to the start).

Action: `Box([0, 0.4], [1, 0.6])` float32 = [thrust, rudder], sent to every thruster (the
original's `VesselControls(thrust, angle)` broadcast); one step lasts 1 s of simulated time.

Observation: `Box(57,)` float32:

=======  ==================  =======  ===================================================
index    name                unit     meaning
=======  ==================  =======  ===================================================
0, 1     dx, dy              m        goal minus position, world NED
2, 3     prev_dx, prev_dy    m        dx, dy of the previous step (kept across resets, as
                                      the original)
4        heading             rad      pi - psi, in [0, 2 pi) (the original's quaternion formula)
5, 6     vx, vy              m/s      world-frame velocity
7, 8     ax, ay              m/s^2    world-frame acceleration
9        alpha_z             rad/s^2  yaw acceleration
10, 11   prev_thrust,        --       the previous action (cleared on reset)
         prev_rudder
12..56   lidar_0..lidar_44   m        planar ranges of a 1-channel, 450-step LiDAR (3.2 m up,
                                      -2 deg, 100 m) min-pooled over 10 consecutive rays (8 deg);
                                      misses and own-hull points count as 0, as the original
=======  ==================  =======  ===================================================

Reward (as the original, constants alpha = beta = 0.01): with
`d = |(dx, dy)| + |heading - atan2(dy, dx)| / 10`, `r = -alpha d - beta |heading - atan2(dy, dx)| / 10`;
+500 when d < 10 (terminated, success), -500 on a collision (terminated), -500 at step 200.
Difference by design: the time limit sets `truncated` (the original reports it as done and never
truncates) and no wall-clock sleep pads the steps.

Version history:
    v0: first version.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from asvsim.sensors.frames import BodyPose, SensorMount
from asvsim.sensors.lidar.config import LidarCfg
from asvsim.sensors.lidar.sensor import Lidar
from asvsim.sim import Simulator
from asvsim.sim.scenario import VesselSpec

GOAL_N = (-60.0, -10.0)
ALPHA = 0.01
BETA = 0.01
MAX_STEPS = 200
VESSEL = "Drone1"


def shipsim_lidar_cfg() -> LidarCfg:
    """The RL settings' `lidar1`: 1 channel, 450 measurements, Z -3.2 m, -2 deg, 100 m."""
    return LidarCfg(
        name="lidar1", channels=1, measurements_per_cycle=450, range_m=100.0, rotations_per_s=1.0,
        horizontal_fov_start_rad=-math.pi, horizontal_fov_end_rad=math.pi,
        vertical_fov_upper_rad=math.radians(-2.0), vertical_fov_lower_rad=math.radians(-3.0),
        mount=SensorMount(p_bs_b=(0.0, 0.0, -3.2)),
    )  # fmt: skip


def shipsim_reward(dx: float, dy: float, heading: float) -> tuple[float, float]:
    """(reward, d) of the original's step reward before the terminal cases."""
    heading_term = abs(heading - math.atan2(dy, dx)) / 10.0
    d = math.hypot(dx, dy) + heading_term
    return -ALPHA * d - BETA * heading_term, d


class ShipSimEnv(gym.Env):
    """The original `ship-sim-v0` task over a `Simulator` (see the module docstring)."""

    observation_space: gym.spaces.Box
    action_space: gym.spaces.Box

    metadata: dict[str, Any] = {"render_modes": [], "render_fps": 1}

    def __init__(self, scenario: str = "lake", render_mode: str | None = None) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode: only None is supported, got {render_mode!r}")
        self.render_mode = render_mode
        self.action_space = gym.spaces.Box(np.array([0.0, 0.4], np.float32), np.array([1.0, 0.6], np.float32))
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, shape=(57,), dtype=np.float32)
        self.sim = Simulator.from_scenario(scenario, vessels=[VesselSpec(VESSEL, "milliampere", (0.0, 0.0, 0.0))])
        self._k = self.sim.vessel_params(VESSEL).n_thrusters
        self._steps_per_action = max(1, int(round(1.0 / self.sim.physics_dt)))
        self._lidar = Lidar(shipsim_lidar_cfg())
        self._prev_d = np.zeros(2)  # not cleared on reset (as the original)
        self._prev_action = np.zeros(2)
        self._t = 0

    def _lidar_obs(self) -> np.ndarray:
        sim = self.sim
        st = sim.vessel_state(VESSEL)
        data = self._lidar.measure(
            self._lidar.casters.for_sim(sim), BodyPose.from_eta(st.eta_n[None]), sim.all_objects(), time_s=sim.time_s
        )
        planar = np.hypot(data.points_s[0, :, 0], data.points_s[0, :, 1])
        own = np.array([data.object_names[k] == VESSEL if k >= 0 else False for k in data.object_index[0]])
        planar = np.where(np.isfinite(data.ranges_m[0]) & ~own, planar, 0.0)
        return planar.reshape(45, 10).min(axis=1)

    def _observe(self) -> tuple[np.ndarray, float, float, float]:
        st = self.sim.vessel_state(VESSEL)
        dx = GOAL_N[0] - st.eta_n[0]
        dy = GOAL_N[1] - st.eta_n[1]
        heading = math.pi - st.eta_n[2]
        obs = np.concatenate([
            [dx, dy, self._prev_d[0], self._prev_d[1], heading, st.velocity_n[0], st.velocity_n[1],
             st.acceleration_n[0], st.acceleration_n[1], st.nu_dot_b[2]],
            self._prev_action, self._lidar_obs(),
        ]).astype(np.float32)  # fmt: skip
        self._prev_d = np.array([dx, dy])
        return obs, dx, dy, heading

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """Back to the start (controls 0 / 0.5), previous action cleared."""
        super().reset(seed=seed)
        self.sim.reset(seed=None if seed is None else int(seed))
        self.sim.set_controls(VESSEL, 0.0, 0.5)
        self._prev_action = np.zeros(2)
        self._t = 0
        obs, *_ = self._observe()
        return obs, {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
        """Apply [thrust, rudder] to every thruster for 1 s."""
        a = np.clip(np.asarray(action, dtype=float).reshape(-1), self.action_space.low, self.action_space.high)
        if a.shape != (2,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action: must be 2 finite numbers [thrust, rudder], got {action!r}")
        self._t += 1
        self.sim.set_controls(VESSEL, float(a[0]), float(a[1]))
        self.sim.step(self._steps_per_action)
        self._prev_action = a.copy()
        obs, dx, dy, heading = self._observe()
        reward, d = shipsim_reward(dx, dy, heading)
        collided = self.sim.collision_info(VESSEL, clear=True).has_collided
        info: dict[str, Any] = {
            "reward": reward,
            "thrust": float(a[0]),
            "rudder": float(a[1]),
            "dx": abs(dx),
            "dy": abs(dy),
        }
        terminated = truncated = False
        if d < 10.0:
            reward, terminated = 500.0, True
        elif collided:
            reward, terminated = -500.0, True
        elif self._t >= MAX_STEPS:
            reward, truncated = -500.0, True
        if terminated or truncated:
            info.update(success=d < 10.0, collision=bool(collided), is_success=d < 10.0)
        return obs, float(reward), terminated, truncated, info
