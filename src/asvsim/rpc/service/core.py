"""The core of `VesselService`: construction from the settings, clock hooks, snapshot, shared helpers."""

from __future__ import annotations

import copy
import logging
import math
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from typing import Any

import numpy as np

from asvsim.rpc import structs
from asvsim.rpc.clock import SimClock
from asvsim.rpc.server import MethodError
from asvsim.rpc.service.common import (
    ServeConfig,
    vec3,
    wire_arg,
    yaw_quaternion,
)
from asvsim.rpc.settings import SensorSettings, SensorType, VehicleSettings, default_settings
from asvsim.sim import Simulator, VesselSpec, load_scenario
from asvsim.world.traffic import TrafficObject

log = logging.getLogger("asvsim.rpc")


class ServiceCore:
    """The simulator, its lock, clock and render thread, and the helpers every method group uses.

    Thread-safe: one lock around the simulator. The method groups (`session`, `timing`, `vessels`,
    `world`, `sensors`, `cameras`) subclass it; `VesselService` joins them.
    """

    def __init__(self, config: ServeConfig | None = None) -> None:
        self.config = config or ServeConfig()
        self.settings = self.config.settings or default_settings()
        self.lock = threading.RLock()
        #: Why the simulation stopped for good (a non-finite state, ...); None while it runs.
        self.failure: str | None = None
        self._rng = np.random.default_rng(self.config.seed)
        self._epoch_ns = time.time_ns()
        self._time_base_ns = 0  # sim time of earlier runs (reset keeps stamps monotonic)
        scenario = load_scenario(self.config.scenario)
        self._scenario = scenario
        self.port = scenario.port
        self.generation_active = scenario.port is not None
        start = self._player_start(scenario)
        self.origin_n = np.array([start[0], start[1], 0.0])
        self._start_psi = float(start[2])
        self._vehicles = {v.name: v for v in self.settings.vehicles}
        self._api_enabled = {n: False for n in self._vehicles}
        self._armed = {n: False for n in self._vehicles}
        self._obstacles: list[TrafficObject] = []
        self._wind_n = np.array(self.settings.wind_n, dtype=float)
        self.sim = self._build_sim(scenario.scene, default_start=start)
        speed = self.config.clock_speed if self.config.clock_speed is not None else self.settings.clock_speed
        self.clock = SimClock(self._step, self.sim.physics_dt, self.lock, mode=self.config.clock, clock_speed=speed)
        self._cameras: dict[str, Any] = {}
        # GL contexts belong to the thread that made them: every rig is built, used and released
        # on this one thread, whichever connection asks for images.
        self._render_pool: ThreadPoolExecutor | None = None

    @staticmethod
    def _player_start(scenario: Any) -> np.ndarray:
        if scenario.port is not None:
            return np.asarray(scenario.port.start_pose_n, float)
        for v in scenario.vessels:
            if v.eta0_n is not None:
                return np.asarray(v.eta0_n, float)
        return np.zeros(3)

    def _spec(self, v: VehicleSettings, start: np.ndarray) -> VesselSpec:
        """The `VesselSpec` of a settings vehicle: settings X, Y are NED metres from the player start.

        Without them the vessel gets the simulator's default start (vessels without a pose line up
        behind it).
        """
        if not (math.isfinite(v.x) or math.isfinite(v.y)):
            return VesselSpec(v.name, v.vehicle_type, None)
        x = start[0] + (v.x if math.isfinite(v.x) else 0.0)
        y = start[1] + (v.y if math.isfinite(v.y) else 0.0)
        return VesselSpec(v.name, v.vehicle_type, (float(x), float(y), float(v.yaw)))

    def _build_sim(self, scene: Any, default_start: np.ndarray) -> Simulator:
        specs = [self._spec(v, default_start) for v in self.settings.vehicles]
        sc = self._scenario
        kwargs: dict[str, Any] = {}
        if self.config.physics_dt is not None:
            kwargs["physics_dt"] = self.config.physics_dt
        path = sc.traffic_path_n
        traffic = sc.traffic if scene is sc.scene else None
        if traffic is not None and path is None and sc.goal_n is not None:
            path = np.array([(specs[0].eta0_n or tuple(default_start))[:2], sc.goal_n])
        sim = Simulator(
            scene,
            specs,
            mode=self.config.mode,
            seed=self.config.seed,
            disturbances=sc.disturbances,
            traffic=traffic if path is not None else None,
            traffic_path_n=path,
            goal_n=sc.goal_n if scene is sc.scene else None,
            default_start_n=default_start,
            physics_dt=kwargs.get("physics_dt", sc.physics_dt_s),
        )
        self._attach_sensors(sim)
        self._apply_wind(sim)
        self._scan_lidars(sim)
        return sim

    @staticmethod
    def _scan_lidars(sim: Simulator) -> None:
        """Scan every LiDAR now, so that getLidarData always has a completed scan.

        ASVSim keeps the last one; its RL environments read a scan right after reset and reshape it
        to (N, 3).
        """
        from asvsim.sensors.lidar.sensor import Lidar

        for vessel in sim.vessel_names:
            for sensor in sim.sensors(vessel).values():
                if isinstance(sensor, Lidar):
                    sensor.update(sim, vessel, sim.time_s)

    def _attach_sensors(self, sim: Simulator) -> None:
        """Attach the settings' sensors that asvsim models (LiDAR, GNSS, IMU)."""
        self._sensor_errors: dict[tuple[str, str], str] = {}
        for v in self.settings.vehicles:
            for s in v.sensors:
                if not s.enabled or s.sensor_type not in (SensorType.LIDAR, SensorType.GPS, SensorType.IMU):
                    continue
                try:
                    sensor = self._make_sensor(s)
                except ImportError as exc:
                    self._sensor_errors[(v.name, s.name)] = (
                        f"the {s.sensor_type.name.lower()} model is not available in this asvsim build ({exc})"
                    )
                    continue
                sim.attach_sensor(v.name, sensor)

    def _make_sensor(self, s: SensorSettings) -> Any:
        """The sensor of a parsed settings block (its config comes from the settings, parsed once)."""
        from asvsim.sensors.factory import sensor_from_cfg
        from asvsim.sensors.gnss.config import GeoOrigin, GnssCfg

        seed = int(self._rng.integers(0, 2**63 - 1))
        cfg = s.params
        if cfg is None:
            raise ValueError(f"sensor {s.name}: SensorType {int(s.sensor_type)} is not modelled by asvsim")
        if isinstance(cfg, GnssCfg):  # the NED origin of the world, such that the player start is OriginGeopoint
            cfg = replace(cfg, origin=GeoOrigin(**self._world_origin_geo()))
        return sensor_from_cfg(cfg, rng=np.random.default_rng(seed))

    def _world_origin_geo(self) -> dict[str, float]:
        """Geodetic point of the world NED origin, such that the player start is OriginGeopoint.

        A chart world's frame is fixed by its chart (`scene.metadata["chart"]["geo_origin"]`): there the
        GNSS reports the real position of every point and the settings' OriginGeopoint does not apply.
        """
        import pymap3d

        meta = self._scenario.scene.metadata
        chart = meta.get("chart") if isinstance(meta, dict) else None
        if isinstance(chart, dict) and chart.get("geo_origin"):
            geo = chart["geo_origin"]
            return {k: float(geo[k]) for k in ("latitude_deg", "longitude_deg", "altitude_m") if k in geo}
        st = self.settings
        lat, lon, alt = pymap3d.ned2geodetic(
            -self.origin_n[0],
            -self.origin_n[1],
            0.0,
            st.origin_latitude,
            st.origin_longitude,
            st.origin_altitude,
        )
        return {"latitude_deg": float(lat), "longitude_deg": float(lon), "altitude_m": float(alt)}

    def _apply_wind(self, sim: Simulator) -> None:
        w = self._wind_n
        speed = float(math.hypot(w[0], w[1]))
        if speed > 0:
            sim.set_disturbances(None, wind_speed_mps=speed, wind_dir_rad=math.atan2(-w[1], -w[0]))

    def _step(self, n: int) -> None:
        """Advance the simulation `n` steps; a failure is kept and stops the simulation for good."""
        if self.failure is not None:
            raise MethodError(self.failure)
        if n <= 0:
            return
        try:
            self.sim.step(n)
        except Exception as exc:  # noqa: BLE001 - every client must learn that the simulation failed
            self.failure = f"the simulation failed at t = {self.sim.time_s:.3f} s: {exc}"
            log.error("asvsim serve: %s", self.failure)
            raise MethodError(self.failure) from exc

    def stamp_ns(self, time_s: float | None = None) -> int:
        """u64 nanoseconds: epoch at start + simulated time (monotonic across resets)."""
        t = self.sim.time_s if time_s is None else time_s
        return self._epoch_ns + self._time_base_ns + int(round(t * 1e9))

    def start(self) -> None:
        """Start the physics thread."""
        self.clock.start()

    def stop(self) -> None:
        """Stop the physics thread and release renderers."""
        self.clock.stop()
        if self._render_pool is not None:
            self._on_render_thread(self._release_cameras)
            self._render_pool.shutdown(wait=True)
            self._render_pool = None

    def _release_cameras(self) -> None:
        """Free the renderers (on the render thread)."""
        for sensor in self._cameras.values():
            sensor.release()
        self._cameras.clear()

    def _on_render_thread(self, fn: Any) -> Any:
        """Run `fn()` on the render thread and return its result (or raise its exception)."""
        if self._render_pool is None:
            self._render_pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="asvsim-render")
        return self._render_pool.submit(fn).result()

    def state_snapshot(self) -> dict[str, Any]:
        """Everything an RPC call can change, as plain data (for checks that a call changed nothing).

        The simulator's full snapshot (clock, vessels, commands, disturbances, collisions, traffic,
        generators, sensors) plus the service's own state: API-control and arm flags, added
        obstacles, wind (NED m/s), NED origin (world m), port generation, pause flag, steps run,
        time base of the stamps (ns) and the service's generator. Wall-clock quantities are left out.
        """
        with self.lock:
            snap = self.sim.snapshot()
            return {
                "sim": {f: getattr(snap, f) for f in snap.__dataclass_fields__},
                "vessels": tuple(self.sim.vessel_names),
                "api_enabled": dict(self._api_enabled),
                "armed": dict(self._armed),
                "obstacles": tuple(self._obstacles),
                "wind_n": self._wind_n.copy(),
                "origin_n": self.origin_n.copy(),
                "generation_active": self.generation_active,
                "port": None if self.port is None else self.port.scene.geometry_hash(),
                "paused": self.clock.paused,
                "steps": self.clock.steps,
                "time_base_ns": self._time_base_ns,
                "rng": copy.deepcopy(self._rng.bit_generator.state),
            }

    def _vehicle(self, name: Any) -> str:
        name = wire_arg("str", name, "vehicle_name")
        if name == "":
            return self.settings.vehicles[0].name
        if name not in self._vehicles:
            raise MethodError(
                f"Vehicle API for '{name}' is not available. This could either because this is "
                "simulation-only API or this vehicle does not exist"
            )
        return name

    def _ned(self, p_world: np.ndarray) -> np.ndarray:
        return np.asarray(p_world, float)[:3] - self.origin_n

    def _kinematics(self, name: str) -> structs.KinematicsState:
        st = self.sim.vessel_state(name)
        p = self._ned(np.array([st.eta_n[0], st.eta_n[1], 0.0]))
        return structs.KinematicsState(
            position=vec3(*p),
            orientation=yaw_quaternion(st.eta_n[2]),
            linear_velocity=vec3(*st.velocity_n),
            angular_velocity=vec3(0.0, 0.0, st.nu_b[2]),
            linear_acceleration=vec3(*st.acceleration_n),
            angular_acceleration=vec3(0.0, 0.0, st.nu_dot_b[2]),
        )

    def _install_obstacles(self) -> None:
        """Put the added obstacles into the simulator's traffic (after its own traffic)."""
        added = {o.name for o in self._obstacles}
        base = tuple(o for o in self.sim.traffic if o.name not in added)
        self.sim.set_traffic(base + tuple(self._obstacles))
