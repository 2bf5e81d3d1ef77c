"""The paper's channel-navigation experiment (section V-B1) as a closed loop: planner, radar, vessel.

``run_channel(config)`` sails the MilliAmpere from (0, 0) through the 11 waypoints of
:func:`asvsim.planning.channel.default_channel`, switching to the next waypoint within 10 m:

- **Vessel**: :class:`asvsim.dynamics.VesselDynamics` (RK4, ``dt_s`` steps) driven by the
  :class:`~asvsim.planning.control.SpeedYawRateController`, which tracks the planner's (v, omega).
- **Obstacle map**: ``obstacles="radar"`` measures the channel scene with the radar sensor
  (:class:`asvsim.sensors.radar.Radar`, clutter and noise off, one image per antenna revolution) and
  thresholds its north-up image into an :class:`~asvsim.planning.ObstacleMap` in the world frame, as the
  paper builds its obstacle map from the radar image. ``obstacles="geometry"`` uses the bank and
  moored-vessel outlines within ``radar_range_m`` instead.
- **Planner**: the vectorised DWA (``planner="dwa"``, linear or model prediction) or MPPI
  (``planner="mppi"``), replanning every ``plan_period_s``; the planning time is measured per call.
- **Collisions**: the hull footprint (``asvsim.world.scene.hull_footprint``) against the channel scene
  (``asvsim.world.collision.StaticCollider``); a collision is counted when a contact starts.

This loop steps the dynamics and the radar itself; it does not use ``asvsim.sim.Simulator``.
Errors are the Lekkas & Fossen cross-track and heading errors to the active leg
(:mod:`asvsim.planning.metrics`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from asvsim.dynamics import CALM, VesselDynamics
from asvsim.planning.channel import ChannelScenario, default_channel
from asvsim.planning.control import SpeedYawRateController
from asvsim.planning.dwa import DWAConfig, plan
from asvsim.planning.metrics import PathErrors, summarize, waypoint_errors
from asvsim.planning.model_prediction import ModelPredictor
from asvsim.planning.mppi import MPPIConfig, MPPIPlanner
from asvsim.planning.obstacle_map import ObstacleMap
from asvsim.vessels import get_vessel
from asvsim.world.collision import StaticCollider
from asvsim.world.scene import hull_footprint

__all__ = ["ChannelRunConfig", "ChannelRun", "run_channel", "radar_obstacle_map"]


@dataclass(frozen=True, kw_only=True)
class ChannelRunConfig:
    """Configuration of :func:`run_channel` (SI units).

    Attributes:
        planner: "dwa" or "mppi".
        prediction: DWA trajectory model, "linear" (the paper's) or "model" (vessel dynamics).
        obstacles: "radar" (obstacle map from the radar image) or "geometry" (outline points).
        dwa: DWA parameters (default: the paper's Table 4).
        mppi: MPPI parameters.
        vessel: registered vessel name (needs azimuth thrusters; default the MilliAmpere).
        physics_mode: "paper" or "asvsim" dynamics.
        dt_s: physics and low-level control step (s).
        plan_period_s: time between planner calls (s).
        max_time_s: give up after this much simulated time (s).
        radar_range_m: radar range (image half-width) and outline-point range (m).
        radar_image_px: radar image size G (G x G pixels over 2 radar_range_m).
        radar_height_m: antenna height above the water (m).
        radar_threshold: radar image value (0..1] that marks an obstacle cell.
        seed: seed of the run's random generator (MPPI sampling).
    """

    planner: Literal["dwa", "mppi"] = "dwa"
    prediction: Literal["linear", "model"] = "linear"
    obstacles: Literal["radar", "geometry"] = "radar"
    dwa: DWAConfig = field(default_factory=DWAConfig)
    mppi: MPPIConfig = field(default_factory=MPPIConfig)
    vessel: str = "milliampere"
    physics_mode: Literal["paper", "asvsim"] = "paper"
    dt_s: float = 0.1
    plan_period_s: float = 0.5
    max_time_s: float = 900.0
    radar_range_m: float = 150.0
    radar_image_px: int = 600
    radar_height_m: float = 3.0
    radar_threshold: float = 0.5
    seed: int = 0

    def __post_init__(self) -> None:
        problems = []
        choices = {
            "planner": ("dwa", "mppi"),
            "prediction": ("linear", "model"),
            "obstacles": ("radar", "geometry"),
            "physics_mode": ("paper", "asvsim"),
        }
        for name, allowed in choices.items():
            if getattr(self, name) not in allowed:
                problems.append(f"{name}: must be one of {', '.join(allowed)}, got {getattr(self, name)!r}")
        for name in ("dt_s", "plan_period_s", "max_time_s", "radar_range_m", "radar_height_m"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                problems.append(f"{name}: must be a finite number > 0, got {value!r}")
        if not (isinstance(self.radar_image_px, int) and self.radar_image_px >= 16):
            problems.append(f"radar_image_px: must be an integer >= 16, got {self.radar_image_px!r}")
        if not 0 < self.radar_threshold <= 1:
            problems.append(f"radar_threshold: must be in (0, 1], got {self.radar_threshold!r}")
        if problems:
            raise ValueError("invalid ChannelRunConfig: " + "; ".join(problems))


@dataclass
class ChannelRun:
    """What :func:`run_channel` records.

    Attributes:
        config: the run's configuration; scenario: the channel.
        time_s: (T,) sample times (s); eta_n: (T, 3) poses [x_n, y_e, psi]; nu_b: (T, 3) [u, v, r].
        active: (T,) index into ``scenario.path_n`` of the waypoint steered to (1..P-1).
        command: (T, 2) the (v, omega) setpoint held at each sample.
        switch_times_s: times (s) at which the next waypoint became active.
        plan_ms: wall time of every planner call (ms).
        collisions: number of contacts that started; collision_times_s: when.
        waypoints_reached: waypoints reached (of ``len(scenario.waypoints_n)``).
        errors: cross-track / heading errors to the active leg at every sample.
        snapshot: a mid-run radar image / obstacle map / plan, for the figures.
    """

    config: ChannelRunConfig
    scenario: ChannelScenario
    time_s: np.ndarray
    eta_n: np.ndarray
    nu_b: np.ndarray
    active: np.ndarray
    command: np.ndarray
    switch_times_s: list[float]
    plan_ms: list[float]
    collisions: int
    collision_times_s: list[float]
    waypoints_reached: int
    errors: PathErrors
    snapshot: dict[str, Any]

    def summary(self) -> dict[str, Any]:
        """The JSON summary of the issue, plus heading-error figures and run facts."""
        stats = summarize(self.errors)
        return {
            "collisions": int(self.collisions),
            "waypoints_reached": int(self.waypoints_reached),
            "max_cross_track_m": round(stats["max_cross_track_m"], 3),
            "rms_cross_track_m": round(stats["rms_cross_track_m"], 3),
            "median_plan_ms": round(float(np.median(self.plan_ms)), 3) if self.plan_ms else 0.0,
            "waypoints": len(self.scenario.waypoints_n),
            "max_heading_error_deg": round(stats["max_heading_error_deg"], 2),
            "rms_heading_error_deg": round(stats["rms_heading_error_deg"], 2),
            "p90_plan_ms": round(float(np.percentile(self.plan_ms, 90)), 3) if self.plan_ms else 0.0,
            "plans": len(self.plan_ms),
            "sim_time_s": round(float(self.time_s[-1]), 2) if len(self.time_s) else 0.0,
            "planner": self.config.planner,
            "prediction": self.config.prediction if self.config.planner == "dwa" else "model",
            "obstacles": self.config.obstacles,
            "vessel": self.config.vessel,
        }


def radar_obstacle_map(
    image: np.ndarray, p_radar_n: np.ndarray, metres_per_pixel: float, threshold: float
) -> ObstacleMap:
    """A north-up radar image (G, G) (row 0 north, column 0 west, antenna at the centre) as an ObstacleMap.

    Pixel (row, col) is centred ``(G/2 - row - 0.5) * m`` north and ``(col + 0.5 - G/2) * m`` east of the
    antenna; flipping the rows puts axis 0 northward, so cell (0, 0) is at
    ``p_radar + (0.5 - G/2) * m`` in both axes.
    """
    img = np.asarray(image)
    g = img.shape[0]
    occupied = img[::-1, :] >= threshold
    offset = (0.5 - g / 2.0) * metres_per_pixel
    origin = np.asarray(p_radar_n, dtype=np.float64)[:2] + offset
    return ObstacleMap(occupied=occupied, origin_n=origin, resolution_m=metres_per_pixel)


class _ObstacleSource:
    """Makes the planner's obstacle map: from the radar sensor or from outline points."""

    def __init__(self, cfg: ChannelRunConfig, scenario: ChannelScenario, scene: Any) -> None:
        self.cfg = cfg
        self.scene = scene
        if cfg.obstacles == "radar":
            from asvsim.sensors.frames import BodyPose, SensorMount
            from asvsim.sensors.radar import Radar
            from asvsim.sensors.radar_cfg import ClutterCfg, RadarCfg
            from asvsim.sensors.raycast import SceneCaster

            self._pose = BodyPose
            radar_cfg = RadarCfg(
                range_m=cfg.radar_range_m,
                min_range_m=3.0,
                image_size_px=cfg.radar_image_px,
                clutter=ClutterCfg(sea_clutter=False, receiver_noise=False),
                mount=SensorMount(p_bs_b=(0.0, 0.0, -cfg.radar_height_m)),
            )
            self.radar = Radar(radar_cfg)
            self.caster = SceneCaster(scene.static_mesh())
            self.period_s = self.radar.update_period_s
        else:
            self.outline = scenario.boundary_points(0.5)
            self.period_s = 1.0

    def measure(self, eta_n: np.ndarray, t: float) -> tuple[ObstacleMap, np.ndarray | None]:
        """(obstacle map, radar image or None) at pose ``eta_n``."""
        cfg = self.cfg
        if cfg.obstacles == "radar":
            data = self.radar.measure(self.caster, self._pose.from_eta(eta_n[None]), self.scene.objects, time_s=t)
            image = data.image[0]
            om = radar_obstacle_map(image, data.p_radar_n[0], data.metres_per_pixel, cfg.radar_threshold)
            return om, image
        r = cfg.radar_range_m
        near = self.outline[np.hypot(self.outline[:, 0] - eta_n[0], self.outline[:, 1] - eta_n[1]) < r]
        bounds = (eta_n[0] - r, eta_n[0] + r, eta_n[1] - r, eta_n[1] + r)
        return ObstacleMap.from_points(near, 0.5, bounds_n=bounds), None


def run_channel(config: ChannelRunConfig | None = None, scenario: ChannelScenario | None = None) -> ChannelRun:
    """Run the channel experiment closed loop; see the module docstring."""
    cfg = config if config is not None else ChannelRunConfig()
    sc = scenario if scenario is not None else default_channel()
    params = get_vessel(cfg.vessel)
    dyn = VesselDynamics(params, mode=cfg.physics_mode)
    ctrl = SpeedYawRateController(dyn)
    scene = sc.to_scene()
    collider = StaticCollider(scene)
    source = _ObstacleSource(cfg, sc, scene)
    rng = np.random.default_rng(cfg.seed)
    predictor = ModelPredictor(dyn) if (cfg.planner == "dwa" and cfg.prediction == "model") else None
    mppi = MPPIPlanner(dyn, cfg.mppi, rng=rng) if cfg.planner == "mppi" else None

    path = sc.path_n
    waypoints = path[1:]
    x = dyn.initial_state(1, eta_n=[sc.start_n[0], sc.start_n[1], sc.start_heading_rad])
    goal_i = 0
    t = 0.0
    next_plan = 0.0
    next_map = 0.0
    om: ObstacleMap | None = None
    image = None
    command = (0.0, 0.0)
    rec_t, rec_eta, rec_nu, rec_active, rec_cmd = [], [], [], [], []
    switches: list[float] = []
    plan_ms: list[float] = []
    collision_times: list[float] = []
    in_contact = False
    snapshot: dict[str, Any] = {}
    n_steps = int(math.ceil(cfg.max_time_s / cfg.dt_s))
    for _ in range(n_steps + 1):
        eta = dyn.eta(x)[0].copy()
        nu = dyn.nu(x)[0].copy()
        while goal_i < len(waypoints) and math.hypot(*(waypoints[goal_i] - eta[:2])) < sc.switch_radius_m:
            goal_i += 1
            switches.append(t)
        if goal_i >= len(waypoints):
            break
        if t >= next_map - 1e-9:
            om, image = source.measure(eta, t)
            next_map += source.period_s
        if t >= next_plan - 1e-9:
            goal = waypoints[goal_i]
            t0 = time.perf_counter()
            if mppi is not None:
                res = mppi.plan(x, goal, om, path[goal_i], path[goal_i + 1] if goal_i + 1 < len(path) else None)
                command = (res.speed_mps, res.yaw_rate_rad_s)
            else:
                if predictor is not None:
                    predictor.bind(x)
                res = plan(eta, float(nu[0]), float(nu[2]), goal, om, cfg.dwa, predictor=predictor)
                command = (res.speed_mps, res.yaw_rate_rad_s)
            plan_ms.append(1e3 * (time.perf_counter() - t0))
            next_plan += cfg.plan_period_s
            if not snapshot and goal_i >= len(waypoints) // 2:
                snapshot = {"time_s": t, "eta_n": eta, "goal_n": goal, "image": image, "map": om, "plan": res}
        rec_t.append(t)
        rec_eta.append(eta)
        rec_nu.append(nu)
        rec_active.append(goal_i + 1)
        rec_cmd.append(command)
        thrust, angle = ctrl.command(x, command[0], command[1], cfg.dt_s)
        x = dyn.step(x, thrust, angle, CALM, dt=cfg.dt_s)
        t += cfg.dt_s
        hull = hull_footprint(params.length_m, params.beam_m, dyn.eta(x)[0])
        contact = collider.check(hull, 1.0, params.draft_m) is not None
        if contact and not in_contact:
            collision_times.append(t)
        in_contact = contact
    eta_arr = np.array(rec_eta).reshape(-1, 3)
    active = np.array(rec_active, dtype=np.int64)
    errors = waypoint_errors(eta_arr[:, :2], eta_arr[:, 2], path, active)
    return ChannelRun(
        config=cfg,
        scenario=sc,
        time_s=np.array(rec_t),
        eta_n=eta_arr,
        nu_b=np.array(rec_nu).reshape(-1, 3),
        active=active,
        command=np.array(rec_cmd).reshape(-1, 2),
        switch_times_s=switches,
        plan_ms=plan_ms,
        collisions=len(collision_times),
        collision_times_s=collision_times,
        waypoints_reached=goal_i,
        errors=errors,
        snapshot=snapshot,
    )
