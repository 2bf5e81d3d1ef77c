"""Scenario files: world, vessels, disturbances, traffic and seed, validated with field-naming errors.

Top-level keys of a scenario (TOML, or YAML with PyYAML; degrees at this edge, SI otherwise):

    name, description       strings
    seed                    integer (traffic and anything random)
    mode                    "paper" (default) or "asvsim"
    physics_dt_s            fixed physics step, s (default 0.01)
    goal                    [x, y] world NED, m: the route end used for traffic (optional)
    route                   [[x, y], ...] world NED, m: waypoints the first vessel sails with a planner
                            (`asvsim run SCENARIO --planner dwa`); default [goal] (optional)
    [world]                 see `asvsim.world.environments` (geometry or [world.pcg])
    [[vessels]]             name, type (vessel registry name), pose = [x, y, heading_deg]
                            (default: the PCG start or the origin), air_draft_m (optional),
                            sensors (list of tables, kept as given for the sensor layer)
    [disturbances]          current_speed_mps, current_dir_deg (towards), wind_speed_mps,
                            wind_dir_deg (from), wind_force_n, wind_force_dir_deg (towards)
    [traffic]               keys of `asvsim.world.traffic.TrafficConfig` (+ path = [[x, y], ...])

`load_scenario(name_or_path) -> Scenario` builds the world as well (a PCG world is generated).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.dynamics import MODES, PhysicsMode
from asvsim.dynamics.limits import MAX_POSITION_M, check_physics_dt
from asvsim.world.environments import (
    build_pcg_world,
    build_world,
    check_keys,
    environment_path,
    number,
    read_scenario_file,
)
from asvsim.world.pcg import PortChannel
from asvsim.world.scene import Scene
from asvsim.world.traffic import TrafficConfig

TOP_KEYS = {"name", "description", "seed", "mode", "physics_dt_s", "goal", "route", "world", "vessels",
            "disturbances", "traffic"}  # fmt: skip
VESSEL_KEYS = {"name", "type", "pose", "air_draft_m", "sensors"}
DISTURBANCE_KEYS = {"current_speed_mps", "current_dir_deg", "wind_speed_mps", "wind_dir_deg", "wind_force_n",
                    "wind_force_dir_deg"}  # fmt: skip


@dataclass(frozen=True)
class VesselSpec:
    """One vessel of a scenario.

    Attributes:
        name: unique vessel name (the AirSim vehicle name).
        type: vessel registry name (`asvsim.vessels.list_vessels()`).
        eta0_n: (x_n, y_n, psi) start pose, metres / rad; None = the scenario's default start.
        air_draft_m: height of the hull above the water (for bridges and sensors), m; None = a
            default from the length (0.2 L, at least 1.5 m).
        sensors: sensor tables as given in the file (interpreted by the sensor layer).
    """

    name: str
    type: str
    eta0_n: tuple[float, float, float] | None = None
    air_draft_m: float | None = None
    sensors: tuple[dict, ...] = ()


@dataclass(frozen=True, kw_only=True)
class DisturbanceSpec:
    """Global disturbances (SI, rad). Directions: current towards, wind from, wind force towards."""

    current_speed_mps: float = 0.0
    current_dir_rad: float = 0.0
    wind_speed_mps: float = 0.0
    wind_dir_rad: float = 0.0
    wind_force_n: float = 0.0
    wind_force_dir_rad: float = 0.0


@dataclass(frozen=True, eq=False)
class Scenario:
    """A validated scenario with its built world."""

    name: str
    scene: Scene
    vessels: tuple[VesselSpec, ...]
    seed: int = 0
    mode: PhysicsMode = "paper"
    physics_dt_s: float = 0.01
    disturbances: DisturbanceSpec = field(default_factory=DisturbanceSpec)
    traffic: TrafficConfig | None = None
    traffic_path_n: np.ndarray | None = None
    goal_n: np.ndarray | None = None
    port: PortChannel | None = None
    description: str = ""
    source: str = ""
    route_n: np.ndarray | None = None


def parse_scenario(data: dict, origin: str = "<scenario>", default_name: str = "scenario") -> Scenario:
    """Validate a parsed scenario dict and build its world; ValueError names the offending field."""
    try:
        return _parse(data, default_name, origin)
    except ValueError as exc:
        raise ValueError(f"{origin}: {exc}") from None


def _parse(data: dict, default_name: str, origin: str) -> Scenario:
    check_keys(data, TOP_KEYS, "scenario")
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise ValueError(f"name: must be a non-empty string, got {name!r}")
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
        raise ValueError(f"seed: must be an integer in [0, 2**63), got {seed!r}")
    mode_value = data.get("mode", "paper")
    if mode_value not in MODES:
        raise ValueError(f"mode: must be 'paper' or 'asvsim', got {mode_value!r}")
    mode: PhysicsMode = "asvsim" if mode_value == "asvsim" else "paper"
    dt = check_physics_dt(data.get("physics_dt_s", 0.01), "physics_dt_s")
    if "world" not in data:
        raise ValueError("world: missing the [world] table")
    world = data["world"]
    base = Path(origin).parent if Path(origin).is_file() else None  # relative paths: from the file's folder
    for _ in range(8):  # follow `environment` references to the world table they name
        if not (isinstance(world, dict) and set(world) == {"environment"} and isinstance(world["environment"], str)):
            break
        ref, ref_path = read_scenario_file(environment_path(world["environment"], base))
        base = ref_path.parent
        if "world" not in ref:
            raise ValueError(f"world.environment: {world['environment']!r} has no [world] table")
        world = ref["world"]
    port = None
    if isinstance(world, dict) and "pcg" in world:
        check_keys(world, {"pcg", "name"}, "world")
        port = build_pcg_world(world["pcg"], "world.pcg")
        scene = port.scene
    else:
        scene = build_world(world, "world", default_name=name, base_dir=base)
    goal = None
    if "goal" in data:
        goal = np.asarray(data["goal"], dtype=float) if _is_xy(data["goal"]) else None
        if goal is None:
            raise ValueError(f"goal: must be [x, y] in metres, got {data['goal']!r}")
    elif port is not None:
        goal = port.goal(port.segments).centre_n
    route = None
    if "route" in data:
        r = data["route"]
        if not (isinstance(r, list) and r and all(_is_xy(q) for q in r)):
            raise ValueError(f"route: must be a list of [x, y] waypoints in metres, got {r!r}")
        route = np.asarray(r, dtype=float)
        if np.abs(route).max() > MAX_POSITION_M:
            raise ValueError(f"route: waypoints must lie within +-{MAX_POSITION_M:g} m")

    vessels_raw = data.get("vessels", [])
    if not isinstance(vessels_raw, list) or not vessels_raw:
        raise ValueError("vessels: need at least one [[vessels]] table")
    from asvsim.vessels import list_vessels

    known = list_vessels()
    vessels = []
    for i, v in enumerate(vessels_raw):
        w = f"vessels[{i}]"
        check_keys(v, VESSEL_KEYS, w)
        vname = v.get("name", f"Vessel{i + 1}")
        if not isinstance(vname, str) or not vname:
            raise ValueError(f"{w}.name: must be a non-empty string, got {vname!r}")
        vtype = v.get("type", "milliampere")
        if vtype not in known:
            raise ValueError(f"{w}.type: must be one of {', '.join(known)}, got {vtype!r}")
        pose = None
        if "pose" in v:
            p = v["pose"]
            if not (isinstance(p, list) and len(p) == 3 and all(_num(q) for q in p)):
                raise ValueError(f"{w}.pose: must be [x_m, y_m, heading_deg], got {p!r}")
            if any(abs(float(q)) > MAX_POSITION_M for q in p[:2]):
                raise ValueError(f"{w}.pose: x and y must lie within +-{MAX_POSITION_M:g} m, got {p!r}")
            pose = (float(p[0]), float(p[1]), math.radians(float(p[2])))
        air = number(v, "air_draft_m", w, -1.0) if "air_draft_m" in v else None
        if air is not None and air <= 0:
            raise ValueError(f"{w}.air_draft_m: must be > 0, got {air}")
        sensors = v.get("sensors", [])
        if not isinstance(sensors, list) or not all(isinstance(s, dict) for s in sensors):
            raise ValueError(f"{w}.sensors: must be a list of tables")
        from asvsim.sensors.factory import sensor_cfg_from_table

        for i, table in enumerate(sensors):  # the one parser: what validate accepts, the run builds
            sensor_cfg_from_table(table, path=f"{w}.sensors[{i}]")
        vessels.append(VesselSpec(vname, vtype, pose, air, tuple(sensors)))
    names = [v.name for v in vessels]
    if len(set(names)) != len(names):
        raise ValueError(f"vessels: names must be unique, got {names}")

    dist = data.get("disturbances", {})
    check_keys(dist, DISTURBANCE_KEYS, "disturbances")
    d = DisturbanceSpec(
        current_speed_mps=number(dist, "current_speed_mps", "disturbances", 0.0, lo=0.0),
        current_dir_rad=math.radians(number(dist, "current_dir_deg", "disturbances", 0.0)),
        wind_speed_mps=number(dist, "wind_speed_mps", "disturbances", 0.0, lo=0.0),
        wind_dir_rad=math.radians(number(dist, "wind_dir_deg", "disturbances", 0.0)),
        wind_force_n=number(dist, "wind_force_n", "disturbances", 0.0),
        wind_force_dir_rad=math.radians(number(dist, "wind_force_dir_deg", "disturbances", 0.0)),
    )

    traffic = None
    path = None
    if "traffic" in data:
        t = data["traffic"]
        allowed = {f.name for f in fields(TrafficConfig)} | {"path"}
        check_keys(t, allowed, "traffic")
        kw: dict[str, Any] = {k: tuple(val) if isinstance(val, list) else val for k, val in t.items() if k != "path"}
        try:
            traffic = TrafficConfig(**kw)
        except TypeError as exc:
            raise ValueError(f"traffic: {exc}") from None
        if "path" in t:
            path = np.asarray(t["path"], dtype=float)
            if path.ndim != 2 or path.shape[1] != 2 or len(path) < 2:
                raise ValueError("traffic.path: must be a list of at least 2 [x, y] points")
        elif port is not None:
            path = port.centre_n.copy()
        elif goal is None:
            raise ValueError("traffic: needs traffic.path or a top-level goal = [x, y] to spawn along")
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise ValueError("description: must be a string")
    return Scenario(name=name, scene=scene, vessels=tuple(vessels), seed=seed, mode=mode, physics_dt_s=dt,
                    disturbances=d, traffic=traffic, traffic_path_n=path, goal_n=goal, port=port,
                    description=desc, source=origin, route_n=route)  # fmt: skip


def _num(q: Any) -> bool:
    return not isinstance(q, bool) and isinstance(q, (int, float)) and math.isfinite(q)


def _is_xy(v: Any) -> bool:
    return isinstance(v, list) and len(v) == 2 and all(_num(q) for q in v)


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load and validate a bundled scenario (`lake`, `port`, `canal`, `pcg_port`) or a file."""
    data, path = read_scenario_file(name_or_path)
    return parse_scenario(data, str(path), default_name=path.stem)
