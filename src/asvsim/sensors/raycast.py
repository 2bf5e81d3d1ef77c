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
        normal_n: (M, 3) float64 unit outward surface normal at the hit, world NED; 0 on a miss.
    """

    distance: np.ndarray
    object_index: np.ndarray
    normal_n: np.ndarray

    @property
    def hit(self) -> np.ndarray:
        """(M,) bool: the ray hit something within its range."""
        return np.isfinite(self.distance)

    @staticmethod
    def misses(m: int) -> RayHits:
        """M rays that hit nothing."""
        return RayHits(np.full(m, np.inf), np.full(m, MISS_INDEX, np.int32), np.zeros((m, 3)))

    def nearest(self, other: RayHits) -> RayHits:
        """Per ray, the nearer of two hit sets (ties keep `self`)."""
        take = other.distance < self.distance
        return RayHits(
            np.where(take, other.distance, self.distance),
            np.where(take, other.object_index, self.object_index).astype(np.int32),
            np.where(take[:, None], other.normal_n, self.normal_n),
        )


def _unit(directions: np.ndarray) -> np.ndarray:
    d = np.asarray(directions, dtype=float)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    if np.any(norm == 0.0) or not np.all(np.isfinite(norm)):
        raise ValueError("ray directions must be finite and non-zero")
    return d / norm


class MeshCaster:
    """Embree scene of one `TriangleMesh`; thread-safe casts, optionally split over threads.

    Args:
        mesh: triangles in the world NED frame.
        threads: worker threads used for large batches (Embree releases the GIL); 1 = no pool.
    """

    def __init__(self, mesh: TriangleMesh, *, threads: int = 1) -> None:
        if threads < 1:
            raise ValueError(f"threads must be >= 1, got {threads}")
        self.mesh = mesh
        self.threads = int(threads)
        self._pool: ThreadPoolExecutor | None = None
        tris = np.asarray(mesh.triangles, dtype=np.int64)
        verts = np.asarray(mesh.vertices_n, dtype=float)
        self.n_triangles = int(len(tris))
        self._object_index = np.asarray(mesh.object_index, dtype=np.int32)
        if self.n_triangles:
            import embreex.mesh_construction as emc
            import embreex.rtcore_scene as ers

            v0, v1, v2 = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
            n = np.cross(v1 - v0, v2 - v0)
            area2 = np.linalg.norm(n, axis=1, keepdims=True)
            self._normals = np.divide(n, area2, out=np.zeros_like(n), where=area2 > 0)
            self._scene = ers.EmbreeScene()
            emc.TriangleMesh(self._scene, verts.astype(np.float32), tris.astype(np.int32))
        else:
            self._normals = np.zeros((0, 3))
            self._scene = None

    def _run(self, o: np.ndarray, d: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        res = self._scene.run(o, d, dists=t, output=1)
        return res["tfar"], res["primID"]

    def _cast_raw(self, o32: np.ndarray, d32: np.ndarray, t32: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        m = len(o32)
        if self.threads == 1 or m <= _CHUNK:
            return self._run(o32, d32, t32)
        if self._pool is None:
            self._pool = ThreadPoolExecutor(self.threads, thread_name_prefix="asvsim-ray")
        bounds = np.linspace(0, m, max(self.threads, -(-m // _CHUNK)) + 1).astype(int)
        parts = list(
            self._pool.map(
                lambda ab: self._run(o32[ab[0] : ab[1]], d32[ab[0] : ab[1]], t32[ab[0] : ab[1]].copy()),
                zip(bounds[:-1], bounds[1:], strict=True),
            )
        )
        return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])

    def cast(
        self,
        origins_n: np.ndarray,
        directions_n: np.ndarray,
        max_range_m: float | np.ndarray,
        *,
        cull_backfaces: bool = True,
        max_passes: int = 4,
    ) -> RayHits:
        """Nearest hit of each ray within `max_range_m`.

        Args:
            origins_n: (M, 3) ray origins, world NED, metres.
            directions_n: (M, 3) ray directions (normalised here).
            max_range_m: scalar or (M,) maximum distance, metres.
            cull_backfaces: skip hits where the ray leaves a solid (see module docstring).
            max_passes: how many times a culled ray is continued.
        """
        o = np.asarray(origins_n, dtype=float).reshape(-1, 3)
        d = _unit(directions_n).reshape(-1, 3)
        m = len(o)
        if m != len(d):
            raise ValueError(f"origins ({m}) and directions ({len(d)}) differ in length")
        rng = np.broadcast_to(np.asarray(max_range_m, dtype=float), (m,))
        if self._scene is None or m == 0:
            return RayHits.misses(m)
        o32 = np.ascontiguousarray(o, dtype=np.float32)
        d32 = np.ascontiguousarray(d, dtype=np.float32)
        tfar, prim = self._cast_raw(o32, d32, np.ascontiguousarray(rng, dtype=np.float32))
        dist = np.where(prim >= 0, tfar.astype(float), np.inf)
        prim = prim.astype(np.int64)
        if cull_backfaces:
            offset = np.zeros(m)
            for _ in range(max_passes):
                hitm = prim >= 0
                back = np.zeros(m, bool)
                back[hitm] = np.einsum("ij,ij->i", self._normals[prim[hitm]], d[hitm]) > 0.0
                idx = np.flatnonzero(back)
                if idx.size == 0:
                    break
                # continue the ray just beyond the exit point
                eps = 1e-4 + 1e-6 * (offset[idx] + dist[idx])
                start = offset[idx] + dist[idx] + eps
                remaining = rng[idx] - start
                ok = remaining > 0
                new_o = (o[idx] + d[idx] * start[:, None]).astype(np.float32)
                t2, p2 = self._run(np.ascontiguousarray(new_o), d32[idx], np.maximum(remaining, 0.0).astype(np.float32))
                p2 = np.where(ok, p2, -1).astype(np.int64)
                offset[idx] = start
                dist[idx] = np.where(p2 >= 0, t2.astype(float), np.inf)
                prim[idx] = p2
            dist = dist + offset
            dist[prim < 0] = np.inf
        hit = prim >= 0
        obj = np.full(m, MISS_INDEX, np.int32)
        obj[hit] = self._object_index[prim[hit]]
        normal = np.zeros((m, 3))
        normal[hit] = self._normals[prim[hit]]
        return RayHits(dist, obj, normal)

    def close(self) -> None:
        """Stop the worker threads (if any)."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None


def cast_water(origins_n: np.ndarray, directions_n: np.ndarray, max_range_m: float | np.ndarray) -> RayHits:
    """Hits of rays on the water surface, the plane z = 0 seen from above (origin z < 0)."""
    o = np.asarray(origins_n, dtype=float).reshape(-1, 3)
    d = _unit(directions_n).reshape(-1, 3)
    rng = np.broadcast_to(np.asarray(max_range_m, dtype=float), (len(o),))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -o[:, 2] / d[:, 2]
    ok = (o[:, 2] < 0.0) & (d[:, 2] > 0.0) & (t <= rng)
    dist = np.where(ok, t, np.inf)
    obj = np.where(ok, WATER_INDEX, MISS_INDEX).astype(np.int32)
    normal = np.zeros((len(o), 3))
    normal[ok, 2] = -1.0
    return RayHits(dist, obj, normal)


class SceneCaster:
    """Static world (built once) + moving hulls (rebuilt on `set_dynamic`) + optional water plane.

    Args:
        static_mesh: the scene's static triangles (`Scene.static_mesh()`).
        threads: worker threads for large batches.
    """

    def __init__(self, static_mesh: TriangleMesh, *, threads: int = 1) -> None:
        self.threads = threads
        self.static = MeshCaster(static_mesh, threads=threads)
        self.dynamic: MeshCaster | None = None

    def set_dynamic(self, mesh: TriangleMesh | None) -> None:
        """Replace the moving geometry (world NED, current poses); None or empty clears it."""
        if self.dynamic is not None:
            self.dynamic.close()
        self.dynamic = None if mesh is None or len(mesh.triangles) == 0 else MeshCaster(mesh, threads=self.threads)

    def cast(
        self,
        origins_n: np.ndarray,
        directions_n: np.ndarray,
        max_range_m: float | np.ndarray,
        *,
        water: bool = False,
        cull_backfaces: bool = True,
    ) -> RayHits:
        """Nearest hit over static, dynamic and (if `water`) the water surface; see `MeshCaster.cast`."""
        hits = self.static.cast(origins_n, directions_n, max_range_m, cull_backfaces=cull_backfaces)
        if self.dynamic is not None:
            hits = hits.nearest(self.dynamic.cast(origins_n, directions_n, max_range_m, cull_backfaces=cull_backfaces))
        if water:
            hits = hits.nearest(cast_water(origins_n, directions_n, max_range_m))
        return hits

    def close(self) -> None:
        """Stop worker threads."""
        self.static.close()
        if self.dynamic is not None:
            self.dynamic.close()
