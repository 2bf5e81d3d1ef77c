"""Build a `Scene` from chart and map files: `build_chart_world(paths, options) -> ChartWorld`.

Steps: read every file (`reader`), select the features in the bounding box (lat/lon, clipped
there), project to the world NED frame at the origin (`project`; default origin: the centre of the
box), turn features into `MapObject`s (`s57`, `osm`, `vector`), then into scene objects, each with
its semantic class, instance id (1, 2, ... in build order) and a unique name (OBJNAM / OSM name,
else `<s-57 class>_<n>` or `<kind>_<n>`, lower case: "boylat_3", "building_2"), and the depth grid
(`bathymetry`).

Scene objects (NED z: negative above the water; `bottom` = the deepest depth + 1 m):

| kind           | class      | z range                                   | footprint                          |
|----------------|------------|-------------------------------------------|------------------------------------|
| land           | LAND       | -(ELEVAT or 2 m) .. bottom                | the area                           |
| coastline      | LAND       | -2 m .. bottom                            | the line, 1 m wide                 |
| shoreline      | QUAY_WALL / JETTY | -(HEIGHT or 2 m) .. bottom         | the area, or the line 2 m wide     |
| bridge         | BRIDGE     | -(clearance + 1.5 m) .. -clearance        | the area, or the line 8 m wide     |
| pylon          | PIER       | -clearance of the bridge over it (or HEIGHT) .. bottom | area / 2 m square     |
| building       | BUILDING   | -(HEIGHT or 10 m; BUAARE 6 m) .. bottom   | area / 10 m square                 |
| buoy           | BUOY       | -(shape height) .. 0.5 m, own colour      | octagon of the shape's radius      |
| beacon         | BUOY       | -(HEIGHT or 5 m) .. bottom, own colour    | octagon of 0.5 m                   |
| hazard (*)     | UNKNOWN    | -(HEIGHT or 0.5 m) .. bottom              | area / disc of 5 m                 |
(*) obstructions, wrecks and rocks (rocks: LAND) that are not submerged (no VALSOU > 0).
Submerged hazards (VALSOU > 0), depth areas, dredged areas and soundings go into the depth grid;
fairways into `scene.metadata["chart"]["fairways_n"]` (outlines for routes). The water area is the
bounding box. Everything not used is counted in the report (`unused`: layer -> count, `skipped`:
features of used classes that had no usable geometry).

`ChartWorld.summary()` is the JSON report (`asvsim chart build --json`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from asvsim.world.charts import model as M
from asvsim.world.charts.bathymetry import depth_grid, grid_cell_m
from asvsim.world.charts.model import MapObject
from asvsim.world.charts.project import LocalFrame
from asvsim.world.charts.reader import ChartError, SourceData, SourceFeature, read_source
from asvsim.world.scene import Scene, SceneObject

#: Largest extent of a chart world (either side of the origin), metres.
MAX_EXTENT_M = 50_000.0
_COUNT_KEYS = ("land_polygons", "coastlines", "depth_areas", "dredged_areas", "soundings", "quays", "bridges",
               "pylons", "buildings", "buoys", "beacons", "obstructions", "wrecks", "rocks", "fairways",
               "water_areas")  # fmt: skip
_KIND_COUNT = {"land": "land_polygons", "coastline": "coastlines", "depth_area": "depth_areas",
               "dredged_area": "dredged_areas", "soundings": "soundings", "shoreline": "quays", "bridge": "bridges",
               "pylon": "pylons", "building": "buildings", "buoy": "buoys", "beacon": "beacons",
               "obstruction": "obstructions", "wreck": "wrecks", "rock": "rocks", "fairway": "fairways",
               "water": "water_areas"}  # fmt: skip


@dataclass(frozen=True)
class ChartOptions:
    """How to build a chart world.

    Attributes:
        bbox: (south, west, north, east) degrees WGS84 selecting part of the files; None: all.
        origin: (lat, lon) degrees of the world origin; None: the centre of the box.
        bathymetry_cell_m: depth grid spacing, m; None: 2 m or coarser for large worlds.
        default_depth_m: depth of water the files give none for, m; None: 20 (S-57), 10 (OSM only).
        name: scene name; None: the first file's stem.
    """

    bbox: tuple[float, float, float, float] | None = None
    origin: tuple[float, float] | None = None
    bathymetry_cell_m: float | None = None
    default_depth_m: float | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        if self.bbox is not None:
            b = tuple(float(v) for v in self.bbox)
            if len(b) != 4 or not all(math.isfinite(v) for v in b):
                raise ValueError(f"bbox: must be 4 finite numbers S,W,N,E (degrees), got {self.bbox!r}")
            s, w, n, e = b
            if not (-90 <= s < n <= 90 and -180 <= w < e <= 180):
                raise ValueError(f"bbox: need -90 <= S < N <= 90 and -180 <= W < E <= 180 (degrees), got {b}")
            object.__setattr__(self, "bbox", b)
        if self.origin is not None:
            o = tuple(float(v) for v in self.origin)
            if len(o) != 2:
                raise ValueError(f"origin: must be LAT,LON (degrees), got {self.origin!r}")
            LocalFrame(o[0], o[1])  # validates the range
            object.__setattr__(self, "origin", o)
        if self.default_depth_m is not None and not (math.isfinite(self.default_depth_m) and self.default_depth_m > 0):
            raise ValueError(f"default_depth_m: must be > 0, got {self.default_depth_m!r}")
        if self.bathymetry_cell_m is not None and not (
            math.isfinite(self.bathymetry_cell_m) and self.bathymetry_cell_m > 0
        ):
            raise ValueError(f"bathymetry_cell_m: must be > 0, got {self.bathymetry_cell_m!r}")

    def key(self) -> dict[str, Any]:
        """The options as plain JSON values (part of the content hash)."""
        return {"bbox": self.bbox, "origin": self.origin, "bathymetry_cell_m": self.bathymetry_cell_m,
                "default_depth_m": self.default_depth_m, "name": self.name}  # fmt: skip


@dataclass(frozen=True, eq=False)
class ChartWorld:
    """A built chart world and its report.

    Attributes:
        scene: the world (objects, water area = the box, depth grid).
        frame: its NED frame (origin lat/lon).
        bbox: (south, west, north, east) degrees actually used.
        counts: objects made per kind (keys of the JSON report).
        unused: layer -> number of features not used.
        skipped: "file layer#index: why" for features of used classes that were left out.
        hash: content hash of the files and options (see `asvsim.world.charts.cache`).
        sources: the files read (updates included).
    """

    scene: Scene
    frame: LocalFrame
    bbox: tuple[float, float, float, float]
    counts: dict[str, int]
    unused: dict[str, int]
    skipped: tuple[str, ...]
    hash: str
    sources: tuple[str, ...]
    map_objects: tuple[MapObject, ...] = field(default=(), repr=False)

    def summary(self) -> dict[str, Any]:
        """The JSON report: counts, origin, box, hash, unused layers, scene size."""
        x0, y0, x1, y1 = self.scene.bounds_n
        return {
            **self.counts,
            "origin_lat": self.frame.lat0_deg, "origin_lon": self.frame.lon0_deg,
            "bbox": list(self.bbox), "hash": self.hash, "objects": len(self.scene.objects),
            "extent_m": [round(x1 - x0, 3), round(y1 - y0, 3)], "unused": dict(sorted(self.unused.items())),
            "skipped": list(self.skipped), "sources": list(self.sources), "name": self.scene.name,
        }  # fmt: skip


def _clip(f: SourceFeature, rect: Polygon, w: float, s: float, e: float, n: float) -> Any:
    """The feature's geometry inside the box (lon/lat), or None when nothing of it is."""
    g = f.geometry
    if g is None or g.is_empty:
        return None
    if g.geom_type in ("Point", "MultiPoint"):
        c = shapely.get_coordinates(g, include_z=g.has_z)
        keep = (c[:, 0] >= w) & (c[:, 0] <= e) & (c[:, 1] >= s) & (c[:, 1] <= n)
        if not keep.any():
            return None
        if g.geom_type == "Point" or keep.all():
            return g
        return shapely.multipoints(c[keep])
    xmin, ymin, xmax, ymax = g.bounds
    if xmin >= w and xmax <= e and ymin >= s and ymax <= n:
        out = g
    elif not g.intersects(rect):
        return None
    else:
        out = shapely.make_valid(g).intersection(rect)
    if out.is_empty:
        return None
    if "Polygon" in g.geom_type and not out.is_valid:
        out = shapely.make_valid(out)
    return out


def build_stages(paths: Sequence[str | Path]) -> int:
    """How many times a build of these files calls its `progress` callback: per file, objects, scene."""
    return len(paths) + 2


def read_sources(paths: Sequence[str | Path], progress: Callable[[str], None] | None = None) -> list[SourceData]:
    """Read every file (calling `progress("read NAME")` after each)."""
    out = []
    for p in paths:
        out.append(read_source(p))
        if progress is not None:
            progress(f"read {Path(p).name}")
    return out


def build_chart_world(
    paths: Sequence[str | Path], options: ChartOptions | None = None, progress: Callable[[str], None] | None = None
) -> ChartWorld:
    """Build the world of chart / map files (no cache: see `asvsim.world.charts.cache.load_chart_world`).

    `progress(stage)` is called `build_stages(paths)` times, after each stage (for a progress bar).
    """
    from asvsim.world.charts.cache import content_hash

    opts = options or ChartOptions()
    if not paths:
        raise ValueError("chart: name at least one chart or map file")
    digest = content_hash(paths, opts)
    sources = read_sources(paths, progress)
    return build_from_sources(sources, opts, digest, progress)


def build_from_sources(
    sources: Sequence[SourceData], opts: ChartOptions, digest: str, progress: Callable[[str], None] | None = None
) -> ChartWorld:
    """The world of already-read sources (see `build_chart_world`)."""
    names = ", ".join(str(s.path) for s in sources)
    if opts.bbox is not None:
        s, w, n, e = opts.bbox
    else:
        bounds = [b for b in (src.bounds_lonlat() for src in sources) if b is not None]
        if not bounds:
            raise ChartError(f"{names}: no features with a geometry")
        w, s = min(b[0] for b in bounds), min(b[1] for b in bounds)
        e, n = max(b[2] for b in bounds), max(b[3] for b in bounds)
        if e - w < 1e-6 or n - s < 1e-6:
            raise ChartError(f"{names}: the features span no area; give a bbox")
    rect = box(w, s, e, n)
    lat0, lon0 = opts.origin if opts.origin is not None else (0.5 * (s + n), 0.5 * (w + e))
    frame = LocalFrame(lat0, lon0)
    corners = frame.to_ned(np.array([w, e, e, w]), np.array([s, s, n, n]))
    if np.abs(corners).max() > MAX_EXTENT_M:
        raise ChartError(f"{names}: the box reaches {np.abs(corners).max() / 1000:.1f} km from the origin; "
                         f"at most {MAX_EXTENT_M / 1000:g} km (give a smaller bbox)")  # fmt: skip
    from asvsim.world.charts.osm import osm_objects
    from asvsim.world.charts.s57 import CLASS_KIND, SETTING_CLASSES, marsys_of, s57_object
    from asvsim.world.charts.vector import vector_objects

    objects: list[MapObject] = []
    unused: dict[str, int] = {}
    skipped: list[str] = []
    inside = 0
    for src in sources:
        clipped = []
        for f in src.features:
            g = _clip(f, rect, w, s, e, n)
            if g is not None:
                clipped.append(SourceFeature(f.layer, f.index, g, f.attrs))
        inside += sum(1 for f in clipped if not f.layer.startswith("M_"))  # S-57 meta objects do not count
        if src.format == "s57":
            marsys = marsys_of(src.features)
            for f in clipped:
                if f.layer in SETTING_CLASSES:
                    continue
                if f.layer not in CLASS_KIND:
                    unused[f.layer] = unused.get(f.layer, 0) + 1
                    continue
                o = s57_object(f, frame, marsys)
                if o is None:
                    skipped.append(f"{src.path.name} {f.layer}#{f.index}: no usable geometry")
                else:
                    objects.append(o)
        elif src.format == "osm":
            objs, un = osm_objects(clipped, frame, rect)
            objects.extend(objs)
            for k, v in un.items():
                unused[k] = unused.get(k, 0) + v
        else:
            objs, un = vector_objects(clipped, frame, src.path)
            objects.extend(objs)
            for k, v in un.items():
                unused[k] = unused.get(k, 0) + v
    if inside == 0:
        raise ChartError(f"{names}: no features in the bbox S,W,N,E = {s:.6f},{w:.6f},{n:.6f},{e:.6f}")
    only_osm = all(src.format == "osm" for src in sources)
    default_depth = opts.default_depth_m or (10.0 if only_osm else M.DEFAULT_DEPTH_M)
    name = opts.name or sources[0].path.stem
    water_n = _box_ring(frame, s, w, n, e)
    if progress is not None:
        progress(f"{len(objects)} objects")
    scene, counts = assemble(objects, water_n, name, default_depth, opts.bathymetry_cell_m, skipped)
    if progress is not None:
        progress("depth grid and scene")
    files = tuple(str(f) for src in sources for f in src.files)
    meta = dict(scene.metadata)
    meta["chart"] = {
        "geo_origin": {"latitude_deg": lat0, "longitude_deg": lon0, "altitude_m": 0.0},
        "bbox": [s, w, n, e], "hash": digest, "sources": list(files),
        "fairways_n": [np.asarray(o.geometry_n.exterior.coords)[:-1] for o in objects
                       if o.kind == "fairway" and o.geometry_n.geom_type == "Polygon"],
        "object_sources": {ob.name: src for ob, src in zip(scene.objects, scene.metadata["object_sources"],
                                                          strict=True)},
    }  # fmt: skip
    meta.pop("object_sources", None)
    scene = Scene(scene.name, scene.objects, scene.water_n, scene.depth, meta)
    return ChartWorld(scene, frame, (s, w, n, e), counts, unused, tuple(skipped), digest, files, tuple(objects))


def _box_ring(frame: LocalFrame, s: float, w: float, n: float, e: float, per_side: int = 8) -> np.ndarray:
    """The bounding box outline in world NED (P, 2), `per_side` points per side (the sides curve slightly)."""
    t = np.linspace(0.0, 1.0, per_side, endpoint=False)
    lon = np.concatenate([w + (e - w) * t, np.full(per_side, e), e - (e - w) * t, np.full(per_side, w)])
    lat = np.concatenate([np.full(per_side, s), s + (n - s) * t, np.full(per_side, n), n - (n - s) * t])
    return frame.to_ned(lon, lat)


def _parts(geom: Any, line_width_m: float, point_size_m: float, round_point: bool) -> list[Polygon]:
    """Footprint polygons of a geometry: areas as they are, lines buffered, points as squares / discs."""
    out: list[Polygon] = []
    for g in getattr(geom, "geoms", [geom]):
        if g.is_empty:
            continue
        t = g.geom_type
        if t == "Polygon":
            poly = g
        elif t in ("LineString", "LinearRing"):
            poly = g.buffer(0.5 * line_width_m, cap_style="flat", join_style="mitre")
        elif t == "Point":
            if round_point:
                poly = g.buffer(0.5 * point_size_m, quad_segs=2)  # an octagon: few triangles for the renderer
            else:
                poly = shapely.box(g.x - 0.5 * point_size_m, g.y - 0.5 * point_size_m,
                                   g.x + 0.5 * point_size_m, g.y + 0.5 * point_size_m)  # fmt: skip
        else:
            out.extend(_parts(g, line_width_m, point_size_m, round_point))
            continue
        if not poly.is_valid:
            poly = shapely.make_valid(poly)
        for p in getattr(poly, "geoms", [poly]):
            if p.geom_type == "Polygon" and p.area > 1e-4:
                out.append(shapely.set_precision(p, 1e-4) if not p.is_valid else p)
    return [p for p in out if p.geom_type == "Polygon" and p.is_valid and p.area > 1e-4]


def _max_depth(objects: Sequence[MapObject], default_depth: float) -> float:
    d = [default_depth]
    for o in objects:
        if o.depth_m is not None:
            d.extend(v for v in o.depth_m if v is not None)
        if o.soundings_m is not None and len(o.soundings_m):
            d.append(float(np.max(o.soundings_m)))
    return max(d)


def assemble(
    objects: Sequence[MapObject],
    water_n: np.ndarray,
    name: str,
    default_depth_m: float,
    cell_m: float | None,
    skipped: list[str],
) -> tuple[Scene, dict[str, int]]:
    """Scene objects and depth grid from map objects (see the module docstring); (scene, counts)."""
    bottom = _max_depth(objects, default_depth_m) + 1.0
    built: list[SceneObject] = []
    sources: list[str] = []
    taken: set[str] = set()
    counts = dict.fromkeys(_COUNT_KEYS, 0)
    solids: list[Polygon] = []
    class_n: dict[str, int] = {}

    def unique(base: str) -> str:
        nm = base
        k = 2
        while nm in taken:
            nm = f"{base}_{k}"
            k += 1
        taken.add(nm)
        return nm

    def add(o: MapObject, polys: list[Polygon], z_top: float, z_bottom: float, solid: bool) -> int:
        label = o.source.split(":", 1)[1].lower() if o.source.startswith("S57:") else o.kind  # "boylat", "building"
        class_n[label] = class_n.get(label, 0) + 1
        stem = o.name or f"{label}_{class_n[label]}"
        made = 0
        for k, p in enumerate(polys):
            nm = unique(stem if len(polys) == 1 else f"{stem}_part{k + 1}")
            built.append(SceneObject(
                len(built) + 1, nm, o.semantic, np.asarray(p.exterior.coords)[:-1], z_top, z_bottom, True,
                tuple(np.asarray(h.coords)[:-1] for h in p.interiors), o.colour,
            ))  # fmt: skip
            sources.append(o.source)
            if solid:
                solids.append(p)
            made += 1
        return made

    bridges = [o for o in objects if o.kind == "bridge"]
    for o in objects:
        kind = o.kind
        made = 1
        if kind in ("depth_area", "dredged_area", "soundings", "fairway", "water"):
            pass  # depth grid / metadata only
        elif kind == "land":
            made = add(o, _parts(o.geometry_n, M.COASTLINE_WIDTH_M, 1.0, False), -(o.height_m or M.LAND_HEIGHT_M),
                       bottom, True)  # fmt: skip
        elif kind == "coastline":
            made = add(o, _parts(o.geometry_n, M.COASTLINE_WIDTH_M, M.COASTLINE_WIDTH_M, False), -M.LAND_HEIGHT_M,
                       bottom, True)  # fmt: skip
        elif kind == "shoreline":
            made = add(o, _parts(o.geometry_n, M.SHORE_LINE_WIDTH_M, M.SHORE_LINE_WIDTH_M, False),
                       -(o.height_m or M.SHORE_HEIGHT_M), bottom, True)  # fmt: skip
        elif kind == "bridge":
            clr = o.clearance_m if o.clearance_m and o.clearance_m > 0 else M.BRIDGE_CLEARANCE_M
            made = add(o, _parts(o.geometry_n, M.BRIDGE_WIDTH_M, M.BRIDGE_WIDTH_M, False),
                       -(clr + M.BRIDGE_DECK_M), -clr, False)  # fmt: skip
        elif kind == "pylon":
            polys = _parts(o.geometry_n, M.PYLON_SIDE_M, M.PYLON_SIDE_M, False)
            over = [b for b in bridges if polys and b.geometry_n.intersects(polys[0])]
            top = (over[0].clearance_m or M.BRIDGE_CLEARANCE_M) if over else (o.height_m or M.BRIDGE_CLEARANCE_M)
            made = add(o, polys, -top, bottom, True)
        elif kind == "building":
            default_h = M.BUILT_UP_HEIGHT_M if o.shape == "area" else M.BUILDING_HEIGHT_M
            made = add(o, _parts(o.geometry_n, M.BUILDING_SIDE_M, M.BUILDING_SIDE_M, False),
                       -(o.height_m or default_h), bottom, True)  # fmt: skip
        elif kind == "buoy":
            code = next((c for c, v in M.BUOY_SHAPES.items() if v[0] == o.shape), M.DEFAULT_BUOY_SHAPE)
            _nm, radius, height = M.BUOY_SHAPES[code]
            made = add(o, _parts(o.geometry_n, 2 * radius, 2 * radius, True), -(o.height_m or height),
                       M.BUOY_DRAFT_M, False)  # fmt: skip
        elif kind == "beacon":
            made = add(o, _parts(o.geometry_n, 2 * M.BEACON_RADIUS_M, 2 * M.BEACON_RADIUS_M, True),
                       -(o.height_m or M.BEACON_HEIGHT_M), bottom, True)  # fmt: skip
        elif kind in ("obstruction", "wreck", "rock"):
            valsou = o.depth_m[0] if o.depth_m is not None else None
            if valsou is None or valsou <= 0:
                made = add(o, _parts(o.geometry_n, 2.0, 2 * M.HAZARD_RADIUS_M, True),
                           -(o.height_m or M.HAZARD_HEIGHT_M), bottom, True)  # fmt: skip
        if made == 0:
            skipped.append(f"{o.source} {o.name or '(unnamed)'}: no footprint of positive area")
            continue
        counts[_KIND_COUNT[kind]] += 1
    xs = np.asarray(water_n)
    bounds = (float(xs[:, 0].min()), float(xs[:, 1].min()), float(xs[:, 0].max()), float(xs[:, 1].max()))
    cell = grid_cell_m(bounds, cell_m)
    bathy = depth_grid(objects, solids, bounds, cell, default_depth_m)
    scene = Scene(name, tuple(built), water_n, bathy, {"object_sources": sources})
    return scene, counts
