"""The ASVSim RPC methods over one `asvsim.sim.Simulator` (reference `asvsim-rpc-api.md` §2).

`VesselService` owns the simulator, its lock and its clock; `bind(server)` registers every method
under its ASVSim name with its exact arity. Handlers check argument types like msgpack-c (a mismatch
answers ``std::bad_cast: ...``), convert units only here at the wire (NED metres relative to the
player start, Unreal centimetres and degrees where the original takes them, nanosecond stamps),
and never leave the simulation half-changed: a rejected call changes nothing.

Frames on the wire:
* "NED" = world NED shifted so that the player start (the scenario's start pose) is the origin,
  as AirSim's local NED frame; axes are the world's (not rotated with the start heading).
* "UE" (simAddObstacle, simGetObjectPose with ned=false) = world x/y in centimetres, z up.
"""

from __future__ import annotations

import copy
import logging
import math
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from asvsim import __version__
from asvsim.rpc import structs
from asvsim.rpc.clock import ClockMode, SimClock
from asvsim.rpc.names import compile_pattern, match_names
from asvsim.rpc.server import MethodError, RpcServer
from asvsim.rpc.settings import SensorType, Settings, VehicleSettings, default_settings
from asvsim.rpc.structs import decode_value
from asvsim.sim import Simulator, VesselSpec, load_scenario
from asvsim.world.scene import SemanticClass
from asvsim.world.traffic import TrafficObject

log = logging.getLogger("asvsim.rpc")

SERVER_VERSION = 3
MIN_CLIENT_VERSION = 3
GRAVITY = 9.80665
#: Most pixels one simGetImages call may ask for (all requests together).
MAX_IMAGE_PIXELS = 4096 * 4096
#: Largest |coordinate| a pose may have, m.
MAX_POSITION_M = 1.0e6
#: Largest wind force (N), current (m/s) and wind speed (m/s) accepted.
MAX_WIND_FORCE_N = 1.0e7
MAX_CURRENT_MPS = 20.0
MAX_WIND_MPS = 100.0
#: Most obstacles simAddObstacle may add.
MAX_OBSTACLES = 1000


@dataclass(frozen=True, kw_only=True)
class ServeConfig:
    """How `asvsim serve` runs.

    Attributes:
        settings: the parsed settings.json (default: `default_settings()`).
        scenario: scenario name or file for the world (default "port").
        clock: "realtime" (physics thread, ClockSpeed) or "lockstep" (advance only when asked).
        clock_speed: overrides the settings' ClockSpeed when given.
        physics_dt: physics step, s (default: the scenario's).
        mode: physics mode "paper" or "asvsim".
        seed: seed of everything random (traffic, obstacle placement, sensor noise).
        output_dir: the only folder a method may write to (None: no method writes files).
    """

    settings: Settings | None = None
    scenario: str | Path = "port"
    clock: ClockMode = "realtime"
    clock_speed: float | None = None
    physics_dt: float | None = None
    mode: str = "paper"
    seed: int = 0
    output_dir: Path | None = None


def _arg(kind: Any, value: Any, what: str) -> Any:
    return decode_value(kind, value, what)


def _v3(x: float, y: float, z: float) -> structs.Vector3r:
    return structs.Vector3r(float(x), float(y), float(z))


def _yaw_q(psi: float) -> structs.Quaternionr:
    return structs.Quaternionr(math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2))


def _location(value: Any, what: str) -> structs.Vector2r:
    """A received Vector2r location (m) that must be finite and within +-MAX_POSITION_M."""
    loc = structs.Vector2r.from_wire(value, what)
    if not all(math.isfinite(c) and abs(c) <= MAX_POSITION_M for c in (loc.x_val, loc.y_val)):
        raise ValueError(f"{what} must be finite and within +-{MAX_POSITION_M:g} m, got ({loc.x_val}, {loc.y_val})")
    return loc


def _check_world_xy(x: float, y: float) -> None:
    """Reject a world position (m) outside +-MAX_POSITION_M."""
    if abs(x) > MAX_POSITION_M or abs(y) > MAX_POSITION_M:
        raise ValueError(f"pose.position must be within +-{MAX_POSITION_M:g} m")


def _release_rig(rig: Any) -> None:
    """Free a camera rig's GL resources (on the render thread), if it has any."""
    release = getattr(rig, "release", None)
    if callable(release):
        release()


def _nan_pose() -> structs.Pose:
    nan = math.nan
    return structs.Pose(_v3(nan, nan, nan), structs.Quaternionr(nan, nan, nan, nan))


class VesselService:
    """The RPC methods; see the module docstring. Thread-safe (one lock around the simulator)."""

    def __init__(self, config: ServeConfig | None = None) -> None:
        self.config = config or ServeConfig()
        self.settings = self.config.settings or default_settings()
        self.lock = threading.RLock()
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

    # ---- construction ----------------------------------------------------------------------

    @staticmethod
    def _player_start(scenario: Any) -> np.ndarray:
        if scenario.port is not None:
            return np.asarray(scenario.port.start_pose_n, float)
        for v in scenario.vessels:
            if v.eta0_n is not None:
                return np.asarray(v.eta0_n, float)
        return np.zeros(3)

    def _spec(self, v: VehicleSettings, start: np.ndarray) -> VesselSpec:
        """Settings X, Y are NED metres from the player start; without them the simulator's default
        start (vessels without a pose line up behind it)."""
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
        return sim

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

    def _make_sensor(self, s: Any) -> Any:
        seed = int(self._rng.integers(0, 2**63 - 1))
        rng = np.random.default_rng(seed)
        if s.sensor_type == SensorType.LIDAR:
            from asvsim.sensors.lidar import Lidar
            from asvsim.sensors.lidar_cfg import LidarCfg

            return Lidar(LidarCfg.from_airsim_settings(s.name, s.block), rng=rng)
        if s.sensor_type == SensorType.GPS:
            from asvsim.sensors.gnss import Gnss
            from asvsim.sensors.gnss_cfg import GeoOrigin, GnssCfg

            origin = GeoOrigin(**self._world_origin_geo())
            return Gnss(GnssCfg.from_airsim_settings(s.name, s.block, origin), rng=rng)
        from asvsim.sensors.imu import Imu
        from asvsim.sensors.imu_cfg import ImuCfg

        return Imu(ImuCfg.from_airsim_settings(s.name, s.block), rng=rng)

    def _world_origin_geo(self) -> dict[str, float]:
        """Geodetic point of the world NED origin, such that the player start is OriginGeopoint."""
        import pymap3d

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

    # ---- clock -----------------------------------------------------------------------------

    def _step(self, n: int) -> None:
        if n > 0:
            self.sim.step(n)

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
        for rig in self._cameras.values():
            _release_rig(rig)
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

    # ---- helpers ---------------------------------------------------------------------------

    def _vehicle(self, name: Any) -> str:
        name = _arg("str", name, "vehicle_name")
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
            position=_v3(*p),
            orientation=_yaw_q(st.eta_n[2]),
            linear_velocity=_v3(*st.velocity_n),
            angular_velocity=_v3(0.0, 0.0, st.nu_b[2]),
            linear_acceleration=_v3(*st.acceleration_n),
            angular_acceleration=_v3(0.0, 0.0, st.nu_dot_b[2]),
        )

    def _sensor(self, vehicle: str, sensor_type: SensorType, name: Any, label: str) -> Any:
        name = _arg("str", name, f"{label}_name")
        settings = self._vehicles[vehicle].sensor(sensor_type, name)
        if settings is None:
            raise MethodError(f"No {label} with name {name} exist on vehicle")
        err = self._sensor_errors.get((vehicle, settings.name))
        if err is not None:
            raise MethodError(err)
        return self.sim.sensors(vehicle)[settings.name]

    # ---- binding ---------------------------------------------------------------------------

    METHODS = (
        "ping", "getServerVersion", "getMinRequiredClientVersion", "enableApiControl", "isApiControlEnabled",
        "armDisarm", "reset", "simPause", "simIsPaused", "simContinueForTime", "simContinueForFrames",
        "getVesselState", "setVesselControls", "setDisturbanceControls", "simAddObstacle", "activateGeneration",
        "generatePortTerrain", "getGoal", "getRelLocation", "getLidarData", "getGpsData", "getImuData",
        "getBarometerData", "getMagnetometerData", "getDistanceSensorData", "simGetImages", "simGetImage",
        "simGetCameraInfo", "simGetCollisionInfo", "simGetVehiclePose", "simSetVehiclePose", "simGetObjectPose",
        "simSetObjectPose", "simListSceneObjects", "simListInstanceSegmentationObjects",
        "simGetInstanceSegmentationColorMap", "simGetGroundTruthKinematics", "simGetGroundTruthEnvironment",
        "listVehicles", "getSettingsString", "simSetWind", "getHomeGeoPoint", "simPrintLogMessage",
        "simEnableWeather", "simSetWeatherParameter", "simSetTimeOfDay", "simRunConsoleCommand",
    )  # fmt: skip

    def bind(self, server: RpcServer) -> None:
        """Register every method (its Python method of the same name) on `server`."""
        for name in self.METHODS:
            server.bind(name, getattr(self, name))

    # ---- connection / simulation control ---------------------------------------------------

    def ping(self) -> bool:
        return True

    def getServerVersion(self) -> int:  # noqa: N802 - RPC names are the original's
        return SERVER_VERSION

    def getMinRequiredClientVersion(self) -> int:  # noqa: N802
        return MIN_CLIENT_VERSION

    def enableApiControl(self, is_enabled: Any, vehicle_name: Any) -> None:  # noqa: N802
        flag = _arg("bool", is_enabled, "is_enabled")
        with self.lock:
            self._api_enabled[self._vehicle(vehicle_name)] = flag

    def isApiControlEnabled(self, vehicle_name: Any) -> bool:  # noqa: N802
        with self.lock:
            return self._api_enabled[self._vehicle(vehicle_name)]

    def armDisarm(self, arm: Any, vehicle_name: Any) -> bool:  # noqa: N802
        flag = _arg("bool", arm, "arm")
        with self.lock:
            self._armed[self._vehicle(vehicle_name)] = flag
        return True

    def reset(self) -> None:
        with self.lock:
            kept = {}
            if self.config.mode == "asvsim":  # the original keeps the last controls over a reset
                kept = {
                    n: (s.thrust_cmd, s.angle_cmd) for n in self.sim.vessel_names for s in [self.sim.vessel_state(n)]
                }
            t = self.sim.time_s
            # added obstacles are not reset (spawned actors stay in the original): they go on from
            # where they are now
            self._obstacles = [replace(o, eta0_n=o.pose_at(t), t0_s=0.0) for o in self._obstacles]
            self._time_base_ns += int(round(t * 1e9))
            self.sim.reset()
            for n, (th, an) in kept.items():
                self.sim.set_controls(n, th, an)
            if self._obstacles:
                self._install_obstacles()
            self.clock.reanchor()

    def simPause(self, is_paused: Any) -> None:  # noqa: N802
        self.clock.pause(_arg("bool", is_paused, "is_paused"))

    def simIsPaused(self) -> bool:  # noqa: N802
        return self.clock.paused

    def simContinueForTime(self, seconds: Any) -> None:  # noqa: N802
        s = _arg("f64", seconds, "seconds")
        if not (math.isfinite(s) and 0 <= s <= 86400.0):
            raise ValueError(f"seconds must be a finite number in [0, 86400], got {s!r}")
        self.clock.continue_for_steps(self.clock.steps_for(s))

    def simContinueForFrames(self, frames: Any) -> None:  # noqa: N802
        n = _arg("int", frames, "frames")
        if not 0 <= n <= 10_000_000:
            raise ValueError(f"frames must be an integer in [0, 10000000] (one frame = one physics step), got {n}")
        self.clock.continue_for_steps(n)

    def listVehicles(self) -> list[str]:  # noqa: N802
        return list(self.sim.vessel_names)

    def getSettingsString(self) -> str:  # noqa: N802
        return self.settings.text

    def simPrintLogMessage(self, message: Any, message_param: Any, severity: Any) -> None:  # noqa: N802
        log.info("client: %s %s", _arg("str", message, "message"), _arg("str", message_param, "message_param"))
        _arg("int", severity, "severity")

    def simEnableWeather(self, enable: Any) -> None:  # noqa: N802
        _arg("bool", enable, "enable")

    def simSetWeatherParameter(self, param: Any, val: Any) -> None:  # noqa: N802
        _arg("int", param, "param")
        _arg("f32", val, "val")

    def simSetTimeOfDay(
        self,
        is_enabled: Any,
        start_datetime: Any,
        is_start_datetime_dst: Any,  # noqa: N802
        celestial_clock_speed: Any,
        update_interval_secs: Any,
        move_sun: Any,
    ) -> None:
        _arg("bool", is_enabled, "is_enabled")
        _arg("str", start_datetime, "start_datetime")

    def simRunConsoleCommand(self, command: Any) -> bool:  # noqa: N802
        """Unreal console commands do not exist here; nothing is run."""
        _arg("str", command, "command")
        return False

    # ---- vessel methods ----------------------------------------------------------------------

    def getVesselState(self, vehicle_name: Any) -> structs.VesselState:  # noqa: N802
        with self.lock:
            name = self._vehicle(vehicle_name)
            st = self.sim.vessel_state(name)
            return structs.VesselState(
                speed=st.speed_mps, kinematics_estimated=self._kinematics(name), timestamp=self.stamp_ns()
            )

    def setVesselControls(self, vehicle_name: Any, controls: Any) -> None:  # noqa: N802
        """10-slot normalised controls; the first K slots drive the K thrusters, clipped to the
        allowed range as the original clips them (thrust [0, 1] ([-1, 1] for reversible thrusters
        in paper mode), angle [0, 1])."""
        c = structs.VesselControls.from_wire(controls, "controls")
        with self.lock:
            name = self._vehicle(vehicle_name)
            params = self.sim.vessel_params(name)
            k = params.n_thrusters
            lo = np.array([-1.0 if (t.reversible and self.config.mode == "paper") else 0.0 for t in params.thrusters])
            thrust = np.clip(np.array(c.thruster_forces[:k]), lo, 1.0)
            angle = np.clip(np.array(c.thruster_angles[:k]), 0.0, 1.0)
            self.sim.set_controls(name, thrust, angle)

    def setDisturbanceControls(self, vehicle_name: Any, controls: Any) -> None:  # noqa: N802
        """Wind force (N) towards `wind_angle` and current (m/s) towards `current_angle` (rad, world)."""
        d = structs.DisturbanceControls.from_wire(controls, "controls")
        if abs(d.wind_force) > MAX_WIND_FORCE_N:
            raise ValueError(
                f"controls.wind_force must be in [-{MAX_WIND_FORCE_N:g}, {MAX_WIND_FORCE_N:g}] N, got {d.wind_force:g}"
            )
        if abs(d.current_velocity) > MAX_CURRENT_MPS:
            raise ValueError(
                f"controls.current_velocity must be in [-{MAX_CURRENT_MPS:g}, {MAX_CURRENT_MPS:g}] m/s, "
                f"got {d.current_velocity:g}"
            )
        speed, direction = d.current_velocity, d.current_angle
        if speed < 0:
            speed, direction = -speed, direction + math.pi
        wind, wdir = d.wind_force, d.wind_angle
        if wind < 0:
            wind, wdir = -wind, wdir + math.pi
        with self.lock:
            name = self._vehicle(vehicle_name)
            self.sim.set_disturbances(
                name,
                wind_force_n=wind,
                wind_force_dir_rad=math.remainder(wdir, 2 * math.pi),
                current_speed_mps=speed,
                current_dir_rad=math.remainder(direction, 2 * math.pi),
            )

    def simSetWind(self, wind: Any) -> None:  # noqa: N802
        """Wind velocity (NED m/s, the direction the air moves) for every vessel."""
        w = structs.Vector3r.from_wire(wind, "wind").as_array()
        if not (np.all(np.isfinite(w)) and math.hypot(*w) <= MAX_WIND_MPS):
            raise ValueError(f"wind must be finite with a speed <= {MAX_WIND_MPS:g} m/s, got {w.tolist()}")
        with self.lock:
            speed = float(math.hypot(w[0], w[1]))
            wdir = math.atan2(-w[1], -w[0]) if speed > 0 else 0.0
            self.sim.set_disturbances(None, wind_speed_mps=speed, wind_dir_rad=wdir)
            self._wind_n = w

    # ---- obstacles and procedural generation -------------------------------------------------

    def _install_obstacles(self) -> None:
        """Put the added obstacles into the simulator's traffic (after its own traffic)."""
        added = {o.name for o in self._obstacles}
        base = tuple(o for o in self.sim.traffic if o.name not in added)
        self.sim.set_traffic(base + tuple(self._obstacles))

    def simAddObstacle(self, pose: Any, speed: Any, obstacle_name: Any) -> bool:  # noqa: N802
        """Spawn a boat (or a buoy for name "buoy") at an Unreal pose (cm) moving at `speed` cm/s.

        Position (0, 0, 0): random x, y in [-100, 100] m. Orientation x=y=z=w=1: heading towards
        Unreal point (4100, -200) cm plus a random turn in [-90, 90] deg (as the original)."""
        p = structs.Pose.from_wire(pose, "pose")
        v = _arg("f32", speed, "speed")
        kind = _arg("str", obstacle_name, "obstacle_name")
        pos = np.array([p.position.x_val, p.position.y_val, p.position.z_val]) / 100.0
        q = p.orientation
        if not (np.all(np.isfinite(pos)) and math.isfinite(v)):
            raise ValueError("pose and speed must be finite")
        if np.any(np.abs(pos) > MAX_POSITION_M):
            raise ValueError(f"pose.position must be within +-{MAX_POSITION_M * 100:g} cm, got {(pos * 100).tolist()}")
        if abs(v) > 100_000:
            raise ValueError(f"speed must be in [-100000, 100000] cm/s, got {v}")
        towards_start = (q.w_val, q.x_val, q.y_val, q.z_val) == (1.0, 1.0, 1.0, 1.0)
        if not (towards_start or math.isfinite(q.yaw())):  # checked before any random draw
            raise ValueError("pose.orientation must be finite")
        with self.lock:
            if len(self._obstacles) >= MAX_OBSTACLES:
                raise MethodError(f"at most {MAX_OBSTACLES} obstacles can be added")
            if np.all(pos == 0.0):
                pos = np.array([self._rng.uniform(-100.0, 100.0), self._rng.uniform(-100.0, 100.0), 1.9])
            if towards_start:
                psi = math.atan2(-2.0 - pos[1], 41.0 - pos[0]) + math.radians(self._rng.uniform(-90.0, 90.0))
            else:
                psi = q.yaw()
            if v < 0:  # moving backwards = moving forwards the other way
                psi, v = psi + math.pi, -v
            psi = math.remainder(psi, 2 * math.pi)
            t = self.sim.time_s
            speed_mps = v / 100.0
            prefix = "BuoySpawn_" if kind == "buoy" else "NPCSpawn_"
            k = sum(1 for o in self._obstacles if o.name.startswith(prefix))
            if kind == "buoy":
                obj = TrafficObject(
                    name=f"{prefix}{k}",
                    semantic=SemanticClass.BUOY,
                    motion="static",
                    eta0_n=np.array([pos[0], pos[1], psi]),
                    speed_mps=0.0,
                    length_m=1.5,
                    beam_m=1.5,
                    height_m=1.5,
                    draft_m=0.5,
                )
            else:  # it is at pos at time t (t0_s) and runs straight along psi
                eta0 = np.array([pos[0], pos[1], psi])
                obj = TrafficObject(
                    name=f"{prefix}{k}",
                    semantic=SemanticClass.VESSEL,
                    motion="straight" if speed_mps else "static",
                    eta0_n=eta0,
                    speed_mps=speed_mps,
                    length_m=8.0,
                    beam_m=8.0 / 3.0,
                    height_m=2.0,
                    draft_m=1.0,
                    t0_s=t,
                )
            self._obstacles.append(obj)
            try:
                self._install_obstacles()
            except Exception:
                self._obstacles.pop()
                raise
        return True

    def activateGeneration(self, landscape: Any) -> bool:  # noqa: N802
        _arg("bool", landscape, "landscape")
        with self.lock:
            self.generation_active = True
        return True

    def generatePortTerrain(
        self,
        type: Any,
        seed: Any,
        length: Any,
        mina: Any,
        maxa: Any,  # noqa: A002, N802
        mind: Any,
        maxd: Any,
    ) -> bool:
        """Generate a port channel: `length` segments, turns in [mina, maxa] deg, segment lengths in
        [mind, maxd] cm, from `seed`; the vessels restart at the channel entrance. False before
        activateGeneration (as the original without its generation manager)."""
        kind = _arg("str", type, "type")
        s = _arg("int", seed, "seed")
        n = _arg("int", length, "length")
        a0, a1 = _arg("f32", mina, "mina"), _arg("f32", maxa, "maxa")
        d0, d1 = _arg("f32", mind, "mind"), _arg("f32", maxd, "maxd")
        if kind not in ("", "port", "blocks"):
            raise ValueError(f'type must be "port", "blocks" or "" (all give a port channel), got {kind!r}')
        if not 1 <= n <= 200:
            raise ValueError(f"length (number of segments) must be in [1, 200], got {n}")
        if not (math.isfinite(a0) and math.isfinite(a1) and -90.0 <= a0 <= a1 <= 90.0):
            raise ValueError(
                f"mina, maxa (turn per segment, deg) must satisfy -90 <= mina <= maxa <= 90, got {a0}, {a1}"
            )
        if not (math.isfinite(d0) and math.isfinite(d1) and 10.0 <= d0 <= d1 <= 100_000.0):
            raise ValueError(
                f"mind, maxd (segment length, cm) must satisfy 10 <= mind <= maxd <= 100000, got {d0}, {d1}"
            )
        from asvsim.world.pcg import PortParams, generate_port

        params = PortParams(segments=n, seed=s % 2**32, length_m=(d0 / 100.0, d1 / 100.0), angle_deg=(a0, a1))
        with self.lock:
            if not self.generation_active:
                return False
            port = generate_port(params)
            start = np.asarray(port.start_pose_n, float)
            old_origin, self.origin_n = self.origin_n, np.array([start[0], start[1], 0.0])
            try:
                sim = self._build_sim(port.scene, default_start=start)
            except Exception:
                self.origin_n = old_origin
                raise
            self._time_base_ns += int(round(self.sim.time_s * 1e9))
            self.sim = sim
            self.port = port
            self._obstacles = []
            if self._cameras:
                self._on_render_thread(self._release_cameras)
            self.clock.reanchor()
        return True

    def getGoal(self, distance: Any, initial_location: Any) -> list[structs.Vector2r]:  # noqa: N802
        """[goal, left, right] of channel section `distance`, metres relative to `initial_location`
        (or to the vessel when it is (0, 0)); an unreachable section gives points at (0, 0)."""
        k = _arg("int", distance, "distance")
        loc = _location(initial_location, "initial_location")
        with self.lock:
            if self.port is None:
                return [structs.Vector2r(), structs.Vector2r(), structs.Vector2r()]
            ref = np.array([loc.x_val, loc.y_val])
            if not np.any(ref):
                ref = self.sim.vessel_state(self.sim.vessel_names[0]).eta_n[:2]
            if 1 <= k <= self.port.segments:
                g = self.port.goal(k)
                pts = [g.centre_n, g.left_n, g.right_n]
            else:
                pts = [np.zeros(2)] * 3
            return [structs.Vector2r(float(p[0] - ref[0]), float(p[1] - ref[1])) for p in pts]

    def getRelLocation(self, initial_location: Any) -> list[structs.Vector2r]:  # noqa: N802
        """[absolute, relative]: the vessel's world position (m) and that minus `initial_location`."""
        loc = _location(initial_location, "initial_location")
        with self.lock:
            p = self.sim.vessel_state(self.sim.vessel_names[0]).eta_n[:2]
        return [
            structs.Vector2r(float(p[0]), float(p[1])),
            structs.Vector2r(float(p[0] - loc.x_val), float(p[1] - loc.y_val)),
        ]

    # ---- sensors ---------------------------------------------------------------------------------

    def getLidarData(self, lidar_name: Any, vehicle_name: Any) -> structs.LidarData:  # noqa: N802
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            sensor = self._sensor(vehicle, SensorType.LIDAR, lidar_name, "lidar")
            data = sensor.data
            if data is None:
                return structs.LidarData()
            a = data.to_airsim(0)
            cloud = a.point_cloud if len(a.point_cloud) else np.zeros(1, np.float32)
            w, x, y, z = (float(c) for c in a.orientation_wxyz)
            return structs.LidarData(
                time_stamp=self.stamp_ns(data.time_s),
                point_cloud=cloud,
                groundtruth=a.groundtruth,
                pose=structs.Pose(_v3(*a.position), structs.Quaternionr(w, x, y, z)),
            )

    def getGpsData(self, gps_name: Any, vehicle_name: Any) -> structs.GpsData:  # noqa: N802
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            sensor = self._sensor(vehicle, SensorType.GPS, gps_name, "gps")
            d = sensor.data
            if d is None:
                return structs.GpsData(time_stamp=self.stamp_ns(), is_valid=False)
            lat, lon, alt = (
                float(np.asarray(a).reshape(-1)[0]) for a in (d.latitude_deg, d.longitude_deg, d.altitude_m)
            )
            vel = np.asarray(d.velocity_n, float).reshape(-1, 3)[0]
            report = structs.GnssReport(
                geo_point=structs.GeoPoint(
                    0.0 if math.isnan(lat) else lat,
                    0.0 if math.isnan(lon) else lon,
                    0.0 if math.isnan(alt) else alt,
                ),
                eph=d.eph_m,
                epv=d.epv_m,
                velocity=_v3(*np.nan_to_num(vel)),
                fix_type=int(d.fix_type),
                time_utc=(self._epoch_ns + self._time_base_ns) // 1000 + int(d.time_utc_us),
            )
            return structs.GpsData(time_stamp=self.stamp_ns(d.time_s), gnss=report, is_valid=bool(d.is_valid))

    def getImuData(self, imu_name: Any, vehicle_name: Any) -> structs.ImuData:  # noqa: N802
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            sensor = self._sensor(vehicle, SensorType.IMU, imu_name, "IMU")
            d = sensor.data
            if d is None:
                return structs.ImuData(time_stamp=self.stamp_ns())
            w, x, y, z = (float(c) for c in np.asarray(d.orientation_wxyz).reshape(-1, 4)[0])
            return structs.ImuData(
                time_stamp=self.stamp_ns(d.time_s),
                orientation=structs.Quaternionr(w, x, y, z),
                angular_velocity=_v3(*np.asarray(d.angular_velocity_b).reshape(-1, 3)[0]),
                linear_acceleration=_v3(*np.asarray(d.linear_acceleration_b).reshape(-1, 3)[0]),
            )

    def getBarometerData(self, barometer_name: Any, vehicle_name: Any) -> None:  # noqa: N802
        with self.lock:
            self._vehicle(vehicle_name)
        raise MethodError(
            f"No barometer with name {_arg('str', barometer_name, 'barometer_name')} exist on "
            "vehicle (asvsim models no barometer)"
        )

    def getMagnetometerData(self, magnetometer_name: Any, vehicle_name: Any) -> None:  # noqa: N802
        with self.lock:
            self._vehicle(vehicle_name)
        raise MethodError(
            f"No magnetometer with name {_arg('str', magnetometer_name, 'magnetometer_name')} "
            "exist on vehicle (asvsim models no magnetometer)"
        )

    def getDistanceSensorData(self, distance_sensor_name: Any, vehicle_name: Any) -> None:  # noqa: N802
        with self.lock:
            self._vehicle(vehicle_name)
        raise MethodError(
            f"No distance sensor with name {_arg('str', distance_sensor_name, 'name')} exist on "
            "vehicle (asvsim models no distance sensor)"
        )

    # ---- cameras ---------------------------------------------------------------------------------

    def _rig(self, vehicle: str) -> Any:
        if vehicle in self._cameras:
            return self._cameras[vehicle]
        try:
            from asvsim.sensors.camera import CameraConfig, CameraRig
        except ImportError as exc:
            raise MethodError(f"cameras are not available in this asvsim build ({exc})") from exc
        cams = []
        for c in self._vehicles[vehicle].cameras:
            cap = c.capture_for(0)
            m = c.mount
            cams.append(
                CameraConfig(
                    name=c.name,
                    width=cap.width,
                    height=cap.height,
                    fov_rad=cap.fov,
                    p_sensor_b=(m.x, m.y, m.z),
                    rpy_rad=(m.roll, m.pitch, m.yaw),
                )
            )
        try:
            rig = CameraRig(self.sim.scene.static_mesh(), self.sim.all_objects(), cams)
        except Exception as exc:  # noqa: BLE001 - no GL context, etc.
            raise MethodError(f"camera rendering is not available on this machine: {exc}") from exc
        self._cameras[vehicle] = rig
        return rig

    def _camera_settings(self, vehicle: str, camera: str) -> Any:
        for c in self._vehicles[vehicle].cameras:
            if camera == c.name or camera in c.aliases:
                return c
        return None

    def _render(self, vehicle: str, req: structs.ImageRequest) -> structs.ImageResponse:
        from asvsim.sensors.camera import SUPPORTED_IMAGE_TYPES

        cam = self._camera_settings(vehicle, req.camera_name)
        if cam is None:
            return structs.ImageResponse(
                camera_name=req.camera_name,
                image_type=req.image_type,
                message="camera is not set",
                compress=req.compress,
                pixels_as_float=req.pixels_as_float,
                time_stamp=self.stamp_ns(),
            )
        if req.image_type not in [int(t) for t in SUPPORTED_IMAGE_TYPES]:
            return structs.ImageResponse(
                camera_name=req.camera_name,
                image_type=req.image_type,
                message=f"image type {req.image_type} is not rendered by asvsim; "
                f"supported: {[int(t) for t in SUPPORTED_IMAGE_TYPES]}",
                compress=req.compress,
                pixels_as_float=req.pixels_as_float,
                time_stamp=self.stamp_ns(),
            )
        rig = self._rig(vehicle)
        cap = cam.capture_for(req.image_type)
        cfg = rig.config(cam.name)
        if (cfg.width, cfg.height, cfg.fov_rad) != (cap.width, cap.height, cap.fov):
            rig.set_camera(cfg.with_resolution(cap.width, cap.height, cap.fov))
        st = self.sim.vessel_state(vehicle)
        try:
            data = rig.capture(
                cam.name,
                st.eta_n,
                time_s=self.sim.time_s,
                dynamic_mesh=self.sim.dynamic_meshes(),
                image_types=(req.image_type,),
                objects=self.sim.all_objects(),
            )
        except Exception as exc:  # a GL failure: drop the rig so that the next call starts afresh
            self._cameras.pop(vehicle, None)
            _release_rig(rig)
            raise MethodError(f"rendering camera {cam.name} failed: {type(exc).__name__}: {exc}") from exc
        q = data.orientation_wxyz
        common = dict(
            camera_name=req.camera_name,
            image_type=req.image_type,
            compress=req.compress,
            pixels_as_float=req.pixels_as_float,
            time_stamp=self.stamp_ns(),
            camera_position=_v3(*self._ned(np.asarray(data.view.position_n, float))),
            camera_orientation=structs.Quaternionr(*(float(c) for c in q)),
            annotation_name=req.annotation_name,
        )
        if req.pixels_as_float:
            img = np.asarray(data.image_float(req.image_type), dtype=np.float32)
            h, w = img.shape[:2]
            img = np.where(np.isfinite(img), img, np.float32(65504.0)) if img.dtype == np.float32 else img
            return structs.ImageResponse(
                image_data_float=img.reshape(h, w, -1)[:, :, 0].reshape(-1), width=w, height=h, **common
            )
        img = np.asarray(data.image(req.image_type))
        if img.dtype != np.uint8:
            img = np.clip(img, 0, 255).astype(np.uint8)
        if img.ndim == 2:
            img = np.repeat(img[:, :, None], 3, axis=2)
        h, w = img.shape[:2]
        payload = _png(img) if req.compress else np.ascontiguousarray(img[:, :, :3]).tobytes()
        return structs.ImageResponse(image_data_uint8=payload, width=w, height=h, **common)

    def simGetImages(self, requests: Any, vehicle_name: Any) -> list[structs.ImageResponse]:  # noqa: N802
        reqs = _arg(("list", structs.ImageRequest), requests, "requests")
        if len(reqs) > 64:
            raise ValueError(f"at most 64 image requests per call, got {len(reqs)}")
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            pixels = 0
            for r in reqs:
                cam = self._camera_settings(vehicle, r.camera_name)
                if cam is not None:
                    cap = cam.capture_for(r.image_type)
                    pixels += cap.width * cap.height
            if pixels > MAX_IMAGE_PIXELS:
                raise ValueError(f"the requests ask for {pixels} pixels; at most {MAX_IMAGE_PIXELS} per call")
            return self._on_render_thread(lambda: [self._render(vehicle, r) for r in reqs])

    def simGetImage(self, camera_name: Any, image_type: Any, vehicle_name: Any, annotation_name: Any) -> bytes:  # noqa: N802
        req = structs.ImageRequest(
            camera_name=_arg("str", camera_name, "camera_name"),
            image_type=_arg("int", image_type, "image_type"),
            compress=True,
            annotation_name=_arg("str", annotation_name, "annotation_name"),
        )
        (resp,) = self.simGetImages([req.to_wire()], vehicle_name)
        return resp.image_data_uint8 or b"\0" if resp.message else resp.image_data_uint8

    def simGetCameraInfo(self, camera_name: Any, vehicle_name: Any) -> structs.CameraInfo:  # noqa: N802
        cam_name = _arg("str", camera_name, "camera_name")
        with self.lock:
            vehicle = self._vehicle(vehicle_name)
            cam = self._camera_settings(vehicle, cam_name)
            if cam is None:
                raise MethodError(f"Camera with name {cam_name} was not found on vehicle {vehicle}")
            st = self.sim.vessel_state(vehicle)
            psi = st.eta_n[2]
            c, s = math.cos(psi), math.sin(psi)
            m = cam.mount
            p = self._ned(np.array([st.eta_n[0] + c * m.x - s * m.y, st.eta_n[1] + s * m.x + c * m.y, m.z]))
            q = structs.Quaternionr.from_euler(m.roll, m.pitch, psi + m.yaw)
            fov = cam.capture_for(0).fov
            cap = cam.capture_for(0)
            f = 1.0 / math.tan(fov / 2)
            aspect = cap.width / cap.height
            proj = (
                (f, 0.0, 0.0, 0.0),
                (0.0, f * aspect, 0.0, 0.0),
                (0.0, 0.0, 0.0, 1.0),
                (0.0, 0.0, 1.0, 0.0),
            )
            return structs.CameraInfo(
                pose=structs.Pose(_v3(*p), q), fov=math.degrees(fov), proj_mat=structs.ProjectionMatrix(proj)
            )

    # ---- objects, poses, collisions ----------------------------------------------------------------

    def simGetCollisionInfo(self, vehicle_name: Any) -> structs.CollisionInfo:  # noqa: N802
        """The latched collision info; reading it clears the flag (as the original)."""
        with self.lock:
            name = self._vehicle(vehicle_name)
            info = self.sim.collision_info(name, clear=True)
            st = self.sim.vessel_state(name)
            if not info.has_collided:
                return structs.CollisionInfo(position=_v3(*self._ned(np.array([*st.eta_n[:2], 0.0]))))
            return structs.CollisionInfo(
                has_collided=True,
                penetration_depth=info.penetration_m,
                time_stamp=self.stamp_ns(info.time_s),
                normal=_v3(*info.normal_n),
                impact_point=_v3(*self._ned(info.position_n)),
                position=_v3(*self._ned(np.array([*st.eta_n[:2], 0.0]))),
                object_name=info.object_name,
                object_id=int(info.object_id),
            )

    def simGetVehiclePose(self, vehicle_name: Any) -> structs.Pose:  # noqa: N802
        with self.lock:
            st = self.sim.vessel_state(self._vehicle(vehicle_name))
            return structs.Pose(_v3(*self._ned(np.array([*st.eta_n[:2], 0.0]))), _yaw_q(st.eta_n[2]))

    def simSetVehiclePose(self, pose: Any, ignore_collision: Any, vehicle_name: Any) -> None:  # noqa: N802
        """Teleport (NED m; NaN components keep the current value); velocities are zeroed."""
        p = structs.Pose.from_wire(pose, "pose")
        _arg("bool", ignore_collision, "ignore_collision")
        with self.lock:
            name = self._vehicle(vehicle_name)
            st = self.sim.vessel_state(name)
            q = p.orientation
            x = p.position.x_val + self.origin_n[0] if math.isfinite(p.position.x_val) else st.eta_n[0]
            y = p.position.y_val + self.origin_n[1] if math.isfinite(p.position.y_val) else st.eta_n[1]
            _check_world_xy(x, y)
            qv = (q.w_val, q.x_val, q.y_val, q.z_val)
            psi = q.yaw() if all(math.isfinite(c) for c in qv) and any(qv) else st.eta_n[2]
            self.sim.set_pose(name, x, y, psi)

    def _object_pose_n(self, name: str) -> np.ndarray | None:
        """(x, y, z, psi) world NED of a vessel, traffic object or scene object; None if unknown."""
        if name in self.sim.vessel_names:
            e = self.sim.vessel_state(name).eta_n
            return np.array([e[0], e[1], 0.0, e[2]])
        for o in self.sim.traffic:
            if o.name == name:
                e = o.pose_at(self.sim.time_s)
                return np.array([e[0], e[1], 0.0, e[2]])
        for o in self.sim.scene.objects:
            if o.name == name:
                fp = np.asarray(o.footprint_n, float)
                c = fp.mean(axis=0) if len(fp) else np.zeros(2)
                return np.array([c[0], c[1], float(o.z_top), 0.0])
        return None

    def simGetObjectPose(self, object_name: Any, ned: Any) -> structs.Pose:  # noqa: N802
        name = _arg("str", object_name, "object_name")
        use_ned = _arg("bool", ned, "ned")
        with self.lock:
            p = self._object_pose_n(name)
        if p is None:
            return _nan_pose()
        if use_ned:
            return structs.Pose(_v3(*self._ned(p[:3])), _yaw_q(p[3]))
        return structs.Pose(_v3(p[0] * 100.0, p[1] * 100.0, -p[2] * 100.0), _yaw_q(p[3]))

    def simSetObjectPose(self, object_name: Any, pose: Any, teleport: Any) -> bool:  # noqa: N802
        """Move a vessel or an added obstacle (NED m); scene geometry is fixed (returns False)."""
        name = _arg("str", object_name, "object_name")
        p = structs.Pose.from_wire(pose, "pose")
        _arg("bool", teleport, "teleport")
        if not all(math.isfinite(v) for v in (p.position.x_val, p.position.y_val)):
            raise ValueError("pose.position must be finite")
        x, y = p.position.x_val + self.origin_n[0], p.position.y_val + self.origin_n[1]
        _check_world_xy(x, y)
        with self.lock:
            if name in self.sim.vessel_names:
                self.sim.set_pose(name, x, y, p.orientation.yaw())
                return True
            for i, o in enumerate(self._obstacles):
                if o.name == name:
                    psi = p.orientation.yaw()
                    if not math.isfinite(psi):
                        raise ValueError("pose.orientation must be finite")
                    self._obstacles[i] = replace(o, eta0_n=np.array([x, y, psi]), t0_s=self.sim.time_s)
                    self._install_obstacles()
                    return True
        return False

    def simListSceneObjects(self, name_regex: Any) -> list[str]:  # noqa: N802
        pattern = _arg("str", name_regex, "name_regex")
        compile_pattern(pattern)  # a bad pattern is refused before the lock is taken
        with self.lock:
            names = [o.name for o in self.sim.all_objects()]
        return match_names(pattern, names)

    def simListInstanceSegmentationObjects(self) -> list[str]:  # noqa: N802
        """Names in segmentation-id order (object i has colour row i of the colour map)."""
        from asvsim.sensors.camera import segmentation_names

        with self.lock:
            return segmentation_names(self.sim.all_objects())

    def simGetInstanceSegmentationColorMap(self) -> list[structs.Vector3r]:  # noqa: N802
        from asvsim.sensors.camera import segmentation_colormap

        with self.lock:
            n = len(self.sim.all_objects()) + 2
        return [structs.Vector3r(float(r), float(g), float(b)) for r, g, b in segmentation_colormap(n)]

    def simGetGroundTruthKinematics(self, vehicle_name: Any) -> structs.KinematicsState:  # noqa: N802
        with self.lock:
            return self._kinematics(self._vehicle(vehicle_name))

    def simGetGroundTruthEnvironment(self, vehicle_name: Any) -> structs.EnvironmentState:  # noqa: N802
        import pymap3d

        with self.lock:
            st = self.sim.vessel_state(self._vehicle(vehicle_name))
        s = self.settings
        lat, lon, alt = pymap3d.ned2geodetic(
            st.eta_n[0] - self.origin_n[0],
            st.eta_n[1] - self.origin_n[1],
            0.0,
            s.origin_latitude,
            s.origin_longitude,
            s.origin_altitude,
        )
        return structs.EnvironmentState(
            position=_v3(*self._ned(np.array([*st.eta_n[:2], 0.0]))),
            geo_point=structs.GeoPoint(float(lat), float(lon), float(alt)),
            gravity=_v3(0.0, 0.0, GRAVITY),
        )

    def getHomeGeoPoint(self, vehicle_name: Any) -> structs.GeoPoint:  # noqa: N802
        """The settings' OriginGeopoint (the original leaves it at zeros for vessels)."""
        with self.lock:
            self._vehicle(vehicle_name)
        s = self.settings
        return structs.GeoPoint(s.origin_latitude, s.origin_longitude, s.origin_altitude)


def _png(img: np.ndarray) -> bytes:
    import imageio.v3 as iio

    return bytes(iio.imwrite("<bytes>", img, extension=".png"))


def server_version_string() -> str:
    """What `asvsim serve` prints at start."""
    return f"asvsim {__version__} (ASVSim RPC API version {SERVER_VERSION})"
