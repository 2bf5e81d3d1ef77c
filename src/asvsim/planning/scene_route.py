"""A route through any world (a scenario file, a bundled world, a chart world) for the channel loop.

`run_channel(config, scenario)` sails a `ChannelScenario` (the paper's channel). `SceneRoute` is the same
interface over an existing `Scene`: the start pose, the waypoints, the switch radius, the scene itself
(`to_scene`), the water for the plots and the outline points for `obstacles="geometry"`. So the DWA and
MPPI loops run unchanged in every world asvsim builds:

    asvsim run harbour.toml --planner dwa     # the scenario's `route` (or [goal]) from its first vessel

`route_of_scenario(scenario)` makes one from a loaded `asvsim.sim.scenario.Scenario`: its first vessel's
type and start pose, its `route` waypoints or else its `goal`. Frames: world NED, metres, radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon

from asvsim.world.scene import Scene, SceneObject


@dataclass(frozen=True)
class SceneRoute:
    """Waypoints through a scene, with the attributes `run_channel` and its outputs read.

    Attributes:
        scene: the world.
        start_n: (x_n, y_n) start position (m).
        start_heading_rad: start heading (rad).
        waypoints_n: ((x_n, y_n), ...) the route after the start (m), at least one.
        switch_radius_m: a waypoint counts as reached within this distance (m).
        vessel: registered vessel type that sails it.
        air_draft_m: the vessel's air draft (m), for the water it fits through (bridges).
    """

    scene: Scene
    start_n: tuple[float, float]
    start_heading_rad: float
    waypoints_n: tuple[tuple[float, float], ...]
    switch_radius_m: float = 10.0
    vessel: str = "milliampere"
    air_draft_m: float = 2.0
    _water: list = field(default_factory=list, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.waypoints_n) < 1:
            raise ValueError("waypoints_n: need at least one waypoint")
        if not (math.isfinite(self.switch_radius_m) and self.switch_radius_m > 0):
            raise ValueError(f"switch_radius_m: must be > 0, got {self.switch_radius_m!r}")
        if not (math.isfinite(self.air_draft_m) and self.air_draft_m > 0):
            raise ValueError(f"air_draft_m: must be > 0, got {self.air_draft_m!r}")

    @property
    def path_n(self) -> np.ndarray:
        """(P, 2) the start followed by the waypoints (m)."""
        return np.vstack([np.asarray(self.start_n, float)[None], np.asarray(self.waypoints_n, float)])

    @property
    def moored(self) -> tuple[SceneObject, ...]:
        """The scene's static objects above the water (drawn on the map like the channel's moored vessels)."""
        return tuple(o for o in self.scene.objects if o.static and o.reaches_below(-self.air_draft_m))

    def water(self) -> Polygon:
        """The free water that holds the start (where the vessel's air draft fits), for the map."""
        if not self._water:
            free = self.scene.free_water(-self.air_draft_m)
            parts = list(getattr(free, "geoms", [free]))
            start = shapely.Point(self.start_n)
            holding = [p for p in parts if p.covers(start)]
            self._water.append(holding[0] if holding else max(parts, key=lambda p: p.area))
        return self._water[0]

    def bounds_n(self, margin_m: float = 30.0) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the route and the water that holds it, grown by `margin_m`."""
        x0, y0, x1, y1 = self.water().bounds
        p = self.path_n
        return (min(x0, p[:, 0].min()) - margin_m, max(x1, p[:, 0].max()) + margin_m,
                min(y0, p[:, 1].min()) - margin_m, max(y1, p[:, 1].max()) + margin_m)  # fmt: skip

    def boundary_points(self, spacing_m: float = 0.5) -> np.ndarray:
        """(M, 2) points every `spacing_m` along every edge of the free water (shores, quays, islands) (m)."""
        free = self.scene.free_water(-self.air_draft_m)
        out = []
        for part in getattr(free, "geoms", [free]):
            for ring in (part.exterior, *part.interiors):
                n = max(int(np.ceil(ring.length / spacing_m)), 4)
                pts = shapely.line_interpolate_point(ring, np.linspace(0.0, ring.length, n, endpoint=False))
                out.append(shapely.get_coordinates(pts))
        return np.vstack(out) if out else np.zeros((0, 2))

    def to_scene(self, name: str = "", bank_height_m: float = 0.0) -> Scene:  # noqa: ARG002 - ChannelScenario's form
        """The scene itself (the arguments of `ChannelScenario.to_scene` do not apply)."""
        return self.scene


def route_of_scenario(scenario: Any, switch_radius_m: float | None = None) -> SceneRoute:
    """The route of a loaded scenario's first vessel: its `route`, else `[goal]`; ValueError when neither.

    `switch_radius_m` defaults to twice the vessel's length (at least 10 m).
    """
    from asvsim.vessels import get_vessel

    spec = scenario.vessels[0]
    route = scenario.route_n if scenario.route_n is not None else scenario.goal_n
    if route is None:
        raise ValueError(f"{scenario.name}: a planner needs a route = [[x, y], ...] or a goal = [x, y] in the scenario")
    waypoints = tuple((float(x), float(y)) for x, y in np.asarray(route, float).reshape(-1, 2))
    eta = spec.eta0_n if spec.eta0_n is not None else (0.0, 0.0, math.atan2(waypoints[0][1], waypoints[0][0]))
    params = get_vessel(spec.type)
    radius = switch_radius_m if switch_radius_m is not None else max(10.0, 2.0 * float(params.length_m))
    air = spec.air_draft_m if spec.air_draft_m is not None else max(1.5, 0.2 * float(params.length_m))
    return SceneRoute(scenario.scene, (float(eta[0]), float(eta[1])), float(eta[2]), waypoints,
                      switch_radius_m=radius, vessel=spec.type, air_draft_m=float(air))  # fmt: skip
