"""Collision tests between hull footprints and the world (shapely, 2.5-D).

A hull occupies the footprint of `asvsim.world.scene.hull_footprint` over the NED z-range
`(-air_draft_m, draft_m)`. It collides with an object when the footprints intersect with positive
area and the z-ranges overlap, so a bridge deck whose underside is higher than the air draft is
passed under, its piers are not. It runs aground where the water depth at the hull's centre or any
outline point is less than the draft.

API
---
    checker = StaticCollider(scene)            # STRtree over the scene's static objects
    hit = checker.check(footprint_n, air_draft_m, draft_m)   # Contact | None
    hit = footprint_contact(footprint_n, polygon, name, instance_id, semantic)  # vs one shape
    ground = grounding_contact(scene, footprint_n, centre_n, draft_m)
    hit, obj, grounded = checker.check_batch(footprints_n, air_draft_m, draft_m)   # N hulls at once
    geom = checker.clearance_geometry(air_draft_m, draft_m)  # shapely.distance(geom, pt) = clearance

`Contact` carries the object's name, instance id and semantic class, the impact point (centroid of
the overlap), the contact normal (unit, world NED, pointing from the obstacle towards the hull, z
= 0) and the penetration depth (metres, how far the deepest hull point lies inside the obstacle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.ops import nearest_points

from asvsim.world.scene import Scene, SemanticClass


@dataclass(frozen=True)
class Contact:
    """One detected contact (world NED, metres)."""

    object_name: str
    object_id: int
    semantic: SemanticClass
    position_n: np.ndarray  # (3,) impact point, z = 0 (water line)
    normal_n: np.ndarray  # (3,) unit, from the obstacle towards the hull
    penetration_m: float


def footprint_contact(
    footprint_n: np.ndarray,
    obstacle: Polygon,
    name: str,
    instance_id: int,
    semantic: SemanticClass,
    hull: Polygon | None = None,
) -> Contact | None:
    """Contact of a hull outline (P, 2) with one obstacle polygon, or None if they do not overlap."""
    hull = Polygon(footprint_n) if hull is None else hull
    if not hull.intersects(obstacle):
        return None
    overlap = hull.intersection(obstacle)
    if overlap.area <= 1e-9:
        return None
    c = np.asarray(overlap.centroid.coords[0])
    centre = np.asarray(hull.centroid.coords[0])
    boundary = obstacle.boundary
    if obstacle.contains(Point(centre)):
        # Hull centre inside (e.g. spawned into it): push out along the nearest boundary point.
        _, near = nearest_points(Point(centre), boundary)
        d = np.asarray(near.coords[0]) - centre
    else:
        _, near = nearest_points(Point(centre), obstacle)
        d = centre - np.asarray(near.coords[0])
    norm = float(np.hypot(*d))
    normal = d / norm if norm > 1e-12 else np.array([1.0, 0.0])
    inside = shapely.contains_xy(obstacle, footprint_n[:, 0], footprint_n[:, 1])
    pts = shapely.points(footprint_n[inside]) if inside.any() else shapely.points(c[None])
    pen = float(np.max(shapely.distance(pts, boundary))) if inside.any() else 0.0
    return Contact(name, instance_id, semantic, np.array([c[0], c[1], 0.0]), np.array([normal[0], normal[1], 0.0]), pen)


class StaticCollider:
    """Spatial index over a scene's static objects for hull-vs-world tests."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self._idx = [i for i, o in enumerate(scene.objects) if o.static and len(o.footprint_n) >= 3]
        self._polys = [Polygon(scene.polygons[i]) for i in self._idx]  # own copies, prepared
        for poly in self._polys:
            shapely.prepare(poly)
        self._tree = shapely.STRtree(self._polys)
        self._trees: dict[tuple[float, float], tuple[shapely.STRtree, list[Polygon]]] = {}
        self._clear_geoms: dict[tuple[float, float], shapely.Geometry | None] = {}

    def clearance(self, xy_n: np.ndarray, air_draft_m: float, draft_m: float) -> float:
        """Distance (m) from point `xy_n` to the nearest static object in the hull's z-range.

        Only objects whose z-range overlaps a hull of this air draft and draft count (0 inside one,
        inf if there is none).
        """
        key = (float(air_draft_m), float(draft_m))
        tree = self._trees.get(key)
        if tree is None:
            polys = [
                poly for poly, i in zip(self._polys, self._idx, strict=True)
                if self.scene.objects[i].overlaps_z(-air_draft_m, draft_m)
            ]  # fmt: skip
            tree = self._trees[key] = (shapely.STRtree(polys), polys)
        strtree, polys = tree
        if not polys:
            return math.inf
        pt = Point(float(xy_n[0]), float(xy_n[1]))
        _, dist = strtree.query_nearest(pt, return_distance=True, all_matches=False)
        return float(dist[0])

    def clearance_geometry(self, air_draft_m: float, draft_m: float) -> shapely.Geometry | None:
        """One geometry of the static objects whose z-range overlaps a hull of this air draft and draft.

        None if there is none. `shapely.distance(geometry, point)` equals `clearance`, and an array
        of them (one per world) answers many worlds in one vectorised call.
        """
        key = (float(air_draft_m), float(draft_m))
        cache = self._clear_geoms
        if key not in cache:
            polys = [
                poly for poly, i in zip(self._polys, self._idx, strict=True)
                if self.scene.objects[i].overlaps_z(-air_draft_m, draft_m)
            ]  # fmt: skip
            geom = shapely.multipolygons(polys) if polys else None
            if geom is not None:
                shapely.prepare(geom)
            cache[key] = geom
        return cache[key]

    def check_batch(
        self, footprints_n: np.ndarray, air_draft_m: np.ndarray | float, draft_m: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorised contact test of N hulls (N, P, 2) against the static world and the bottom.

        Returns (hit (N,) bool: a static object or the bottom, object (N,) int: index into
        `scene.objects` of the first object hit or -1, grounded (N,) bool: depth under an outline
        point or the outline's mean < draft). For a batch of vessels (e.g. a vector environment)
        without contact details.
        """
        fps = np.asarray(footprints_n, dtype=float)
        n = fps.shape[0]
        air = np.broadcast_to(np.asarray(air_draft_m, dtype=float), (n,))
        draft = np.broadcast_to(np.asarray(draft_m, dtype=float), (n,))
        obj = np.full(n, -1, dtype=np.int64)
        if self._polys and n:
            polys = shapely.polygons(fps)
            iv, io = self._tree.query(polys, predicate="intersects")
            if len(iv):
                z_top = np.array([self.scene.objects[i].z_top for i in self._idx])[io]
                z_bot = np.array([self.scene.objects[i].z_bottom for i in self._idx])[io]
                ok = (z_top < draft[iv]) & (-air[iv] < z_bot)
                iv, io = iv[ok], io[ok]
                if len(iv):
                    objs = np.array(self._polys, dtype=object)
                    area = shapely.area(shapely.intersection(polys[iv], objs[io]))
                    pos = area > 1e-9
                    iv, io = iv[pos], io[pos]
                    # first hit per vessel (lowest object index)
                    order = np.lexsort((io, iv))
                    iv, io = iv[order], io[order]
                    first = np.r_[True, iv[1:] != iv[:-1]] if len(iv) else np.zeros(0, bool)
                    obj[iv[first]] = np.asarray(self._idx)[io[first]]
        pts = np.concatenate([fps, fps.mean(axis=1, keepdims=True)], axis=1)  # outline + centre
        depth = self.scene.depth_at(pts.reshape(-1, 2)).reshape(n, -1).min(axis=1)
        grounded = depth < draft
        return (obj >= 0) | grounded, obj, grounded

    def check(self, footprint_n: np.ndarray, air_draft_m: float, draft_m: float) -> Contact | None:
        """The deepest contact of the hull with a static object whose z-range it overlaps, or None."""
        hull = Polygon(footprint_n)
        best: Contact | None = None
        for k in self._tree.query(hull, predicate="intersects"):
            obj = self.scene.objects[self._idx[int(k)]]
            if not obj.overlaps_z(-air_draft_m, draft_m):
                continue
            c = footprint_contact(footprint_n, self._polys[int(k)], obj.name, obj.instance_id, obj.semantic, hull)
            if c is not None and (best is None or c.penetration_m > best.penetration_m):
                best = c
        return best


def grounding_contact(scene: Scene, footprint_n: np.ndarray, centre_n: np.ndarray, draft_m: float) -> Contact | None:
    """Contact with the bottom where the depth under the hull (centre or outline) is < draft."""
    pts = np.vstack([np.asarray(centre_n, float)[None, :2], footprint_n])
    depth = scene.depth_at(pts)
    k = int(np.argmin(depth))
    if depth[k] >= draft_m:
        return None
    p = pts[k]
    return Contact(
        "seabed",
        -1,
        SemanticClass.LAND,
        np.array([p[0], p[1], float(depth[k])]),
        np.array([0.0, 0.0, -1.0]),
        float(draft_m - depth[k]),
    )
