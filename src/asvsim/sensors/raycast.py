"""Ray casting against scene meshes with Intel Embree (`embreex`).

`MeshCaster` wraps one Embree scene built from a `TriangleMesh` (the static world is built once;
moving hulls are rebuilt every sensor update, which costs a few milliseconds for tens of hulls).
`SceneCaster` combines a static caster, a dynamic caster and, optionally, the water surface (the
plane z = 0, intersected analytically) and returns the nearest hit of each ray.

Frames: every origin, direction and hit is in the world NED frame, metres. Embree works in float32,
so hit distances carry a relative error of about 1e-7 (0.5 mm at 5 km).

Back faces: a ray that starts inside a closed solid (a LiDAR mounted inside its own hull prism)
would first hit the inside of that solid. With `cull_backfaces=True` (default) such exits are
skipped and the ray continues, the way a game-engine line trace ignores the inside of a collision
mesh.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from asvsim.sensors import embree_packets
from asvsim.sensors.ray_kernels import first_hits, hit_objects, prepare_rays, to_float32
from asvsim.world.scene import TriangleMesh

#: object index reported for a hit on the water surface (a mesh object index is >= 0).
WATER_INDEX = -2
#: object index reported for a miss.
MISS_INDEX = -1

_CHUNK = 65536


@dataclass(frozen=True)
class RayHits:
    """Result of casting M rays.

    Attributes:
        distance: (M,) float64 distance along the unit direction to the hit, metres; `inf` on a miss.
        object_index: (M,) int32 owning object of the hit triangle (`TriangleMesh.object_index`),
            `WATER_INDEX` (-2) on the water surface, `MISS_INDEX` (-1) on a miss.
        normal_n: (M, 3) float64 unit outward surface normal at the hit, world NED, 0 on a miss;
            None unless asked for (`normals=True`).
    """

    distance: np.ndarray
    object_index: np.ndarray
    normal_n: np.ndarray | None = None

    @property
    def hit(self) -> np.ndarray:
        """(M,) bool: the ray hit something within its range."""
        return np.isfinite(self.distance)

    @staticmethod
    def misses(m: int, normals: bool = False) -> RayHits:
        """M rays that hit nothing."""
        return RayHits(np.full(m, np.inf), np.full(m, MISS_INDEX, np.int32), np.zeros((m, 3)) if normals else None)

    def nearest(self, other: RayHits) -> RayHits:
        """Per ray, the nearer of two hit sets (ties keep `self`)."""
        take = other.distance < self.distance
        if not take.any():
            return self
        dist = self.distance.copy()
        dist[take] = other.distance[take]
        obj = self.object_index.copy()
        obj[take] = other.object_index[take]
        normal = None
        if self.normal_n is not None and other.normal_n is not None:
            normal = self.normal_n.copy()
            normal[take] = other.normal_n[take]
        return RayHits(dist, obj, normal)


@dataclass(frozen=True)
class Rays:
    """M rays prepared once for several casts: unit directions, float64 and float32 copies.

    Attributes:
        origins_n, directions_n: (M, 3) float64, world NED (directions unit length).
        max_range_m: (M,) float64 maximum distance, metres.
        o32, d32, r32: the float32 copies Embree reads.
    """

    origins_n: np.ndarray
    directions_n: np.ndarray
    max_range_m: np.ndarray
    o32: np.ndarray
    d32: np.ndarray
    r32: np.ndarray

    @staticmethod
    def make(origins_n: np.ndarray, directions_n: np.ndarray, max_range_m: float | np.ndarray) -> Rays:
        """Validate and normalise; raises ValueError on mismatched shapes or zero directions."""
        o = np.asarray(origins_n, dtype=float).reshape(-1, 3)
        d = np.asarray(directions_n, dtype=float).reshape(-1, 3)
        if len(o) != len(d):
            raise ValueError(f"origins ({len(o)}) and directions ({len(d)}) differ in length")
        o32, d32, norm, finite_nonzero, deviation = prepare_rays(o, d)
        if not finite_nonzero:
            raise ValueError("ray directions must be finite and non-zero")
        if deviation > 1e-12:
            d = d / norm[:, None]
            d32 = to_float32(d)
        r = np.broadcast_to(np.asarray(max_range_m, dtype=float), (len(o),))
        r32 = np.full(len(o), r[0], np.float32) if r.strides == (0,) else np.ascontiguousarray(r, dtype=np.float32)
        return Rays(o, d, r, o32, d32, r32)

    def __len__(self) -> int:
        """Number of rays."""
        return int(len(self.origins_n))


class MeshCaster:
    """Embree scene of one `TriangleMesh`; thread-safe casts, optionally split over threads.

    Rays are traced in packets of eight (`embree_packets`, about twice embreex's single-ray rate)
    where the Embree library is found, else one at a time through `embreex`.

    Args:
        mesh: triangles in the world NED frame.
        threads: worker threads used for large batches (Embree releases the GIL); 1 = no pool.
        packets: trace in packets (None: where available, see `embree_packets.available`).
    """

    def __init__(self, mesh: TriangleMesh, *, threads: int = 1, packets: bool | None = None) -> None:
        if threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        self.mesh = mesh
        self.threads = int(threads)
        self._pool: ThreadPoolExecutor | None = None
        tris = np.asarray(mesh.triangles, dtype=np.int64)
        verts = np.asarray(mesh.vertices_n, dtype=float)
        self.n_triangles = int(len(tris))
        self._object_index = np.asarray(mesh.object_index, dtype=np.int32)
        if packets is None:
            packets = embree_packets.available()
        self.packets = bool(packets) and self.n_triangles > 0
        self._scene = None
        self._packet_scene: embree_packets.PacketScene | None = None
        if self.n_triangles:
            v0, v1, v2 = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
            n = np.cross(v1 - v0, v2 - v0)
            area2 = np.linalg.norm(n, axis=1, keepdims=True)
            self._normals = np.divide(n, area2, out=np.zeros_like(n), where=area2 > 0)
            if self.packets:
                self._packet_scene = embree_packets.PacketScene(verts, tris)
            else:
                import embreex.mesh_construction as emc
                import embreex.rtcore_scene as ers

                self._scene = ers.EmbreeScene()
                emc.TriangleMesh(self._scene, verts.astype(np.float32), tris.astype(np.int32))
        else:
            self._normals = np.zeros((0, 3))

    def _run(self, o: np.ndarray, d: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self._packet_scene is not None:
            return self._packet_scene.run(o, d, t)
        assert self._scene is not None, "cast_rays returns early on an empty mesh"
        res = self._scene.run(o, d, dists=t, output=1)
        return res["tfar"], res["primID"], res["Ng"]

    def _cast_raw(self, o32: np.ndarray, d32: np.ndarray, t32: np.ndarray) -> tuple[np.ndarray, ...]:
        m = len(o32)
        if self.threads == 1 or m <= _CHUNK:
            return self._run(o32, d32, t32.copy())
        if self._pool is None:
            self._pool = ThreadPoolExecutor(self.threads, thread_name_prefix="asvsim-ray")
        bounds = np.linspace(0, m, max(self.threads, -(-m // _CHUNK)) + 1).astype(int)
        parts = list(
            self._pool.map(
                lambda ab: self._run(o32[ab[0] : ab[1]], d32[ab[0] : ab[1]], t32[ab[0] : ab[1]].copy()),
                zip(bounds[:-1], bounds[1:], strict=True),
            )
        )
        return tuple(np.concatenate([p[i] for p in parts]) for i in range(3))

    def cast(
        self,
        origins_n: np.ndarray,
        directions_n: np.ndarray,
        max_range_m: float | np.ndarray,
        *,
        cull_backfaces: bool = True,
        normals: bool = False,
        max_passes: int = 4,
    ) -> RayHits:
        """Nearest hit of each ray within `max_range_m`.

        Args:
            origins_n: (M, 3) ray origins, world NED, metres.
            directions_n: (M, 3) ray directions (normalised here).
            max_range_m: scalar or (M,) maximum distance, metres.
            cull_backfaces: skip hits where the ray leaves a solid (see module docstring).
            normals: also return the unit outward normals of the hit triangles.
            max_passes: how many times a culled ray is continued.
        """
        return self.cast_rays(Rays.make(origins_n, directions_n, max_range_m), cull_backfaces=cull_backfaces,
                              normals=normals, max_passes=max_passes)  # fmt: skip

    def cast_rays(
        self, rays: Rays, *, cull_backfaces: bool = True, normals: bool = False, max_passes: int = 4
    ) -> RayHits:
        """`cast` for prepared rays."""
        m = len(rays)
        if self.n_triangles == 0 or m == 0:
            return RayHits.misses(m, normals)
        tfar, prim, ng = self._cast_raw(rays.o32, rays.d32, rays.r32)
        dist, idx = first_hits(tfar, prim, ng, rays.d32, cull_backfaces)
        if cull_backfaces:
            # Embree's geometric normal is cross(v1 - v0, v2 - v0): outward for our meshes
            offset = np.zeros(len(idx))
            for _ in range(max_passes):
                if idx.size == 0:
                    break
                start = offset + dist[idx] + 1e-4 + 1e-6 * (offset + dist[idx])
                remaining = rays.max_range_m[idx] - start
                ok = remaining > 0
                d_i = rays.directions_n[idx]
                new_o = (rays.origins_n[idx] + d_i * start[:, None]).astype(np.float32)
                t2, p2, n2 = self._run(new_o, rays.d32[idx], np.maximum(remaining, 0.0).astype(np.float32))
                p2 = np.where(ok, p2, -1)
                h2 = p2 >= 0
                dist[idx] = np.where(h2, start + t2, np.inf)
                prim[idx] = p2
                again = h2 & (np.einsum("ij,ij->i", n2, rays.d32[idx]) > 0.0)
                idx, offset = idx[again], start[again]
            if idx.size:
                dist[idx] = np.inf
                prim[idx] = -1
        obj = hit_objects(prim, self._object_index, MISS_INDEX)
        normal = None
        if normals:
            hit = prim >= 0
            normal = np.zeros((m, 3))
            normal[hit] = self._normals[prim[hit]]
        return RayHits(dist, obj, normal)

    def close(self) -> None:
        """Stop the worker threads (if any); the Embree scene is released when the caster is."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None


def cast_water(
    origins_n: np.ndarray | Rays,
    directions_n: np.ndarray | None = None,
    max_range_m: float | np.ndarray = np.inf,
    *,
    normals: bool = False,
) -> RayHits:
    """Hits of rays on the water surface, the plane z = 0 seen from above (origin z < 0)."""
    if isinstance(origins_n, Rays):
        rays = origins_n
    elif directions_n is None:
        raise ValueError("directions_n: required with an origins array (or pass a Rays)")
    else:
        rays = Rays.make(origins_n, directions_n, max_range_m)
    o, d = rays.origins_n, rays.directions_n
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -o[:, 2] / d[:, 2]
    ok = (o[:, 2] < 0.0) & (d[:, 2] > 0.0) & (t <= rays.max_range_m)
    dist = np.where(ok, t, np.inf)
    obj = np.where(ok, WATER_INDEX, MISS_INDEX).astype(np.int32)
    normal = None
    if normals:
        normal = np.zeros((len(o), 3))
        normal[ok, 2] = -1.0
    return RayHits(dist, obj, normal)


class SceneCaster:
    """Static world (built once) + moving hulls (rebuilt on `set_dynamic`) + optional water plane.

    Embree's per-ray cost has a floor per scene, so when the static mesh is small (at most
    `merge_below` triangles) `set_dynamic` builds one merged scene of static and moving triangles
    (rebuilding a few thousand triangles costs well under a millisecond); larger static worlds keep
    their own scene and the moving hulls get a second one.

    Args:
        static_mesh: the scene's static triangles (`Scene.static_mesh()`).
        threads: worker threads for large batches.
        merge_below: static triangle count up to which static and dynamic meshes are merged.
        packets: trace in packets of eight (None: where available; see `MeshCaster`).
    """

    def __init__(
        self, static_mesh: TriangleMesh, *, threads: int = 1, merge_below: int = 20_000, packets: bool | None = None
    ) -> None:
        if threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        self.threads = threads
        self.static_mesh = static_mesh
        self.merge = len(static_mesh.triangles) <= merge_below
        self.packets = packets
        # the casters stay single-threaded: `cast` splits whole batches over this object's own pool
        self.static = MeshCaster(static_mesh, packets=packets)
        self.dynamic: MeshCaster | None = None
        self._merged: MeshCaster | None = None
        self._pool: ThreadPoolExecutor | None = None

    def set_dynamic(self, mesh: TriangleMesh | None) -> None:
        """Replace the moving geometry (world NED, current poses); None or empty clears it."""
        for c in (self.dynamic, self._merged):
            if c is not None:
                c.close()
        self.dynamic = self._merged = None
        if mesh is None or len(mesh.triangles) == 0:
            return
        if self.merge:
            self._merged = MeshCaster(TriangleMesh.concatenate([self.static_mesh, mesh]), packets=self.packets)
        else:
            self.dynamic = MeshCaster(mesh, packets=self.packets)

    def cast(
        self,
        origins_n: np.ndarray,
        directions_n: np.ndarray,
        max_range_m: float | np.ndarray,
        *,
        water: bool = False,
        cull_backfaces: bool = True,
        normals: bool = False,
    ) -> RayHits:
        """Nearest hit over static, dynamic and (if `water`) the water surface; see `MeshCaster.cast`.

        With `threads` > 1 a large batch is split into chunks of at most `_CHUNK` rays and every
        stage (preparation, Embree, back-face continuation, labels) runs per chunk on the pool, so
        the NumPy work around the casts is spread over the cores too.
        """
        o = np.asarray(origins_n, dtype=float).reshape(-1, 3)
        d = np.asarray(directions_n, dtype=float).reshape(-1, 3)
        m = len(o)
        if self.threads == 1 or m <= _CHUNK or len(d) != m:
            return self._cast_serial(o, d, max_range_m, water, cull_backfaces, normals)
        r = np.asarray(max_range_m, dtype=float)
        if r.ndim and r.shape != (m,):
            raise ValueError(f"max_range_m: a scalar or ({m},) array, got shape {r.shape}")
        if self._pool is None:
            self._pool = ThreadPoolExecutor(self.threads, thread_name_prefix="asvsim-scene")
        bounds = np.linspace(0, m, max(self.threads, -(-m // _CHUNK)) + 1).astype(int)

        def part(ab: tuple[int, int]) -> RayHits:
            a, b = ab
            return self._cast_serial(o[a:b], d[a:b], r[a:b] if r.ndim else r, water, cull_backfaces, normals)

        parts = list(self._pool.map(part, zip(bounds[:-1], bounds[1:], strict=True)))
        return RayHits(
            np.concatenate([h.distance for h in parts]),
            np.concatenate([h.object_index for h in parts]),
            np.concatenate([h.normal_n for h in parts]) if normals else None,
        )

    def _cast_serial(
        self,
        origins_n: np.ndarray,
        directions_n: np.ndarray,
        max_range_m: float | np.ndarray,
        water: bool,
        cull_backfaces: bool,
        normals: bool,
    ) -> RayHits:
        rays = Rays.make(origins_n, directions_n, max_range_m)
        first = self._merged if self._merged is not None else self.static
        hits = first.cast_rays(rays, cull_backfaces=cull_backfaces, normals=normals)
        if self.dynamic is not None:
            hits = hits.nearest(self.dynamic.cast_rays(rays, cull_backfaces=cull_backfaces, normals=normals))
        if water:
            hits = hits.nearest(cast_water(rays, normals=normals))
        return hits

    def close(self) -> None:
        """Stop worker threads."""
        for c in (self.static, self.dynamic, self._merged):
            if c is not None:
                c.close()
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None
