"""Procedural port channels (the paper's section IV-B, the original's generatePortTerrain/getGoal).

A channel is a seeded random walk of centre-line points: segment k runs from `centre_n[k]` to
`centre_n[k + 1]`, its length drawn from `length_m`, its width from `width_m`, and at every joint the
heading turns by an angle drawn from `angle_deg` (positive = to starboard, clockwise seen from
above, NED). The water is the union of the segments buffered by half their width (round joints and
round ends), the quay wall a ring of `quay_thickness_m` around it, closed at both ends. Optional
rectangular inlets (basins) open off the sides of the channel.

Generation backtracks: each segment gets `tries_per_segment` draws; a draw is rejected when the new
segment comes closer to a distant part of the channel (arc separation along the centre line larger
than 1.5x the clearance) than the two half-widths plus both quay walls. When a segment has no valid
draw left the previous one is redrawn, and so on; after `max_attempts` draws in all the parameters
are reported as impossible in a ValueError that names them.

API
---
    params = PortParams(segments=10, seed=3, width_m=(25.0, 45.0))
    port = generate_port(params)             # PortChannel
    port.scene                               # Scene: quay wall object, water polygon, depth
    port.goal(k)                             # Goal(centre_n, left_n, right_n) for k = 1..segments
    port.start_pose_n                        # (x_n, y_n, psi) at centre_n[0], along segment 0
    port.scene.geometry_hash()               # the same seed gives the same hash

Units: metres and degrees in `PortParams` (as the original's API, which took centimetres: divide
its `mind`/`maxd` by 100), metres and radians everywhere else; world NED frame, the channel starts at
the origin heading north.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon, box
from shapely.geometry.base import BaseGeometry

from asvsim.world.scene import Scene, SceneObject, SemanticClass

_SAMPLE_STEP_M = 2.0  # centre-line sampling for the clearance test
_LOCAL_FACTOR = 1.5  # pairs closer along the path than this x clearance are "local"


@dataclass(frozen=True, kw_only=True)
class PortParams:
    """Parameters of a procedural port channel (validated on construction).

    Attributes:
        segments: number of segments (= number of goals), >= 1.
        seed: seed of the numpy Generator that draws everything.
        length_m: (min, max) segment length, metres (original default 30-60 m).
        angle_deg: (min, max) turn between consecutive segments, degrees, within [-90, 90].
        width_m: (min, max) channel width, metres.
        inlets: number of rectangular basins off the channel sides, >= 0.
        inlet_depth_m: (min, max) how far a basin reaches from the channel edge, metres.
        inlet_width_m: (min, max) basin opening along the channel, metres.
        quay_thickness_m: thickness of the quay wall ring, metres (> 0).
        quay_height_m: quay top above the water, metres (> 0).
        depth_m: water depth in the channel, metres (> 0).
        tries_per_segment: draws per segment before backtracking, >= 1.
        max_attempts: total draws before giving up with a ValueError, >= 1.
    """

    segments: int = 10
    seed: int = 0
    length_m: tuple[float, float] = (30.0, 60.0)
    angle_deg: tuple[float, float] = (-45.0, 45.0)
    width_m: tuple[float, float] = (25.0, 45.0)
    inlets: int = 0
    inlet_depth_m: tuple[float, float] = (15.0, 30.0)
    inlet_width_m: tuple[float, float] = (15.0, 30.0)
    quay_thickness_m: float = 3.0
    quay_height_m: float = 2.0
    depth_m: float = 10.0
    tries_per_segment: int = 20
    max_attempts: int = 4000

    def __post_init__(self) -> None:
        def rng_field(name: str, lo_allowed: float, hi_allowed: float = math.inf) -> None:
            v = getattr(self, name)
            if len(v) != 2 or not all(isinstance(x, (int, float)) and math.isfinite(x) for x in v):
                raise ValueError(f"pcg {name}: must be (min, max) finite numbers, got {v!r}")
            lo, hi = float(v[0]), float(v[1])
            if lo > hi:
                raise ValueError(f"pcg {name}: min {lo} > max {hi}")
            if lo < lo_allowed or hi > hi_allowed:
                raise ValueError(f"pcg {name}: ({lo}, {hi}) outside the allowed range [{lo_allowed}, {hi_allowed}]")
            object.__setattr__(self, name, (lo, hi))

        counts = (("segments", 1, 1000), ("inlets", 0, 100), ("tries_per_segment", 1, 10_000),
                  ("max_attempts", 1, 1_000_000))  # fmt: skip
        for name, lo, hi in counts:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= hi:
                raise ValueError(f"pcg {name}: must be an integer in [{lo}, {hi}], got {v!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or not 0 <= self.seed < 2**63:
            raise ValueError(f"pcg seed: must be an integer in [0, 2**63), got {self.seed!r}")
        rng_field("length_m", 1e-3, 10_000.0)
        rng_field("angle_deg", -90.0, 90.0)
        rng_field("width_m", 1e-3, 2_000.0)
        rng_field("inlet_depth_m", 1e-3, 2_000.0)
        rng_field("inlet_width_m", 1e-3, 2_000.0)
        for name, top in (("quay_thickness_m", 100.0), ("quay_height_m", 100.0), ("depth_m", 11_000.0)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 < v <= top):
                raise ValueError(f"pcg {name}: must be in (0, {top:g}] m, got {v!r}")


@dataclass(frozen=True)
class Goal:
    """Goal of one channel section: the centre-line point and its gate across the channel.

    All (2,) world NED (x_n, y_n), metres; `left_n`/`right_n` lie on the port/starboard quay edge
    seen travelling along the channel.
    """

    centre_n: np.ndarray
    left_n: np.ndarray
    right_n: np.ndarray


@dataclass(frozen=True, eq=False)
class PortChannel:
    """A generated channel.

    Attributes:
        params: what it was generated from.
        centre_n: (segments + 1, 2) centre-line points, world NED, metres.
        widths_m: (segments,) width of each segment, metres.
        headings_rad: (segments,) heading of each segment (clockwise from north), rad.
        inlets: the basin polygons (world NED), in generation order.
        scene: the world (quay wall object, water polygon = channel + basins, constant depth).
        attempts: draws it took (a measure of how hard the parameters were).
    """

    params: PortParams
    centre_n: np.ndarray
    widths_m: np.ndarray
    headings_rad: np.ndarray
    inlets: tuple[Polygon, ...]
    scene: Scene
    attempts: int
    channel_polygon: Polygon = field(repr=False)

    @property
    def segments(self) -> int:
        """Number of segments (and goals)."""
        return len(self.widths_m)

    @property
    def length_m(self) -> float:
        """Centre-line length, metres."""
        return float(np.sum(np.hypot(*np.diff(self.centre_n, axis=0).T)))

    @property
    def start_pose_n(self) -> np.ndarray:
        """(x_n, y_n, psi): the first centre-line point, heading along the first segment."""
        return np.array([self.centre_n[0, 0], self.centre_n[0, 1], self.headings_rad[0]])

    def goal(self, k: int) -> Goal:
        """The goal of section k = 1..segments: centre-line point k and its gate points."""
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= self.segments:
            raise ValueError(f"goal k: must be an integer in 1..{self.segments}, got {k!r}")
        c = self.centre_n[k]
        if k < self.segments:  # bisector of the joint between segments k-1 and k (0-based)
            a, b = self.headings_rad[k - 1], self.headings_rad[k]
            psi = a + 0.5 * math.remainder(b - a, 2 * math.pi)
            half = 0.5 * min(self.widths_m[k - 1], self.widths_m[k])
        else:
            psi = self.headings_rad[k - 1]
            half = 0.5 * self.widths_m[k - 1]
        starboard = np.array([-math.sin(psi), math.cos(psi)])
        return Goal(c.copy(), c - half * starboard, c + half * starboard)

    def goals(self) -> list[Goal]:
        """goal(1) .. goal(segments)."""
        return [self.goal(k) for k in range(1, self.segments + 1)]

    def summary(self) -> dict:
        """What `asvsim pcg --json` prints."""
        return {
            "hash": self.scene.geometry_hash(),
            "goals": [[float(g.centre_n[0]), float(g.centre_n[1])] for g in self.goals()],
            "min_width_m": float(self.widths_m.min()),
            "max_width_m": float(self.widths_m.max()),
            "length_m": self.length_m,
        }


def _samples(p0: np.ndarray, p1: np.ndarray, s0: float) -> tuple[np.ndarray, np.ndarray]:
    """Points along p0->p1 every ~_SAMPLE_STEP_M (both ends included) and their arc length."""
    L = float(np.hypot(*(p1 - p0)))
    n = max(2, int(math.ceil(L / _SAMPLE_STEP_M)) + 1)
    t = np.linspace(0.0, 1.0, n)
    return p0 + t[:, None] * (p1 - p0), s0 + t * L


class _Walk:
    """Centre-line state during the backtracking search."""

    def __init__(self) -> None:
        self.points = [np.zeros(2)]
        self.headings: list[float] = []
        self.widths: list[float] = []
        self.arc = [0.0]
        self.samples: list[tuple[np.ndarray, np.ndarray, float]] = []  # (pts, s, half-width)

    def fits(self, pts: np.ndarray, s: np.ndarray, half: float, wall: float) -> bool:
        for q, sq, hq in self.samples:
            clear = half + hq + 2.0 * wall
            d = np.hypot(pts[:, None, 0] - q[None, :, 0], pts[:, None, 1] - q[None, :, 1])
            far = np.abs(s[:, None] - sq[None, :]) > _LOCAL_FACTOR * clear
            if np.any(far & (d < clear)):
                return False
        return True


def generate_port(params: PortParams | None = None, **kwargs: object) -> PortChannel:
    """Generate a port channel from `params` (or `PortParams(**kwargs)`); deterministic in the seed.

    Raises:
        ValueError: for invalid parameters (naming the field), or when no channel was found within
            `max_attempts` draws (naming the parameters that make it impossible).
    """
    if params is None:
        params = PortParams(**kwargs)  # type: ignore[arg-type]
    elif kwargs:
        raise ValueError("generate_port: give either params or keyword arguments, not both")
    p = params
    rng = np.random.default_rng(p.seed)
    wall = p.quay_thickness_m
    walk = _Walk()
    tries = [0]  # draws used for the segment being placed, one counter per depth
    attempts = 0
    while len(walk.widths) < p.segments:
        if attempts >= p.max_attempts:
            raise ValueError(
                f"pcg: no channel without self-intersection found in {p.max_attempts} draws for "
                f"segments={p.segments}, angle_deg={p.angle_deg}, length_m={p.length_m}, "
                f"width_m={p.width_m}, quay_thickness_m={p.quay_thickness_m} (seed {p.seed}); "
                "use fewer segments, a turn range around 0, longer segments or narrower widths"
            )
        k = len(walk.widths)
        if tries[-1] >= p.tries_per_segment:
            if k == 0:
                raise ValueError(f"pcg: the first segment cannot be placed with width_m={p.width_m}")
            # Backtrack: drop the last placed segment and redraw it.
            tries.pop()
            walk.points.pop()
            walk.headings.pop()
            walk.widths.pop()
            walk.arc.pop()
            walk.samples.pop()
            continue
        tries[-1] += 1
        attempts += 1
        turn = 0.0 if k == 0 else math.radians(rng.uniform(*p.angle_deg))
        length = rng.uniform(*p.length_m)
        width = rng.uniform(*p.width_m)
        psi = math.remainder((walk.headings[-1] if k else 0.0) + turn, 2 * math.pi)
        p0 = walk.points[-1]
        p1 = p0 + length * np.array([math.cos(psi), math.sin(psi)])
        pts, s = _samples(p0, p1, walk.arc[-1])
        if not walk.fits(pts, s, 0.5 * width, wall):
            continue
        walk.points.append(p1)
        walk.headings.append(psi)
        walk.widths.append(width)
        walk.arc.append(float(s[-1]))
        walk.samples.append((pts, s, 0.5 * width))
        tries.append(0)

    centre = np.array(walk.points)
    widths = np.array(walk.widths)
    headings = np.array(walk.headings)
    channel = shapely.union_all(
        [LineString(centre[i : i + 2]).buffer(0.5 * widths[i], quad_segs=16) for i in range(p.segments)]
    )
    inlets, attempts = _place_inlets(p, rng, centre, widths, headings, channel, attempts)
    water = shapely.union_all([channel, *inlets]) if inlets else channel
    water = _as_polygon(water)
    outer = _as_polygon(water.buffer(wall, quad_segs=4, join_style="mitre"))
    quay = SceneObject(
        instance_id=1,
        name="quay_wall",
        semantic=SemanticClass.QUAY_WALL,
        footprint_n=np.asarray(outer.exterior.coords)[:-1],
        z_top=-p.quay_height_m,
        z_bottom=p.depth_m + 1.0,
        holes_n=(np.asarray(water.exterior.coords)[:-1],),
    )
    scene = Scene(
        name=f"pcg_port_seed{p.seed}",
        objects=(quay,),
        water_n=np.asarray(water.exterior.coords)[:-1],
        depth=p.depth_m,
        metadata={"generator": "asvsim.world.pcg", "seed": int(p.seed), "segments": p.segments},
    )
    return PortChannel(p, centre, widths, headings, tuple(inlets), scene, attempts, channel)


def _as_polygon(g: BaseGeometry) -> Polygon:
    """The single polygon of `g`, holes dropped (a channel encloses no island by construction)."""
    if g.geom_type == "MultiPolygon":
        g = max(g.geoms, key=lambda q: q.area)
    return Polygon(g.exterior.coords)


def _place_inlets(
    p: PortParams,
    rng: np.random.Generator,
    centre: np.ndarray,
    widths: np.ndarray,
    headings: np.ndarray,
    channel: Polygon,
    attempts: int,
) -> tuple[list[Polygon], int]:
    """Rectangular basins off random segment sides, clear of the rest of the channel."""
    inlets: list[Polygon] = []
    wall = p.quay_thickness_m
    while len(inlets) < p.inlets:
        if attempts >= p.max_attempts:
            raise ValueError(
                f"pcg: could not place inlets={p.inlets} (inlet_depth_m={p.inlet_depth_m}, "
                f"inlet_width_m={p.inlet_width_m}) along segments={p.segments} in {p.max_attempts} draws"
            )
        attempts += 1
        k = int(rng.integers(0, p.segments))
        side = 1.0 if rng.random() < 0.5 else -1.0
        depth = rng.uniform(*p.inlet_depth_m)
        opening = rng.uniform(*p.inlet_width_m)
        seg_len = float(np.hypot(*(centre[k + 1] - centre[k])))
        if opening > seg_len - 2.0 * wall:
            continue
        along = rng.uniform(0.5 * opening + wall, seg_len - 0.5 * opening - wall)
        half_w = 0.5 * widths[k]
        # Basin rectangle in the segment frame (x along, y to starboard), from the channel centre
        # line out to the channel edge + depth, then into the world.
        rect = np.array(box(along - 0.5 * opening, 0.0, along + 0.5 * opening, half_w + depth).exterior.coords)
        rect[:, 1] *= side
        c, s = math.cos(headings[k]), math.sin(headings[k])
        world = np.c_[centre[k, 0] + c * rect[:, 0] - s * rect[:, 1], centre[k, 1] + s * rect[:, 0] + c * rect[:, 1]]
        basin = Polygon(world)
        outer_part = basin.difference(channel)
        # The basin (with its walls) must not reach other water: everything beyond its own opening.
        others = [
            channel.difference(LineString(centre[k : k + 2]).buffer(half_w + 1e-6, cap_style="flat")),
            *inlets,
        ]
        clash = outer_part.buffer(2.0 * wall)
        if any(clash.intersects(o) for o in others if not o.is_empty):
            continue
        inlets.append(basin)
    return inlets, attempts
