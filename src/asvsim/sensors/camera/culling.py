"""What the camera renderer draws of its static mesh: chunk culling and level of detail.

The static mesh (every island, building and buoy of a world) is split once into chunks: runs of at
most `CHUNK_TRIANGLES` consecutive triangles of one object and one kind, each with its bounding box.
Per view (`StaticIndex.select`) the renderer draws only

- chunks whose box reaches into the view frustum (between the near and far planes, inside the four
  side planes, with a margin for float32 rounding on the GPU): a chunk outside gives no fragment,
  so skipping it changes no pixel;
- horizontal caps that can face the camera: with back faces culled (the renderer's default), an
  up-facing cap (a roof, an island top) seen from below it and a down-facing cap (the bottom cap of
  a prism under the water) seen from above it are back faces, drawn by nobody; skipping them changes
  no pixel;
- of the chunks left, with back faces culled, only the triangles that can face the camera (the
  camera not behind the triangle's plane by more than a small margin, `cull_kernels.front_runs`):
  the walls turned away from the camera, about half of them, are back faces too, and llvmpipe
  spends about as long on a back face it discards as on a small triangle it draws.

These two are exact: the image is the unculled image bit for bit (colour, depth, ids, normals), as
the triangles drawn are the same triangles in the same order (the order decides ties in the depth
test between coplanar faces, so it is kept: chunks are drawn in mesh order). Meshes under
`render.CULL_MIN_TRIANGLES` are drawn whole (choosing would cost more than it saves).

Level of detail (optional, `lod_px`): an object known as an extruded prism (`SceneObject`
footprint, heights) also gets coarser copies, its footprint simplified (Douglas-Peucker, shapely;
topology kept where the plain one gives no valid polygon) with tolerances from 1/400 of its
diagonal, doubling a level (a level kept when it has at most 70 % of the last one's vertices). Per view each object
is drawn at the coarsest level whose outline error projects to at most `lod_px` pixels at the
object's nearest planar depth (the largest image motion of a point moved by tol metres at planar
depth x is f * tol * sqrt(1 + tan(hfov/2)^2 + tan(vfov/2)^2) / x pixels), and not at all when its
whole bounding box projects to at most `lod_px` pixels; coarser levels also leave out caps seen
edge-on. What this changes: segmentation ids only next to silhouettes (within `lod_px`), depth
where the ids agree only as a sub-pixel shift of a surface, colour also on merged wall faces (their
normal is the merged face's). Tests: `tests/sensors/test_camera_culling.py` (exact culling bit for
bit), `tests/world/charts/test_camera_culling_chart.py` (a chart world: exact culling bit for bit;
the default level of detail: changed ids <= 0.2 % of the pixels, each within one pixel of a
silhouette, depth within the 3 x 3 neighbourhood's range or 0.5 %, colour changed by more than 8
levels in <= 0.2 % of the pixels; measured at 256 x 144 over seven views: at most 11 changed ids
and 12 such colours in a view of 36,864 pixels).

The choice per view is one compiled pass over objects and chunks (`cull_kernels.select_chunks`,
the same rules as the NumPy `StaticIndex.chunks_reference`, which the tests compare it with) and one
over the chosen chunks' triangles.

Frames: world NED, metres; the camera frame of `View` (x forward, y right, z down).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from asvsim.sensors.camera.cull_kernels import front_runs, plane_of_triangles, select_chunks
from asvsim.world.scene import TriangleMesh

if TYPE_CHECKING:
    from asvsim.sensors.camera.render import View
    from asvsim.world.scene import SceneObject

#: Most triangles in one chunk.
CHUNK_TRIANGLES = 256
#: Objects with fewer full-detail triangles keep their caps in their other chunks.
_SPLIT_CAPS_TRIANGLES = 64
#: Objects with fewer footprint vertices get no coarser levels.
LOD_MIN_VERTICES = 12
#: Coarser levels at most (tolerances LOD_FIRST_TOLERANCE * diagonal * LOD_GROWTH^(k - 1)).
LOD_MAX_LEVELS = 8
#: Tolerance of the first coarser level (fraction of the footprint's diagonal) and the growth a level.
LOD_FIRST_TOLERANCE = 1.0 / 400.0
LOD_GROWTH = 2.0
#: A level is kept when it has at most this fraction of the vertices of the last level kept.
LOD_KEEP_FRACTION = 0.7

_KIND_OTHER, _KIND_UP, _KIND_DOWN = 0, 1, 2
#: A horizontal cap is culled only when the camera is this far beyond its plane (m): near the plane
#: the GPU's float32 face orientation is left to decide.
_CAP_MARGIN_M = 1e-3


@dataclass(frozen=True)
class LodMesh:
    """Coarser copies of some objects, appended to the static mesh after its own triangles.

    Attributes:
        mesh: the triangles of every coarser level (object_index: the object's index).
        source_triangle: (T,) for each triangle, a triangle of the full-detail mesh of the same object
            (whose segmentation id and albedo it takes).
    """

    mesh: TriangleMesh
    source_triangle: np.ndarray


def _kinds(v: np.ndarray, tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per triangle: kind (other / up-facing cap / down-facing cap) and the cap's z (NED, m)."""
    p = v[tri]
    z = p[:, :, 2]
    flat = (z[:, 0] == z[:, 1]) & (z[:, 1] == z[:, 2])
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    kind = np.full(len(tri), _KIND_OTHER, dtype=np.int8)
    kind[flat & (n[:, 2] < 0)] = _KIND_UP  # NED: -z is up
    kind[flat & (n[:, 2] > 0)] = _KIND_DOWN
    return kind, z[:, 0].copy()


def _margin(centre: np.ndarray, ext: np.ndarray) -> np.ndarray:
    """Frustum test margin per box (centre, half extents (3, N)), m: 1 cm + 1e-5 of its world reach."""
    return 0.01 + 1e-5 * (np.abs(centre).max(axis=0) + ext.max(axis=0))


def _runs(keys: np.ndarray, max_len: int) -> tuple[np.ndarray, np.ndarray]:
    """(first, count) of runs of equal consecutive rows of `keys` (T, K), split at `max_len`."""
    t = len(keys)
    if t == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    change = np.ones(t, dtype=bool)
    change[1:] = np.any(keys[1:] != keys[:-1], axis=1)
    starts = np.flatnonzero(change)
    ends = np.r_[starts[1:], t]
    firsts, counts = [], []
    for s, e in zip(starts.tolist(), ends.tolist(), strict=True):
        for a in range(s, e, max_len):
            firsts.append(a)
            counts.append(min(max_len, e - a))
    return np.asarray(firsts, dtype=np.int64), np.asarray(counts, dtype=np.int64)


def _ccw(ring: np.ndarray, ccw: bool) -> np.ndarray:
    """The ring (P, 2), no closing point, counter-clockwise (x, y math sense) or clockwise."""
    r = np.asarray(ring, dtype=np.float64)[:, :2]
    if len(r) > 1 and np.array_equal(r[0], r[-1]):
        r = r[:-1]
    area2 = np.dot(r[:, 0], np.roll(r[:, 1], -1)) - np.dot(np.roll(r[:, 0], -1), r[:, 1])
    return r if (area2 > 0) == ccw else r[::-1]


def prism(poly: Any, z_top: float, z_bottom: float, object_index: int) -> TriangleMesh:
    """A closed prism of a shapely polygon from z_top to z_bottom (NED), outward normals.

    The same construction as `asvsim.world.scene.extrude` (constrained Delaunay caps, one quad per
    ring edge), with the caps' coordinates taken in one call.
    """
    import shapely

    tris = shapely.get_coordinates(shapely.constrained_delaunay_triangles(poly)).reshape(-1, 4, 2)[:, :3]
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    ccw = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]) > 0
    tris[ccw] = tris[ccw][:, [0, 2, 1]]  # clockwise in (x, y): NED normal -z (up) on the top cap
    nt = len(tris)
    top = np.c_[tris.reshape(-1, 2), np.full(3 * nt, z_top)]
    bot = np.c_[tris[:, [0, 2, 1]].reshape(-1, 2), np.full(3 * nt, z_bottom)]
    verts, faces = [top, bot], [np.arange(6 * nt).reshape(-1, 3)]
    base = 6 * nt
    rings = [_ccw(np.asarray(poly.exterior.coords), True)] + [_ccw(np.asarray(h.coords), False) for h in poly.interiors]
    for ring in rings:
        n = len(ring)
        q = np.roll(ring, -1, axis=0)
        quad = np.stack([np.c_[ring, np.full(n, z_top)], np.c_[q, np.full(n, z_top)],
                         np.c_[q, np.full(n, z_bottom)], np.c_[ring, np.full(n, z_bottom)]], axis=1)  # fmt: skip
        idx = base + 4 * np.arange(n)[:, None]
        faces.append(np.concatenate([idx + [0, 1, 2], idx + [0, 2, 3]]))
        verts.append(quad.reshape(-1, 3))
        base += 4 * n
    f = np.concatenate(faces).astype(np.int32)
    return TriangleMesh(np.concatenate(verts), f, np.full(len(f), object_index, dtype=np.int32))


def _ring_count(o: SceneObject) -> tuple[int, int]:
    """(vertices, holes) of an object's footprint as `extrude` meshes it."""

    def n(r: np.ndarray) -> int:
        r = np.asarray(r, dtype=float)
        return len(r) - 1 if len(r) > 1 and np.allclose(r[0], r[-1]) else len(r)

    return n(o.footprint_n) + sum(n(h) for h in o.holes_n), len(o.holes_n)


def lod_levels(mesh: TriangleMesh, objects: Sequence[SceneObject]) -> tuple[LodMesh, np.ndarray, np.ndarray]:
    """Coarser copies of the prisms of `mesh` whose object is an extruded footprint.

    An object takes part when its triangles in `mesh` are one consecutive run of exactly as many
    triangles as its prism has (2 caps of P + 2H - 2 triangles and 2P wall triangles for P footprint
    vertices and H holes) and its footprint has at least `LOD_MIN_VERTICES` vertices.

    Returns:
        (lod mesh, level_of (T_lod,) level 1.. of each lod triangle, tolerance (n_objects, 1 +
        LOD_MAX_LEVELS) metres per object and level: 0 for level 0, inf where a level does not exist).
    """
    import shapely
    from shapely.geometry import Polygon

    oi = np.asarray(mesh.object_index, dtype=np.int64)
    n_obj = len(objects)
    tol = np.full((n_obj, 1 + LOD_MAX_LEVELS), np.inf)
    tol[:, 0] = 0.0
    meshes: list[TriangleMesh] = []
    sources: list[np.ndarray] = []
    levels: list[np.ndarray] = []
    if len(oi) == 0 or n_obj == 0:
        empty = LodMesh(TriangleMesh.empty(), np.zeros(0, dtype=np.int64))
        return empty, np.zeros(0, dtype=np.int64), tol
    change = np.r_[True, oi[1:] != oi[:-1]]
    starts = np.flatnonzero(change)
    ends = np.r_[starts[1:], len(oi)]
    run_obj = oi[starts]
    uniq, counts = np.unique(run_obj, return_counts=True)
    single = set(uniq[counts == 1].tolist())
    for s, e, i in zip(starts.tolist(), ends.tolist(), run_obj.tolist(), strict=True):
        if i not in single or not 0 <= i < n_obj:
            continue
        o = objects[i]
        p, h = _ring_count(o)
        if p < LOD_MIN_VERTICES or e - s != 2 * (p + 2 * h - 2) + 2 * p or not o.z_top < o.z_bottom:
            continue
        poly = Polygon(np.asarray(o.footprint_n)[:, :2], [np.asarray(r)[:, :2] for r in o.holes_n])
        if not poly.is_valid:
            continue
        x0, y0, x1, y1 = poly.bounds
        size = math.hypot(x1 - x0, y1 - y0)
        t = size * LOD_FIRST_TOLERANCE
        last = p
        for level in range(1, LOD_MAX_LEVELS + 1):
            simple = shapely.simplify(poly, t, preserve_topology=False)  # plain Douglas-Peucker: fast
            if simple.geom_type != "Polygon" or simple.is_empty or not simple.is_valid:
                simple = shapely.simplify(poly, t, preserve_topology=True)
            if simple.geom_type != "Polygon" or simple.is_empty or not simple.is_valid or simple.area <= 0:
                break
            nv = len(simple.exterior.coords) - 1 + sum(len(r.coords) - 1 for r in simple.interiors)
            if nv < 3:
                break
            if nv <= LOD_KEEP_FRACTION * last:
                m = prism(simple, o.z_top, o.z_bottom, i)
                meshes.append(m)
                sources.append(np.full(len(m.triangles), s, dtype=np.int64))
                levels.append(np.full(len(m.triangles), level, dtype=np.int64))
                tol[i, level] = t
                last = nv
            if nv <= 4:
                break
            t *= LOD_GROWTH
    if not meshes:
        empty = LodMesh(TriangleMesh.empty(), np.zeros(0, dtype=np.int64))
        return empty, np.zeros(0, dtype=np.int64), tol
    lod = LodMesh(TriangleMesh.concatenate(meshes), np.concatenate(sources))
    return lod, np.concatenate(levels), tol


@dataclass(frozen=True)
class DrawList:
    """The static triangles one view draws: `first`/`count` runs (triangles) in drawing order."""

    first: np.ndarray
    count: np.ndarray

    @property
    def triangles(self) -> int:
        """Triangles drawn."""
        return int(self.count.sum())

    def vertex_indices(self) -> np.ndarray:
        """(3 * triangles,) uint32 vertex indices of the runs (3 per triangle, soup order)."""
        n = 3 * self.count
        total = int(n.sum())
        if total == 0:
            return np.zeros(0, dtype=np.uint32)
        offs = np.repeat(3 * self.first - (np.cumsum(n) - n), n)  # run start minus its start in the output
        return (np.arange(total, dtype=np.int64) + offs).astype(np.uint32)


class StaticIndex:
    """Chunks of a static mesh (and its coarser levels) with their boxes; picks what a view draws.

    Two levels: objects (box over their full-detail triangles, level tolerances), then the chunks
    of the level an object is drawn at. Chunks are kept in drawing order: by object (the mesh's
    order of objects), then level, then position in the vertex buffer.

    Args:
        vertices_n: (V, 3) vertices, world NED, m.
        triangles: (T, 3) vertex indices of every triangle in the vertex buffer's order (full-detail
            triangles first, then the coarser levels).
        object_index: (T,) the owning object of each triangle.
        level: (T,) detail level of each triangle (0: full detail).
        tolerance: (n_objects, levels) outline tolerance per object index and level, metres (see
            `lod_levels`); None: no level of detail (every triangle level 0, no object left out
            for being small).
    """

    def __init__(
        self,
        vertices_n: np.ndarray,
        triangles: np.ndarray,
        object_index: np.ndarray,
        level: np.ndarray | None = None,
        tolerance: np.ndarray | None = None,
    ) -> None:
        v = np.asarray(vertices_n, dtype=np.float64)
        tri = np.asarray(triangles, dtype=np.int64)
        oi = np.asarray(object_index, dtype=np.int64)
        lv = np.zeros(len(tri), dtype=np.int64) if level is None else np.asarray(level, dtype=np.int64)
        kind, cap_z = _kinds(v, tri)
        self._normals, self._offsets = plane_of_triangles(v, tri)
        # Objects as slots 0..n-1 (in the order of their index); small objects' caps are not split off.
        obj_ids, slot = np.unique(oi, return_inverse=True)
        n_obj = len(obj_ids)
        per_obj = np.bincount(slot[lv == 0], minlength=n_obj) if len(slot) else np.zeros(0, dtype=np.int64)
        small = per_obj[slot] < _SPLIT_CAPS_TRIANGLES if len(slot) else np.zeros(0, dtype=bool)
        kind = np.where(small, _KIND_OTHER, kind).astype(np.int8)
        first, count = _runs(np.c_[slot, lv, kind], CHUNK_TRIANGLES)
        c_slot = slot[first] if len(first) else np.zeros(0, dtype=np.int64)
        c_lv = lv[first] if len(first) else np.zeros(0, dtype=np.int64)
        order = np.lexsort((first, c_lv, c_slot))
        self.first, self.count = first[order], count[order]
        self.slot, self.level = c_slot[order], c_lv[order]
        c = len(self.first)
        self.kind = kind[self.first] if c else np.zeros(0, dtype=np.int8)
        lo = np.zeros((c, 3))
        hi = np.zeros((c, 3))
        self.cap_lo = np.zeros(c)
        self.cap_hi = np.zeros(c)
        if c:
            p = v[tri]  # (T, 3, 3)
            tlo, thi = p.min(axis=1), p.max(axis=1)
            # reduceat needs increasing starts: reduce over the runs in buffer order, then reorder.
            inv = np.argsort(self.first)
            starts = self.first[inv]
            lo[inv] = np.minimum.reduceat(tlo, starts, axis=0)
            hi[inv] = np.maximum.reduceat(thi, starts, axis=0)
            self.cap_lo[inv] = np.minimum.reduceat(cap_z, starts)
            self.cap_hi[inv] = np.maximum.reduceat(cap_z, starts)
        self.centre = np.ascontiguousarray((0.5 * (lo + hi)).T)
        self.ext = np.ascontiguousarray((0.5 * (hi - lo)).T)
        self.margin = _margin(self.centre, self.ext)
        # Objects: boxes over their full-detail chunks; chunk ranges per (slot, level).
        n_lv = 1 if tolerance is None else int(np.asarray(tolerance).shape[1])
        n_lv = max(n_lv, int(self.level.max()) + 1 if c else 1)
        olo = np.full((n_obj, 3), np.inf)
        ohi = np.full((n_obj, 3), -np.inf)
        base = self.level == 0
        np.minimum.at(olo, self.slot[base], lo[base])
        np.maximum.at(ohi, self.slot[base], hi[base])
        ok = np.isfinite(olo[:, 0])
        olo = np.where(ok[:, None], olo, 0.0)
        ohi = np.where(ok[:, None], ohi, 0.0)
        self.obj_ok = ok
        self.obj_centre = np.ascontiguousarray((0.5 * (olo + ohi)).T)
        self.obj_ext = np.ascontiguousarray((0.5 * (ohi - olo)).T)
        self.obj_margin = _margin(self.obj_centre, self.obj_ext)
        self.obj_diag = np.linalg.norm(ohi - olo, axis=1)
        key = self.slot * n_lv + self.level
        grid = np.arange(n_obj * n_lv)
        self.range_start = np.searchsorted(key, grid, side="left").reshape(n_obj, n_lv)
        self.range_end = np.searchsorted(key, grid, side="right").reshape(n_obj, n_lv)
        tol = np.full((n_obj, n_lv), np.inf)
        tol[:, 0] = 0.0
        if tolerance is not None:
            t = np.asarray(tolerance, dtype=np.float64)
            valid = (obj_ids >= 0) & (obj_ids < len(t))
            tol[valid, : t.shape[1]] = t[obj_ids[valid]]
            tol[:, 0] = 0.0
        # A level only counts where it has chunks.
        tol[self.range_end <= self.range_start] = np.inf
        tol[:, 0] = 0.0
        self.tolerance = tol
        # Level of detail (coarser levels, sub-pixel objects left out) only with a tolerance table.
        self.has_lod = tolerance is not None
        # Drawing order: full-detail chunks in vertex-buffer (= mesh) order, whatever the mesh's order
        # of objects; an object's coarser chunks where its first full-detail chunk is.
        obj_first = np.full(n_obj, np.iinfo(np.int64).max)
        np.minimum.at(obj_first, self.slot[base], self.first[base])
        primary = np.where(self.level == 0, self.first, obj_first[self.slot])
        rank = np.empty(c, dtype=np.int64)
        rank[np.lexsort((self.first, self.level, primary))] = np.arange(c)
        self.draw_rank = rank

    @property
    def chunks(self) -> int:
        """Number of chunks."""
        return len(self.first)

    @staticmethod
    def _frustum(view: View, centre: np.ndarray, ext: np.ndarray, margin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(inside (N,) bool, nearest planar depth (N,) m) of boxes (centre, half extents: (3, N)).

        The world box is enclosed in a box of the camera frame (half extents |R|^T ext); it is out
        when that box lies beyond the near or far plane or outside one of the four side planes
        (|y| <= x tan(hfov/2), |z| <= x tan(vfov/2)) by more than `margin` (m, covers float32
        rounding on the GPU) with the slopes widened by a relative 1e-4.
        """
        r = np.asarray(view.rotation_nc, dtype=np.float64)
        cam = np.asarray(view.position_n, dtype=np.float64) @ r
        c = r.T @ centre - cam[:, None]  # (3, N) camera-frame centres
        e = np.abs(r).T @ ext  # (3, N) camera-frame half extents
        th = (view.width / 2.0) / view.focal_px * (1.0 + 1e-4)
        tv = (view.height / 2.0) / view.focal_px * (1.0 + 1e-4)
        x0 = c[0] - e[0]
        inside = (c[0] + e[0] >= view.near_m - margin) & (x0 <= view.far_m * (1.0 + 1e-5) + margin)
        # min over the box of (|y| - t x) <= margin, for y and for z: both signs of y.
        for k, t in ((1, th), (2, tv)):
            reach = e[k] + t * e[0] + margin
            base = t * c[0]
            inside &= (c[k] - base <= reach) & (base + c[k] >= -reach)
        return inside, x0

    def select(self, view: View, cull_back_faces: bool = True, lod_px: float | None = None) -> DrawList:
        """The runs of triangles this view draws (see the module docstring)."""
        if self.chunks == 0:
            return DrawList(np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
        ch = self._chunks_compiled(view, cull_back_faces, lod_px)
        return self._runs_of(ch, view, cull_back_faces)

    def _runs_of(self, ch: np.ndarray, view: View, cull_back_faces: bool) -> DrawList:
        """The triangle runs of chunks `ch` (drawing order): with back faces culled, those that can face the camera."""
        if cull_back_faces:  # per triangle: those the camera is behind are left out, runs merged
            cam = np.ascontiguousarray(view.position_n, dtype=np.float64)
            first, count = front_runs(ch, self.first, self.count, self.centre, self.ext, self._normals,
                                      self._offsets, cam)  # fmt: skip
            return DrawList(first, count)
        first, count = self.first[ch], self.count[ch]
        if len(first) > 1:  # merge consecutive runs
            brk = np.empty(len(first), dtype=bool)
            brk[0] = True
            np.not_equal(first[1:], first[:-1] + count[:-1], out=brk[1:])
            starts = np.flatnonzero(brk)
            first, count = first[starts], np.add.reduceat(count, starts)
        return DrawList(first, count)

    def _chunks_compiled(self, view: View, cull_back_faces: bool, lod_px: float | None) -> np.ndarray:
        """The chunks the view draws, in drawing order, in one compiled pass (`cull_kernels.select_chunks`)."""
        f = view.focal_px
        th, tv = (view.width / 2.0) / f, (view.height / 2.0) / f
        lod = float(lod_px) if (self.has_lod and lod_px is not None and lod_px > 0) else -1.0
        params = np.array([th * (1.0 + 1e-4), tv * (1.0 + 1e-4), view.near_m, view.far_m, f, lod,
                           f * math.sqrt(1.0 + th * th + tv * tv), 1.0 if cull_back_faces else 0.0])  # fmt: skip
        rot = np.ascontiguousarray(view.rotation_nc, dtype=np.float64)
        return select_chunks(
            rot, np.ascontiguousarray(view.position_n, dtype=np.float64), params,
            self.obj_centre, self.obj_ext, self.obj_margin, self.obj_ok, self.obj_diag, self.tolerance,
            self.range_start, self.range_end, self.centre, self.ext, self.margin, self.kind, self.cap_lo, self.cap_hi,
            self.level, self.draw_rank, _CAP_MARGIN_M,
        )  # fmt: skip

    def chunks_reference(self, view: View, cull_back_faces: bool = True, lod_px: float | None = None) -> np.ndarray:
        """The chunks the view draws, in drawing order, in NumPy: the readable statement of the rules.

        `select` runs the same rules compiled (`cull_kernels.select_chunks`); the tests compare them.
        """
        if self.chunks == 0:
            return np.zeros(0, dtype=np.int64)
        inside, near = self._frustum(view, self.obj_centre, self.obj_ext, self.obj_margin)
        objs = np.flatnonzero(inside & self.obj_ok)
        lvl = np.zeros(len(objs), dtype=np.int64)
        if self.has_lod and lod_px is not None and lod_px > 0 and len(objs):
            f = view.focal_px
            th = (view.width / 2.0) / f
            tv = (view.height / 2.0) / f
            px_per_m = f * math.sqrt(1.0 + th * th + tv * tv) / np.maximum(near[objs], view.near_m)
            allowed = self.tolerance[objs] * px_per_m[:, None] <= lod_px  # (n, levels)
            allowed[:, 0] = True
            lvl = (allowed.shape[1] - 1) - np.argmax(allowed[:, ::-1], axis=1)  # the coarsest allowed
            big = self.obj_diag[objs] * px_per_m > lod_px  # else the whole object is under lod_px
            objs, lvl = objs[big], lvl[big]
        a = self.range_start[objs, lvl]
        n = self.range_end[objs, lvl] - a
        total = int(n.sum())
        if total == 0:
            return np.zeros(0, dtype=np.int64)
        ch = np.arange(total) + np.repeat(a - (np.cumsum(n) - n), n)
        multi = np.repeat(n > 1, n)  # objects of one chunk were tested whole
        if multi.any():
            sub = ch[multi]
            keep_sub, _ = self._frustum(view, self.centre[:, sub], self.ext[:, sub], self.margin[sub])
            keep = np.ones(total, dtype=bool)
            keep[multi] = keep_sub
            ch = ch[keep]
        if cull_back_faces and len(ch):
            cz = float(view.position_n[2])
            k = self.kind[ch]
            # Coarser levels also leave out caps seen edge-on (within the margin): their error is
            # far below a pixel at the distances those levels are drawn from.
            m = np.where(self.level[ch] > 0, -_CAP_MARGIN_M, _CAP_MARGIN_M)
            away = ((k == _KIND_UP) & (cz > self.cap_hi[ch] + m)) | ((k == _KIND_DOWN) & (cz < self.cap_lo[ch] - m))
            ch = ch[~away]
        return ch[np.argsort(self.draw_rank[ch], kind="stable")]
