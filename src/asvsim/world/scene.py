"""Scene model: every object has a semantic class, an instance id and a name.

Frames: world NED from the scenario origin (x north, y east, z down), metres. Heights above the
water surface are therefore *negative* z: a 10 m high quay building spans z in [-10, 0]. The water
surface is z = 0.

This module holds the value types that the sensors and renderers read. The example worlds
(`asvsim.world.environments`), procedural channels (`asvsim.world.pcg`) and traffic build `Scene`
values.

API summary
-----------
- `SceneObject`: one object, 2.5-D: a footprint polygon (optionally with holes) in (x_n, y_n) and a
  z-range `[z_top, z_bottom]` (z_top <= z_bottom, NED). Land and quays reach below the water
  (z_bottom > 0); a bridge deck floats above it (z_bottom < 0: its underside is `-z_bottom` metres
  above the water, i.e. the clearance); piers are their own objects under the deck.
- `Bathymetry`: a depth grid (metres, positive down) with bilinear `depth_at(xy_n)`.
- `Scene`: frozen value: `name`, `objects` (tuple of SceneObject, `objects[i]` is what
  `TriangleMesh.object_index == i` refers to), `water_n` (outline of the water area, (P, 2)),
  `depth` (constant metres or a `Bathymetry`), `metadata` (free dict, e.g. PCG goals).
    - `scene.depth_at(xy_n) -> (N,)` water depth in metres at world points.
    - `scene.static_mesh() -> TriangleMesh`: every static object extruded to a closed prism
      (top cap, bottom cap, walls), outward normals; cached. Water is not part of it (LiDAR sees no
      water); `scene.water_mesh()` gives the water surface as a flat mesh at z = 0 (object index -1,
      the object `scene.water_object()`: name "water", class WATER, instance id 0).
    - `scene.geometry_hash() -> str`: sha256 hex of the geometry rounded to millimetres (stable
      across runs, machines and Python versions; object names are not part of it).
    - `scene.object_by_name(name)`, `scene.object_by_id(instance_id)`, `scene.polygon(i)`,
      `scene.water_polygon()`, `scene.free_water(max_z=0.0)`: the water area minus every footprint
      that reaches below `max_z` (what a hull with air draft `-max_z` may not enter).
    - `scene.with_objects(extra)`: a new scene with more objects (fresh ids after the current ones).
- `hull_footprint(length, beam, eta_n, shape)`: the hull outline (N, P, 2) of vessels at poses.
- `hull_mesh(length, beam, height, eta_n, draft, object_index)`: a closed hull prism at a pose for
  the sensors (z from `-height` above the water down to `draft`).
- `extrude(footprint, z_top, z_bottom, object_index, holes)`: the prism mesh of one footprint.

Triangle winding: for every triangle (a, b, c) the normal `cross(b - a, c - a)`, computed on the
NED coordinates, points out of the solid; the mesh of a closed prism has positive signed volume.
"""

from __future__ import annotations

import enum
import hashlib
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import Any, Literal

import numpy as np
import shapely
from shapely.geometry import Polygon


class SemanticClass(enum.IntEnum):
    """Semantic class of a scene object (also the class id written into datasets)."""

    UNKNOWN = 0
    WATER = 1
    SKY = 2
    LAND = 3
    QUAY_WALL = 4
    BUILDING = 5
    BRIDGE = 6
    PIER = 7
    BUOY = 8
    VESSEL = 9
    VEGETATION = 10
    CRANE = 11
    LOCK = 12
    JETTY = 13


@dataclass(frozen=True)
class TriangleMesh:
    """A triangle soup in the world NED frame.

    Attributes:
        vertices_n: (V, 3) float64 vertex positions, world NED, metres.
        triangles: (T, 3) int32 vertex indices; `cross(v1 - v0, v2 - v0)` on the NED coordinates
            points outward (counter-clockwise seen from outside on a north-up, east-right map).
        object_index: (T,) int32 index of the owning object in `Scene.objects`.
    """

    vertices_n: np.ndarray
    triangles: np.ndarray
    object_index: np.ndarray

    @staticmethod
    def empty() -> TriangleMesh:
        """A mesh with no triangles."""
        return TriangleMesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32), np.zeros((0,), dtype=np.int32))

    @staticmethod
    def concatenate(meshes: list[TriangleMesh]) -> TriangleMesh:
        """Join meshes, re-indexing the triangles (object indices are kept as given)."""
        if not meshes:
            return TriangleMesh.empty()
        offsets = np.cumsum([0] + [len(m.vertices_n) for m in meshes[:-1]])
        return TriangleMesh(
            np.concatenate([m.vertices_n for m in meshes]),
            np.concatenate([m.triangles + o for m, o in zip(meshes, offsets, strict=True)]).astype(np.int32),
            np.concatenate([m.object_index for m in meshes]).astype(np.int32),
        )


@dataclass(frozen=True)
class SceneObject:
    """One named object of the scene.

    Attributes:
        instance_id: unique non-negative id within the scene (segmentation id).
        name: unique name (what AirSim calls the object / segmentation name).
        semantic: semantic class.
        footprint_n: (P, 2) polygon outline in world NED (x, y), metres, counter-clockwise in
            (north, east) coordinates is not required; empty for objects without a footprint.
        z_top: z of the top surface (NED, negative is above water), metres.
        z_bottom: z of the bottom surface, metres.
        static: False for objects that move (vessels, traffic).
        holes_n: inner rings of the footprint (each (H, 2)), e.g. the lake cut out of the shore.
        albedo: linear RGB colour for the cameras where the object has its own (a red or green
            buoy from a chart); None: the class colour.
    """

    instance_id: int
    name: str
    semantic: SemanticClass
    footprint_n: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    z_top: float = 0.0
    z_bottom: float = 0.0
    static: bool = True
    holes_n: tuple[np.ndarray, ...] = ()
    albedo: tuple[float, float, float] | None = None

    def polygon(self) -> Polygon:
        """The footprint as a shapely polygon (with holes), world NED (x, y), metres."""
        return Polygon(np.asarray(self.footprint_n, dtype=float), [np.asarray(h, float) for h in self.holes_n])

    def reaches_below(self, z: float) -> bool:
        """True if the object occupies some depth below the NED level `z` (z_bottom > z)."""
        return self.z_bottom > z

    def overlaps_z(self, z_top: float, z_bottom: float) -> bool:
        """True if the open z-interval (z_top, z_bottom) of something else overlaps this object's."""
        return self.z_top < z_bottom and z_top < self.z_bottom


@dataclass(frozen=True, eq=False)
class Bathymetry:
    """Water depth on a regular grid (bilinear in between, clamped to the edge outside).

    Attributes:
        origin_n: (x_n, y_n) of grid node [0, 0], metres.
        cell_m: grid spacing, metres (> 0), the same along x and y.
        depth_m: (nx, ny) depth below the surface, metres, >= 0; row i is x = origin_x + i * cell_m,
            column j is y = origin_y + j * cell_m.
    """

    origin_n: tuple[float, float]
    cell_m: float
    depth_m: np.ndarray

    def __post_init__(self) -> None:
        d = np.asarray(self.depth_m, dtype=float)
        if d.ndim != 2 or min(d.shape) < 2:
            raise ValueError(f"bathymetry depth_m: must be a 2-D grid of at least 2x2, got shape {d.shape}")
        if not np.all(np.isfinite(d)) or np.any(d < 0):
            raise ValueError("bathymetry depth_m: every value must be finite and >= 0 metres")
        if not (self.cell_m > 0 and math.isfinite(self.cell_m)):
            raise ValueError(f"bathymetry cell_m: must be > 0, got {self.cell_m}")
        object.__setattr__(self, "depth_m", d)

    def depth_at(self, xy_n: np.ndarray) -> np.ndarray:
        """Depth (metres) at points `xy_n` (..., 2), world NED."""
        xy = np.asarray(xy_n, dtype=float)
        nx, ny = self.depth_m.shape
        fx = np.clip((xy[..., 0] - self.origin_n[0]) / self.cell_m, 0.0, nx - 1.0)
        fy = np.clip((xy[..., 1] - self.origin_n[1]) / self.cell_m, 0.0, ny - 1.0)
        i0 = np.minimum(np.floor(fx).astype(int), nx - 2)
        j0 = np.minimum(np.floor(fy).astype(int), ny - 2)
        tx, ty = fx - i0, fy - j0
        d = self.depth_m
        return (
            d[i0, j0] * (1 - tx) * (1 - ty)
            + d[i0 + 1, j0] * tx * (1 - ty)
            + d[i0, j0 + 1] * (1 - tx) * ty
            + d[i0 + 1, j0 + 1] * tx * ty
        )


def _ring_ccw(ring: np.ndarray) -> np.ndarray:
    """The ring (P, 2) without a repeated closing point, counter-clockwise in (x, y) math sense."""
    r = np.asarray(ring, dtype=float)
    if len(r) > 1 and np.allclose(r[0], r[-1]):
        r = r[:-1]
    x, y = r[:, 0], r[:, 1]
    area2 = np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)
    return r if area2 > 0 else r[::-1]


def extrude(
    footprint_n: np.ndarray,
    z_top: float,
    z_bottom: float,
    object_index: int = 0,
    holes_n: Sequence[np.ndarray] = (),
) -> TriangleMesh:
    """A closed prism: the footprint polygon (with holes) extruded from z_top to z_bottom (NED).

    Caps are triangulated by a constrained Delaunay triangulation (non-convex outlines and holes
    work); every triangle's normal points outward (see the module docstring).
    """
    if not z_top < z_bottom:
        raise ValueError(f"extrude: z_top ({z_top}) must be < z_bottom ({z_bottom}) (NED, z down)")
    outer = _ring_ccw(footprint_n)
    holes = [_ring_ccw(h)[::-1] for h in holes_n]  # holes clockwise: walls face into the hole
    poly = Polygon(outer, holes)
    if not poly.is_valid or poly.area <= 0:
        raise ValueError("extrude: footprint is not a valid polygon with positive area")
    tris = np.array(
        [np.asarray(t.exterior.coords)[:3] for t in shapely.constrained_delaunay_triangles(poly).geoms]
    ).reshape(-1, 3, 2)
    # Orient every cap triangle clockwise in (x, y): its NED normal is then -z (up) at the top.
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    ccw = cross > 0
    tris[ccw] = tris[ccw][:, [0, 2, 1]]
    nt = len(tris)
    top = np.concatenate([tris.reshape(-1, 2), np.full((3 * nt, 1), z_top)], axis=1)
    bot = np.concatenate([tris[:, [0, 2, 1]].reshape(-1, 2), np.full((3 * nt, 1), z_bottom)], axis=1)
    verts = [top, bot]
    faces = [np.arange(3 * nt).reshape(-1, 3), 3 * nt + np.arange(3 * nt).reshape(-1, 3)]
    base = 6 * nt
    for ring in [outer, *holes]:
        p = len(ring)
        q = np.roll(ring, -1, axis=0)
        # For an edge p->q of a ring with the solid on its left (outer ccw, holes cw), the outward
        # side is the right. Quad corners: p_top, q_top, q_bottom, p_bottom.
        quad = np.stack(
            [
                np.c_[ring, np.full(p, z_top)],
                np.c_[q, np.full(p, z_top)],
                np.c_[q, np.full(p, z_bottom)],
                np.c_[ring, np.full(p, z_bottom)],
            ],
            axis=1,
        ).reshape(-1, 3)
        idx = base + 4 * np.arange(p)[:, None]
        faces.append(np.concatenate([idx + [0, 1, 2], idx + [0, 2, 3]]))
        verts.append(quad)
        base += 4 * p
    v = np.concatenate(verts)
    f = np.concatenate(faces).astype(np.int32)
    return TriangleMesh(v, f, np.full(len(f), object_index, dtype=np.int32))


HullShape = Literal["hull", "box"]


def _hull_outline_b(length: float, beam: float, shape: HullShape) -> np.ndarray:
    """Hull outline in the body frame (x fwd, y starboard), metres, (P, 2), ccw in (x, y)."""
    hl, hb = 0.5 * length, 0.5 * beam
    if shape == "box":
        return np.array([[-hl, -hb], [hl, -hb], [hl, hb], [-hl, hb]])
    if shape == "hull":
        shoulder = hl - 0.25 * length  # the bow tapers over the front quarter of the length
        return np.array([[-hl, -hb], [shoulder, -hb], [hl, 0.0], [shoulder, hb], [-hl, hb]])
    raise ValueError(f"hull shape: {shape!r} is not one of 'hull', 'box'")


def hull_footprint(length: float, beam: float, eta_n: np.ndarray, shape: HullShape = "hull") -> np.ndarray:
    """Hull outline(s) in world NED at pose(s) `eta_n` ((3,) or (N, 3): x_n, y_n, psi).

    Returns (P, 2) for one pose or (N, P, 2) for N poses, metres. "hull" has a pointed bow over the
    front quarter; "box" is the length x beam rectangle.
    """
    if not (length > 0 and beam > 0):
        raise ValueError(f"hull: length and beam must be > 0, got {length}, {beam}")
    eta = np.asarray(eta_n, dtype=float)
    single = eta.ndim == 1
    eta = np.atleast_2d(eta)
    o = _hull_outline_b(length, beam, shape)
    c, s = np.cos(eta[:, 2])[:, None], np.sin(eta[:, 2])[:, None]
    x = eta[:, 0:1] + c * o[:, 0] - s * o[:, 1]
    y = eta[:, 1:2] + s * o[:, 0] + c * o[:, 1]
    out = np.stack([x, y], axis=-1)
    return out[0] if single else out


@lru_cache(maxsize=64)
def _outline_b(length: float, beam: float, shape: HullShape) -> tuple[tuple[float, float], ...]:
    """`_hull_outline_b`'s points as Python floats, kept for each size and shape."""
    return tuple((float(x), float(y)) for x, y in _hull_outline_b(length, beam, shape).tolist())


def hull_footprints(sizes_m: Sequence[tuple[float, float]], eta_n: np.ndarray, shape: HullShape = "hull") -> np.ndarray:
    """Outlines (N, P, 2) of N hulls of (length, beam) `sizes_m` (m) at poses `eta_n` ((N, 3): x_n, y_n, psi).

    Row k is `hull_footprint(*sizes_m[k], eta_n[k], shape)`, the same operations on each value
    (so the same bits), for N hulls of different sizes in one pass; world NED, metres.
    """
    for length, beam in sizes_m:
        if not (length > 0 and beam > 0):
            raise ValueError(f"hull: length and beam must be > 0, got {length}, {beam}")
    eta = np.asarray(eta_n, dtype=float).reshape(-1, 3)
    cos, sin = np.cos(eta[:, 2]).tolist(), np.sin(eta[:, 2]).tolist()  # as `hull_footprint` has them
    rows = []
    for (length, beam), (x, y, _), c, s in zip(sizes_m, eta.tolist(), cos, sin, strict=True):
        # Python floats: the same IEEE operations, in the same order, as `hull_footprint`'s arrays
        rows += [(x + c * ox - s * oy, y + s * ox + c * oy) for ox, oy in _outline_b(float(length), float(beam), shape)]
    return np.array(rows, dtype=float).reshape(len(eta), -1, 2)


def hull_mesh(
    length: float,
    beam: float,
    height: float,
    eta_n: np.ndarray,
    draft: float = 0.0,
    object_index: int = 0,
    shape: HullShape = "hull",
) -> TriangleMesh:
    """A closed hull prism at pose `eta_n` (3,).

    It reaches from `height` metres above the water (z = -height) down to `draft` metres below it
    (z = draft). Convex outline, fan-triangulated caps.
    """
    if not height > -draft:
        raise ValueError(f"hull_mesh: height ({height}) + draft ({draft}) must be > 0")
    ring = hull_footprint(length, beam, eta_n, shape)  # ccw in (x, y) for any heading
    p = len(ring)
    fan = np.array([[0, i + 1, i] for i in range(1, p - 1)])  # clockwise -> top normal up
    top = np.c_[ring, np.full(p, -height)]
    bot = np.c_[ring, np.full(p, draft)]
    faces = [fan, p + fan[:, [0, 2, 1]]]
    for i in range(p):
        j = (i + 1) % p
        faces.append(np.array([[i, j, p + j], [i, p + j, p + i]]))
    f = np.concatenate(faces).astype(np.int32)
    return TriangleMesh(np.concatenate([top, bot]), f, np.full(len(f), object_index, dtype=np.int32))


def _q(a: Any, scale: float = 1000.0) -> bytes:
    """Little-endian int64 bytes of `a` rounded to 1/scale (millimetres for metres)."""
    return np.round(np.asarray(a, dtype=float) * scale).astype("<i8").tobytes()


@dataclass(frozen=True, eq=False)
class Scene:
    """A world: static objects, water area and depth. See the module docstring for the API.

    Attributes:
        name: scenario / world name.
        objects: the objects; `objects[i].instance_id` need not equal i, but ids are unique.
        water_n: (P, 2) outline of the water area, world NED (x, y), metres.
        depth: water depth, metres: a constant (may be `inf` for deep water) or a `Bathymetry`.
        metadata: free-form extras (e.g. "goals" of a procedural channel); not part of the hash.
    """

    name: str
    objects: tuple[SceneObject, ...]
    water_n: np.ndarray
    depth: float | Bathymetry = math.inf
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "objects", tuple(self.objects))
        object.__setattr__(self, "water_n", np.asarray(self.water_n, dtype=float).reshape(-1, 2))
        ids = [o.instance_id for o in self.objects]
        names = [o.name for o in self.objects]
        if len(set(ids)) != len(ids):
            raise ValueError(f"scene {self.name!r}: instance ids must be unique")
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"scene {self.name!r}: object names must be unique, repeated: {dup}")
        if isinstance(self.depth, (int, float)) and not self.depth > 0:
            raise ValueError(f"scene {self.name!r}: depth must be > 0 metres, got {self.depth}")

    # --- look-ups -------------------------------------------------------------------------
    @cached_property
    def _by_name(self) -> dict[str, int]:
        return {o.name: i for i, o in enumerate(self.objects)}

    @cached_property
    def _by_id(self) -> dict[int, int]:
        return {o.instance_id: i for i, o in enumerate(self.objects)}

    def object_by_name(self, name: str) -> SceneObject:
        """The object called `name` (KeyError naming the known objects otherwise)."""
        try:
            return self.objects[self._by_name[name]]
        except KeyError:
            raise KeyError(f"scene {self.name!r} has no object {name!r}") from None

    def object_by_id(self, instance_id: int) -> SceneObject:
        """The object with this instance id."""
        try:
            return self.objects[self._by_id[instance_id]]
        except KeyError:
            raise KeyError(f"scene {self.name!r} has no object with id {instance_id}") from None

    def index_of(self, name: str) -> int:
        """Index in `objects` (and `TriangleMesh.object_index`) of the object called `name`."""
        return self._by_name[name]

    @property
    def next_instance_id(self) -> int:
        """One more than the largest instance id (where dynamic objects start numbering)."""
        return max((o.instance_id for o in self.objects), default=0) + 1

    # --- 2-D geometry ---------------------------------------------------------------------
    @cached_property
    def polygons(self) -> tuple[Polygon, ...]:
        """Footprint polygons of `objects`, same order."""
        return tuple(o.polygon() for o in self.objects)

    def polygon(self, i: int) -> Polygon:
        """Footprint polygon of `objects[i]`."""
        return self.polygons[i]

    def water_polygon(self) -> Polygon:
        """The water area as a shapely polygon."""
        return self._water_polygon

    @cached_property
    def _water_polygon(self) -> Polygon:
        return Polygon(self.water_n)

    def free_water(self, max_z: float = 0.0) -> Any:
        """Water area minus the footprints of static objects reaching below NED z `max_z`.

        With `max_z = -air_draft` this is where a hull of that air draft fits (bridges with more
        clearance do not block it).
        """
        blocking = [p for o, p in zip(self.objects, self.polygons, strict=True) if o.static and o.reaches_below(max_z)]
        return self.water_polygon().difference(shapely.union_all(blocking)) if blocking else self.water_polygon()

    @property
    def bounds_n(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) over the water and every footprint, metres."""
        pts = [self.water_n] + [np.asarray(o.footprint_n).reshape(-1, 2) for o in self.objects]
        allp = np.concatenate([p for p in pts if len(p)])
        return (
            float(allp[:, 0].min()),
            float(allp[:, 1].min()),
            float(allp[:, 0].max()),
            float(allp[:, 1].max()),
        )

    # --- depth ----------------------------------------------------------------------------
    def depth_at(self, xy_n: np.ndarray) -> np.ndarray:
        """Water depth (metres, >= 0, possibly inf) at world points `xy_n` (..., 2)."""
        xy = np.asarray(xy_n, dtype=float)
        if isinstance(self.depth, Bathymetry):
            return self.depth.depth_at(xy)
        return np.full(xy.shape[:-1], float(self.depth))

    # --- meshes ---------------------------------------------------------------------------
    def static_mesh(self) -> TriangleMesh:
        """Every static object extruded to a closed prism; `object_index` indexes `objects`."""
        return self._static_mesh

    @cached_property
    def _static_mesh(self) -> TriangleMesh:
        meshes = [
            extrude(o.footprint_n, o.z_top, o.z_bottom, i, o.holes_n)
            for i, o in enumerate(self.objects)
            if o.static and len(o.footprint_n) >= 3 and o.z_top < o.z_bottom
        ]
        return TriangleMesh.concatenate(meshes)

    def water_object(self) -> SceneObject:
        """The water surface as an object.

        Name "water", class WATER, instance id 0 (the builders number real objects from 1), footprint
        `water_n`, z = 0; its mesh is `water_mesh()`.
        """
        return SceneObject(0, "water", SemanticClass.WATER, self.water_n, 0.0, 0.0, True)

    def water_mesh(self) -> TriangleMesh:
        """The water surface (z = 0) as upward-facing triangles, object index -1."""
        poly = self.water_polygon()
        tris = np.array(
            [np.asarray(t.exterior.coords)[:3] for t in shapely.constrained_delaunay_triangles(poly).geoms]
        ).reshape(-1, 3, 2)
        a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
        cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        tris[cross > 0] = tris[cross > 0][:, [0, 2, 1]]
        v = np.c_[tris.reshape(-1, 2), np.zeros(3 * len(tris))]
        f = np.arange(len(v), dtype=np.int32).reshape(-1, 3)
        return TriangleMesh(v, f, np.full(len(f), -1, dtype=np.int32))

    # --- identity -------------------------------------------------------------------------
    def geometry_hash(self) -> str:
        """sha256 hex digest of the geometry rounded to mm (classes, z-ranges, outlines, water, depth)."""
        return self._hash

    @cached_property
    def _hash(self) -> str:
        h = hashlib.sha256(b"asvsim-scene-v1")
        h.update(_q(self.water_n))
        if isinstance(self.depth, Bathymetry):
            h.update(b"grid" + _q(self.depth.origin_n) + _q(self.depth.cell_m) + _q(self.depth.depth_m.shape, 1))
            h.update(_q(self.depth.depth_m, 100.0))
        else:
            h.update(b"const" + (b"inf" if math.isinf(self.depth) else _q(self.depth, 100.0)))
        for o in self.objects:
            h.update(b"obj" + _q([int(o.semantic), int(o.static)], 1) + _q([o.z_top, o.z_bottom]))
            h.update(_q(o.footprint_n))
            for hole in o.holes_n:
                h.update(b"hole" + _q(hole))
        return h.hexdigest()

    # --- building ---------------------------------------------------------------------------
    def with_objects(self, extra: Iterable[SceneObject], renumber: bool = True) -> Scene:
        """A new scene with `extra` objects appended (ids renumbered after the current ones)."""
        extra = list(extra)
        if renumber:
            start = self.next_instance_id
            extra = [_replace_id(o, start + k) for k, o in enumerate(extra)]
        return Scene(self.name, self.objects + tuple(extra), self.water_n, self.depth, dict(self.metadata))


def _replace_id(o: SceneObject, instance_id: int) -> SceneObject:
    from dataclasses import replace

    return replace(o, instance_id=instance_id)
