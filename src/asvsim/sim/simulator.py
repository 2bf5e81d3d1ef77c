"""`Simulator`: the one stateful core (clock, vessels, disturbances, traffic, collisions, sensors).

Everything above it (Gymnasium envs, the RPC server, the CLI, planners, dataset writers) drives a
`Simulator`; it imports none of them. Frames and units: world NED (x north, y east, z down),
body x forward / y starboard, psi clockwise from north, SI units; thrust/angle commands are the
normalised values of `asvsim.dynamics.VesselDynamics.validate_controls` (thrust s in [0, 1] or
[-1, 1] for reversible thrusters in paper mode, angle a in [0, 1] with 0.5 straight ahead).

API
---
    sim = Simulator.from_scenario("pcg_port", vessels=None, mode="paper", seed=0)
    sim = Simulator(scene, [VesselSpec("ego", "milliampere", (0, 0, 0))], physics_dt=0.01)
    sim.step(n=1)                 # n fixed physics steps of sim.physics_dt (RK4), then sensors
    sim.time_s, sim.step_count, sim.physics_dt, sim.vessel_names, sim.scene, sim.goal_n, sim.port
    sim.set_port(generate_port(...), seed=None)   # new PCG world (vessels and sensors stay), reset
    sim.set_scene(scene, goal_n=..., traffic_path_n=..., default_start_n=..., seed=None)
    sim.set_controls(name, thrust, angle)   # validated per thruster; rejected = no change
    sim.vessel_state(name) -> VesselState   # eta_n, nu_b, nu_dot_b, velocity_n, acceleration_n, ...
    sim.set_pose(name, x, y, psi, zero_velocity=True)
    sim.set_disturbances(vessel=None, current_speed_mps=..., current_dir_rad=..., wind_speed_mps=...,
                         wind_dir_rad=..., wind_force_n=..., wind_force_dir_rad=...)
    sim.collision_info(name, clear=False) -> CollisionInfo   # latched until cleared
    sim.attach_sensor(vessel, sensor); sim.sensors(vessel) -> dict[name, sensor]
    sim.traffic -> tuple[TrafficObject]; sim.set_traffic(objs); sim.add_traffic(obj)
    sim.dynamic_objects(); sim.all_objects()
    sim.dynamic_meshes(exclude=None) -> TriangleMesh   # object_index into sim.all_objects()
    sim.snapshot() / sim.restore(snap)   # a restored run continues bit for bit
    sim.reset(seed=None)                 # initial poses, zero velocity, fresh traffic, t = 0

Vessels of the same type share one `VesselDynamics` and one batched state array (a group); each
physics step advances every group once. Collisions are detected after every physics step: hull
footprint (`hull_footprint`) against static objects whose z-range overlaps the hull's
(-air_draft, draft) (so clearing a bridge is no contact, its piers are), traffic, other vessels, and
grounding where the depth under the hull is below the draft. With `collision_response="stop"`
(default) a colliding vessel is put back to its pose before the step with zero velocity (the
actuator states are kept); "none" only records. Collision info is latched per vessel until read
with `clear=True` (AirSim's CollisionInfo semantics).

Sensors follow the `Sensor` protocol: `name`, `update_period_s`, `update(sim, vessel_name, t)`.
The simulator calls `update` after a step once `time_s` has reached the sensor's next due time
(then due += period; period 0 = every step) and `reset()` on `Simulator.reset` if the sensor has
one. It knows nothing else about sensors; what a sensor may read is this class's public API.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal, Protocol, runtime_checkable

import numpy as np
from shapely.geometry import Polygon

from asvsim.dynamics import Disturbances, VesselDynamics
from asvsim.dynamics.shallow_water import MAX_DRAFT_DEPTH_RATIO
from asvsim.sim.scenario import DisturbanceSpec, Scenario, VesselSpec, load_scenario, parse_scenario
from asvsim.vessels import get_vessel
from asvsim.world.collision import Contact, StaticCollider, footprint_contact, grounding_contact
from asvsim.world.pcg import PortChannel
from asvsim.world.scene import (
    Bathymetry,
    Scene,
    SceneObject,
    SemanticClass,
    TriangleMesh,
    extrude,
    hull_footprint,
    hull_mesh,
)
from asvsim.world.traffic import TrafficConfig, TrafficObject, spawn_traffic


@runtime_checkable
class Sensor(Protocol):
    """What the simulator needs of a sensor (implementations live in `asvsim.sensors`)."""

    name: str
    update_period_s: float

    def update(self, sim: Simulator, vessel_name: str, t: float) -> None:
        """Take a measurement of vessel `vessel_name` at simulation time t (s)."""
        ...


@dataclass(frozen=True)
class CollisionInfo:
    """The latest contact of a vessel (AirSim CollisionInfo), world NED.

    Attributes:
        has_collided: True once a contact happened since the last clear.
        object_name, object_id: what was hit ("seabed" / -1 for grounding).
        semantic: its semantic class.
        position_n: (3,) impact point, m; normal_n: (3,) unit normal from the obstacle to the hull.
        penetration_m: penetration depth, m; time_s: simulation time of the contact, s.
        collision_count: number of steps with a contact since the last clear.
    """

    has_collided: bool = False
    object_name: str = ""
    object_id: int = -1
    semantic: SemanticClass = SemanticClass.UNKNOWN
    position_n: np.ndarray = field(default_factory=lambda: np.zeros(3))
    normal_n: np.ndarray = field(default_factory=lambda: np.zeros(3))
    penetration_m: float = 0.0
    time_s: float = 0.0
    collision_count: int = 0


@dataclass(frozen=True)
class VesselState:
    """Ground truth of one vessel at `time_s` (world NED / body frame, SI).

    Attributes:
        eta_n: (3,) x_n, y_n (m), psi (rad).
        nu_b: (3,) u, v (m/s, over ground; Mariner: u is U0 + the perturbation), r (rad/s).
        nu_dot_b: (3,) body-frame acceleration u_dot, v_dot (m/s^2), r_dot (rad/s^2).
        velocity_n: (3,) world velocity x_dot, y_dot (m/s), 0 (no heave).
        acceleration_n: (3,) world acceleration (m/s^2), z = 0.
        thrust, angle: (K,) filtered normalised actuator states (Mariner angle: delta in rad).
        thrust_cmd, angle_cmd: (K,) the commands in force.
        thruster_angles_rad: (K,) physical thruster angles.
    """

    name: str
    type: str
    time_s: float
    eta_n: np.ndarray
    nu_b: np.ndarray
    nu_dot_b: np.ndarray
    velocity_n: np.ndarray
    acceleration_n: np.ndarray
    thrust: np.ndarray
    angle: np.ndarray
    thrust_cmd: np.ndarray
    angle_cmd: np.ndarray
    thruster_angles_rad: np.ndarray

    @property
    def speed_mps(self) -> float:
        """Horizontal speed over ground, m/s."""
        return float(math.hypot(self.velocity_n[0], self.velocity_n[1]))


class _Group:
    """Vessels of one type: one VesselDynamics, one (n, S) state array."""

    def __init__(self, vtype: str, dyn: VesselDynamics) -> None:
        self.type = vtype
        self.dyn = dyn
        self.names: list[str] = []
        self.x = np.zeros((0, dyn.state_size))
        self.thrust = np.zeros((0, dyn.n_thrusters))
        self.angle = np.zeros((0, dyn.n_thrusters))


@dataclass(frozen=True, eq=False)
class SimSnapshot:
    """Everything `Simulator.restore` needs to continue a run bit for bit (opaque to callers)."""

    step_count: int
    groups: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]
    disturbances: dict[str, DisturbanceSpec]
    collisions: dict[str, CollisionInfo]
    traffic: tuple[TrafficObject, ...]
    rng_state: dict
    sensor_due: dict[tuple[str, str], float]
    npc: tuple[tuple[str, np.ndarray, np.ndarray, np.ndarray], ...] = ()
    sensors: dict[tuple[str, str], Any] = field(default_factory=dict)


class Simulator:
    """The simulation core; see the module docstring for the API."""

    def __init__(
        self,
        scene: Scene,
        vessels: Sequence[VesselSpec],
        *,
        mode: str = "paper",
        physics_dt: float = 0.01,
        seed: int = 0,
        disturbances: DisturbanceSpec | None = None,
        traffic: TrafficConfig | None = None,
        traffic_path_n: np.ndarray | None = None,
        goal_n: np.ndarray | None = None,
        default_start_n: np.ndarray | None = None,
        collision_response: Literal["stop", "none"] = "stop",
        port: PortChannel | None = None,
    ) -> None:
        if not (isinstance(physics_dt, (int, float)) and math.isfinite(physics_dt) and 0 < physics_dt <= 0.5):
            raise ValueError(f"physics_dt: must be in (0, 0.5] s, got {physics_dt!r}")
        if mode not in ("paper", "asvsim"):
            raise ValueError(f"mode: must be 'paper' or 'asvsim', got {mode!r}")
        if collision_response not in ("stop", "none"):
            raise ValueError(f"collision_response: must be 'stop' or 'none', got {collision_response!r}")
        if not vessels:
            raise ValueError("vessels: need at least one VesselSpec")
        names = [v.name for v in vessels]
        if len(set(names)) != len(names):
            raise ValueError(f"vessels: names must be unique, got {names}")
        self.scene = scene
        self.port = port
        self.mode = mode
        self.physics_dt = float(physics_dt)
        self.collision_response = collision_response
        self.goal_n = None if goal_n is None else np.asarray(goal_n, dtype=float)
        self._specs = {v.name: v for v in vessels}
        self._order = names
        self._default_start = np.zeros(3) if default_start_n is None else np.asarray(default_start_n, float)
        self._groups: dict[str, _Group] = {}
        self._where: dict[str, tuple[_Group, int]] = {}
        for v in vessels:
            g = self._groups.get(v.type)
            if g is None:
                g = self._groups[v.type] = _Group(v.type, VesselDynamics(get_vessel(v.type), mode=mode))
            self._where[v.name] = (g, len(g.names))
            g.names.append(v.name)
        self._params = {n: self._where[n][0].dyn.params for n in names}
        self._air = {n: (self._specs[n].air_draft_m or max(1.5, 0.2 * self._params[n].length_m)) for n in names}
        self._collider = StaticCollider(scene)
        self._env_cache: dict[str, tuple[dict, Disturbances]] = {}
        self._radius = {n: 0.5 * math.hypot(p.length_m, p.beam_m) for n, p in self._params.items()}
        self._npc_dyn: dict[str, VesselDynamics] = {}
        self._npcs: dict[str, list] = {}
        self._npc_row: dict[str, tuple[str, int]] = {}
        self._reset_broad_phase()
        self._default_dist = disturbances or DisturbanceSpec()
        self._traffic_cfg = traffic
        self._traffic_path = None if traffic_path_n is None else np.asarray(traffic_path_n, float)
        self._sensors: dict[str, dict[str, Any]] = {n: {} for n in names}
        self._sensor_due: dict[tuple[str, str], float] = {}
        self._seed = int(seed)
        self._rng = np.random.default_rng(self._seed)
        self.reset(seed=self._seed)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_scenario(
        cls,
        name_or_path: str | Path | Scenario | dict,
        vessels: Sequence[VesselSpec | dict] | None = None,
        mode: str | None = None,
        seed: int | None = None,
        physics_dt: float | None = None,
        **kwargs: Any,
    ) -> Simulator:
        """A simulator for a bundled scenario name, a scenario file, a parsed dict or a `Scenario`.

        `vessels` replaces the scenario's vessels (VesselSpec, or tables as in a scenario file with
        pose in degrees); `mode`, `seed`, `physics_dt` override the file's values.
        """
        if isinstance(name_or_path, Scenario):
            sc = name_or_path
        elif isinstance(name_or_path, dict):
            sc = parse_scenario(name_or_path)
        else:
            sc = load_scenario(name_or_path)
        specs = list(sc.vessels)
        if vessels is not None:
            tables = [v for v in vessels if isinstance(v, dict)]
            if tables:
                parsed = parse_scenario({"world": {"water": {"box": [0, 0, 1, 1, 0]}}, "vessels": tables})
                it = iter(parsed.vessels)
                specs = [v if isinstance(v, VesselSpec) else next(it) for v in vessels]
            else:
                specs = list(vessels)  # type: ignore[arg-type]
        start = sc.port.start_pose_n if sc.port is not None else None
        path = sc.traffic_path_n
        if sc.traffic is not None and path is None and sc.goal_n is not None:
            s0 = specs[0].eta0_n or (tuple(start) if start is not None else (0.0, 0.0, 0.0))
            path = np.array([s0[:2], sc.goal_n])
        return cls(
            sc.scene, specs, mode=mode or sc.mode, physics_dt=physics_dt or sc.physics_dt_s,
            seed=sc.seed if seed is None else seed, disturbances=sc.disturbances, traffic=sc.traffic,
            traffic_path_n=path, goal_n=sc.goal_n, default_start_n=start, port=sc.port, **kwargs,
        )  # fmt: skip

    def set_scene(
        self,
        scene: Scene,
        *,
        goal_n: np.ndarray | None = None,
        traffic_path_n: np.ndarray | None = None,
        default_start_n: np.ndarray | None = None,
        port: PortChannel | None = None,
        seed: int | None = None,
    ) -> None:
        """Swap the world (vessels, sensors and settings stay) and reset; e.g. a new PCG port."""
        self.scene = scene
        self.port = port
        self.goal_n = None if goal_n is None else np.asarray(goal_n, dtype=float)
        self._traffic_path = None if traffic_path_n is None else np.asarray(traffic_path_n, float)
        self._default_start = np.zeros(3) if default_start_n is None else np.asarray(default_start_n, float)
        self._collider = StaticCollider(scene)
        self._env_cache = {}
        self.reset(seed=seed)

    def set_port(self, port: PortChannel, seed: int | None = None) -> None:
        """Sail in a generated port: start at its start pose, goal = its last goal, traffic along
        its centre line (vessels with an explicit start pose keep it)."""
        self.set_scene(port.scene, goal_n=port.goal(port.segments).centre_n, traffic_path_n=port.centre_n,
                       default_start_n=port.start_pose_n, port=port, seed=seed)  # fmt: skip

    # ------------------------------------------------------------------ clock
    @property
    def time_s(self) -> float:
        """Simulation time, s (step_count x physics_dt)."""
        return self._k * self.physics_dt

    @property
    def step_count(self) -> int:
        """Physics steps since the last reset."""
        return self._k

    @property
    def vessel_names(self) -> tuple[str, ...]:
        """Vessel names in scenario order."""
        return tuple(self._order)

    @property
    def traffic(self) -> tuple[TrafficObject, ...]:
        """The spawned traffic (buoys first), fixed until the next reset."""
        return self._traffic

    def set_traffic(self, objects: Sequence[TrafficObject]) -> None:
        """Replace the traffic (e.g. obstacles added over RPC; use `TrafficObject.t0_s` = time_s
        for one that starts now). Names must be unique and differ from the vessel names; the
        next `reset` spawns the configured traffic again."""
        objs = tuple(objects)
        names = [o.name for o in objs]
        if len(set(names)) != len(names) or set(names) & set(self._order):
            raise ValueError(f"set_traffic: names must be unique and not vessel names, got {names}")
        if not all(isinstance(o, TrafficObject) for o in objs):
            raise ValueError("set_traffic: objects must be TrafficObject values")
        for o in objs:
            if o.motion == "model":
                self._npc_dynamics(o.model_type)  # raises for an unknown type before any change
        self._traffic = objs
        self._build_npcs()

    def _npc_dynamics(self, vtype: str) -> VesselDynamics:
        dyn = self._npc_dyn.get(vtype)
        if dyn is None:
            try:
                params = get_vessel(vtype)
            except KeyError as exc:
                raise ValueError(f"traffic model_type: {exc}") from None
            dyn = self._npc_dyn[vtype] = VesselDynamics(params, mode=self.mode)
        return dyn

    def _build_npcs(self) -> None:
        """(Re)build the model-driven traffic groups; existing NPCs keep their state."""
        old = {name: (g[0], row) for g in self._npcs.values() for row, name in enumerate(g[3])}
        groups: dict[str, list] = {}
        for o in self._traffic:
            if o.motion != "model":
                continue
            dyn = self._npc_dynamics(o.model_type)
            if o.name in old and old[o.name][0] is not None and old[o.name][0].shape[1] == dyn.state_size:
                x = old[o.name][0][old[o.name][1]].copy()
            else:
                x = dyn.initial_state(1, eta_n=o.eta0_n, nu_b=[o.speed_mps, 0.0, 0.0])[0]
            groups.setdefault(o.model_type, []).append((o.name, x, o.model_thrust))
        self._npcs = {}
        for vtype, items in groups.items():
            dyn = self._npc_dynamics(vtype)
            K = dyn.n_thrusters
            x = np.array([it[1] for it in items])
            thrust = np.array([[it[2]] * K for it in items], dtype=float)
            self._npcs[vtype] = [x, thrust, np.full_like(thrust, 0.5), [it[0] for it in items]]
        self._npc_row = {name: (vtype, row) for vtype, g in self._npcs.items() for row, name in enumerate(g[3])}

    def _traffic_pose(self, o: TrafficObject, t: float) -> np.ndarray:
        """Current pose of a traffic object (model-driven ones from their integrated state)."""
        if o.motion == "model":
            vtype, row = self._npc_row[o.name]
            return self._npcs[vtype][0][row, 0:3].copy()
        return o.pose_at(t)

    def add_traffic(self, obj: TrafficObject) -> None:
        """Add one traffic object (see `set_traffic`)."""
        self.set_traffic(self._traffic + (obj,))

    def vessel_params(self, name: str):
        """The `VesselParams` of a vessel."""
        return self._params[self._check(name)]

    def air_draft(self, name: str) -> float:
        """Hull height above the water used for bridges and meshes, m."""
        return self._air[self._check(name)]

    def _check(self, name: str) -> str:
        if name not in self._where:
            raise KeyError(f"no vessel {name!r}; vessels: {', '.join(self._order)}")
        return name

    # ------------------------------------------------------------------ commands
    def set_controls(self, name: str, thrust: Any, angle: Any) -> None:
        """Set normalised thrust and angle commands (per thruster, or one value for all).

        Raises ValueError naming the field; a rejected command leaves the old one in force."""
        g, i = self._where[self._check(name)]
        K = g.dyn.n_thrusters
        t = np.full(K, float(thrust)) if np.ndim(thrust) == 0 else np.asarray(thrust, float)
        a = np.full(K, float(angle)) if np.ndim(angle) == 0 else np.asarray(angle, float)
        t2, a2 = g.dyn.validate_controls(t, a)
        g.thrust[i] = t2[0]
        g.angle[i] = a2[0]

    def set_pose(self, name: str, x: float, y: float, psi: float, zero_velocity: bool = True) -> None:
        """Teleport a vessel (world NED, m, rad); velocities are zeroed unless told otherwise."""
        g, i = self._where[self._check(name)]
        vals = np.array([x, y, psi], dtype=float)
        if not np.all(np.isfinite(vals)):
            raise ValueError(f"set_pose: x, y, psi must be finite, got {vals.tolist()}")
        vals[2] = math.remainder(vals[2], 2 * math.pi)
        g.x[i, 0:3] = vals
        if zero_velocity:
            g.x[i, 3:6] = 0.0
        self._budget[name] = 0.0

    def set_disturbances(self, vessel: str | None = None, **values: float) -> None:
        """Change disturbances (DisturbanceSpec fields, SI / rad) for one vessel or (None) for all.

        Unknown names or invalid values raise ValueError and change nothing."""
        allowed = {f for f in DisturbanceSpec.__dataclass_fields__}
        unknown = sorted(set(values) - allowed)
        if unknown:
            raise ValueError(f"set_disturbances: unknown field(s) {unknown}; allowed: {sorted(allowed)}")
        for k, v in values.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"set_disturbances {k}: must be a finite number, got {v!r}")
            if k in ("current_speed_mps", "wind_speed_mps") and v < 0:
                raise ValueError(f"set_disturbances {k}: must be >= 0, got {v!r}")
        targets = self._order if vessel is None else [self._check(vessel)]
        new = dict(self._dist)  # a new dict: invalidates the cached Disturbances
        for n in targets:
            new[n] = replace(new[n], **{k: float(v) for k, v in values.items()})
        self._dist = new

    def disturbances(self, name: str) -> DisturbanceSpec:
        """The disturbances acting on a vessel."""
        return self._dist[self._check(name)]

    # ------------------------------------------------------------------ state
    def vessel_state(self, name: str) -> VesselState:
        """Ground-truth state of one vessel now (see `VesselState`)."""
        g, i = self._where[self._check(name)]
        dyn = g.dyn
        x = g.x[i : i + 1]
        nu_dot = dyn.nu_dot(x, g.thrust[i : i + 1], g.angle[i : i + 1], self._env(g, [i]), self.time_s)[0]
        eta = x[0, 0:3].copy()
        nu = x[0, 3:6].copy()
        nu[0] = dyn.speed_through_water(x)[0]
        c, s = math.cos(eta[2]), math.sin(eta[2])
        u, v, r = nu[0], nu[1], nu[2]  # Mariner: u = U0 + perturbation
        vel = np.array([c * u - s * v, s * u + c * v, 0.0])
        ab = nu_dot[:2] + r * np.array([-v, u])
        acc = np.array([c * ab[0] - s * ab[1], s * ab[0] + c * ab[1], 0.0])
        return VesselState(
            name=name, type=g.type, time_s=self.time_s, eta_n=eta, nu_b=nu, nu_dot_b=nu_dot.copy(),
            velocity_n=vel, acceleration_n=acc, thrust=dyn.thrust_state(x)[0].copy(),
            angle=dyn.angle_state(x)[0].copy(), thrust_cmd=g.thrust[i].copy(), angle_cmd=g.angle[i].copy(),
            thruster_angles_rad=dyn.thruster_angles_rad(x)[0].copy(),
        )  # fmt: skip

    def eta_n(self) -> np.ndarray:
        """(N, 3) poses of all vessels in `vessel_names` order."""
        return np.array([self._where[n][0].x[self._where[n][1], 0:3] for n in self._order])

    def collision_info(self, name: str, clear: bool = False) -> CollisionInfo:
        """The latched collision info of a vessel; `clear=True` resets it after reading."""
        info = self._collisions[self._check(name)]
        if clear:
            self._collisions[name] = CollisionInfo()
        return info

    # ------------------------------------------------------------------ sensors
    def attach_sensor(self, vessel: str, sensor: Any) -> None:
        """Attach a sensor (see `Sensor`) to a vessel; its first update comes with the next step."""
        self._check(vessel)
        name = getattr(sensor, "name", None)
        period = getattr(sensor, "update_period_s", None)
        if not isinstance(name, str) or not name:
            raise ValueError("attach_sensor: sensor.name must be a non-empty string")
        if not (isinstance(period, (int, float)) and math.isfinite(period) and period >= 0):
            raise ValueError(f"attach_sensor: sensor.update_period_s must be >= 0 s, got {period!r}")
        if not callable(getattr(sensor, "update", None)):
            raise ValueError("attach_sensor: sensor must have update(sim, vessel_name, t)")
        if name in self._sensors[vessel]:
            raise ValueError(f"attach_sensor: vessel {vessel!r} already has a sensor {name!r}")
        self._sensors[vessel][name] = sensor
        self._sensor_due[(vessel, name)] = self.time_s

    def sensors(self, vessel: str) -> dict[str, Any]:
        """The sensors attached to a vessel, by name."""
        return dict(self._sensors[self._check(vessel)])

    def _update_sensors(self) -> None:
        t = self.time_s
        eps = 1e-9 * max(1.0, t)
        for vessel in self._order:
            for name, sensor in self._sensors[vessel].items():
                key = (vessel, name)
                due = self._sensor_due[key]
                if t + eps >= due:
                    sensor.update(self, vessel, t)
                    period = float(sensor.update_period_s)
                    if period <= 0:
                        self._sensor_due[key] = t
                    else:
                        while due <= t + eps:
                            due += period
                        self._sensor_due[key] = due

    # ------------------------------------------------------------------ stepping
    def _env(self, g: _Group, rows: list[int] | None = None) -> Disturbances:
        constant_depth = not isinstance(self.scene.depth, Bathymetry)
        if rows is None and constant_depth:
            cached = self._env_cache.get(g.type)
            if cached is not None and cached[0] is self._dist:
                return cached[1]
            env = self._build_env(g, list(range(len(g.names))))
            self._env_cache[g.type] = (self._dist, env)
            return env
        return self._build_env(g, list(range(len(g.names))) if rows is None else rows)

    def _build_env(self, g: _Group, rows: list[int]) -> Disturbances:
        specs = [self._dist[g.names[i]] for i in rows]
        depth = self.scene.depth_at(g.x[rows, 0:2])
        depth = np.maximum(depth, g.dyn.params.draft_m / MAX_DRAFT_DEPTH_RATIO)
        return Disturbances(
            current_speed=np.array([d.current_speed_mps for d in specs]),
            current_dir=np.array([d.current_dir_rad for d in specs]),
            wind_speed=np.array([d.wind_speed_mps for d in specs]),
            wind_dir=np.array([d.wind_dir_rad for d in specs]),
            wind_force=np.array([d.wind_force_n for d in specs]),
            wind_force_dir=np.array([d.wind_force_dir_rad for d in specs]),
            depth=depth,
        )

    def _npc_env(self, dyn: VesselDynamics, x: np.ndarray) -> Disturbances:
        d = self._default_dist
        depth = np.maximum(self.scene.depth_at(x[:, 0:2]), dyn.params.draft_m / MAX_DRAFT_DEPTH_RATIO)
        return Disturbances(
            current_speed=d.current_speed_mps, current_dir=d.current_dir_rad, wind_speed=d.wind_speed_mps,
            wind_dir=d.wind_dir_rad, wind_force=d.wind_force_n, wind_force_dir=d.wind_force_dir_rad, depth=depth,
        )  # fmt: skip

    def step(self, n: int = 1) -> None:
        """Advance `n` physics steps; collisions each step, sensors when due."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"step n: must be an integer >= 1, got {n!r}")
        for _ in range(int(n)):
            t = self.time_s
            before = {}
            for g in self._groups.values():
                before[g.type] = g.x
                g.x = g.dyn.step(g.x, g.thrust, g.angle, self._env(g), self.physics_dt, t, validate=False)
            for vtype, (x, thrust, angle, _names) in self._npcs.items():
                dyn = self._npc_dyn[vtype]
                self._npcs[vtype][0] = dyn.step(x, thrust, angle, self._npc_env(dyn, x), self.physics_dt, t)
            self._k += 1
            self._detect_collisions(before)
            self._update_sensors()

    def run_for(self, seconds: float) -> None:
        """Advance by `seconds` (rounded to whole physics steps, at least one)."""
        self.step(max(1, int(round(seconds / self.physics_dt))))

    # ------------------------------------------------------------------ collisions
    def _hull(self, name: str, eta: np.ndarray) -> np.ndarray:
        p = self._params[name]
        return hull_footprint(p.length_m, p.beam_m, eta)

    def _detect_collisions(self, before: dict[str, np.ndarray]) -> None:
        t = self.time_s
        poses = {n: self._where[n][0].x[self._where[n][1], 0:3] for n in self._order}
        hulls: dict[str, np.ndarray] = {}

        def hull(name: str) -> np.ndarray:
            if name not in hulls:
                hulls[name] = self._hull(name, poses[name])
            return hulls[name]

        radius = self._radius
        traffic_now = [(o, self._traffic_pose(o, t)) for o in self._traffic]
        ids = None
        deep = not isinstance(self.scene.depth, Bathymetry)
        for n in self._order:
            p = self._params[n]
            contact: Contact | None = None
            # Static world, broad phase: a vessel whose centre was `budget` metres further from
            # every obstacle than its hull radius cannot touch one before moving that far.
            pos = poses[n][:2]
            moved = math.hypot(pos[0] - self._last_xy[n][0], pos[1] - self._last_xy[n][1])
            self._last_xy[n] = (float(pos[0]), float(pos[1]))
            self._budget[n] -= moved
            if self._budget[n] <= 0.0:
                clear = self._collider.clearance(pos, self._air[n], p.draft_m) - radius[n]
                if clear > 0.05:
                    self._budget[n] = clear
                else:
                    self._budget[n] = 0.0
                    contact = self._collider.check(hull(n), self._air[n], p.draft_m)
            hull_poly = None
            for o, eta_o in traffic_now:
                if contact is not None:
                    break
                r_o = 0.5 * math.hypot(o.length_m, o.beam_m)
                if math.hypot(eta_o[0] - pos[0], eta_o[1] - pos[1]) > radius[n] + r_o:
                    continue
                ids = ids or self._dynamic_ids()
                hull_poly = hull_poly or Polygon(hull(n))
                other = Polygon(o.footprint_at_pose(eta_o))
                contact = footprint_contact(hull(n), other, o.name, ids[o.name], o.semantic, hull_poly)
            for m in self._order:
                if contact is not None:
                    break
                if m == n or math.hypot(*(poses[m][:2] - pos)) > radius[n] + radius[m]:
                    continue
                ids = ids or self._dynamic_ids()
                hull_poly = hull_poly or Polygon(hull(n))
                contact = footprint_contact(hull(n), Polygon(hull(m)), m, ids[m], SemanticClass.VESSEL, hull_poly)
            if contact is None and not (deep and float(self.scene.depth) >= p.draft_m):
                contact = grounding_contact(self.scene, hull(n), pos, p.draft_m)
            if contact is None:
                continue
            prev = self._collisions[n]
            self._collisions[n] = CollisionInfo(
                True, contact.object_name, contact.object_id, contact.semantic, contact.position_n,
                contact.normal_n, contact.penetration_m, t, prev.collision_count + 1,
            )  # fmt: skip
            if self.collision_response == "stop":
                g, i = self._where[n]
                g.x[i, 0:3] = before[g.type][i, 0:3]
                g.x[i, 3:6] = 0.0
                self._budget[n] = 0.0

    def _reset_broad_phase(self) -> None:
        """Forget the static-clearance budgets (after teleports, resets, restores, new scenes)."""
        self._budget = {n: 0.0 for n in self._order}
        self._last_xy = {n: (0.0, 0.0) for n in self._order}

    # ------------------------------------------------------------------ dynamic objects
    def _dynamic_ids(self) -> dict[str, int]:
        start = self.scene.next_instance_id
        names = list(self._order) + [o.name for o in self._traffic]
        return {nm: start + k for k, nm in enumerate(names)}

    def dynamic_objects(self) -> tuple[SceneObject, ...]:
        """Vessels (scenario order) then traffic, as SceneObjects at their current poses.

        Instance ids continue after the scene's; `all_objects()[i]` matches `object_index == i` of
        `scene.static_mesh()` and `dynamic_meshes()` together."""
        t = self.time_s
        ids = self._dynamic_ids()
        out = []
        for n in self._order:
            g, i = self._where[n]
            p = self._params[n]
            out.append(SceneObject(ids[n], n, SemanticClass.VESSEL, self._hull(n, g.x[i, 0:3]), -self._air[n],
                                   p.draft_m, static=False))  # fmt: skip
        for o in self._traffic:
            fp = o.footprint_at_pose(self._traffic_pose(o, t))
            out.append(SceneObject(ids[o.name], o.name, o.semantic, fp, -o.height_m, o.draft_m,
                                   static=False))  # fmt: skip
        return tuple(out)

    def all_objects(self) -> tuple[SceneObject, ...]:
        """`scene.objects` followed by `dynamic_objects()`."""
        return self.scene.objects + self.dynamic_objects()

    def dynamic_meshes(self, exclude: str | Sequence[str] | None = None) -> TriangleMesh:
        """Meshes of vessels and traffic at their current poses (object_index into `all_objects()`)."""
        skip = {exclude} if isinstance(exclude, str) else set(exclude or ())
        base = len(self.scene.objects)
        meshes = []
        t = self.time_s
        for k, n in enumerate(self._order):
            if n in skip:
                continue
            g, i = self._where[n]
            p = self._params[n]
            meshes.append(hull_mesh(p.length_m, p.beam_m, self._air[n], g.x[i, 0:3], p.draft_m, base + k))
        for k, o in enumerate(self._traffic, start=len(self._order)):
            if o.name in skip:
                continue
            if o.is_buoy:
                meshes.append(extrude(o.footprint_at(t), -o.height_m, o.draft_m, base + k))
            else:
                eta_o = self._traffic_pose(o, t)
                meshes.append(hull_mesh(o.length_m, o.beam_m, o.height_m, eta_o, o.draft_m, base + k))
        return TriangleMesh.concatenate(meshes)

    # ------------------------------------------------------------------ reset / snapshot
    def reset(self, seed: int | None = None) -> None:
        """Back to t = 0: start poses, zero velocity, neutral commands, cleared collisions, new
        traffic (drawn from `seed` if given, else from the simulator's running generator)."""
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
                raise ValueError(f"reset seed: must be an integer, got {seed!r}")
            self._rng = np.random.default_rng(int(seed))
        self._k = 0
        self._reset_broad_phase()
        for g in self._groups.values():
            etas = []
            for n in g.names:
                spec = self._specs[n]
                etas.append(self._start_pose(n) if spec.eta0_n is None else np.asarray(spec.eta0_n, float))
            g.x = g.dyn.initial_state(len(g.names), eta_n=np.array(etas))
            g.thrust = g.dyn.thrust_state(g.x).copy()
            g.angle = np.full_like(g.thrust, 0.5)
        self._dist = {n: self._default_dist for n in self._order}
        self._collisions = {n: CollisionInfo() for n in self._order}
        self._traffic: tuple[TrafficObject, ...] = ()
        self._npcs = {}
        if self._traffic_cfg is not None and self._traffic_path is not None:
            keep = [self._hull(n, self._where[n][0].x[self._where[n][1], 0:3]) for n in self._order]
            self._traffic = tuple(spawn_traffic(self.scene, self._traffic_path, self._traffic_cfg, self._rng, keep))
        self._build_npcs()
        for key in self._sensor_due:
            self._sensor_due[key] = 0.0
        for vessel in self._order:
            for sensor in self._sensors[vessel].values():
                if callable(getattr(sensor, "reset", None)):
                    sensor.reset()

    def _start_pose(self, name: str) -> np.ndarray:
        """Default start: vessels without a pose line up behind the default start, 5 m apart."""
        behind = 0.0
        for n in self._order:
            if n == name:
                break
            if self._specs[n].eta0_n is None:
                behind += self._params[n].length_m + 5.0
        x, y, psi = self._default_start
        return np.array([x - behind * math.cos(psi), y - behind * math.sin(psi), psi])

    def snapshot(self) -> SimSnapshot:
        """The full state (clock, vessels, commands, disturbances, collisions, traffic, RNG)."""
        return SimSnapshot(
            self._k,
            tuple((g.x.copy(), g.thrust.copy(), g.angle.copy()) for g in self._groups.values()),
            dict(self._dist), dict(self._collisions), self._traffic,
            copy.deepcopy(self._rng.bit_generator.state), dict(self._sensor_due),
            tuple((vt, g[0].copy(), g[1].copy(), g[2].copy()) for vt, g in self._npcs.items()),
            {
                (v, n): sensor.get_state()
                for v in self._order
                for n, sensor in self._sensors[v].items()
                if callable(getattr(sensor, "get_state", None))
            },
        )  # fmt: skip

    def restore(self, snap: SimSnapshot) -> None:
        """Return to a snapshot of this simulator; stepping on repeats the original run exactly."""
        if len(snap.groups) != len(self._groups):
            raise ValueError("restore: snapshot is from a simulator with other vessels")
        for g, (x, _th, _an) in zip(self._groups.values(), snap.groups, strict=True):
            if x.shape != g.x.shape:
                raise ValueError("restore: snapshot is from a simulator with other vessels")
        self._k = snap.step_count
        self._reset_broad_phase()
        for g, (x, th, an) in zip(self._groups.values(), snap.groups, strict=True):
            g.x, g.thrust, g.angle = x.copy(), th.copy(), an.copy()
        self._dist = dict(snap.disturbances)
        self._collisions = dict(snap.collisions)
        self._traffic = snap.traffic
        self._npcs = {}
        self._build_npcs()
        for vt, x, th, an in snap.npc:
            self._npcs[vt][0], self._npcs[vt][1], self._npcs[vt][2] = x.copy(), th.copy(), an.copy()
        self._rng.bit_generator.state = copy.deepcopy(snap.rng_state)
        self._sensor_due.update(snap.sensor_due)
        for (v, n), state in snap.sensors.items():
            sensor = self._sensors.get(v, {}).get(n)
            if sensor is not None:
                sensor.set_state(state)
