"""The paper's channel-navigation experiment (section V-B1) as a closed loop: planner, radar, vessel.

``run_channel(config)`` sails the MilliAmpere from (0, 0) through the 11 waypoints of
:func:`asvsim.planning.channel.default_channel`, switching to the next waypoint within 10 m:

- **Simulator**: :class:`asvsim.sim.Simulator` on the channel scene
  (:meth:`ChannelScenario.to_scene`) with one vessel ``ego`` (physics step ``dt_s``); it integrates
  the dynamics, detects collisions (hull footprint against banks and moored vessels; a contact stops
  the vessel) and updates the attached radar once per antenna revolution.
- **Low-level control**: :class:`~asvsim.planning.control.SpeedYawRateController` turns the planner's
  (v, omega) into the normalised thruster commands sent with ``Simulator.set_controls`` every step.
- **Obstacle map**: ``obstacles="radar"`` thresholds the latest north-up radar image
  (:class:`asvsim.sensors.radar.Radar`, clutter and noise off) into an
  :class:`~asvsim.planning.ObstacleMap` in the world frame, as the paper builds its obstacle map from
  the radar image. ``obstacles="geometry"`` uses the bank and moored-vessel outlines within
  ``radar_range_m`` instead (rebuilt every second).
- **Planner**: the vectorised DWA (``planner="dwa"``, linear or model prediction) or MPPI
  (``planner="mppi"``), replanning every ``plan_period_s``; the planning time is measured per call.
- **Collisions**: counted when a contact reported by the Simulator starts.

Errors are the Lekkas & Fossen cross-track and heading errors to the active leg
(:mod:`asvsim.planning.metrics`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from asvsim.dynamics import VesselDynamics
from asvsim.planning.channel import ChannelScenario, default_channel
from asvsim.planning.control import SpeedYawRateController
from asvsim.planning.dwa import DWAConfig, DWAResult, plan
from asvsim.planning.metrics import PathErrors, summarize, waypoint_errors
from asvsim.planning.model_prediction import ModelPredictor
from asvsim.planning.mppi import MPPIConfig, MPPIPlanner, MPPIResult
from asvsim.planning.obstacle_map import ObstacleMap
from asvsim.planning.scene_route import SceneRoute
from asvsim.vessels import get_vessel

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
        plan_candidates: candidates (DWA) or rollouts (MPPI) evaluated by every call.
        collisions: number of contacts that started; collision_times_s: when.
        waypoints_reached: waypoints reached (of ``len(scenario.waypoints_n)``).
        errors: cross-track / heading errors to the active leg at every sample.
        snapshot: a mid-run radar image / obstacle map / plan, for the figures.
    """

    config: ChannelRunConfig
    scenario: ChannelScenario | SceneRoute
    time_s: np.ndarray
    eta_n: np.ndarray
    nu_b: np.ndarray
    active: np.ndarray
    command: np.ndarray
    switch_times_s: list[float]
    plan_ms: list[float]
    plan_candidates: list[int]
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
            "median_candidates": int(np.median(self.plan_candidates)) if self.plan_candidates else 0,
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


def _radar_cfg(cfg: ChannelRunConfig) -> Any:
    from asvsim.sensors.frames import SensorMount
    from asvsim.sensors.radar.config import ClutterCfg, RadarCfg

    return RadarCfg(
        name="radar",
        range_m=cfg.radar_range_m,
        min_range_m=3.0,
        image_size_px=cfg.radar_image_px,
        clutter=ClutterCfg(sea_clutter=False, receiver_noise=False),
        mount=SensorMount(p_bs_b=(0.0, 0.0, -cfg.radar_height_m)),
    )


def _outline_map(outline: np.ndarray, eta_n: np.ndarray, range_m: float) -> ObstacleMap:
    near = outline[np.hypot(outline[:, 0] - eta_n[0], outline[:, 1] - eta_n[1]) < range_m]
    bounds = (eta_n[0] - range_m, eta_n[0] + range_m, eta_n[1] - range_m, eta_n[1] + range_m)
    return ObstacleMap.from_points(near, 0.5, bounds_n=bounds)


#: Called after every physics step of `run_channel` with the simulator, the planner's chosen
#: trajectory (K, 2) world NED (x, y) metres (None before the first plan), the waypoints (W, 2) and
#: the latest plan's figures {"v_mps", "omega_radps": the chosen command, "cost"} (empty before it).
StepHook = Callable[[Any, "np.ndarray | None", np.ndarray, dict[str, float]], None]


def run_channel(
    config: ChannelRunConfig | None = None,
    scenario: ChannelScenario | SceneRoute | None = None,
    *,
    on_step: StepHook | None = None,
) -> ChannelRun:
    """Run the channel experiment closed loop in the :class:`asvsim.sim.Simulator`; see the module doc.

    `scenario`: the paper's channel (default) or a `SceneRoute` through any world (a scenario file,
    a chart world). `on_step` (for recordings) sees the simulator after every step; it must not change it.
    """
    from asvsim.sim import Simulator
    from asvsim.sim.scenario import VesselSpec

    cfg = config if config is not None else ChannelRunConfig()
    sc = scenario if scenario is not None else default_channel()
    name = "ego"
    start = (float(sc.start_n[0]), float(sc.start_n[1]), float(sc.start_heading_rad))
    sim = Simulator(
        sc.to_scene(),
        [VesselSpec(name, cfg.vessel, start)],
        mode=cfg.physics_mode,
        physics_dt=cfg.dt_s,
        seed=cfg.seed,
    )
    dyn = VesselDynamics(get_vessel(cfg.vessel), mode=cfg.physics_mode)
    ctrl = SpeedYawRateController(dyn)
    radar = None
    outline = None
    if cfg.obstacles == "radar":
        from asvsim.sensors.radar.sensor import Radar

        radar = Radar(_radar_cfg(cfg))
        sim.attach_sensor(name, radar)
    else:
        outline = sc.boundary_points(0.5)
    rng = np.random.default_rng(cfg.seed)
    predictor = ModelPredictor(dyn) if (cfg.planner == "dwa" and cfg.prediction == "model") else None
    mppi = MPPIPlanner(dyn, cfg.mppi, rng=rng) if cfg.planner == "mppi" else None

    path = sc.path_n
    waypoints = path[1:]
    goal_i = 0
    next_plan = 0.0
    next_map = 0.0
    map_time = -math.inf
    om: ObstacleMap | None = None
    image = None
    command = (0.0, 0.0)
    rec_t, rec_eta, rec_nu, rec_active, rec_cmd = [], [], [], [], []
    switches: list[float] = []
    plan_ms: list[float] = []
    plan_candidates: list[int] = []
    collision_times: list[float] = []
    in_contact = False
    plan_xy: np.ndarray | None = None
    planned: dict[str, float] = {}
    snapshot: dict[str, Any] = {}
    n_steps = int(math.ceil(cfg.max_time_s / cfg.dt_s))
    for _ in range(n_steps + 1):
        t = sim.time_s
        st = sim.vessel_state(name)
        eta = st.eta_n.copy()
        nu = st.nu_b.copy()
        x = dyn.initial_state(1, eta_n=eta, nu_b=nu, thrust=st.thrust, angle=st.angle)
        while goal_i < len(waypoints) and math.hypot(*(waypoints[goal_i] - eta[:2])) < sc.switch_radius_m:
            goal_i += 1
            switches.append(t)
        if goal_i >= len(waypoints):
            break
        if radar is not None:
            data = radar.data
            if data is not None and data.time_s != map_time:
                map_time = data.time_s
                image = data.image[0]
                om = radar_obstacle_map(image, data.p_radar_n[0], data.metres_per_pixel, cfg.radar_threshold)
        elif outline is not None and t >= next_map - 1e-9:
            om = _outline_map(outline, eta, cfg.radar_range_m)
            next_map += 1.0
        if t >= next_plan - 1e-9:
            goal = waypoints[goal_i]
            t0 = time.perf_counter()
            res: MPPIResult | DWAResult
            if mppi is not None:
                res = mppi.plan(x, goal, om, path[goal_i])
                n_candidates = cfg.mppi.n_samples
            else:
                if predictor is not None:
                    predictor.bind(x)
                res = plan(eta, float(nu[0]), float(nu[2]), goal, om, cfg.dwa, predictor=predictor)
                n_candidates = res.n_candidates
            command = (res.speed_mps, res.yaw_rate_rad_s)
            plan_xy = np.asarray(res.trajectory_n)[:, :2]
            planned = {"v_mps": float(res.speed_mps), "omega_radps": float(res.yaw_rate_rad_s), "cost": float(res.cost)}
            plan_ms.append(1e3 * (time.perf_counter() - t0))
            plan_candidates.append(n_candidates)
            next_plan += cfg.plan_period_s
            if not snapshot and goal_i >= len(waypoints) // 2 and om is not None:
                snapshot = {"time_s": t, "eta_n": eta, "goal_n": goal, "image": image, "map": om, "plan": res}
        rec_t.append(t)
        rec_eta.append(eta)
        rec_nu.append(nu)
        rec_active.append(goal_i + 1)
        rec_cmd.append(command)
        thrust, angle = ctrl.command(x, command[0], command[1], cfg.dt_s)
        sim.set_controls(name, thrust[0], angle[0])
        sim.step(1)
        if on_step is not None:
            on_step(sim, plan_xy, path, planned)
        contact = sim.collision_info(name, clear=True).has_collided
        if contact and not in_contact:
            collision_times.append(sim.time_s)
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
        plan_candidates=plan_candidates,
        collisions=len(collision_times),
        collision_times_s=collision_times,
        waypoints_reached=goal_i,
        errors=errors,
        snapshot=snapshot,
    )
