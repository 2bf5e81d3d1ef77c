"""The channel of the ASVSim paper's DWA experiment (section V-B1), as planar geometry.

The paper starts the MilliAmpere at (0, 0) m, sends it through 11 global waypoints to about
(580, 240) m along a channel with vessels moored at its banks, and switches to the next waypoint within
10 m. The paper's map is not published; this module builds a channel of the same extent: the water is the
centreline polyline (start, then the waypoints) buffered by half the channel width, and the moored vessels
are rectangles lying against the banks, reaching (beam - 0.5) m into the water.

All coordinates are world NED (x north, y east) in metres; headings are rad clockwise from north.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon
from shapely.geometry.base import BaseGeometry

from asvsim.planning.obstacle_map import ObstacleMap
from asvsim.world.scene import Scene, SceneObject, SemanticClass

__all__ = ["MooredVessel", "ChannelScenario", "default_channel", "rectangle"]

#: The 11 global waypoints (x_n, y_e) in m, from near (0, 0) to about (580, 240).
PAPER_LIKE_WAYPOINTS_N = (
    (50.0, 0.0),
    (105.0, 8.0),
    (160.0, 25.0),
    (215.0, 50.0),
    (270.0, 80.0),
    (325.0, 115.0),
    (380.0, 150.0),
    (435.0, 185.0),
    (490.0, 212.0),
    (540.0, 230.0),
    (580.0, 240.0),
)


def rectangle(center_n: tuple[float, float], heading_rad: float, length_m: float, width_m: float) -> Polygon:
    """The L x W rectangle centred at ``center_n`` with its long axis along ``heading_rad``."""
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    fwd = np.array([c, s]) * 0.5 * length_m
    stb = np.array([-s, c]) * 0.5 * width_m
    p = np.asarray(center_n, dtype=np.float64)
    return Polygon([p + fwd + stb, p + fwd - stb, p - fwd - stb, p - fwd + stb])


@dataclass(frozen=True)
class MooredVessel:
    """A vessel moored at a bank: centre (m, NED), heading (rad), length and beam (m)."""

    center_n: tuple[float, float]
    heading_rad: float
    length_m: float
    beam_m: float

    def polygon(self) -> Polygon:
        """Its footprint."""
        return rectangle(self.center_n, self.heading_rad, self.length_m, self.beam_m)


@dataclass(frozen=True)
class ChannelScenario:
    """A channel with waypoints and moored vessels.

    Attributes:
        start_n: (x_n, y_e) start position (m).
        start_heading_rad: start heading (rad), toward the first waypoint by default.
        waypoints_n: global path, ((x_n, y_e), ...) in m.
        width_m: channel width (m).
        moored: the moored vessels.
        switch_radius_m: a waypoint counts as reached within this distance (m).
    """

    start_n: tuple[float, float] = (0.0, 0.0)
    start_heading_rad: float = 0.0
    waypoints_n: tuple[tuple[float, float], ...] = PAPER_LIKE_WAYPOINTS_N
    width_m: float = 50.0
    moored: tuple[MooredVessel, ...] = ()
    switch_radius_m: float = 10.0
    _water: list = field(default_factory=list, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.waypoints_n) < 1:
            raise ValueError("waypoints_n: need at least one waypoint")
        if not self.width_m > 0:
            raise ValueError(f"width_m: must be > 0, got {self.width_m!r}")
        if not self.switch_radius_m > 0:
            raise ValueError(f"switch_radius_m: must be > 0, got {self.switch_radius_m!r}")

    @property
    def path_n(self) -> np.ndarray:
        """(P, 2) the start followed by the waypoints (m)."""
        return np.vstack(
            [np.asarray(self.start_n, dtype=np.float64)[None], np.asarray(self.waypoints_n, dtype=np.float64)]
        )

    def water(self) -> Polygon:
        """The water area: the path extended 40 m beyond both ends, buffered by half the width."""
        if not self._water:
            path = self.path_n
            head = path[0] - 40.0 * _unit(path[1] - path[0])
            tail = path[-1] + 40.0 * _unit(path[-1] - path[-2])
            line = LineString(np.vstack([head[None], path, tail[None]]))
            self._water.append(line.buffer(0.5 * self.width_m, cap_style="flat", join_style="round"))
        return self._water[0]

    def obstacles(self) -> BaseGeometry:
        """Union of the moored vessels' footprints."""
        return shapely.union_all([m.polygon() for m in self.moored])

    def bounds_n(self, margin_m: float = 30.0) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the water area grown by ``margin_m``."""
        x0, y0, x1, y1 = self.water().bounds
        return (x0 - margin_m, x1 + margin_m, y0 - margin_m, y1 + margin_m)

    def occupancy(self, resolution_m: float = 0.5) -> ObstacleMap:
        """Everything that is not free water (land, banks, moored vessels) as an :class:`ObstacleMap`."""
        x0, x1, y0, y1 = self.bounds_n()
        n_n = int(np.floor((x1 - x0) / resolution_m)) + 1
        n_e = int(np.floor((y1 - y0) / resolution_m)) + 1
        xs = x0 + resolution_m * np.arange(n_n)
        ys = y0 + resolution_m * np.arange(n_e)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        free = shapely.contains_xy(self.water(), gx, gy)
        if self.moored:
            free &= ~shapely.contains_xy(self.obstacles(), gx, gy)
        return ObstacleMap(occupied=~free, origin_n=np.array([x0, y0]), resolution_m=resolution_m)

    def boundary_points(self, spacing_m: float = 0.5) -> np.ndarray:
        """(M, 2) points every ``spacing_m`` along the banks and the moored vessels' outlines (m)."""
        lines = [self.water().exterior, *[m.polygon().exterior for m in self.moored]]
        out = []
        for ring in lines:
            n = max(int(np.ceil(ring.length / spacing_m)), 4)
            pts = shapely.line_interpolate_point(ring, np.linspace(0.0, ring.length, n, endpoint=False))
            out.append(shapely.get_coordinates(pts))
        return np.vstack(out)

    def to_scene(self, name: str = "channel-dwa", bank_height_m: float = 2.0) -> Scene:
        """The channel as an :class:`asvsim.world.scene.Scene` (for ray-cast sensors such as the radar).

        Objects: ``land`` (the bounds rectangle with the water cut out, ``bank_height_m`` above the
        water, semantic LAND) and ``moored_<i>`` (VESSEL, 3 m freeboard, 1 m draft, static).
        """
        x0, x1, y0, y1 = self.bounds_n()
        outer = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
        water = np.asarray(self.water().exterior.coords)[:-1]
        objects = [
            SceneObject(
                instance_id=0,
                name="land",
                semantic=SemanticClass.LAND,
                footprint_n=outer,
                z_top=-bank_height_m,
                z_bottom=10.0,
                holes_n=(water,),
            )
        ]
        for i, m in enumerate(self.moored):
            objects.append(
                SceneObject(
                    instance_id=i + 1,
                    name=f"moored_{i}",
                    semantic=SemanticClass.VESSEL,
                    footprint_n=np.asarray(m.polygon().exterior.coords)[:-1],
                    z_top=-3.0,
                    z_bottom=1.0,
                )
            )
        return Scene(name=name, objects=tuple(objects), water_n=water, depth=10.0)

    def footprint_collides(self, eta_n: np.ndarray, length_m: float, width_m: float) -> bool:
        """Whether an L x W hull at pose ``eta_n`` = [x_n, y_e, psi] leaves the water or hits a vessel."""
        hull = rectangle((float(eta_n[0]), float(eta_n[1])), float(eta_n[2]), length_m, width_m)
        if not self.water().contains(hull):
            return True
        return bool(self.moored) and hull.intersects(self.obstacles())


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.hypot(v[0], v[1]))
    return v / n if n > 0 else np.array([1.0, 0.0])


def default_channel() -> ChannelScenario:
    """The paper-like channel: 50 m wide, 11 waypoints to (580, 240) m, vessels moored at the banks.

    Eleven moored vessels (20-40 m long, 6-9 m beam) lie along the banks, parallel to the local channel
    direction, alternating between port and starboard; where two are rafted abreast they reach up to
    17.5 m into the water, so the centreline passes within 7.5 m of them and the planner has to leave
    the global path to keep clear.
    """
    base = ChannelScenario()
    path = base.path_n
    half = 0.5 * base.width_m
    # (segment index, fraction along it, side +1 starboard / -1 port, length, beam, rafted abreast)
    layout = [
        (1, 0.5, +1, 30.0, 7.0, 1),
        (2, 0.6, -1, 25.0, 6.0, 2),
        (3, 0.4, +1, 40.0, 8.0, 1),
        (4, 0.7, -1, 30.0, 7.0, 2),
        (5, 0.5, +1, 20.0, 6.0, 1),
        (6, 0.5, -1, 35.0, 9.0, 1),
        (7, 0.4, +1, 30.0, 8.0, 2),
        (8, 0.6, -1, 25.0, 6.0, 1),
    ]
    moored = []
    for seg, frac, side, length, beam, rafted in layout:
        a, b = path[seg], path[seg + 1]
        d = _unit(b - a)
        normal_stb = np.array([-d[1], d[0]])
        heading = float(np.arctan2(d[1], d[0]))
        for row in range(rafted):
            offset = half + 0.5 - (row + 0.5) * beam
            centre = a + frac * (b - a) + side * offset * normal_stb
            moored.append(MooredVessel((float(centre[0]), float(centre[1])), heading, length, beam))
    return ChannelScenario(moored=tuple(moored))
