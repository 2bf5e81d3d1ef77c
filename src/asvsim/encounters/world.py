"""Worlds for encounter cases: open deep water sized from the case, procedural channels and junctions.

`asvsim.world.environments` has bounded example worlds (lake, port, canal) and `asvsim.world.pcg` port
channels, but no open sea; sea cases (trafficgen, Imazu, random) need kilometres of deep water.

- `open_water_scene(case)`: a `Scene` with no objects, infinite depth and a rectangular water outline
  around every start point, route waypoint and the goal, grown by `case.world.margin_m` on each side.
- `channel_geometry(world)`: the `PortChannel` of a "channel" / "junction" `WorldSpec` (fixed segment
  length and width, turns in [-angle_deg, angle_deg], its seed) and, for a junction, the branch centre line.
- `case_scene(case)`: the scene of any case: open water, the channel, or the channel with a straight
  branch of the channel's width crossing it at centre-line point `branch_at`, perpendicular to the
  channel there (bisector of the joint); the quay wall rings the union of both, `width_m / 10` thick;
  or, for kind "scenario", the world of a scenario file (a chart world, a port).
- `place_case(case, scenario, at_n, rotate_deg)`: the case moved into a scenario's world: turned by
  `rotate_deg` about the centre of its extent and that centre put at `at_n`; every start and the goal
  must lie in the world's free water (else ValueError naming the ship).
World NED, metres; depth metres (positive down).
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from asvsim.encounters.cases import EncounterCase, ShipSpec, WorldSpec
from asvsim.world.pcg import PortChannel, PortParams, generate_port
from asvsim.world.scene import Scene, SceneObject, SemanticClass

QUAY_HEIGHT_M = 2.0


def case_extent_n(case: EncounterCase) -> tuple[float, float, float, float]:
    """(x_min, y_min, x_max, y_max), m, of every start, route point and the goal (no margin)."""
    pts = [np.array([case.goal_n])]
    for s in case.ships:
        pts.append(s.position_n[None, :])
        if len(s.route_n):
            pts.append(s.route_array)
    allp = np.concatenate(pts)
    return float(allp[:, 0].min()), float(allp[:, 1].min()), float(allp[:, 0].max()), float(allp[:, 1].max())


def open_water_scene(case: EncounterCase, margin_m: float | None = None) -> Scene:
    """Open deep water (no objects, depth inf) around the case, `margin_m` (default the case's) each side."""
    margin = case.world.margin_m if margin_m is None else float(margin_m)
    if not (math.isfinite(margin) and margin > 0):
        raise ValueError(f"margin_m: must be > 0 m, got {margin_m!r}")
    x0, y0, x1, y1 = case_extent_n(case)
    box = np.array([[x0 - margin, y0 - margin], [x1 + margin, y0 - margin], [x1 + margin, y1 + margin],
                    [x0 - margin, y1 + margin]])  # fmt: skip
    return Scene(f"open_water_{case.suite}_{case.index}", (), box, math.inf,
                 {"generator": "asvsim.encounters.world", "case": case.key})  # fmt: skip


def _port_params(world: WorldSpec) -> PortParams:
    return PortParams(
        segments=world.segments, seed=world.seed, length_m=(world.segment_length_m, world.segment_length_m),
        angle_deg=(-world.angle_deg, world.angle_deg), width_m=(world.width_m, world.width_m),
        quay_thickness_m=min(100.0, world.width_m / 10.0), quay_height_m=QUAY_HEIGHT_M, depth_m=world.depth_m,
    )  # fmt: skip


def joint_heading(port: PortChannel, k: int) -> float:
    """Heading (rad) of the channel at centre-line point k: the bisector at a joint, the segment at an end."""
    h = port.headings_rad
    if k <= 0:
        return float(h[0])
    if k >= len(h):
        return float(h[-1])
    return float(h[k - 1] + 0.5 * math.remainder(h[k] - h[k - 1], 2 * math.pi))


def channel_geometry(world: WorldSpec) -> tuple[PortChannel, LineString | None]:
    """The procedural channel of `world` and, for a junction, the branch centre line (None otherwise)."""
    if world.kind == "open_water":
        raise ValueError("world.kind: 'open_water' has no channel")
    port = generate_port(_port_params(world))
    if world.kind != "junction":
        return port, None
    c = port.centre_n[world.branch_at]
    psi = joint_heading(port, world.branch_at) + 0.5 * math.pi  # the branch runs from port to starboard
    d = np.array([math.cos(psi), math.sin(psi)])
    half = 0.5 * world.branch_length_m
    return port, LineString([c - half * d, c + half * d])


@lru_cache(maxsize=8)
def scenario_scene(scenario: str) -> Scene:
    """The world of a scenario file or bundled scenario name (built once per process)."""
    from asvsim.sim.scenario import load_scenario

    return load_scenario(scenario).scene


def place_case(case: EncounterCase, scenario: str, at_n: tuple[float, float], rotate_deg: float = 0.0) -> EncounterCase:
    """`case` in the world of `scenario` (see the module docstring); distances unchanged (scale first)."""
    vals = [float(v) for v in (*at_n, rotate_deg)]
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise ValueError(f"at_n, rotate_deg: finite numbers, got {at_n!r}, {rotate_deg!r}")
    scene = scenario_scene(str(scenario))
    x0, y0, x1, y1 = case_extent_n(case)
    centre = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
    a = math.radians(vals[2])
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])  # NED: positive turns clockwise
    at = np.array(vals[:2])

    def move(p: tuple[float, float] | np.ndarray) -> tuple[float, float]:
        q = rot @ (np.asarray(p, float) - centre) + at
        return float(q[0]), float(q[1])

    def moved(s: ShipSpec) -> ShipSpec:
        x, y = move((s.x_n, s.y_n))
        return replace(s, x_n=x, y_n=y, psi=s.psi + a, route_n=tuple(move(p) for p in s.route_n))

    world = WorldSpec(kind="scenario", scenario=str(scenario))
    placed = case.replace(own=moved(case.own), targets=tuple(moved(t) for t in case.targets),
                          goal_n=move(case.goal_n), world=world)  # fmt: skip
    water = scene.free_water(0.0)
    points = [(s.name, (s.x_n, s.y_n)) for s in placed.ships] + [("goal", placed.goal_n)]
    for name, p in points:
        if not water.covers(shapely.Point(p)):
            raise ValueError(f"--at: {name} at ({p[0]:.0f}, {p[1]:.0f}) m is not in the free water of {scenario}; "
                             "choose another point or rotation, or a smaller ship (--vessel)")  # fmt: skip
    return placed


def case_scene(case: EncounterCase) -> Scene:
    """The world of `case` (see the module docstring)."""
    world = case.world
    if world.kind == "open_water":
        return open_water_scene(case)
    if world.kind == "scenario":
        return scenario_scene(world.scenario)
    port, branch = channel_geometry(world)
    if branch is None:
        return port.scene
    water = shapely.union_all([port.channel_polygon, branch.buffer(0.5 * world.width_m, cap_style="flat")])
    if not isinstance(water, Polygon):
        raise ValueError("world: the junction branch splits the water into several parts; change seed or branch")
    thick = min(100.0, world.width_m / 10.0)
    outer = water.buffer(thick, quad_segs=4, join_style="mitre")
    quay = SceneObject(
        instance_id=1, name="quay_wall", semantic=SemanticClass.QUAY_WALL,
        footprint_n=np.asarray(outer.exterior.coords)[:-1], z_top=-QUAY_HEIGHT_M, z_bottom=world.depth_m + 1.0,
        holes_n=(np.asarray(water.exterior.coords)[:-1],),
    )  # fmt: skip
    return Scene(
        name=f"pcg_junction_seed{world.seed}", objects=(quay,), water_n=np.asarray(water.exterior.coords)[:-1],
        depth=world.depth_m, metadata={"generator": "asvsim.encounters.world", "seed": world.seed,
                                       "branch_at": world.branch_at},
    )  # fmt: skip
